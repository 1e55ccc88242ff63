// Glasses in front of a photographed face: a frame found by its shape round the eyes and across
// the nose's bridge, which no colour rule tells from the face's own brows and lashes (see
// find_occluders in photo_texture.hpp).
#include "photo_occluders.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apathy::photo_detail {
namespace {

// Glasses: a frame's rims are thin and dark (under kGlassesDarkShare of the skin's brightness and
// darker than kGlassesContrast of their 9 x 9 surround, which a brow's middle is not: a brow is
// wide), and a frame crosses the nose's bridge, where no hair grows, from one eye to the other.
// So the thin dark pixels within reach of the eyes whose connected piece crosses the bridge and
// runs past both inner eye corners are a frame. The eyes themselves, their lashes and the nostrils
// stay out: they are the face's and move with it. Where the frame meets a brow it is no darker
// than its surround; there its own darkness carries it on (under kGlassesFrameShare of the skin's:
// a black frame is under a third, brow hair about half).
constexpr float kGlassesDarkShare = 0.6f, kGlassesContrast = 0.7f, kGlassesFrameShare = 0.4f;
// On a face whose eyes are closer than this (pixels), a frame is a pixel wide and its 9 x 9
// surround takes in the eye itself: lashes and shadow cannot be told from it.
constexpr float kGlassesLeastEyesApart = 16;
// How far from an eye's centre a frame reaches, in eye-to-eye distances.
constexpr float kGlassesReach = 0.65f;
class GlassesSearch {
public:
    GlassesSearch(const std::optional<PhotoLandmarks>& marks, const PhotoView& view, const Image& photo, const SkinModel& skin)
        : view_(view), photo_(photo), skin_(skin), W_(photo.width), H_(photo.height) {
        if (!marks) return;
        marks_ = *marks;
        left_ = marks_.left_eye, right_ = marks_.right_eye;
        eyes_apart_ = (right_ - left_).norm();
        usable_ = eyes_apart_ >= kGlassesLeastEyesApart;
        // Everything the search looks at lies within reach of an eye: the box round both.
        const float reach = kGlassesReach * eyes_apart_;
        const Eigen::Vector2f lo = left_.cwiseMin(right_).array() - reach, hi = left_.cwiseMax(right_).array() + reach;
        x0_ = std::max(0, static_cast<int>(std::floor(lo.x()))), y0_ = std::max(0, static_cast<int>(std::floor(lo.y())));
        x1_ = std::min(W_ - 1, static_cast<int>(std::ceil(hi.x()))), y1_ = std::min(H_ - 1, static_cast<int>(std::ceil(hi.y())));
        usable_ = usable_ && x0_ <= x1_ && y0_ <= y1_;
    }

    std::vector<char> frame(const std::vector<char>& zones, const std::vector<char>& found) {
        std::vector<char> frame(zones.size(), 0);
        if (!usable_) return frame;
        mark_thin_dark(zones);
        keep_pieces_across_bridge(found, frame);
        follow_frame(frame);
        return frame;
    }

private:
    const PhotoView& view_;
    const Image& photo_;
    const SkinModel& skin_;
    int W_, H_;
    PhotoLandmarks marks_;
    Eigen::Vector2f left_ = Eigen::Vector2f::Zero(), right_ = Eigen::Vector2f::Zero();  // the eyes' centres
    float eyes_apart_ = 0;
    bool usable_ = false;
    int x0_ = 0, y0_ = 0, x1_ = -1, y1_ = -1;  // the box round the eyes, inclusive
    std::vector<char> dark_, near_eyes_, own_;

    const Eigen::Vector2f& point(int k) const { return marks_(k); }
    // Calls visit(i) for each pixel of the box round the eyes.
    template <class Visit>
    void for_each_near_eyes(Visit&& visit) const {
        for (int y = y0_; y <= y1_; ++y)
            for (int x = x0_; x <= x1_; ++x) visit(pixel_index(x, y, W_));
    }
    Eigen::Vector2f position(size_t i) const {
        return {static_cast<float>(i % static_cast<size_t>(W_)), static_cast<float>(i / static_cast<size_t>(W_))};
    }
    float luminance(size_t i) const { return (photo_.rgba[4 * i] + photo_.rgba[4 * i + 1] + photo_.rgba[4 * i + 2]) / (3 * 255.0f); }
    // The mean luminance of the 9 x 9 pixels round p: a thin line is darker than it, a brow's
    // middle is not.
    float surround(const Eigen::Vector2f& p) const {
        float sum = 0;
        int count = 0;
        for (int dy = -4; dy <= 4; ++dy)
            for (int dx = -4; dx <= 4; ++dx) {
                const int x = static_cast<int>(p.x()) + dx, y = static_cast<int>(p.y()) + dy;
                if (x >= 0 && y >= 0 && x < W_ && y < H_) sum += luminance(pixel_index(x, y, W_)), ++count;
            }
        return sum / static_cast<float>(count);
    }

    void mark_thin_dark(const std::vector<char>& zones) {
        dark_.assign(zones.size(), 0), near_eyes_.assign(zones.size(), 0), own_.assign(zones.size(), 0);
        const float lashes = std::max(1.5f, eyes_apart_ / 16);
        for (int first : {36, 42})
            for (int k = 0; k < 6; ++k) paint_segment(own_, W_, H_, point(first + k), point(first + (k + 1) % 6), lashes);
        for (int k = 31; k < 35; ++k) paint_segment(own_, W_, H_, point(k), point(k + 1), eyes_apart_ / 6);  // the nostrils
        const float reach = kGlassesReach * eyes_apart_;
        for_each_near_eyes([&](size_t i) {
            const Eigen::Vector2f p = position(i);
            if (view_.raster.triangle[i] < 0 || own_[i] || ((p - left_).norm() > reach && (p - right_).norm() > reach)) return;
            near_eyes_[i] = 1;
            if (zones[i] == kFeature && marks_.inside_eye(p)) return;
            const float l = luminance(i);
            dark_[i] = l < kGlassesDarkShare * skin_.luminance && l < kGlassesContrast * surround(p);
        });
    }

    // The pieces of thin dark pixels (and of occluders already found near the eyes, such as a mark
    // drawn across the frame) that start on the nose's bridge and run past both inner eye corners.
    void keep_pieces_across_bridge(const std::vector<char>& found, std::vector<char>& frame) const {
        std::vector<char> bridge(dark_.size(), 0), visited(dark_.size(), 0);
        paint_segment(bridge, W_, H_, point(27), (point(39) + point(42)) / 2, eyes_apart_ / 5);
        const Eigen::Vector2f across = (right_ - left_) / eyes_apart_;
        const float inner_left = across.dot(point(39)), inner_right = across.dot(point(42));
        std::vector<size_t> piece, stack;
        for_each_near_eyes([&](size_t start) {
            if (!dark_[start] || !bridge[start] || visited[start]) return;
            piece.clear();
            stack.assign(1, start);
            visited[start] = 1;
            float lowest = std::numeric_limits<float>::infinity(), highest = -lowest;
            while (!stack.empty()) {
                const size_t i = stack.back();
                stack.pop_back();
                piece.push_back(i);
                const Eigen::Vector2f p = position(i);
                if (dark_[i]) lowest = std::min(lowest, across.dot(p)), highest = std::max(highest, across.dot(p));
                // Pixels up to three apart are one piece: a thin frame's line, blurred by JPEG, breaks
                // here and there, and where it meets a brow it is no darker than its surround.
                for (int dy = -3; dy <= 3; ++dy)
                    for (int dx = -3; dx <= 3; ++dx) {
                        const int x = static_cast<int>(p.x()) + dx, y = static_cast<int>(p.y()) + dy;
                        if (x < 0 || y < 0 || x >= W_ || y >= H_) continue;
                        const size_t j = pixel_index(x, y, W_);
                        if ((dark_[j] || (found[j] && near_eyes_[j])) && !visited[j]) visited[j] = 1, stack.push_back(j);
                    }
            }
            if (lowest < inner_left && highest > inner_right)
                for (size_t i : piece) frame[i] = dark_[i] ? kInFrontOfFace : 0;
        });
    }

    // The frame carried on through its own darkness where it meets a brow (above).
    void follow_frame(std::vector<char>& frame) const {
        std::vector<size_t> grow;
        for_each_near_eyes([&](size_t i) {
            if (frame[i]) grow.push_back(i);
        });
        while (!grow.empty()) {
            const size_t i = grow.back();
            grow.pop_back();
            for_each_neighbour(i, W_, H_, [&](size_t j) {
                if (!frame[j] && near_eyes_[j] && !own_[j] && luminance(j) < kGlassesFrameShare * skin_.luminance)
                    frame[j] = kInFrontOfFace, grow.push_back(j);
            });
        }
    }
};

}  // namespace

std::vector<char> glasses_frame(const std::optional<PhotoLandmarks>& marks, const PhotoView& view, const Image& photo,
                                const SkinModel& skin, const std::vector<char>& zones, const std::vector<char>& found) {
    return GlassesSearch(marks, view, photo, skin).frame(zones, found);
}

}  // namespace apathy::photo_detail
