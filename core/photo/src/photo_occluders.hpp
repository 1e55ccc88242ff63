// The parts of the occluder search (find_occluders, photo_occluders.cpp) that the glasses search
// (photo_glasses.cpp) shares: the fitted face's landmarks in the photo, the features' zones, the
// skin's colour model and a pixel's neighbours.
#pragma once

#include "photo_view.hpp"

#include <Eigen/Core>
#include <array>
#include <optional>
#include <vector>

namespace apathy::photo_detail {

// Marks every pixel within `radius` of the segment a-b.
void paint_segment(std::vector<char>& mask, int width, int height, const Eigen::Vector2f& a, const Eigen::Vector2f& b, float radius);

// The fitted face's 68 iBUG landmarks where the camera puts them in the photo, and the eyes'
// centres (each the mean of its six points): what the zones, the eyes' line and the glasses
// search are drawn from.
struct PhotoLandmarks {
    std::array<Eigen::Vector2f, 68> points{};
    Eigen::Vector2f left_eye = Eigen::Vector2f::Zero(), right_eye = Eigen::Vector2f::Zero();
    const Eigen::Vector2f& operator()(int k) const { return points[static_cast<size_t>(k)]; }
    /// Inside either eye's contour of six points (the lids' edges): the eye itself.
    bool inside_eye(const Eigen::Vector2f& p) const;
};

// Inline: the zones and the glasses search ask it of every pixel near the eyes.
inline bool PhotoLandmarks::inside_eye(const Eigen::Vector2f& p) const {
    for (int first : {36, 42}) {
        bool inside = false;  // crossings of a ray to the right
        for (int k = 0; k < 6; ++k) {
            const Eigen::Vector2f& a = (*this)(first + k);
            const Eigen::Vector2f& b = (*this)(first + (k + 1) % 6);
            if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) / (b.y() - a.y()) * (b.x() - a.x())) inside = !inside;
        }
        if (inside) return true;
    }
    return false;
}

// feature_zones' values: the eyes themselves, the nose's tip and the mouth; the brows; round the
// eyes, outside their contours (the lids and lashes, where a ring may be drawn round an eye).
constexpr char kFeature = 1, kBrow = 2, kEyeBand = 3;

// Calls visit(j) for each of pixel i's 8 neighbours inside the width x height grid.
template <class Visit>
inline void for_each_neighbour(size_t i, int width, int height, Visit&& visit) {
    const int x = static_cast<int>(i % static_cast<size_t>(width)), y = static_cast<int>(i / static_cast<size_t>(width));
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if ((dx || dy) && nx >= 0 && ny >= 0 && nx < width && ny < height) visit(pixel_index(nx, ny, width));
        }
}

// The skin's colour: the robust centre and spread of the seen, camera-facing skin's colours.
struct SkinModel {
    float warmth = 0, green = 0, luminance = 0;  ///< centres
    float warmth_limit = 0, green_limit = 0;     ///< how far off a chromatic axis skin goes
};

/// The glasses frame in front of the face (kInFrontOfFace), found near the eyes in `photo`; none
/// without landmarks or on a face whose eyes are too close together to tell a frame from lashes.
/// `found`: the occluders found so far (a mark drawn across the frame joins its pieces).
std::vector<char> glasses_frame(const std::optional<PhotoLandmarks>& marks, const PhotoView& view, const Image& photo,
                                const SkinModel& skin, const std::vector<char>& zones, const std::vector<char>& found);

}  // namespace apathy::photo_detail
