#pragma once
// Non-negative least squares, min |C x - y| over x >= 0, by Lawson and Hanson's active-set method
// ("Solving Least Squares Problems", 1974, ch. 23): the readings (reading.cpp) express a person as
// a convex combination of the training persons with it.
#include <Eigen/Dense>
#include <vector>

namespace apathy {

inline Eigen::VectorXd nonnegative_least_squares(const Eigen::MatrixXd& C, const Eigen::VectorXd& y, int max_iterations = 0) {
    const Eigen::Index n = C.cols();
    if (max_iterations <= 0) max_iterations = static_cast<int>(3 * n);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    std::vector<char> passive(static_cast<size_t>(n), 0);
    const double tolerance = 1e-12 * std::max(1.0, (C.transpose() * y).cwiseAbs().maxCoeff());
    // The least-squares solution on the passive set (zero elsewhere).
    auto solve_passive = [&]() {
        std::vector<Eigen::Index> columns;
        for (Eigen::Index j = 0; j < n; ++j)
            if (passive[static_cast<size_t>(j)]) columns.push_back(j);
        Eigen::MatrixXd sub(C.rows(), static_cast<Eigen::Index>(columns.size()));
        for (size_t k = 0; k < columns.size(); ++k) sub.col(static_cast<Eigen::Index>(k)) = C.col(columns[k]);
        const Eigen::VectorXd z_sub = sub.colPivHouseholderQr().solve(y);
        Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
        for (size_t k = 0; k < columns.size(); ++k) z[columns[k]] = z_sub[static_cast<Eigen::Index>(k)];
        return z;
    };
    for (int iteration = 0; iteration < max_iterations; ++iteration) {
        const Eigen::VectorXd w = C.transpose() * (y - C * x);
        Eigen::Index best = -1;
        for (Eigen::Index j = 0; j < n; ++j)
            if (!passive[static_cast<size_t>(j)] && w[j] > tolerance && (best < 0 || w[j] > w[best])) best = j;
        if (best < 0) break;  // the Kuhn-Tucker conditions hold
        passive[static_cast<size_t>(best)] = 1;
        for (int inner = 0; inner < max_iterations; ++inner) {
            const Eigen::VectorXd z = solve_passive();
            double alpha = 1;
            bool feasible = true;
            for (Eigen::Index j = 0; j < n; ++j)
                if (passive[static_cast<size_t>(j)] && z[j] <= 0) {
                    feasible = false;
                    const double denominator = x[j] - z[j];
                    if (denominator > 0) alpha = std::min(alpha, x[j] / denominator);
                }
            if (feasible) {
                x = z;
                break;
            }
            x += alpha * (z - x);
            for (Eigen::Index j = 0; j < n; ++j)
                if (passive[static_cast<size_t>(j)] && x[j] <= 1e-15) passive[static_cast<size_t>(j)] = 0, x[j] = 0;
        }
    }
    return x;
}

}  // namespace apathy
