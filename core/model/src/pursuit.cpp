#include "apathy/pursuit.hpp"

#include "apathy/error.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace apathy {
namespace {

// Eq. 6 as an n^2 x n^2 matrix, row (i,j) = i + n*j, column (k,l) = k + n*l.
Eigen::MatrixXd moment_matrix(const Eigen::MatrixXd& v /* samples x n */) {
    const Eigen::Index n = v.cols();
    const double count = static_cast<double>(v.rows());
    const Eigen::MatrixXd second = v.transpose() * v / count;
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n * n, n * n);
    Eigen::VectorXd outer(n * n);
    for (Eigen::Index s = 0; s < v.rows(); ++s) {
        for (Eigen::Index j = 0; j < n; ++j)
            for (Eigen::Index i = 0; i < n; ++i) outer[i + n * j] = v(s, i) * v(s, j);
        m.noalias() += outer * outer.transpose();
    }
    m /= count;
    for (Eigen::Index l = 0; l < n; ++l)
        for (Eigen::Index k = 0; k < n; ++k)
            for (Eigen::Index j = 0; j < n; ++j)
                for (Eigen::Index i = 0; i < n; ++i)
                    m(i + n * j, k + n * l) -= second(i, j) * second(k, l) + second(i, k) * second(j, l) + second(i, l) * second(j, k);
    return m;
}

// Jacobi joint diagonalisation of symmetric matrices (Cardoso and Souloumiac's JADE sweep):
// the orthogonal V that maximises the summed squared diagonals of V^T A_k V.
Eigen::MatrixXd joint_diagonalise(std::vector<Eigen::MatrixXd> matrices, int& sweeps) {
    const Eigen::Index n = matrices.front().rows();
    Eigen::MatrixXd rotation = Eigen::MatrixXd::Identity(n, n);
    const double threshold = 1e-12;
    for (sweeps = 0; sweeps < 100; ++sweeps) {
        bool rotated = false;
        for (Eigen::Index p = 0; p + 1 < n; ++p)
            for (Eigen::Index q = p + 1; q < n; ++q) {
                double g11 = 0, g22 = 0, g12 = 0;
                for (const auto& a : matrices) {
                    const double on = a(p, p) - a(q, q), off = a(p, q) + a(q, p);
                    g11 += on * on;
                    g22 += off * off;
                    g12 += on * off;
                }
                const double ton = g11 - g22, toff = 2 * g12;
                const double theta = 0.5 * std::atan2(toff, ton + std::sqrt(ton * ton + toff * toff));
                if (std::abs(theta) <= threshold) continue;
                rotated = true;
                const double c = std::cos(theta), s = std::sin(theta);
                for (auto& a : matrices) {
                    for (Eigen::Index r = 0; r < n; ++r) {  // columns p, q
                        const double ap = a(r, p), aq = a(r, q);
                        a(r, p) = c * ap + s * aq;
                        a(r, q) = -s * ap + c * aq;
                    }
                    for (Eigen::Index r = 0; r < n; ++r) {  // rows p, q
                        const double ap = a(p, r), aq = a(q, r);
                        a(p, r) = c * ap + s * aq;
                        a(q, r) = -s * ap + c * aq;
                    }
                }
                for (Eigen::Index r = 0; r < n; ++r) {
                    const double vp = rotation(r, p), vq = rotation(r, q);
                    rotation(r, p) = c * vp + s * vq;
                    rotation(r, q) = -s * vp + c * vq;
                }
            }
        if (!rotated) break;
    }
    return rotation;
}

}  // namespace

PursuitBasis projection_pursuit(const Eigen::MatrixXd& coordinates, const Eigen::VectorXd& apathy) {
    const Eigen::Index n = coordinates.cols();
    if (apathy.size() != n) throw Error("projection pursuit: apathy point has the wrong dimension");
    if (coordinates.rows() < 2) throw Error("projection pursuit needs at least two samples");
    const Eigen::MatrixXd centred = coordinates.rowwise() - apathy.transpose();
    const Eigen::MatrixXd second = centred.transpose() * centred / static_cast<double>(coordinates.rows());

    // Whitening about apathy; directions without spread keep unit scale (pseudo-inverse).
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(second);
    const double floor = std::max(eig.eigenvalues().maxCoeff(), 1e-300) * 1e-12;
    Eigen::VectorXd root = eig.eigenvalues().cwiseMax(floor).cwiseSqrt();
    const Eigen::MatrixXd whiten = eig.eigenvectors() * root.cwiseInverse().asDiagonal() * eig.eigenvectors().transpose();
    const Eigen::MatrixXd unwhiten = eig.eigenvectors() * root.asDiagonal() * eig.eigenvectors().transpose();
    const Eigen::MatrixXd v = centred * whiten;  // samples x n, whitened

    PursuitBasis basis;
    const Eigen::MatrixXd moments = moment_matrix(v);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> moment_eig(moments);
    std::vector<Eigen::Index> order(static_cast<size_t>(moments.rows()));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
        return std::abs(moment_eig.eigenvalues()[a]) > std::abs(moment_eig.eigenvalues()[b]);
    });
    basis.moment_eigenvalues.resize(moments.rows());
    for (size_t i = 0; i < order.size(); ++i) basis.moment_eigenvalues[static_cast<Eigen::Index>(i)] = moment_eig.eigenvalues()[order[i]];

    // The n dominant eigenmatrices, weighted by their eigenvalues, as in JADE.
    std::vector<Eigen::MatrixXd> eigenmatrices;
    for (Eigen::Index k = 0; k < n; ++k) {
        const Eigen::Index idx = order[static_cast<size_t>(k)];
        Eigen::Map<const Eigen::MatrixXd> shaped(moment_eig.eigenvectors().col(idx).data(), n, n);
        Eigen::MatrixXd symmetric = 0.5 * (shaped + shaped.transpose()) * moment_eig.eigenvalues()[idx];
        eigenmatrices.push_back(symmetric);
    }
    const Eigen::MatrixXd directions = joint_diagonalise(eigenmatrices, basis.sweeps);

    // Order by |fourth-order moment| along each direction, sign by skewness.
    const Eigen::MatrixXd c = v * directions;
    Eigen::VectorXd kurtosis(n), skew(n);
    for (Eigen::Index i = 0; i < n; ++i) {
        const double m2 = c.col(i).array().square().mean();
        kurtosis[i] = c.col(i).array().pow(4).mean() - 3 * m2 * m2;
        skew[i] = c.col(i).array().cube().mean();
    }
    std::vector<Eigen::Index> axis_order(static_cast<size_t>(n));
    std::iota(axis_order.begin(), axis_order.end(), 0);
    std::stable_sort(axis_order.begin(), axis_order.end(),
                     [&](Eigen::Index a, Eigen::Index b) { return std::abs(kurtosis[a]) > std::abs(kurtosis[b]); });
    Eigen::MatrixXd ordered(n, n);
    basis.kurtosis.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
        const Eigen::Index src = axis_order[static_cast<size_t>(i)];
        ordered.col(i) = directions.col(src) * (skew[src] < 0 ? -1.0 : 1.0);
        basis.kurtosis[i] = kurtosis[src];
    }
    basis.axes = unwhiten * ordered;
    basis.to_axes = ordered.transpose() * whiten;
    return basis;
}

}  // namespace apathy
