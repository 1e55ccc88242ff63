// The photo edited to a new expression: the edited face re-rendered with the photo's own pixels
// and a filled texture (photo_fill.hpp), occluders found and kept, and the result blended in the
// gradient domain so that the edit's border carries the photo's colours.
#include "apathy/photo_texture.hpp"

#include "photo_blend.hpp"
#include "photo_fill.hpp"
#include "photo_view.hpp"

#include <omp.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

namespace apathy {
using namespace photo_detail;
namespace {

float luminance_at(const Image& image, size_t i) {
    return (static_cast<float>(image.rgba[4 * i]) + static_cast<float>(image.rgba[4 * i + 1]) + static_cast<float>(image.rgba[4 * i + 2])) /
           (3 * 255.0f);
}

// The luminance of the pixel and the median of its 5 x 5 neighbourhood (`usable` of them).
template <class Usable>
std::pair<float, float> against_neighbourhood(const Image& image, int x, int y, Usable&& usable) {
    std::array<float, 25> around{};
    size_t count = 0;
    for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
            const int nx = std::clamp(x + dx, 0, image.width - 1), ny = std::clamp(y + dy, 0, image.height - 1);
            const size_t j = pixel_index(nx, ny, image.width);
            if (usable(j)) around[count++] = luminance_at(image, j);
        }
    const float own = luminance_at(image, pixel_index(x, y, image.width));
    if (count == 0) return {own, own};
    std::nth_element(around.begin(), around.begin() + static_cast<std::ptrdiff_t>(count / 2),
                     around.begin() + static_cast<std::ptrdiff_t>(count));
    return {own, around[count / 2]};
}

// Whether the median of the pixel's `usable` 5 x 5 neighbours lies more than `far` from its own
// luminance, without a sort: the median is below own - far exactly when more than half of them
// are (and above own + far when at least the other half are).
template <class Usable>
bool far_from_median(const Image& image, int x, int y, Usable&& usable, float far) {
    const float own = luminance_at(image, pixel_index(x, y, image.width));
    int count = 0, below = 0, above = 0;
    for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
            const size_t j = pixel_index(std::clamp(x + dx, 0, image.width - 1), std::clamp(y + dy, 0, image.height - 1), image.width);
            if (!usable(j)) continue;
            const float l = luminance_at(image, j);
            ++count, below += own - l > far, above += l - own > far;
        }
    return count > 0 && (below >= count / 2 + 1 || above >= count - count / 2);
}

// A speck: a pixel far (0.16) from its neighbourhood's median, by more (0.1) than the photo's
// own pixel there is from its own (edges the photo has are not specks).
constexpr float kSpeck = 0.16f, kSpeckOverPhoto = 0.1f;
// How many times at most the pixels round the repaired specks are looked at again (a repair can
// make a neighbour stand out; along a collar's edge the chain ends within about ten).
constexpr int kSpeckPasses = 16;

// The 5 x 5 luminance range around every pixel of a w x h grid, as the range over five rows of
// each row's range over five pixels: taps beyond the grid are left out (a neighbourhood clamped
// to the photo repeats its border pixel, which changes neither end of a range). In place:
// low/high hold the luminances as sums r + g + b (0..765; 16 bits halve what the passes move
// against floats; kNoLow / 0 where a pixel does not count) and get the ranges.
constexpr uint16_t kNoLow = 0xFFFF;
void luminance_ranges(std::vector<uint16_t>& low, std::vector<uint16_t>& high, std::vector<uint16_t>& row_low,
                      std::vector<uint16_t>& row_high, int w, int h) {
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) {
        const uint16_t *lo = &low[pixel_index(0, y, w)], *hi = &high[pixel_index(0, y, w)];
        uint16_t *lo_out = &row_low[pixel_index(0, y, w)], *hi_out = &row_high[pixel_index(0, y, w)];
        auto clamped = [&](int x) {
            const int from = std::max(0, x - 2), to = std::min(w - 1, x + 2);
            uint16_t l = lo[from], u = hi[from];
            for (int k = from + 1; k <= to; ++k) l = std::min(l, lo[k]), u = std::max(u, hi[k]);
            lo_out[x] = l, hi_out[x] = u;
        };
        const int inner_end = std::max(2, w - 2);
        for (int x = 0; x < std::min(2, w); ++x) clamped(x);
        for (int x = 2; x < inner_end; ++x) {  // no clamps: the compiler vectorises it
            lo_out[x] = std::min(std::min(std::min(lo[x - 2], lo[x - 1]), std::min(lo[x], lo[x + 1])), lo[x + 2]);
            hi_out[x] = std::max(std::max(std::max(hi[x - 2], hi[x - 1]), std::max(hi[x], hi[x + 1])), hi[x + 2]);
        }
        for (int x = std::max(std::min(2, w), inner_end); x < w; ++x) clamped(x);
    }
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y) {
        uint16_t *lo_out = &low[pixel_index(0, y, w)], *hi_out = &high[pixel_index(0, y, w)];
        const int from = std::max(0, y - 2), to = std::min(h - 1, y + 2);
        std::copy_n(&row_low[pixel_index(0, from, w)], w, lo_out), std::copy_n(&row_high[pixel_index(0, from, w)], w, hi_out);
        for (int r = from + 1; r <= to; ++r) {
            const uint16_t *lo = &row_low[pixel_index(0, r, w)], *hi = &row_high[pixel_index(0, r, w)];
            for (int x = 0; x < w; ++x) lo_out[x] = std::min(lo_out[x], lo[x]), hi_out[x] = std::max(hi_out[x], hi[x]);
        }
    }
}

struct SpeckRepair {
    size_t pixel;
    std::array<uint8_t, 3> colour;
};

// The repair of the pixel at x, y when it is a speck: far from the median of its `usable` 5 x 5
// neighbours by more than the photo's pixel is from its own; it takes their median colour.
template <class Usable>
std::optional<SpeckRepair> speck_repair(const Image& image, const Image& photo, int x, int y, Usable&& usable) {
    const int W = photo.width, H = photo.height;
    if (!far_from_median(image, x, y, usable, kSpeck)) return std::nullopt;
    const auto [own, middle] = against_neighbourhood(image, x, y, usable);
    const auto [photo_own, photo_middle] = against_neighbourhood(photo, x, y, [](size_t) { return true; });
    if (std::abs(own - middle) <= std::abs(photo_own - photo_middle) + kSpeckOverPhoto) return std::nullopt;
    SpeckRepair repair{pixel_index(x, y, W), {}};
    for (int c = 0; c < 3; ++c) {
        std::array<uint8_t, 25> values{};
        size_t count = 0;
        for (int dy = -2; dy <= 2; ++dy)
            for (int dx = -2; dx <= 2; ++dx) {
                const size_t j = pixel_index(std::clamp(x + dx, 0, W - 1), std::clamp(y + dy, 0, H - 1), W);
                if (usable(j)) values[count++] = image.rgba[4 * j + static_cast<size_t>(c)];
            }
        std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(count / 2),
                         values.begin() + static_cast<std::ptrdiff_t>(count));
        repair.colour[static_cast<size_t>(c)] = values[count / 2];
    }
    return repair;
}

// Applies the repairs found (after all are found, so the image is read as it was throughout) and
// gives the pixels whose neighbourhood they changed: where a repair may have left a new speck (a
// pixel of a two-pixel line whose other half was repaired).
std::vector<size_t> apply_repairs(Image& image, const std::vector<std::vector<SpeckRepair>>& repairs) {
    const int W = image.width, H = image.height;
    std::vector<size_t> around;
    for (const std::vector<SpeckRepair>& found : repairs)
        for (const SpeckRepair& repair : found) {
            std::copy_n(repair.colour.begin(), 3, &image.rgba[4 * repair.pixel]);
            const int x = static_cast<int>(repair.pixel % static_cast<size_t>(W)),
                      y = static_cast<int>(repair.pixel / static_cast<size_t>(W));
            for (int ny = std::max(0, y - 2); ny <= std::min(H - 1, y + 2); ++ny)
                for (int nx = std::max(0, x - 2); nx <= std::min(W - 1, x + 2); ++nx) around.push_back(pixel_index(nx, ny, W));
        }
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    return around;
}

// Specks (a sliver of a hidden surface, a dark line of the photo sampled at a few points of a
// stretched face, a blend's overshoot beside an occluder) take their neighbourhood's median
// colour: every pixel `candidate(i)` says may be one, against the neighbours `usable(j)` says
// count. The pixels round each pass's repairs are looked at again, until none is left or
// kSpeckPasses passes have been made.
template <class Candidate, class Usable>
void repair_specks(Image& image, const Image& photo, const PixelWindow& window, ScratchPool& pool, Candidate&& candidate, Usable&& usable) {
    const int W = photo.width, H = photo.height;
    if (window.width() <= 0 || window.height() <= 0) return;
    // A pixel within 0.16 of every usable neighbour cannot be one, which rules out nearly all of
    // them without a sort: the 5 x 5 luminance range over the window and a two-pixel ring.
    const int x0 = std::max(0, window.x0 - 2), y0 = std::max(0, window.y0 - 2);
    const int x1 = std::min(W, window.x1 + 2), y1 = std::min(H, window.y1 + 2), w = x1 - x0, h = y1 - y0;
    const size_t cells = static_cast<size_t>(w) * static_cast<size_t>(h);
    Scratch<uint16_t> low(pool, cells), high(pool, cells), row_low(pool, cells), row_high(pool, cells);  // written in full
#pragma omp parallel for schedule(static)
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const size_t j = pixel_index(x0 + x, y0 + y, W), k = pixel_index(x, y, w);
            const bool use = usable(j);
            const auto sum = static_cast<uint16_t>(image.rgba[4 * j] + image.rgba[4 * j + 1] + image.rgba[4 * j + 2]);
            low[k] = use ? sum : kNoLow, high[k] = use ? sum : 0;
        }
    luminance_ranges(*low, *high, *row_low, *row_high, w, h);
    std::vector<std::vector<SpeckRepair>> repairs(static_cast<size_t>(omp_get_max_threads()));
#pragma omp parallel for schedule(dynamic, 8)
    for (int y = window.y0; y < window.y1; ++y)
        for (int x = window.x0; x < window.x1; ++x) {
            const size_t i = pixel_index(x, y, W), k = pixel_index(x - x0, y - y0, w);
            // The range in luminance is (high - low) / 765 (negative where no pixel counts).
            if (!(static_cast<float>(high[k] - low[k]) > kSpeck * 765) || !candidate(i)) continue;
            if (const std::optional<SpeckRepair> repair = speck_repair(image, photo, x, y, usable))
                repairs[static_cast<size_t>(omp_get_thread_num())].push_back(*repair);
        }
    std::vector<size_t> again = apply_repairs(image, repairs);
    for (int pass = 0; pass < kSpeckPasses && !again.empty(); ++pass) {
        for (std::vector<SpeckRepair>& found : repairs) found.clear();
        for (size_t i : again) {
            const int x = static_cast<int>(i % static_cast<size_t>(W)), y = static_cast<int>(i / static_cast<size_t>(W));
            if (x < window.x0 || y < window.y0 || x >= window.x1 || y >= window.y1 || !candidate(i)) continue;
            if (const std::optional<SpeckRepair> repair = speck_repair(image, photo, x, y, usable)) repairs[0].push_back(*repair);
        }
        again = apply_repairs(image, repairs);
    }
}

}  // namespace

std::vector<char> mouth_pixels(const Model& model, const Eigen::VectorXd& shape, const PhotoCamera& camera, int width, int height) {
    const Raster raster = rasterize(shape, model.faces, camera, width, height);
    std::vector<char> out(raster.triangle.size(), 0);
    if (model.parts.empty()) return out;
    for (size_t i = 0; i < out.size(); ++i) {
        const int t = raster.triangle[i];
        if (t < 0) continue;
        const std::string& part = model.parts.names[static_cast<size_t>(model.parts.of_vertex[static_cast<size_t>(model.faces(0, t))])];
        out[i] = part == "mouth" || part == "teeth" || part == "gums";
    }
    // And the lips' inner edge beside them, two pixels wide, where teeth meet lips.
    return grow_mask(out, width, height, 2);
}

// What an edit of one fitted photo needs whatever the new expression: the photo's view of the
// fitted face, its occluders, the filled colours and the fitted face's raster.
struct PhotoEditor::State {
    const Model& model;
    Eigen::VectorXd fitted;
    PhotoCamera camera;
    Image photo;
    PhotoEditOptions options;
    PhotoView source;
    std::vector<char> occluders;
    FilledColours filled;
    const Raster& before = source.raster;  // the fitted face's
    int head_part = -1;
    std::vector<char> inside_mouth;  // per triangle: the mouth's inside, teeth or gums
    mutable ScratchPool pool;        // each edit's per-pixel buffers, reused by the next

    State(const Model& m, Eigen::VectorXd f, const PhotoCamera& c, Image p, const PhotoEditOptions& o)
        : model(m),
          fitted((check_inputs(m, f, p, "photo edit"), std::move(f))),
          camera(c),
          photo(std::move(p)),
          options(o),
          source(model, fitted, camera, photo, options.visibility, /*with_triangles=*/true),
          occluders(options.keep_occluders ? find_occluders_in(model, source, photo, kOccluderSpread, kOccluderDarkShare)
                                           : std::vector<char>()) {
        const Eigen::Index n = model.vertex_count();
        std::vector<char> seen(static_cast<size_t>(n));
        for (Eigen::Index v = 0; v < n; ++v)
            seen[static_cast<size_t>(v)] = source.vertex_seen(v) && !occluded(source.projected(0, v), source.projected(1, v));
        filled = fill_colours(model, source, photo, seen, camera_normals(fitted, model.faces, camera));
        if (model.parts.empty()) return;
        head_part = static_cast<int>(std::find(model.parts.names.begin(), model.parts.names.end(), "head") - model.parts.names.begin());
        // Per triangle, once: the edit asks at every pixel it covers.
        inside_mouth.resize(static_cast<size_t>(model.faces.cols()));
        for (Eigen::Index t = 0; t < model.faces.cols(); ++t) {
            const std::string& part = model.parts.names[static_cast<size_t>(part_of_triangle(static_cast<int>(t)))];
            inside_mouth[static_cast<size_t>(t)] = part == "mouth" || part == "teeth" || part == "gums";
        }
    }
    // Occluders' colours are never the face's.
    bool occluded(float x, float y) const { return occluded_at(occluders, photo, x, y); }
    // What stays on top of the edited face (`target`): whatever was in front of the face's skin,
    // and what was in front of the scalp or neck (a collar, hair) unless the edited face itself
    // now lies there (a dropped chin is in front of the collar). Empty when none are kept.
    std::vector<char> kept_occluders(const Raster& target) const {
        if (occluders.empty()) return {};
        std::vector<char> kept = pool.take_for_overwrite<char>(occluders.size());
#pragma omp parallel for schedule(static)
        for (size_t i = 0; i < occluders.size(); ++i) {
            const int t = target.triangle[i];
            const bool face_there = t >= 0 && part_of_triangle(t) != head_part;
            kept[i] = occluders[i] == kInFrontOfFace || (occluders[i] == kInFrontOfHead && !face_there);
        }
        return kept;
    }
    // Per vertex of the edited face: how far it moved (0..1, of options.moved_mm) and its filled
    // colour lit for the edited pose.
    void per_vertex(const Eigen::VectorXd& edited, std::vector<float>& moved, Eigen::Matrix3Xf& fallback) const {
        const Eigen::Index n = model.vertex_count();
        const Eigen::Matrix3Xf edited_normals = camera_normals(edited, model.faces, camera);
        moved.resize(static_cast<size_t>(n)), fallback.resize(3, n);
#pragma omp parallel for schedule(static)
        for (Eigen::Index v = 0; v < n; ++v) {
            moved[static_cast<size_t>(v)] = static_cast<float>(
                std::min(1.0, (edited.segment<3>(3 * v) - fitted.segment<3>(3 * v)).norm() / std::max(options.moved_mm, 1e-9)));
            fallback.col(v) = filled.at(v, edited_normals.col(v));
        }
    }
    int part_of_triangle(int t) const { return model.parts.empty() ? -1 : model.parts.of_vertex[static_cast<size_t>(model.faces(0, t))]; }
    bool is_inside_mouth(int t) const { return !inside_mouth.empty() && inside_mouth[static_cast<size_t>(t)]; }
};

namespace {

// Per triangle of the edited face, the affine maps from a pixel centre it covers to the same
// surface point's place at the fitted pose (photo x, y and depth) and to how far that point
// moved, taken about the triangle's first vertex (so that pixel coordinates in the thousands do
// not cancel in floats). The re-render reads them at every pixel, in place of three vertices'
// weights and positions.
struct TriangleMaps {
    Eigen::Vector2f origin;
    Eigen::Vector3f from, from_dx, from_dy;
    float moved = 0, moved_dx = 0, moved_dy = 0;
};

std::vector<TriangleMaps> triangle_maps(const Eigen::Matrix3Xf& projected, const Eigen::Matrix3Xf& source, const std::vector<float>& moved,
                                        const Eigen::Matrix3Xi& faces) {
    std::vector<TriangleMaps> maps(static_cast<size_t>(faces.cols()));
#pragma omp parallel for schedule(static)
    for (Eigen::Index t = 0; t < faces.cols(); ++t) {
        const Eigen::Vector3i f = faces.col(t);
        const Eigen::Vector3f a = projected.col(f[0]), b = projected.col(f[1]), c = projected.col(f[2]);
        const float area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
        TriangleMaps& m = maps[static_cast<size_t>(t)];
        m.origin = a.head<2>(), m.from = source.col(f[0]), m.moved = moved[static_cast<size_t>(f[0])];
        if (!(std::abs(area) > 1e-12f)) continue;  // covers no pixel (the rasteriser skips it)
        // The weights' steps along x and y (barycentric()'s derivatives); the first vertex's
        // weight is 1 at the origin.
        const Eigen::Vector3f dx(-(c.y() - b.y()) / area, -(a.y() - c.y()) / area, -(b.y() - a.y()) / area);
        const Eigen::Vector3f dy((c.x() - b.x()) / area, (a.x() - c.x()) / area, (b.x() - a.x()) / area);
        Eigen::Matrix3f corners;
        corners << source.col(f[0]), source.col(f[1]), source.col(f[2]);
        const Eigen::Vector3f moves(moved[static_cast<size_t>(f[0])], moved[static_cast<size_t>(f[1])], moved[static_cast<size_t>(f[2])]);
        m.from_dx = corners * dx, m.from_dy = corners * dy;
        m.moved_dx = moves.dot(dx), m.moved_dy = moves.dot(dy);
    }
    return maps;
}

// Where the fitted face moved off: it covered the pixel and moved there, the edited one does not
// (and no occluder stays on top there).
std::vector<char> uncovered_pixels(const Raster& before, const Raster& target, const Eigen::Matrix3Xi& faces,
                                   const std::vector<float>& moved, const std::vector<char>& occluder, ScratchPool& pool) {
    std::vector<char> uncovered = pool.take_for_overwrite<char>(before.triangle.size());
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < before.triangle.size(); ++i) {
        const int t = before.triangle[i];
        uncovered[i] = 0;
        if (t < 0 || target.triangle[i] >= 0) continue;
        const Eigen::Vector3f& w = before.weights[i];
        const float m = w[0] * moved[static_cast<size_t>(faces(0, t))] + w[1] * moved[static_cast<size_t>(faces(1, t))] +
                        w[2] * moved[static_cast<size_t>(faces(2, t))];
        uncovered[i] = m > 0.02f && (occluder.empty() || !occluder[i]);
    }
    return uncovered;
}

// Everything the edit may change: both faces' cover, grown by `margin` pixels (what the blends
// need); empty when neither face covers a pixel.
PixelWindow edit_window(const Raster& before, const Raster& target, int W, int H, int margin) {
    int x0 = W, y0 = H, x1 = 0, y1 = 0;
#pragma omp parallel for schedule(static) reduction(min : x0, y0) reduction(max : x1, y1)
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = pixel_index(x, y, W);
            if (target.triangle[i] < 0 && before.triangle[i] < 0) continue;
            x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x + 1), y1 = std::max(y1, y + 1);
        }
    if (x0 >= x1) return PixelWindow{};
    return {std::max(0, x0 - margin), std::max(0, y0 - margin), std::min(W, x1 + margin), std::min(H, y1 + margin)};
}

}  // namespace

PhotoEditor::PhotoEditor(const Model& model, Eigen::VectorXd fitted, const PhotoCamera& camera, Image photo,
                         const PhotoEditOptions& options)
    : state_(std::make_shared<const State>(model, std::move(fitted), camera, std::move(photo), options)) {}

const Image& PhotoEditor::photo() const { return state_->photo; }

PhotoRender PhotoEditor::render(const Eigen::VectorXd& edited) const {
    const State& s = *state_;
    const Model& model = s.model;
    check_inputs(model, edited, s.photo, "photo edit");
    const int W = s.photo.width, H = s.photo.height;
    std::vector<float> moved;
    Eigen::Matrix3Xf fallback;
    s.per_vertex(edited, moved, fallback);
    const Eigen::Matrix3Xf projected = project_vertices(edited, s.camera);
    Raster target = rasterize_projected(projected, model.faces, W, H, RasterKeeps::triangles, &s.pool);
    const std::vector<TriangleMaps> maps = triangle_maps(projected, s.source.projected, moved, model.faces);
    PhotoRender out;
    out.occluder = s.kept_occluders(target);
    // The scalp and neck never move over what lies around them (hair, a collar): where the edited
    // one reaches beyond the fitted face, or over an occluder, the photo stays.
    auto head_over_surroundings = [&](size_t i, int t) {
        return s.head_part >= 0 && s.part_of_triangle(t) == s.head_part &&
               (s.before.triangle[i] < 0 || (!s.occluders.empty() && s.occluders[i]));
    };
    // Every pixel of these is written below (in parallel, not cleared first).
    const size_t pixels = static_cast<size_t>(W) * static_cast<size_t>(H);
    out.image = Image{W, H, s.pool.take_for_overwrite<uint8_t>(4 * pixels)};
    out.moved = s.pool.take_for_overwrite<float>(pixels);
    out.inside_mouth = s.pool.take_for_overwrite<char>(pixels);
    // Rows as threads come free: the face covers some rows more than others.
#pragma omp parallel for schedule(dynamic, 8)
    for (size_t i0 = 0; i0 < target.triangle.size(); i0 += static_cast<size_t>(W))
        for (size_t i = i0; i < i0 + static_cast<size_t>(W); ++i) {
            const int t = target.triangle[i];
            auto keep_photo = [&] {  // the photo's pixel, not covered
                std::copy_n(&s.photo.rgba[4 * i], 3, &out.image.rgba[4 * i]);
                out.image.rgba[4 * i + 3] = 0, out.moved[i] = 0, out.inside_mouth[i] = 0;
            };
            if (t < 0 || head_over_surroundings(i, t)) {
                keep_photo();
                continue;
            }
            const Eigen::Vector3i f = model.faces.col(t);
            const int x = static_cast<int>(i - i0), y = static_cast<int>(i0 / static_cast<size_t>(W));
            const TriangleMaps& m = maps[static_cast<size_t>(t)];
            const float dx = static_cast<float>(x) - m.origin.x(), dy = static_cast<float>(y) - m.origin.y();
            // The same surface point at the fitted pose: where the photo showed it (the projective
            // texture coordinate), and whether it was in front there, tested at that very point.
            const Eigen::Vector3f from = m.from + dx * m.from_dx + dy * m.from_dy;
            const bool from_occluder = s.occluded(from.x(), from.y());
            // A pixel the fitted face did not cover, or an occluder's, reached by a point the photo
            // showed behind an occluder has no colour of the face to show: the photo stays. (Along
            // a silhouette that moves out by a fraction of a pixel over a collar, a filled colour
            // there drew a dashed line of skin on the shirt; a dropped chin's points were seen, and
            // still move, and a face's points under a hand still take their filled colours.)
            if (from_occluder && (s.before.triangle[i] < 0 || (!s.occluders.empty() && s.occluders[i]))) {
                keep_photo();
                continue;
            }
            out.inside_mouth[i] = s.is_inside_mouth(t);
            const bool seen_here =
                s.source.takes_photo[static_cast<size_t>(f[0])] && s.source.unoccluded(from.x(), from.y(), from.z()) && !from_occluder;
            Eigen::Vector3f colour;
            if (seen_here) {
                colour = sample(s.photo, from.x(), from.y());
            } else {
                const Eigen::Vector3f w = barycentric(projected.col(f[0]), projected.col(f[1]), projected.col(f[2]), x, y);
                colour = w[0] * fallback.col(f[0]) + w[1] * fallback.col(f[1]) + w[2] * fallback.col(f[2]);
            }
            for (int c = 0; c < 3; ++c) out.image.rgba[4 * i + static_cast<size_t>(c)] = to_byte(colour[c]);
            out.image.rgba[4 * i + 3] = 255;
            out.moved[i] = m.moved + dx * m.moved_dx + dy * m.moved_dy;
        }
    out.window = edit_window(s.before, target, W, H, 2 * std::max(0, s.options.feather_pixels) + 4);
    // The inside of the mouth keeps its own (small teeth in a dark mouth are not specks).
    repair_specks(
        out.image, s.photo, out.window, s.pool,
        [&](size_t i) { return target.triangle[i] >= 0 && out.moved[i] > 0.02f && !out.inside_mouth[i]; },
        // Occluders' pixels hold filled colours, not what the photo shows around a pixel.
        [&](size_t j) { return out.image.rgba[4 * j + 3] != 0 && (s.occluders.empty() || !s.occluders[j]); });
    out.uncovered = uncovered_pixels(s.before, target, model.faces, moved, out.occluder, s.pool);
    give_back(s.pool, target);
    return out;
}

Image PhotoEditor::edit(const Eigen::VectorXd& edited) const {
    Image out;
    edit(edited, out);
    return out;
}

void PhotoEditor::edit(const Eigen::VectorXd& edited, Image& out) const {
    const State& s = *state_;
    const Image& photo = s.photo;
    PhotoRender render = this->render(edited);
    if (s.options.gradient_blend) {
        gradient_blend(render, photo, s.pool, out);
    } else {
        out = alpha_blend(render, photo, s.options.feather_pixels);
    }
    // The occluders go back on top, as they were, before the specks are looked for, so that each
    // repair reads the neighbourhood the user sees (a pixel that matched a blended occluder may
    // stand out against the occluder's own colours).
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < render.occluder.size(); ++i)
        if (render.occluder[i]) std::copy_n(&photo.rgba[4 * i], 4, &out.rgba[4 * i]);
    repair_specks(
        out, photo, render.window, s.pool,
        [&](size_t i) {
            return !render.inside_mouth[i] && (render.occluder.empty() || !render.occluder[i]) &&
                   !std::equal(&photo.rgba[4 * i], &photo.rgba[4 * i] + 3, &out.rgba[4 * i]);
        },
        [](size_t) { return true; });
    s.pool.give(std::move(render.image.rgba)), s.pool.give(std::move(render.moved)), s.pool.give(std::move(render.occluder));
    s.pool.give(std::move(render.uncovered)), s.pool.give(std::move(render.inside_mouth));
}

PhotoRender render_with_photo(const Model& model, const Eigen::VectorXd& fitted, const Eigen::VectorXd& edited, const PhotoCamera& camera,
                              const Image& photo, const PhotoEditOptions& options) {
    return PhotoEditor(model, fitted, camera, photo, options).render(edited);
}

Image edit_photo(const Model& model, const Eigen::VectorXd& fitted, const Eigen::VectorXd& edited, const PhotoCamera& camera,
                 const Image& photo, const PhotoEditOptions& options) {
    return PhotoEditor(model, fitted, camera, photo, options).edit(edited);
}

double speckle_fraction(const Image& photo, const Image& edited, const std::vector<char>& ignored) {
    if (photo.width != edited.width || photo.height != edited.height ||
        (!ignored.empty() && ignored.size() != static_cast<size_t>(photo.width) * static_cast<size_t>(photo.height)))
        throw Error("speckle_fraction: the images (and the ignored pixels) differ in size");
    const int W = photo.width, H = photo.height;
    auto deviation = [](const Image& image, int x, int y) {
        const auto [own, middle] = against_neighbourhood(image, x, y, [](size_t) { return true; });
        return std::abs(own - middle);
    };
    long changed = 0, specks = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const size_t i = 4 * pixel_index(x, y, W);
            if (std::equal(&photo.rgba[i], &photo.rgba[i] + 3, &edited.rgba[i])) continue;
            if (!ignored.empty() && ignored[i / 4]) continue;
            ++changed;
            const float own = deviation(edited, x, y);
            specks += own > kSpeck && own > deviation(photo, x, y) + kSpeckOverPhoto;
        }
    return changed == 0 ? 0.0 : static_cast<double>(specks) / static_cast<double>(changed);
}

}  // namespace apathy
