#pragma once
// Projection pursuit centred at the point of apathy (paper Sec. IV, Eq. 6): an
// apathy-centred expression basis whose axes are the directions of the fourth-order
// moment tensor's dominant eigenmatrices (JADE-like ICA, but centred at apathy, not the mean).
#include <Eigen/Core>

namespace apathy {

struct PursuitBasis {
    /// U3~: L3 x L3; column i is axis i in expression coordinates, so an expression is
    /// u3 = apathy + axes * c. One unit of c is one standard deviation (about apathy) of the
    /// training expressions along that axis.
    Eigen::MatrixXd axes;
    /// The inverse map: c = to_axes * (u3 - apathy).
    Eigen::MatrixXd to_axes;
    /// Fourth-order moment (Eq. 6) of the training expressions along each axis; axes are
    /// ordered by its magnitude, largest first.
    Eigen::VectorXd kurtosis;
    /// Eigenvalues of the moment tensor viewed as an L3^2 x L3^2 matrix, by magnitude.
    Eigen::VectorXd moment_eigenvalues;
    int sweeps = 0;  ///< Jacobi sweeps of the joint diagonalisation
};

/// `coordinates`: samples as rows (E x L3), `apathy`: the centre (L3).
/// Steps: whiten about apathy, v = C^{-1/2}(x - a) with C the second moment about a; build
/// M_ijkl = E{v_i v_j v_k v_l} - E{v_i v_j}E{v_k v_l} - E{v_i v_k}E{v_j v_l} - E{v_i v_l}E{v_j v_k};
/// take its L3 dominant eigenmatrices (largest |eigenvalue|), jointly diagonalise them by
/// Jacobi rotations (for a single eigenmatrix this is its eigenvectors), and map the
/// resulting orthonormal whitened directions back. Each axis is signed so that the training
/// expressions are skewed towards its positive side.
PursuitBasis projection_pursuit(const Eigen::MatrixXd& coordinates, const Eigen::VectorXd& apathy);

}  // namespace apathy
