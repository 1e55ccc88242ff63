#include "folds.hpp"

#include "apathy/error.hpp"
#include "apathy/hosvd.hpp"
#include "apathy/memory.hpp"
#include "apathy/model_kernels.hpp"

#include <omp.h>
#include <algorithm>
#include <numeric>

namespace apathy::folds {
namespace {

std::vector<int> all_but(int count, int removed) {
    std::vector<int> kept;
    for (int i = 0; i < count; ++i)
        if (i != removed) kept.push_back(i);
    return kept;
}

// Rows of the 3N dimension per Gram update: each rank update reads and writes G's lower half
// (25 MB for a 100 x 25 cohort), so it takes thousands of rows to keep the update compute-bound.
constexpr Eigen::Index kGramChunkRows = 4096;

}  // namespace

Dataset fold_labels(const Dataset& cohort, const FoldSpec& spec) {
    Dataset labels;
    for (int p : spec.persons) labels.persons.push_back(cohort.persons[static_cast<size_t>(p)]);
    for (int e : spec.expressions) labels.expressions.push_back(cohort.expressions[static_cast<size_t>(e)]);
    return labels;
}

FoldSpec without_person(int P, int E, int person) { return {all_but(P, person), all_but(E, -1)}; }

FoldSpec without_expression(int P, int E, int expression) { return {all_but(P, -1), all_but(E, expression)}; }

ShapeGram shape_gram(const Dataset& data) {
    const Eigen::Index rows = data.shapes.rows(), n = data.shapes.cols();
    const Eigen::VectorXd mean = data.shapes.rowwise().mean();
    const int threads = omp_get_max_threads();
    std::vector<Eigen::MatrixXd> partial(static_cast<size_t>(threads));
    const long chunks = static_cast<long>((rows + kGramChunkRows - 1) / kGramChunkRows);
#pragma omp parallel
    {
        Eigen::MatrixXd& gram = partial[static_cast<size_t>(omp_get_thread_num())];
        resize_on_huge_pages(gram, n, n);
        gram.setZero();
        Eigen::MatrixXd centred;
        // Static: the same chunks per thread on every run, so G is bit-identical between runs.
#pragma omp for schedule(static)
        for (long c = 0; c < chunks; ++c) {
            const Eigen::Index begin = c * kGramChunkRows, count = std::min(kGramChunkRows, rows - begin);
            resize_on_huge_pages(centred, count, n);
            centred = data.shapes.middleRows(begin, count);
            centred.colwise() -= mean.segment(begin, count);
            gram.selfadjointView<Eigen::Lower>().rankUpdate(centred.transpose());
        }
    }
    ShapeGram out;
    out.gram = std::move(partial[0]);
    for (size_t t = 1; t < partial.size(); ++t) out.gram += partial[t];
    for (Eigen::Index j = 1; j < n; ++j) out.gram.col(j).head(j) = out.gram.row(j).head(j).transpose();  // in place: no fresh 50 MB
    out.row_sums = out.gram.rowwise().sum();
    out.labels.persons = data.persons;
    out.labels.expressions = data.expressions;
    return out;
}

ShapeGram shape_gram(const FactoredDataset& data) {
    const Eigen::MatrixXd centred = data.coefficients.colwise() - data.coefficients.rowwise().mean();
    const Eigen::MatrixXd coordinates = isometric_coordinates(data.basis, centred);
    ShapeGram out;
    out.gram = Eigen::MatrixXd::Zero(coordinates.cols(), coordinates.cols());
    out.gram.selfadjointView<Eigen::Lower>().rankUpdate(coordinates.transpose());
    out.gram = out.gram.selfadjointView<Eigen::Lower>();
    out.row_sums = out.gram.rowwise().sum();
    out.labels.persons = data.labels.persons;
    out.labels.expressions = data.labels.expressions;
    return out;
}

FoldWorkspaces::FoldWorkspaces() : spaces_(static_cast<size_t>(omp_get_max_threads())) {}

FoldWorkspaces::Space& FoldWorkspaces::of_this_thread() { return spaces_.at(static_cast<size_t>(omp_get_thread_num())); }

Fold gram_fold(const ShapeGram& shapes, const FoldSpec& spec, const std::vector<Eigen::Index>& held, const TrainOptions& options,
               PursuitAxes axes, FoldWorkspaces* workspaces) {
    const Eigen::MatrixXd& G = shapes.gram;
    const int P = shapes.labels.person_count(), E = shapes.labels.expression_count();
    const int Pf = static_cast<int>(spec.persons.size()), Ef = static_cast<int>(spec.expressions.size());
    const double m = static_cast<double>(Pf) * Ef;
    auto column = [P](int p, int e) { return static_cast<Eigen::Index>(p) + static_cast<Eigen::Index>(P) * e; };

    // a = G 1_S / m (each shape's inner product with the fold mean), b = |mu|^2.
    Eigen::VectorXd kept = Eigen::VectorXd::Zero(G.rows());
    for (int e : spec.expressions)
        for (int p : spec.persons) kept[column(p, e)] = 1.0;
    Eigen::VectorXd a = shapes.row_sums;  // G 1_S from G 1 and the (few) columns outside the fold
    for (Eigen::Index c = 0; c < G.cols(); ++c)
        if (kept[c] == 0) a -= G.col(c);
    a /= m;
    const double b = kept.dot(a) / m;

    Eigen::MatrixXd g2, g3;
    fold_mode_grams(
        spec, P, [&G](Eigen::Index ci, Eigen::Index cj) { return G(ci, cj); }, a, b, g2, g3);
    const Dataset labels = fold_labels(shapes.labels, spec);
    Hosvd h = hosvd_from_mode_grams(g2, g3, training_ranks(labels.expressions, options.ranks));

    Eigen::MatrixXd U2, U3;
    grid_bases(h, spec, P, E, U2, U3);
    FoldWorkspaces::Space own;
    FoldWorkspaces::Space& space = workspaces ? workspaces->of_this_thread() : own;
    const Eigen::MatrixXd& T = space.products;
    times_core_kron(G, U2, U3, space.products, space.products_intermediate);  // G K: n x L2*L3
    space.transposed = T.transpose();
    times_core_kron(space.transposed, U2, U3, space.core, space.core_intermediate);  // (K^T G K)^T
    FoldProducts products;
    products.core_gram = space.core.transpose();
    products.held_products.resize(T.cols(), static_cast<Eigen::Index>(held.size()));
    products.held_diagonal.resize(static_cast<Eigen::Index>(held.size()));
    for (size_t i = 0; i < held.size(); ++i) {
        products.held_products.col(static_cast<Eigen::Index>(i)) = T.row(held[i]).transpose();
        products.held_diagonal[static_cast<Eigen::Index>(i)] = G(held[i], held[i]);
    }
    products.a = std::move(a);
    products.b = b;
    return finish_fold(labels, std::move(h), U2, U3, products, held, options, axes);
}

void grid_bases(const Hosvd& h, const FoldSpec& spec, int P, int E, Eigen::MatrixXd& U2, Eigen::MatrixXd& U3) {
    U2 = Eigen::MatrixXd::Zero(P, h.person_rank());
    U3 = Eigen::MatrixXd::Zero(E, h.expression_rank());
    for (size_t i = 0; i < spec.persons.size(); ++i) U2.row(spec.persons[i]) = h.person_basis.row(static_cast<Eigen::Index>(i));
    for (size_t i = 0; i < spec.expressions.size(); ++i) U3.row(spec.expressions[i]) = h.expression_basis.row(static_cast<Eigen::Index>(i));
}

Fold finish_fold(const Dataset& labels, Hosvd h, const Eigen::MatrixXd& U2, const Eigen::MatrixXd& U3, const FoldProducts& products,
                 const std::vector<Eigen::Index>& held, const TrainOptions& options, PursuitAxes axes) {
    const Eigen::VectorXd& a = products.a;
    const double b = products.b;
    // With the fold mean mu: M = X K - mu kappa^T, alpha = K^T a (the formulas at the top of folds.hpp).
    const Eigen::VectorXd kappa = core_kron(U2.colwise().sum().transpose(), U3.colwise().sum().transpose());
    const Eigen::Map<const Eigen::MatrixXd> a_row(a.data(), 1, a.size());
    const Eigen::VectorXd alpha = times_core_kron(a_row, U2, U3).transpose();
    Eigen::MatrixXd core_gram = products.core_gram;
    core_gram -= alpha * kappa.transpose() + kappa * alpha.transpose() - b * kappa * kappa.transpose();
    core_gram = (0.5 * (core_gram + core_gram.transpose())).eval();

    Fold fold;
    fold.projections.resize(core_gram.rows(), static_cast<Eigen::Index>(held.size()));
    fold.energies.resize(static_cast<Eigen::Index>(held.size()));
    for (size_t i = 0; i < held.size(); ++i) {
        const Eigen::Index j = held[i], column = static_cast<Eigen::Index>(i);
        fold.projections.col(column) = products.held_products.col(column) - alpha - kappa * (a[j] - b);
        fold.energies[column] = std::max(0.0, products.held_diagonal[column] - 2 * a[j] + b);
    }
    fold.model = model_from_hosvd(labels, std::move(h), options.lambdas, std::move(core_gram), axes);
    fold.model.set_neutral_threshold(options.neutral_threshold);
    return fold;
}

Fold truncate_fold(const Fold& fold, int L2, int L3, PursuitAxes axes) {
    const Model& m = fold.model;
    const int L2max = m.person_rank(), L3max = m.expression_rank();
    if (L2 < 1 || L3 < 1 || L2 > L2max || L3 > L3max) throw Error("truncate_fold: ranks out of range");
    std::vector<Eigen::Index> kept;  // (l2, l3) of the lower ranks in the fold's core order
    for (int l3 = 0; l3 < L3; ++l3)
        for (int l2 = 0; l2 < L2; ++l2) kept.push_back(l2 + static_cast<Eigen::Index>(L2max) * l3);
    const Eigen::Index r = static_cast<Eigen::Index>(kept.size());
    Eigen::MatrixXd core_gram(r, r), projections(r, fold.projections.cols());
    for (Eigen::Index i = 0; i < r; ++i) {
        projections.row(i) = fold.projections.row(kept[static_cast<size_t>(i)]);
        for (Eigen::Index j = 0; j < r; ++j) core_gram(i, j) = m.core_gram()(kept[static_cast<size_t>(i)], kept[static_cast<size_t>(j)]);
    }
    Hosvd h = m.hosvd();
    h.person_basis = m.hosvd().person_basis.leftCols(L2);
    h.expression_basis = m.hosvd().expression_basis.leftCols(L3);
    h.projected.resize(0, 0);
    Dataset labels;
    labels.persons = m.persons;
    labels.expressions = m.expressions;
    Fold out;
    out.model = model_from_hosvd(labels, std::move(h), m.lambdas, std::move(core_gram), axes);
    out.model.set_neutral_threshold(m.star().neutral_threshold);
    out.projections = std::move(projections);
    out.energies = fold.energies;
    return out;
}

Fold direct_fold(const Dataset& data, const FoldSpec& spec, const std::vector<Eigen::Index>& held, const TrainOptions& options,
                 Dataset& buffer) {
    Dataset labels = fold_labels(data, spec);
    buffer.persons = std::move(labels.persons);
    buffer.expressions = std::move(labels.expressions);
    buffer.faces = data.faces;
    buffer.landmarks = data.landmarks;
    const Eigen::Index columns = static_cast<Eigen::Index>(spec.persons.size() * spec.expressions.size());
    // One buffer for every fold: allocating (and faulting in) a fresh tensor per fold cost more
    // than training on it.
    if (buffer.shapes.rows() != data.shapes.rows() || buffer.shapes.cols() != columns) {
        buffer.shapes.resize(data.shapes.rows(), columns);
        advise_huge_pages(buffer.shapes.data(), static_cast<size_t>(buffer.shapes.size()) * sizeof(double));
    }
    const Eigen::Index Pf = static_cast<Eigen::Index>(spec.persons.size());
#pragma omp parallel for schedule(static)
    for (long c = 0; c < static_cast<long>(columns); ++c)
        buffer.shapes.col(c) = data.shape(spec.persons[static_cast<size_t>(c % Pf)], spec.expressions[static_cast<size_t>(c / Pf)]);

    Fold fold;
    fold.model = train_model(buffer, options);
    const Eigen::MatrixXd& M = fold.model.hosvd().projected;
    fold.projections.resize(M.cols(), static_cast<Eigen::Index>(held.size()));
    fold.energies.resize(static_cast<Eigen::Index>(held.size()));
#pragma omp parallel for schedule(static)
    for (long i = 0; i < static_cast<long>(held.size()); ++i) {
        const Eigen::VectorXd target = data.shapes.col(held[static_cast<size_t>(i)]) - fold.model.hosvd().mean_shape;
        fold.projections.col(i) = M.transpose() * target;
        fold.energies[i] = target.squaredNorm();
    }
    return fold;
}

FoldMaker gram_fold_maker(const std::shared_ptr<const ShapeGram>& gram, const TrainOptions& train) {
    auto workspaces = std::make_shared<FoldWorkspaces>();
    return {[gram, train, workspaces](const FoldSpec& spec, const std::vector<Eigen::Index>& held) {
                return gram_fold(*gram, spec, held, train, PursuitAxes::compute, workspaces.get());
            },
            true};
}

FoldMaker fold_maker(const Dataset& data, const TrainOptions& train, FoldEngine engine, const std::vector<FoldRequest>& requests) {
    if (engine == FoldEngine::gram) return gram_fold_maker(std::make_shared<ShapeGram>(shape_gram(data)), train);
    if (engine == FoldEngine::streamed) return streamed_fold_maker(data, train, requests);
    auto buffer = std::make_shared<Dataset>();
    return {[&data, train, buffer](const FoldSpec& spec, const std::vector<Eigen::Index>& held) {
                return direct_fold(data, spec, held, train, *buffer);
            },
            false};
}

FoldMaker fold_maker(const FactoredDataset& data, const TrainOptions& train, FoldEngine engine, const std::vector<FoldRequest>& requests,
                     std::shared_ptr<Dataset>& dense) {
    if (engine == FoldEngine::direct) {
        dense = std::make_shared<Dataset>(data.dense());
        return fold_maker(*dense, train, engine, requests);
    }
    if (engine == FoldEngine::gram) return gram_fold_maker(std::make_shared<ShapeGram>(shape_gram(data)), train);
    // Streamed over the isometric coordinates, which have the shapes' inner products (see
    // compute_hosvd_factored), so the folds are the same without forming the shapes.
    Dataset coordinates;
    coordinates.persons = data.labels.persons;
    coordinates.expressions = data.labels.expressions;
    coordinates.shapes = isometric_coordinates(data.basis, data.coefficients.colwise() - data.coefficients.rowwise().mean());
    return streamed_fold_maker(coordinates, train, requests);
}

std::vector<Eigen::Index> columns_of_person(const Dataset& labels, int p) {
    std::vector<Eigen::Index> held;
    for (int e = 0; e < labels.expression_count(); ++e) held.push_back(labels.column(p, e));
    return held;
}

std::vector<Eigen::Index> columns_of_expression(const Dataset& labels, int e) {
    std::vector<Eigen::Index> held;
    for (int p = 0; p < labels.person_count(); ++p) held.push_back(labels.column(p, e));
    return held;
}

}  // namespace apathy::folds
