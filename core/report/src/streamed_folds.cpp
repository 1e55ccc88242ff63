// The streamed fold engine: a batch of folds in two passes over the shapes, for when there are
// too few folds to pay for the Gram matrix (lambda cross-validation's ten folds: the Gram costs
// 3N (P*E)^2 / 2 multiply-adds, some eight trainings of a 100 x 25 cohort; the two passes for ten
// folds take about a third of that, docs/BENCHMARKS_HISTORY.md).
//
// Pass 1 keeps only the parts of the Gram matrix a fold's mode Grams read (see gram_fold): the
// P x P block of each expression, the E x E block of each person, the diagonal, and each shape's
// inner product with the sum of each fold's kept shapes (a = G 1_S / m). After it each fold has its
// U2 and U3. Pass 2 computes each fold's centred core rows C = X_c K chunk by chunk and keeps
// C^T C (= K^T G K) and C^T x_j for the held-out columns (= (G K)_j), which is all of G K that
// gram_fold uses. The corrections for the fold's own mean are gram_fold's.
#include "apathy/error.hpp"
#include "apathy/hosvd.hpp"
#include "apathy/model_kernels.hpp"
#include "folds.hpp"

#include <omp.h>
#include <algorithm>
#include <map>
#include <memory>
#include <tuple>

namespace apathy::folds {
namespace {

// Rows of the 3N dimension per chunk: 256 x (P*E) doubles stay in cache (as in compute_hosvd).
constexpr Eigen::Index kStreamedChunkRows = 256;

// What pass 1 sums, per thread.
struct BlockSums {
    std::vector<Eigen::MatrixXd> expression_blocks;  // per expression e: P x P, G's entries (p e, q e) (lower)
    std::vector<Eigen::MatrixXd> person_blocks;      // per person p: E x E, G's entries (p e, p f) (lower)
    Eigen::MatrixXd kept_products;                   // n x folds: G 1_S of each fold
};

// One fold's state between the passes, and pass 2's sums.
struct FoldWork {
    Dataset labels;
    Hosvd hosvd;
    Eigen::MatrixXd U2, U3;  // over the whole grid, zero on the held-out persons and expressions
    Eigen::VectorXd a;       // each column's inner product with the fold mean
    double b = 0;            // |fold mean|^2
    std::vector<Eigen::Index> held;
};

std::vector<Eigen::Index> outside(const FoldSpec& spec, int P, int E) {
    std::vector<char> kept(static_cast<size_t>(P) * static_cast<size_t>(E), 0);
    for (int e : spec.expressions)
        for (int p : spec.persons) kept[static_cast<size_t>(p) + static_cast<size_t>(P) * static_cast<size_t>(e)] = 1;
    std::vector<Eigen::Index> out;
    for (size_t c = 0; c < kept.size(); ++c)
        if (!kept[c]) out.push_back(static_cast<Eigen::Index>(c));
    return out;
}

// The rows [begin, begin + count) of the shapes, centred on the cohort mean of each row.
void centred_rows(const Dataset& data, Eigen::Index begin, Eigen::Index count, Eigen::MatrixXd& out) {
    out = data.shapes.middleRows(begin, count);
    const Eigen::VectorXd mean = out.rowwise().mean();
    out.colwise() -= mean;
}

std::vector<BlockSums> pass_block_sums(const Dataset& data, const std::vector<std::vector<Eigen::Index>>& outside_columns) {
    const int P = data.person_count(), E = data.expression_count();
    const Eigen::Index rows = data.shapes.rows(), n = data.shapes.cols(), folds = static_cast<Eigen::Index>(outside_columns.size());
    std::vector<BlockSums> sums(static_cast<size_t>(omp_get_max_threads()));
    const long chunks = static_cast<long>((rows + kStreamedChunkRows - 1) / kStreamedChunkRows);
#pragma omp parallel
    {
        BlockSums& mine = sums[static_cast<size_t>(omp_get_thread_num())];
        mine.expression_blocks.assign(static_cast<size_t>(E), Eigen::MatrixXd::Zero(P, P));
        mine.person_blocks.assign(static_cast<size_t>(P), Eigen::MatrixXd::Zero(E, E));
        mine.kept_products.setZero(n, folds);
        Eigen::MatrixXd centred, kept_sums;
        // Static: the same chunks per thread on every run, so the folds are bit-identical between runs.
#pragma omp for schedule(static)
        for (long c = 0; c < chunks; ++c) {
            const Eigen::Index begin = c * kStreamedChunkRows, count = std::min(kStreamedChunkRows, rows - begin);
            centred_rows(data, begin, count, centred);
            for (int e = 0; e < E; ++e)
                mine.expression_blocks[static_cast<size_t>(e)].selfadjointView<Eigen::Lower>().rankUpdate(
                    centred.middleCols(static_cast<Eigen::Index>(e) * P, P).transpose());
            // Column-major (rows x P*E) is also ((rows*P) x E): rows (coordinate, person).
            const Eigen::Map<const Eigen::MatrixXd> by_expression(centred.data(), count * P, E);
            for (int p = 0; p < P; ++p)
                mine.person_blocks[static_cast<size_t>(p)].selfadjointView<Eigen::Lower>().rankUpdate(
                    by_expression.middleRows(static_cast<Eigen::Index>(p) * count, count).transpose());
            // Each fold's kept sum as the sum of all columns less the few outside it, as gram_fold's a.
            const Eigen::VectorXd all = centred.rowwise().sum();
            kept_sums.resize(count, folds);
            for (Eigen::Index f = 0; f < folds; ++f) {
                kept_sums.col(f) = all;
                for (Eigen::Index column : outside_columns[static_cast<size_t>(f)]) kept_sums.col(f) -= centred.col(column);
            }
            mine.kept_products.noalias() += centred.transpose() * kept_sums;
        }
    }
    for (size_t t = 1; t < sums.size(); ++t) {
        for (int e = 0; e < E; ++e) sums[0].expression_blocks[static_cast<size_t>(e)] += sums[t].expression_blocks[static_cast<size_t>(e)];
        for (int p = 0; p < P; ++p) sums[0].person_blocks[static_cast<size_t>(p)] += sums[t].person_blocks[static_cast<size_t>(p)];
        sums[0].kept_products += sums[t].kept_products;
    }
    for (auto& block : sums[0].expression_blocks) block = block.selfadjointView<Eigen::Lower>();
    for (auto& block : sums[0].person_blocks) block = block.selfadjointView<Eigen::Lower>();
    return sums;
}

// A fold's mode Grams and bases from pass 1's blocks, as gram_fold forms them from G.
FoldWork start_fold(const BlockSums& sums, const Dataset& cohort, const FoldRequest& request, Eigen::Index fold,
                    const TrainOptions& options) {
    const FoldSpec& spec = request.spec;
    const int P = cohort.person_count(), E = cohort.expression_count();
    const double m = static_cast<double>(spec.persons.size() * spec.expressions.size());
    auto column = [P](int p, int e) { return static_cast<Eigen::Index>(p) + static_cast<Eigen::Index>(P) * e; };

    FoldWork w;
    w.held = request.held;
    w.a = sums.kept_products.col(fold) / m;
    for (int e : spec.expressions)
        for (int p : spec.persons) w.b += w.a[column(p, e)];
    w.b /= m;

    // G's entries within an expression or within a person, from their blocks.
    auto entry = [&sums, P](Eigen::Index ci, Eigen::Index cj) {
        const Eigen::Index pi = ci % P, ei = ci / P, pj = cj % P, ej = cj / P;
        return ei == ej ? sums.expression_blocks[static_cast<size_t>(ei)](pi, pj) : sums.person_blocks[static_cast<size_t>(pi)](ei, ej);
    };
    Eigen::MatrixXd g2, g3;
    fold_mode_grams(spec, P, entry, w.a, w.b, g2, g3);
    w.labels = fold_labels(cohort, spec);
    w.hosvd = hosvd_from_mode_grams(g2, g3, training_ranks(w.labels.expressions, options.ranks));
    grid_bases(w.hosvd, spec, P, E, w.U2, w.U3);
    return w;
}

// Pass 2's sums of one fold: K^T G K (lower) and (G K)_j of its held-out columns.
struct CoreSums {
    Eigen::MatrixXd core_gram, held_products;
};

std::vector<CoreSums> pass_core_sums(const Dataset& data, const std::vector<FoldWork>& work) {
    const Eigen::Index rows = data.shapes.rows();
    const size_t folds = work.size();
    const int threads = omp_get_max_threads();
    std::vector<std::vector<CoreSums>> sums(static_cast<size_t>(threads));
    const long chunks = static_cast<long>((rows + kStreamedChunkRows - 1) / kStreamedChunkRows);
#pragma omp parallel
    {
        std::vector<CoreSums>& mine = sums[static_cast<size_t>(omp_get_thread_num())];
        mine.resize(folds);
        for (size_t f = 0; f < folds; ++f) {
            const Eigen::Index L = work[f].U2.cols() * work[f].U3.cols();
            mine[f].core_gram.setZero(L, L);
            mine[f].held_products.setZero(L, static_cast<Eigen::Index>(work[f].held.size()));
        }
        Eigen::MatrixXd centred, core_rows, held_columns, intermediate;
#pragma omp for schedule(static)
        for (long c = 0; c < chunks; ++c) {
            const Eigen::Index begin = c * kStreamedChunkRows, count = std::min(kStreamedChunkRows, rows - begin);
            centred_rows(data, begin, count, centred);
            for (size_t f = 0; f < folds; ++f) {
                times_core_kron(centred, work[f].U2, work[f].U3, core_rows, intermediate);
                mine[f].core_gram.selfadjointView<Eigen::Lower>().rankUpdate(core_rows.transpose());
                held_columns.resize(count, static_cast<Eigen::Index>(work[f].held.size()));
                for (size_t i = 0; i < work[f].held.size(); ++i)
                    held_columns.col(static_cast<Eigen::Index>(i)) = centred.col(work[f].held[i]);
                mine[f].held_products.noalias() += core_rows.transpose() * held_columns;
            }
        }
    }
    for (size_t t = 1; t < sums.size(); ++t)
        for (size_t f = 0; f < folds; ++f) {
            sums[0][f].core_gram += sums[t][f].core_gram;
            sums[0][f].held_products += sums[t][f].held_products;
        }
    return std::move(sums[0]);
}

Fold finished(FoldWork& w, CoreSums& sums, const BlockSums& blocks, int P, const TrainOptions& options, PursuitAxes axes) {
    FoldProducts products;
    products.core_gram = sums.core_gram.selfadjointView<Eigen::Lower>();
    products.held_products = std::move(sums.held_products);
    products.held_diagonal.resize(static_cast<Eigen::Index>(w.held.size()));
    for (size_t i = 0; i < w.held.size(); ++i) {
        const Eigen::Index p = w.held[i] % P, e = w.held[i] / P;
        products.held_diagonal[static_cast<Eigen::Index>(i)] = blocks.expression_blocks[static_cast<size_t>(e)](p, p);
    }
    products.a = std::move(w.a);
    products.b = w.b;
    return finish_fold(w.labels, std::move(w.hosvd), w.U2, w.U3, products, w.held, options, axes);
}

}  // namespace

std::vector<Fold> streamed_folds(const Dataset& data, const std::vector<FoldRequest>& requests, const TrainOptions& options,
                                 PursuitAxes axes) {
    const int P = data.person_count(), E = data.expression_count();
    if (data.shapes.cols() != static_cast<Eigen::Index>(P) * E) throw Error("streamed folds: shape matrix does not have P*E columns");
    std::vector<std::vector<Eigen::Index>> outside_columns;
    for (const FoldRequest& r : requests) outside_columns.push_back(outside(r.spec, P, E));
    const std::vector<BlockSums> blocks = pass_block_sums(data, outside_columns);

    const long folds = static_cast<long>(requests.size());
    std::vector<FoldWork> work(requests.size());
#pragma omp parallel for schedule(dynamic)
    for (long f = 0; f < folds; ++f)
        work[static_cast<size_t>(f)] = start_fold(blocks[0], data, requests[static_cast<size_t>(f)], f, options);
    std::vector<CoreSums> cores = pass_core_sums(data, work);
    std::vector<Fold> out(requests.size());
#pragma omp parallel for schedule(dynamic)
    for (long f = 0; f < folds; ++f)
        out[static_cast<size_t>(f)] = finished(work[static_cast<size_t>(f)], cores[static_cast<size_t>(f)], blocks[0], P, options, axes);
    return out;
}

FoldMaker streamed_fold_maker(const Dataset& data, const TrainOptions& train, const std::vector<FoldRequest>& requests) {
    using Key = std::tuple<std::vector<int>, std::vector<int>, std::vector<Eigen::Index>>;
    auto made = std::make_shared<std::map<Key, Fold>>();
    std::vector<Fold> folds = streamed_folds(data, requests, train);
    for (size_t f = 0; f < requests.size(); ++f)
        (*made)[Key{requests[f].spec.persons, requests[f].spec.expressions, requests[f].held}] = std::move(folds[f]);
    return {[made](const FoldSpec& spec, const std::vector<Eigen::Index>& held) {
                const auto found = made->find(Key{spec.persons, spec.expressions, held});
                if (found == made->end()) throw Error("streamed folds: a fold was asked for that was not made");
                return found->second;
            },
            true};
}

}  // namespace apathy::folds
