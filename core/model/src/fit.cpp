#include "apathy/fit.hpp"

#include "apathy/error.hpp"
#include "apathy/reading.hpp"
#include "reduced_problem.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>

namespace apathy {

FitMethod parse_fit_method(const std::string& name) {
    if (name == "baseline") return FitMethod::baseline;
    if (name == "prop1") return FitMethod::prop1;
    if (name == "prop2") return FitMethod::prop2;
    throw InputError("unknown fit method '" + name + "' (baseline, prop1 or prop2)");
}

const char* fit_method_name(FitMethod method) {
    switch (method) {
        case FitMethod::baseline:
            return "baseline";
        case FitMethod::prop1:
            return "prop1";
        case FitMethod::prop2:
            return "prop2";
    }
    return "?";
}

namespace {

// Tikhonov + sum-to-one over the weights p (length n) of the training rows of a basis U
// (n x L, orthonormal columns), with u = U^T p. Only u reaches the shape, so the part of p
// orthogonal to U's columns is solved in closed form, leaving an L-dimensional problem:
//   min lambda_t |u|^2 + lambda_s' (o^T u - 1)^2,  o = U^T 1,
//   lambda_s' = lambda_t lambda_s / (lambda_t + lambda_s |1 - U o|^2).
struct WeightPrior {
    const Eigen::MatrixXd& basis;
    double tikhonov, sum_to_one;
    Eigen::VectorXd ones_in_basis;  // o
    double outside = 0;             // |1 - U o|^2 = n - |o|^2
    double reduced_sum = 0;         // lambda_s'

    WeightPrior(const Eigen::MatrixXd& U, double lt, double ls) : basis(U), tikhonov(lt), sum_to_one(ls) {
        ones_in_basis = U.transpose() * Eigen::VectorXd::Ones(U.rows());
        outside = std::max(0.0, static_cast<double>(U.rows()) - ones_in_basis.squaredNorm());
        if (outside < 1e-9 * static_cast<double>(U.rows())) outside = 0;
        const double denominator = tikhonov + sum_to_one * outside;
        reduced_sum = denominator > 0 ? tikhonov * sum_to_one / denominator : (outside > 0 ? 0 : sum_to_one);
    }
    Eigen::VectorXd solve(Eigen::MatrixXd A, Eigen::VectorXd b) const {
        A.diagonal().array() += tikhonov;
        A.noalias() += reduced_sum * ones_in_basis * ones_in_basis.transpose();
        b += reduced_sum * ones_in_basis;
        Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
        if (ldlt.info() == Eigen::Success && ldlt.isPositive() && ldlt.rcond() > 1e-14) return ldlt.solve(b);
        return A.completeOrthogonalDecomposition().solve(b);
    }
    // The full weights p for a u, with the orthogonal part at its optimum.
    Eigen::VectorXd weights(const Eigen::VectorXd& u) const {
        const double s = ones_in_basis.dot(u);
        const double denominator = tikhonov + sum_to_one * outside;
        const double mu = denominator > 0 ? -sum_to_one * (s - 1) / denominator : (outside > 0 ? -(s - 1) / outside : 0);
        Eigen::VectorXd p = basis * u;
        if (outside > 0) p += mu * (Eigen::VectorXd::Ones(basis.rows()) - basis * ones_in_basis);
        return p;
    }
    double energy(const Eigen::VectorXd& p) const { return tikhonov * p.squaredNorm() + sum_to_one * std::pow(p.sum() - 1, 2); }
    // The prior in u-space is u^T Q u - 2 q^T u + const.
    Eigen::MatrixXd quadratic() const {
        Eigen::MatrixXd Q = reduced_sum * ones_in_basis * ones_in_basis.transpose();
        Q.diagonal().array() += tikhonov;
        return Q;
    }
    Eigen::VectorXd linear() const { return reduced_sum * ones_in_basis; }
};

// The exact minimiser of u^T A u - 2 b^T u for a positive semi-definite A (baseline: no prior).
Eigen::VectorXd least_squares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
    Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
    if (ldlt.info() == Eigen::Success && ldlt.isPositive() && ldlt.rcond() > 1e-13) return ldlt.solve(b);
    Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(A.rows(), A.cols());
    cod.setThreshold(1e-15);
    cod.compute(A);
    return cod.solve(b);
}

}  // namespace

double projected_relative_error(const Model& m, const Eigen::VectorXd& projection, double target_energy, const Eigen::VectorXd& u2,
                                const Eigen::VectorXd& u3) {
    if (target_energy <= 0) return 0;
    const Eigen::VectorXd k = core_kron(u2, u3);
    const double error = k.dot(m.core_gram() * k) - 2 * projection.dot(k) + target_energy;
    return std::sqrt(std::max(0.0, error) / target_energy);
}

FitResult fit_projected(const Model& model, const Eigen::VectorXd& projection, double target_energy, FitMethod method,
                        const FitOptions& options, const FitResult* prop1_fit) {
    return fit_reduced(model, {model.core_gram(), projection, target_energy, model.shape_scale()}, method, options, prop1_fit);
}

namespace {

double expression_scale(const ReducedTarget& target) {
    return target.expression_prior_scale > 0 ? target.expression_prior_scale : target.prior_scale;
}

// One fit of Eq. 2 in the core space, in the order it runs: a start (start), a few sweeps of
// alternating least squares (alternate), Levenberg-Marquardt until it converges (descend), and
// the result's derived fields (finish). The energy never increases from one step to the next.
class ReducedFit {
public:
    ReducedFit(const Model& model, const ReducedTarget& target, FitMethod method, const FitOptions& options)
        : model_(model),
          U2_(model.hosvd().person_basis),
          U3_(model.hosvd().expression_basis),
          problem_{target.gram, target.projection, target.energy, U2_.cols(), U3_.cols()},
          method_(method),
          options_(options),
          regularised_(method != FitMethod::baseline),
          person_prior_(U2_, regularised_ ? model.lambdas.person_tikhonov * target.prior_scale : 0,
                        regularised_ ? model.lambdas.person_sum * target.prior_scale : 0),
          expression_prior_(U3_, model.lambdas.expression_tikhonov * expression_scale(target),
                            model.lambdas.expression_sum * expression_scale(target)),
          axes_tikhonov_(model.lambdas.expression_tikhonov * expression_scale(target)),
          prior_scale_(target.prior_scale),
          person_row_scale_(U2_.norm() / std::sqrt(static_cast<double>(U2_.rows()))),
          expression_row_scale_(U3_.norm() / std::sqrt(static_cast<double>(U3_.rows()))) {
        result_.method = method;
    }

    // prop1 and the baseline start from the mean training person; prop1 from the mean training
    // expression, prop2 where `prop1_start` (the same target's prop1 fit) ends, the baseline from
    // the best rank-one fit of a training expression.
    void start(const FitResult* prop1_start) {
        result_.u2 = U2_.transpose() * Eigen::VectorXd::Constant(U2_.rows(), 1.0 / static_cast<double>(U2_.rows()));
        if (method_ == FitMethod::prop2) {
            // From apathy with the mean person, the joint problem on the apathy-centred axes has
            // poor local minima (expression-transfer errors above 2 in one fit in ten on the
            // built-in cohort).
            axes_ = model_.expression_to_axes(prop1_start->u3);
            result_.u3 = prop1_start->u3;
            result_.u2 = prop1_start->u2;
        } else {
            result_.u3 = U3_.transpose() * Eigen::VectorXd::Constant(U3_.rows(), 1.0 / static_cast<double>(U3_.rows()));
        }
        if (method_ == FitMethod::baseline) start_baseline();
        previous_ = total_energy();
    }

    // ALS (exact block minimisers) makes fast progress at first but crawls along the bilinear
    // valley (hundreds of sweeps on the built-in cohort): a few sweeps, then descend(). True when
    // the sweeps already converged.
    bool alternate() {
        const int sweeps = std::min(options_.max_iterations, 3);
        Eigen::MatrixXd A;
        Eigen::VectorXd b;
        for (result_.iterations = 1; result_.iterations <= sweeps; ++result_.iterations) {
            problem_.person_system(result_.u3, A, b);
            result_.u2 = regularised_ ? person_prior_.solve(A, b) : least_squares(A, b);
            result_.energy.push_back(total_energy());

            problem_.expression_system(result_.u2, A, b);
            if (method_ == FitMethod::baseline) {
                result_.u3 = least_squares(A, b);
            } else if (method_ == FitMethod::prop1) {
                result_.u3 = expression_prior_.solve(A, b);
            } else {  // prop2: u3 = a + U3~ c, Tikhonov on c
                const Eigen::MatrixXd& T = model_.pursuit().axes;
                Eigen::MatrixXd system = T.transpose() * A * T;
                system.diagonal().array() += axes_tikhonov_;
                axes_ = system.ldlt().solve(T.transpose() * (b - A * model_.star().apathy));
                result_.u3 = model_.star().apathy + T * axes_;
            }
            if (method_ == FitMethod::baseline) rebalance();
            const double current = total_energy();
            result_.energy.push_back(current);
            if (previous_ - current <= options_.tolerance * std::max(previous_, 1e-300)) return true;
            previous_ = current;
        }
        return false;
    }

    // A damped Gauss-Newton (Levenberg-Marquardt) step on (u2, u3) jointly (on (u2, c) for prop2)
    // until the energy stops falling; steps that would raise it are rejected.
    void descend() {
        const Eigen::Index L2 = U2_.cols(), L3 = U3_.cols();
        const bool on_axes = method_ == FitMethod::prop2;
        const Eigen::MatrixXd& T = model_.pursuit().axes;
        Eigen::MatrixXd prior = Eigen::MatrixXd::Zero(L2 + L3, L2 + L3);  // u^T Q u - 2 q^T u
        Eigen::VectorXd prior_linear = Eigen::VectorXd::Zero(L2 + L3);
        if (regularised_) {
            prior.topLeftCorner(L2, L2) = person_prior_.quadratic();
            prior_linear.head(L2) = person_prior_.linear();
        }
        if (method_ == FitMethod::prop1) {
            prior.bottomRightCorner(L3, L3) = expression_prior_.quadratic();
            prior_linear.tail(L3) = expression_prior_.linear();
        }
        if (on_axes) prior.bottomRightCorner(L3, L3).diagonal().array() += axes_tikhonov_;
        auto parameters = [&] {
            Eigen::VectorXd theta(L2 + L3);
            theta << result_.u2, (on_axes ? axes_ : result_.u3);
            return theta;
        };
        auto set_parameters = [&](const Eigen::VectorXd& theta) {
            result_.u2 = theta.head(L2);
            if (on_axes) {
                axes_ = theta.tail(L3);
                result_.u3 = model_.star().apathy + T * axes_;
            } else {
                result_.u3 = theta.tail(L3);
            }
        };
        Eigen::MatrixXd S;
        Eigen::VectorXd G;
        // Marquardt's damping, relative to the system's own diagonal: lambda * |S_ii| (plus a
        // floor for a zero diagonal). An absolute damping (lambda (1 + |S_ii|), lambda = 1e-4 mean
        // |S_ii|) grows with the square of the data's scale and spent the first ten steps of a fit
        // of millimetre data shrinking itself.
        double damping = 1e-3, floor = 0;
        bool converged = false;
        for (; result_.iterations <= options_.max_iterations; ++result_.iterations) {
            const Eigen::VectorXd theta = parameters();
            problem_.joint_system(result_.u2, result_.u3, S, G);
            if (on_axes) {  // chain rule through u3 = a + T c
                S.rightCols(L3) = S.rightCols(L3) * T;
                S.bottomRows(L3) = T.transpose() * S.bottomRows(L3);
                G.tail(L3) = T.transpose() * G.tail(L3);
            }
            S += prior;
            G += prior * theta - prior_linear;
            if (floor == 0) floor = std::max(1e-12 * S.diagonal().cwiseAbs().mean(), 1e-300);
            bool accepted = false;
            for (int attempt = 0; attempt < 30 && !accepted; ++attempt) {
                Eigen::MatrixXd damped = S;
                damped.diagonal().array() += damping * (S.diagonal().cwiseAbs().array() + floor);
                set_parameters(theta - damped.ldlt().solve(G));
                const double current = total_energy();
                if (std::isfinite(current) && current < previous_) {
                    accepted = true;
                    damping = std::max(damping / 3, 1e-15);
                    result_.energy.push_back(current);
                    const bool done = previous_ - current <= options_.tolerance * std::max(previous_, 1e-300);
                    previous_ = current;
                    if (done) converged = true;
                } else {
                    damping *= 4;
                }
            }
            if (!accepted) {  // no descent left at machine precision: this is the minimum
                set_parameters(theta);
                converged = true;
            }
            if (converged) break;
        }
    }

    FitResult finish() {
        result_.iterations = std::min(result_.iterations, options_.max_iterations);
        if (method_ == FitMethod::baseline) rebalance();
        if (regularised_) result_.p2 = person_prior_.weights(result_.u2);
        if (method_ == FitMethod::prop1) result_.p3 = expression_prior_.weights(result_.u3);
        if (model_.pursuit().axes.size() > 0) result_.axes = model_.expression_to_axes(result_.u3);
        result_.relative_error =
            problem_.target_energy > 0 ? std::sqrt(problem_.shape_energy(result_.u2, result_.u3) / problem_.target_energy) : 0.0;
        // Read through the star (reading.hpp), never through the fit's expression prior.
        if (options_.reading != FitReading::none) {
            // The model's person prior for every method (the baseline's fit has none, but its reading does).
            const PersonPrior prior = person_prior(model_, prior_scale_);
            result_.reading = read_expression(model_, {problem_.gram, problem_.projection, problem_.target_energy, 1.0}, result_.u2, &prior,
                                              options_.reading == FitReading::full ? PersonAnchor::training_persons : PersonAnchor::prior);
        }
        return std::move(result_);
    }

private:
    // From the mean rows, unregularised ALS tends to stall in the valleys of the ill-conditioned
    // Eq. 2 (relative errors of 0.3 on exact data). It starts instead from the training expression
    // whose rank-one fit (with u2 solved for) explains w best.
    void start_baseline() {
        double best = std::numeric_limits<double>::infinity();
        Eigen::MatrixXd A;
        Eigen::VectorXd b;
        for (Eigen::Index j = 0; j < U3_.rows(); ++j) {
            const Eigen::VectorXd u3 = U3_.row(j).transpose();
            problem_.person_system(u3, A, b);
            const Eigen::VectorXd u2 = least_squares(A, b);
            const double e = problem_.shape_energy(u2, u3);
            if (e < best) {
                best = e;
                result_.u2 = u2;
                result_.u3 = u3;
            }
        }
    }

    double total_energy() const {
        double e = problem_.shape_energy(result_.u2, result_.u3);
        if (method_ == FitMethod::baseline) return e;
        e += person_prior_.energy(person_prior_.weights(result_.u2));
        if (method_ == FitMethod::prop1) e += expression_prior_.energy(expression_prior_.weights(result_.u3));
        if (method_ == FitMethod::prop2) e += axes_tikhonov_ * axes_.squaredNorm();
        return e;
    }

    // Eq. 2 is invariant under (a u2, u3 / a); without a prior ALS drifts along that valley
    // towards huge u2 and tiny u3 and stalls, and where Levenberg-Marquardt stops along it depends
    // on rounding. Rebalancing to the training rows' scale leaves the shape, hence the energy,
    // unchanged, and makes the split (and so the transfer errors) a function of the shape alone.
    void rebalance() {
        const double n2 = result_.u2.norm() / person_row_scale_, n3 = result_.u3.norm() / expression_row_scale_;
        if (n2 > 0 && n3 > 0) {
            const double a = std::sqrt(n3 / n2);
            result_.u2 *= a;
            result_.u3 /= a;
        }
    }

    const Model& model_;
    const Eigen::MatrixXd& U2_;
    const Eigen::MatrixXd& U3_;
    const ReducedProblem problem_;
    const FitMethod method_;
    const FitOptions& options_;
    const bool regularised_;
    const WeightPrior person_prior_, expression_prior_;
    const double axes_tikhonov_;
    const double prior_scale_;
    const double person_row_scale_, expression_row_scale_;
    FitResult result_;
    Eigen::VectorXd axes_;  // prop2's apathy-centred coordinates c (u3 = a + U3~ c)
    double previous_ = 0;   // the energy after the last accepted step
};

}  // namespace

PersonPrior person_prior(const Model& model, double prior_scale) {
    const WeightPrior prior(model.hosvd().person_basis, model.lambdas.person_tikhonov * prior_scale,
                            model.lambdas.person_sum * prior_scale);
    return {prior.quadratic(), prior.linear()};
}

FitResult fit_reduced(const Model& model, const ReducedTarget& target, FitMethod method, const FitOptions& options,
                      const FitResult* prop1_fit) {
    const Eigen::Index L2 = model.hosvd().person_rank(), L3 = model.hosvd().expression_rank();
    if (target.gram.rows() != L2 * L3 || target.gram.cols() != target.gram.rows())
        throw Error("fit: Gram matrix size does not match the model");
    if (target.projection.size() != L2 * L3) throw Error("fit: projection size does not match the model");
    if (method == FitMethod::prop2 && model.pursuit().axes.size() == 0)
        throw InputError("prop2 needs the apathy-centred basis, which this model lacks (no emotion levels)");

    // prop2 starts from the same target's prop1 fit (a landmark fit's, not a dense one's:
    // target.gram, not core_gram), the caller's when it has one.
    FitResult prop1_start;
    if (method == FitMethod::prop2 && !prop1_fit) {
        prop1_start = fit_reduced(model, target, FitMethod::prop1, options);
        prop1_fit = &prop1_start;
    }
    ReducedFit fit(model, target, method, options);
    fit.start(prop1_fit);
    if (!fit.alternate()) fit.descend();
    return fit.finish();
}

FitResult fit_shape(const Model& model, const Eigen::VectorXd& shape, FitMethod method, const FitOptions& options) {
    if (shape.size() != model.hosvd().mean_shape.size())
        throw InputError("shape has " + std::to_string(shape.size() / 3) + " vertices, the model " + std::to_string(model.vertex_count()));
    if (!shape.allFinite()) throw InputError("shape has a non-finite coordinate");
    const Eigen::VectorXd target = shape - model.hosvd().mean_shape;
    const Eigen::VectorXd projection = model.hosvd().projected.transpose() * target;
    return fit_projected(model, projection, target.squaredNorm(), method, options);
}

}  // namespace apathy
