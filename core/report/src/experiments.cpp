#include "apathy/experiments.hpp"

#include "apathy/error.hpp"
#include "folds.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <type_traits>

namespace apathy {
namespace {

const FitMethod kMethods[] = {FitMethod::baseline, FitMethod::prop1, FitMethod::prop2};

std::vector<std::string> class_labels(const std::vector<ExpressionLabel>& expressions) {
    std::vector<std::string> labels;
    for (const auto& e : expressions)
        if (std::find(labels.begin(), labels.end(), e.emotion) == labels.end()) labels.push_back(e.emotion);
    return labels;  // expressions are ordered neutral first
}

}  // namespace

double quantile(std::vector<double> values, double q) {
    if (values.empty()) return 0;
    std::sort(values.begin(), values.end());
    const double at = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(at)), hi = std::min(values.size() - 1, lo + 1);
    return values[lo] + (at - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

ErrorSummary summarise(const std::vector<double>& errors) {
    ErrorSummary s;
    s.values = errors;
    if (errors.empty()) return s;
    double sum = 0;
    for (double e : errors) sum += e;
    s.mean = sum / static_cast<double>(errors.size());
    s.median = quantile(errors, 0.5);
    s.p90 = quantile(errors, 0.9);
    return s;
}

std::string classify_by_centroid(const Model& m, const Eigen::VectorXd& u3) {
    std::string best;
    double best_distance = std::numeric_limits<double>::infinity();
    for (const std::string& label : class_labels(m.expressions)) {
        Eigen::VectorXd centroid = Eigen::VectorXd::Zero(m.expression_rank());
        int count = 0;
        for (int j = 0; j < m.expression_count(); ++j)
            if (m.expressions[static_cast<size_t>(j)].emotion == label) centroid += m.expression_coefficients(j), ++count;
        centroid /= count;
        const double d = (u3 - centroid).norm();
        if (d < best_distance) best_distance = d, best = label;
    }
    return best;
}

double choose_neutral_threshold(const std::vector<double>& neutral, const std::vector<double>& emotion, double* accuracy) {
    if (neutral.empty() || emotion.empty()) {
        if (accuracy) *accuracy = 0;
        return kDefaultNeutralThreshold;
    }
    // The share of all readings labelled right (neutral below, the rest at or above): the star
    // rule's own accuracy, so a threshold is not bought with many weak emotions read as neutral
    // (a balanced accuracy would buy it: there are 24 other expressions to each neutral).
    std::vector<double> all = neutral;
    all.insert(all.end(), emotion.begin(), emotion.end());
    std::sort(all.begin(), all.end());
    auto right = [&](double threshold) {
        const double below = static_cast<double>(std::count_if(neutral.begin(), neutral.end(), [&](double v) { return v < threshold; }));
        const double above = static_cast<double>(std::count_if(emotion.begin(), emotion.end(), [&](double v) { return v >= threshold; }));
        return (below + above) / static_cast<double>(all.size());
    };
    // Candidates: none (0: the neutral face alone decides) and the midpoints between readings.
    double best = right(0), chosen = 0, widest = -1;
    for (size_t i = 0; i + 1 < all.size(); ++i) {
        const double gap = all[i + 1] - all[i];
        if (gap <= 0 || all[i + 1] <= 0) continue;
        const double threshold = 0.5 * (all[i] + all[i + 1]), score = right(threshold);
        if (score > best + 1e-12 || (score > best - 1e-12 && widest >= 0 && gap > widest)) best = score, chosen = threshold, widest = gap;
    }
    if (accuracy) *accuracy = best;
    return chosen;
}

std::string classify_by_star(const StarReading& reading) {
    if (reading.line < 0) throw InputError("the star rule needs emotion levels");
    return reading.clarity == Clarity::neutral ? "neutral" : reading.emotion;
}

namespace {

// The three methods' fits of one held-out shape, from its projection.
struct MethodFits {
    FitResult fit[3];
    bool done[3] = {false, false, false};
};

MethodFits fit_methods(const Model& m, const Eigen::VectorXd& projection, double energy, const FitOptions& options) {
    MethodFits out;
    // Only prop1's reading is used (the star rule); its emotion and clarity, not its strength.
    FitOptions unread = options, read = options;
    unread.reading = FitReading::none;
    read.reading = FitReading::emotion;
    for (int k = 0; k < 3; ++k) {
        if (kMethods[k] == FitMethod::prop2 && m.pursuit().axes.size() == 0) continue;
        const FitResult* prop1 = kMethods[k] == FitMethod::prop2 && out.done[1] ? &out.fit[1] : nullptr;
        out.fit[k] = fit_projected(m, projection, energy, kMethods[k], kMethods[k] == FitMethod::prop1 ? read : unread, prop1);
        out.done[k] = true;
    }
    return out;
}

std::vector<double> lambda_grid() {
    std::vector<double> grid;
    for (double exponent = -6; exponent <= 1.001; exponent += 1) grid.push_back(std::pow(10.0, exponent));
    return grid;
}

// The persons held out for lambda cross-validation: `folds` of them, evenly spread.
int lambda_fold_person(int fold, int folds, int persons) { return static_cast<int>(static_cast<long>(fold) * persons / folds); }

void check_lambda_foldable(const Dataset& labels) {
    if (labels.person_count() < 3) throw InputError("cross-validation needs at least 3 persons");
}

int lambda_fold_count(const Dataset& labels, int max_folds) { return std::min(labels.person_count(), std::max(1, max_folds)); }

// The lambda curve's folds: each of the lambda fold persons held out.
std::vector<folds::FoldRequest> lambda_requests(const Dataset& labels, int max_folds) {
    const int P = labels.person_count(), E = labels.expression_count(), count = lambda_fold_count(labels, max_folds);
    std::vector<folds::FoldRequest> requests;
    for (int f = 0; f < count; ++f) {
        const int held = lambda_fold_person(f, count, P);
        requests.push_back({folds::without_person(P, E, held), folds::columns_of_person(labels, held)});
    }
    return requests;
}

// One held-out person's lambda curve: for each lambda of the grid, the mean prop1
// expression-transfer error of its shapes (the fold's held-out columns, expression by expression)
// and the readings of its neutral and other expressions.
struct LambdaFoldErrors {
    std::vector<double> errors;
    std::vector<std::vector<double>> neutral_levels, emotion_levels;
};

LambdaFoldErrors lambda_errors(const folds::Fold& fold, const std::vector<double>& grid, FitOptions options) {
    options.reading = FitReading::emotion;  // levels_from_apathy, for the neutral threshold
    Model m = fold.model;
    const int E = static_cast<int>(fold.energies.size());
    LambdaFoldErrors out;
    for (double lambda : grid) {
        m.lambdas.person_tikhonov = m.lambdas.expression_tikhonov = lambda;
        std::vector<double> levels(static_cast<size_t>(E));
        double sum = 0;
#pragma omp parallel for reduction(+ : sum) schedule(dynamic)
        for (int e = 0; e < E; ++e) {
            const Eigen::VectorXd projection = fold.projections.col(e);
            const FitResult fit = fit_projected(m, projection, fold.energies[e], FitMethod::prop1, options);
            sum += projected_relative_error(m, projection, fold.energies[e], fit.u2, m.expression_coefficients(e));
            levels[static_cast<size_t>(e)] = fit.reading.levels_from_apathy;
        }
        out.errors.push_back(sum / E);
        out.neutral_levels.emplace_back();
        out.emotion_levels.emplace_back();
        if (!m.star().available) continue;
        for (int e = 0; e < E; ++e)
            (m.expressions[static_cast<size_t>(e)].is_neutral() ? out.neutral_levels : out.emotion_levels)
                .back()
                .push_back(levels[static_cast<size_t>(e)]);
    }
    return out;
}

// Adds one fold's curve to the run's (the errors averaged over the folds, the readings pooled).
void add_lambda_fold(LambdaCurve& curve, const LambdaFoldErrors& fold) {
    curve.neutral_levels.resize(curve.grid.size());
    curve.emotion_levels.resize(curve.grid.size());
    for (size_t g = 0; g < fold.errors.size(); ++g) {
        curve.error[g] += fold.errors[g] / curve.folds;
        curve.neutral_levels[g].insert(curve.neutral_levels[g].end(), fold.neutral_levels[g].begin(), fold.neutral_levels[g].end());
        curve.emotion_levels[g].insert(curve.emotion_levels[g].end(), fold.emotion_levels[g].begin(), fold.emotion_levels[g].end());
    }
}

void finish_lambda_curve(LambdaCurve& curve) {
    const size_t best = static_cast<size_t>(std::min_element(curve.error.begin(), curve.error.end()) - curve.error.begin());
    curve.best = curve.grid[best];
    if (best < curve.neutral_levels.size() && !curve.neutral_levels[best].empty() && !curve.emotion_levels[best].empty())
        curve.neutral_threshold = choose_neutral_threshold(curve.neutral_levels[best], curve.emotion_levels[best], &curve.neutral_accuracy);
}

// One fold's results: per method (baseline, prop1, prop2) the fit and transfer error of each
// held-out shape, the four rules' labels, and the lambda curve's errors for a lambda fold.
struct FoldOutcome {
    std::vector<std::vector<double>> fit, transfer;
    std::vector<std::vector<char>> done;
    std::vector<std::vector<std::string>> predicted;
    // The star rule's reading of each held-out shape: its nearest line's emotion ("" without a star) and
    // its distance from apathy in levels.
    std::vector<std::string> star_emotion;
    std::vector<double> star_levels;
    LambdaFoldErrors lambda_errors;
};

enum class HeldOut { person, expression };

FoldOutcome fit_held_out(const folds::Fold& fold, HeldOut held, bool classify, const FitOptions& options) {
    const Model& m = fold.model;
    const int shapes = static_cast<int>(fold.energies.size());
    FoldOutcome out;
    out.fit.assign(3, std::vector<double>(static_cast<size_t>(shapes)));
    out.transfer = out.fit;
    out.done.assign(3, std::vector<char>(static_cast<size_t>(shapes), 0));
    out.predicted.assign(4, std::vector<std::string>(static_cast<size_t>(shapes)));
    out.star_emotion.assign(static_cast<size_t>(shapes), "");
    out.star_levels.assign(static_cast<size_t>(shapes), 0.0);
#pragma omp parallel for schedule(dynamic)
    for (int i = 0; i < shapes; ++i) {
        const Eigen::VectorXd projection = fold.projections.col(i);
        const double energy = fold.energies[i];
        const MethodFits fits = fit_methods(m, projection, energy, options);
        for (int k = 0; k < 3; ++k) {
            if (!fits.done[k]) continue;
            const FitResult& fit = fits.fit[k];
            out.done[static_cast<size_t>(k)][static_cast<size_t>(i)] = 1;
            out.fit[static_cast<size_t>(k)][static_cast<size_t>(i)] = fit.relative_error;
            // (c) a held-out person: its estimated u2 with the true u3 of expression i; (b) a held-out
            // expression: person i's true u2 with the estimated u3.
            out.transfer[static_cast<size_t>(k)][static_cast<size_t>(i)] =
                held == HeldOut::person ? projected_relative_error(m, projection, energy, fit.u2, m.expression_coefficients(i))
                                        : projected_relative_error(m, projection, energy, m.person_coefficients(i), fit.u3);
            if (classify) out.predicted[static_cast<size_t>(k)][static_cast<size_t>(i)] = classify_by_centroid(m, fit.u3);
        }
        if (classify && m.star().available) {  // labelled once every fold is in (the neutral threshold is cross-validated)
            out.star_emotion[static_cast<size_t>(i)] = fits.fit[1].reading.emotion;
            // A face nearer the neutral face than any line reads as neutral at any threshold.
            out.star_levels[static_cast<size_t>(i)] = fits.fit[1].reading.nearer_neutral ? -1.0 : fits.fit[1].reading.levels_from_apathy;
        }
    }
    return out;
}

// Appends a fold's errors (one vector per method) to the run's, method by method.
void append(std::map<std::string, std::vector<double>>& all, const std::vector<std::vector<double>>& fold,
            const std::vector<std::vector<char>>& done) {
    for (int k = 0; k < 3; ++k)
        for (size_t i = 0; i < fold[static_cast<size_t>(k)].size(); ++i)
            if (done[static_cast<size_t>(k)][i]) all[fit_method_name(kMethods[k])].push_back(fold[static_cast<size_t>(k)][i]);
}

// The folds' outcomes gathered into the evaluation's figures: errors per method, and the
// confusion of each classification rule.
class EvaluationTally {
public:
    explicit EvaluationTally(const Dataset& labels) : labels_(labels), class_labels_(class_labels(labels.expressions)) {
        for (const auto& rule : kRules) {
            classes_[rule].labels = class_labels_;
            classes_[rule].confusion.assign(class_labels_.size(), std::vector<int>(class_labels_.size(), 0));
        }
    }

    // A held-out person: its fit errors, expression-transfer errors and the expressions it was read as.
    void add_person_fold(const FoldOutcome& out, bool transfer, bool classify) {
        append(fit_errors_, out.fit, out.done);
        if (transfer) append(expression_errors_, out.transfer, out.done);
        if (!classify) return;
        for (size_t r = 0; r + 1 < kRules.size(); ++r)
            for (size_t e = 0; e < labels_.expressions.size(); ++e)
                if (!out.predicted[r][e].empty())
                    ++classes_[kRules[r]].confusion[label_index(labels_.expressions[e].emotion)][label_index(out.predicted[r][e])];
        star_readings_.push_back({out.star_emotion, out.star_levels});
    }
    // A held-out expression: its fit errors and person-transfer errors.
    void add_expression_fold(const FoldOutcome& out) {
        append(fit_errors_, out.fit, out.done);
        append(person_errors_, out.transfer, out.done);
    }

    // The star rule: each held-out person's shapes read as neutral below the threshold that best
    // separates the other held-out persons' neutral readings from their other expressions
    // (leave one person out once more, so no threshold has seen the person it labels).
    void label_by_star(Evaluation& out) {
        const size_t persons = star_readings_.size();
        if (persons == 0 || !any_star()) return;
        auto levels_of = [&](size_t skip, bool neutral) {
            std::vector<double> values;
            for (size_t p = 0; p < persons; ++p)
                if (p != skip)
                    for (size_t e = 0; e < labels_.expressions.size(); ++e)
                        if (labels_.expressions[e].is_neutral() == neutral && !star_readings_[p].first[e].empty())
                            values.push_back(star_readings_[p].second[e]);
            return values;
        };
        Classification& c = classes_[kRules.back()];
        for (size_t p = 0; p < persons; ++p) {
            const std::vector<double> neutral = levels_of(p, true), other = levels_of(p, false);
            const double threshold = neutral.empty() ? kDefaultNeutralThreshold : choose_neutral_threshold(neutral, other);
            for (size_t e = 0; e < labels_.expressions.size(); ++e) {
                const std::string& emotion = star_readings_[p].first[e];
                if (emotion.empty()) continue;
                const std::string label = star_readings_[p].second[e] < threshold ? "neutral" : emotion;
                ++c.confusion[label_index(labels_.expressions[e].emotion)][label_index(label)];
            }
        }
        const std::vector<double> neutral = levels_of(persons, true), other = levels_of(persons, false);
        if (!neutral.empty()) out.neutral_threshold = choose_neutral_threshold(neutral, other, &out.neutral_accuracy);
    }

    void write_to(Evaluation& out, bool transfer, bool classify) {
        if (classify) label_by_star(out);
        if (transfer)
            for (const auto& [name, errors] : fit_errors_)
                out.transfer[name] = {summarise(errors), summarise(person_errors_[name]), summarise(expression_errors_[name])};
        if (classify)
            for (auto& [rule, c] : classes_) {
                int correct = 0, total = 0;
                for (size_t i = 0; i < c.confusion.size(); ++i)
                    for (size_t j = 0; j < c.confusion.size(); ++j) total += c.confusion[i][j], correct += i == j ? c.confusion[i][j] : 0;
                if (total == 0) continue;
                c.accuracy = static_cast<double>(correct) / total;
                out.classification[rule] = c;
            }
    }

private:
    // FoldOutcome::predicted's rows: the three fits' centroid readings, then prop1's star reading.
    inline static const std::vector<std::string> kRules = {"baseline", "prop1", "prop2", "apathy_angular"};

    size_t label_index(const std::string& l) const {
        return static_cast<size_t>(std::find(class_labels_.begin(), class_labels_.end(), l) - class_labels_.begin());
    }

    bool any_star() const {
        for (const auto& [emotions, levels] : star_readings_)
            for (const std::string& e : emotions)
                if (!e.empty()) return true;
        return false;
    }

    const Dataset& labels_;
    const std::vector<std::string> class_labels_;
    std::vector<std::pair<std::vector<std::string>, std::vector<double>>> star_readings_;  // per held-out person
    std::map<std::string, std::vector<double>> fit_errors_, person_errors_, expression_errors_;
    std::map<std::string, Classification> classes_;
};

Evaluation evaluate_folds(const Dataset& labels, const folds::FoldMaker& maker, const EvaluationOptions& o) {
    const int P = labels.person_count(), E = labels.expression_count();
    LambdaCurve curve;
    if (o.lambda) {
        curve.grid = lambda_grid();
        curve.error.assign(curve.grid.size(), 0.0);
        curve.folds = lambda_fold_count(labels, o.lambda_folds);
    }
    std::vector<char> is_lambda_fold(static_cast<size_t>(P), 0);
    for (int f = 0; f < curve.folds; ++f) is_lambda_fold[static_cast<size_t>(lambda_fold_person(f, curve.folds, P))] = 1;

    EvaluationTally tally(labels);
    if (o.transfer || o.classify)  // leave one person out: expression transfer, classification
        folds::for_each_fold<FoldOutcome>(
            P, maker.parallel, "leave-one-person-out", o.progress, o.cancel,
            [&](int p) {
                const folds::Fold fold = maker.make(folds::without_person(P, E, p), folds::columns_of_person(labels, p));
                FoldOutcome out = fit_held_out(fold, HeldOut::person, o.classify, o.fit);
                if (o.lambda && is_lambda_fold[static_cast<size_t>(p)]) out.lambda_errors = lambda_errors(fold, curve.grid, o.fit);
                return out;
            },
            [&](int, FoldOutcome& out) {
                tally.add_person_fold(out, o.transfer, o.classify);
                if (!out.lambda_errors.errors.empty()) add_lambda_fold(curve, out.lambda_errors);
            });
    if (o.transfer)  // leave one expression out: person transfer
        folds::for_each_fold<FoldOutcome>(
            E, maker.parallel, "leave-one-expression-out", o.progress, o.cancel,
            [&](int e) {
                return fit_held_out(maker.make(folds::without_expression(P, E, e), folds::columns_of_expression(labels, e)),
                                    HeldOut::expression, false, o.fit);
            },
            [&](int, FoldOutcome& out) { tally.add_expression_fold(out); });
    if (o.progress) o.progress("done", 1, 1);

    Evaluation out;
    if (o.lambda) {
        finish_lambda_curve(curve);
        out.lambda = curve;
    }
    tally.write_to(out, o.transfer, o.classify);
    return out;
}

LambdaCurve lambda_curve(const Dataset& labels, const folds::FoldMaker& maker, int max_folds, const Progress& progress,
                         const std::atomic<bool>* cancel) {
    check_lambda_foldable(labels);
    const std::vector<folds::FoldRequest> requests = lambda_requests(labels, max_folds);  // what the streamed maker made
    LambdaCurve curve;
    curve.grid = lambda_grid();
    curve.error.assign(curve.grid.size(), 0.0);
    curve.folds = static_cast<int>(requests.size());
    folds::for_each_fold<LambdaFoldErrors>(
        curve.folds, maker.parallel, "lambda cross-validation", progress, cancel,
        [&](int f) {
            const folds::FoldRequest& request = requests[static_cast<size_t>(f)];
            return lambda_errors(maker.make(request.spec, request.held), curve.grid, FitOptions{});
        },
        [&](int, LambdaFoldErrors& errors) { add_lambda_fold(curve, errors); });
    if (progress) progress("done", 1, 1);
    finish_lambda_curve(curve);
    return curve;
}

void check_evaluable(const Dataset& labels) {
    if (labels.person_count() < 3 || labels.expression_count() < 3)
        throw InputError("evaluation needs at least 3 persons and 3 expressions");
}

}  // namespace

namespace {

// The folds an evaluation asks its maker for: leave-one-person-out for classification and
// transfer, leave-one-expression-out for transfer, or only the lambda folds.
std::vector<folds::FoldRequest> evaluation_requests(const Dataset& labels, const EvaluationOptions& o) {
    const int P = labels.person_count(), E = labels.expression_count();
    std::vector<folds::FoldRequest> requests;
    if (o.lambda && !o.transfer && !o.classify) return lambda_requests(labels, o.lambda_folds);
    if (o.transfer || o.classify)
        for (int p = 0; p < P; ++p) requests.push_back({folds::without_person(P, E, p), folds::columns_of_person(labels, p)});
    if (o.transfer)
        for (int e = 0; e < E; ++e) requests.push_back({folds::without_expression(P, E, e), folds::columns_of_expression(labels, e)});
    return requests;
}

// Both kinds of data: the ranks first (when asked, from the Gram matrix the folds then share),
// then the experiments at those ranks.
template <typename Data>
Evaluation evaluate_any(const Data& data, const Dataset& labels, EvaluationOptions o) {
    check_evaluable(labels);
    std::shared_ptr<folds::ShapeGram> gram;
    std::optional<RankSelection> ranks;
    if (o.ranks && labels.person_count() >= 4 && labels.expression_count() >= 4) {  // else as train does: energy
        gram = std::make_shared<folds::ShapeGram>(folds::shape_gram(data));
        ranks = folds::cross_validate_ranks(*gram, o.train, {}, o.progress, o.cancel);
        o.train.ranks.person_rank = ranks->person_rank;
        o.train.ranks.expression_rank = ranks->expression_rank;
    }
    std::shared_ptr<Dataset> dense;  // the direct engine's formed shapes of factored data, for the run
    folds::FoldMaker maker;
    const std::vector<folds::FoldRequest> requests = evaluation_requests(labels, o);
    if (gram && o.engine == FoldEngine::gram)
        maker = folds::gram_fold_maker(gram, o.train);
    else if constexpr (std::is_same_v<Data, FactoredDataset>)
        maker = folds::fold_maker(data, o.train, o.engine, requests, dense);
    else
        maker = folds::fold_maker(data, o.train, o.engine, requests);
    Evaluation out;
    if (o.lambda && !o.transfer && !o.classify)
        out.lambda = lambda_curve(labels, maker, o.lambda_folds, o.progress, o.cancel);
    else
        out = evaluate_folds(labels, maker, o);
    out.ranks = ranks;
    return out;
}

}  // namespace

Evaluation evaluate(const Dataset& data, const EvaluationOptions& o) {
    validate_dataset(data, "dataset");
    return evaluate_any(data, data, o);
}

Evaluation evaluate(const FactoredDataset& data, const EvaluationOptions& o) {
    validate_dataset(data, "dataset");
    return evaluate_any(data, data.labels, o);
}

namespace folds {
LambdaCurve cross_validate_lambdas(const ShapeGram& shapes, const TrainOptions& train, int max_folds, const Progress& progress,
                                   const std::atomic<bool>* cancel) {
    // The caller owns the Gram matrix for the call: a non-owning pointer to it.
    const std::shared_ptr<const ShapeGram> borrowed(std::shared_ptr<const ShapeGram>{}, &shapes);
    return lambda_curve(shapes.labels, gram_fold_maker(borrowed, train), max_folds, progress, cancel);
}
}  // namespace folds

LambdaCurve cross_validate_lambdas(const Dataset& data, const TrainOptions& train, int max_folds, const Progress& progress,
                                   const std::atomic<bool>* cancel, FoldEngine engine) {
    validate_dataset(data, "dataset");
    check_lambda_foldable(data);
    return lambda_curve(data, folds::fold_maker(data, train, engine, lambda_requests(data, max_folds)), max_folds, progress, cancel);
}

LambdaCurve cross_validate_lambdas(const FactoredDataset& data, const TrainOptions& train, int max_folds, const Progress& progress,
                                   const std::atomic<bool>* cancel, FoldEngine engine) {
    validate_dataset(data, "dataset");
    check_lambda_foldable(data.labels);
    std::shared_ptr<Dataset> dense;
    return lambda_curve(data.labels, folds::fold_maker(data, train, engine, lambda_requests(data.labels, max_folds), dense), max_folds,
                        progress, cancel);
}

}  // namespace apathy
