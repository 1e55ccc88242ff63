#include "photo_view.hpp"

#include "apathy/error.hpp"
#include "apathy/morph.hpp"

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
    std::vector<std::vector<Eigen::Index>> reaching(static_cast<size_t>(bands));
    for (Eigen::Index t = 0; t < faces.cols(); ++t) {
        const float ya = p(1, faces(0, t)), yb = p(1, faces(1, t)), yc = p(1, faces(2, t));
        // The rows of pixel centres it spans (scan_triangle's), clamped as floats first.
        const float top = std::ceil(std::clamp(std::min({ya, yb, yc}), -1.0f, static_cast<float>(height)));
        const float bottom = std::floor(std::clamp(std::max({ya, yb, yc}), -1.0f, static_cast<float>(height)));
        if (!(top <= bottom) || bottom < 0 || top > static_cast<float>(height - 1)) continue;  // none, NaN, or off the photo
        for (int band = band_of(std::max(0, static_cast<int>(top))); band <= band_of(std::min(height - 1, static_cast<int>(bottom)));
             ++band)
            reaching[static_cast<size_t>(band)].push_back(t);
    }
#pragma omp parallel for schedule(dynamic, 1)
    for (int band = 0; band < bands; ++band) {
        const int row_begin = height * band / bands, row_end = height * (band + 1) / bands;
        const size_t begin = pixel_index(0, row_begin, width), end = pixel_index(0, row_end, width);
        std::fill(r.depth.begin() + static_cast<std::ptrdiff_t>(begin), r.depth.begin() + static_cast<std::ptrdiff_t>(end),
                  -std::numeric_limits<float>::infinity());
        if (triangles)
            std::fill(r.triangle.begin() + static_cast<std::ptrdiff_t>(begin), r.triangle.begin() + static_cast<std::ptrdiff_t>(end), -1);
        for (const Eigen::Index t : reaching[static_cast<size_t>(band)]) {
            const Eigen::Vector3f a = p.col(faces(0, t)), b = p.col(faces(1, t)), c = p.col(faces(2, t));
            scan_triangle(a.head<2>(), b.head<2>(), c.head<2>(), width, row_begin, row_end, [&](int x, int y, const Eigen::Vector3f& w) {
                const size_t i = static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
                const float depth = w[0] * a.z() + w[1] * b.z() + w[2] * c.z();
                if (depth <= r.depth[i]) return;
                r.depth[i] = depth;
                if (triangles) r.triangle[i] = static_cast<int>(t);
                if (weights) r.weights[i] = w;
            });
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
}

bool PhotoView::unoccluded(float x, float y, float depth) const {
    if (!(x >= -0.5f && y >= -0.5f && x <= raster.width - 0.5f && y <= raster.height - 0.5f)) return false;
    const int x0 = std::clamp(static_cast<int>(x), 0, raster.width - 1), y0 = std::clamp(static_cast<int>(y), 0, raster.height - 1);
    const int x1 = std::min(x0 + 1, raster.width - 1), y1 = std::min(y0 + 1, raster.height - 1);
    float front = std::numeric_limits<float>::infinity();
    for (int py : {y0, y1})
        for (int px : {x0, x1})
            front = std::min(front, raster.depth[static_cast<size_t>(py) * static_cast<size_t>(raster.width) + static_cast<size_t>(px)]);
    return depth >= front - tolerance;
}
void check_inputs(const Model& model, const Eigen::VectorXd& shape, const Image& photo, const char* what) {
    if (shape.size() != 3 * static_cast<Eigen::Index>(model.vertex_count()))
        throw Error(std::string(what) + ": shape does not match the model");
    if (photo.width <= 0 || photo.height <= 0) throw InputError(std::string(what) + ": the photo is empty");
    if (model.faces.cols() == 0) throw InputError(std::string(what) + ": the model has no triangles (a point set)");
}

}  // namespace apathy::photo_detail
