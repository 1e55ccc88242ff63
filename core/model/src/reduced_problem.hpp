#pragma once
// The data term of every fit in the core space, shared by the fits (fit.cpp) and the readings
// (reading.cpp): with k = core_kron(u2, u3), |B k - y|^2 = k^T H k - 2 g^T k + |y|^2.
#include "apathy/hosvd.hpp"

#include <Eigen/Core>
#include <algorithm>

namespace apathy {

// ||M core_kron(u3,u2) - w||^2 = k^T H k - 2 g^T k + |w|^2 with H = M^T M and g = M^T w: every
// quantity of the fit lives in the r = L2*L3 dimensional core space.
struct ReducedProblem {
    const Eigen::MatrixXd& gram;        // H
    const Eigen::VectorXd& projection;  // g
    double target_energy;               // |w|^2
    Eigen::Index L2, L3;

    double shape_energy(const Eigen::VectorXd& u2, const Eigen::VectorXd& u3) const {
        const Eigen::VectorXd k = core_kron(u2, u3);
        return std::max(0.0, k.dot(gram * k) - 2 * projection.dot(k) + target_energy);
    }
    // With u3 fixed: shape energy = u2^T A u2 - 2 b^T u2 + const.
    void person_system(const Eigen::VectorXd& u3, Eigen::MatrixXd& A, Eigen::VectorXd& b) const {
        Eigen::MatrixXd right = Eigen::MatrixXd::Zero(L2 * L3, L2);  // H * core_kron(u3, I)
        for (Eigen::Index c = 0; c < L3; ++c) right.noalias() += u3[c] * gram.middleCols(c * L2, L2);
        A = Eigen::MatrixXd::Zero(L2, L2);
        b = Eigen::VectorXd::Zero(L2);
        for (Eigen::Index a = 0; a < L3; ++a) {
            A.noalias() += u3[a] * right.middleRows(a * L2, L2);
            b.noalias() += u3[a] * projection.segment(a * L2, L2);
        }
        A = 0.5 * (A + A.transpose());
    }
    // Gauss-Newton model of the shape energy in (u2, u3) jointly: with k = u3 (x) u2 and its
    // Jacobian B = [u3 (x) I, I (x) u2], the matrix B^T H B = [[A2, C], [C^T, A3]] and the
    // half-gradient B^T (H k - g) = [A2 u2 - b2; A3 u3 - b3].
    void joint_system(const Eigen::VectorXd& u2, const Eigen::VectorXd& u3, Eigen::MatrixXd& S, Eigen::VectorXd& G) const {
        Eigen::MatrixXd h2 = Eigen::MatrixXd::Zero(L2 * L3, L2), h3(L2 * L3, L3);
        for (Eigen::Index c = 0; c < L3; ++c) {
            h2.noalias() += u3[c] * gram.middleCols(c * L2, L2);
            h3.col(c).noalias() = gram.middleCols(c * L2, L2) * u2;
        }
        S.setZero(L2 + L3, L2 + L3);
        G.setZero(L2 + L3);
        for (Eigen::Index a = 0; a < L3; ++a) {
            S.topLeftCorner(L2, L2).noalias() += u3[a] * h2.middleRows(a * L2, L2);
            S.topRightCorner(L2, L3).noalias() += u3[a] * h3.middleRows(a * L2, L2);
            S.block(L2 + a, L2, 1, L3).noalias() = u2.transpose() * h3.middleRows(a * L2, L2);
            G.head(L2).noalias() -= u3[a] * projection.segment(a * L2, L2);
            G[L2 + a] -= u2.dot(projection.segment(a * L2, L2));
        }
        S.bottomLeftCorner(L3, L2) = S.topRightCorner(L2, L3).transpose();
        S = 0.5 * (S + S.transpose());
        G.head(L2).noalias() += S.topLeftCorner(L2, L2) * u2;
        G.tail(L3).noalias() += S.bottomRightCorner(L3, L3) * u3;
    }
    // With u2 fixed: shape energy = u3^T A u3 - 2 b^T u3 + const.
    void expression_system(const Eigen::VectorXd& u2, Eigen::MatrixXd& A, Eigen::VectorXd& b) const {
        Eigen::MatrixXd right(L2 * L3, L3);  // H * core_kron(I, u2)
        for (Eigen::Index c = 0; c < L3; ++c) right.col(c).noalias() = gram.middleCols(c * L2, L2) * u2;
        A.resize(L3, L3);
        b.resize(L3);
        for (Eigen::Index a = 0; a < L3; ++a) {
            A.row(a).noalias() = u2.transpose() * right.middleRows(a * L2, L2);
            b[a] = u2.dot(projection.segment(a * L2, L2));
        }
        A = 0.5 * (A + A.transpose());
    }
};

}  // namespace apathy
