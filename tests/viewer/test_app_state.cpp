// What the viewer's panels do to the state, tested without a window.
#include "app_state.hpp"
#include "scene.hpp"

#include "apathy/cohort.hpp"
#include "apathy/error.hpp"
#include "apathy/gltf_export.hpp"
#include "apathy/planted.hpp"
#include "apathy/pts.hpp"
#include "sources.hpp"

#include <doctest/doctest.h>
#include <unistd.h>
#include <filesystem>
#include <fstream>

using namespace apathy;
using namespace apathy::viewer;
namespace fs = std::filesystem;

namespace {
std::shared_ptr<const Model> small_model() {
    static const auto model = [] {
        PlantedSpec spec;
        spec.persons = 9;
        spec.grid = 8;
        spec.noise = 0.01;
        return std::make_shared<const Model>(train_model(make_planted_dataset(spec).data));
    }();
    return model;
}
AppState fresh() { return make_state(small_model(), "test"); }
}  // namespace

TEST_CASE("a fresh state shows person 0 at apathy") {
    const AppState s = fresh();
    CHECK(s.person == small_model()->person_coefficients(0));
    CHECK(s.expression == small_model()->apathy_coefficients());
    CHECK(s.person_weights.sum() == doctest::Approx(1));
}

TEST_CASE("each person or expression action counts a change, so the mesh view and the photo edit catch up") {
    AppState s = fresh();
    const uint64_t person = s.person_version, expression = s.expression_version;
    set_emotion_strength(s, 0, 2.0f);
    CHECK(s.expression_version > expression);
    CHECK(s.person_version == person);  // the person's mesh is not re-contracted for an expression
    select_person(s, 1);
    CHECK(s.person_version > person);
    const uint64_t after = s.expression_version;
    CHECK_THROWS(set_emotion_strength(s, 99, 1.0f));  // refused: nothing changed
    CHECK(s.expression_version == after);
}

TEST_CASE("person panel: pick, mix with weights that keep summing to one, morph A to B, random") {
    const Model& m = *small_model();
    AppState s = fresh();
    select_person(s, 4);
    CHECK(s.person == m.person_coefficients(4));
    set_person_weight(s, 2, 0.25);
    CHECK(s.person_weights.sum() == doctest::Approx(1));
    CHECK(s.person_weights[2] == doctest::Approx(0.25));
    CHECK(s.person_weights[4] == doctest::Approx(0.75));
    CHECK((s.person - (0.75 * m.person_coefficients(4) + 0.25 * m.person_coefficients(2))).norm() < 1e-12);
    morph_persons(s, 1, 6, 0.5f);
    CHECK((s.person - 0.5 * (m.person_coefficients(1) + m.person_coefficients(6))).norm() < 1e-12);
    CHECK((current_shape(s) - m.synthesize(s.person, s.expression)).norm() < 1e-9);
    random_person(s, 7);
    const Eigen::VectorXd first = s.person;
    random_person(s, 7);
    CHECK(s.person == first);  // a seed gives the same person
    random_person(s, 8);
    CHECK(s.person != first);
    CHECK(s.person.allFinite());
    CHECK(s.person_weights.size() == 0);
    // Plausible: about as far from the mean person as the training persons are.
    const Eigen::RowVectorXd mean = m.hosvd().person_basis.colwise().mean();
    double spread = 0;
    for (int p = 0; p < m.person_count(); ++p) spread = std::max(spread, (m.hosvd().person_basis.row(p) - mean).norm());
    CHECK((s.person.transpose() - mean).norm() < 3 * spread);
}

TEST_CASE("expression panel: axes, emotion strength, apathy, neutral, training expressions") {
    const Model& m = *small_model();
    AppState s = fresh();
    REQUIRE(axis_count(s) == m.expression_rank());
    set_axis(s, 1, 0.8);
    CHECK(axis_value(s, 1) == doctest::Approx(0.8));
    CHECK(axis_value(s, 0) == doctest::Approx(0).epsilon(1e-9));
    float lo, hi;
    axis_range(s, 0, lo, hi);
    CHECK(lo < 0);
    CHECK(lo == -hi);  // zero in the middle of the slider
    for (int j = 0; j < m.expression_count(); ++j) {
        const double c = m.expression_to_axes(m.expression_coefficients(j))[0];
        CHECK(c > lo);
        CHECK(c < hi);
    }
    const int happiness = m.star().line_of("happiness");
    set_emotion_strength(s, happiness, 2.5f);
    StarReading r = current_reading(s);
    CHECK(r.line == happiness);
    CHECK(r.strength == doctest::Approx(2.5));
    CHECK(r.distance < 1e-9);
    set_apathy(s);
    CHECK(current_reading(s).apathy_distance < 1e-12);
    set_neutral(s);
    CHECK(s.expression == m.expression_coefficients(m.neutral_index()));
    set_training_expression(s, m.expression_index("surprise_3"));
    CHECK(s.emotion == m.star().line_of("surprise"));
    CHECK(s.strength == 3);
    set_plot_point(s, 0, 2, 0.1, -0.2);
    CHECK(s.expression[0] == 0.1);
    CHECK(s.expression[2] == -0.2);
}

TEST_CASE("expression read-out: on its line, off the star by a share, between two lines, neutral") {
    const Model& m = *small_model();
    AppState s = fresh();
    const int happiness = m.star().line_of("happiness"), surprise = m.star().line_of("surprise");
    set_emotion_strength(s, happiness, 2.5f);
    CHECK(reading_text(current_reading(s)) == "now: happiness 2.50, on its line");
    // A tenth of the way to surprise 2.5: still happiness, now some per cent off the star.
    s.expression = 0.9 * m.star().point(happiness, 2.5) + 0.1 * m.star().point(surprise, 2.5);
    const StarReading near = current_reading(s);
    CHECK(near.emotion == "happiness");
    CHECK(near.off_star > 0.01);
    CHECK(reading_text(near).find("% off the star") != std::string::npos);
    // Halfway: both are named, neither is claimed.
    s.expression = 0.5 * m.star().point(happiness, 2.5) + 0.5 * m.star().point(surprise, 2.5);
    const std::string half = reading_text(current_reading(s));
    CHECK((half == "now: between happiness and surprise" || half == "now: between surprise and happiness"));
    set_apathy(s);
    CHECK(reading_text(current_reading(s)) == "now: neutral");
}

TEST_CASE("a failing action leaves the state as it was") {
    AppState s = fresh();
    set_axis(s, 0, 0.3);
    const Eigen::VectorXd expression = s.expression, person = s.person;
    CHECK_THROWS_AS(select_person(s, 99), InputError);
    CHECK_THROWS_AS(set_axis(s, 42, 1.0), InputError);
    CHECK_THROWS_AS(set_person_weights(s, Eigen::VectorXd::Zero(9)), InputError);
    CHECK_THROWS_AS(set_emotion_strength(s, 17, 1.0f), InputError);
    CHECK(s.expression == expression);
    CHECK(s.person == person);
}

TEST_CASE("scene JSON round-trips the whole state exactly, bad scenes are clear errors") {
    AppState s = fresh();
    morph_persons(s, 2, 5, 0.3f);
    set_emotion_strength(s, 1, 3.3f);
    s.camera.orbit(40, -12);
    s.camera.zoom(2);
    s.display.wireframe = true;
    s.display.heat_map = true;
    s.display.heat_max_mm = 4.5f;
    const std::string text = scene_json(s);
    AppState t = fresh();
    apply_scene(t, parse_scene(text, "scene.json"));
    CHECK(t.person == s.person);
    CHECK(t.person_weights == s.person_weights);
    CHECK(t.expression == s.expression);
    CHECK(t.camera.yaw == s.camera.yaw);
    CHECK(t.camera.pitch == s.camera.pitch);
    CHECK(t.camera.distance == s.camera.distance);
    CHECK(t.display.wireframe);
    CHECK(t.display.heat_max_mm == 4.5f);
    CHECK(scene_json(t) == text);

    CHECK_THROWS_WITH_AS(parse_scene("{not json", "bad.json"), doctest::Contains("bad.json: not valid JSON"), InputError);
    CHECK_THROWS_WITH_AS(parse_scene("{\"format\": \"other\"}", "x.json"), doctest::Contains("not an apathy scene"), InputError);
    std::string future = text;
    future.replace(future.find("\"version\": 1"), 12, "\"version\": 9");
    CHECK_THROWS_WITH_AS(parse_scene(future, "x.json"), doctest::Contains("scene version 9"), InputError);
    // A float where an integer belongs, beyond int's range: an error, not a cast (found by fuzzing).
    std::string huge = text;
    huge.replace(huge.find("\"version\": 1"), 12, "\"version\": 1e300");
    CHECK_THROWS_WITH_AS(parse_scene(huge, "x.json"), doctest::Contains("x.json: version is not an integer"), InputError);
    Scene wrong = parse_scene(text, "x.json");
    wrong.expression = Eigen::VectorXd::Zero(2);
    const AppState before = t;
    CHECK_THROWS_AS(apply_scene(t, wrong), InputError);
    CHECK(t.expression == before.expression);
}

TEST_CASE("camera: orbit, clamped pitch and zoom, presets") {
    Camera c;
    c.frame({0, 0, 0}, 100);
    const float front_distance = c.distance;
    c.orbit(100, 0);
    CHECK(c.yaw < 0);
    c.orbit(0, 10000);
    CHECK(c.pitch <= 1.5f);
    c.zoom(1000);
    CHECK(c.distance >= 30);
    c.side();
    CHECK(c.yaw == doctest::Approx(3.14159265f / 2));
    CHECK(c.distance == doctest::Approx(front_distance));
    c.front();
    CHECK(c.eye().z > 0);
    const glm::vec3 before = c.target;
    c.pan(10, 0, 720);
    CHECK(c.target.x < before.x);  // dragging right moves the face right: the target goes left
}

TEST_CASE("Fit photo panel: a photo with known landmarks is fitted, the sliders go on from it, bad files keep the state") {
    CohortSpec spec;
    spec.persons = 12;
    const Cohort cohort = make_cohort(spec);
    AppState s = make_state(std::make_shared<const Model>(train_model(cohort.data)), "cohort");
    const fs::path dir = fs::temp_directory_path() / ("apathy_photo_panel_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    write_png(Image{320, 240, std::vector<uint8_t>(320 * 240 * 4, 128)}, (dir / "photo.png").string());
    const PhotoCamera camera = PhotoCamera::from_angles(15, 0, 0, 1.2, {160, 130});
    const Eigen::VectorXd truth = cohort.data.shape(5, s.model->expression_index("surprise_4"));
    const auto& landmarks = s.model->landmarks.at("ibug68");
    const auto seen = visible_landmark_vertices(truth, landmarks, contour_candidates(*s.model, landmarks), camera);
    Eigen::Matrix2Xd points(2, 68);
    for (int i = 0; i < 68; ++i)
        points.col(i) = camera.project(truth.segment<3>(3 * static_cast<Eigen::Index>(seen[static_cast<size_t>(i)])));
    std::ofstream(dir / "photo.pts") << pts_text(points);

    open_photo(s, (dir / "nowhere.png").string(), (dir / "photo.pts").string());
    CHECK(s.error.find("nowhere.png") != std::string::npos);
    CHECK(s.photo.image.width == 0);
    s.error.clear();
    fit_photo(s);
    CHECK(s.error == "open a photo first");
    s.error.clear();

    open_photo(s, (dir / "photo.png").string(), (dir / "photo.pts").string());
    REQUIRE(s.error.empty());
    CHECK(s.photo.points.cols() == 68);
    const uint64_t generation = s.photo.generation, person_version = s.person_version;
    s.photo.fit_options = exact_point_options();  // the model's own vertices, the jaw's on the silhouette
    s.photo.fit_options.slide_contour = true;
    fit_photo(s);
    REQUIRE(s.error.empty());
    CHECK(s.photo.shown);
    CHECK(std::abs(s.photo.camera.yaw_pitch_roll()[0] - 15) < 4);
    CHECK(s.photo.reprojection_error_px < 2);
    CHECK(s.person_version > person_version);
    CHECK(current_reading(s).line == s.model->star().line_of("surprise"));
    // The sliders go on from the fitted expression.
    const Eigen::VectorXd fitted = s.expression;
    set_emotion_strength(s, s.model->star().line_of("happiness"), 2);
    CHECK((s.expression - fitted).norm() > 0);
    hide_photo(s);
    CHECK_FALSE(s.photo.shown);
    CHECK(s.photo.generation == generation);
    // Points that belong to another photo: an error naming the file; the photo open stays.
    Eigen::Matrix2Xd far = points;
    far.row(0).array() += 5000;
    std::ofstream(dir / "far.pts") << pts_text(far);
    open_photo(s, (dir / "photo.png").string(), (dir / "far.pts").string());
    CHECK(s.error.find("far.pts: point 1 at (") != std::string::npos);
    CHECK(s.photo.generation == generation);
    CHECK(s.photo.fitted);
    // The same face near the lens: auto fits a pinhole, and choosing the orthographic camera fits
    // the photo again with it.
    PhotoCamera close = camera;
    close.distance = 400;
    for (int i = 0; i < 68; ++i)
        points.col(i) = close.project(truth.segment<3>(3 * static_cast<Eigen::Index>(landmarks[static_cast<size_t>(i)])));
    std::ofstream(dir / "close.pts") << pts_text(points);
    s.error.clear();
    open_photo(s, (dir / "photo.png").string(), (dir / "close.pts").string());
    s.photo.fit_options.slide_contour = false;
    fit_photo(s);
    REQUIRE(s.error.empty());
    CHECK(s.photo.camera.perspective());
    const double pinhole_error = s.photo.reprojection_error_px;
    const uint64_t before_refit = s.person_version;
    set_photo_camera(s, CameraModel::orthographic);
    CHECK(s.person_version > before_refit);
    CHECK_FALSE(s.photo.camera.perspective());
    CHECK(s.photo.reprojection_error_px > pinhole_error);
    fs::remove_all(dir);
}

TEST_CASE("photo panel actions on a real photo: pick a face, fit, texture, edit with the sliders, export") {
    const std::string photo = "/usr/share/doc/libdlib19.1/examples/faces/2008_001322.jpg";
    if (!face_detection_available() || !fs::exists(photo)) {
        MESSAGE("skipped: needs dlib and Debian's libdlib19.1 example photos");
        return;
    }
    AppState s = make_state(std::make_shared<const Model>(train_on_data("builtin")), "builtin");
    open_photo(s, photo);
    REQUIRE(s.error.empty());
    REQUIRE(s.photo.faces.size() == 3);
    CHECK(s.photo.faces[0].confidence >= s.photo.faces[1].confidence);
    const Eigen::Matrix2Xd first = s.photo.points;
    choose_photo_face(s, 1);
    CHECK(s.photo.face == 1);
    CHECK((s.photo.points - first).norm() > 50);  // another face's points
    choose_photo_face(s, 0);
    fit_photo(s);
    REQUIRE(s.photo.fitted);
    CHECK(s.photo.texture.cols() == s.model->vertex_count());
    // The Person panel and an export's name say the face was fitted to the photo (its person may
    // be a training person's exactly: the fit's weights lie on the simplex).
    const int nearest = shown_training_person(s);
    const std::string fitted =
        nearest >= 0 ? s.model->persons[static_cast<size_t>(nearest)] + ", fitted to the photo" : "fitted to the photo";
    CHECK(person_text(s) == fitted);
    CHECK(person_name(s).find("fitted to 2008_001322.jpg") != std::string::npos);
    // The edit follows the sliders: at the fitted expression it is the photo, at surprise it is not.
    s.photo.edit = true;
    update_photo_edit(s);
    CHECK(s.photo.edited.rgba == s.photo.image.rgba);
    set_emotion_strength(s, s.model->star().line_of("surprise"), 4);
    update_photo_edit(s);
    CHECK(s.photo.edited.rgba != s.photo.image.rgba);
    const fs::path out = fs::temp_directory_path() / ("apathy_edited_" + std::to_string(::getpid()) + ".png");
    fs::remove(out);
    export_edited_photo(s, out.string(), Existing::keep);
    CHECK(s.error.empty());
    CHECK(read_image(out.string()).rgba == s.photo.edited.rgba);
    export_edited_photo(s, out.string(), Existing::keep);  // never replaced unasked: an error, the file kept
    CHECK(s.error.find("exists") != std::string::npos);
    fs::remove(out);
    // The texture stays on through expression changes, and goes off with another person.
    s.photo.textured = true;
    set_emotion_strength(s, s.model->star().line_of("happiness"), 2);
    CHECK(s.photo.textured);
    CHECK(person_text(s) == fitted);
    select_person(s, 12);
    CHECK(!s.photo.textured);
    CHECK(person_text(s) == "p012");
}

TEST_CASE("Export panel: glTF blendshapes of the current person, named after them, never replacing a file unasked") {
    AppState s = fresh();
    select_person(s, 4);
    set_emotion_strength(s, 0, 3);  // the expression shown does not change the export: its base is apathy
    const fs::path out = fs::temp_directory_path() / ("apathy_panel_" + std::to_string(::getpid()) + ".glb");
    fs::remove(out);
    export_gltf(s, out.string(), true, Existing::keep);
    CHECK(s.error.empty());
    CHECK(s.status.find("morph targets") != std::string::npos);
    BlendshapeOptions options;
    options.axes = true;
    options.name = s.model->persons[4];
    const std::string expected = glb_bytes(*s.model, make_blendshapes(*s.model, s.model->person_coefficients(4), options));
    CHECK(read_file(out.string()) == expected);

    morph_persons(s, 1, 2, 0.5f);  // a mix is exported as one, under a name that says so
    export_gltf(s, out.string(), false, Existing::keep);
    CHECK(s.error.find("exists") != std::string::npos);
    CHECK(read_file(out.string()) == expected);
    s.error.clear();
    export_gltf(s, out.string(), false, Existing::replace);
    CHECK(s.error.empty());
    const std::string mix = read_file(out.string());
    CHECK(mix.find("\"person mix\"") != std::string::npos);
    CHECK(mix.find("axis_1") == std::string::npos);
    fs::remove(out);
}

TEST_CASE("person pickers find persons by any part of their ID, in the model's order, ignoring case") {
    const AppState s = make_state(std::make_shared<const Model>(train_on_data("builtin")), "builtin");
    const Model& m = *s.model;  // p000 .. p099
    CHECK(persons_matching(m, "").size() == static_cast<size_t>(m.person_count()));
    const std::vector<int> fifty = persons_matching(m, "50");
    CHECK(fifty == std::vector<int>{m.person_index("p050")});
    REQUIRE(!fifty.empty());
    for (const int p : fifty) CHECK(m.persons[static_cast<size_t>(p)].find("50") != std::string::npos);
    CHECK(std::is_sorted(fifty.begin(), fifty.end()));
    const std::string first = m.persons.front();
    std::string upper = first;
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    CHECK(persons_matching(m, upper).front() == 0);
    CHECK(persons_matching(m, "no such person").empty());
}
