#include "apathy/face_detection.hpp"

#include "apathy/error.hpp"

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
    return "/usr/share/dlib/shape_predictor_68_face_landmarks.dat";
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

}  // namespace

DetectedFace detect_face_landmarks(const Image& image, const std::string& source) {
    if (image.width <= 0 || image.height <= 0) throw InputError(source, "empty image");
    dlib::array2d<unsigned char> grey(image.height, image.width);
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const uint8_t* p = &image.rgba[(static_cast<size_t>(y) * image.width + x) * 4];
            grey[y][x] = static_cast<unsigned char>((299 * p[0] + 587 * p[1] + 114 * p[2]) / 1000);
        }
    const dlib::shape_predictor& predictor = shape_predictor();
    static thread_local dlib::frontal_face_detector detector = dlib::get_frontal_face_detector();
    std::vector<dlib::rectangle> faces = detector(grey);
    double scale = 1;
    if (faces.empty() && image.width * image.height < 1200 * 900) {  // small faces: look again at twice the size
        dlib::pyramid_up(grey);
        faces = detector(grey);
        scale = 0.5;
    }
    if (faces.empty()) throw InputError(source, "no face found");
    const dlib::rectangle* largest = &faces.front();
    for (const auto& f : faces)
        if (f.area() > largest->area()) largest = &f;
    const dlib::full_object_detection shape = predictor(grey, *largest);
    if (shape.num_parts() != 68) throw InputError(source, "the shape predictor does not give 68 points");
    DetectedFace out;
    out.faces_found = static_cast<int>(faces.size());
    out.landmarks.resize(2, 68);
    for (unsigned i = 0; i < 68; ++i) out.landmarks.col(i) = Eigen::Vector2d(shape.part(i).x(), shape.part(i).y()) * scale;
    out.left = static_cast<int>(largest->left() * scale), out.top = static_cast<int>(largest->top() * scale);
    out.width = static_cast<int>(largest->width() * scale), out.height = static_cast<int>(largest->height() * scale);
    return out;
}

#else

DetectedFace detect_face_landmarks(const Image&, const std::string& source) {
    throw InputError(source, "this build has no face detection (rebuild with libdlib-dev and libdlib-data installed); "
                             "give the 68 points as a .pts file with --landmarks");
}

#endif

}  // namespace apathy
