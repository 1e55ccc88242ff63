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

/// The rank rule (docs/MODEL.md, "Ranks"). L2 keeps every training person: the smallest person
/// rank at which each training person's shapes are reproduced to within `person_tolerance` (RMS)
/// of that person's own expression variation, or beyond which the person modes are a flat noise
/// floor; at most P - 1 (what a leave-one-person-out fold can keep). L3 is what the star needs:
/// for each L3, (s) every held-out level predicted by the star of the fold without it, and the
/// point of apathy's spread over `stability_folds` leave-one-person-out folds, both over the
/// levels' distance from neutral; the smallest L3 within `tolerance` of the least sum. Both come
/// from the mode statistics of one pass over the shapes (the folds' expression Grams follow from
/// them exactly), so the choice costs about one training.
struct RankSearch {
    int max_expression_rank = 12;  ///< L3 up to this (and E - 2)
    int stability_folds = 20;      ///< held-out persons for apathy's spread, evenly spread (all when fewer)
    double person_tolerance = 0.03;
    double tolerance = 0.02;  ///< the smallest L3 within this share of the least star score wins
};

/// Chooses ranks on the cohort by the rule above. Needs at least 4 persons and 4 expressions
/// (InputError otherwise). Throws Error("cancelled") when `cancel` is set.
RankSelection cross_validate_ranks(const Dataset& data, const TrainOptions& train, const RankSearch& search = {},
                                   const Progress& progress = {}, const std::atomic<bool>* cancel = nullptr);
/// The same for shapes in factored form.
RankSelection cross_validate_ranks(const FactoredDataset& data, const TrainOptions& train, const RankSearch& search = {},
                                   const Progress& progress = {}, const std::atomic<bool>* cancel = nullptr);

/// What train_cross_validated chooses by cross-validation.
enum class CrossValidate { nothing, ranks, lambdas, ranks_and_lambdas };
/// The choice for `apathy train`'s --ranks cv and --lambdas cv.
constexpr CrossValidate cross_validate(bool ranks, bool lambdas) {
    return ranks ? (lambdas ? CrossValidate::ranks_and_lambdas : CrossValidate::ranks)
                 : (lambdas ? CrossValidate::lambdas : CrossValidate::nothing);
}

/// What `apathy train` does with --ranks cv and --lambdas cv: ranks by cross_validate_ranks (when
/// `what` has them), then lambdas and the neutral threshold by cross_validate_lambdas at those ranks
/// (when it has them, streamed folds), then the training. The model's rank_reason says what was
/// chosen and why.
struct CrossValidatedTraining {
    Model model;
    std::optional<RankSelection> ranks;
    std::optional<LambdaCurve> lambdas;
};
CrossValidatedTraining train_cross_validated(const Dataset& data, const TrainOptions& options, CrossValidate what,
                                             const Progress& progress = {}, const std::atomic<bool>* cancel = nullptr);
CrossValidatedTraining train_cross_validated(const FactoredDataset& data, const TrainOptions& options, CrossValidate what,
                                             const Progress& progress = {}, const std::atomic<bool>* cancel = nullptr);

}  // namespace apathy
