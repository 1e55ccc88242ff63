#pragma once
// The model layer's kernels that the report layer's cross-validation folds reuse (they build a
// fold's HOSVD from Gram matrices and its model without forming the core): shared between the
// layers, not installed, not part of the API.
#include "apathy/hosvd.hpp"
#include "apathy/model.hpp"

namespace apathy {

/// The factors of a truncated HOSVD from the Gram matrices of the centred tensor's mode-2 (P x P)
/// and mode-3 (E x E) unfoldings: spectra, the ranks `ranks` chooses, U2, U3 and the total energy
/// (the trace). `projected` is left empty for the caller, who has the shapes in some form.
Hosvd hosvd_from_mode_grams(const Eigen::MatrixXd& person_gram, const Eigen::MatrixXd& expression_gram, const RankChoice& ranks);

/// X (U3 (x) U2) for X of rows x (P*E) (column p + P*e): rows x (L2*L3), column l2 + L2*l3, the
/// order of M's columns. It is M for X the centred shapes. Two GEMMs: X is read once.
Eigen::MatrixXd times_core_kron(const Eigen::MatrixXd& X, const Eigen::MatrixXd& person_basis, const Eigen::MatrixXd& expression_basis);
/// The same into `out`, with `workspace` for the intermediate product: both keep their storage
/// between calls of the same sizes (for loops over folds, where fresh pages cost more than the
/// products).
void times_core_kron(const Eigen::MatrixXd& X, const Eigen::MatrixXd& person_basis, const Eigen::MatrixXd& expression_basis,
                     Eigen::MatrixXd& out, Eigen::MatrixXd& workspace);

/// Z = L^(1/2) V^T X for the basis Gram B^T B = V L V^T: K x columns coordinates with the same
/// inner products as the shapes B X themselves (Z^T Z = X^T B^T B X), for factored shapes.
Eigen::MatrixXd isometric_coordinates(const Eigen::MatrixXd& basis, const Eigen::MatrixXd& coefficients);

/// The ranks training asks the HOSVD for: `requested`, with the automatic expression rank capped at
/// emotions + 1 (see RankChoice).
RankChoice training_ranks(const std::vector<ExpressionLabel>& expressions, const RankChoice& requested);

/// Whether a model from its HOSVD gets its apathy-centred axes (the costly part of a model at
/// L3 = 12; rank cross-validation reads the star and needs none).
enum class PursuitAxes { compute, skip };

/// A model from its HOSVD and the labels of the data it came from: the star, the pursuit basis and
/// core_gram(), which is M^T M from hosvd.projected or, when given, `core_gram` (cross-validation
/// folds compute it from the shapes' Gram matrix and never form M). With PursuitAxes::skip the model
/// has no apathy-centred axes (for rank cross-validation, which needs none).
Model model_from_hosvd(const Dataset& labels, Hosvd hosvd, const Lambdas& lambdas, Eigen::MatrixXd core_gram = {},
                       PursuitAxes axes = PursuitAxes::compute);

}  // namespace apathy
