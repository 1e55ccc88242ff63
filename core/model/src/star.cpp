#include "apathy/star.hpp"

#include "apathy/error.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace apathy {
namespace {

// The top eigenvector of the scatter R R^T of the columns of R (L3 x points). A line has a few
// points (4 levels) in up to a dozen dimensions: the eigenvector is R v for the top eigenvector v
// of the small Gram R^T R, a 4 x 4 problem instead of 12 x 12 (the star fit's many sweeps, once
// per rank pair and fold, made that the cost of rank cross-validation).
Eigen::VectorXd top_eigenvector(const Eigen::MatrixXd& residuals) {
    if (residuals.cols() >= residuals.rows()) {
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(residuals * residuals.transpose());
        return solver.eigenvectors().col(residuals.rows() - 1);
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(residuals.transpose() * residuals);
    const Eigen::VectorXd direction = residuals * solver.eigenvectors().col(residuals.cols() - 1);
    const double norm = direction.norm();
    if (norm > 0) return direction / norm;
    Eigen::VectorXd any = Eigen::VectorXd::Zero(residuals.rows());  // all points at the vertex
    any[0] = 1;
    return any;
}

// The points of a line about `centre`, as columns.
Eigen::MatrixXd residuals_about(const EmotionLine& line, const Eigen::MatrixXd& x, const Eigen::VectorXd& centre) {
    Eigen::MatrixXd r(x.cols(), static_cast<Eigen::Index>(line.expressions.size()));
    for (size_t i = 0; i < line.expressions.size(); ++i)
        r.col(static_cast<Eigen::Index>(i)) = x.row(line.expressions[i]).transpose() - centre;
    return r;
}

double pencil_objective(const StarStructure& star, const Eigen::MatrixXd& x) {
    double sum = 0;
    for (const auto& line : star.lines)
        for (int j : line.expressions) {
            Eigen::VectorXd r = x.row(j).transpose() - star.apathy;
            sum += (r - line.direction.dot(r) * line.direction).squaredNorm();
        }
    return sum;
}

Eigen::VectorXd solve_vertex(const StarStructure& star, const Eigen::MatrixXd& x) {
    const Eigen::Index n = x.cols();
    Eigen::MatrixXd lhs = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
    for (const auto& line : star.lines) {
        Eigen::MatrixXd projector = Eigen::MatrixXd::Identity(n, n) - line.direction * line.direction.transpose();
        Eigen::VectorXd sum = Eigen::VectorXd::Zero(n);
        for (int j : line.expressions) sum += x.row(j).transpose();
        lhs += static_cast<double>(line.expressions.size()) * projector;
        rhs += projector * sum;
    }
    // Minimum-norm solution: with a single line the vertex is free along it.
    return lhs.completeOrthogonalDecomposition().solve(rhs);
}

}  // namespace

int StarStructure::line_of(const std::string& emotion) const {
    for (size_t k = 0; k < lines.size(); ++k)
        if (lines[k].emotion == emotion) return static_cast<int>(k);
    return -1;
}

// The level scale: knots (0, 0), (t_1, l_1), ..., (t_n, l_n) when the positions grow with the
// levels; otherwise (noisy data) a single proportional map fitted in least squares.
namespace {
struct LevelScale {
    std::vector<double> t, s;
    double slope;  // strength per unit t outside the knots
};
LevelScale level_scale(const EmotionLine& line) {
    LevelScale scale;
    scale.t.push_back(0);
    scale.s.push_back(0);
    bool increasing = true;
    for (size_t i = 0; i < line.levels.size(); ++i) {
        if (line.positions[i] <= scale.t.back()) increasing = false;
        scale.t.push_back(line.positions[i]);
        scale.s.push_back(line.levels[i]);
    }
    if (!increasing) {
        double tl = 0, tt = 0;
        for (size_t i = 0; i < line.levels.size(); ++i) {
            tl += line.positions[i] * line.levels[i];
            tt += line.positions[i] * line.positions[i];
        }
        const double slope = (tl > 0 && tt > 0) ? tl / tt : 1.0;
        return {{0}, {0}, slope};
    }
    scale.slope = scale.s.back() / scale.t.back();
    return scale;
}
}  // namespace

double StarStructure::strength_at(int k, double t) const {
    const LevelScale sc = level_scale(lines.at(static_cast<size_t>(k)));
    if (t <= 0) return t * sc.slope;
    for (size_t i = 1; i < sc.t.size(); ++i)
        if (t <= sc.t[i]) return sc.s[i - 1] + (t - sc.t[i - 1]) * (sc.s[i] - sc.s[i - 1]) / (sc.t[i] - sc.t[i - 1]);
    return sc.s.back() + (t - sc.t.back()) * sc.slope;
}

double StarStructure::position_at(int k, double strength) const {
    const LevelScale sc = level_scale(lines.at(static_cast<size_t>(k)));
    if (strength <= 0) return strength / sc.slope;
    for (size_t i = 1; i < sc.s.size(); ++i)
        if (strength <= sc.s[i]) return sc.t[i - 1] + (strength - sc.s[i - 1]) * (sc.t[i] - sc.t[i - 1]) / (sc.s[i] - sc.s[i - 1]);
    return sc.t.back() + (strength - sc.s.back()) / sc.slope;
}

Eigen::VectorXd StarStructure::point(int k, double strength) const {
    return apathy + position_at(k, strength) * lines.at(static_cast<size_t>(k)).direction;
}

StarStructure fit_pencil_of_lines(const Eigen::MatrixXd& x, const std::vector<ExpressionLabel>& labels, double tolerance) {
    if (static_cast<size_t>(x.rows()) != labels.size()) throw Error("pencil fit: one label per expression needed");
    StarStructure star;
    std::map<std::string, std::vector<std::pair<int, int>>> by_emotion;  // emotion -> (level, index)
    for (size_t j = 0; j < labels.size(); ++j)
        if (!labels[j].is_neutral()) by_emotion[labels[j].emotion].push_back({labels[j].level, static_cast<int>(j)});
    for (auto& [emotion, members] : by_emotion) {
        if (members.size() < 2) continue;  // one point does not fix a line
        std::sort(members.begin(), members.end());
        EmotionLine line;
        line.emotion = emotion;
        for (auto [level, index] : members) {
            line.levels.push_back(level);
            line.expressions.push_back(index);
        }
        star.lines.push_back(line);
    }
    if (star.lines.empty()) return star;  // no star: e.g. FaceWarehouse-style labels
    star.available = true;
    const Eigen::Index n = x.cols();

    // Start from each line's own principal direction through its centroid.
    for (auto& line : star.lines) {
        Eigen::VectorXd centroid = Eigen::VectorXd::Zero(n);
        for (int j : line.expressions) centroid += x.row(j).transpose();
        centroid /= static_cast<double>(line.expressions.size());
        line.direction = top_eigenvector(residuals_about(line, x, centroid));
    }
    star.apathy = solve_vertex(star, x);

    double previous = pencil_objective(star, x);
    for (star.iterations = 1; star.iterations <= 1000; ++star.iterations) {
        for (auto& line : star.lines) line.direction = top_eigenvector(residuals_about(line, x, star.apathy));
        star.apathy = solve_vertex(star, x);
        const double objective = pencil_objective(star, x);
        const bool converged = previous - objective <= tolerance * std::max(previous, 1e-300);
        previous = objective;
        if (converged) break;
    }

    // Orient each direction so that the positions grow with the level, then record them.
    size_t points = 0;
    double total = 0;
    for (auto& line : star.lines) {
        double mean_level = 0;
        for (int l : line.levels) mean_level += l;
        mean_level /= static_cast<double>(line.levels.size());
        double covariance = 0;
        for (size_t i = 0; i < line.levels.size(); ++i)
            covariance += (line.levels[i] - mean_level) * line.direction.dot(x.row(line.expressions[i]).transpose() - star.apathy);
        if (covariance < 0) line.direction = -line.direction;
        double sum = 0;
        line.positions.clear();
        for (int j : line.expressions) {
            Eigen::VectorXd r = x.row(j).transpose() - star.apathy;
            const double t = line.direction.dot(r);
            line.positions.push_back(t);
            sum += (r - t * line.direction).squaredNorm();  // not |r|^2 - t^2: that cancels
        }
        line.residual = std::sqrt(sum / static_cast<double>(line.expressions.size()));
        total += sum;
        points += line.expressions.size();
    }
    star.residual = std::sqrt(total / static_cast<double>(points));
    return star;
}

const char* clarity_name(Clarity clarity) {
    switch (clarity) {
        case Clarity::clear:
            return "clear";
        case Clarity::neutral:
            return "neutral";
        case Clarity::between:
            return "between";
        case Clarity::unclear:
            return "unclear";
    }
    return "?";
}

std::string describe_reading(const StarReading& r) {
    if (r.line < 0) return "";
    char text[160];
    switch (r.clarity) {
        case Clarity::neutral:
            return "neutral";
        case Clarity::clear:
            std::snprintf(text, sizeof text, "%s %.2f", r.emotion.c_str(), r.strength);
            return text;
        case Clarity::between:
            return "between " + r.emotion + " and " + r.second_emotion;
        case Clarity::unclear:
            return "no clear emotion (nearest " + r.emotion + (r.second_emotion.empty() ? "" : ", " + r.second_emotion) + ")";
    }
    return "";
}

StarReading read_star(const StarStructure& star, const Eigen::VectorXd& x) {
    StarReading reading;
    if (!star.available) return reading;
    const Eigen::VectorXd r = x - star.apathy;
    reading.apathy_distance = r.norm();
    double best = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < star.lines.size(); ++k) {
        const double t = star.lines[k].direction.dot(r);
        const double distance = (r - t * star.lines[k].direction).norm();
        // Distance to the half-line from apathy: a point on the conjugate side of happiness is
        // not "happiness", it is nearer to whichever emotion it actually points towards.
        const double score = t >= 0 ? distance : reading.apathy_distance;
        if (score < best) {
            best = score;
            reading.line = static_cast<int>(k);
            reading.emotion = star.lines[k].emotion;
            reading.strength = star.strength_at(static_cast<int>(k), t);
            reading.distance = distance;
        }
    }
    return reading;
}

}  // namespace apathy
