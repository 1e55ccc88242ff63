#pragma once
// Fitting to 2D landmarks on a photo (paper Sec. VI): a camera (scaled orthographic as the paper's,
// or a pinhole for close-ups) and the person and expression coefficients, by alternating linear
// solves with the paper's priors.
#include "apathy/face_detection.hpp"
#include "apathy/fit.hpp"
#include "apathy/model.hpp"
#include "apathy/photo_camera.hpp"
#include "apathy/plot.hpp"
#include "apathy/reading.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace apathy {

/// How a landmark fit's expression is read. `coordinates`: the nearest half-line to the fitted
/// expression coordinates (nothing measured off the star). `points`: off the star in the points'
/// own metric, with the person as LandmarkFitOptions::anchor says. `face`: off the star from the
/// fitted face itself (read_face: each line's best position at the fitted person, in the dense
/// shape's metric), so that how far it lies off the star is measured.
/// `line_from_coordinates`: the line `coordinates` names, read as `points` reads it (the strength and
/// how far off the star in the points' own metric).
enum class LandmarkReading { coordinates, points, face, line_from_coordinates };

struct LandmarkFitOptions {
    /// prop2 by default: its expression prior pulls towards apathy, where prop1's pulls towards
    /// the mean training expression; on the labelled real photos prop1 (3000 / 300) read 15 of 17
    /// neutral faces above strength 1.5, prop2 (3000 / 30) none above 1.01 (docs/PHOTO_BENCHMARK.md).
    FitMethod method = FitMethod::prop2;
    std::string landmark_set = "ibug68";
    int max_iterations = 30;
    /// Let the jaw points (iBUG 0-16) slide to the silhouette. Off by default: on the photo
    /// benchmark sliding more than doubled the fitted faces' error (docs/PHOTO_BENCHMARK.md).
    bool slide_contour = false;
    /// The priors' weights relative to a dense fit's (the model's lambdas times the data term of
    /// a typical training shape), on the person and on the expression. A detector's 68 points
    /// are few and biased, so both need far more than a dense fit: at 3 the photo benchmark's
    /// heads lay beyond every training person. Chosen on that benchmark (docs/PHOTO_BENCHMARK.md)
    /// over 300..3000 x 1..300: the least neutral-face error, every head within the training
    /// persons, and with prop2 the most smiles read as happiness and every neutral face weak on the
    /// labelled real photos.
    double person_prior_weight = 3000;
    double expression_prior_weight = 30;
    /// How the expression is read (reading.hpp).
    LandmarkReading reading = LandmarkReading::coordinates;
    /// Each point's expected error relative to the others': a detector places the eye corners
    /// more surely than the jaw line, so each point's residual is divided by its own. Empty: a
    /// 68-point set takes ibug68_detector_spread() unless `equal_spreads`; any other set weighs
    /// its points alike.
    std::vector<double> point_spread;
    bool equal_spreads = false;
    /// Where each point lies from its landmark vertex, in the model's coordinates (mm; it turns
    /// with the head): a detector whose convention puts a point 2 mm below the model's vertex
    /// gives (0, -2, 0) for it. Empty: ibug68_detector_offsets() where `detector_offsets` and the
    /// model has them, else every point on its vertex.
    std::vector<Eigen::Vector3d> point_offsets;
    /// The points are dlib's (or another iBUG detector's): on a model with the ICT Face Model's
    /// landmark vertices (the built-in face, `import ict`) each is placed where dlib puts it. On
    /// the photo benchmark this read levels 3-4 right 62% and 61% (on the vertices: 62% and 52%)
    /// and on the labelled real photos 40 of 46 smiles (38) (docs/PHOTO_BENCHMARK.md).
    bool detector_offsets = true;
    PersonAnchor anchor = PersonAnchor::prior;
    CameraModel camera = CameraModel::automatic;
    /// The pinhole's focal length in pixels when known (> 0: the pinhole, at this focal length).
    double focal_px = 0;
    /// The shortest focal length an estimate may take (0: any); least_focal_px(photo size) for a
    /// photo, as the command line, the viewer and Python's image_size set it.
    double least_focal_px = 0;
    /// `automatic` keeps the pinhole when its reprojection error is below (1 - pinhole_gain) times
    /// the orthographic one's: a face far from the camera projects the same either way, and the
    /// pinhole's one more unknown lowers the error a little on any points. Chosen on the photo
    /// benchmark's close-ups and the labelled real photos (docs/PHOTO_BENCHMARK.md, "The camera"):
    /// 5% keeps nearly all the close-ups' gain and the pinhole for 10 of the 68 real faces.
    double pinhole_gain = 0.05;
};

/// Options for points that are the model's own landmark vertices projected with about a pixel of
/// noise (synthetic data): prop1 with light priors, as 3 gave the least shape error on held-out
/// procedural cohort faces at 1 px noise, every point alike and on its vertex. A detector's points need the
/// defaults.
LandmarkFitOptions exact_point_options();

/// How far a face detector's 68 iBUG points lie from the model's landmark vertices, by group
/// (jaw, brows, nose, eyes, lips), in mm: dlib's points on the photo benchmark's renders of unseen
/// persons (docs/PHOTO_BENCHMARK.md). The jaw line has no fixed place on the skin and the brows'
/// points sit on hair, so they count for less than the eye corners and the lips.
std::vector<double> ibug68_detector_spread();

/// Where dlib's 68 points lie from the model's `landmark_set` vertices when those are the ICT Face
/// Model's (the built-in face and `import ict` models), in the model's coordinates (mm, x right, y
/// up, z out of the face): measured on the photo benchmark's renders of persons the model was not
/// trained on (src/detector_offsets.cpp). Empty for any other landmark vertices.
std::vector<Eigen::Vector3d> ibug68_detector_offsets(const Model& model, const std::string& landmark_set = "ibug68");

struct LandmarkFit {
    PhotoCamera camera;
    FitResult shape;            ///< u2, u3, weights, nearest emotion and strength
    std::vector<int> vertices;  ///< the vertex matched to each landmark at the end
    /// Each landmark's offset from its vertex as fitted (model coordinates; zeros on the
    /// vertices): the fitted point is the vertex plus this, which reprojection_error_px measures.
    std::vector<Eigen::Vector3d> point_offsets;
    double reprojection_error_px = 0;  ///< RMS over landmarks
    /// `automatic`: the orthographic fit's error, whichever camera was kept (else 0).
    double orthographic_error_px = 0;
    int iterations = 0;
    /// How typical the fitted head is (person_typicality.hpp): its apathy face's distance from
    /// the mean training person's, in the training persons' RMS distances; `farthest_training_person`
    /// is the training cohort's own largest, so a head beyond it is one nobody trained has.
    double head_distance = 0, farthest_training_person = 0;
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
                                           const std::vector<std::vector<int>>& candidates, const PhotoCamera& camera);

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
    PhotoCamera camera;  ///< with its distance when the fit's camera was a pinhole
    Eigen::VectorXd u2, u3;
    double reprojection_error_px = 0;
    std::string emotion;
    double strength = 0;
};
/// `face`: which of a `--face all` list (0 = most confident); a single fit is face 0.
LandmarkFitFile parse_landmark_fit(const std::string& text, const std::string& source, int face = 0);
LandmarkFitFile read_landmark_fit(const std::string& path, int face = 0);

/// A landmark fit over its photo (width x height): the camera-facing triangles' edges of the
/// fitted mesh projected through the fitted camera, the given points (green) and the fitted
/// landmarks (red). Rasterise with Figure::raster(photo).
Figure landmark_fit_overlay(const Model& model, const LandmarkFit& fit, const Eigen::Matrix2Xd& points, int width, int height);

}  // namespace apathy
