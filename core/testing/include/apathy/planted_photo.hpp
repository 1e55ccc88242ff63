#pragma once
// Photos with a known answer, for the photo edit's tests and benchmark: the face rendered through
// a known camera in plain part colours, and marks drawn over a photo (what an edit must leave
// exactly where it was).
#include "apathy/image.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/model.hpp"

#include <Eigen/Core>
#include <vector>

namespace apathy {

/// The shape seen through the camera: each part in a plain colour of its own (skin, lips, eyes,
/// mouth), shaded by how it faces the camera, with a faint fixed grain as real skin has, over a
/// grey-green background.
Image planted_photo(const Model& model, const Eigen::VectorXd& shape, const PhotoCamera& camera, int width, int height);

/// Draws marks over the face (in place) and returns them as a per-pixel mask: a red ring round the
/// left eye, a green one drawn tight round the right eye with blended edges, a dark brown hat's
/// brim over the top of the forehead (`brim`), a blue stroke across the right cheek. Needs the
/// model's ibug68 landmarks.
std::vector<char> draw_marks(Image& photo, const Model& model, const Eigen::VectorXd& shape, const PhotoCamera& camera, bool brim = true);

/// Draws a ring round `centre` as a paint program draws a 2 px stroke: the full colour within a
/// pixel of `radius`, blended into the photo out to 1.6 px; marks its pixels in `mark` (one per
/// photo pixel).
void draw_soft_ring(Image& photo, std::vector<char>& mark, const Eigen::Vector2d& centre, double radius, const Eigen::Vector3i& colour);

/// The share of the marks' pixels whose colour in `edited` is still the photo's.
double mark_iou(const Image& photo, const Image& edited, const std::vector<char>& mark);

}  // namespace apathy
