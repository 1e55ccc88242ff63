#include "apathy/hosvd.hpp"
#include "apathy/model_kernels.hpp"

#include "apathy/error.hpp"
#include "apathy/memory.hpp"

#include <omp.h>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cstdio>
#include <vector>

namespace apathy {
namespace {

// Rows of the 3N dimension handled at a time. A chunk of 256 x (P*E) doubles (5 MB for a
// 100 x 25 tensor) stays in cache while its centred copy feeds the Gram and mode-3 GEMMs;
// measured on the 2-core machine, 256 rows beat 1024 by a quarter and 4096 by 4x.
constexpr Eigen::Index kChunkRows = 256;

struct Chunk {
    Eigen::Index begin, rows;
};

std::vector<Chunk> chunks_of(Eigen::Index total) {
    std::vector<Chunk> out;
    for (Eigen::Index b = 0; b < total; b += kChunkRows) out.push_back({b, std::min(kChunkRows, total - b)});
    return out;
}

// Eigen-decomposition of a symmetric Gram matrix, eigenvalues descending, each eigenvector's
// largest entry made positive so the basis does not flip between runs or machines.
void sorted_eigen(const Eigen::MatrixXd& gram, Eigen::VectorXd& values, Eigen::MatrixXd& vectors) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(gram);
    if (solver.info() != Eigen::Success) throw Error("HOSVD: eigen-decomposition did not converge");
    const Eigen::Index n = gram.rows();
    values = solver.eigenvalues().reverse();
    vectors = solver.eigenvectors().rowwise().reverse();
    for (Eigen::Index i = 0; i < n; ++i) {
        values[i] = std::max(values[i], 0.0);  // Grams are PSD; negative values are round-off
        Eigen::Index arg;
        vectors.col(i).cwiseAbs().maxCoeff(&arg);
        if (vectors(arg, i) < 0) vectors.col(i) *= -1;
    }
}

int choose_rank(int requested, const Eigen::VectorXd& spectrum, double energy, int cap, int mode_size, const char* what) {
    if (requested > 0) {
        if (requested > mode_size)
            throw InputError(std::string(what) + " rank " + std::to_string(requested) + " exceeds the " + std::to_string(mode_size) +
                             " available");
        return requested;
    }
    int rank = rank_for_energy(spectrum, energy);
    if (cap > 0) rank = std::min(rank, cap);
    return std::max(1, std::min(rank, mode_size));
}

}  // namespace

int rank_for_energy(const Eigen::VectorXd& descending_eigenvalues, double fraction) {
    const double total = descending_eigenvalues.sum();
    if (total <= 0) return 1;
    double running = 0;
    for (Eigen::Index i = 0; i < descending_eigenvalues.size(); ++i) {
        running += descending_eigenvalues[i];
        if (running >= fraction * total * (1 - 1e-12)) return static_cast<int>(i + 1);
    }
    return static_cast<int>(descending_eigenvalues.size());
}

std::string describe_rank_choice(const Hosvd& h, const RankChoice& ranks) {
    auto percent = [](double fraction) {
        char text[32];
        std::snprintf(text, sizeof text, "%.4g%%", 100 * fraction);
        return std::string(text);
    };
    auto kept = [](const Eigen::VectorXd& spectrum, int rank) {
        const double total = spectrum.sum();
        return total > 0 ? spectrum.head(rank).sum() / total : 1.0;
    };
    std::string out = "L2 = " + std::to_string(h.person_rank());
    if (ranks.person_rank > 0)
        out += " as asked for";
    else
        out += ", the smallest holding " + percent(ranks.person_energy) + " of the mode-2 energy";
    out += "; L3 = " + std::to_string(h.expression_rank());
    if (ranks.expression_rank > 0) return out + " as asked for";
    const int by_energy = rank_for_energy(h.expression_spectrum, ranks.expression_energy);
    if (by_energy <= h.expression_rank())
        return out + ", the smallest holding " + percent(ranks.expression_energy) + " of the mode-3 energy";
    return out + " (" + percent(kept(h.expression_spectrum, h.expression_rank())) + " of the mode-3 energy), capped at " +
           (ranks.expression_rank_cap > 0 && h.expression_rank() == ranks.expression_rank_cap ? "emotions + 1" : "E - 1") + " (" +
           percent(ranks.expression_energy) + " would take " + std::to_string(by_energy) + ")";
}

double Hosvd::kept_energy() const { return projected.squaredNorm(); }

Hosvd compute_hosvd(const Eigen::MatrixXd& shapes, int P, int E, const RankChoice& ranks) {
    if (P < 1 || E < 1 || shapes.cols() != static_cast<Eigen::Index>(P) * E) throw Error("HOSVD: shape matrix does not have P*E columns");
    const Eigen::Index rows = shapes.rows();
    Eigen::VectorXd mean_shape(rows);  // row by row, so each chunk of pass 1 computes its own part

    const std::vector<Chunk> chunks = chunks_of(rows);
    const int threads = omp_get_max_threads();
    std::vector<Eigen::MatrixXd> gram2(threads, Eigen::MatrixXd::Zero(P, P));
    std::vector<Eigen::MatrixXd> gram3(threads, Eigen::MatrixXd::Zero(E, E));

    // Pass 1: Gram matrices of the mode-2 and mode-3 unfoldings of the centred tensor.
#pragma omp parallel
    {
        const int t = omp_get_thread_num();
        Eigen::MatrixXd centred;
        // A static schedule gives every thread the same chunks on every run, so the partial Grams
        // and hence the model are bit-identical from run to run (for a given thread count).
#pragma omp for schedule(static)
        for (long c = 0; c < static_cast<long>(chunks.size()); ++c) {
            const Chunk& ch = chunks[static_cast<size_t>(c)];
            centred = shapes.middleRows(ch.begin, ch.rows);
            mean_shape.segment(ch.begin, ch.rows) = centred.rowwise().mean();
            centred.colwise() -= mean_shape.segment(ch.begin, ch.rows);
            for (int e = 0; e < E; ++e) {
                auto block = centred.middleCols(static_cast<Eigen::Index>(e) * P, P);
                gram2[t].selfadjointView<Eigen::Lower>().rankUpdate(block.transpose());
            }
            // Column-major (rows x P*E) is also ((rows*P) x E): rows (coordinate, person).
            Eigen::Map<const Eigen::MatrixXd> by_expression(centred.data(), ch.rows * P, E);
            gram3[t].selfadjointView<Eigen::Lower>().rankUpdate(by_expression.transpose());
        }
    }
    Eigen::MatrixXd g2 = Eigen::MatrixXd::Zero(P, P), g3 = Eigen::MatrixXd::Zero(E, E);
    for (int t = 0; t < threads; ++t) {
        g2 += gram2[t];
        g3 += gram3[t];
    }
    Hosvd h = hosvd_from_mode_grams(g2.selfadjointView<Eigen::Lower>(), g3.selfadjointView<Eigen::Lower>(), ranks);
    h.mean_shape = std::move(mean_shape);
    const Eigen::Index L2 = h.person_rank(), L3 = h.expression_rank();

    // Pass 2: M = W x3 U3^T x2 U2^T, chunk by chunk (each chunk owns its rows of M).
    h.projected.resize(rows, L2 * L3);
#pragma omp parallel
    {
        Eigen::MatrixXd centred;
#pragma omp for schedule(dynamic)
        for (long c = 0; c < static_cast<long>(chunks.size()); ++c) {
            const Chunk& ch = chunks[static_cast<size_t>(c)];
            centred = shapes.middleRows(ch.begin, ch.rows);
            centred.colwise() -= h.mean_shape.segment(ch.begin, ch.rows);
            h.projected.middleRows(ch.begin, ch.rows) = times_core_kron(centred, h.person_basis, h.expression_basis);
        }
    }
    return h;
}

namespace {

Eigen::MatrixXd gram_of_columns(const Eigen::MatrixXd& basis) {
    Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(basis.cols(), basis.cols());
    gram.selfadjointView<Eigen::Lower>().rankUpdate(basis.transpose());
    return gram.selfadjointView<Eigen::Lower>();
}

Eigen::MatrixXd isometric_coordinates_from_gram(const Eigen::MatrixXd& basis_gram, const Eigen::MatrixXd& coefficients) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(basis_gram);
    if (solver.info() != Eigen::Success) throw Error("HOSVD: eigen-decomposition of the basis Gram did not converge");
    const Eigen::VectorXd root = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
    return root.asDiagonal() * (solver.eigenvectors().transpose() * coefficients);
}

}  // namespace

Eigen::MatrixXd isometric_coordinates(const Eigen::MatrixXd& basis, const Eigen::MatrixXd& coefficients) {
    return isometric_coordinates_from_gram(gram_of_columns(basis), coefficients);
}

Hosvd compute_hosvd_factored(const Eigen::VectorXd& offset, const Eigen::MatrixXd& basis, const Eigen::MatrixXd& coefficients, int P, int E,
                             const RankChoice& ranks, Eigen::MatrixXd* core_gram) {
    if (P < 1 || E < 1 || coefficients.cols() != static_cast<Eigen::Index>(P) * E || coefficients.rows() != basis.cols() ||
        basis.rows() != offset.size())
        throw Error("HOSVD: factored shapes do not have P*E columns");
    // Centred shapes are basis * X. With the basis Gram B^T B = V L V^T, Z = L^(1/2) V^T X has the
    // same inner products between columns as the shapes themselves (Z^T Z = X^T B^T B X), so the
    // mode-2 and mode-3 Grams, their eigenvectors and the energies come from the K x (P*E)
    // matrix Z; and M = basis * (X x2 U2^T x3 U3^T), a K x (L2*L3) product mapped out once.
    const Eigen::VectorXd mean_coefficients = coefficients.rowwise().mean();
    const Eigen::MatrixXd centred = coefficients.colwise() - mean_coefficients;
    const Eigen::MatrixXd basis_gram = gram_of_columns(basis);
    Hosvd h = compute_hosvd(isometric_coordinates_from_gram(basis_gram, centred), P, E, ranks);  // Z is centred already
    h.mean_shape = offset + basis * mean_coefficients;
    const Eigen::Index L2 = h.person_rank(), L3 = h.expression_rank();
    const Eigen::MatrixXd projected_coefficients = times_core_kron(centred, h.person_basis, h.expression_basis);
    h.projected.resize(basis.rows(), L2 * L3);
    advise_huge_pages(h.projected.data(), static_cast<size_t>(h.projected.size()) * sizeof(double));
    h.projected.noalias() = basis * projected_coefficients;
    // M^T M = C^T (B^T B) C: K x K algebra instead of a pass over M's 3N rows (a third of the
    // built-in cohort's training, and so of the viewer's start).
    if (core_gram) *core_gram = projected_coefficients.transpose() * basis_gram * projected_coefficients;
    return h;
}

Hosvd hosvd_from_mode_grams(const Eigen::MatrixXd& g2, const Eigen::MatrixXd& g3, const RankChoice& ranks) {
    const int P = static_cast<int>(g2.rows()), E = static_cast<int>(g3.rows());
    Hosvd h;
    h.total_energy = g2.trace();
    Eigen::MatrixXd v2, v3;
    sorted_eigen(g2, h.person_spectrum, v2);
    sorted_eigen(g3, h.expression_spectrum, v3);
    int cap3 = E > 1 ? E - 1 : 1;
    if (ranks.expression_rank_cap > 0) cap3 = std::min(cap3, ranks.expression_rank_cap);
    const int L2 = choose_rank(ranks.person_rank, h.person_spectrum, ranks.person_energy, 0, P, "person");
    const int L3 = choose_rank(ranks.expression_rank, h.expression_spectrum, ranks.expression_energy, cap3, E, "expression");
    h.person_basis = v2.leftCols(L2);
    h.expression_basis = v3.leftCols(L3);
    return h;
}

void times_core_kron(const Eigen::MatrixXd& X, const Eigen::MatrixXd& U2, const Eigen::MatrixXd& U3, Eigen::MatrixXd& out,
                     Eigen::MatrixXd& by_level3) {
    const Eigen::Index P = U2.rows(), E = U3.rows(), L2 = U2.cols(), L3 = U3.cols(), rows = X.rows();
    if (X.cols() != P * E) throw Error("HOSVD: matrix does not have P*E columns");
    // Column-major rows x (P*E) is also (rows*P) x E: rows (row, person).
    const Eigen::Map<const Eigen::MatrixXd> by_expression(X.data(), rows * P, E);
    by_level3.resize(rows * P, L3);
    by_level3.noalias() = by_expression * U3;  // (rows*P) x L3
    out.resize(rows, L2 * L3);
    for (Eigen::Index l3 = 0; l3 < L3; ++l3) {
        const Eigen::Map<const Eigen::MatrixXd> slice(by_level3.col(l3).data(), rows, P);
        out.middleCols(l3 * L2, L2).noalias() = slice * U2;
    }
}

Eigen::MatrixXd times_core_kron(const Eigen::MatrixXd& X, const Eigen::MatrixXd& U2, const Eigen::MatrixXd& U3) {
    Eigen::MatrixXd out, by_level3;
    times_core_kron(X, U2, U3, out, by_level3);
    return out;
}

Eigen::VectorXd core_kron(const Eigen::VectorXd& u2, const Eigen::VectorXd& u3) {
    Eigen::VectorXd k(u2.size() * u3.size());
    for (Eigen::Index l3 = 0; l3 < u3.size(); ++l3) k.segment(l3 * u2.size(), u2.size()) = u2 * u3[l3];
    return k;
}

Eigen::VectorXd contract(const Eigen::MatrixXd& projected, const Eigen::VectorXd& u2, const Eigen::VectorXd& u3) {
    if (projected.cols() != u2.size() * u3.size()) throw Error("contract: coefficient sizes do not match the model");
    return projected * core_kron(u2, u3);
}

}  // namespace apathy
