#pragma once
// What makes real scans harder than a multilinear cohort (docs/COHORT.md, "Cohorts with the
// difficulty of real scans"): every person moves their face their own way, unevenly left and
// right, at their own levels; registration slides each scan a little; scanners add noise and miss
// patches. Each knob is 0 by default, and a cohort with every knob at 0 is today's to the bit.
#include "apathy/dataset.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace apathy {

struct ScanDifficulty {
    /// Person-specific expression style: each person's expression displacements are multiplied,
    /// vertex by vertex, by 1 + g_p(x), a smooth field over the head (nine low-frequency modes,
    /// orthonormal over the vertices) whose RMS over the vertices is `style` on average.
    double style = 0;
    /// Left-right imbalance: each person's displacements for each emotion times 1 + a psi(x), psi
    /// running from -1 at the face's left edge to 1 at its right, a ~ N(0, asymmetry).
    double asymmetry = 0;
    /// Each person's own level spacing: the strength of each emotion's level l times 1 + z,
    /// z ~ N(0, levels), drawn per person, emotion and level.
    double levels = 0;
    /// Non-rigid registration drift: every scan (the neutral too) moved by a smooth field (the
    /// same nine modes, along each axis) whose RMS length over the vertices is `drift_mm` on average.
    double drift_mm = 0;
    /// Scanner noise: i.i.d. Gaussian per coordinate, mm.
    double noise_mm = 0;
    /// The share of scans missing a patch (the vertices within kHoleRadiusMm of a random skin
    /// vertex), filled by impute_missing_vertices as a reader fills a missing scan.
    double holes = 0;

    /// The knobs that keep the cohort factored (offset + basis x coefficients).
    bool factored_knobs() const { return style > 0 || asymmetry > 0 || levels > 0 || drift_mm > 0; }
    /// The knobs that need every shape formed (noise, holes).
    bool dense_knobs() const { return noise_mm > 0 || holes > 0; }
    bool any() const { return factored_knobs() || dense_knobs(); }
};

constexpr double kHoleRadiusMm = 15;

/// "none", "mild", "strong" (the presets of docs/COHORT.md, fixed before any sweep was looked
/// at), or "style=0.3,asymmetry=0.1,levels=0.1,drift=0.3,noise=0.1,holes=0.05" (any subset).
/// InputError naming `what` (the option) for an unknown name or a value that is not a finite
/// number in its range (holes 0..1, the others 0..10).
ScanDifficulty parse_scan_difficulty(const std::string& text, const std::string& what = "--scan-difficulty");
/// The knobs as parse_scan_difficulty reads them back ("none" when all are 0).
std::string describe_scan_difficulty(const ScanDifficulty& difficulty);

/// Nine low-frequency fields over the vertices of `positions` (3N): cosines of the bounding box's
/// coordinates up to order 2, with the mean removed and orthonormalised so that each has unit
/// RMS over the vertices (N x 9).
Eigen::MatrixXd smooth_fields(const Eigen::VectorXd& positions);

/// The shapes with noise and holes (`difficulty.noise_mm`, `difficulty.holes`; the other knobs
/// are the cohort's own), drawn from `seed`: the scans as a scanner gives them, the holes
/// imputed. `hole_vertices` (optional) receives each column's missing vertices.
Dataset scanned_shapes(const FactoredDataset& cohort, const ScanDifficulty& difficulty, uint64_t seed,
                       std::vector<std::vector<int>>* hole_vertices = nullptr);

}  // namespace apathy
