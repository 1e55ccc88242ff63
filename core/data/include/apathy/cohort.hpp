#pragma once
// The procedural cohort (`--data procedural`; the built-in one is the real face of face_kit.hpp):
// a procedural human face (about 7,300 vertices, millimetres) with
// persons from stated anatomical distributions and the 25 BU-3DFE expressions made from FACS
// action units combined in the EMFACS way. Ground truth (each person's apathy shape, the
// anatomical parameters, every sample's activations) comes along. See docs/COHORT.md.
#include "apathy/atomic_file.hpp"
#include "apathy/dataset.hpp"

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace apathy {

/// The action units the cohort animates (FACS numbering).
constexpr std::array<int, 17> kActionUnits = {1, 2, 4, 5, 6, 7, 9, 10, 12, 15, 16, 17, 20, 23, 24, 25, 26};
constexpr int kActionUnitCount = static_cast<int>(kActionUnits.size());
using Activations = std::array<double, kActionUnitCount>;

/// One person's anatomy; every entry is drawn from the distribution documented beside it.
struct Anatomy {
    double face_width = 1;     ///< lateral scale, N(1, 0.05)
    double face_height = 1;    ///< vertical scale, N(1, 0.05)
    double face_depth = 1;     ///< front-back scale, N(1, 0.05)
    double jaw_width = 1;      ///< lower-face width relative to the cheeks, N(1, 0.07)
    double chin = 1;           ///< chin prominence, N(1, 0.2)
    double nose_length = 1;    ///< N(1, 0.08)
    double nose_width = 1;     ///< N(1, 0.1)
    double nose_bridge = 1;    ///< bridge height, N(1, 0.15)
    double eye_spacing = 0;    ///< extra half-distance between the eyes, mm, N(0, 2)
    double eye_size = 1;       ///< N(1, 0.08)
    double brow_height = 0;    ///< mm, N(0, 2.5)
    double lip_thickness = 1;  ///< N(1, 0.15)
    double cheekbones = 1;     ///< prominence, N(1, 0.2)
    /// Smooth low-frequency variation: coefficients of 3 x 3 x 3 cosine modes per axis, N(0, 1) mm
    /// scaled by 1 / (1 + i + j) (see cohort_face.cpp).
    std::vector<double> low_frequency;
};

/// How a person performs: strength curve s(l) = intensity_k * (l / 4)^curve_exponent per
/// emotion k, and a per-person mix (multiplier per action unit of each emotion's prototype).
struct Performance {
    double curve_exponent = 1;                ///< U(0.8, 1.25): mildly non-linear levels
    std::map<std::string, double> intensity;  ///< per emotion, N(1, 0.12)
    std::map<std::string, Activations> mix;   ///< per emotion, 1 + N(0, 0.15) per unit, >= 0
    /// The neutral's small activations: AU25 U(0.15, 0.5), AU26 U(0, 0.2), AU1 and AU2 U(0.05, 0.3), AU12 U(0, 0.25).
    Activations neutral{};
};

struct CohortSpec {
    int persons = 100;
    uint64_t seed = 1;
    double noise_mm = 0.05;  ///< i.i.d. Gaussian per coordinate on the samples (not on the truth)
};

struct Cohort {
    CohortSpec spec;
    Dataset data;                          ///< P x 25, with landmarks "ibug68" and "bu3dfe83"
    std::vector<Anatomy> anatomy;          ///< per person
    std::vector<Performance> performance;  ///< per person
    std::vector<Activations> activations;  ///< per sample, in Dataset::column order
    Eigen::MatrixXd apathy_shapes;         ///< 3N x P: every action unit at zero, no noise
};

/// Generates the cohort in memory; the same spec gives the same numbers.
Cohort make_cohort(const CohortSpec& spec = {});

/// Writes the dataset (manifest.csv + OBJ + landmarks.json) and truth/apathy_<person>.obj plus
/// truth/truth.json. Output bytes depend only on the spec.
void write_cohort(const Cohort& cohort, const std::string& folder, Existing existing = Existing::keep);

/// The six emotions' EMFACS-style prototypes: activation of each action unit at full strength.
const std::map<std::string, Activations>& emotion_prototypes();

/// Index of FACS unit `au` in kActionUnits, or -1.
int action_unit_index(int au);

}  // namespace apathy
