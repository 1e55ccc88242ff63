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

}  // namespace apathy
