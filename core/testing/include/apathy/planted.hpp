#pragma once
// Datasets with planted structure and a known answer, for tests, benchmarks and the CLI's
// embedded default until a richer built-in cohort exists.
//
// Shapes follow an exact multilinear model with a star-shaped expression factor:
//   w(p, e) = sum_{a,b} C[:, a, b] x_p[a] y_e[b],   x_p = (1, xi_p),  y_e = (1, eta_e),
//   eta_e = apathy + strength(level) * direction_emotion   (emotions),
//   eta_neutral = apathy + small positive mix of directions (neutral is not apathy),
// plus optional i.i.d. Gaussian noise. An affine map takes eta to the HOSVD's expression
// coordinates, so lines, their common vertex and strengths survive training.
#include "apathy/dataset.hpp"

#include <Eigen/Core>
#include <cstdint>

namespace apathy {

struct PlantedSpec {
    int persons = 12;
    int emotions = 6;  ///< at most 6 (anger .. surprise)
    int levels = 4;
    int grid = 12;             ///< vertices = grid * grid on a dome-shaped patch
    int person_dims = 4;       ///< dimension of xi
    double noise = 0;          ///< Gaussian noise per coordinate (mm)
    double neutral_mix = 0.3;  ///< size of the neutral's offset from apathy, in level units
    uint64_t seed = 1;
};

struct PlantedDataset {
    Dataset data;
    Eigen::MatrixXd person_factors;      ///< P x (1 + person_dims): rows x_p
    Eigen::MatrixXd expression_factors;  ///< E x (1 + emotions): rows y_e, in dataset order
    Eigen::VectorXd apathy;              ///< eta at apathy (emotions)
    Eigen::MatrixXd directions;          ///< emotions x emotions: column k = direction of emotion k
    Eigen::MatrixXd core;                ///< 3N x ((1 + person_dims) * (1 + emotions)), column a + R2*b
    /// Noise-free shape for any person factor x and expression factor y.
    Eigen::VectorXd shape(const Eigen::VectorXd& x, const Eigen::VectorXd& y) const;
    /// Noise-free shape of person p at planted expression eta.
    Eigen::VectorXd shape_at(int person, const Eigen::VectorXd& eta) const;
    /// The planted apathy shape of person p (all expression strengths zero).
    Eigen::VectorXd apathy_shape(int person) const { return shape_at(person, apathy); }
};

PlantedDataset make_planted_dataset(const PlantedSpec& spec);

/// The six BU-3DFE emotion names, alphabetical.
const char* emotion_name(int index);

}  // namespace apathy
