#include "apathy/photo_camera.hpp"

#include "apathy/error.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace apathy {
namespace {

constexpr double kDegrees = 180.0 / 3.141592653589793;

// The pinhole's perspective factor d / (d - q.z) as 1 / (1 - kappa q.z), kappa = 1 / d: smooth
// through kappa = 0, the orthographic camera, so the fit can start there.
double inverse_distance(const PhotoCamera& c) { return c.perspective() ? 1 / c.distance : 0; }

}  // namespace

Eigen::Vector2d PhotoCamera::project(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d q = rotation * x;
    const double w = scale / (1 - inverse_distance(*this) * q.z());
    return Eigen::Vector2d(w * q.x(), -w * q.y()) + translation;
}

Eigen::Matrix<double, 2, 3> PhotoCamera::jacobian(const Eigen::Vector3d& x) const {
    const Eigen::Vector3d q = rotation * x;
    const double kappa = inverse_distance(*this);
    const double w = 1 / (1 - kappa * q.z());
    // d(w q.x)/dq = (w, 0, kappa w^2 q.x), as w' = kappa w^2.
    Eigen::Matrix<double, 2, 3> dq;
    dq << w, 0, kappa * w * w * q.x(), 0, -w, -kappa * w * w * q.y();
    return scale * dq * rotation;
}

bool PhotoCamera::faces_camera(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) const {
    const Eigen::Vector3d n = rotation * normal;
    if (!perspective()) return n.z() > 0;
    return n.dot(Eigen::Vector3d(0, 0, distance) - rotation * point) > 0;
}

PhotoCamera PhotoCamera::from_angles(double yaw, double pitch, double roll, double scale, Eigen::Vector2d translation) {
    PhotoCamera c;
    c.rotation =
        (Eigen::AngleAxisd(roll / kDegrees, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch / kDegrees, Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(yaw / kDegrees, Eigen::Vector3d::UnitY()))
            .toRotationMatrix();
    c.scale = scale;
    c.translation = std::move(translation);
    return c;
}

Eigen::Vector3d PhotoCamera::yaw_pitch_roll() const {
    const Eigen::Matrix3d& R = rotation;
    // Row 2 of Rz Rx Ry is that of Rx Ry: (-cos p sin y, sin p, cos p cos y).
    const double pitch = std::asin(std::clamp(R(2, 1), -1.0, 1.0));
    const double yaw = std::atan2(-R(2, 0), R(2, 2));
    const double roll = std::atan2(-R(0, 1), R(1, 1));
    return Eigen::Vector3d(yaw, pitch, roll) * kDegrees;
}

PhotoCamera estimate_camera(const Eigen::Matrix3Xd& X, const Eigen::Matrix2Xd& x) {
    const Eigen::Index n = X.cols();
    if (n < 4 || x.cols() != n) throw Error("camera estimation needs 4 or more matching points");
    // Affine camera x = A X + b by least squares, both image rows at once.
    Eigen::MatrixXd design(n, 4);
    design.leftCols(3) = X.transpose();
    design.col(3).setOnes();
    const Eigen::MatrixXd solution = design.colPivHouseholderQr().solve(x.transpose());  // 4 x 2
    Eigen::Matrix<double, 2, 3> A = solution.topRows(3).transpose();
    A.row(1) *= -1;  // undo the image's downward y: A = s R2
    // Nearest scaled pair of orthonormal rows: A = U S V^T -> R2 = U V^T, s = mean of S.
    Eigen::JacobiSVD<Eigen::Matrix<double, 2, 3>> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix<double, 2, 3> R2 = svd.matrixU() * svd.matrixV().leftCols<2>().transpose();
    PhotoCamera c;
    c.rotation.row(0) = R2.row(0);
    c.rotation.row(1) = R2.row(1);
    c.rotation.row(2) = R2.row(0).cross(R2.row(1));
    c.scale = svd.singularValues().mean();
    Eigen::Vector2d offset = Eigen::Vector2d::Zero();
    for (Eigen::Index i = 0; i < n; ++i) offset += x.col(i) - (c.project(X.col(i)) - c.translation);
    c.translation = offset / static_cast<double>(n);
    return c;
}

namespace {

// The pinhole's unknowns about a starting camera: a rotation increment (3, applied on the left),
// log scale, translation (2) and, unless the focal length is given, the inverse distance.
struct PinholeProblem {
    const Eigen::Matrix3Xd& X;
    const Eigen::Matrix2Xd& x;
    PhotoCamera start;
    double focal_px;  // > 0: given, and the distance follows from the scale
    double depth_extent;
    double least_focal_px;  // an estimated focal length stays at or above it

    int unknowns() const { return focal_px > 0 ? 6 : 7; }
    PhotoCamera camera(const Eigen::VectorXd& p) const {
        PhotoCamera c = start;
        const Eigen::Vector3d w = p.head<3>();
        if (w.norm() > 0) c.rotation = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * start.rotation;
        c.scale = start.scale * std::exp(p[3]);
        c.translation = start.translation + p.segment<2>(4);
        const double kappa = focal_px > 0 ? c.scale / focal_px : least_focal_px > 0 ? std::min(p[6], c.scale / least_focal_px) : p[6];
        c.distance = kappa > 0 ? 1 / kappa : 0;
        return c;
    }
    // Every point in front of the camera, none nearer than a fifth of the distance.
    bool valid(const PhotoCamera& c) const {
        if (!c.perspective()) return true;
        for (Eigen::Index i = 0; i < X.cols(); ++i)
            if ((c.rotation * X.col(i)).z() > 0.8 * c.distance) return false;
        return true;
    }
    Eigen::VectorXd residuals(const PhotoCamera& c) const {
        Eigen::VectorXd r(2 * X.cols());
        for (Eigen::Index i = 0; i < X.cols(); ++i) r.segment<2>(2 * i) = c.project(X.col(i)) - x.col(i);
        return r;
    }
};

// Levenberg-Marquardt with forward-difference derivatives: seven unknowns over a few dozen points.
PhotoCamera minimise(const PinholeProblem& problem, Eigen::VectorXd p) {
    const int m = problem.unknowns();
    const Eigen::VectorXd steps = (Eigen::VectorXd(7) << 1e-6, 1e-6, 1e-6, 1e-6, 1e-4, 1e-4, 1e-7 / problem.depth_extent).finished();
    PhotoCamera best = problem.camera(p);
    Eigen::VectorXd r = problem.residuals(best);
    double cost = r.squaredNorm(), damping = 1e-3;
    for (int iteration = 0; iteration < 50 && damping < 1e12; ++iteration) {
        Eigen::MatrixXd J(r.size(), m);
        for (int k = 0; k < m; ++k) {
            Eigen::VectorXd q = p;
            q[k] += steps[k];
            J.col(k) = (problem.residuals(problem.camera(q)) - r) / steps[k];
        }
        const Eigen::MatrixXd JtJ = J.transpose() * J;
        const Eigen::VectorXd g = J.transpose() * r;
        Eigen::MatrixXd A = JtJ;
        A.diagonal() += damping * JtJ.diagonal().cwiseMax(1e-12);
        Eigen::VectorXd trial = p - A.ldlt().solve(g);
        if (m == 7) trial[6] = std::max(trial[6], 0.0);  // no camera behind the infinite one
        const PhotoCamera c = problem.camera(trial);
        const Eigen::VectorXd trial_r = problem.residuals(c);
        if (trial.allFinite() && problem.valid(c) && trial_r.squaredNorm() < cost) {
            const double gain = cost - trial_r.squaredNorm();
            p = trial, r = trial_r, best = c, cost = r.squaredNorm(), damping = std::max(damping / 4, 1e-9);
            if (gain < 1e-10 * cost) break;
        } else {
            damping *= 8;
        }
    }
    return best;
}

}  // namespace

PhotoCamera estimate_pinhole_camera(const Eigen::Matrix3Xd& X, const Eigen::Matrix2Xd& x, double focal_px, double least_focal_px) {
    if (!(focal_px >= 0) || !std::isfinite(focal_px)) throw InputError("the focal length is not a positive number of pixels");
    if (!(least_focal_px >= 0) || !std::isfinite(least_focal_px)) throw InputError("the least focal length is not a number of pixels");
    const PhotoCamera orthographic = estimate_camera(X, x);
    const Eigen::Vector3d centre = X.rowwise().mean();
    const double depth_extent = std::max((X.colwise() - centre).colwise().norm().maxCoeff(), 1e-9);
    PinholeProblem problem{X, x, orthographic, focal_px, depth_extent, least_focal_px};
    Eigen::VectorXd start = Eigen::VectorXd::Zero(problem.unknowns());
    PhotoCamera best = minimise(problem, start);
    if (focal_px == 0) {
        // Also from a close camera (five times the points' extent), where the far start finds no
        // slope towards it.
        start[6] = 1 / (5 * depth_extent);
        const PhotoCamera near = minimise(problem, start);
        if (problem.residuals(near).squaredNorm() < problem.residuals(best).squaredNorm()) best = near;
        // A distance beyond ten thousand times the points' extent draws as the orthographic camera.
        if (best.perspective() && best.distance > 1e4 * depth_extent) {
            best.distance = 0;
        }
    }
    return best;
}

double least_focal_px(int width, int height) { return 0.5 * std::max(std::max(width, height), 0); }

const char* camera_model_name(CameraModel model) {
    switch (model) {
        case CameraModel::orthographic:
            return "orthographic";
        case CameraModel::pinhole:
            return "pinhole";
        case CameraModel::automatic:
            break;
    }
    return "auto";
}

CameraModel parse_camera_model(const std::string& name) {
    for (CameraModel m : {CameraModel::automatic, CameraModel::orthographic, CameraModel::pinhole})
        if (name == camera_model_name(m)) return m;
    throw InputError("unknown camera '" + name + "' (auto, orthographic or pinhole)");
}

}  // namespace apathy
