// Fitting to 2D landmarks: the built-in cohort's shapes seen by known cameras.
#include "apathy/cohort.hpp"
#include "apathy/error.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/pts.hpp"
#include "apathy/random.hpp"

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
