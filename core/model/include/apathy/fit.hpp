#pragma once
// Fitting person and expression coefficients to a new shape (paper Sec. II-III, Eq. 2-5).
#include "apathy/model.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace apathy {

enum class FitMethod {
    baseline,  ///< Eq. 2: unregularised alternating least squares on u2, u3
    prop1,     ///< Eq. 5: Tikhonov and sum-to-one on p2 and p3
    prop2,     ///< prop1 with u3 = apathy + U3~ c and Tikhonov on c (pulls towards apathy)
};

FitMethod parse_fit_method(const std::string& name);
const char* fit_method_name(FitMethod method);

/// How much of the reading (reading.hpp) a fit makes: `full` (the strength settled by the
/// training persons: what a user reads), `emotion` (the emotion, clarity and the neutral test,
/// the strength relative to the average style: for cross-validation loops, a tenth of the cost),
/// or `none` (fits read for their coefficients alone: FitResult::reading stays empty).
enum class FitReading { full, emotion, none };

struct FitOptions {
    int max_iterations = 500;
    double tolerance = 1e-10;  ///< stop when the energy drops by less than this fraction
    FitReading reading = FitReading::full;
};

struct FitResult {
    FitMethod method = FitMethod::prop1;
    Eigen::VectorXd u2, u3;      ///< model coefficients (L2, L3)
    Eigen::VectorXd p2;          ///< P weights over training persons (prop1, prop2)
    Eigen::VectorXd p3;          ///< E weights over training expressions (prop1)
    Eigen::VectorXd axes;        ///< apathy-centred axis coordinates c of u3 (when the model has them)
    std::vector<double> energy;  ///< total energy after each ALS step (non-increasing)
    int iterations = 0;
    double relative_error = 0;  ///< Eq. 7 on the mean-corrected shape
    StarReading reading;        ///< the emotion and strength read off the star (reading.hpp)
};

/// Fits a shape (3N absolute coordinates in the model's vertex order): alternating least squares
/// first (each half-step the exact minimiser of a convex quadratic in u2 or in u3), then damped
/// Gauss-Newton (Levenberg-Marquardt) steps on both blocks jointly until the energy stops falling.
/// Every step is accepted only when it lowers the energy, which is evaluated exactly, so the
/// energy never increases.
FitResult fit_shape(const Model& model, const Eigen::VectorXd& shape, FitMethod method, const FitOptions& options = {});

/// The same fit from the precomputed projection g = M^T (shape - W0) and |shape - W0|^2,
/// for callers (leave-one-out loops, landmark fitting) that form them differently.
/// prop2 starts where prop1 ends: `prop1_fit`, the prop1 fit of the same target, saves fitting it
/// again (it is fitted when null).
FitResult fit_projected(const Model& model, const Eigen::VectorXd& projection, double target_energy, FitMethod method,
                        const FitOptions& options = {}, const FitResult* prop1_fit = nullptr);

/// Eq. 7 for the shape W0 + M (u3 (x) u2) against a shape w given by its projection g = M^T (w - W0)
/// and energy |w - W0|^2: ||M k - (w - W0)|| / |w - W0| = sqrt(k^T H k - 2 g^T k + |w - W0|^2) / |w - W0|
/// with H the model's core_gram, no pass over M (0 for a zero target).
double projected_relative_error(const Model& model, const Eigen::VectorXd& projection, double target_energy, const Eigen::VectorXd& u2,
                                const Eigen::VectorXd& u3);

/// A fit's data term in the core space: |B k - y|^2 = k^T H k - 2 g^T k + |y|^2 for k = u3 (x) u2,
/// for any linear observation B of the mean-corrected shape (B = M for a dense shape; a camera
/// times M's landmark rows for 2D points). The priors are weighted by lambda * prior_scale, the
/// data term's size for a typical training shape (Model::shape_scale() for dense shapes).
struct ReducedTarget {
    const Eigen::MatrixXd& gram;        ///< H = B^T B (L2*L3 square)
    const Eigen::VectorXd& projection;  ///< g = B^T y
    double energy;                      ///< |y|^2
    double prior_scale;
    /// The expression priors' own scale where it differs from the person's (0: prior_scale): a
    /// photo's few points need a firm prior on who it is but a light one on what the face does.
    double expression_prior_scale = 0;
};
FitResult fit_reduced(const Model& model, const ReducedTarget& target, FitMethod method, const FitOptions& options = {},
                      const FitResult* prop1_fit = nullptr);

}  // namespace apathy
