#pragma once
// Reading a face's emotion and strength off the star, so that a face the model made reads back
// what it was made with. A fit's coefficients are shrunk by its priors (the priors serve
// transfer); the reading is not: with the person held at the fitted coefficients, each emotion
// line gets the position along it that explains the face best, with no prior. See docs/MODEL.md,
// "Reading an expression".
#include "apathy/fit.hpp"
#include "apathy/model.hpp"
#include "apathy/star.hpp"

#include <Eigen/Core>

namespace apathy {

/// Above this off_star a face is not read as one emotion: it lies closer to the plane of its two
/// nearest lines (Clarity::between) or to none of them (Clarity::unclear).
constexpr double kClearOffStar = 0.3;

/// Where the person comes from while a face is read. `given`: held at the coefficients given (up
/// to scale), for a face whose person is known (the viewer's). `prior`: refitted on each line
/// under the person prior, which gives the emotion and how clearly, and a strength relative to the
/// training persons' average expression style: one shape leaves a person's style and the strength
/// in trade (a person who smiles more, smiling less). `training_persons`: that, with the strength
/// then refined with the person a convex combination of the training persons, which settles the
/// trade, so that a face the model made of training persons or mixes of them reads back its
/// strength (about ten times the cost of `prior`).
enum class PersonAnchor { given, prior, training_persons };

/// A fit's prior on the person coefficients as u2^T quadratic u2 - 2 linear^T u2.
struct PersonPrior {
    Eigen::MatrixXd quadratic;
    Eigen::VectorXd linear;
};

/// The model's person prior (its lambdas' Tikhonov and sum-to-one on the person weights) for a
/// target whose typical training shape has data term `prior_scale` (ReducedTarget::prior_scale).
PersonPrior person_prior(const Model& model, double prior_scale);

/// Reads the expression of a fitted target (a dense shape, or 2D landmarks through a camera). For
/// each emotion line k, the face W0 + M ((a + t d_k) (x) u2) is fitted to the target by least
/// squares in the position t (no prior) and the person u2 as `anchor` says, from the fitted
/// person `u2`. The fit's own expression never enters: its prior shrank it (prop1, prop2), or its
/// scale was free (the baseline), so the strength means the same for every method. The line with
/// the least residual is read. How far the face lies off the star is measured against the best
/// unconstrained expression at the line's person, in the target's own metric.
/// `line` >= 0: that line is read whatever its residual (another reader chose it), the nearest of
/// the others as the second line.
StarReading read_expression(const Model& model, const ReducedTarget& target, const Eigen::VectorXd& u2,
                            const PersonPrior* person_prior = nullptr, PersonAnchor anchor = PersonAnchor::training_persons, int line = -1);

/// The reading of the model's own face W0 + M (u3 (x) u2) (the viewer's read-out).
StarReading read_face(const Model& model, const Eigen::VectorXd& u2, const Eigen::VectorXd& u3);

}  // namespace apathy
