#pragma once
// The paper's experiments (Sec. V and VII): person and expression transfer by leave-one-out
// retraining, expression classification of held-out persons, and lambdas by cross-validation.
#include "apathy/fit.hpp"
#include "apathy/model.hpp"
#include "apathy/rank_reason.hpp"

#include <atomic>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace apathy {

/// Called between folds: (step, fold done, folds in all). Throwing from it stops the run.
using Progress = std::function<void(const std::string& step, int done, int total)>;

struct ErrorSummary {
    double mean = 0, median = 0, p90 = 0;
    std::vector<double> values;  ///< every error, for the distributions of Fig. 5
};
ErrorSummary summarise(const std::vector<double>& errors);
/// The q-quantile (0..1) of values, interpolating linearly between order statistics (numpy's
/// default); 0 for no values. The one quantile of the reports and the figures.
double quantile(std::vector<double> values, double q);

/// Eq. 7 errors per model: (a) the fit, (b) person transfer (true u2, estimated u3; from
/// leave-one-expression-out) and (c) expression transfer (estimated u2, true u3; from
/// leave-one-person-out). (a) pools both experiments.
struct TransferErrors {
    ErrorSummary fit, person_transfer, expression_transfer;
};

struct Classification {
    double accuracy = 0;
    std::vector<std::string> labels;          ///< neutral first, then the emotions
    std::vector<std::vector<int>> confusion;  ///< [true][predicted]
};

/// Leave-one-person-out cross-validation of the Tikhonov weights: see cross_validate_lambdas.
struct LambdaCurve {
    std::vector<double> grid;   ///< relative Tikhonov weights
    std::vector<double> error;  ///< mean expression-transfer error for each
    double best = 0;            ///< the grid value with the least error
    int folds = 0;
    /// For each grid value, the held-out persons' readings (levels_from_apathy of their prop1
    /// fits): of their neutral shapes, and of their other expressions.
    std::vector<std::vector<double>> neutral_levels, emotion_levels;
    /// choose_neutral_threshold on the readings at `best` (kDefaultNeutralThreshold without a neutral).
    double neutral_threshold = kDefaultNeutralThreshold;
    double neutral_accuracy = 0;  ///< the share of those readings it labels right (neutral vs. not)
};

/// The neutral threshold that best separates held-out neutral faces (below it) from the other
/// expressions (at or above it): the most readings labelled right, 0 (none) unless a threshold
/// labels more than none does, else the middle of the widest gap among the best. `accuracy`
/// receives that share. (Readings below 0 stand for faces the neutral face explains: neutral at
/// any threshold.)
double choose_neutral_threshold(const std::vector<double>& neutral_levels, const std::vector<double>& emotion_levels,
                                double* accuracy = nullptr);

/// The outcome of cross_validate_ranks (rank_selection.hpp), and of an evaluation's rank choice.
struct RankSelection {
    int person_rank = 0, expression_rank = 0;
    RankScore best;                              ///< the L3 with the least star score (the chosen one is within tolerance of it)
    RankScore chosen;                            ///< the chosen L3's figures
    RankReason reason;                           ///< rule "cv", the summary and every score
    int person_folds = 0, expression_folds = 0;  ///< the star score's leave-one-person-out and -expression-out folds
};

/// How the cross-validation folds are computed. `gram`: from one Gram matrix of the shapes
/// (P*E square), each fold in the span of the data without passes over the 3N-sized shapes, folds
/// in parallel; the Gram matrix costs about eight trainings, the folds little after it, so it
/// serves many folds (an evaluation's P + E). `streamed`: all the folds together in two passes
/// over the shapes, from the parts of the Gram matrix the folds' mode Grams read; each fold adds
/// products with the whole tensor, so it serves few folds (lambda cross-validation's ten: a
/// third of the Gram's time, docs/BENCHMARKS_HISTORY.md). `direct`: by training on a copy of each fold's shapes. The three agree
/// to rounding (tests/core/report/test_experiments.cpp); `direct` is the reference.
enum class FoldEngine { gram, streamed, direct };

struct EvaluationOptions {
    TrainOptions train;
    FoldEngine engine = FoldEngine::gram;
    FitOptions fit;  ///< the held-out fits' stopping rule
    bool transfer = true, classify = true;
    bool lambda = false;  ///< also cross-validate lambdas, on the leave-one-person-out folds
    /// First choose L2 and L3 by cross-validation (rank_selection.hpp; from the Gram matrix the
    /// folds share), then run the experiments at those ranks; overrides train.ranks' L2 and L3.
    /// Cohorts under 4 persons or 4 expressions keep train.ranks (as train_cross_validated does).
    bool ranks = false;
    int lambda_folds = 10;
    const std::atomic<bool>* cancel = nullptr;  ///< set from a signal handler: stop between folds
    Progress progress;
};

struct Evaluation {
    std::map<std::string, TransferErrors> transfer;        ///< by method: baseline, prop1, prop2
    std::map<std::string, Classification> classification;  ///< baseline, prop1, prop2, apathy_angular
    LambdaCurve lambda;                                    ///< empty grid unless options.lambda
    std::optional<RankSelection> ranks;                    ///< with options.ranks: the choice and every score
    /// The star rule's neutral threshold chosen on every held-out reading (each person's own labels
    /// use one chosen without that person), and the share of the readings it labels right.
    double neutral_threshold = kDefaultNeutralThreshold;
    double neutral_accuracy = 0;
};

/// Leave-one-person-out (P folds) and, for transfer, leave-one-expression-out (E folds).
/// Classification uses the leave-one-person-out fits: each held-out shape is fitted on its own
/// and labelled by the nearest of the 7 emotion centroids of the fold's training expression
/// coordinates; `apathy_angular` labels by the star instead (prop1's reading: its nearest line, or
/// neutral below a threshold chosen without the held-out person; see Evaluation::neutral_threshold).
/// Throws Error("cancelled") when `cancel` is set.
Evaluation evaluate(const Dataset& data, const EvaluationOptions& options);
/// The same for shapes in factored form (the built-in cohort), without forming them.
Evaluation evaluate(const FactoredDataset& data, const EvaluationOptions& options);

/// The star's rule on a fit's reading (reading.hpp): "neutral" when the face is within the star's
/// neutral threshold of apathy, else the emotion of the line that explains the face best.
std::string classify_by_star(const StarReading& reading);

/// Nearest-centroid label among the emotions of the model's training expressions.
std::string classify_by_centroid(const Model& model, const Eigen::VectorXd& u3);

}  // namespace apathy

namespace apathy {

/// Leave-one-person-out cross-validation of the Tikhonov weights (lambda_1 = lambda_3, relative,
/// on a log grid; the sum-to-one weights stay at 1): for each held-out person, the model trained
/// without it fits that person's shapes with prop1, and the error is the expression-transfer
/// error (c) of Sec. V, which is what the priors are for. At most `max_folds` persons are held
/// out, evenly spread, to bound the time. evaluate() with options.lambda gives the same curve
/// from its own leave-one-person-out folds, without training again.
LambdaCurve cross_validate_lambdas(const Dataset& data, const TrainOptions& train, int max_folds = 10, const Progress& progress = {},
                                   const std::atomic<bool>* cancel = nullptr, FoldEngine engine = FoldEngine::streamed);
LambdaCurve cross_validate_lambdas(const FactoredDataset& data, const TrainOptions& train, int max_folds = 10,
                                   const Progress& progress = {}, const std::atomic<bool>* cancel = nullptr,
                                   FoldEngine engine = FoldEngine::streamed);

}  // namespace apathy
