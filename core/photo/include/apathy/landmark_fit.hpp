#pragma once
// Fitting to 2D landmarks on a photo (paper Sec. VI): a scaled-orthographic camera and the
// person and expression coefficients, by alternating linear solves with the paper's priors.
#include "apathy/face_detection.hpp"
#include "apathy/fit.hpp"
#include "apathy/model.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace apathy {

/// Image = s * [1 0 0; 0 -1 0] * R * X + t: model x right and y up, image y down; the face
/// looks along +z towards the camera when R is the identity.
struct OrthoCamera {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    double scale = 1;  ///< pixels per model unit
    Eigen::Vector2d translation = Eigen::Vector2d::Zero();

    Eigen::Vector2d project(const Eigen::Vector3d& x) const;
    /// R = Rz(roll) Rx(pitch) Ry(yaw), degrees; yaw turns the face to the image's right.
    static OrthoCamera from_angles(double yaw, double pitch, double roll, double scale, Eigen::Vector2d translation);
    Eigen::Vector3d yaw_pitch_roll() const;  ///< degrees, the same convention
};

/// Least-squares scaled-orthographic camera for 3D points X (3 x n) seen at x (2 x n): the
/// affine camera, then its nearest scaled rotation.
OrthoCamera estimate_camera(const Eigen::Matrix3Xd& points3d, const Eigen::Matrix2Xd& points2d);

struct LandmarkFitOptions {
    FitMethod method = FitMethod::prop1;
    std::string landmark_set = "ibug68";
    int max_iterations = 30;
    bool slide_contour = true;  ///< let the jaw points (iBUG 0-16) slide to the silhouette
    /// The priors' weight relative to a dense fit's (the model's lambdas times the data term of
    /// a typical training shape). Landmarks are few and noisy, so they need more: 3 gave the
    /// least shape error on held-out cohort faces with 1 px noise, over 1..300 (docs/MODEL.md).
    double prior_weight = 3;
};

struct LandmarkFit {
    OrthoCamera camera;
    FitResult shape;                   ///< u2, u3, weights, nearest emotion and strength
    std::vector<int> vertices;         ///< the vertex matched to each landmark at the end
    double reprojection_error_px = 0;  ///< RMS over landmarks
    int iterations = 0;
};

/// `points` are the 2D landmarks in the order of the model's `landmark_set`.
LandmarkFit fit_landmarks(const Model& model, const Eigen::Matrix2Xd& points, const LandmarkFitOptions& options = {});

/// Jaw contour: for each of the first 17 landmarks of an iBUG-68 set, the vertices it may slide
/// to: those of the mean shape that lie, in front view, in a narrow wedge from the landmarks'
/// centre through that landmark, no nearer the centre than it and not far behind it.
std::vector<std::vector<int>> contour_candidates(const Model& model, const std::vector<int>& landmark_vertices);

/// The mesh vertex of each landmark as a detector sees it through `camera`: the fixed vertex,
/// or for contour points the candidate that projects furthest outwards from the landmarks' centre.
std::vector<int> visible_landmark_vertices(const Eigen::VectorXd& shape, const std::vector<int>& landmark_vertices,
                                           const std::vector<std::vector<int>>& candidates, const OrthoCamera& camera);

/// What RESULT.json of `apathy fit-landmarks` says about a fit beyond the fit itself: where the
/// points came from, the detector's face, the photo, the textured mesh and the morph frames.
struct LandmarkFitRecord {
    std::string landmarks_from;  ///< the .pts path or "dlib" ("" leaves it out)
    bool detected = false;       ///< the face below is the detector's
    FaceBox box;
    int face_index = 0, faces_found = 0;
    std::string image;  ///< the photo's path ("" without one)
    int image_width = 0, image_height = 0;
    std::string textured_mesh;  ///< the textured OBJ's path ("" without one)
    int vertices_seen = 0;
    std::vector<std::pair<std::string, std::vector<std::string>>> morph;  ///< target, its frame files
};
/// RESULT.json of `apathy fit-landmarks` for one face, and for `--face all` the list (most
/// confident first); its reader is parse_landmark_fit (apathy-render --fit).
std::string landmark_fit_json(const Model& model, const LandmarkFit& fit, const LandmarkFitRecord& record = {});
std::string landmark_fits_json(const Model& model, const std::vector<std::pair<LandmarkFit, LandmarkFitRecord>>& fits);
struct LandmarkFitFile {
    OrthoCamera camera;
    Eigen::VectorXd u2, u3;
    double reprojection_error_px = 0;
    std::string emotion;
    double strength = 0;
};
/// `face`: which of a `--face all` list (0 = most confident); a single fit is face 0.
LandmarkFitFile parse_landmark_fit(const std::string& text, const std::string& source, int face = 0);
LandmarkFitFile read_landmark_fit(const std::string& path, int face = 0);

}  // namespace apathy
