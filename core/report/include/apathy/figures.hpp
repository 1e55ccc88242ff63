#pragma once
// The report's figures, each as a Figure (written as SVG and PNG): the expression space with
// its lines and the point of apathy (paper Fig. 1), the mode spectra with the chosen ranks, the
// error distributions of Fig. 5, the classification confusion matrices and the lambda curve.
#include "apathy/experiments.hpp"
#include "apathy/model.hpp"
#include "apathy/plot.hpp"

#include <map>
#include <string>

namespace apathy {

/// The point of apathy's colour (red).
Colour apathy_colour();

/// Left: the first three expression coordinates (rows of U3) in an oblique view, as Fig. 1.
/// Right: the same points in the plane through apathy that best fits them. Lines from apathy
/// are solid over the training levels, dashed beyond and on the conjugate side.
Figure expression_space_figure(const Model& model);
/// Eigenvalues of the mode-2 and mode-3 Grams as fractions of the energy (log scale), the
/// kept ones filled, with the chosen ranks marked.
Figure mode_spectra_figure(const Model& model);
/// Fig. 5 (a)-(d) as cumulative distributions: fit, person transfer, expression transfer for
/// every model, and expression transfer of prop1 and prop2 alone.
Figure error_distributions_figure(const std::map<std::string, TransferErrors>& transfer);
/// One row-normalised matrix per rule, counts in the cells.
Figure confusion_figure(const std::map<std::string, Classification>& classification);
/// Mean expression-transfer error over the lambda grid (log scale), the chosen value marked.
Figure lambda_curve_figure(const LambdaCurve& curve);
/// The rank cross-validation through the chosen pair: the score and its transfer parts along L2
/// (at the chosen L3) and along L3 (at the chosen L2), the choice marked.
Figure rank_curves_figure(const RankSelection& ranks);

/// Projection of expression coordinates for Fig. 1's right panel: the plane through the point
/// of apathy spanned by the two leading principal directions of the points about it.
struct StarPlane {
    Eigen::VectorXd origin;  ///< the point of apathy (L3)
    Eigen::MatrixXd axes;    ///< L3 x 2, orthonormal
};
StarPlane star_plane(const Model& model);

}  // namespace apathy
