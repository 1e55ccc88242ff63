#pragma once
// Cross-validation folds of the experiments: a model trained on a sub-grid of the cohort (all but
// one person, or all but one expression), and the held-out shapes as a fit sees them: the
// projection g = M^T (w - W0) and the energy |w - W0|^2 (fit_projected needs nothing else).
//
// Two engines give the same folds. `direct_fold` copies the kept shapes and trains on them.
// `gram_fold` needs only the Gram matrix G of the cohort's centred shapes (P*E square, computed
// once): the fold's mode Grams are sums of G's entries, and with K = U3 (x) U2 (zero rows for the
// held-out persons or expressions) and the fold mean mu,
//   M = X K - mu kappa^T,  kappa = K^T 1,  a = X^T mu = G 1_S / m,  b = |mu|^2,
//   M^T M = K^T G K - alpha kappa^T - kappa alpha^T + b kappa kappa^T,  alpha = K^T a,
//   g_j = (G K)_j - alpha - kappa (a_j - b),   |w_j - mu|^2 = G_jj - 2 a_j + b,
// so a fold costs O((P*E)^2 * L3) instead of passes over the 3N x P*E shapes.
#include "apathy/dataset.hpp"
#include "apathy/error.hpp"
#include "apathy/experiments.hpp"
#include "apathy/model.hpp"
#include "apathy/model_kernels.hpp"
#include "apathy/parallel_for.hpp"
#include "apathy/rank_selection.hpp"

#include <Eigen/Core>
#include <atomic>
#include <exception>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace apathy::folds {

/// The persons and expressions a fold trains on (ascending); the rest of the grid is held out.
struct FoldSpec {
    std::vector<int> persons, expressions;
};
/// The labels of the kept grid, in the order the fold's columns have (Dataset::column).
Dataset fold_labels(const Dataset& cohort, const FoldSpec& spec);
FoldSpec without_person(int person_count, int expression_count, int person);
FoldSpec without_expression(int person_count, int expression_count, int expression);

struct Fold {
    Model model;                  ///< trained on the kept grid; gram folds have no mean_shape or M
    Eigen::MatrixXd projections;  ///< L2*L3 x held: g of each held-out column asked for
    Eigen::VectorXd energies;     ///< |w - W0|^2 of each
};

/// The cohort's shapes centred on their mean, as their Gram matrix (P*E square, Dataset column
/// order), with the labels (shapes empty).
struct ShapeGram {
    Eigen::MatrixXd gram;
    Eigen::VectorXd row_sums;  ///< G 1: with the held-out columns subtracted, a fold's G 1_S
    Dataset labels;
};
ShapeGram shape_gram(const Dataset& data);
/// From the factored form (offset + basis * coefficients) without forming the shapes.
ShapeGram shape_gram(const FactoredDataset& data);

/// Scratch matrices reused from fold to fold, one set per OpenMP thread: a fold's products with G
/// are megabytes (50 at the rank search's largest ranks), and faulting in fresh pages for them
/// costs more than the products (docs/BENCHMARKS_HISTORY.md has the figures).
class FoldWorkspaces {
public:
    struct Space {
        // Each keeps one size from fold to fold (a matrix resized is a fresh allocation).
        Eigen::MatrixXd products, products_intermediate, transposed, core, core_intermediate;
    };
    FoldWorkspaces();
    Space& of_this_thread();

private:
    std::vector<Space> spaces_;
};

/// The mode-2 and mode-3 Grams of a fold's own centred tensor (<x_pe - mu, x_qf - mu> summed) from
/// the cohort Gram's entries `entry(ci, cj)` (only pairs within one expression or within one person
/// are read) and a and b (above). The gram and streamed engines keep those entries differently.
template <typename Entry>
void fold_mode_grams(const FoldSpec& spec, int P, const Entry& entry, const Eigen::VectorXd& a, double b, Eigen::MatrixXd& g2,
                     Eigen::MatrixXd& g3) {
    const int Pf = static_cast<int>(spec.persons.size()), Ef = static_cast<int>(spec.expressions.size());
    auto column = [P](int p, int e) { return static_cast<Eigen::Index>(p) + static_cast<Eigen::Index>(P) * e; };
    g2.resize(Pf, Pf);
    g3.resize(Ef, Ef);
    for (int i = 0; i < Pf; ++i)
        for (int j = 0; j <= i; ++j) {
            double sum = 0;
            for (int e : spec.expressions) {
                const Eigen::Index ci = column(spec.persons[static_cast<size_t>(i)], e),
                                   cj = column(spec.persons[static_cast<size_t>(j)], e);
                sum += entry(ci, cj) - a[ci] - a[cj] + b;
            }
            g2(i, j) = g2(j, i) = sum;
        }
    for (int i = 0; i < Ef; ++i)
        for (int j = 0; j <= i; ++j) {
            double sum = 0;
            for (int p : spec.persons) {
                const Eigen::Index ci = column(p, spec.expressions[static_cast<size_t>(i)]),
                                   cj = column(p, spec.expressions[static_cast<size_t>(j)]);
                sum += entry(ci, cj) - a[ci] - a[cj] + b;
            }
            g3(i, j) = g3(j, i) = sum;
        }
}

/// U2 and U3 over the whole grid (K = U3 (x) U2), zero on the persons and expressions outside the fold.
void grid_bases(const Hosvd& fold_hosvd, const FoldSpec& spec, int P, int E, Eigen::MatrixXd& U2, Eigen::MatrixXd& U3);

/// What both engines compute of a fold, in the cohort's centred coordinates: K^T G K, (G K)_j and
/// G_jj of the held-out columns j, and a and b; `finish_fold` corrects them for the fold's mean.
struct FoldProducts {
    Eigen::MatrixXd core_gram;      ///< K^T G K (full, symmetric)
    Eigen::MatrixXd held_products;  ///< (G K)_j, a column per held-out column
    Eigen::VectorXd held_diagonal;  ///< G_jj
    Eigen::VectorXd a;
    double b = 0;
};
Fold finish_fold(const Dataset& labels, Hosvd hosvd, const Eigen::MatrixXd& U2, const Eigen::MatrixXd& U3, const FoldProducts& products,
                 const std::vector<Eigen::Index>& held, const TrainOptions& options, PursuitAxes axes);

/// The fold of `spec` and the held-out cohort columns `held`.
/// With PursuitAxes::skip the fold's model has no apathy-centred axes (see truncate_fold).
Fold gram_fold(const ShapeGram& shapes, const FoldSpec& spec, const std::vector<Eigen::Index>& held, const TrainOptions& options,
               PursuitAxes axes = PursuitAxes::compute, FoldWorkspaces* workspaces = nullptr);
/// The fold at lower ranks (L2 <= the fold's, L3 <= the fold's): the leading columns of U2 and U3 are
/// the truncated HOSVD's at those ranks, so this equals gram_fold with those ranks asked for.
/// With PursuitAxes::skip the truncated model has no apathy-centred axes (rank cross-validation fits with
/// prop1 and reads the star; the pursuit basis is the costly part of a model at L3 = 12).
Fold truncate_fold(const Fold& fold, int person_rank, int expression_rank, PursuitAxes axes = PursuitAxes::compute);

/// The same by training on a copy of the kept shapes (`buffer` is reused between folds).
Fold direct_fold(const Dataset& data, const FoldSpec& spec, const std::vector<Eigen::Index>& held, const TrainOptions& options,
                 Dataset& buffer);

/// A fold to make: what it trains on and the held-out columns asked for.
struct FoldRequest {
    FoldSpec spec;
    std::vector<Eigen::Index> held;
};
/// The requested folds together, in two passes over the shapes and without the Gram matrix (see
/// streamed_folds.cpp): for few folds, cheaper than shape_gram; equal to gram_fold's folds.
std::vector<Fold> streamed_folds(const Dataset& data, const std::vector<FoldRequest>& requests, const TrainOptions& options,
                                 PursuitAxes axes = PursuitAxes::compute);

/// Makes the fold of a spec with the given held-out columns; `parallel` when folds may be made from
/// several threads at once (each then runs on one thread).
struct FoldMaker {
    std::function<Fold(const FoldSpec&, const std::vector<Eigen::Index>&)> make;
    bool parallel = false;
};
/// The gram engine's maker on a computed Gram matrix.
FoldMaker gram_fold_maker(const std::shared_ptr<const ShapeGram>& gram, const TrainOptions& train);
/// The streamed engine's maker: makes the `requests` now; it makes no other folds.
FoldMaker streamed_fold_maker(const Dataset& data, const TrainOptions& train, const std::vector<FoldRequest>& requests);
/// The engine's maker for a dataset, for the folds `requests` (the streamed engine makes them now;
/// the gram engine computes the Gram matrix now). The direct engine's maker refers to `data`.
FoldMaker fold_maker(const Dataset& data, const TrainOptions& train, FoldEngine engine, const std::vector<FoldRequest>& requests);
/// For a factored dataset (direct: forms the shapes, into `dense`).
FoldMaker fold_maker(const FactoredDataset& data, const TrainOptions& train, FoldEngine engine, const std::vector<FoldRequest>& requests,
                     std::shared_ptr<Dataset>& dense);

/// Runs `count` folds, in parallel when `parallel`, and hands each outcome to `merge` in fold order,
/// so results do not depend on the thread count. An error (or cancellation, Error("cancelled"))
/// inside a fold is thrown once the running folds end.
template <typename Outcome>
void for_each_fold(int count, bool parallel, const std::string& step, const Progress& progress, const std::atomic<bool>* cancel,
                   const std::function<Outcome(int)>& run, const std::function<void(int, Outcome&)>& merge) {
    std::vector<Outcome> outcomes(static_cast<size_t>(count));
    int done = 0;
    if (progress) progress(step, 0, count);
    auto one_fold = [&](long f) {
        if (cancel && cancel->load()) return;
        outcomes[static_cast<size_t>(f)] = run(static_cast<int>(f));
#pragma omp critical(apathy_fold_progress)
        {
            ++done;
            if (progress && done < count) progress(step, done, count);
        }
    };
    if (parallel)
        parallel_for(count, 1, one_fold);  // a failed fold's error once the others end
    else
        for (long f = 0; f < count; ++f) one_fold(f);
    if (cancel && cancel->load()) throw Error("cancelled");
    for (int f = 0; f < count; ++f) merge(f, outcomes[static_cast<size_t>(f)]);
}

/// The held-out columns of one person (expression by expression), and of one expression.
std::vector<Eigen::Index> columns_of_person(const Dataset& labels, int person);
std::vector<Eigen::Index> columns_of_expression(const Dataset& labels, int expression);

/// cross_validate_ranks on a cohort's Gram matrix (evaluate shares it with its own folds).
RankSelection cross_validate_ranks(const ShapeGram& shapes, const TrainOptions& train, const RankSearch& search, const Progress& progress,
                                   const std::atomic<bool>* cancel);

/// cross_validate_lambdas on a cohort's Gram matrix.
LambdaCurve cross_validate_lambdas(const ShapeGram& shapes, const TrainOptions& train, int max_folds, const Progress& progress,
                                   const std::atomic<bool>* cancel);

}  // namespace apathy::folds
