// The photo's camera: the pinhole's projection and derivative, its estimation from points a known
// camera saw, and landmark fits that choose it for a face near the lens and not for a far one.
#include "apathy/error.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/photo_camera.hpp"
#include "apathy/random.hpp"
#include "fixtures.hpp"
#include "sources.hpp"

#include <doctest/doctest.h>
#include <Eigen/Geometry>

#include <cmath>

using namespace apathy;
using apathy::testing::builtin_model;

namespace {

Eigen::Matrix3Xd landmark_points(const Model& m, const Eigen::VectorXd& shape) {
    const std::vector<int>& landmarks = m.landmarks.at("ibug68");
    Eigen::Matrix3Xd X(3, 68);
    for (int i = 0; i < 68; ++i) X.col(i) = shape.segment<3>(3 * static_cast<Eigen::Index>(landmarks[static_cast<size_t>(i)]));
    return X;
}

Eigen::Matrix2Xd seen(const PhotoCamera& camera, const Eigen::Matrix3Xd& X, double noise_px, uint64_t seed) {
    Random rng(seed);
    Eigen::Matrix2Xd x(2, X.cols());
    for (Eigen::Index i = 0; i < X.cols(); ++i)
        x.col(i) = camera.project(X.col(i)) + noise_px * Eigen::Vector2d(rng.normal(), rng.normal());
    return x;
}

// A camera `distance_mm` from the landmarks' centre that draws the face about 200 px wide there.
PhotoCamera close_camera(const Eigen::Matrix3Xd& X, double yaw, double pitch, double distance_mm) {
    PhotoCamera c = PhotoCamera::from_angles(yaw, pitch, 3, 1.45, Eigen::Vector2d::Zero());
    const Eigen::Vector3d centre = X.rowwise().mean();
    c.distance = distance_mm + c.rotation.row(2).dot(centre);
    c.scale = 1.45 * distance_mm / c.distance;
    c.translation = Eigen::Vector2d(240, 240) - c.project(centre);
    return c;
}

double angle_degrees(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
    return Eigen::AngleAxisd(a.transpose() * b).angle() * 180 / 3.141592653589793;
}

}  // namespace

TEST_CASE("the pinhole projects nearer points larger, and its Jacobian is the projection's derivative") {
    PhotoCamera c = PhotoCamera::from_angles(20, -10, 5, 2, {100, 50});
    c.distance = 400;
    // Two points at the same height, one 100 units nearer the camera: drawn 400/300 as far from the origin's image.
    const Eigen::Vector3d far = c.rotation.transpose() * Eigen::Vector3d(30, 0, 0),
                          near = c.rotation.transpose() * Eigen::Vector3d(30, 0, 100);
    CHECK((c.project(far) - c.translation).x() == doctest::Approx(60));
    CHECK((c.project(near) - c.translation).x() == doctest::Approx(80));
    CHECK(c.focal_px() == doctest::Approx(800));
    const Eigen::Vector3d x(12, -30, 45);
    Eigen::Matrix<double, 2, 3> numeric;
    for (int k = 0; k < 3; ++k) {
        Eigen::Vector3d step = Eigen::Vector3d::Zero();
        step[k] = 1e-5;
        numeric.col(k) = (c.project(x + step) - c.project(x - step)) / 2e-5;
    }
    CHECK((numeric - c.jacobian(x)).norm() < 1e-6);
    // The surface's side: a normal along the ray to the camera's centre faces it, even where it
    // turns away from the viewing direction's axis.
    const Eigen::Vector3d point = c.rotation.transpose() * Eigen::Vector3d(200, 0, 0);
    const Eigen::Vector3d sideways = c.rotation.transpose() * Eigen::Vector3d(-1, 0, -0.05).normalized();
    CHECK(c.faces_camera(point, sideways));
    c.distance = 0;
    CHECK_FALSE(c.faces_camera(point, sideways));
}

TEST_CASE("a pinhole is recovered from exact points: pose, distance and focal length, estimated or given") {
    const Model& m = builtin_model();
    const Eigen::Matrix3Xd X = landmark_points(m, m.hosvd().mean_shape);
    for (const double yaw : {-30.0, 0.0, 25.0}) {
        CAPTURE(yaw);
        const PhotoCamera truth = close_camera(X, yaw, 10, 400);
        const Eigen::Matrix2Xd x = seen(truth, X, 0, 1);
        const PhotoCamera estimated = estimate_pinhole_camera(X, x);
        CHECK(angle_degrees(estimated.rotation, truth.rotation) < 0.01);
        CHECK(estimated.distance == doctest::Approx(truth.distance).epsilon(1e-3));
        CHECK(estimated.focal_px() == doctest::Approx(truth.focal_px()).epsilon(1e-3));
        const PhotoCamera given = estimate_pinhole_camera(X, x, truth.focal_px());
        CHECK(given.distance == doctest::Approx(truth.distance).epsilon(1e-4));
        CHECK((given.translation - truth.translation).norm() < 1e-3);
        // The orthographic camera cannot draw these points: its error is what the pinhole removes.
        const PhotoCamera orthographic = estimate_camera(X, x);
        double error = 0;
        for (int i = 0; i < 68; ++i) error += (orthographic.project(X.col(i)) - x.col(i)).squaredNorm();
        CHECK(std::sqrt(error / 68) > 1.0);
    }
}

TEST_CASE("an estimated focal length stays within a 90-degree view of the photo when its size is known") {
    CHECK(least_focal_px(500, 375) == 250);
    CHECK(least_focal_px(300, 640) == 320);
    const Model& m = builtin_model();
    const Eigen::Matrix3Xd X = landmark_points(m, m.hosvd().mean_shape);
    // A fish-eye's view: the face 120 mm from the lens, focal length about 170 px.
    const PhotoCamera wide = close_camera(X, 10, 0, 120);
    REQUIRE(wide.focal_px() < 250);
    const Eigen::Matrix2Xd x = seen(wide, X, 0, 1);
    CHECK(estimate_pinhole_camera(X, x).focal_px() == doctest::Approx(wide.focal_px()).epsilon(1e-3));
    const PhotoCamera kept = estimate_pinhole_camera(X, x, 0, 250);
    CHECK(kept.focal_px() >= 250 * (1 - 1e-9));
    CHECK(kept.focal_px() == doctest::Approx(250).epsilon(1e-6));
    CHECK_THROWS_AS(estimate_pinhole_camera(X, x, 0, -1), InputError);
}

TEST_CASE("points an orthographic camera saw give the orthographic camera back") {
    const Model& m = builtin_model();
    const Eigen::Matrix3Xd X = landmark_points(m, m.hosvd().mean_shape);
    const PhotoCamera truth = PhotoCamera::from_angles(15, 5, 0, 1.45, {240, 240});
    const PhotoCamera c = estimate_pinhole_camera(X, seen(truth, X, 0, 1));
    CHECK_FALSE(c.perspective());
    CHECK(angle_degrees(c.rotation, truth.rotation) < 1e-6);
}

// Ground truth: a training person's happiness 3 of the built-in cohort, its model landmark
// vertices through a pinhole 40 cm from the face: exact, and with 1 px noise (per axis, so about
// 1.2 px RMS is the floor any camera leaves).
TEST_CASE("a face 40 cm from the lens: auto fits the pinhole and at least halves the orthographic reprojection error") {
    const Model& m = builtin_model();
    const Eigen::VectorXd shape = m.synthesize(m.person_coefficients(3), m.expression_coefficients(m.expression_index("happiness_3")));
    const Eigen::Matrix3Xd X = landmark_points(m, shape);
    for (const double noise_px : {0.0, 1.0})
        for (const double yaw : {-20.0, 0.0, 30.0}) {
            CAPTURE(noise_px);
            CAPTURE(yaw);
            const PhotoCamera truth = close_camera(X, yaw, -8, 400);
            const Eigen::Matrix2Xd x = seen(truth, X, noise_px, 11);
            LandmarkFitOptions options = exact_point_options();
            options.camera = CameraModel::orthographic;
            const LandmarkFit orthographic = fit_landmarks(m, x, options);
            options.camera = CameraModel::automatic;
            const LandmarkFit automatic = fit_landmarks(m, x, options);
            options.focal_px = truth.focal_px();
            const LandmarkFit given = fit_landmarks(m, x, options);
            MESSAGE("noise " << noise_px << " px, yaw " << yaw << ": orthographic " << orthographic.reprojection_error_px << " px, auto "
                             << automatic.reprojection_error_px << " px at " << automatic.camera.distance << " mm (truth " << truth.distance
                             << "), the true focal length " << given.reprojection_error_px << " px");
            REQUIRE(automatic.camera.perspective());
            CHECK(automatic.orthographic_error_px == doctest::Approx(orthographic.reprojection_error_px));
            CHECK(automatic.camera.distance == doctest::Approx(truth.distance).epsilon(0.15));
            CHECK(angle_degrees(automatic.camera.rotation, truth.rotation) < 3);
            CHECK(given.camera.focal_px() == doctest::Approx(truth.focal_px()));
            if (noise_px == 0) {
                CHECK(automatic.reprojection_error_px < 0.5 * orthographic.reprojection_error_px);
                CHECK(given.reprojection_error_px < 0.5 * orthographic.reprojection_error_px);
            } else {
                CHECK(automatic.reprojection_error_px < 1.3);  // the noise's floor
                CHECK(given.reprojection_error_px < 1.3);
            }
        }
}

TEST_CASE("a face far from the lens keeps the orthographic camera, and the camera options' bad values are input errors") {
    const Model& m = builtin_model();
    const Eigen::VectorXd shape = m.synthesize(m.person_coefficients(7), m.expression_coefficients(m.expression_index("sadness_2")));
    const Eigen::Matrix3Xd X = landmark_points(m, shape);
    const Eigen::Matrix2Xd x = seen(close_camera(X, 15, 0, 20000), X, 1.0, 5);  // 20 m: a telephoto's view
    const LandmarkFit fit = fit_landmarks(m, x, exact_point_options());
    CHECK_FALSE(fit.camera.perspective());
    CHECK(fit.orthographic_error_px == doctest::Approx(fit.reprojection_error_px));

    LandmarkFitOptions options;
    options.focal_px = -5;
    CHECK_THROWS_WITH_AS(fit_landmarks(m, x, options), "the focal length is not a positive number of pixels", InputError);
    options.focal_px = std::nan("");
    CHECK_THROWS_AS(fit_landmarks(m, x, options), InputError);
    options.focal_px = 800;
    options.camera = CameraModel::orthographic;
    CHECK_THROWS_WITH_AS(fit_landmarks(m, x, options), "a focal length is given for the orthographic camera", InputError);
    CHECK(parse_camera_model("pinhole") == CameraModel::pinhole);
    CHECK(parse_camera_model("auto") == CameraModel::automatic);
    CHECK_THROWS_WITH_AS(parse_camera_model("fisheye"), "unknown camera 'fisheye' (auto, orthographic or pinhole)", InputError);
}

TEST_CASE("a pinhole fit round-trips through RESULT.json with its distance") {
    const Model& m = builtin_model();
    const Eigen::VectorXd shape = m.synthesize(m.person_coefficients(2), m.expression_coefficients(m.neutral_index()));
    const Eigen::Matrix3Xd X = landmark_points(m, shape);
    LandmarkFitOptions options = exact_point_options();
    options.camera = CameraModel::pinhole;
    const LandmarkFit fit = fit_landmarks(m, seen(close_camera(X, 0, 0, 400), X, 0.5, 2), options);
    REQUIRE(fit.camera.perspective());
    const LandmarkFitFile file = parse_landmark_fit(landmark_fit_json(m, fit), "r.json");
    CHECK(file.camera.distance == doctest::Approx(fit.camera.distance));
    const Eigen::Vector3d x = X.col(30);
    CHECK((file.camera.project(x) - fit.camera.project(x)).norm() < 1e-6);
    CHECK_THROWS_WITH_AS(parse_landmark_fit(R"({"person_coefficients": [1], "expression_coefficients": [1], "camera": {"rotation":
        [[1,0,0],[0,1,0],[0,0,1]], "scale": 1, "translation": [0, 0], "distance": -3}})",
                                            "bad.json"),
                         doctest::Contains("camera.distance"), InputError);
}
