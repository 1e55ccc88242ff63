// What lies in front of a photographed face: a skin colour model learned from the fitted face
// itself, the face's own features kept out of it (see find_occluders in photo_texture.hpp).
#include "apathy/photo_texture.hpp"

#include "photo_view.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>

namespace apathy {
using namespace photo_detail;
namespace {

// Marks every pixel within `radius` of the segment a-b.
void paint_segment(std::vector<char>& mask, int width, int height, const Eigen::Vector2f& a, const Eigen::Vector2f& b, float radius) {
    const Eigen::Vector2f lo = a.cwiseMin(b).array() - radius, hi = a.cwiseMax(b).array() + radius;
    if (!lo.allFinite() || !hi.allFinite()) return;
    const int x0 = std::max(0, static_cast<int>(std::floor(lo.x()))), x1 = std::min(width - 1, static_cast<int>(std::ceil(hi.x())));
    const int y0 = std::max(0, static_cast<int>(std::floor(lo.y()))), y1 = std::min(height - 1, static_cast<int>(std::ceil(hi.y())));
    const Eigen::Vector2f d = b - a;
    const float length2 = std::max(d.squaredNorm(), 1e-12f);
    for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
            const Eigen::Vector2f p(static_cast<float>(x), static_cast<float>(y));
            const float t = std::clamp((p - a).dot(d) / length2, 0.0f, 1.0f);
            if ((a + t * d - p).squaredNorm() <= radius * radius) mask[pixel_index(x, y, width)] = 1;
        }
}

// The fitted face's 68 iBUG landmarks where the camera puts them in the photo, and the eyes'
// centres (each the mean of its six points): what the zones, the eyes' line and the glasses
// search are drawn from.
struct PhotoLandmarks {
    std::array<Eigen::Vector2f, 68> points{};
    Eigen::Vector2f left_eye = Eigen::Vector2f::Zero(), right_eye = Eigen::Vector2f::Zero();
    const Eigen::Vector2f& operator()(int k) const { return points[static_cast<size_t>(k)]; }
};
std::optional<PhotoLandmarks> photo_landmarks(const Model& model, const Eigen::Matrix3Xf& projected) {
    const auto it = model.landmarks.find("ibug68");
    if (it == model.landmarks.end() || it->second.size() != 68) return std::nullopt;
    PhotoLandmarks marks;
    for (size_t k = 0; k < 68; ++k) marks.points[k] = projected.col(it->second[k]).head<2>();
    for (int k = 0; k < 6; ++k) marks.left_eye += marks(36 + k) / 6, marks.right_eye += marks(42 + k) / 6;
    return marks;
}

// Where the face's own features are, the 68 landmarks' contours grown by a sixth of the eye-corner
// distance: the eyes, the nose's tip and the mouth (kFeature: neither skin-coloured nor
// occluders), and the brows (kBrow: dark hair that is the face's own, so only a colour no skin or
// hair has is an occluder there). None without landmarks.
constexpr char kFeature = 1, kBrow = 2;
std::vector<char> feature_zones(const std::optional<PhotoLandmarks>& marks, int width, int height) {
    std::vector<char> zones(static_cast<size_t>(width) * static_cast<size_t>(height), 0);
    if (!marks) return zones;
    const PhotoLandmarks& point = *marks;
    const float radius = std::max(2.0f, (point(36) - point(45)).norm() / 6);
    std::vector<char> brows(zones.size(), 0);
    auto contour = [&](std::vector<char>& mask, int first, int last, bool closed) {
        for (int k = first; k < last; ++k) paint_segment(mask, width, height, point(k), point(k + 1), radius);
        if (closed) paint_segment(mask, width, height, point(last), point(first), radius);
    };
    contour(brows, 17, 21, false);
    contour(brows, 22, 26, false);
    contour(zones, 30, 35, true);  // the nose's tip and nostrils
    contour(zones, 36, 41, true);  // eyes
    contour(zones, 42, 47, true);
    contour(zones, 48, 59, true);  // the lips' outer contour, and inside it
    for (int k = 48; k <= 59; ++k) paint_segment(zones, width, height, point(k), point(48 + (k - 48 + 6) % 12), radius);
    for (size_t i = 0; i < zones.size(); ++i) zones[i] = zones[i] ? kFeature : brows[i] ? kBrow : 0;
    return zones;
}

// Calls visit(j) for each of pixel i's 8 neighbours inside the width x height grid.
template <class Visit>
void for_each_neighbour(size_t i, int width, int height, Visit&& visit) {
    const int x = static_cast<int>(i % static_cast<size_t>(width)), y = static_cast<int>(i / static_cast<size_t>(width));
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const int nx = x + dx, ny = y + dy;
            if ((dx || dy) && nx >= 0 && ny >= 0 && nx < width && ny < height) visit(pixel_index(nx, ny, width));
        }
}

// Clears every 8-connected component of `mask` smaller than `least` pixels that holds no pixel
// `keep` marks.
void drop_small_components(std::vector<char>& mask, const std::vector<char>& keep, int width, int height, long least) {
    std::vector<char> visited(mask.size(), 0);
    std::vector<size_t> component, stack;
    for (size_t start = 0; start < mask.size(); ++start) {
        if (!mask[start] || visited[start]) continue;
        component.clear();
        stack.assign(1, start);
        visited[start] = 1;
        while (!stack.empty()) {
            const size_t i = stack.back();
            stack.pop_back();
            component.push_back(i);
            for_each_neighbour(i, width, height, [&](size_t j) {
                if (mask[j] && !visited[j]) visited[j] = 1, stack.push_back(j);
            });
        }
        const bool kept = std::any_of(component.begin(), component.end(), [&](size_t i) { return keep[i] != 0; });
        if (static_cast<long>(component.size()) < least && !kept)
            for (size_t i : component) mask[i] = 0;
    }
}

// Skin's colour, in two chromatic axes that lighting leaves nearly alone: warmth (red over blue:
// skin is always warm, a shirt, the sky or a grey wall is not) and green over magenta (green
// leaves, red or blue marks), with the luminance apart.
struct SkinColour {
    float warmth, green, luminance;  // (r - b) / (r + g + b), (g - (r + b) / 2) / (r + g + b), (r + g + b) / 3
};
SkinColour skin_colour(const Eigen::Vector3f& c) {
    const float sum = std::max(c.sum(), 1e-3f);
    return {(c.x() - c.z()) / sum, (c.y() - (c.x() + c.z()) / 2) / sum, c.sum() / 3};
}

float median(std::vector<float> v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

}  // namespace

std::vector<char> find_occluders(const Model& model, const Eigen::VectorXd& fitted, const PhotoCamera& camera, const Image& photo,
                                 double spread, double dark_share) {
    check_inputs(model, fitted, photo, "occluders");
    return find_occluders_in(model, PhotoView(model, fitted, camera, photo, PhotoVisibility{}, /*with_triangles=*/true), photo, spread,
                             dark_share);
}

namespace {

// Without parts every vertex is skin.
bool skin_vertex(const Model& model, int v) { return model.parts.empty() || is_part(model, v, "skin"); }

// The skin's colour: the robust centre and spread of the seen, camera-facing skin's colours.
struct SkinModel {
    float warmth = 0, green = 0, luminance = 0;  ///< centres
    float warmth_limit = 0, green_limit = 0;     ///< how far off a chromatic axis skin goes
};

std::optional<SkinModel> skin_model(const Model& model, const PhotoView& view, const Image& photo, const std::vector<char>& zones,
                                    double spread) {
    const int W = photo.width, H = photo.height;
    std::vector<float> warmth, green, luminance;
    for (Eigen::Index v = 0; v < model.vertex_count(); ++v) {
        const int x = static_cast<int>(std::lround(view.projected(0, v))), y = static_cast<int>(std::lround(view.projected(1, v)));
        if (x < 0 || y < 0 || x >= W || y >= H) continue;
        if (!skin_vertex(model, static_cast<int>(v)) || zones[pixel_index(x, y, W)] || view.facing[static_cast<size_t>(v)] < 0.5f ||
            !view.vertex_seen(v))
            continue;
        const SkinColour s = skin_colour(sample(photo, view.projected(0, v), view.projected(1, v)));
        warmth.push_back(s.warmth), green.push_back(s.green), luminance.push_back(s.luminance);
    }
    if (warmth.size() < 100) return std::nullopt;
    SkinModel skin;
    skin.warmth = median(warmth), skin.green = median(green), skin.luminance = median(luminance);
    // A chromatic axis's limit: `spread` robust deviations of the skin, but never so tight that
    // JPEG's chroma noise trips it (0.06, 0.05) nor so loose that a pale shirt passes (0.12, 0.1).
    auto limit = [spread](std::vector<float> v, float centre, float lowest, float highest) {
        for (float& x : v) x = std::abs(x - centre);
        return std::clamp(static_cast<float>(spread) * 1.4826f * median(v), lowest, highest);
    };
    skin.warmth_limit = limit(warmth, skin.warmth, 0.06f, 0.12f), skin.green_limit = limit(green, skin.green, 0.05f, 0.1f);
    return skin;
}

// How far a colour (0..1) is from the skin's chromaticity at its own brightness, in absolute
// units: the ratios of skin_colour times the pixel's sum. Dark hair is within a few hundredths,
// and a fold's shadow, warmer than the lit skin (light scattered under it), within about 0.2;
// a drawn mark, a blue shirt or a green leaf is 0.4 or more away.
float absolute_chroma_offset(const Eigen::Vector3f& rgb, const SkinModel& skin) {
    const float sum = rgb.sum();
    return std::max(std::abs(rgb.x() - rgb.z() - skin.warmth * sum), std::abs(rgb.y() - (rgb.x() + rgb.z()) / 2 - skin.green * sum));
}
constexpr float kMarkChroma = 0.25f;

// The side of the line through the eyes away from the mouth (every pixel, without landmarks).
std::function<bool(int, int)> above_the_eyes(const std::optional<PhotoLandmarks>& marks) {
    if (!marks) return [](int, int) { return true; };
    const PhotoLandmarks& point = *marks;
    const Eigen::Vector2f left = point.left_eye, right = point.right_eye;
    const Eigen::Vector2f along = right - left, mouth = (point(48) + point(54)) / 2 - left;
    Eigen::Vector2f down(-along.y(), along.x());
    if (down.dot(mouth) < 0) down = -down;
    return [left, down](int x, int y) { return (Eigen::Vector2f(static_cast<float>(x), static_cast<float>(y)) - left).dot(down) < 0; };
}

// A pixel most of whose neighbours are occluders is one (a crack between two of the mesh's
// triangles, a pixel of skin-like colour in hair).
void close_cracks(std::vector<char>& candidate, int W, int H) {
    const std::vector<char> before = candidate;
    for (int y = 1; y + 1 < H; ++y)
        for (int x = 1; x + 1 < W; ++x) {
            if (before[pixel_index(x, y, W)]) continue;
            int neighbours = 0;
            char value = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const char c = before[pixel_index(x + dx, y + dy, W)];
                    neighbours += c != 0, value = std::max(value, c);
                }
            if (neighbours >= 5) candidate[pixel_index(x, y, W)] = value;
        }
}

// Lone pixels are the skin's own texture: the candidates with at least three candidate neighbours.
std::vector<char> without_lone_pixels(const std::vector<char>& candidate, int W, int H) {
    std::vector<char> kept(candidate.size(), 0);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            if (!candidate[pixel_index(x, y, W)]) continue;
            int neighbours = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int nx = x + dx, ny = y + dy;
                    neighbours += (dx || dy) && nx >= 0 && ny >= 0 && nx < W && ny < H && candidate[pixel_index(nx, ny, W)];
                }
            kept[pixel_index(x, y, W)] = neighbours >= 3 ? candidate[pixel_index(x, y, W)] : 0;
        }
    return kept;
}

// The features' own colours are never occluders, but an occluder found outside their zones that
// runs on into one in colours no skin has (a ring drawn round the eye crossing the nose, a
// glasses frame) is one all the way: `kept` grows through the `reachable` pixels it touches.
void reach_into_features(std::vector<char>& kept, const std::vector<char>& reachable, int W, int H) {
    // The flood starts from the few reachable pixels that touch a kept one, not from every kept
    // pixel (hair and a collar are most of them).
    std::vector<size_t> stack;
    for (size_t i = 0; i < kept.size(); ++i) {
        if (!reachable[i] || kept[i]) continue;
        bool touches = false;
        for_each_neighbour(i, W, H, [&](size_t j) { touches = touches || kept[j] != 0; });
        if (touches) stack.push_back(i);
    }
    for (size_t i : stack) kept[i] = kInFrontOfFace;
    while (!stack.empty()) {
        const size_t i = stack.back();
        stack.pop_back();
        for_each_neighbour(i, W, H, [&](size_t j) {
            if (reachable[j] && !kept[j]) kept[j] = kInFrontOfFace, stack.push_back(j);
        });
    }
}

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
    bool inside_eye(const Eigen::Vector2f& p) const {
        for (int first : {36, 42}) {
            bool inside = false;  // crossings of a ray to the right
            for (int k = 0; k < 6; ++k) {
                const Eigen::Vector2f& a = point(first + k);
                const Eigen::Vector2f& b = point(first + (k + 1) % 6);
                if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) / (b.y() - a.y()) * (b.x() - a.x()))
                    inside = !inside;
            }
            if (inside) return true;
        }
        return false;
    }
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
            if (zones[i] == kFeature && inside_eye(p)) return;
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

std::vector<char> photo_detail::find_occluders_in(const Model& model, const PhotoView& view, const Image& photo, double spread,
                                                  double dark_share) {
    const int W = photo.width, H = photo.height;
    const Raster& raster = view.raster;
    const std::optional<PhotoLandmarks> marks = photo_landmarks(model, view.projected);
    const std::vector<char> zones = feature_zones(marks, W, H);
    const std::optional<SkinModel> skin_or_none = skin_model(model, view, photo, zones, spread);
    if (!skin_or_none) return {};
    const SkinModel& skin = *skin_or_none;
    const std::function<bool(int, int)> above_eyes = above_the_eyes(marks);
    const float forehead_dark_share = static_cast<float>(std::max(dark_share, kOccluderForeheadDarkShare));
    std::vector<char> candidate(static_cast<size_t>(W) * static_cast<size_t>(H), 0), unmistakable(candidate.size(), 0),
        in_features(candidate.size(), 0);
    for (size_t i = 0; i < candidate.size(); ++i) {
        const int t = raster.triangle[i];
        // Over the scalp and the neck a photo shows hair and clothes as often as skin: tested too.
        const bool on_skin = t >= 0 && skin_vertex(model, model.faces(0, t));
        if (t < 0 || (zones[i] != kFeature && !(on_skin || is_part(model, model.faces(0, t), "head")))) continue;
        const Eigen::Vector3f rgb = Eigen::Vector3f(photo.rgba[4 * i], photo.rgba[4 * i + 1], photo.rgba[4 * i + 2]) / 255.0f;
        const SkinColour s = skin_colour(rgb);
        const float warmth_offset = std::abs(s.warmth - skin.warmth), green_offset = std::abs(s.green - skin.green);
        const bool off_warmth = warmth_offset > skin.warmth_limit, off_green = green_offset > skin.green_limit;
        // Twice the limits: no skin is that colour, however it is lit (a drawn ring, a blue shirt).
        // Skin in shadow turns warmer, and a dark pixel's ratios are noise over a small sum, so a
        // pixel warmer than the skin must also be coloured in absolute terms (a red ring is; brow
        // hair and a smile fold's shadow are not); one cooler than it (a dark blue suit) need not.
        const bool twice_the_limits = warmth_offset > 2 * skin.warmth_limit || green_offset > 2 * skin.green_limit;
        const bool no_skin_colour = twice_the_limits && (s.warmth <= skin.warmth || absolute_chroma_offset(rgb, skin) >= kMarkChroma);
        if (zones[i] == kFeature) {
            in_features[i] = no_skin_colour;
            continue;
        }
        unmistakable[i] = no_skin_colour;
        // Over the scalp and neck (hair, a collar) and the skin above the eyes (hair, a hat's
        // brim) any colour off the skin's is an occluder, and on the forehead anything under half
        // the skin's brightness (a dark brim or fringe in the skin's own hue: the forehead faces
        // the light, and its folds are shallow); on the skin below the eyes and in the brows only
        // an unmistakable one, for a smile's folds, a highlight, the shadow or stubble under the
        // jaw are the face's own and move with it.
        const bool upper =
            !on_skin || above_eyes(static_cast<int>(i % static_cast<size_t>(W)), static_cast<int>(i / static_cast<size_t>(W)));
        const bool not_skin = zones[i] == kBrow || !upper
                                  ? unmistakable[i]
                                  : off_warmth || off_green ||
                                        s.luminance < (on_skin ? forehead_dark_share : static_cast<float>(dark_share)) * skin.luminance;
        candidate[i] = not_skin ? (on_skin ? kInFrontOfFace : kInFrontOfHead) : 0;
    }
    close_cracks(candidate, W, H);
    std::vector<char> kept = without_lone_pixels(candidate, W, H);
    // So are small patches inside the face (a fold's shadow, a mole) unless some pixel of theirs
    // is unmistakably not skin (a thin drawn stroke): an occluder worth keeping otherwise covers a
    // share of the skin (hair, a hat, a hand).
    long skin_pixels = 0;
    for (size_t i = 0; i < candidate.size(); ++i)
        skin_pixels += raster.triangle[i] >= 0 && skin_vertex(model, model.faces(0, raster.triangle[i]));
    drop_small_components(kept, unmistakable, W, H, std::max(30L, skin_pixels / 500));
    const std::vector<char> glasses = GlassesSearch(marks, view, photo, skin).frame(zones, kept);
    for (size_t i = 0; i < kept.size(); ++i)
        if (glasses[i]) kept[i] = kInFrontOfFace;
    reach_into_features(kept, in_features, W, H);
    std::vector<char> out = grow_mask(kept, W, H, 1);
    // In front of what: the face's skin, or the scalp and neck (a pixel the fitted face does not
    // cover at all is in front of the head: what lies around it).
    for (size_t i = 0; i < out.size(); ++i)
        if (out[i])
            out[i] = raster.triangle[i] >= 0 && skin_vertex(model, model.faces(0, raster.triangle[i])) ? kInFrontOfFace : kInFrontOfHead;
    return out;
}

}  // namespace apathy
