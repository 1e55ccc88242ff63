#include "apathy/rank_selection.hpp"
#include "apathy/model_kernels.hpp"

#include "apathy/error.hpp"
#include "folds.hpp"
#include "mode_statistics.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <set>
#include <type_traits>

namespace apathy {
namespace {

// `count` of `total` indices, evenly spread (all when count >= total).
std::vector<int> spread(int count, int total) {
    std::vector<int> out;
    const int n = std::min(count, total);
    for (int i = 0; i < n; ++i) out.push_back(static_cast<int>(static_cast<long>(i) * total / n));
    return out;
}

// Eigenvectors of a symmetric matrix, by descending eigenvalue.
void descending_eigen(const Eigen::MatrixXd& gram, Eigen::VectorXd& values, Eigen::MatrixXd& vectors) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(gram);
    if (solver.info() != Eigen::Success) throw Error("rank choice: eigen-decomposition did not converge");
    values = solver.eigenvalues().reverse();
    vectors = solver.eigenvectors().rowwise().reverse();
}

// ---- L2: the person rank that keeps every training person ----

// For each L, the worst training person's reconstruction error at person rank L (RMS over its
// shapes, relative to that person's own expression variation: its shapes about their mean), and
// whether the modes beyond L are a flat noise floor.
struct PersonRanks {
    std::vector<double> worst;  // worst[L], L = 0..P
    std::vector<int> worst_person;
    std::vector<char> noise_floor;
};

PersonRanks person_ranks(const folds::ModeStatistics& s) {
    const int P = s.persons, E = s.expressions;
    Eigen::VectorXd values;
    Eigen::MatrixXd vectors;
    descending_eigen(s.person_gram, values, vectors);
    values = values.cwiseMax(0.0);
    // Person i's squared error at rank L is sum_{k >= L} lambda_k V_ik^2 (the modes left out).
    Eigen::MatrixXd left_out = Eigen::MatrixXd::Zero(P, P + 1);
    for (int k = P - 1; k >= 0; --k) left_out.col(k) = left_out.col(k + 1) + values[k] * vectors.col(k).cwiseAbs2();
    Eigen::VectorXd variation(P);
    const Eigen::VectorXd ones = Eigen::VectorXd::Ones(E);
    for (int p = 0; p < P; ++p) {
        const Eigen::MatrixXd& A = s.person_expression_grams[static_cast<size_t>(p)];
        variation[p] = std::max(A.trace() - ones.dot(A * ones) / E, 1e-300);
    }
    PersonRanks out;
    for (int L = 0; L <= P; ++L) {
        Eigen::Index worst = 0;
        out.worst.push_back(std::sqrt((left_out.col(L).array() / variation.array()).maxCoeff(&worst)));
        out.worst_person.push_back(static_cast<int>(worst));
        // Noise spread over every mode leaves a flat tail of eigenvalues; identity modes decay.
        const int tail = P - L;
        const double mean_tail = tail > 0 ? values.tail(tail).mean() : 0;
        out.noise_floor.push_back(tail >= 3 && mean_tail > 0 && values[L] <= 1.25 * mean_tail);
    }
    return out;
}

// ---- L3: the expression rank the star needs ----

struct StarFigures {
    double transfer = 0;  // (s): held-out expressions predicted by the fold's star, over their distance from neutral
    double spread = 0;    // the point of apathy's spread over leave-one-person-out folds, same units
};

// The folds' stars are fitted to 1e-9 of their objective, not 1e-13: the scores compare L3s whose
// figures differ by per cents, and the sweeps to 1e-13 made the rule cost four trainings.
constexpr double kScoringTolerance = 1e-9;

// The star of an expression basis (E x L3) and its apathy as weights over the expressions.
Eigen::VectorXd apathy_weights(const Eigen::MatrixXd& basis, const std::vector<ExpressionLabel>& labels,
                               StarStructure* star_out = nullptr) {
    StarStructure star = fit_pencil_of_lines(basis, labels, kScoringTolerance);
    if (!star.available) return Eigen::VectorXd::Zero(basis.rows());
    Eigen::VectorXd q = basis * star.apathy;
    if (star_out) *star_out = std::move(star);
    return q;
}

class StarScorer {
public:
    StarScorer(const folds::ModeStatistics& s, const std::vector<ExpressionLabel>& labels, const RankSearch& search)
        : s_(s), labels_(labels) {
        const int E = s.expressions;
        int neutral = -1, scaled = 0;
        for (int e = 0; e < E; ++e)
            if (labels[static_cast<size_t>(e)].is_neutral()) neutral = e;
        // The distances the figures are relative to: each emotional expression's from neutral
        // (from the mean expression without a neutral), summed over the persons.
        std::map<std::string, int> levels;
        for (const auto& l : labels)
            if (!l.is_neutral()) ++levels[l.emotion];
        for (int e = 0; e < E; ++e) {
            if (labels[static_cast<size_t>(e)].is_neutral()) continue;
            Eigen::VectorXd d = -Eigen::VectorXd::Constant(E, neutral >= 0 ? 0.0 : 1.0 / E);
            if (neutral >= 0) d[neutral] = -1;
            d[e] += 1;
            const double size = d.dot(s.expression_gram * d);
            scale_ += size;
            ++scaled;
            // A level can be held out when its line keeps two levels without it.
            if (levels[labels[static_cast<size_t>(e)].emotion] >= 3) held_.push_back(e);
        }
        scale_ = std::max(scale_ / std::max(1, scaled), 1e-300);
        Eigen::VectorXd values;
        descending_eigen(s.expression_gram, values, all_basis_);
        for (int e : held_) {
            Eigen::VectorXd v;
            Eigen::MatrixXd basis;
            descending_eigen(folds::expression_gram_without_expression(s, e), v, basis);
            expression_fold_bases_.push_back(std::move(basis));
        }
        for (int p : spread(search.stability_folds, s.persons)) {
            Eigen::VectorXd v;
            Eigen::MatrixXd basis;
            descending_eigen(folds::expression_gram_without_person(s, p), v, basis);
            person_fold_bases_.push_back(std::move(basis));
        }
    }

    StarFigures figures(int L3) const {
        StarFigures out;
        const int E = s_.expressions;
        // (s) by leave-one-expression-out.
        double error = 0, size = 0;
        std::vector<double> errors(held_.size(), 0.0), sizes(held_.size(), 0.0);
#pragma omp parallel for schedule(dynamic)
        for (int h = 0; h < static_cast<int>(held_.size()); ++h) {
            const int e = held_[static_cast<size_t>(h)];
            std::vector<ExpressionLabel> labels;
            for (int k = 0; k < E; ++k)
                if (k != e) labels.push_back(labels_[static_cast<size_t>(k)]);
            const Eigen::MatrixXd basis = expression_fold_bases_[static_cast<size_t>(h)].leftCols(L3);
            StarStructure star;
            apathy_weights(basis, labels, &star);
            const ExpressionLabel& truth = labels_[static_cast<size_t>(e)];
            const int line = star.available ? star.line_of(truth.emotion) : -1;
            if (line < 0) continue;
            errors[static_cast<size_t>(h)] = folds::held_expression_error(s_, e, basis * star.point(line, truth.level));
            sizes[static_cast<size_t>(h)] = 1;
        }
        for (size_t h = 0; h < held_.size(); ++h) error += errors[h], size += sizes[h];
        out.transfer = size > 0 ? std::sqrt(error / size / scale_) : 0;
        // The spread of apathy over leave-one-person-out folds, in the shapes (summed over persons).
        const Eigen::VectorXd reference = apathy_weights(all_basis_.leftCols(L3), labels_);
        std::vector<double> spreads(person_fold_bases_.size(), 0.0);
#pragma omp parallel for schedule(dynamic)
        for (int f = 0; f < static_cast<int>(person_fold_bases_.size()); ++f) {
            const Eigen::VectorXd d = apathy_weights(person_fold_bases_[static_cast<size_t>(f)].leftCols(L3), labels_) - reference;
            spreads[static_cast<size_t>(f)] = d.dot(s_.expression_gram * d);
        }
        double total = 0;
        for (double v : spreads) total += v;
        out.spread = spreads.empty() ? 0 : std::sqrt(total / static_cast<double>(spreads.size()) / scale_);
        return out;
    }

private:
    const folds::ModeStatistics& s_;
    const std::vector<ExpressionLabel>& labels_;
    double scale_ = 0;
    std::vector<int> held_;
    Eigen::MatrixXd all_basis_;
    std::vector<Eigen::MatrixXd> expression_fold_bases_, person_fold_bases_;
};

bool has_star(const std::vector<ExpressionLabel>& expressions) {
    std::map<std::string, std::set<int>> levels;
    for (const auto& e : expressions)
        if (!e.is_neutral()) levels[e.emotion].insert(e.level);
    for (const auto& [emotion, found] : levels)
        if (found.size() >= 3) return true;
    return false;
}

std::string summary_of(const RankSelection& s, const PersonRanks& persons, const std::vector<std::string>& names, const RankSearch& search,
                       bool floor, bool star) {
    char person_part[240], expression_part[320];
    const int L2 = s.person_rank;
    const double worst = persons.worst[static_cast<size_t>(L2)];
    const char* worst_name = names[static_cast<size_t>(persons.worst_person[static_cast<size_t>(L2)])].c_str();
    if (floor)
        std::snprintf(person_part, sizeof person_part,
                      "L2 = %d: the person modes beyond it are a flat noise floor (every training person kept to %.1f%% of their own "
                      "expression variation, the worst %s)",
                      L2, 100 * worst, worst_name);
    else if (worst > search.person_tolerance)
        std::snprintf(person_part, sizeof person_part,
                      "L2 = %d: every person mode a leave-one-person-out fold can keep, and still short of keeping every training "
                      "person to %.0f%% of their own expression variation (the worst, %s, %.1f%%)",
                      L2, 100 * search.person_tolerance, worst_name, 100 * worst);
    else
        std::snprintf(person_part, sizeof person_part,
                      "L2 = %d: the smallest person rank that keeps every training person to within %.0f%% of their own expression "
                      "variation (the worst, %s, %.1f%%)",
                      L2, 100 * search.person_tolerance, worst_name, 100 * worst);
    if (star)
        std::snprintf(expression_part, sizeof expression_part,
                      "L3 = %d: the smallest expression rank within %.0f%% of the least star score (held-out levels predicted by the "
                      "star %.3f + apathy's spread over %d leave-one-person-out folds %.3f; the least %.3f at L3 = %d)",
                      s.expression_rank, 100 * search.tolerance, s.chosen.star_transfer, s.person_folds, s.chosen.apathy_spread,
                      s.best.score, s.best.expression_rank);
    else
        std::snprintf(expression_part, sizeof expression_part,
                      "L3 = %d by the energy rule (no emotion has three levels, so no star to score)", s.expression_rank);
    return std::string(person_part) + "; " + expression_part;
}

// The rule on a cohort's statistics.
RankSelection choose_ranks(const folds::ModeStatistics& stats, const Dataset& labels, const RankSearch& search) {
    const int P = labels.person_count(), E = labels.expression_count();
    RankSelection out;
    out.reason.rule = "cv";

    const PersonRanks persons = person_ranks(stats);
    int L2 = P - 1;  // the most a leave-one-person-out fold can keep
    bool floor = false;
    for (int L = 1; L < P; ++L)
        if (persons.worst[static_cast<size_t>(L)] <= search.person_tolerance || persons.noise_floor[static_cast<size_t>(L)]) {
            L2 = L;
            floor = persons.worst[static_cast<size_t>(L)] > search.person_tolerance;
            break;
        }
    out.person_rank = L2;

    const bool star = has_star(labels.expressions);
    const int max_expression = std::max(2, std::min(search.max_expression_rank, E - 2));
    if (star) {
        const StarScorer scorer(stats, labels.expressions, search);
        for (int L3 = 2; L3 <= max_expression; ++L3) {
            const StarFigures f = scorer.figures(L3);
            RankScore score;
            score.person_rank = L2;
            score.expression_rank = L3;
            score.star_transfer = f.transfer;
            score.apathy_spread = f.spread;
            score.score = f.transfer + f.spread;
            out.reason.scores.push_back(score);
        }
        out.best = *std::min_element(out.reason.scores.begin(), out.reason.scores.end(),
                                     [](const RankScore& a, const RankScore& b) { return a.score < b.score; });
        for (const RankScore& s : out.reason.scores)  // ascending L3: the first within tolerance
            if (s.score <= out.best.score * (1 + search.tolerance)) {
                out.chosen = s;
                break;
            }
        out.expression_rank = out.chosen.expression_rank;
    } else {
        Eigen::VectorXd values;
        Eigen::MatrixXd vectors;
        descending_eigen(stats.expression_gram, values, vectors);
        RankChoice energy = training_ranks(labels.expressions, RankChoice{});
        out.expression_rank = std::min(std::max(1, rank_for_energy(values, energy.expression_energy)), std::max(1, E - 1));
        if (energy.expression_rank_cap > 0) out.expression_rank = std::min(out.expression_rank, energy.expression_rank_cap);
    }
    // Each person rank's worst reproduction, at the chosen L3, for the record and the figure.
    for (int L = 1; L < P; ++L) {
        RankScore score;
        score.person_rank = L;
        score.expression_rank = out.expression_rank;
        score.person_residual = persons.worst[static_cast<size_t>(L)];
        out.reason.scores.push_back(score);
    }
    out.person_folds = star ? std::min(search.stability_folds, P) : 0;
    out.expression_folds = star ? static_cast<int>(std::count_if(labels.expressions.begin(), labels.expressions.end(),
                                                                 [](const ExpressionLabel& l) { return !l.is_neutral(); }))
                                : 0;
    out.reason.summary = summary_of(out, persons, labels.persons, search, floor, star);
    return out;
}

void check_rankable(const Dataset& labels) {
    if (labels.person_count() < 4 || labels.expression_count() < 4)
        throw InputError("rank cross-validation needs at least 4 persons and 4 expressions");
}

}  // namespace

namespace folds {

RankSelection cross_validate_ranks(const ShapeGram& shapes, const TrainOptions&, const RankSearch& search, const Progress& progress,
                                   const std::atomic<bool>* cancel) {
    check_rankable(shapes.labels);
    if (cancel && cancel->load()) throw Error("cancelled");
    if (progress) progress("choosing ranks", 0, 1);
    return choose_ranks(mode_statistics(shapes), shapes.labels, search);
}

}  // namespace folds

namespace {

template <typename Data>
CrossValidatedTraining cross_validated(const Data& data, TrainOptions options, CrossValidate what, const Progress& progress,
                                       const std::atomic<bool>* cancel) {
    bool ranks = what == CrossValidate::ranks || what == CrossValidate::ranks_and_lambdas;
    const bool lambdas = what == CrossValidate::lambdas || what == CrossValidate::ranks_and_lambdas;
    CrossValidatedTraining out;
    // Too small a cohort to hold persons or expressions out: the energy rule, saying why.
    const Dataset& labels = [&]() -> const Dataset& {
        if constexpr (std::is_same_v<Data, FactoredDataset>)
            return data.labels;
        else
            return data;
    }();
    const bool too_small = labels.person_count() < 4 || labels.expression_count() < 4, wanted = ranks;
    ranks = ranks && !too_small;
    // The rank rule reads the cohort's mode statistics (one pass); the lambdas stream their ten folds.
    if (ranks) {
        if (cancel && cancel->load()) throw Error("cancelled");
        if (progress) progress("choosing ranks", 0, 1);
        out.ranks = choose_ranks(folds::mode_statistics(data), labels, RankSearch{});
        options.ranks.person_rank = out.ranks->person_rank;
        options.ranks.expression_rank = out.ranks->expression_rank;
    }
    if (lambdas) {
        out.lambdas = cross_validate_lambdas(data, options, 10, progress, cancel, FoldEngine::streamed);
        options.lambdas.person_tikhonov = options.lambdas.expression_tikhonov = out.lambdas->best;
        options.neutral_threshold = out.lambdas->neutral_threshold;
    }
    out.model = train_model(data, options);
    if (out.ranks) out.model.rank_reason = out.ranks->reason;
    if (wanted && too_small) out.model.rank_reason.summary += " (ranks are cross-validated from 4 persons and 4 expressions on)";
    return out;
}

}  // namespace

CrossValidatedTraining train_cross_validated(const Dataset& data, const TrainOptions& options, CrossValidate what, const Progress& progress,
                                             const std::atomic<bool>* cancel) {
    validate_dataset(data, "dataset");
    return cross_validated(data, options, what, progress, cancel);
}

CrossValidatedTraining train_cross_validated(const FactoredDataset& data, const TrainOptions& options, CrossValidate what,
                                             const Progress& progress, const std::atomic<bool>* cancel) {
    validate_dataset(data, "dataset");
    return cross_validated(data, options, what, progress, cancel);
}

RankSelection cross_validate_ranks(const Dataset& data, const TrainOptions&, const RankSearch& search, const Progress& progress,
                                   const std::atomic<bool>* cancel) {
    validate_dataset(data, "dataset");
    check_rankable(data);
    if (cancel && cancel->load()) throw Error("cancelled");
    if (progress) progress("choosing ranks", 0, 1);
    return choose_ranks(folds::mode_statistics(data), data, search);
}

RankSelection cross_validate_ranks(const FactoredDataset& data, const TrainOptions&, const RankSearch& search, const Progress& progress,
                                   const std::atomic<bool>* cancel) {
    validate_dataset(data, "dataset");
    check_rankable(data.labels);
    if (cancel && cancel->load()) throw Error("cancelled");
    if (progress) progress("choosing ranks", 0, 1);
    return choose_ranks(folds::mode_statistics(data), data.labels, search);
}

}  // namespace apathy
