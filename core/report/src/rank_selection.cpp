#include "apathy/rank_selection.hpp"

#include "apathy/error.hpp"
#include "apathy/fit.hpp"
#include "folds.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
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

std::vector<int> person_rank_grid(int max_rank) {
    std::vector<int> grid;
    for (int r : {1, 2, 3, 4, 5, 6, 8, 10, 12, 15, 18, 21, 25, 30, 35, 40, 45, 50, 60, 70, 80})
        if (r <= max_rank) grid.push_back(r);
    return grid;
}

// The grid value nearest to `rank`.
int nearest(const std::vector<int>& grid, int rank) {
    return *std::min_element(grid.begin(), grid.end(), [rank](int a, int b) { return std::abs(a - rank) < std::abs(b - rank); });
}

// What the folds contribute to one pair's score: sums and counts, so folds merge in any order.
struct Tally {
    double expression_transfer = 0, person_transfer = 0;
    double star_transfer = 0;
    int expression_shapes = 0, person_shapes = 0, star_shapes = 0, centroid_wrong = 0, star_wrong = 0, classified = 0;
};

struct FoldSet {
    std::vector<folds::Fold> person_folds, expression_folds;  // at the largest ranks searched
    std::vector<int> held_persons, fitted_persons;
};

class RankScorer {
public:
    RankScorer(const folds::ShapeGram& shapes, const FoldSet& set, bool classify, bool star, const Progress& progress,
               const std::atomic<bool>* cancel)
        : shapes_(shapes), set_(set), classify_(classify), star_(star), progress_(progress), cancel_(cancel) {}

    const RankScore& score(int L2, int L3) {
        const auto key = std::make_pair(L2, L3);
        if (const auto it = scores_.find(key); it != scores_.end()) return it->second;
        const Dataset& labels = shapes_.labels;
        const int person_count = static_cast<int>(set_.person_folds.size());
        const int total = person_count + static_cast<int>(set_.expression_folds.size());
        Tally tally;
        folds::for_each_fold<Tally>(
            total, true, "rank cross-validation " + std::to_string(L2) + " x " + std::to_string(L3), {}, cancel_,
            [&](int f) {
                Tally t;
                const bool by_person = f < person_count;
                const folds::Fold fold = folds::truncate_fold(
                    by_person ? set_.person_folds[static_cast<size_t>(f)] : set_.expression_folds[static_cast<size_t>(f - person_count)],
                    L2, L3,
                    /*pursuit=*/false);
                const Model& m = fold.model;
                for (Eigen::Index i = 0; i < fold.energies.size(); ++i) {
                    const Eigen::VectorXd projection = fold.projections.col(i);
                    const FitResult fit = fit_projected(m, projection, fold.energies[i], FitMethod::prop1, fit_options_);
                    if (by_person) {  // held-out person, expression i
                        t.expression_transfer += projected_relative_error(m, projection, fold.energies[i], fit.u2,
                                                                          m.expression_coefficients(static_cast<int>(i)));
                        ++t.expression_shapes;
                        if (classify_) {
                            const std::string& truth = labels.expressions[static_cast<size_t>(i)].emotion;
                            t.centroid_wrong += classify_by_centroid(m, fit.u3) != truth;
                            if (star_) t.star_wrong += !m.star.available || classify_by_star(m, fit.u3) != truth;
                            ++t.classified;
                        }
                    } else {  // held-out expression, fitted person i
                        const int person = set_.fitted_persons[static_cast<size_t>(i)];
                        t.person_transfer +=
                            projected_relative_error(m, projection, fold.energies[i], m.person_coefficients(person), fit.u3);
                        ++t.person_shapes;
                        const ExpressionLabel& held = labels.expressions[static_cast<size_t>(f - person_count)];
                        const int line = m.star.available ? m.star.line_of(held.emotion) : -1;
                        if (star_ && line >= 0) {
                            const Eigen::VectorXd predicted = m.star.point(line, held.level);
                            t.star_transfer +=
                                projected_relative_error(m, projection, fold.energies[i], m.person_coefficients(person), predicted);
                            ++t.star_shapes;
                        }
                    }
                }
                return t;
            },
            [&](int, Tally& t) {
                tally.expression_transfer += t.expression_transfer, tally.person_transfer += t.person_transfer;
                tally.expression_shapes += t.expression_shapes, tally.person_shapes += t.person_shapes;
                tally.centroid_wrong += t.centroid_wrong, tally.star_wrong += t.star_wrong, tally.classified += t.classified;
                tally.star_transfer += t.star_transfer, tally.star_shapes += t.star_shapes;
            });
        RankScore s;
        s.person_rank = L2;
        s.expression_rank = L3;
        s.expression_transfer = tally.expression_transfer / std::max(1, tally.expression_shapes);
        s.person_transfer = tally.person_transfer / std::max(1, tally.person_shapes);
        s.star_transfer = tally.star_transfer / std::max(1, tally.star_shapes);
        double sum = s.expression_transfer + s.person_transfer;
        int terms = 2;
        if (classify_) {
            s.centroid_error = static_cast<double>(tally.centroid_wrong) / std::max(1, tally.classified);
            sum += s.centroid_error, ++terms;
        }
        if (star_) {
            if (classify_) {
                s.star_error = static_cast<double>(tally.star_wrong) / std::max(1, tally.classified);
                sum += s.star_error, ++terms;
            }
            sum += s.star_transfer, ++terms;
        }
        s.score = sum / terms;
        order_.push_back(key);
        if (progress_)
            progress_("rank cross-validation, pair", static_cast<int>(order_.size()),
                      std::max(expected_, static_cast<int>(order_.size()) + 1));
        return scores_[key] = s;
    }

    void expect(int pairs) { expected_ = pairs; }

    std::vector<RankScore> in_order() const {
        std::vector<RankScore> out;
        for (const auto& key : order_) out.push_back(scores_.at(key));
        return out;
    }

private:
    const folds::ShapeGram& shapes_;
    const FoldSet& set_;
    bool classify_, star_;
    Progress progress_;
    const std::atomic<bool>* cancel_;
    std::map<std::pair<int, int>, RankScore> scores_;
    std::vector<std::pair<int, int>> order_;
    int expected_ = 0;
    // Scores compare ranks, a few per cent apart: fits to 1e-7 of the energy (not 1e-10) are
    // more than close enough and take half the sweeps.
    FitOptions fit_options_{500, 1e-7};
};

// Along one rank with the other fixed: the smallest rank whose score is within tolerance of the
// sweep's best (the same parsimony as the final choice, so the next sweep runs at a lean rank). The
// sweep stops once three ranks in a row fail to beat the best by more than tolerance: beyond that
// larger ranks only fit noise, and their fits cost the most.
int best_along(RankScorer& scorer, const std::vector<int>& ranks, int fixed, bool sweeping_person, double tolerance) {
    std::vector<double> scores;
    double best = std::numeric_limits<double>::infinity();
    int without_gain = 0;
    for (int r : ranks) {
        const double s = sweeping_person ? scorer.score(r, fixed).score : scorer.score(fixed, r).score;
        scores.push_back(s);
        without_gain = s < best * (1 - tolerance) ? 0 : without_gain + 1;
        best = std::min(best, s);
        if (without_gain == 3) break;
    }
    for (size_t i = 0; i < scores.size(); ++i)
        if (scores[i] <= best * (1 + tolerance)) return ranks[i];
    return ranks.front();
}

std::string summary_of(const RankSelection& s, double tolerance) {
    char text[320];
    std::snprintf(
        text, sizeof text,
        "cross-validated on %d + %d leave-one-out folds: L2 = %d, L3 = %d, score %.4g, the smallest model within %.0f%% of the "
        "best score (%.4g at %d x %d); %zu pairs tried",
        s.person_folds, s.expression_folds, s.person_rank, s.expression_rank,
        [&] {
            for (const RankScore& r : s.reason.scores)
                if (r.person_rank == s.person_rank && r.expression_rank == s.expression_rank) return r.score;
            return 0.0;
        }(),
        100 * tolerance, s.best.score, s.best.person_rank, s.best.expression_rank, s.reason.scores.size());
    return text;
}

}  // namespace

namespace folds {

RankSelection cross_validate_ranks(const ShapeGram& shapes, const TrainOptions& train, const RankSearch& search, const Progress& progress,
                                   const std::atomic<bool>* cancel) {
    const Dataset& labels = shapes.labels;
    const int P = labels.person_count(), E = labels.expression_count();
    if (P < 4 || E < 4) throw InputError("rank cross-validation needs at least 4 persons and 4 expressions");
    const int max_person = std::max(1, std::min(search.max_person_rank, P - 2));
    const int max_expression = std::max(2, std::min(search.max_expression_rank, E - 2));
    TrainOptions largest = train;
    largest.ranks.person_rank = max_person;
    largest.ranks.expression_rank = max_expression;

    FoldSet set;
    set.held_persons = spread(search.person_folds, P);
    set.fitted_persons = spread(search.fits_per_expression_fold, P);
    set.person_folds.resize(set.held_persons.size());
    set.expression_folds.resize(static_cast<size_t>(E));
    const int person_count = static_cast<int>(set.held_persons.size());
    FoldWorkspaces workspaces;
    for_each_fold<Fold>(
        person_count + E, true, "rank cross-validation folds", progress, cancel,
        [&](int f) {
            if (f < person_count) {
                const int p = set.held_persons[static_cast<size_t>(f)];
                return gram_fold(shapes, without_person(P, E, p), columns_of_person(labels, p), largest, /*pursuit=*/false, &workspaces);
            }
            const int e = f - person_count;
            std::vector<Eigen::Index> held;
            for (int p : set.fitted_persons) held.push_back(labels.column(p, e));
            return gram_fold(shapes, without_expression(P, E, e), held, largest, /*pursuit=*/false, &workspaces);
        },
        [&](int f, Fold& fold) {
            (f < person_count ? set.person_folds[static_cast<size_t>(f)] : set.expression_folds[static_cast<size_t>(f - person_count)]) =
                std::move(fold);
        });

    std::set<std::string> emotions;
    std::map<std::string, std::set<int>> levels;
    for (const auto& e : labels.expressions) {
        emotions.insert(e.emotion);
        if (!e.is_neutral()) levels[e.emotion].insert(e.level);
    }
    bool star = false;
    for (const auto& [emotion, found] : levels) star = star || found.size() >= 2;
    RankScorer scorer(shapes, set, emotions.size() >= 2, star, progress, cancel);

    // Coordinate sweeps from the energy rule's person rank.
    const std::vector<int> person_ranks = person_rank_grid(max_person);
    std::vector<int> expression_ranks;
    for (int r = 2; r <= max_expression; ++r) expression_ranks.push_back(r);
    RankChoice energy = training_ranks(labels.expressions, RankChoice{});
    const int start = nearest(person_ranks, rank_for_energy(set.person_folds.front().model.hosvd().person_spectrum, energy.person_energy));
    scorer.expect(static_cast<int>(expression_ranks.size() + person_ranks.size()) + 1);
    int L3 = best_along(scorer, expression_ranks, start, false, search.tolerance);
    const int L2 = best_along(scorer, person_ranks, L3, true, search.tolerance);
    // At the new L2, L3's neighbours again (a third full sweep cost a third of the search and, on
    // the cohorts of docs/MODEL.md, never moved L3 by more than one).
    if (L2 != start) {
        std::vector<int> around;
        for (int r : expression_ranks)
            if (std::abs(r - L3) <= 1) around.push_back(r);
        L3 = best_along(scorer, around, L2, false, search.tolerance);
    }

    RankSelection out;
    out.reason.rule = "cv";
    out.reason.scores = scorer.in_order();
    out.person_folds = person_count;
    out.expression_folds = E;
    out.best = *std::min_element(out.reason.scores.begin(), out.reason.scores.end(),
                                 [](const RankScore& a, const RankScore& b) { return a.score < b.score; });
    // Parsimony: of the pairs within tolerance of the best, the one with the fewest core entries.
    const RankScore* chosen = &out.best;
    for (const RankScore& s : out.reason.scores) {
        if (s.score > out.best.score * (1 + search.tolerance)) continue;
        const long size = static_cast<long>(s.person_rank) * s.expression_rank,
                   chosen_size = static_cast<long>(chosen->person_rank) * chosen->expression_rank;
        if (size < chosen_size || (size == chosen_size && s.expression_rank < chosen->expression_rank)) chosen = &s;
    }
    out.person_rank = chosen->person_rank;
    out.expression_rank = chosen->expression_rank;
    out.reason.summary = summary_of(out, search.tolerance);
    return out;
}

}  // namespace folds

namespace {

template <typename Data>
CrossValidatedTraining cross_validated(const Data& data, TrainOptions options, bool ranks, bool lambdas, const Progress& progress,
                                       const std::atomic<bool>* cancel) {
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
    // The rank search needs the Gram matrix, and the lambda folds then share it; lambdas alone
    // stream their ten folds, which costs a fraction of the Gram.
    std::optional<folds::ShapeGram> gram;
    if (ranks) {
        gram = folds::shape_gram(data);
        out.ranks = folds::cross_validate_ranks(*gram, options, {}, progress, cancel);
        options.ranks.person_rank = out.ranks->person_rank;
        options.ranks.expression_rank = out.ranks->expression_rank;
    }
    if (lambdas) {
        out.lambdas = gram ? folds::cross_validate_lambdas(*gram, options, 10, progress, cancel)
                           : cross_validate_lambdas(data, options, 10, progress, cancel, FoldEngine::streamed);
        options.lambdas.person_tikhonov = options.lambdas.expression_tikhonov = out.lambdas->best;
    }
    out.model = train_model(data, options);
    if (out.ranks) out.model.rank_reason = out.ranks->reason;
    if (wanted && too_small) out.model.rank_reason.summary += " (ranks are cross-validated from 4 persons and 4 expressions on)";
    return out;
}

}  // namespace

CrossValidatedTraining train_cross_validated(const Dataset& data, const TrainOptions& options, bool ranks, bool lambdas,
                                             const Progress& progress, const std::atomic<bool>* cancel) {
    validate_dataset(data, "dataset");
    return cross_validated(data, options, ranks, lambdas, progress, cancel);
}

CrossValidatedTraining train_cross_validated(const FactoredDataset& data, const TrainOptions& options, bool ranks, bool lambdas,
                                             const Progress& progress, const std::atomic<bool>* cancel) {
    validate_dataset(data, "dataset");
    return cross_validated(data, options, ranks, lambdas, progress, cancel);
}

RankSelection cross_validate_ranks(const Dataset& data, const TrainOptions& train, const RankSearch& search, const Progress& progress,
                                   const std::atomic<bool>* cancel) {
    validate_dataset(data, "dataset");
    return folds::cross_validate_ranks(folds::shape_gram(data), train, search, progress, cancel);
}

RankSelection cross_validate_ranks(const FactoredDataset& data, const TrainOptions& train, const RankSearch& search,
                                   const Progress& progress, const std::atomic<bool>* cancel) {
    validate_dataset(data, "dataset");
    return folds::cross_validate_ranks(folds::shape_gram(data), train, search, progress, cancel);
}

}  // namespace apathy
