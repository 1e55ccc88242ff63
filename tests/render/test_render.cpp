// Snapshot tests in the f3d way: fixed size and camera, a baseline PNG per case, a stated
// threshold, and on failure the actual image and a diff image written for a person to look
// at. A missing baseline is written to the build folder and the test fails, so a new case starts
// with a look (and the source tree changes only when a person copies the image in). The panels
// themselves have a baseline too, drawn headless as the window draws them.
#include "app_state.hpp"
#include "framebuffer.hpp"
#include "headless.hpp"
#include "imgui_headless.hpp"
#include "mesh_view.hpp"
#include "offscreen.hpp"
#include "ui.hpp"

#include "apathy/planted.hpp"
#include "sources.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>

using namespace apathy;
using namespace apathy::viewer;
namespace fs = std::filesystem;

namespace {

constexpr int kWidth = 320, kHeight = 240;

std::shared_ptr<const Model> cohort_model() {
    static const auto model = std::make_shared<const Model>(train_on_data("builtin"));  // the real face
    return model;
}

struct Difference {
    double mean = 0;     ///< mean absolute channel difference, 0..255
    double changed = 0;  ///< fraction of pixels with a channel off by more than 16
};

Difference compare(const Image& a, const Image& b, Image& diff) {
    Difference d;
    diff = a;
    size_t changed = 0;
    for (size_t p = 0; p < a.rgba.size(); p += 4) {
        int worst = 0;
        for (int c = 0; c < 3; ++c) {
            const int delta = std::abs(int(a.rgba[p + c]) - int(b.rgba[p + c]));
            d.mean += delta;
            worst = std::max(worst, delta);
        }
        changed += worst > 16;
        const auto v = static_cast<uint8_t>(std::min(255, worst * 4));
        diff.rgba[p] = v, diff.rgba[p + 1] = 0, diff.rgba[p + 2] = 0, diff.rgba[p + 3] = 255;
    }
    d.mean /= static_cast<double>(a.rgba.size() / 4 * 3);
    d.changed = static_cast<double>(changed) / static_cast<double>(a.rgba.size() / 4);
    return d;
}

// Threshold: mean channel difference <= 0.5 and at most 0.3% of pixels visibly different;
// llvmpipe is deterministic, so a baseline from this driver matches exactly in practice.
void check_image(const std::string& name, const Image& actual) {
    const fs::path baseline = fs::path(APATHY_BASELINE_DIR) / (name + ".png");
    const fs::path output = fs::path(APATHY_RENDER_OUTPUT_DIR);
    fs::create_directories(output);
    if (!fs::exists(baseline)) {
        const fs::path written = output / (name + ".png");
        write_png(actual, written.string(), Existing::replace);
        FAIL_CHECK("no baseline for '" << name << "': wrote " << written.string() << "; look at it, then copy it to " << baseline.string()
                                       << " and commit it");
        return;
    }
    const Image expected = read_image(baseline.string());
    REQUIRE(expected.width == actual.width);
    REQUIRE(expected.height == actual.height);
    Image diff;
    const Difference d = compare(actual, expected, diff);
    CAPTURE(name);
    CAPTURE(d.mean);
    CAPTURE(d.changed);
    const bool ok = d.mean <= 0.5 && d.changed <= 0.003;
    if (!ok) {
        write_png(actual, (output / (name + ".actual.png")).string(), Existing::replace);
        write_png(diff, (output / (name + ".diff.png")).string(), Existing::replace);
        MESSAGE("wrote " << (output / (name + ".actual.png")).string() << " and .diff.png");
    }
    CHECK(ok);
}

void check_snapshot(const std::string& name, AppState state) { check_image(name, render_state(state, kWidth, kHeight)); }

// A frame of the window drawn headless: the face, the panels over it, with the window's own
// panel code (the window centres the face between the panels; here it fills the frame). The
// panels size themselves over their first frames, so the fourth is the one read back.
Image render_window(AppState& state, int width, int height) {
    OffscreenContext context(width, height);
    HeadlessImGui imgui(width, height);
    MeshView view;
    UiContext ui;
    for (int frame = 0; frame < 4; ++frame) {
        update_photo_edit(state);
        view.sync(state);
        view.draw(state, 0, 0, width, height, true);
        imgui.begin_frame();
        draw_ui(state, ui);
        imgui.end_frame();
    }
    return context.read();
}

AppState base_state() { return make_state(cohort_model(), "builtin"); }

}  // namespace

TEST_CASE("snapshot: apathy and neutral") {
    check_snapshot("apathy", base_state());
    AppState s = base_state();
    set_neutral(s);
    check_snapshot("neutral", s);
}

TEST_CASE("snapshot: each emotion at level 4") {
    const auto& lines = cohort_model()->star().lines;
    for (int k = 0; k < static_cast<int>(lines.size()); ++k) {
        AppState s = base_state();
        set_emotion_strength(s, k, 4);
        check_snapshot(lines[static_cast<size_t>(k)].emotion + "_4", s);
    }
}

TEST_CASE("snapshot: extrapolated and conjugate expressions") {
    AppState s = base_state();
    set_emotion_strength(s, cohort_model()->star().line_of("happiness"), 6);
    check_snapshot("happiness_extrapolated_6", s);
    set_emotion_strength(s, cohort_model()->star().line_of("surprise"), -2);
    check_snapshot("surprise_conjugate_-2", s);
}

TEST_CASE("snapshot: a person-morph midpoint, wireframe and heat-map modes, another view") {
    AppState s = base_state();
    morph_persons(s, 3, 41, 0.5f);
    set_emotion_strength(s, cohort_model()->star().line_of("happiness"), 3);
    check_snapshot("morph_p003_p041_half", s);
    AppState w = base_state();
    w.display.wireframe = true;
    w.display.landmarks = true;
    check_snapshot("wireframe_landmarks", w);
    AppState h = base_state();
    set_emotion_strength(h, cohort_model()->star().line_of("surprise"), 4);
    h.display.heat_map = true;
    check_snapshot("heat_map_surprise_4", h);
    AppState side = base_state();
    side.camera.three_quarter();
    set_emotion_strength(side, cohort_model()->star().line_of("fear"), 3);
    check_snapshot("three_quarter_fear_3", side);
}

// The share of a region's pixels (fractions of the image, from the top left) with a colour near
// a material's lit albedo: bright and nearly grey for teeth, dark red for the mouth.
double share_of(const Image& image, double x0, double x1, double y0, double y1, bool (*is)(int r, int g, int b)) {
    int hits = 0, total = 0;
    for (int y = static_cast<int>(y0 * image.height); y < static_cast<int>(y1 * image.height); ++y)
        for (int x = static_cast<int>(x0 * image.width); x < static_cast<int>(x1 * image.width); ++x) {
            const size_t i = 4 * (static_cast<size_t>(y) * static_cast<size_t>(image.width) + static_cast<size_t>(x));
            hits += is(image.rgba[i], image.rgba[i + 1], image.rgba[i + 2]);
            ++total;
        }
    return static_cast<double>(hits) / std::max(total, 1);
}

TEST_CASE("snapshot: an open mouth shows teeth in a dark mouth, and closed lips hide them") {
    AppState open = base_state();
    set_emotion_strength(open, cohort_model()->star().line_of("surprise"), 5);
    open.camera.zoom(4);
    check_snapshot("open_mouth_teeth", open);
    AppState closed = base_state();
    closed.camera.zoom(4);
    auto teeth = [](int r, int g, int b) { return r > 170 && g > 165 && b > 140 && r - b < 45; };
    auto mouth = [](int r, int g, int /*b*/) { return r < 110 && r > g + 25 && g < 70; };
    const Image o = render_state(open, kWidth, kHeight), c = render_state(closed, kWidth, kHeight);
    // The mouth's box in this view: found by eye on the baseline, below the nose, between the corners.
    const double open_teeth = share_of(o, 0.40, 0.60, 0.55, 0.85, teeth), closed_teeth = share_of(c, 0.40, 0.60, 0.55, 0.85, teeth);
    const double open_dark = share_of(o, 0.40, 0.60, 0.55, 0.85, mouth);
    MESSAGE("teeth share open " << open_teeth << ", closed " << closed_teeth << "; dark mouth share open " << open_dark);
    CHECK(open_teeth > 0.008);
    CHECK(closed_teeth < 0.004);
    CHECK(open_teeth > 3 * closed_teeth);
    CHECK(open_dark > 0.01);
}

TEST_CASE("headless renders are byte-identical for the same state") {
    AppState a = base_state(), b = base_state();
    set_emotion_strength(a, 2, 2.5f);
    set_emotion_strength(b, 2, 2.5f);
    CHECK(png_bytes(render_state(a, 160, 120)) == png_bytes(render_state(b, 160, 120)));
}

TEST_CASE("a points-only dataset (BU-3DFE feature points) renders as points in the skin tone") {
    apathy::PlantedSpec spec;
    spec.persons = 4;
    spec.grid = 9;
    apathy::Dataset points = apathy::make_planted_dataset(spec).data;
    points.faces.resize(3, 0);
    AppState s = make_state(std::make_shared<const apathy::Model>(apathy::train_model(points)), "points");
    const Image image = render_state(s, 320, 240);
    int skin = 0, lit = 0;
    for (size_t i = 0; i < image.rgba.size(); i += 4) {
        const int r = image.rgba[i], g = image.rgba[i + 1], b = image.rgba[i + 2];
        skin += std::abs(r - 219) <= 2 && std::abs(g - 178) <= 2 && std::abs(b - 153) <= 2;
        lit += r > 90;
    }
    MESSAGE(skin << " skin-tone pixels of " << lit << " bright ones");
    CHECK(skin > 81 * 4);         // 81 points of several pixels each
    CHECK(skin >= lit * 9 / 10);  // and nothing else bright: flat points, no shaded surface
}

TEST_CASE("snapshot: the panels over the face at 1280 x 720, headless") {
    AppState s = make_state(cohort_model(), "builtin");
    set_emotion_strength(s, s.model->star().line_of("happiness"), 3);
    check_image("window_panels_1280x720", render_window(s, 1280, 720));
}
