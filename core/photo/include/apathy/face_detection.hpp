#pragma once
// Finding a face and its 68 iBUG landmarks in a photo with dlib (HOG face detector and the
// 68-point shape predictor of Debian's libdlib-data). A build option, on when dlib is present.
#include "apathy/image.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace apathy {

/// True when this build has dlib.
bool face_detection_available();

/// Where the shape predictor is read from: $APATHY_DLIB_PREDICTOR, else the build's
/// -DAPATHY_DLIB_PREDICTOR (Debian's /usr/share/dlib/shape_predictor_68_face_landmarks.dat).
std::string shape_predictor_path();

/// A face the detector found: its box (pixels) and the detector's confidence (the HOG
/// detector's score; above 0 is a detection, real faces typically score 0.5-2, false ones
/// near 0).
struct FaceBox {
    int left = 0, top = 0, width = 0, height = 0;
    double confidence = 0;
};

/// Every face in the image, most confident first (images up to 1200 x 900 are searched at twice
/// their size, so faces down to about 40 pixels are found). Empty when there is none. InputError naming `source`
/// when this build has no dlib.
std::vector<FaceBox> detect_faces(const Image& image, const std::string& source);

struct DetectedFace {
    Eigen::Matrix2Xd landmarks;  ///< 2 x 68, pixels, iBUG order
    FaceBox box;                 ///< the detector's box and confidence
    int index = 0;               ///< in detect_faces's order (0 = most confident)
    int faces_found = 0;
};

/// The 68 points of face `index` of `faces` (detect_faces's list for this image).
DetectedFace face_landmarks(const Image& image, const std::vector<FaceBox>& faces, int index, const std::string& source);

/// The most confident face's 68 points (or face `index`'s). InputError naming `source` when no
/// face is found, when there are not that many, or when this build has no dlib.
DetectedFace detect_face_landmarks(const Image& image, const std::string& source, int index = 0);

}  // namespace apathy
