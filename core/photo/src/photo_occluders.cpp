// What lies in front of a photographed face: a skin colour model learned from the fitted face
// itself, the face's own features kept out of it (see find_occluders in photo_texture.hpp).
#include "apathy/photo_texture.hpp"

#include "photo_occluders.hpp"
#include "photo_view.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <optional>
#include <string>

namespace apathy {
using namespace photo_detail;

void photo_detail::paint_segment(std::vector<char>& mask, int width, int height, const Eigen::Vector2f& a, const Eigen::Vector2f& b,
                                 float radius) {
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

namespace {

// The fitted face's landmarks in the photo: none when the model has no iBUG 68 set.
std::optional<PhotoLandmarks> photo_landmarks(const Model& model, const Eigen::Matrix3Xf& projected) {
    const auto it = model.landmarks.find("ibug68");
    if (it == model.landmarks.end() || it->second.size() != 68) return std::nullopt;
    PhotoLandmarks marks;
    for (size_t k = 0; k < 68; ++k) marks.points[k] = projected.col(it->second[k]).head<2>();
    for (int k = 0; k < 6; ++k) marks.left_eye += marks(36 + k) / 6, marks.right_eye += marks(42 + k) / 6;
    return marks;
}

// Where the face's own features are, the 68 landmarks' contours grown by a sixth of the eye-corner
// distance: the eyes themselves, the nose's tip and the mouth (kFeature: neither skin-coloured nor
// occluders), the brows (kBrow: dark hair that is the face's own, so only a colour no skin or
// hair has is an occluder there), and round the eyes outside their contours (kEyeBand: lids and
// lashes, where only a vivid colour is an occluder). None without landmarks.
std::vector<char> feature_zones(const std::optional<PhotoLandmarks>& marks, int width, int height) {
    std::vector<char> zones(static_cast<size_t>(width) * static_cast<size_t>(height), 0);
    if (!marks) return zones;
    const PhotoLandmarks& point = *marks;
    const float radius = std::max(2.0f, (point(36) - point(45)).norm() / 6);
    std::vector<char> brows(zones.size(), 0), eyes(zones.size(), 0);
    auto contour = [&](std::vector<char>& mask, int first, int last, bool closed) {
        for (int k = first; k < last; ++k) paint_segment(mask, width, height, point(k), point(k + 1), radius);
        if (closed) paint_segment(mask, width, height, point(last), point(first), radius);
    };
    contour(brows, 17, 21, false);
    contour(brows, 22, 26, false);
    contour(zones, 30, 35, true);  // the nose's tip and nostrils
    contour(eyes, 36, 41, true);
    contour(eyes, 42, 47, true);
    contour(zones, 48, 59, true);  // the lips' outer contour, and inside it
    for (int k = 48; k <= 59; ++k) paint_segment(zones, width, height, point(k), point(48 + (k - 48 + 6) % 12), radius);
    for (size_t i = 0; i < zones.size(); ++i) {
        if (zones[i]) {
            zones[i] = kFeature;
        } else if (eyes[i]) {
            const Eigen::Vector2f p(static_cast<float>(i % static_cast<size_t>(width)), static_cast<float>(i / static_cast<size_t>(width)));
            zones[i] = point.inside_eye(p) ? kFeature : kEyeBand;
        } else {
            zones[i] = brows[i] ? kBrow : 0;
        }
    }
    return zones;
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

// What the fitted face shows at each pixel: nothing, its skin, its scalp and neck, or another part
// (the eyes, lips, teeth). Looked up once: comparing the parts' names pixel by pixel costs more
// than the colour tests themselves. Without parts the whole face is skin.
enum PixelPart : char { kNoFace = 0, kSkinPixel, kHeadPixel, kOtherPart };
std::vector<char> pixel_parts(const Model& model, const Raster& raster) {
    const std::vector<std::string>& names = model.parts.names;
    auto index_of = [&](const char* name) {
        const auto it = std::find(names.begin(), names.end(), name);
        return it == names.end() ? -1 : static_cast<int>(it - names.begin());
    };
    const int skin = index_of("skin"), head = index_of("head");
    std::vector<char> parts(raster.triangle.size(), kNoFace);
    for (size_t i = 0; i < parts.size(); ++i) {
        const int t = raster.triangle[i];
        if (t < 0) continue;
        const int part = model.parts.empty() ? skin : model.parts.of_vertex[static_cast<size_t>(model.faces(0, t))];
        parts[i] = model.parts.empty() || part == skin ? kSkinPixel : part == head ? kHeadPixel : kOtherPart;
    }
    return parts;
}

// The skin's colour model (SkinModel) from the seen, camera-facing skin vertices outside the zones.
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

// A vivid colour (its brightest channel above its darkest by kVividChroma of full scale): a red
// ring, a blue stroke. Round the eyes the lids' skin, the lashes and their shadows never are; an
// iris may be, but it lies inside the eye's contour.
constexpr float kVividChroma = 0.3f;
bool vivid(const Eigen::Vector3f& rgb) { return rgb.maxCoeff() - rgb.minCoeff() >= kVividChroma; }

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

// Lone pixels are the skin's own texture: the candidates with at least three candidate neighbours,
// or two for a vivid one no skin could be (a line drawn one pixel thick, its blended edges within
// the skin's limits; a dark pixel's noisy ratios, a fold's cool shadow, are never vivid).
constexpr char kNoSkinColour = 1, kVividMark = 2;  // `unmistakable`'s values
std::vector<char> without_lone_pixels(const std::vector<char>& candidate, const std::vector<char>& unmistakable, int W, int H) {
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
            const size_t i = pixel_index(x, y, W);
            kept[i] = neighbours >= (unmistakable[i] == kVividMark ? 2 : 3) ? candidate[i] : 0;
        }
    return kept;
}

// Paint: a drawn mark (a bar, a box, a filled shape) is one exact colour over many pixels, which
// no photographed surface is: sensor noise and JPEG leave every real patch a little uneven. So a
// colour that fills whole neighbourhoods (a pixel and its 8 neighbours alike) over at least
// kPaintedLeast such pixels in one piece is paint, with every pixel of that colour the piece
// touches (its edges), whatever its hue: a brown bar over brown skin too. Clipped colours (a
// channel at 0 or 255: a blown highlight, a crushed shadow) are flat in photos and left out.
constexpr int kPaintedTolerance = 3;
constexpr long kPaintedLeast = 40;  // more than an 8 x 8 JPEG block that kept only its mean (36 flat pixels)
std::vector<char> painted_pixels(const Image& photo, const std::vector<char>& parts) {
    const int W = photo.width, H = photo.height;
    auto on_skin = [&](size_t i) { return parts[i] == kSkinPixel; };
    auto same = [&](size_t i, size_t j) { return std::memcmp(&photo.rgba[4 * i], &photo.rgba[4 * j], 3) == 0; };
    // The right-hand neighbour first: on photographed skin it differs, and the test ends there.
    const std::array<std::ptrdiff_t, 8> neighbours = {1, W, W + 1, W - 1, -1, -W, -W - 1, -W + 1};
    auto flat = [&](size_t i) {
        const size_t x = i % static_cast<size_t>(W), y = i / static_cast<size_t>(W);
        if (x == 0 || y == 0 || x + 1 == static_cast<size_t>(W) || y + 1 == static_cast<size_t>(H)) return false;
        for (const std::ptrdiff_t d : neighbours)
            if (!same(i, static_cast<size_t>(static_cast<std::ptrdiff_t>(i) + d))) return false;
        const uint8_t* p = &photo.rgba[4 * i];
        return std::none_of(p, p + 3, [](uint8_t c) { return c == 0 || c == 255; });
    };
    std::vector<char> painted(photo.rgba.size() / 4, 0), visited(painted.size(), 0);
    std::vector<size_t> piece, stack;
    for (size_t start = 0; start < painted.size(); ++start) {
        if (visited[start] || !on_skin(start) || !flat(start)) continue;
        piece.clear(), stack.assign(1, start), visited[start] = 1;
        long flat_on_face = 0, flat_off_face = 0;
        while (!stack.empty()) {
            const size_t i = stack.back();
            stack.pop_back();
            const bool on_face = on_skin(i);
            if (on_face) piece.push_back(i);
            if (flat(i)) ++(on_face ? flat_on_face : flat_off_face);
            for_each_neighbour(i, W, H, [&](size_t j) {
                if (!visited[j] && same(i, j)) visited[j] = 1, stack.push_back(j);
            });
        }
        // A smooth background or collar that JPEG flattened runs on beyond the face's skin; a
        // mark drawn on the face lies mostly on it.
        if (flat_on_face < kPaintedLeast || flat_on_face < flat_off_face) continue;
        // And the pixels round it within a few levels of its colour: a drawn mark's blended edge.
        const uint8_t* colour = &photo.rgba[4 * start];
        auto near_colour = [&](size_t j) {
            for (int c = 0; c < 3; ++c)
                if (std::abs(photo.rgba[4 * j + static_cast<size_t>(c)] - colour[c]) > kPaintedTolerance) return false;
            return true;
        };
        for (size_t i : piece) painted[i] = 1;
        while (!piece.empty()) {
            const size_t i = piece.back();
            piece.pop_back();
            for_each_neighbour(i, W, H, [&](size_t j) {
                if (!painted[j] && on_skin(j) && near_colour(j)) painted[j] = 1, piece.push_back(j);
            });
        }
    }
    return painted;
}

// Round the eyes, outside their contours, the vivid pieces at least as long as an eye is wide: a
// ring or a stroke drawn there. The smaller ones are the face's own (an eye's pink inner corner,
// a lid's crease in a warm light: on the example photos a few pixels each, none that long).
std::vector<size_t> drawn_round_eyes(std::vector<char>& vivid_round_eyes, const std::optional<PhotoLandmarks>& marks, int W, int H) {
    // Most faces have none: the search is skipped.
    if (!marks || std::find(vivid_round_eyes.begin(), vivid_round_eyes.end(), 1) == vivid_round_eyes.end()) return {};
    const PhotoLandmarks& point = *marks;
    const float eye_width = ((point(39) - point(36)).norm() + (point(45) - point(42)).norm()) / 2;
    drop_small_components(vivid_round_eyes, std::vector<char>(vivid_round_eyes.size(), 0), W, H, std::max(12L, std::lround(eye_width)));
    std::vector<size_t> drawn;
    for (size_t i = 0; i < vivid_round_eyes.size(); ++i)
        if (vivid_round_eyes[i]) drawn.push_back(i);
    return drawn;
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
    const std::vector<char> parts = pixel_parts(model, raster);
    const std::vector<char> painted = painted_pixels(photo, parts);
    std::vector<char> candidate(static_cast<size_t>(W) * static_cast<size_t>(H), 0), unmistakable(candidate.size(), 0),
        in_features(candidate.size(), 0), round_eyes(candidate.size(), 0);
    for (size_t i = 0; i < candidate.size(); ++i) {
        // Over the scalp and the neck a photo shows hair and clothes as often as skin: tested too.
        const bool on_skin = parts[i] == kSkinPixel;
        if (parts[i] == kNoFace || (zones[i] != kFeature && zones[i] != kEyeBand && !(on_skin || parts[i] == kHeadPixel))) continue;
        const Eigen::Vector3f rgb = Eigen::Vector3f(photo.rgba[4 * i], photo.rgba[4 * i + 1], photo.rgba[4 * i + 2]) / 255.0f;
        const SkinColour s = skin_colour(rgb);
        const float warmth_offset = std::abs(s.warmth - skin.warmth), green_offset = std::abs(s.green - skin.green);
        const bool off_warmth = warmth_offset > skin.warmth_limit, off_green = green_offset > skin.green_limit;
        // Twice the limits: no skin is that colour, however it is lit (a drawn ring, a blue shirt).
        // Skin in shadow turns warmer, and a dark pixel's ratios are noise over a small sum, so a
        // pixel warmer than the skin must also be coloured in absolute terms (a red ring is; brow
        // hair and a smile fold's shadow are not); one cooler than it (a dark blue suit) need not.
        const bool twice_the_limits = warmth_offset > 2 * skin.warmth_limit || green_offset > 2 * skin.green_limit;
        const bool no_skin_colour =
            painted[i] || (twice_the_limits && (s.warmth <= skin.warmth || absolute_chroma_offset(rgb, skin) >= kMarkChroma));
        if (zones[i] == kFeature || zones[i] == kEyeBand) {
            in_features[i] = no_skin_colour;
            round_eyes[i] = zones[i] == kEyeBand && no_skin_colour && vivid(rgb);
            continue;
        }
        unmistakable[i] = no_skin_colour ? (vivid(rgb) ? kVividMark : kNoSkinColour) : 0;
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
                                  : unmistakable[i] || off_warmth || off_green ||
                                        s.luminance < (on_skin ? forehead_dark_share : static_cast<float>(dark_share)) * skin.luminance;
        candidate[i] = not_skin ? (on_skin ? kInFrontOfFace : kInFrontOfHead) : 0;
    }
    for (size_t i : drawn_round_eyes(round_eyes, marks, W, H)) candidate[i] = kInFrontOfFace, unmistakable[i] = kVividMark;
    close_cracks(candidate, W, H);
    std::vector<char> kept = without_lone_pixels(candidate, unmistakable, W, H);
    // So are small patches inside the face (a fold's shadow, a mole) unless some pixel of theirs
    // is unmistakably not skin (a thin drawn stroke): an occluder worth keeping otherwise covers a
    // share of the skin (hair, a hat, a hand).
    long skin_pixels = 0;
    for (size_t i = 0; i < candidate.size(); ++i) skin_pixels += parts[i] == kSkinPixel;
    drop_small_components(kept, unmistakable, W, H, std::max(30L, skin_pixels / 500));
    const std::vector<char> glasses = glasses_frame(marks, view, photo, skin, zones, kept);
    for (size_t i = 0; i < kept.size(); ++i)
        if (glasses[i]) kept[i] = kInFrontOfFace;
    reach_into_features(kept, in_features, W, H);
    std::vector<char> out = grow_mask(kept, W, H, 1);
    // In front of what: the face's skin, or the scalp and neck (a pixel the fitted face does not
    // cover at all is in front of the head: what lies around it).
    for (size_t i = 0; i < out.size(); ++i)
        if (out[i]) out[i] = parts[i] == kSkinPixel ? kInFrontOfFace : kInFrontOfHead;
    return out;
}

}  // namespace apathy
