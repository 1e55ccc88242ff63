// The photo fit as a user runs it: apathy-render makes a photo of a cohort face with a known
// view, apathy fit-landmarks finds the face (dlib) and fits it, apathy-render draws the fit over
// the photo and morphs from it, and the viewer opens it in its Fit photo panel.
#include "framebuffer.hpp"
#include "run_command.hpp"

#include "apathy/face_detection.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>

using namespace apathy::viewer;
namespace fs = std::filesystem;
using apathy::test::run;
using apathy::test::Run;

namespace {
fs::path workdir() {
    const fs::path d = fs::temp_directory_path() / ("apathy_photo_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
}
nlohmann::json read_json(const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}
const std::string kRender = APATHY_RENDER, kCli = APATHY_CLI, kViewer = APATHY_VIEWER;
nlohmann::json read_json(const std::string& p) { return read_json(fs::path(p)); }
}  // namespace

TEST_CASE("photo fit: a rendered cohort face is found, fitted with the view's yaw, drawn over the photo and morphed") {
    if (!apathy::face_detection_available()) {
        MESSAGE("skipped: this build has no dlib (libdlib-dev, libdlib-data)");
        return;
    }
    const fs::path d = workdir();
    // The renderer's orbit camera: front (yaw 0), and three-quarter (the eye 40 degrees round
    // to the face's left, 8 up), so the face turns by -40 in the fit's convention.
    REQUIRE(run(kRender + " --person p004 --expression happiness_3 --size 640x480 --out " + (d / "front.png").string()).code == 0);
    REQUIRE(
        run(kRender + " --person p004 --expression happiness_3 --view three-quarter --size 640x480 --out " + (d / "turned.png").string())
            .code == 0);
    for (const auto& view : {std::pair<std::string, double>{"front", 0.0}, {"turned", -40.0}}) {
        const std::string& name = view.first;  // (a structured binding cannot be captured in C++17)
        const double yaw = view.second;
        CAPTURE(name);
        const fs::path result = d / (name + ".json");
        const Run fit = run(kCli + " fit-landmarks --data builtin --image " + (d / (name + ".png")).string() + " --out " + result.string() +
                            " --overlay " + (d / (name + "_overlay.png")).string() + " --mesh " + (d / (name + ".obj")).string());
        CAPTURE(fit.err);
        REQUIRE(fit.code == 0);
        const auto r = read_json(result);
        const double fitted_yaw = r["camera"]["yaw_pitch_roll_degrees"][0].get<double>();
        MESSAGE(name << ": fitted yaw " << fitted_yaw << " (view " << yaw << "), reprojection " << r["reprojection_error_px"].get<double>()
                     << " px, " << r["emotion"].get<std::string>() << " at " << r["strength"].get<double>());
        CHECK(std::abs(fitted_yaw - yaw) < 12);
        CHECK(r["reprojection_error_px"].get<double>() < 12);  // dlib's idea of the points, on a synthetic face
        CHECK(r["landmarks_from"].get<std::string>().find("dlib") == 0);
        const Image overlay = read_image((d / (name + "_overlay.png")).string());
        CHECK(overlay.width == 640);
        CHECK(overlay.height == 480);
        CHECK(fs::file_size(d / (name + ".obj")) > 100000);
    }
    // Over the photo through the fitted camera, and morph frames (Fig. 7).
    REQUIRE(run(kRender + " --fit " + (d / "front.json").string() + " --photo " + (d / "front.png").string() + " --out " +
                (d / "over.png").string())
                .code == 0);
    const Image over = read_image((d / "over.png").string());
    CHECK(over.width == 640);
    REQUIRE(run(kRender + " --fit " + (d / "front.json").string() + " --morph-to happiness_4,sadness_4 --frames 3 --size 160x120 --out " +
                (d / "frames").string())
                .code == 0);
    for (const char* f : {"happiness_4_000.png", "happiness_4_002.png", "sadness_4_002.png"}) CHECK(fs::exists(d / "frames" / f));
    // The viewer's panel, at start.
    const Run viewer = run("xvfb-run -a -s '-screen 0 1280x720x24' " + kViewer + " --photo " + (d / "front.png").string() +
                           " --fit-photo --screenshot " + (d / "viewer.png").string());
    CAPTURE(viewer.err);
    CHECK(viewer.code == 0);
    fs::remove_all(d);
}

TEST_CASE("photo fit: an image with no face, and one that does not load, are one-line errors naming the file") {
    const fs::path d = workdir();
    apathy::Image blank{64, 48, std::vector<uint8_t>(64 * 48 * 4, 200)};
    write_png(blank, (d / "blank.png").string());
    std::ofstream(d / "broken.png") << "not a png";
    const Run no_face =
        run(kCli + " fit-landmarks --data builtin --image " + (d / "blank.png").string() + " --out " + (d / "r.json").string());
    CHECK(no_face.code == 2);
    if (apathy::face_detection_available())
        CHECK(no_face.err.find((d / "blank.png").string() + ": no face found") != std::string::npos);
    else
        CHECK(no_face.err.find("no face detection") != std::string::npos);
    const Run broken =
        run(kCli + " fit-landmarks --data builtin --image " + (d / "broken.png").string() + " --out " + (d / "r.json").string());
    CHECK(broken.code == 2);
    CHECK(broken.err.find((d / "broken.png").string() + ": not an image stb can read") != std::string::npos);
    CHECK(!fs::exists(d / "r.json"));
    const Run viewer = run(kRender + " --photo " + (d / "blank.png").string() + " --out " + (d / "x.png").string());
    CHECK(viewer.code == 2);
    CHECK(viewer.err.find("--fit") != std::string::npos);
    fs::remove_all(d);
}

TEST_CASE("real photo from the command line: faces listed by confidence, every face fitted, textured, and the photo edited") {
    const fs::path photo = "/usr/share/doc/libdlib19.1/examples/faces/2008_001322.jpg";
    if (!apathy::face_detection_available() || !fs::exists(photo)) {
        MESSAGE("skipped: needs dlib and Debian's libdlib19.1 example photos");
        return;
    }
    const fs::path d = workdir() / "real";
    fs::create_directories(d);
    // --list-faces --json: boxes and confidences, most confident first.
    const std::string listing = (d / "faces.json").string();
    REQUIRE(std::system((kCli + " fit-landmarks --image " + photo.string() + " --list-faces --json > " + listing).c_str()) == 0);
    const auto faces = read_json(listing)["faces"];
    REQUIRE(faces.size() == 3);
    CHECK(faces[0]["confidence"].get<double>() >= faces[1]["confidence"].get<double>());
    CHECK(faces[1]["confidence"].get<double>() >= faces[2]["confidence"].get<double>());
    // --face all: a list in RESULT.json, each with its box and confidence; a face number too far is one line.
    const Run all = run(kCli + " fit-landmarks --data builtin --image " + photo.string() + " --face all --out " +
                        (d / "all.json").string() + " --overlay " + (d / "all.png").string());
    CAPTURE(all.err);
    REQUIRE(all.code == 0);
    const auto results = read_json(d / "all.json");
    REQUIRE(results.is_array());
    REQUIRE(results.size() == 3);
    for (size_t i = 0; i < 3; ++i) {
        CHECK(results[i]["face"]["index"] == i);
        CHECK(results[i]["face"]["confidence"] == faces[i]["confidence"]);
        CHECK(results[i]["reprojection_error_px"].get<double>() < 5);
    }
    const Run far = run(kCli + " fit-landmarks --data builtin --image " + photo.string() + " --face 7 --out " + (d / "x.json").string());
    CHECK(far.code == 2);
    CHECK(far.err.find("the photo has 3 face(s)") != std::string::npos);
    // The most confident face, textured (OBJ + MTL + PNG in the model's UV layout).
    const Run one = run(kCli + " fit-landmarks --data builtin --image " + photo.string() + " --out " + (d / "one.json").string() +
                        " --textured-mesh " + (d / "face.obj").string());
    REQUIRE(one.code == 0);
    for (const char* f : {"face.obj", "face.mtl", "face.png"}) CHECK(fs::exists(d / f));
    std::ifstream obj(d / "face.obj");
    std::string line;
    int vt = 0, v = 0;
    while (std::getline(obj, line)) vt += line.rfind("vt ", 0) == 0, v += line.rfind("v ", 0) == 0;
    CHECK(v == 24591);
    CHECK(vt > 24591);
    CHECK(read_image((d / "face.png").string()).width == 5 * 512);
    // apathy-render: the textured face from the side, and the photo edited (round trip, then surprise).
    const std::string fit = " --fit " + (d / "one.json").string() + " --photo " + photo.string();
    REQUIRE(run(kRender + fit + " --textured --view three-quarter --size 320x320 --out " + (d / "textured.png").string()).code == 0);
    REQUIRE(run(kRender + fit + " --edit --out " + (d / "same.png").string()).code == 0);
    CHECK(read_image((d / "same.png").string()).rgba == read_image(photo.string()).rgba);
    REQUIRE(run(kRender + fit + " --edit --emotion surprise --strength 4 --out " + (d / "surprised.png").string()).code == 0);
    CHECK(read_image((d / "surprised.png").string()).rgba != read_image(photo.string()).rgba);
    REQUIRE(run(kRender + fit + " --edit --morph-to happiness_4 --frames 3 --out " + (d / "frames").string()).code == 0);
    CHECK(read_image((d / "frames" / "happiness_4_000.png").string()).rgba == read_image(photo.string()).rgba);  // the fit itself
    CHECK(fs::exists(d / "frames" / "happiness_4_002.png"));
    const Run no_photo = run(kRender + " --fit " + (d / "one.json").string() + " --edit --out " + (d / "y.png").string());
    CHECK(no_photo.code == 2);
    CHECK(no_photo.err.find("--edit need") != std::string::npos);
    fs::remove_all(d);
}
