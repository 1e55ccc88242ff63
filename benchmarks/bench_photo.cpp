// Speed targets of the photo texture and the photo edit (issue "Real photos"), on a 512 x 512
// crop of a real photograph (Debian's libdlib19.1 examples) fitted with the built-in real face:
//   the texture (per-vertex colours and the 2560 x 512 UV atlas) <= 50 ms;
//   the photo edited to a new expression, PNG written, <= 200 ms.
#include "apathy/face_detection.hpp"
#include "apathy/image.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/photo_texture.hpp"
#include "sources.hpp"

#include <benchmark/benchmark.h>
#include <filesystem>

using namespace apathy;

namespace {

struct FittedPhoto {
    Model model;
    Image photo;
    LandmarkFit fit;
    Eigen::VectorXd shape;
    bool ok = false;
};

const FittedPhoto& fitted_photo() {
    static const FittedPhoto f = [] {
        FittedPhoto out;
        const std::string path = "/usr/share/doc/libdlib19.1/examples/faces/Tom_Cruise_avp_2014_4.jpg";
        if (!std::filesystem::exists(path) || !face_detection_available()) return out;
        const Image full = read_image(path);
        out.photo = Image{512, 512, std::vector<uint8_t>(512 * 512 * 4)};
        for (int y = 0; y < 512; ++y)  // the 512 x 512 square around the face
            std::copy_n(&full.rgba[(static_cast<size_t>(y + 250) * full.width + 26) * 4], 512 * 4,
                        &out.photo.rgba[static_cast<size_t>(y) * 512 * 4]);
        out.model = train_on_data("builtin");
        out.fit = fit_landmarks(out.model, detect_face_landmarks(out.photo, "crop").landmarks);
        out.shape = out.model.synthesize(out.fit.shape.u2, out.fit.shape.u3);
        out.ok = true;
        return out;
    }();
    return f;
}

void BM_texture_512(benchmark::State& state) {
    const FittedPhoto& f = fitted_photo();
    if (!f.ok) return state.SkipWithError("needs dlib and the libdlib19.1 example photos");
    for (auto _ : state) benchmark::DoNotOptimize(extract_texture(f.model, f.shape, f.fit.camera, f.photo).atlas.rgba.data());
}
BENCHMARK(BM_texture_512)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_photo_edit_512_png(benchmark::State& state) {
    const FittedPhoto& f = fitted_photo();
    if (!f.ok) return state.SkipWithError("needs dlib and the libdlib19.1 example photos");
    const Eigen::VectorXd surprised = f.model.synthesize(f.fit.shape.u2, f.model.emotion_coefficients("surprise", 4));
    const std::string out = std::filesystem::temp_directory_path() / "apathy_bench_edit.png";
    for (auto _ : state) write_png(edit_photo(f.model, f.shape, surprised, f.fit.camera, f.photo), out, Existing::replace);
    std::filesystem::remove(out);
}
BENCHMARK(BM_photo_edit_512_png)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The occluders alone (part of both the texture and every edit's set-up).
void BM_occluders_512(benchmark::State& state) {
    const FittedPhoto& f = fitted_photo();
    if (!f.ok) return state.SkipWithError("needs dlib and the libdlib19.1 example photos");
    for (auto _ : state) benchmark::DoNotOptimize(find_occluders(f.model, f.shape, f.fit.camera, f.photo).data());
}
BENCHMARK(BM_occluders_512)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// One step of a live edit (the viewer's slider on a fitted photo): the PhotoEditor made once, an
// edit per new expression. At 1024 x 1024 (issue "Photo edits that look like photographs":
// <= 50 ms): the 512 crop at twice the size, its camera scaled with it.
void BM_photo_edit_step(benchmark::State& state) {
    const FittedPhoto& f = fitted_photo();
    if (!f.ok) return state.SkipWithError("needs dlib and the libdlib19.1 example photos");
    const int factor = static_cast<int>(state.range(0)) / 512;
    Image photo{512 * factor, 512 * factor, std::vector<uint8_t>(static_cast<size_t>(512 * factor) * 512 * factor * 4)};
    for (int y = 0; y < photo.height; ++y)
        for (int x = 0; x < photo.width; ++x)
            std::copy_n(&f.photo.rgba[(static_cast<size_t>(y / factor) * 512 + static_cast<size_t>(x / factor)) * 4], 4,
                        &photo.rgba[(static_cast<size_t>(y) * photo.width + static_cast<size_t>(x)) * 4]);
    PhotoCamera camera = f.fit.camera;
    camera.scale *= factor;
    camera.translation = factor * (camera.translation + Eigen::Vector2d(0.5, 0.5)) - Eigen::Vector2d(0.5, 0.5);
    const PhotoEditor editor(f.model, f.shape, camera, photo);
    const Eigen::VectorXd surprised = f.model.synthesize(f.fit.shape.u2, f.model.emotion_coefficients("surprise", 4));
    // A slider's first step fills the editor's buffers and the edited image; the steps after it
    // (what a drag is) reuse them, as the viewer does.
    Image edited;
    editor.edit(surprised, edited);
    for (auto _ : state) {
        editor.edit(surprised, edited);
        benchmark::DoNotOptimize(edited.rgba.data());
    }
}
BENCHMARK(BM_photo_edit_step)->Arg(512)->Arg(1024)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace
