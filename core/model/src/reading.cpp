#include "apathy/reading.hpp"

#include "nonnegative_least_squares.hpp"
#include "reduced_problem.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace apathy {
namespace {

// The data energy at the person u2 as a quadratic in u3: e(u3) = u3^T A u3 - 2 b^T u3 + c.
struct ExpressionQuadratic {
    Eigen::MatrixXd A;
    Eigen::VectorXd b;
    double c = 0;

    // The least energy over u3 = B z (the columns of B span the allowed expressions) and its z.
    double least_over(const Eigen::MatrixXd& B, Eigen::VectorXd* z_out = nullptr) const {
        const Eigen::MatrixXd normal = B.transpose() * A * B;
        const Eigen::VectorXd rhs = B.transpose() * b;
        const Eigen::VectorXd z = normal.completeOrthogonalDecomposition().solve(rhs);
        if (z_out) *z_out = z;
        return energy(B * z);
    }
    double energy(const Eigen::VectorXd& u3) const { return u3.dot(A * u3) - 2 * b.dot(u3) + c; }
};

// The data energy with the expression on one line, u3 = a + t d, as a quadratic in u2 whose
// terms are polynomials in t: u2^T (Haa + 2t Had + t^2 Hdd) u2 - 2 (ga + t gd)^T u2 + c, plus
// the person prior u2^T Q u2 - 2 q^T u2 when there is one.
struct LineProblem {
    Eigen::MatrixXd Haa, Had, Hdd;
    Eigen::VectorXd ga, gd;
    double c = 0;
    const PersonPrior* prior = nullptr;

    Eigen::MatrixXd person_matrix(double t) const {
        Eigen::MatrixXd A = Haa + 2 * t * Had + t * t * Hdd;
        if (prior) A += prior->quadratic;
        return A;
    }
    Eigen::VectorXd person_vector(double t) const {
        Eigen::VectorXd b = ga + t * gd;
        if (prior) b += prior->linear;
        return b;
    }
    double energy(const Eigen::VectorXd& u2, double t) const { return u2.dot(person_matrix(t) * u2) - 2 * person_vector(t).dot(u2) + c; }
    // For the direction of u2 fixed: the best expression s (a + t d) in the plane of a and d, the
    // scale s moved onto u2 (the data term is bilinear: (s u3) (x) u2 = u3 (x) (s u2)). Exact in
    // both unknowns, so ALS does not crawl along the scale valley between person and expression.
    double rescale_and_position(Eigen::VectorXd& u2) const {
        Eigen::Matrix2d normal;
        normal << u2.dot(Haa * u2), u2.dot(Had * u2), u2.dot(Had * u2), u2.dot(Hdd * u2);
        const Eigen::Vector2d rhs(ga.dot(u2), gd.dot(u2));
        const Eigen::Vector2d z = normal.completeOrthogonalDecomposition().solve(rhs);  // (s, s t)
        // A negative scale is the model's own symmetry (-u2, -u3): the baseline's fit may land on it.
        if (std::abs(z[0]) > 1e-9 * z.norm()) {
            u2 *= z[0];
            return z[1] / z[0];
        }
        // The apathy face does not show at this person: t alone.
        return normal(1, 1) > 0 ? (rhs[1] - normal(0, 1)) / normal(1, 1) : 0;
    }
};

// The L2 x L2 blocks (x (x) I)^T H (y (x) I) for the core order of core_kron, and (x (x) I)^T g.
Eigen::MatrixXd times_expression(const Eigen::MatrixXd& H, const Eigen::VectorXd& x, Eigen::Index L2) {
    Eigen::MatrixXd right = Eigen::MatrixXd::Zero(H.rows(), L2);  // H (x (x) I)
    for (Eigen::Index c = 0; c < x.size(); ++c) right.noalias() += x[c] * H.middleCols(c * L2, L2);
    return right;
}
Eigen::MatrixXd contract(const Eigen::MatrixXd& right, const Eigen::VectorXd& x, Eigen::Index L2) {
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(L2, right.cols());
    for (Eigen::Index c = 0; c < x.size(); ++c) out.noalias() += x[c] * right.middleRows(c * L2, L2);
    return out;
}
Eigen::VectorXd contract(const Eigen::VectorXd& g, const Eigen::VectorXd& x, Eigen::Index L2) {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(L2);
    for (Eigen::Index c = 0; c < x.size(); ++c) out.noalias() += x[c] * g.segment(c * L2, L2);
    return out;
}

// The line problem of a + t direction, from H (a (x) I) (`right_a`, shared by every line).
LineProblem line_problem(const ReducedTarget& target, const Eigen::MatrixXd& right_a, const Eigen::VectorXd& apathy,
                         const Eigen::VectorXd& direction, Eigen::Index L2, const PersonPrior* prior) {
    const Eigen::MatrixXd right_d = times_expression(target.gram, direction, L2);
    LineProblem p{contract(right_a, apathy, L2),
                  contract(right_d, apathy, L2),
                  contract(right_d, direction, L2),
                  contract(target.projection, apathy, L2),
                  contract(target.projection, direction, L2),
                  target.energy,
                  prior};
    p.Had = 0.5 * (p.Had + p.Had.transpose()).eval();
    return p;
}

Eigen::VectorXd solve_person(const Eigen::MatrixXd& A, const Eigen::VectorXd& b) {
    Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
    if (ldlt.info() == Eigen::Success && ldlt.isPositive() && ldlt.rcond() > 1e-13) return ldlt.solve(b);
    return A.completeOrthogonalDecomposition().solve(b);
}

// The strengths a reading may take: beyond these a line no longer constrains a face (fit_line).
constexpr double kLowestLevel = -6, kHighestLevel = 12;

// One line's fit: the person and the position t along the line, jointly, from the fitted person.
struct LineFit {
    int line = -1;
    double t = 0, energy = 0;
    Eigen::VectorXd u2;
};

LineFit fit_line(const ReducedTarget& target, const Eigen::MatrixXd& right_a, const StarStructure& star, int line,
                 const Eigen::VectorXd& u2_fitted, const PersonPrior* prior, PersonAnchor anchor) {
    const Eigen::VectorXd& apathy = star.apathy;
    const Eigen::VectorXd& direction = star.lines[static_cast<size_t>(line)].direction;
    const Eigen::Index L2 = u2_fitted.size();
    const LineProblem p = line_problem(target, right_a, apathy, direction, L2, prior);
    LineFit fit{line, 0, 0, u2_fitted};
    if (anchor == PersonAnchor::given) {  // the person is known: only its scale and the position
        fit.t = p.rescale_and_position(fit.u2);
        fit.energy = p.energy(fit.u2, fit.t);
        if (prior) fit.energy -= fit.u2.dot(prior->quadratic * fit.u2) - 2 * prior->linear.dot(fit.u2);
        return fit;
    }
    // The person is solved exactly for each t: e(t) = min over u2 of the energy, minimised by a
    // safeguarded Newton iteration from the fitted person's best position. (Alternating person
    // and position crawls: on the built-in face a training person's style modes trade smile
    // strength for person coefficients, so the valley between them is long and flat.)
    auto solve_at = [&](double t, Eigen::LDLT<Eigen::MatrixXd>& ldlt, Eigen::VectorXd& u2) {
        ldlt.compute(p.person_matrix(t));
        u2 = ldlt.info() == Eigen::Success && ldlt.isPositive() ? Eigen::VectorXd(ldlt.solve(p.person_vector(t)))
                                                                : solve_person(p.person_matrix(t), p.person_vector(t));
        return p.energy(u2, t);
    };
    // e(t) need not be convex: Newton starts from the best of the fitted person's position and a
    // coarse scan of the line (levels -3 to 9, every 0.75).
    Eigen::VectorXd start = u2_fitted;
    const double lowest = star.position_at(line, kLowestLevel), highest = star.position_at(line, kHighestLevel);
    double t = std::clamp(p.rescale_and_position(start), lowest, highest);
    Eigen::LDLT<Eigen::MatrixXd> ldlt;
    Eigen::VectorXd u2;
    double energy = solve_at(t, ldlt, u2);
    for (double level = -3; level <= 9.001; level += 0.75) {
        Eigen::LDLT<Eigen::MatrixXd> trial_ldlt;
        Eigen::VectorXd trial_u2;
        const double position = star.position_at(line, level), trial = solve_at(position, trial_ldlt, trial_u2);
        if (trial < energy) energy = trial, t = position, u2 = std::move(trial_u2), ldlt = std::move(trial_ldlt);
    }
    for (int iteration = 0; iteration < 60; ++iteration) {
        // Envelope theorem: e'(t) = u2^T A'(t) u2 - 2 b'^T u2, with du2/dt = A^-1 (b' - A' u2).
        const Eigen::VectorXd Ad_u = 2 * (p.Had * u2 + t * (p.Hdd * u2));
        const double gradient = u2.dot(Ad_u) - 2 * p.gd.dot(u2);
        const Eigen::VectorXd du = ldlt.solve(p.gd - Ad_u);
        const double curvature = 2 * Ad_u.dot(du) + 2 * u2.dot(p.Hdd * u2) - 2 * p.gd.dot(du);
        double step = curvature > 0 ? -gradient / curvature : (gradient > 0 ? -1 : 1) * std::max(std::abs(t), 1e-3) * 0.1;
        // Far out along a line its point is (almost) its direction alone, whose scale the person
        // takes up: the line no longer constrains the face, and a wrong line's energy would
        // creep below the right one's. Positions stay within levels -6 .. 12.
        step = std::clamp(t + step, lowest, highest) - t;
        if (!std::isfinite(step) || std::abs(step) <= 1e-13 * (1 + std::abs(t))) break;
        bool moved = false;
        for (int halving = 0; halving < 40 && !moved; ++halving, step *= 0.5) {
            Eigen::LDLT<Eigen::MatrixXd> trial_ldlt;
            Eigen::VectorXd trial_u2;
            const double trial = solve_at(t + step, trial_ldlt, trial_u2);
            if (trial <= energy) {
                moved = true;
                t += step;
                const bool done = energy - trial <= 1e-15 * std::max(std::abs(energy), 1e-300);
                energy = trial;
                u2 = std::move(trial_u2);
                ldlt = std::move(trial_ldlt);
                if (done) iteration = 60;
            }
        }
        if (!moved) break;
    }
    fit.t = t;
    fit.u2 = u2;
    fit.energy = energy;
    if (prior) fit.energy -= fit.u2.dot(prior->quadratic * fit.u2) - 2 * prior->linear.dot(fit.u2);  // the data term alone
    return fit;
}

// The best person on one line that is a convex combination of the training persons (weights
// p >= 0 summing to one, u2 = U2^T p): the least data energy at each position t. A shape's own
// data leave a person's expression style and the strength along the line in trade (a person
// who smiles more, smiling less); the training persons fix that trade, and a sparse
// combination of them is the only one that fits (about L2 equations for P weights).
class TrainingPersonLine {
public:
    TrainingPersonLine(const LineProblem& problem, const Eigen::MatrixXd& person_basis) : p_(problem), U2_(person_basis) {}

    double energy_at(double t) const {
        const Eigen::MatrixXd A = p_.Haa + 2 * t * p_.Had + t * t * p_.Hdd;
        const Eigen::VectorXd b = p_.ga + t * p_.gd;
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(A);
        const Eigen::VectorXd& values = solver.eigenvalues();
        const double floor = 1e-12 * std::max(values.maxCoeff(), 1e-300);
        std::vector<Eigen::Index> kept;
        for (Eigen::Index i = 0; i < values.size(); ++i)
            if (values[i] > floor) kept.push_back(i);
        // u^T A u - 2 b^T u + c = |C p - y|^2 + c - |y|^2 with C = L^(1/2) V^T U2^T, y = L^(-1/2) V^T b.
        const Eigen::Index r = static_cast<Eigen::Index>(kept.size());
        Eigen::MatrixXd C(r + 1, U2_.rows());
        Eigen::VectorXd y(r + 1);
        for (Eigen::Index k = 0; k < r; ++k) {
            const Eigen::Index i = kept[static_cast<size_t>(k)];
            const double root = std::sqrt(values[i]);
            C.row(k) = root * (U2_ * solver.eigenvectors().col(i)).transpose();
            y[k] = solver.eigenvectors().col(i).dot(b) / root;
        }
        // The sum to one as a heavily weighted row.
        const double weight =
            1e4 * std::max(std::sqrt(C.topRows(r).squaredNorm() / static_cast<double>(std::max<Eigen::Index>(1, C.cols()))), 1e-150);
        C.row(r).setConstant(weight);
        y[r] = weight;
        const Eigen::VectorXd weights = nonnegative_least_squares(C, y);
        return (C.topRows(r) * weights - y.head(r)).squaredNorm() + p_.c - y.head(r).squaredNorm();
    }

private:
    const LineProblem& p_;
    const Eigen::MatrixXd& U2_;
};

// The strength on `line` with the person a convex combination of the training persons: a scan of
// +-2 levels about `start` (every 0.25), then golden-section search in the best bracket.
double training_person_position(const ReducedTarget& target, const StarStructure& star, int line, const Eigen::MatrixXd& person_basis,
                                double start_strength) {
    const Eigen::Index L2 = person_basis.cols();
    const Eigen::VectorXd& apathy = star.apathy;
    const Eigen::VectorXd& direction = star.lines[static_cast<size_t>(line)].direction;
    const LineProblem p = line_problem(target, times_expression(target.gram, apathy, L2), apathy, direction, L2, nullptr);
    const TrainingPersonLine person_line(p, person_basis);
    double best_strength = start_strength, best = std::numeric_limits<double>::infinity();
    for (double delta = -2; delta <= 2.001; delta += 0.25) {
        const double e = person_line.energy_at(star.position_at(line, start_strength + delta));
        if (e < best) best = e, best_strength = start_strength + delta;
    }
    double lo = best_strength - 0.25, hi = best_strength + 0.25;
    const double ratio = 0.5 * (std::sqrt(5.0) - 1);
    double x1 = hi - ratio * (hi - lo), x2 = lo + ratio * (hi - lo);
    double e1 = person_line.energy_at(star.position_at(line, x1)), e2 = person_line.energy_at(star.position_at(line, x2));
    for (int iteration = 0; iteration < 40 && hi - lo > 1e-7; ++iteration) {
        if (e1 <= e2) {
            hi = x2, x2 = x1, e2 = e1;
            x1 = hi - ratio * (hi - lo);
            e1 = person_line.energy_at(star.position_at(line, x1));
        } else {
            lo = x1, x1 = x2, e1 = e2;
            x2 = lo + ratio * (hi - lo);
            e2 = person_line.energy_at(star.position_at(line, x2));
        }
    }
    return 0.5 * (lo + hi);
}

// The plane (with the person's scale: the span of apathy and both directions) of two lines.
Eigen::MatrixXd plane_of(const StarStructure& star, int first, int second) {
    Eigen::MatrixXd plane(star.apathy.size(), 3);
    plane << star.apathy, star.lines[static_cast<size_t>(first)].direction, star.lines[static_cast<size_t>(second)].direction;
    return plane;
}

// How far off the star an energy lies: over the face's distance from apathy, both in the target's
// metric, from the best expression of any kind (0 on the line, about 1 at right angles).
struct OffStar {
    double free_energy = 0, from_apathy = 1;
    double operator()(double energy) const { return std::sqrt(std::max(0.0, energy - free_energy) / from_apathy); }
};

// The face's distance from apathy in levels: along its line, the strength; across it, the
// distance from the line over the shape distance that level 1 lies from apathy at this person,
// averaged over the lines (a face near apathy has no nearest line to speak of).
double levels_from_apathy(const StarStructure& star, const ExpressionQuadratic& q, const LineFit& best, double free_energy) {
    double level_one = 0;
    for (size_t k = 0; k < star.lines.size(); ++k) {
        const Eigen::VectorXd& dk = star.lines[k].direction;
        level_one += std::abs(star.position_at(static_cast<int>(k), 1.0)) * std::sqrt(std::max(dk.dot(q.A * dk), 1e-300));
    }
    level_one /= static_cast<double>(star.lines.size());
    const double across = std::sqrt(std::max(0.0, best.energy - free_energy)) / level_one;
    return std::hypot(star.strength_at(best.line, best.t), across);
}

// Off every line: is the face in the plane of some two of them? Then it reads as between the
// nearest pair (both named, the nearer first), else as no clear emotion.
void read_between(StarReading& reading, const std::vector<LineFit>& fits, const StarStructure& star, const ExpressionQuadratic& q,
                  const OffStar& off) {
    double best_pair = std::numeric_limits<double>::infinity();
    int a = -1, b = -1;
    for (size_t i = 0; i < fits.size(); ++i)
        for (size_t j = i + 1; j < fits.size(); ++j) {
            const double e = q.least_over(plane_of(star, fits[i].line, fits[j].line));
            if (e < best_pair) best_pair = e, a = static_cast<int>(i), b = static_cast<int>(j);
        }
    reading.pair_off_star = off(best_pair);
    if (reading.pair_off_star > kClearOffStar) {
        reading.clarity = Clarity::unclear;
        return;
    }
    reading.clarity = Clarity::between;
    const LineFit& first = fits[static_cast<size_t>(a)];
    const LineFit& other = fits[static_cast<size_t>(b)];  // fits are sorted: `first` is the nearer line
    reading.line = first.line;
    reading.emotion = star.lines[static_cast<size_t>(first.line)].emotion;
    reading.strength = star.strength_at(first.line, first.t);
    reading.off_star = off(first.energy);
    reading.second_line = other.line;
    reading.second_emotion = star.lines[static_cast<size_t>(other.line)].emotion;
    reading.second_strength = star.strength_at(other.line, other.t);
    reading.second_off_star = off(other.energy);
}

}  // namespace

StarReading read_expression(const Model& model, const ReducedTarget& target, const Eigen::VectorXd& u2_fitted, const PersonPrior* prior,
                            PersonAnchor anchor, int line) {
    const StarStructure& star = model.star();
    StarReading reading;
    if (!star.available || star.lines.empty()) return reading;
    const Eigen::Index L2 = model.person_rank(), L3 = model.expression_rank();
    const Eigen::MatrixXd right_a = times_expression(target.gram, star.apathy, L2);
    std::vector<LineFit> fits;
    for (size_t k = 0; k < star.lines.size(); ++k)
        fits.push_back(fit_line(target, right_a, star, static_cast<int>(k), u2_fitted, prior, anchor));
    std::sort(fits.begin(), fits.end(), [](const LineFit& a, const LineFit& b) { return a.energy < b.energy; });
    if (line >= 0 && line < static_cast<int>(fits.size())) {
        const auto chosen = std::find_if(fits.begin(), fits.end(), [line](const LineFit& f) { return f.line == line; });
        std::rotate(fits.begin(), chosen, chosen + 1);
    }

    // How far off the star, at the best line's person: against the best expression of any kind
    // and the person's apathy face (scaled), in the target's metric.
    const Eigen::VectorXd& u2 = fits.front().u2;
    const ReducedProblem problem{target.gram, target.projection, target.energy, L2, L3};
    ExpressionQuadratic q;
    problem.expression_system(u2, q.A, q.b);
    q.c = target.energy;
    Eigen::VectorXd free_u3;
    const double free_energy = std::min(q.least_over(Eigen::MatrixXd::Identity(L3, L3), &free_u3), fits.front().energy);
    const double apathy_energy = q.least_over(star.apathy);
    const OffStar off{free_energy, std::max(apathy_energy - free_energy, 1e-300)};

    const LineFit& best = fits.front();
    reading.line = best.line;
    reading.emotion = star.lines[static_cast<size_t>(best.line)].emotion;
    reading.strength = star.strength_at(best.line, best.t);
    if (anchor == PersonAnchor::training_persons)
        reading.strength = training_person_position(target, star, best.line, model.hosvd().person_basis, reading.strength);
    reading.off_star = off(best.energy);
    reading.off_star_measured = true;
    const Eigen::VectorXd& d = star.lines[static_cast<size_t>(best.line)].direction;
    const Eigen::VectorXd point = star.apathy + best.t * d;
    reading.apathy_distance = (star.apathy - point).norm();
    if (fits.size() >= 2) {
        const LineFit& second = fits[1];
        reading.second_line = second.line;
        reading.second_emotion = star.lines[static_cast<size_t>(second.line)].emotion;
        reading.second_strength = star.strength_at(second.line, second.t);
        reading.second_off_star = off(second.energy);
        reading.pair_off_star = off(q.least_over(plane_of(star, best.line, second.line)));
    }
    reading.distance = (free_u3 - point).norm();
    reading.levels_from_apathy = levels_from_apathy(star, q, best, free_energy);

    // Neutral: near apathy, or nearer the person's (scaled) neutral face than any line. A cohort's
    // neutral need not lie near apathy (the built-in's neutrals carry small activations of their
    // own, farther from apathy than level 1), so the training neutral is a point of the reading.
    const int neutral = model.neutral_index();
    reading.nearer_neutral = neutral >= 0 && q.least_over(Eigen::MatrixXd(model.expression_coefficients(neutral))) < best.energy;
    if (reading.levels_from_apathy < star.neutral_threshold || reading.nearer_neutral) {
        reading.clarity = Clarity::neutral;
    } else if (reading.off_star <= kClearOffStar) {
        reading.clarity = Clarity::clear;
    } else if (fits.size() >= 2) {
        read_between(reading, fits, star, q, off);
    } else {
        reading.clarity = Clarity::unclear;
    }
    return reading;
}

StarReading read_face(const Model& model, const Eigen::VectorXd& u2, const Eigen::VectorXd& u3) {
    const Eigen::MatrixXd& H = model.core_gram();
    const Eigen::VectorXd k = core_kron(u2, u3);
    const Eigen::VectorXd projection = H * k;
    return read_expression(model, {H, projection, k.dot(projection), model.shape_scale()}, u2, nullptr, PersonAnchor::given);
}

}  // namespace apathy
