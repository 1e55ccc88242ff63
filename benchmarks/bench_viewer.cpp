// Speed targets of the viewer (issue "The viewer"), on the built-in real face (24,591 vertices,
// 48,836 triangles; 7,342 and 14,280 on the procedural face of the earlier runs) under Mesa's
// llvmpipe through OSMesa:
//   a slider change to updated positions and normals <= 1 ms;
//   a frame at 1280x720 <= 33 ms; a headless 1024x768 snapshot, PNG written, <= 150 ms.
#include "framebuffer.hpp"
#include "headless.hpp"
#include "imgui_headless.hpp"
#include "mesh_view.hpp"
#include "offscreen.hpp"
#include "ui.hpp"

#include "apathy/face_detection.hpp"
#include "apathy/morph.hpp"
#include "sources.hpp"

#include <GL/gl.h>
#include <benchmark/benchmark.h>
#include <imgui.h>
#include <filesystem>

using namespace apathy;
using namespace apathy::viewer;

namespace {

std::shared_ptr<const Model> cohort_model() {
    static const auto model = std::make_shared<const Model>(train_on_data("builtin"));
    return model;
}

void BM_slider_update(benchmark::State& state) {
    const Model& m = *cohort_model();
    Morpher morpher(m);
    morpher.set_person(m.person_coefficients(7));  // a person change is not part of a slider drag
    Eigen::VectorXd c = Eigen::VectorXd::Zero(m.expression_rank());
    double t = 0;
    for (auto _ : state) {
        c[0] = std::sin(t += 0.1);  // the slider moves
        morpher.set_expression(m.axes_to_expression(c));
        benchmark::DoNotOptimize(morpher.normals().data());
    }
}
BENCHMARK(BM_slider_update)->Unit(benchmark::kMicrosecond);

// A whole viewer frame at 1280x720: mesh update after a slider change, the mesh, the panels.
void BM_frame_1280x720(benchmark::State& state) {
    AppState s = make_state(cohort_model(), "builtin");
    OffscreenContext context(1280, 720);
    HeadlessImGui imgui(1280, 720);
    MeshView view;
    UiContext ui;
    double t = 0;
    for (auto _ : state) {
        set_axis(s, 0, std::sin(t += 0.1));
        imgui.begin_frame();
        draw_ui(s, ui);
        view.sync(s);
        view.draw(s, 330, 0, 1280 - 670, 720);
        imgui.end_frame();
        glFinish();
    }
}
BENCHMARK(BM_frame_1280x720)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_headless_snapshot_1024x768(benchmark::State& state) {
    AppState s = make_state(cohort_model(), "builtin");
    set_emotion_strength(s, 3, 3.0f);
    const std::string path = (std::filesystem::temp_directory_path() / "apathy_bench_snapshot.png").string();
    for (auto _ : state) {
        ++s.expression_version;
        write_png(render_state(s, 1024, 768), path, Existing::replace);  // the same scratch file each time
    }
    std::filesystem::remove(path);
}
BENCHMARK(BM_headless_snapshot_1024x768)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

// Issue "fit to a photo": face and 68-landmark detection (dlib) on a 640x480 photo, reported.
// The photo is a headless render of a cohort face; the 100 MB shape predictor is read before
// the measurement (once per process, as the viewer and the CLI do).
void BM_detect_face_640x480(benchmark::State& state) {
    if (!apathy::face_detection_available()) {
        state.SkipWithError("this build has no dlib");
        return;
    }
    AppState s = make_state(cohort_model(), "builtin");
    const Image photo = render_state(s, 640, 480);
    apathy::detect_face_landmarks(photo, "render");
    for (auto _ : state) {
        apathy::DetectedFace face = apathy::detect_face_landmarks(photo, "render");
        benchmark::DoNotOptimize(face.landmarks.data());
    }
}
BENCHMARK(BM_detect_face_640x480)->Unit(benchmark::kMillisecond)->MinTime(2.0);
