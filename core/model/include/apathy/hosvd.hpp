#pragma once
// Truncated HOSVD of the mean-corrected shape tensor (paper Eq. 1-2).
//
// Mode 1 (coordinates) is never decomposed: we keep M = W x2 U2^T x3 U3^T, which equals
// S x1 U1 for full L1, so no 3N x 3N matrix is ever formed. U2 and U3 come from the
// P x P and E x E Gram matrices of the mode-2 and mode-3 unfoldings.
#include <Eigen/Core>
#include <string>

namespace apathy {

/// How the person rank L2 and expression rank L3 are chosen.
///
/// Criterion (documented in docs/MODEL.md): the smallest rank whose eigenvalues hold at
/// least `*_energy` of the mode's energy. The automatic expression rank is further capped at
/// `expression_rank_cap` (the caller passes emotions + 1: a pure star of K lines and a neutral
/// point spans K + 1 dimensions, and any dimension beyond that only adds noise that hides the
/// star) and at E - 1 (at full rank the rows of U3 are orthonormal and the star is invisible).
/// A positive `person_rank` / `expression_rank` overrides the criterion.
struct RankChoice {
    int person_rank = 0;
    int expression_rank = 0;
    double person_energy = 0.999;
    double expression_energy = 0.99;
    int expression_rank_cap = 0;  ///< 0 = no cap beyond E - 1
};

struct Hosvd {
    Eigen::VectorXd mean_shape;           ///< W0: mean over all persons and expressions (3N)
    Eigen::MatrixXd person_basis;         ///< U2: P x L2, orthonormal columns
    Eigen::MatrixXd expression_basis;     ///< U3: E x L3, orthonormal columns
    Eigen::MatrixXd projected;            ///< M: 3N x (L2*L3), column l2 + L2*l3
    Eigen::VectorXd person_spectrum;      ///< all P eigenvalues of the mode-2 Gram, descending
    Eigen::VectorXd expression_spectrum;  ///< all E eigenvalues of the mode-3 Gram, descending
    double total_energy = 0;              ///< ||W||^2 of the mean-corrected tensor

    int person_rank() const { return static_cast<int>(person_basis.cols()); }
    int expression_rank() const { return static_cast<int>(expression_basis.cols()); }
    /// ||M||^2: the energy the truncated model keeps; total_energy - kept_energy() is the
    /// squared reconstruction error of the training tensor.
    double kept_energy() const;
};

/// One line on how `ranks` (as training applied them, caps included) gave the HOSVD's ranks: asked
/// for, or the energy shares and caps, e.g. "L2 = 27 holds 99.9% of the mode-2 energy; L3 = 5 ...".
std::string describe_rank_choice(const Hosvd& hosvd, const RankChoice& ranks);

/// Smallest rank whose leading eigenvalues reach `fraction` of the sum (at least 1).
int rank_for_energy(const Eigen::VectorXd& descending_eigenvalues, double fraction);

/// Truncated HOSVD of a 3N x (P*E) shape matrix (column p + P*e). Memory beyond the input:
/// O(3N * L2 * L3) for M plus per-thread chunks; the centred tensor is never materialised.
Hosvd compute_hosvd(const Eigen::MatrixXd& shapes, int person_count, int expression_count, const RankChoice& ranks);

/// The same HOSVD of shapes given as offset + basis * coefficients (3N, 3N x K, K x P*E), with
/// work and memory of O(3N * K * L2 * L3) beyond the basis: the 3N x (P*E) shapes are never formed.
/// Equal to compute_hosvd of the formed shapes up to rounding. With `core_gram`, also M^T M
/// (the model's core Gram), from the basis Gram rather than from M's rows.
Hosvd compute_hosvd_factored(const Eigen::VectorXd& offset, const Eigen::MatrixXd& basis, const Eigen::MatrixXd& coefficients,
                             int person_count, int expression_count, const RankChoice& ranks, Eigen::MatrixXd* core_gram = nullptr);

/// u3 (x) u2, the coefficients of the core's columns: entry l2 + L2*l3 = u2[l2] * u3[l3], the
/// order of M's columns (so M * core_kron(u2, u3) = M x2 u2^T x3 u3^T).
Eigen::VectorXd core_kron(const Eigen::VectorXd& u2, const Eigen::VectorXd& u3);

/// The mean-corrected shape for coefficient vectors u2 (L2) and u3 (L3), paper Eq. 2:
/// M x2 u2^T x3 u3^T (add mean_shape for the shape itself).
Eigen::VectorXd contract(const Eigen::MatrixXd& projected, const Eigen::VectorXd& u2, const Eigen::VectorXd& u3);

}  // namespace apathy
