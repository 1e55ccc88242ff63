// The photo edit on real photographs (docs/PHOTO_EDITS.md): every face dlib finds in Debian's
// libdlib19.1 example photos, fitted with the built-in model and edited to each of the six
// emotions at level 4, scored as a user would look at it: holes and specks in the edit
// (speckle_fraction, the inside of an opened mouth not counted), and marks drawn over the photo
// (a ring round an eye, a hat's brim, a stroke across the cheek: planted_photo.hpp) that must stay
// where they were (the share of their pixels unchanged). Prints one row per face and a summary.
//
// Run: build/benchmarks/apathy_photo_edits [--save DIR] [--photos a.jpg,b.jpg] [--face N]
// (DIR: every edit as PNG, marked and not, each face's photo with its marks drawn, and that photo
// with the occluders found in it tinted green; --face: only face N of each photo)
#include "apathy/face_detection.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/photo_texture.hpp"
#include "apathy/planted_photo.hpp"
#include "sources.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace {
using namespace apathy;
namespace fs = std::filesystem;

const char* const kPhotoFolder = "/usr/share/doc/libdlib19.1/examples/faces/";
const std::vector<std::string> kEmotions = {"anger", "disgust", "fear", "happiness", "sadness", "surprise"};

struct FaceScore {
    std::string photo;
    int face = 0, width = 0;  // the face box's width, pixels
    double worst_specks = 0, mean_specks = 0, worst_marks = 1, step_ms = 0;
};

// The photo with the occluders' pixels tinted green (those over the scalp and neck paler).
Image tint_occluders(Image photo, const std::vector<char>& occluders) {
    for (size_t i = 0; i < occluders.size(); ++i) {
        if (!occluders[i]) continue;
        uint8_t* p = &photo.rgba[4 * i];
        const int green = occluders[i] == kInFrontOfFace ? 255 : 160;
        p[0] = static_cast<uint8_t>(p[0] / 2), p[1] = static_cast<uint8_t>((p[1] + green) / 2), p[2] = static_cast<uint8_t>(p[2] / 2);
    }
    return photo;
}

}  // namespace

int main(int argc, char** argv) {
    std::string save, only;
    int only_face = -1;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (std::strcmp(argv[i], "--save") == 0) save = argv[i + 1];
        if (std::strcmp(argv[i], "--photos") == 0) only = "," + std::string(argv[i + 1]) + ",";
        if (std::strcmp(argv[i], "--face") == 0) only_face = std::atoi(argv[i + 1]);
    }
    if (!face_detection_available()) {
        std::fprintf(stderr, "apathy_photo_edits: this build has no dlib\n");
        return 2;
    }
    if (!save.empty()) fs::create_directories(save);
    const Model model = load_source("builtin");
    std::vector<std::string> photos;
    for (const auto& entry : fs::directory_iterator(kPhotoFolder))
        if (entry.path().extension() == ".jpg" && entry.path().filename() != "dogs.jpg" &&
            (only.empty() || only.find("," + entry.path().filename().string() + ",") != std::string::npos))
            photos.push_back(entry.path().filename());
    std::sort(photos.begin(), photos.end());
    std::printf(
        "| photo | face | box px | specks: worst edit | mean | marks in place: worst edit | ms per edit |\n"
        "| --- | --- | --- | --- | --- | --- | --- |\n");
    std::vector<FaceScore> scores;
    for (const std::string& name : photos) {
        const Image photo = read_image(kPhotoFolder + name);
        const std::vector<FaceBox> boxes = detect_faces(photo, name);
        for (int f = 0; f < static_cast<int>(boxes.size()); ++f) {
            if (only_face >= 0 && f != only_face) continue;
            const DetectedFace face = face_landmarks(photo, boxes, f, name);
            const LandmarkFit fit = fit_landmarks(model, face.landmarks);
            const Eigen::VectorXd fitted = model.synthesize(fit.shape.u2, fit.shape.u3);
            Image marked = photo;
            const std::vector<char> marks = draw_marks(marked, model, fitted, fit.camera);
            const PhotoEditor editor(model, fitted, fit.camera, photo), marked_editor(model, fitted, fit.camera, marked);
            if (!save.empty()) {
                const std::string stem = save + "/" + fs::path(name).stem().string() + "_" + std::to_string(f);
                write_png(marked, stem + "_marks.png", Existing::replace);
                write_png(tint_occluders(marked, find_occluders(model, fitted, fit.camera, marked)), stem + "_occluders.png",
                          Existing::replace);
            }
            FaceScore score{name, f, face.box.width};
            double seconds = 0;
            for (const std::string& emotion : kEmotions) {
                const Eigen::VectorXd edited = model.synthesize(fit.shape.u2, model.emotion_coefficients(emotion, 4));
                const auto start = std::chrono::steady_clock::now();
                const Image out = editor.edit(edited);
                seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
                const double specks = speckle_fraction(photo, out, mouth_pixels(model, edited, fit.camera, photo.width, photo.height));
                const Image marked_out = marked_editor.edit(edited);
                score.worst_specks = std::max(score.worst_specks, specks);
                score.mean_specks += specks / static_cast<double>(kEmotions.size());
                score.worst_marks = std::min(score.worst_marks, mark_iou(marked, marked_out, marks));
                if (!save.empty()) {
                    const std::string stem = save + "/" + fs::path(name).stem().string() + "_" + std::to_string(f) + "_" + emotion;
                    write_png(out, stem + ".png", Existing::replace);
                    write_png(marked_out, stem + "_marked.png", Existing::replace);
                }
            }
            score.step_ms = 1000 * seconds / static_cast<double>(kEmotions.size());
            std::printf("| %s | %d | %d | %.3f%% | %.3f%% | %.3f | %.0f |\n", name.c_str(), f, score.width, 100 * score.worst_specks,
                        100 * score.mean_specks, score.worst_marks, score.step_ms);
            std::fflush(stdout);
            scores.push_back(score);
        }
    }
    const size_t edits = scores.size() * kEmotions.size();
    size_t clean = 0, kept = 0;
    double worst_specks = 0, worst_marks = 1;
    for (const FaceScore& s : scores) {
        clean += s.worst_specks <= 0.001, kept += s.worst_marks >= 0.95;
        worst_specks = std::max(worst_specks, s.worst_specks), worst_marks = std::min(worst_marks, s.worst_marks);
    }
    std::printf(
        "\n%zu faces in %zu photos, %zu edits: specks <= 0.1%% on every edit of %zu faces (worst %.3f%%); marks >= 0.95 in "
        "place on every edit of %zu faces (worst %.3f)\n",
        scores.size(), photos.size(), edits, clean, 100 * worst_specks, kept, worst_marks);
    return 0;
}
