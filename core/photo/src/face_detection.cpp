#include "apathy/face_detection.hpp"

#include "apathy/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#ifdef APATHY_HAVE_DLIB
#include <dlib/image_processing.h>
#include <dlib/image_processing/frontal_face_detector.h>
#include <dlib/image_transforms.h>
#include <mutex>
#endif

namespace apathy {

bool face_detection_available() {
#ifdef APATHY_HAVE_DLIB
    return true;
#else
    return false;
#endif
}

std::string shape_predictor_path() {
    if (const char* path = std::getenv("APATHY_DLIB_PREDICTOR")) return path;
#ifdef APATHY_DEFAULT_PREDICTOR
    return APATHY_DEFAULT_PREDICTOR;  // the build's -DAPATHY_DLIB_PREDICTOR
#else
    return "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";
#endif
}

#ifdef APATHY_HAVE_DLIB
namespace {

// The predictor is 100 MB and takes most of a second to read: once per process.
const dlib::shape_predictor& shape_predictor() {
    static std::once_flag once;
    static dlib::shape_predictor predictor;
    static std::string failure;
    std::call_once(once, [] {
        const std::string path = shape_predictor_path();
        if (!std::filesystem::exists(path)) {
            failure = path + ": shape predictor not found (Debian package libdlib-data)";
            return;
        }
        try {
            dlib::deserialize(path) >> predictor;
        } catch (const std::exception& e) {
            failure = path + ": cannot read the shape predictor: " + e.what();
        }
    });
    if (!failure.empty()) throw InputError(failure);
    return predictor;
}

dlib::array2d<unsigned char> grey_of(const Image& image) {
    dlib::array2d<unsigned char> grey(image.height, image.width);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const uint8_t* p = &image.rgba[(static_cast<size_t>(y) * image.width + x) * 4];
            grey[y][x] = static_cast<unsigned char>((299 * p[0] + 587 * p[1] + 114 * p[2]) / 1000);
        }
    return grey;
}

constexpr int kSmallFace = 80;  // pixels across

}  // namespace

std::vector<FaceBox> detect_faces(const Image& image, const std::string& source) {
    if (image.width <= 0 || image.height <= 0) throw InputError(source, "empty image");
    dlib::array2d<unsigned char> grey = grey_of(image);
    static thread_local dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
    // The HOG detector's window is 80 pixels: in photos up to 1200 x 900 the search runs at twice
    // the size, so faces down to 40 pixels are found (as dlib's own examples do), and larger ones
    // on the image pyramid it builds.
    double scale = 1;
    if (image.width * image.height <= 1200 * 900) {
        dlib::pyramid_up(grey);
        scale = 0.5;
    }
    std::vector<dlib::rect_detection> found;
    detector(grey, found);
    std::vector<FaceBox> faces;
    for (const auto& d : found)
        faces.push_back({static_cast<int>(std::lround(d.rect.left() * scale)), static_cast<int>(std::lround(d.rect.top() * scale)),
                         static_cast<int>(std::lround(d.rect.width() * scale)), static_cast<int>(std::lround(d.rect.height() * scale)),
                         d.detection_confidence});
    std::stable_sort(faces.begin(), faces.end(), [](const FaceBox& a, const FaceBox& b) { return a.confidence > b.confidence; });
    return faces;
}

DetectedFace face_landmarks(const Image& image, const std::vector<FaceBox>& faces, int index, const std::string& source) {
    if (faces.empty()) throw InputError(source, "no face found");
    if (index < 0 || index >= static_cast<int>(faces.size()))
        throw InputError(source, "--face " + std::to_string(index) + ": the photo has " + std::to_string(faces.size()) +
                                     " face(s), numbered 0 (most confident) to " + std::to_string(faces.size() - 1));
    const dlib::shape_predictor& predictor = shape_predictor();
    const FaceBox& box = faces[static_cast<size_t>(index)];
    dlib::array2d<unsigned char> grey = grey_of(image);
    // Small faces get their points at twice the size, as they were found.
    const double scale = std::min(box.width, box.height) < kSmallFace ? 2 : 1;
    if (scale == 2) dlib::pyramid_up(grey);
    const dlib::rectangle rect(static_cast<long>(box.left * scale), static_cast<long>(box.top * scale),
                               static_cast<long>((box.left + box.width) * scale) - 1,
                               static_cast<long>((box.top + box.height) * scale) - 1);
    const dlib::full_object_detection shape = predictor(grey, rect);
    if (shape.num_parts() != 68) throw InputError(source, "the shape predictor does not give 68 points");
    DetectedFace out;
    out.box = box;
    out.index = index;
    out.faces_found = static_cast<int>(faces.size());
    out.landmarks.resize(2, 68);
    for (unsigned i = 0; i < 68; ++i) out.landmarks.col(i) = Eigen::Vector2d(shape.part(i).x(), shape.part(i).y()) / scale;
    return out;
}

DetectedFace detect_face_landmarks(const Image& image, const std::string& source, int index) {
    return face_landmarks(image, detect_faces(image, source), index, source);
}

#else

namespace {
[[noreturn]] void no_detection(const std::string& source) {
    throw InputError(source,
                     "this build has no face detection (rebuild with libdlib-dev and libdlib-data installed); "
                     "give the 68 points as a .pts file with --landmarks");
}
}  // namespace

std::vector<FaceBox> detect_faces(const Image&, const std::string& source) { no_detection(source); }
DetectedFace face_landmarks(const Image&, const std::vector<FaceBox>&, int, const std::string& source) { no_detection(source); }
DetectedFace detect_face_landmarks(const Image&, const std::string& source, int) { no_detection(source); }

#endif

}  // namespace apathy
