#pragma once
// Choosing the person rank L2 and the expression rank L3 by cross-validation: for what the model is
// for (transferring persons and expressions, and reading emotions off the star), not by a share
// of the modes' energy. See docs/MODEL.md, "Ranks".
#include "apathy/dataset.hpp"
#include "apathy/experiments.hpp"
#include "apathy/model.hpp"
#include "apathy/rank_reason.hpp"

#include <atomic>
#include <optional>
#include <string>
#include <vector>

namespace apathy {

/// The search: coordinate sweeps (L3 at the energy rule's L2, then L2 at the best L3, then L3
/// again) over the grids below, on a subset of leave-one-out folds (every fold still trains on
/// all but one person or expression).
struct RankSearch {
    int max_person_rank = 50;           ///< L2 up to this (and P - 2)
    int max_expression_rank = 12;       ///< L3 up to this (and E - 2)
    int person_folds = 12;              ///< held-out persons, evenly spread (all when fewer)
    int fits_per_expression_fold = 12;  ///< persons fitted per held-out expression, evenly spread
    double tolerance = 0.02;            ///< the smallest model (L2 * L3) within this share of the best score wins
};

/// Cross-validates ranks on the cohort (folds from one Gram matrix of the shapes). Needs at least 4
/// persons and 4 expressions (InputError otherwise). Throws Error("cancelled") when `cancel` is set.
RankSelection cross_validate_ranks(const Dataset& data, const TrainOptions& train, const RankSearch& search = {},
                                   const Progress& progress = {}, const std::atomic<bool>* cancel = nullptr);
/// The same for shapes in factored form.
RankSelection cross_validate_ranks(const FactoredDataset& data, const TrainOptions& train, const RankSearch& search = {},
                                   const Progress& progress = {}, const std::atomic<bool>* cancel = nullptr);

/// What `apathy train` does with --ranks cv and --lambdas cv, from one Gram matrix of the shapes:
/// ranks by cross_validate_ranks (when `ranks`; at the given lambdas), then lambdas by
/// cross_validate_lambdas at those ranks (when `lambdas`), then the training. The model's
/// rank_reason says what was chosen and why.
struct CrossValidatedTraining {
    Model model;
    std::optional<RankSelection> ranks;
    std::optional<LambdaCurve> lambdas;
};
CrossValidatedTraining train_cross_validated(const Dataset& data, const TrainOptions& options, bool ranks, bool lambdas,
                                             const Progress& progress = {}, const std::atomic<bool>* cancel = nullptr);
CrossValidatedTraining train_cross_validated(const FactoredDataset& data, const TrainOptions& options, bool ranks, bool lambdas,
                                             const Progress& progress = {}, const std::atomic<bool>* cancel = nullptr);

}  // namespace apathy
