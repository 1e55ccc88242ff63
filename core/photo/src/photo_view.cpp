#include "photo_view.hpp"

#include "apathy/error.hpp"
#include "apathy/morph.hpp"

#include <cmath>
#include <limits>

namespace apathy::photo_detail {

Eigen::Matrix3Xf project_vertices(const Eigen::VectorXd& shape, const PhotoCamera& camera) {
    const Eigen::Index n = shape.size() / 3;
    Eigen::Matrix3Xf out(3, n);
#pragma omp parallel for schedule(static)
    for (Eigen::Index v = 0; v < n; ++v) {
        const Eigen::Vector3d x = shape.segment<3>(3 * v);
        const Eigen::Vector2d pixel = camera.project(x);
        // Depth towards the camera in pixels at the origin's depth: the pinhole's rays are not
        // parallel, but along each ray the order of the surfaces is that of q.z.
        out.col(v) << static_cast<float>(pixel.x()), static_cast<float>(pixel.y()),
            static_cast<float>(camera.scale * camera.rotation.row(2).dot(x));
    }
    return out;
}

std::vector<float> facing(const Eigen::VectorXd& shape, const Eigen::Matrix3Xi& faces, const PhotoCamera& camera) {
    Eigen::VectorXf normals;
    compute_vertex_normals(shape, faces, normals);
    const Eigen::Vector3d axis = camera.rotation.row(2).transpose();
    const Eigen::Vector3d eye = camera.rotation.transpose() * Eigen::Vector3d(0, 0, camera.distance);  // the pinhole's centre
    std::vector<float> out(static_cast<size_t>(normals.size() / 3));
    for (size_t v = 0; v < out.size(); ++v) {
        const Eigen::Index i = 3 * static_cast<Eigen::Index>(v);
        const Eigen::Vector3d towards = camera.perspective() ? Eigen::Vector3d((eye - shape.segment<3>(i)).normalized()) : axis;
        out[v] = std::abs(static_cast<float>(towards.dot(normals.segment<3>(i).cast<double>())));
    }
    return out;
}

namespace {

// The smallest front depth of each tile x tile block of a band's rows (-inf where a pixel is
// uncovered): a triangle no nearer than that anywhere over its blocks draws nothing there.
class BandDepthTiles {
public:
    static constexpr int kTile = 8;

    BandDepthTiles(const std::vector<float>& depth, int width, int row_begin, int row_end)
        : row_begin_(row_begin),
          columns_((width + kTile - 1) / kTile),
          least_(static_cast<size_t>(columns_) * static_cast<size_t>((row_end - row_begin + kTile - 1) / kTile),
                 std::numeric_limits<float>::infinity()) {
        for (int y = row_begin; y < row_end; ++y) {
            float* least = &least_[static_cast<size_t>((y - row_begin) / kTile) * static_cast<size_t>(columns_)];
            const float* row = &depth[pixel_index(0, y, width)];
            for (int x = 0; x < width; ++x) least[x / kTile] = std::min(least[x / kTile], row[x]);
        }
    }
    // Whether depth `nearest` loses the depth test at every pixel of columns [x0, x1] and rows
    // [y0, y1] (all inside the band).
    bool hides(int x0, int x1, int y0, int y1, float nearest) const {
        for (int ty = (y0 - row_begin_) / kTile; ty <= (y1 - row_begin_) / kTile; ++ty)
            for (int tx = x0 / kTile; tx <= x1 / kTile; ++tx)
                if (!(nearest <= least_[static_cast<size_t>(ty) * static_cast<size_t>(columns_) + static_cast<size_t>(tx)])) return false;
        return true;
    }

private:
    int row_begin_, columns_;
    std::vector<float> least_;
};

}  // namespace

// Two passes per band of rows: first the triangles that face the camera (clockwise on the
// screen, y down: a closed head's near side), then the rest, each skipped where the first pass's
// depths already hide all of its pixels (the back of the head, most of the time). The skip is
// exact, so the raster is that of one pass over every triangle but where two triangles tie in
// depth at a pixel (the first pass's keeps it).
Raster rasterize_projected(const Eigen::Matrix3Xf& p, const Eigen::Matrix3Xi& faces, int width, int height, RasterKeeps keeps,
                           ScratchPool* pool) {
    const bool triangles = keeps != RasterKeeps::depth, weights = keeps == RasterKeeps::triangles_and_weights;
    Raster r;
    r.width = width, r.height = height;
    const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
    // A pooled buffer is cleared by each band, its own rows (in parallel, and just before it scans
    // them), and its weights not at all: they are read only where a triangle is.
    auto buffer = [&](auto value) {
        return pool ? pool->take_for_overwrite<decltype(value)>(pixels) : std::vector<decltype(value)>(pixels, value);
    };
    if (triangles) r.triangle = buffer(-1);
    if (weights) r.weights = buffer(Eigen::Vector3f(Eigen::Vector3f::Zero()));
    r.depth = buffer(-std::numeric_limits<float>::infinity());
    // Each band of rows scans only the triangles that reach it (one pass sorts them out), in the
    // mesh's order, so that a tie in depth goes to the same triangle for any number of threads.
    const int bands = std::max(1, std::min(4 * omp_get_max_threads(), height));
    auto band_begin = [&](int band) { return height * band / bands; };
    auto band_of = [&](int row) {  // the band whose rows hold `row`
        int band = std::min(bands - 1, static_cast<int>(static_cast<long>(row) * bands / height));
        while (band > 0 && band_begin(band) > row) --band;
        while (band + 1 < bands && band_begin(band + 1) <= row) ++band;
        return band;
    };
    std::vector<std::vector<Eigen::Index>> facing_in(static_cast<size_t>(bands)), others_in(static_cast<size_t>(bands));
    for (Eigen::Index t = 0; t < faces.cols(); ++t) {
        const Eigen::Vector3f a = p.col(faces(0, t)), b = p.col(faces(1, t)), c = p.col(faces(2, t));
        // The rows of pixel centres it spans (scan_triangle's), clamped as floats first.
        const float top = std::ceil(std::clamp(std::min({a.y(), b.y(), c.y()}), -1.0f, static_cast<float>(height)));
        const float bottom = std::floor(std::clamp(std::max({a.y(), b.y(), c.y()}), -1.0f, static_cast<float>(height)));
        if (!(top <= bottom) || bottom < 0 || top > static_cast<float>(height - 1)) continue;  // none, NaN, or off the photo
        const bool facing = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x()) < 0;
        for (int band = band_of(std::max(0, static_cast<int>(top))); band <= band_of(std::min(height - 1, static_cast<int>(bottom)));
             ++band)
            (facing ? facing_in : others_in)[static_cast<size_t>(band)].push_back(t);
    }
#pragma omp parallel for schedule(dynamic, 1)
    for (int band = 0; band < bands; ++band) {
        const int row_begin = height * band / bands, row_end = height * (band + 1) / bands;
        const size_t begin = pixel_index(0, row_begin, width), end = pixel_index(0, row_end, width);
        std::fill(r.depth.begin() + static_cast<std::ptrdiff_t>(begin), r.depth.begin() + static_cast<std::ptrdiff_t>(end),
                  -std::numeric_limits<float>::infinity());
        if (triangles)
            std::fill(r.triangle.begin() + static_cast<std::ptrdiff_t>(begin), r.triangle.begin() + static_cast<std::ptrdiff_t>(end), -1);
        auto draw = [&](Eigen::Index t, const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c) {
            scan_triangle(a.head<2>(), b.head<2>(), c.head<2>(), width, row_begin, row_end, [&](int x, int y, const Eigen::Vector3f& w) {
                const size_t i = static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
                const float depth = w[0] * a.z() + w[1] * b.z() + w[2] * c.z();
                if (depth <= r.depth[i]) return;
                r.depth[i] = depth;
                if (triangles) r.triangle[i] = static_cast<int>(t);
                if (weights) r.weights[i] = w;
            });
        };
        for (const Eigen::Index t : facing_in[static_cast<size_t>(band)])
            draw(t, p.col(faces(0, t)), p.col(faces(1, t)), p.col(faces(2, t)));
        const BandDepthTiles tiles(r.depth, width, row_begin, row_end);
        for (const Eigen::Index t : others_in[static_cast<size_t>(band)]) {
            const Eigen::Vector3f a = p.col(faces(0, t)), b = p.col(faces(1, t)), c = p.col(faces(2, t));
            // Its pixel centres' box in the band (a point inside is no nearer than its nearest
            // corner), clamped as floats first.
            auto clamp_to = [](float v, int hi) { return std::clamp(v, 0.0f, static_cast<float>(hi)); };
            const int x0 = static_cast<int>(std::ceil(clamp_to(std::min({a.x(), b.x(), c.x()}), width - 1)));
            const int x1 = static_cast<int>(std::floor(clamp_to(std::max({a.x(), b.x(), c.x()}), width - 1)));
            const int y0 = std::max(row_begin, static_cast<int>(std::ceil(clamp_to(std::min({a.y(), b.y(), c.y()}), height - 1))));
            const int y1 = std::min(row_end - 1, static_cast<int>(std::floor(clamp_to(std::max({a.y(), b.y(), c.y()}), height - 1))));
            // Its nearest depth at any pixel: the weights may be a little below 0 at an edge, and
            // the depth is summed in floats, which the margin covers.
            const float nearest = std::max({a.z(), b.z(), c.z()}) + 1e-5f * (std::abs(a.z()) + std::abs(b.z()) + std::abs(c.z()));
            if (x0 <= x1 && y0 <= y1 && tiles.hides(x0, x1, y0, y1, nearest)) continue;
            draw(t, a, b, c);
        }
    }
    return r;
}

Eigen::Vector3f sample(const Image& photo, float x, float y) {
    if (!std::isfinite(x) || !std::isfinite(y)) return Eigen::Vector3f::Zero();
    x = std::clamp(x, 0.0f, static_cast<float>(photo.width - 1));
    y = std::clamp(y, 0.0f, static_cast<float>(photo.height - 1));
    const int x0 = static_cast<int>(x), y0 = static_cast<int>(y);
    const int x1 = std::min(x0 + 1, photo.width - 1), y1 = std::min(y0 + 1, photo.height - 1);
    const float fx = x - static_cast<float>(x0), fy = y - static_cast<float>(y0);
    auto pixel = [&](int px, int py) -> Eigen::Vector3f {  // a value: an Eigen expression would outlive its operand
        const uint8_t* q = &photo.rgba[(static_cast<size_t>(py) * static_cast<size_t>(photo.width) + static_cast<size_t>(px)) * 4];
        return Eigen::Vector3f(q[0], q[1], q[2]) / 255.0f;
    };
    return (1 - fy) * ((1 - fx) * pixel(x0, y0) + fx * pixel(x1, y0)) + fy * ((1 - fx) * pixel(x0, y1) + fx * pixel(x1, y1));
}

PhotoView::PhotoView(const Model& model, const Eigen::VectorXd& shape, const PhotoCamera& camera, const Image& photo,
                     const PhotoVisibility& v, bool with_triangles)
    : projected(project_vertices(shape, camera)),
      raster(rasterize_projected(projected, model.faces, photo.width, photo.height,
                                 with_triangles ? RasterKeeps::triangles_and_weights : RasterKeeps::depth)),
      facing(photo_detail::facing(shape, model.faces, camera)),
      takes_photo(static_cast<size_t>(model.vertex_count()), 1),
      tolerance(static_cast<float>(v.depth_tolerance_mm * camera.scale)),
      min_facing(static_cast<float>(std::sin(v.grazing_degrees * M_PI / 180))) {
    if (v.face_only && !model.parts.empty())
        for (size_t i = 0; i < takes_photo.size(); ++i)
            takes_photo[i] = model.parts.names[static_cast<size_t>(model.parts.of_vertex[i])] != "head";
    const int W = raster.width, H = raster.height;
    front_of_four.resize(raster.depth.size());
#pragma omp parallel for schedule(static)
    for (int y = 0; y < H; ++y) {
        const float* row = &raster.depth[pixel_index(0, y, W)];
        const float* below = &raster.depth[pixel_index(0, std::min(y + 1, H - 1), W)];
        float* out = &front_of_four[pixel_index(0, y, W)];
        for (int x = 0; x < W; ++x) {
            const int right = std::min(x + 1, W - 1);
            out[x] = std::min({row[x], row[right], below[x], below[right]});
        }
    }
}

void check_inputs(const Model& model, const Eigen::VectorXd& shape, const Image& photo, const char* what) {
    if (shape.size() != 3 * static_cast<Eigen::Index>(model.vertex_count()))
        throw Error(std::string(what) + ": shape does not match the model");
    if (photo.width <= 0 || photo.height <= 0) throw InputError(std::string(what) + ": the photo is empty");
    if (model.faces.cols() == 0) throw InputError(std::string(what) + ": the model has no triangles (a point set)");
}

}  // namespace apathy::photo_detail
