#pragma once
// Finding a face and its 68 iBUG landmarks in a photo with dlib (HOG face detector and the
// 68-point shape predictor of Debian's libdlib-data). A build option, on when dlib is present.
#include "apathy/image.hpp"

#include <Eigen/Core>
#include <string>

namespace apathy {

/// True when this build has dlib.
bool face_detection_available();

/// Where the shape predictor is read from: $APATHY_DLIB_PREDICTOR, or Debian's
/// /usr/share/dlib/shape_predictor_68_face_landmarks.dat.
std::string shape_predictor_path();

struct DetectedFace {
    Eigen::Matrix2Xd landmarks;  ///< 2 x 68, pixels, iBUG order
    int left = 0, top = 0, width = 0, height = 0;  ///< the detector's box
    int faces_found = 0;
};

/// The largest face in the image (upsampling small images once when none is found at first).
/// InputError naming `source` when no face is found, or when this build has no dlib.
DetectedFace detect_face_landmarks(const Image& image, const std::string& source);

}  // namespace apathy
