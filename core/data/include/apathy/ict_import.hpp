#pragma once
// Person x expression cohorts from a user's checkout of the public ICT-FaceKit (its
// FaceXModel/ folder): persons from random identity coefficients over the identity modes
// present, the 25 BU-3DFE expressions from an emotion recipe (emotions -> FACS units -> the
// kit's expression shapes), ground truth in the built-in cohort's layout. See docs/DATASET.md.
#include "apathy/atomic_file.hpp"
#include "apathy/dataset.hpp"
#include "apathy/face_kit.hpp"
#include "apathy/scan_difficulty.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace apathy {

/// The emotion recipe (assets/recipes/ict-bu3dfe.json is the default, built in).
struct EmotionRecipe {
    std::string name, source;
    std::map<std::string, std::map<std::string, double>> units;     ///< FACS unit -> kit shape -> weight
    std::map<std::string, std::map<std::string, double>> emotions;  ///< emotion -> unit -> activation at level 4
    std::map<std::string, std::pair<double, double>> neutral;       ///< unit -> uniform activation range
    double identity_sd = 1, intensity_sd = 0.12, mix_sd = 0.15;
    double curve_low = 0.8, curve_high = 1.25;
};
/// Parses a recipe; InputError naming `source` for malformed JSON, unknown units, bad numbers.
EmotionRecipe parse_recipe(const std::string& text, const std::string& source);
EmotionRecipe default_recipe();

struct IctImportOptions {
    int persons = 20;
    uint64_t seed = 1;
    IctRegion region = IctRegion::face;
    EmotionRecipe recipe = default_recipe();
    /// What real scans add (scan_difficulty.hpp). Its factored knobs (style, asymmetry, levels,
    /// drift) are drawn here; noise and holes need the shapes formed (scanned_shapes).
    ScanDifficulty difficulty;
};

/// One person's drawn parameters (truth.json).
struct IctPerson {
    std::string id;
    std::vector<double> identity;  ///< one coefficient per identity mode present
    double curve_exponent = 1;
    std::map<std::string, double> intensity;                   ///< per emotion
    std::map<std::string, std::map<std::string, double>> mix;  ///< per emotion, per unit
    std::map<std::string, double> neutral;                     ///< unit activations of the neutral
    /// Scan difficulty (empty when its knob is 0): the style field's coefficient on each of the
    /// nine smooth fields; each emotion's left-right imbalance a; each emotion's strength factor
    /// at levels 1..4.
    std::vector<double> style;
    std::map<std::string, double> asymmetry;
    std::map<std::string, std::vector<double>> level_gain;
};

struct IctCohort {
    /// Millimetres (the kit's centimetres x 10), landmarks "ibug68", the kit's parts. Every shape
    /// is the kit's neutral plus the kit's identity modes and expression shapes (the basis, in
    /// that order) times the drawn coefficients, then the scan difficulty's columns when a
    /// factored knob is on: each unit's displacement times each style field and times the
    /// left-right ramp, and the drift fields along each axis.
    FactoredDataset data;
    std::vector<IctPerson> people;
    int identity_modes = 0;  ///< found in the kit (the basis's first columns)

    /// A person's true apathy shape (3N): identity only, every unit at zero.
    Eigen::VectorXd apathy_shape(int person) const;
    /// All of them, 3N x P.
    Eigen::MatrixXd apathy_shapes() const;
};

/// Draws the cohort from a face kit (options.region is the kit's own: it is not cut again).
/// InputError naming the recipe for a shape the kit does not have.
IctCohort draw_face_cohort(const FaceKit& kit, const IctImportOptions& options);

/// Reads the kit in `facekit_dir` (holding FaceXModel/) and draws the cohort. InputError naming
/// the file for a missing or malformed kit file, or a recipe shape the kit does not have.
IctCohort import_ict(const std::string& facekit_dir, const IctImportOptions& options);

/// The built-in cohort: `persons` persons x the 25 BU-3DFE expressions drawn from the built-in face
/// (builtin_face(), every part of the head) with the default recipe.
IctCohort builtin_cohort(int persons = 100, uint64_t seed = 1);
IctImportOptions builtin_cohort_options(int persons = 100, uint64_t seed = 1);

/// Writes the dataset, truth/apathy_<person>.obj and truth/truth.json (atomically per file).
void write_ict_cohort(const IctCohort& cohort, const IctImportOptions& options, const std::string& folder,
                      Existing existing = Existing::keep);

}  // namespace apathy
