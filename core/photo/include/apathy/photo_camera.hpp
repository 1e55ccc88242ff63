#pragma once
// The camera of a photo: scaled orthographic, as the paper's landmark fit, or a pinhole for faces
// close to the lens, where the nearer parts of the face are drawn larger.
#include <Eigen/Core>
#include <string>

namespace apathy {

/// A photo's camera. With q = R X (model x right and y up, the face looking along +z towards the
/// camera when R is the identity) and image y down:
///   scaled orthographic (distance 0): image = s * (q.x, -q.y) + t;
///   pinhole (distance d > 0):        image = s * d / (d - q.z) * (q.x, -q.y) + t,
/// the camera on the +z axis at d model units from the model's origin, so s is the pixels per
/// unit at the origin's depth, t the origin's image position and s * d the focal length in pixels.
/// As d grows the pinhole tends to the orthographic camera with the same s and t.
struct PhotoCamera {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    double scale = 1;  ///< pixels per model unit (at the origin's depth)
    Eigen::Vector2d translation = Eigen::Vector2d::Zero();
    double distance = 0;  ///< from the camera to the model's origin, model units; 0 = orthographic

    bool perspective() const { return distance > 0; }
    double focal_px() const { return scale * distance; }  ///< 0 for the orthographic camera
    Eigen::Vector2d project(const Eigen::Vector3d& x) const;
    /// d project / d x at x (2 x 3): project(x + e) ~ project(x) + J e.
    Eigen::Matrix<double, 2, 3> jacobian(const Eigen::Vector3d& x) const;
    /// Whether a surface at `point` with outward `normal` (model coordinates) turns towards the
    /// camera: towards the viewing direction, or for the pinhole towards the camera's centre.
    bool faces_camera(const Eigen::Vector3d& point, const Eigen::Vector3d& normal) const;
    /// R = Rz(roll) Rx(pitch) Ry(yaw), degrees; yaw turns the face to the image's right.
    static PhotoCamera from_angles(double yaw, double pitch, double roll, double scale, Eigen::Vector2d translation);
    Eigen::Vector3d yaw_pitch_roll() const;  ///< degrees, the same convention
};

/// Least-squares scaled-orthographic camera for 3D points X (3 x n) seen at x (2 x n): the
/// affine camera, then its nearest scaled rotation.
PhotoCamera estimate_camera(const Eigen::Matrix3Xd& points3d, const Eigen::Matrix2Xd& points2d);

/// Least-squares pinhole camera for the same points, by Levenberg-Marquardt from the
/// orthographic one: the focal length `focal_px` when it is > 0, else estimated with the pose, no
/// shorter than `least_focal_px`. Where the points cannot tell a finite distance from an infinite
/// one the result keeps the orthographic camera (distance 0).
PhotoCamera estimate_pinhole_camera(const Eigen::Matrix3Xd& points3d, const Eigen::Matrix2Xd& points2d, double focal_px = 0,
                                    double least_focal_px = 0);

/// The shortest focal length a photo of `width` x `height` pixels is taken to have: a 90-degree
/// field of view across its longer side (half that side), wider than a phone's main camera and
/// most lenses. Without it a few detector points can buy a little reprojection error with a
/// fish-eye's focal length and a face drawn too narrow.
double least_focal_px(int width, int height);

/// Which camera a landmark fit uses. `automatic` fits both and keeps the pinhole only where its
/// reprojection error is clearly lower (LandmarkFitOptions::pinhole_gain); a given focal length
/// means the pinhole.
enum class CameraModel { automatic, orthographic, pinhole };
const char* camera_model_name(CameraModel model);
CameraModel parse_camera_model(const std::string& name);  ///< "auto", "orthographic", "pinhole"; InputError otherwise

}  // namespace apathy
