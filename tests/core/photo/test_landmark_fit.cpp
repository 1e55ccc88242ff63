// Fitting to 2D landmarks: the built-in cohort's shapes seen by known cameras.
#include "apathy/cohort.hpp"
#include "apathy/error.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/pts.hpp"
#include "apathy/random.hpp"
#include "fixtures.hpp"

#include <doctest/doctest.h>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace apathy;

namespace {

// 30 persons; person 0 is held out of the model (a face the model has never seen).
struct Setup {
    Cohort cohort;
    Model model;
};
const Setup& setup() {
    static const Setup s = [] {
        CohortSpec spec;
        spec.persons = 30;
        Setup out{make_cohort(spec), {}};
        Dataset training = out.cohort.data;
        const int P = training.person_count(), E = training.expression_count();
        training.persons.erase(training.persons.begin());
        Eigen::MatrixXd shapes(training.shapes.rows(), static_cast<Eigen::Index>(P - 1) * E);
        for (int e = 0; e < E; ++e)
            for (int p = 1; p < P; ++p) shapes.col((p - 1) + static_cast<Eigen::Index>(P - 1) * e) = out.cohort.data.shape(p, e);
        training.shapes = shapes;
        out.model = train_model(training);
        return out;
    }();
    return s;
}

// What a landmark detector reports for a shape under a camera: the landmarks' projections,
// the jaw points at the silhouette, plus Gaussian pixel noise.
Eigen::Matrix2Xd observe(const Model& m, const Eigen::VectorXd& shape, const PhotoCamera& camera, double noise_px, uint64_t seed) {
    const std::vector<int>& landmarks = m.landmarks.at("ibug68");
    const std::vector<int> seen = visible_landmark_vertices(shape, landmarks, contour_candidates(m, landmarks), camera);
    Random rng(seed);
    Eigen::Matrix2Xd points(2, 68);
    for (int i = 0; i < 68; ++i)
        points.col(i) = camera.project(shape.segment<3>(3 * static_cast<Eigen::Index>(seen[static_cast<size_t>(i)]))) +
                        noise_px * Eigen::Vector2d(rng.normal(), rng.normal());
    return points;
}

double rotation_error_degrees(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
    return Eigen::AngleAxisd(a.transpose() * b).angle() * 180 / 3.141592653589793;
}

// RMS distance (mm) after the best similarity transform of `shape` onto `truth`: what a single
// view can tell, since a larger face seen from further away gives the same image.
double aligned_rms_mm(const Eigen::VectorXd& shape, const Eigen::VectorXd& truth) {
    const Eigen::Index n = shape.size() / 3;
    const Eigen::Map<const Eigen::Matrix3Xd> a(shape.data(), 3, n), b(truth.data(), 3, n);
    const Eigen::Matrix4d T = Eigen::umeyama(a, b, true);
    const Eigen::Matrix3Xd moved = (T.topLeftCorner<3, 3>() * a).colwise() + T.topRightCorner<3, 1>();
    return std::sqrt((moved - b).squaredNorm() / static_cast<double>(n));
}

// Each vertex plus its offset, through the camera: where a detector with those offsets puts the points.
Eigen::Matrix2Xd offset_points(const PhotoCamera& camera, const Eigen::VectorXd& shape, const std::vector<int>& vertices,
                               const std::vector<Eigen::Vector3d>& offsets) {
    Eigen::Matrix2Xd points(2, static_cast<Eigen::Index>(vertices.size()));
    for (size_t i = 0; i < vertices.size(); ++i)
        points.col(static_cast<Eigen::Index>(i)) =
            camera.project(shape.segment<3>(3 * static_cast<Eigen::Index>(vertices[i])) + offsets[i]);
    return points;
}

}  // namespace

TEST_CASE("scaled-orthographic camera from exact correspondences is recovered exactly") {
    const Model& m = setup().model;
    const PhotoCamera truth = PhotoCamera::from_angles(25, -10, 5, 2.5, {320, 240});
    Eigen::Matrix3Xd X(3, 68);
    const auto& landmarks = m.landmarks.at("ibug68");
    for (int i = 0; i < 68; ++i)
        X.col(i) = m.hosvd().mean_shape.segment<3>(3 * static_cast<Eigen::Index>(landmarks[static_cast<size_t>(i)]));
    Eigen::Matrix2Xd x(2, 68);
    for (int i = 0; i < 68; ++i) x.col(i) = truth.project(X.col(i));
    const PhotoCamera c = estimate_camera(X, x);
    CHECK(rotation_error_degrees(c.rotation, truth.rotation) < 1e-8);
    CHECK(c.scale == doctest::Approx(2.5).epsilon(1e-12));
    CHECK((c.translation - truth.translation).norm() < 1e-8);
    const Eigen::Vector3d angles = c.yaw_pitch_roll();
    CHECK(angles[0] == doctest::Approx(25));
    CHECK(angles[1] == doctest::Approx(-10));
    CHECK(angles[2] == doctest::Approx(5));
    CHECK(c.rotation.determinant() == doctest::Approx(1));
}

// Ground truth: the cohort's own shapes (person 0 unseen by the model, person 3 in it) at
// happiness level 3, seen by cameras at known angles. A single orthographic view cannot tell a
// larger face further away from a smaller one nearer, so shapes are compared after the best
// similarity transform and the scale only to within the cohort's spread of face sizes (5%).
TEST_CASE("a cohort face seen by a known camera (yaw -40..40 degrees) with 1 px noise: camera, shape and expression recovered") {
    const Setup& s = setup();
    const Model& m = s.model;
    const int expression = m.expression_index("happiness_3");
    // Per view: camera and reprojection. Over the five views: shape and emotion, since a single
    // view's shape error moves with rounding (clang -O1 and gcc -O3 stop at different iterates and
    // pick different silhouette vertices), while the method's accuracy over views does not.
    for (const int person : {0, 3}) {
        CAPTURE(person);
        const Eigen::VectorXd truth = s.cohort.data.shape(person, expression);
        const double mean_error = aligned_rms_mm(m.hosvd().mean_shape, truth);
        double shape_error_sum = 0;
        int read_as_happiness = 0;
        for (const double yaw : {-40.0, -20.0, 0.0, 20.0, 40.0}) {
            CAPTURE(yaw);
            const PhotoCamera camera = PhotoCamera::from_angles(yaw, 8, -4, 2.0, {320, 260});
            const Eigen::Matrix2Xd points = observe(m, truth, camera, 1.0, 7);
            LandmarkFitOptions options = exact_point_options();  // the model's own vertices, 1 px noise,
            options.slide_contour = true;                        // the jaw's on the silhouette
            const LandmarkFit fit = fit_landmarks(m, points, options);
            const Eigen::VectorXd shape = m.synthesize(fit.shape.u2, fit.shape.u3);
            const double rotation_error = rotation_error_degrees(fit.camera.rotation, camera.rotation);
            const double scale_error = std::abs(fit.camera.scale / camera.scale - 1);
            const double shape_error = aligned_rms_mm(shape, truth);
            const std::string emotion = m.star().lines[static_cast<size_t>(fit.shape.reading.line)].emotion;
            MESSAGE(std::string(person == 0 ? "unseen" : "training")
                    << " person, yaw " << yaw << ": rotation error " << rotation_error << " deg, scale error " << 100 * scale_error
                    << "%, reprojection " << fit.reprojection_error_px << " px, aligned shape RMS " << shape_error << " mm (mean shape "
                    << mean_error << " mm), " << emotion << " at strength " << fit.shape.reading.strength << ", " << fit.iterations
                    << " iterations");
            CHECK(rotation_error < 4.0);
            CHECK(scale_error < 0.08);
            CHECK(fit.reprojection_error_px < 2.5);                       // 1 px per axis is 1.41 px RMS
            CHECK(shape_error < (person == 0 ? 1.1 : 0.8) * mean_error);  // no view much worse than knowing nothing
            shape_error_sum += shape_error;
            if (emotion == "happiness" && std::abs(fit.shape.reading.strength - 3) < 1.0) ++read_as_happiness;
        }
        CHECK(shape_error_sum / 5 < (person == 0 ? 0.85 : 0.6) * mean_error);
        CHECK(read_as_happiness >= 4);
    }
}

// A planted convention: a detector that puts each group of points a known distance from the
// model's landmark vertices (brows below them, eyes and nose above, the lips in front), as dlib's
// points lie from the built-in model's (docs/PHOTO_BENCHMARK.md). Given those offsets, the fit
// must do as well as on the vertices themselves; without them it must not.
TEST_CASE("point offsets: points a known distance from their vertices fit as well as the vertices, given the offsets") {
    const Setup& s = setup();
    const Model& m = s.model;
    const Eigen::VectorXd truth = s.cohort.data.shape(3, m.expression_index("happiness_3"));
    const PhotoCamera camera = PhotoCamera::from_angles(20, 5, -3, 2.0, {320, 260});
    std::vector<Eigen::Vector3d> offsets;
    for (const auto& [count, offset] : std::vector<std::pair<int, Eigen::Vector3d>>{
             {17, {0, -1, 0}}, {10, {0, -3, 0}}, {9, {0, 3, 0}}, {12, {0, 2.5, 0}}, {20, {0, 1.5, 1}}})
        offsets.insert(offsets.end(), static_cast<size_t>(count), offset);
    const std::vector<int>& landmarks = m.landmarks.at("ibug68");
    Random rng(11);
    Eigen::Matrix2Xd noise(2, 68);
    for (int i = 0; i < 68; ++i) noise.col(i) = 0.5 * Eigen::Vector2d(rng.normal(), rng.normal());
    const Eigen::Matrix2Xd on_vertices =
        offset_points(camera, truth, landmarks, std::vector<Eigen::Vector3d>(68, Eigen::Vector3d::Zero())) + noise;
    const Eigen::Matrix2Xd off_vertices = offset_points(camera, truth, landmarks, offsets) + noise;
    LandmarkFitOptions options = exact_point_options();
    const LandmarkFit reference = fit_landmarks(m, on_vertices, options);
    const LandmarkFit unaware = fit_landmarks(m, off_vertices, options);
    options.point_offsets = offsets;
    const LandmarkFit aware = fit_landmarks(m, off_vertices, options);
    auto error = [&](const LandmarkFit& f) { return aligned_rms_mm(m.synthesize(f.shape.u2, f.shape.u3), truth); };
    MESSAGE("on the vertices: " << error(reference) << " mm, " << reference.reprojection_error_px
                                << " px; offset points given the offsets: " << error(aware) << " mm, " << aware.reprojection_error_px
                                << " px; not given them: " << error(unaware) << " mm, " << unaware.reprojection_error_px << " px");
    CHECK(aware.reprojection_error_px < 1.5 * reference.reprojection_error_px);
    CHECK(error(aware) < 1.1 * error(reference));
    CHECK(aware.shape.reading.emotion == "happiness");
    CHECK(unaware.reprojection_error_px > 1.5 * aware.reprojection_error_px);
    CHECK(error(unaware) > 1.25 * error(aware));
}

// The committed table (src/detector_offsets.cpp) is of the ICT Face Model's vertices: the
// built-in face has them, the procedural cohort's landmark vertices are others.
TEST_CASE("dlib's offsets: the built-in face has them, mirrored and zero on the jaw, and a default fit places the points there") {
    const Model& builtin = apathy::testing::builtin_model();
    const std::vector<Eigen::Vector3d> offsets = ibug68_detector_offsets(builtin);
    REQUIRE(offsets.size() == 68);
    CHECK(ibug68_detector_offsets(setup().model).empty());
    for (int i = 0; i < 17; ++i) CHECK(offsets[static_cast<size_t>(i)].norm() == 0);
    // Mirrored pairs (the eyes' outer corners, the mouth's corners, the brows' inner ends): x negated.
    for (const auto& [a, b] : std::vector<std::pair<int, int>>{{36, 45}, {48, 54}, {21, 22}, {31, 35}}) {
        CHECK(offsets[static_cast<size_t>(a)].x() == doctest::Approx(-offsets[static_cast<size_t>(b)].x()));
        CHECK(offsets[static_cast<size_t>(a)].y() == doctest::Approx(offsets[static_cast<size_t>(b)].y()));
    }
    double brows_y = 0, eyes_y = 0;  // as the correspondence table has them: brows below, eyes above
    for (int i = 17; i < 27; ++i) brows_y += offsets[static_cast<size_t>(i)].y() / 10;
    for (int i = 36; i < 48; ++i) eyes_y += offsets[static_cast<size_t>(i)].y() / 12;
    CHECK(brows_y < -1);
    CHECK(eyes_y > 1);

    // Points where dlib would put them on a training person's face: the default fit explains them.
    const Eigen::VectorXd truth =
        builtin.synthesize(builtin.person_coefficients(3), builtin.expression_coefficients(builtin.expression_index("happiness_3")));
    const PhotoCamera camera = PhotoCamera::from_angles(-15, 5, 0, 1.5, {240, 240});
    const Eigen::Matrix2Xd points = offset_points(camera, truth, builtin.landmarks.at("ibug68"), offsets);
    const LandmarkFit placed = fit_landmarks(builtin, points);
    LandmarkFitOptions on_vertices;
    on_vertices.detector_offsets = false;
    const LandmarkFit unplaced = fit_landmarks(builtin, points, on_vertices);
    MESSAGE("reprojection with dlib's offsets " << placed.reprojection_error_px << " px, on the vertices " << unplaced.reprojection_error_px
                                                << " px");
    CHECK(placed.reprojection_error_px < 0.7 * unplaced.reprojection_error_px);
    // The fit says which offsets it used: its fitted points are those vertices plus them.
    REQUIRE(placed.point_offsets.size() == 68);
    const Eigen::Matrix2Xd fitted_points =
        offset_points(placed.camera, builtin.synthesize(placed.shape.u2, placed.shape.u3), placed.vertices, placed.point_offsets);
    CHECK(std::sqrt((fitted_points - points).squaredNorm() / 68) == doctest::Approx(placed.reprojection_error_px).epsilon(1e-6));
    CHECK(unplaced.point_offsets == std::vector<Eigen::Vector3d>(68, Eigen::Vector3d::Zero()));
    const nlohmann::json written = nlohmann::json::parse(landmark_fit_json(builtin, placed));
    CHECK(written["point_offsets_mm"][21] ==
          std::vector<double>{offsets[21].x(), offsets[21].y(), offsets[21].z()});  // the brow's inner end, below its vertex
}

TEST_CASE("landmark fit: wrong point counts, missing landmark sets and non-finite points are input errors") {
    const Model& m = setup().model;
    CHECK_THROWS_AS(fit_landmarks(m, Eigen::Matrix2Xd::Zero(2, 5)), InputError);
    Eigen::Matrix2Xd points = Eigen::Matrix2Xd::Zero(2, 68);
    points(0, 3) = std::nan("");
    CHECK_THROWS_AS(fit_landmarks(m, points), InputError);
    LandmarkFitOptions options;
    options.landmark_set = "nowhere";
    CHECK_THROWS_WITH_AS(fit_landmarks(m, Eigen::Matrix2Xd::Zero(2, 68), options), doctest::Contains("nowhere"), InputError);
    options.landmark_set = "ibug68";
    options.point_spread.assign(67, 1.0);
    CHECK_THROWS_WITH_AS(fit_landmarks(m, Eigen::Matrix2Xd::Zero(2, 68), options), "67 point spreads given for 68 landmarks", InputError);
    options.point_spread.assign(68, 1.0);
    options.point_spread[9] = 0;
    CHECK_THROWS_WITH_AS(fit_landmarks(m, Eigen::Matrix2Xd::Zero(2, 68), options), "a point spread is not a positive number", InputError);
    options.point_spread.clear();
    options.point_offsets.assign(67, Eigen::Vector3d::Zero());
    CHECK_THROWS_WITH_AS(fit_landmarks(m, Eigen::Matrix2Xd::Zero(2, 68), options), "67 point offsets given for 68 landmarks", InputError);
    options.point_offsets.assign(68, Eigen::Vector3d::Zero());
    options.point_offsets[5].y() = std::nan("");
    CHECK_THROWS_WITH_AS(fit_landmarks(m, Eigen::Matrix2Xd::Zero(2, 68), options), "a point offset is not a finite number", InputError);
}

TEST_CASE("fit-landmarks results round-trip through RESULT.json") {
    const Setup& s = setup();
    const Model& m = s.model;
    const PhotoCamera camera = PhotoCamera::from_angles(10, 0, 0, 2.0, {320, 260});
    const LandmarkFit fit = fit_landmarks(m, observe(m, s.cohort.data.shape(3, 0), camera, 0.5, 3));
    const LandmarkFitFile file = parse_landmark_fit(landmark_fit_json(m, fit), "r.json");
    CHECK((file.u2 - fit.shape.u2).norm() < 1e-12);
    CHECK((file.u3 - fit.shape.u3).norm() < 1e-12);
    CHECK((file.camera.rotation - fit.camera.rotation).norm() < 1e-12);
    CHECK(file.camera.scale == fit.camera.scale);
    CHECK(file.reprojection_error_px == fit.reprojection_error_px);
    // The default reading is the nearest half-line in expression coordinates: it says which line
    // and how strong, and that it did not measure how far off the star the face is. Read in the
    // points' metric or from the fitted face, it did.
    const nlohmann::json coordinates = nlohmann::json::parse(landmark_fit_json(m, fit));
    CHECK(coordinates["emotion"] == fit.shape.reading.emotion);
    CHECK(coordinates["clarity"] == "not measured");
    CHECK(coordinates["off_star"].is_null());
    CHECK(coordinates["nearest_lines"].size() == 1);
    // The procedural cohort's landmarks have no detector offsets: every point on its vertex.
    REQUIRE(coordinates["point_offsets_mm"].size() == 68);
    CHECK(coordinates["point_offsets_mm"][40] == std::vector<double>{0, 0, 0});
    LandmarkFitOptions on_star;
    on_star.reading = LandmarkReading::points;
    const LandmarkFit star_fit = fit_landmarks(m, observe(m, s.cohort.data.shape(3, 0), camera, 0.5, 3), on_star);
    const nlohmann::json star = nlohmann::json::parse(landmark_fit_json(m, star_fit));
    CHECK(star["off_star"].is_number());
    CHECK(star["clarity"] != "not measured");
    CHECK(star["nearest_lines"].size() == 2);
    // Read from the fitted face: the viewer's reading of that face, off_star measured.
    LandmarkFitOptions from_face;
    from_face.reading = LandmarkReading::face;
    const LandmarkFit face_fit = fit_landmarks(m, observe(m, s.cohort.data.shape(3, 0), camera, 0.5, 3), from_face);
    const StarReading viewer_reading = read_face(m, face_fit.shape.u2, face_fit.shape.u3);
    CHECK(face_fit.shape.reading.line == viewer_reading.line);
    CHECK(face_fit.shape.reading.strength == doctest::Approx(viewer_reading.strength));
    CHECK(face_fit.shape.reading.off_star_measured);
    CHECK(nlohmann::json::parse(landmark_fit_json(m, face_fit))["off_star"].is_number());
    CHECK_THROWS_WITH_AS(parse_landmark_fit("{\"camera\": 1}", "bad.json"), doctest::Contains("bad.json: not a fit-landmarks result"),
                         InputError);
}
