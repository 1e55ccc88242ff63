#pragma once
// (Private to apathy::photo.) What the texture and the edit share: the mesh projected into the
// photo's pixels, a CPU rasteriser at the photo's own pixel centres, bilinear sampling, and what
// of the fitted face the photo shows.
#include "apathy/image.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/model.hpp"
#include "apathy/photo_texture.hpp"
#include "scratch_pool.hpp"

#include <omp.h>
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace apathy::photo_detail {

/// Whether vertex v belongs to the named part (false for a model without parts).
inline bool is_part(const Model& model, Eigen::Index v, const char* name) {
    return !model.parts.empty() && model.parts.names[static_cast<size_t>(model.parts.of_vertex[static_cast<size_t>(v)])] == name;
}

// A row-major image's pixel (x, y).
inline size_t pixel_index(int x, int y, int width) { return static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x); }

// `mask` (row-major, width x height) grown by `radius` pixels in every direction (a square), into
// `out`: nonzero wherever a nonzero pixel of `mask` lies within the square. An OR of shifted rows
// into `rows` (scratch), then of shifted columns, in parallel by rows; both are resized.
inline void grow_mask(const std::vector<char>& mask, int width, int height, int radius, std::vector<char>& rows, std::vector<char>& out) {
    rows.resize(mask.size()), out.resize(mask.size());
#pragma omp parallel for schedule(static)
    for (int y = 0; y < height; ++y) {
        const char* from = &mask[pixel_index(0, y, width)];
        char* to = &rows[pixel_index(0, y, width)];
        std::copy_n(from, width, to);
        for (int d = 1; d <= radius; ++d) {
            for (int x = d; x < width; ++x) to[x] |= from[x - d];
            for (int x = 0; x + d < width; ++x) to[x] |= from[x + d];
        }
    }
#pragma omp parallel for schedule(static)
    for (int y = 0; y < height; ++y) {
        char* to = &out[pixel_index(0, y, width)];
        std::copy_n(&rows[pixel_index(0, y, width)], width, to);
        for (int ny = std::max(0, y - radius); ny <= std::min(height - 1, y + radius); ++ny) {
            const char* from = &rows[pixel_index(0, ny, width)];
            for (int x = 0; x < width; ++x) to[x] |= from[x];
        }
    }
}
inline std::vector<char> grow_mask(const std::vector<char>& mask, int width, int height, int radius) {
    std::vector<char> rows, out;
    grow_mask(mask, width, height, radius, rows, out);
    return out;
}

// Every vertex in the photo's pixels: x right, y down, depth towards the camera (all in pixels).
Eigen::Matrix3Xf project_vertices(const Eigen::VectorXd& shape, const PhotoCamera& camera);
// How steeply each vertex's surface faces the camera: |n . view axis|, 0 edge-on, 1 head-on.
std::vector<float> facing(const Eigen::VectorXd& shape, const Eigen::Matrix3Xi& faces, const PhotoCamera& camera);

// Calls visit(x, y, weights) for every integer point (pixel centre) inside the 2D triangle, on
// rows [row_begin, row_end) of a width x height grid. Threads that scan disjoint rows write
// disjoint pixels, so the result is the same for any number of them.
template <class Visit>
void scan_triangle(const Eigen::Vector2f& a, const Eigen::Vector2f& b, const Eigen::Vector2f& c, int width, int row_begin, int row_end,
                   Visit&& visit) {
    const float area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (!(std::abs(area) > 1e-12f)) return;
    const float top = std::min({a.y(), b.y(), c.y()}), bottom = std::max({a.y(), b.y(), c.y()});
    if (bottom < static_cast<float>(row_begin) || top > static_cast<float>(row_end)) return;
    // Bounds clamped as floats first: a far-out vertex must not overflow the conversion to int.
    auto clamp_to = [](float v, int hi) { return std::clamp(v, -1.0f, static_cast<float>(hi) + 1.0f); };
    const float left = std::min({a.x(), b.x(), c.x()}), right = std::max({a.x(), b.x(), c.x()});
    if (!(left <= right) || !(top <= bottom)) return;  // NaN
    const int x0 = std::max(0, static_cast<int>(std::ceil(clamp_to(left, width))));
    const int x1 = std::min(width - 1, static_cast<int>(std::floor(clamp_to(right, width))));
    const int y0 = std::max(row_begin, static_cast<int>(std::ceil(clamp_to(top, row_end))));
    const int y1 = std::min(row_end - 1, static_cast<int>(std::floor(clamp_to(bottom, row_end))));
    // The weights are affine in x, w(x0 + k) = w(x0) + k dw along a row; each row visits only the
    // span where all three may be >= 0, found from those lines with a margin in the weights ten
    // times their rounding (so no pixel the test below takes is left out), which spares the
    // bounding box's empty corners the test a pixel inside it fails.
    const float inverse = 1 / area;
    const float dwa = -(c.y() - b.y()) * inverse, dwb = -(a.y() - c.y()) * inverse, dwc = -dwa - dwb;
    constexpr float kInside = -1e-6f, kSpan = kInside - 1e-5f;
    for (int y = y0; y <= y1; ++y) {
        const float px = static_cast<float>(x0), py = static_cast<float>(y);
        const float wa0 = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) * inverse;
        const float wb0 = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) * inverse;
        float first = 0, last = static_cast<float>(x1 - x0);
        for (const auto& [w0, dw] : {std::pair{wa0, dwa}, std::pair{wb0, dwb}, std::pair{1 - wa0 - wb0, dwc}}) {
            if (dw > 0)
                first = std::max(first, (kSpan - w0) / dw);
            else if (dw < 0)
                last = std::min(last, (kSpan - w0) / dw);
            else if (w0 < kInside)
                last = -1;
        }
        if (!(first <= last)) continue;
        for (int k = static_cast<int>(std::ceil(first)), end = static_cast<int>(std::floor(last)); k <= end; ++k) {
            const float wa = wa0 + static_cast<float>(k) * dwa, wb = wb0 + static_cast<float>(k) * dwb, wc = 1 - wa - wb;
            if (wa < kInside || wb < kInside || wc < kInside) continue;
            visit(x0 + k, y, Eigen::Vector3f(wa, wb, wc));
        }
    }
}

// Runs work(row_begin, row_end) on bands of rows, four per thread, taken as threads come free
// (a face is rarely spread evenly over its rows).
template <class Work>
void for_row_bands(int height, Work&& work) {
    const int bands = std::max(1, std::min(4 * omp_get_max_threads(), height));
#pragma omp parallel for schedule(dynamic, 1)
    for (int band = 0; band < bands; ++band) work(height * band / bands, height * (band + 1) / bands);
}

// What a raster keeps per pixel beyond the front depth: the visibility tests need the depth
// alone, and the triangle and weight buffers (4 of every 5 bytes) would cost more in fresh pages
// than the scan; the edit's re-render needs the triangle and finds its weights where it reads it.
enum class RasterKeeps { depth, triangles, triangles_and_weights };
// Its buffers come from `pool` when there is one (give_back returns them).
Raster rasterize_projected(const Eigen::Matrix3Xf& p, const Eigen::Matrix3Xi& faces, int width, int height,
                           RasterKeeps keeps = RasterKeeps::triangles_and_weights, ScratchPool* pool = nullptr);
// The barycentric weights of pixel centre (x, y) in triangle abc (the first two coordinates).
inline Eigen::Vector3f barycentric(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c, int x, int y) {
    const float px = static_cast<float>(x), py = static_cast<float>(y);
    const float inverse = 1 / ((b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()));
    const float wa = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) * inverse;
    const float wb = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) * inverse;
    return {wa, wb, 1 - wa - wb};
}
inline void give_back(ScratchPool& pool, Raster& raster) {
    pool.give(std::move(raster.triangle)), pool.give(std::move(raster.weights)), pool.give(std::move(raster.depth));
}

// Bilinear, pixel centres at integers; 0..1.
Eigen::Vector3f sample(const Image& photo, float x, float y);

// What the photo shows of the shape, per vertex and per point on a triangle.
struct PhotoView {
    Eigen::Matrix3Xf projected;
    Raster raster;
    std::vector<float> facing;
    std::vector<char> takes_photo;  // per vertex: may take the photo's colour (the face, or all)
    float tolerance = 0, min_facing = 0;
    // Per pixel (x, y): the least front depth of it and the pixels right of and below it (the
    // four centres round a point in that cell), found once for unoccluded's every call.
    std::vector<float> front_of_four;

    /// `with_triangles`: the raster keeps each pixel's triangle and weights too (for the occluders
    /// and the edit, which need them), not the depth alone.
    PhotoView(const Model& model, const Eigen::VectorXd& shape, const PhotoCamera& camera, const Image& photo, const PhotoVisibility& v,
              bool with_triangles = false);

    // A point at (x, y) with depth d is seen unless a surface lies in front of it at all four
    // pixel centres around it: one pixel's front alone would hide points on every silhouette,
    // where the neighbouring pixel already shows the nearer side.
    bool unoccluded(float x, float y, float depth) const {
        if (!(x >= -0.5f && y >= -0.5f && x <= raster.width - 0.5f && y <= raster.height - 0.5f)) return false;
        const int x0 = std::clamp(static_cast<int>(x), 0, raster.width - 1), y0 = std::clamp(static_cast<int>(y), 0, raster.height - 1);
        return depth >= front_of_four[pixel_index(x0, y0, raster.width)] - tolerance;
    }
    bool vertex_seen(Eigen::Index v) const {
        return takes_photo[static_cast<size_t>(v)] && facing[static_cast<size_t>(v)] >= min_facing &&
               unoccluded(projected(0, v), projected(1, v), projected(2, v));
    }
};

// +0.5 and truncation round the clamped, non-negative value to nearest (what the baselines hold).
inline uint8_t to_byte(float v) {
    return static_cast<uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);  // NOLINT(bugprone-incorrect-roundings)
}

// find_occluders on a view whose raster has its triangles.
std::vector<char> find_occluders_in(const Model& model, const PhotoView& view, const Image& photo, double spread, double dark_share);

// Whether the photo's pixel nearest (x, y) is an occluder (find_occluders; empty: none is).
inline bool occluded_at(const std::vector<char>& occluder, const Image& photo, float x, float y) {
    if (occluder.empty() || !std::isfinite(x) || !std::isfinite(y)) return false;
    // Rounded to nearest after clamping (a float first: a point far off must not overflow the
    // conversion), without lround's call into libm at every pixel of an edit.
    auto nearest = [](float v, int size) { return static_cast<int>(std::floor(std::clamp(v, 0.0f, static_cast<float>(size - 1)) + 0.5f)); };
    const int px = nearest(x, photo.width), py = nearest(y, photo.height);
    return occluder[static_cast<size_t>(py) * static_cast<size_t>(photo.width) + static_cast<size_t>(px)] != 0;
}

void check_inputs(const Model& model, const Eigen::VectorXd& shape, const Image& photo, const char* what);

}  // namespace apathy::photo_detail
