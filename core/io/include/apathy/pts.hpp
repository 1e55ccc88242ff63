#pragma once
// Landmark files: the iBUG .pts format the photo fits read and write.
#include <Eigen/Core>

#include <string>

namespace apathy {

/// iBUG .pts ("version: 1", "n_points: N", "{", N lines "x y", "}"); pixels, y down.
/// InputError naming the file and line on anything else.
Eigen::Matrix2Xd read_pts(const std::string& path);
Eigen::Matrix2Xd parse_pts(const std::string& text, const std::string& source);
std::string pts_text(const Eigen::Matrix2Xd& points);

/// InputError naming `source` (the points' file) when a point lies off a `width` x `height` photo
/// by more than a tenth of its larger side (a face cut by the frame keeps its points near it; a
/// point farther out means the points belong to another photo).
void check_points_on_photo(const Eigen::Matrix2Xd& points, int width, int height, const std::string& source);

}  // namespace apathy
