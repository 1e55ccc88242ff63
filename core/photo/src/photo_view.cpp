#include "photo_view.hpp"

#include "apathy/error.hpp"
#include "apathy/morph.hpp"

#include <limits>

namespace apathy::photo_detail {

Eigen::Matrix3Xf project_vertices(const Eigen::VectorXd& shape, const PhotoCamera& camera) {
    const Eigen::Index n = shape.size() / 3;
    Eigen::Matrix3Xf out(3, n);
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

Raster rasterize_projected(const Eigen::Matrix3Xf& p, const Eigen::Matrix3Xi& faces, int width, int height, bool depth_only) {
    Raster r;
    r.width = width, r.height = height;
    const size_t pixels = static_cast<size_t>(width) * static_cast<size_t>(height);
    if (!depth_only) {
        r.triangle.assign(pixels, -1);
        r.weights.assign(pixels, Eigen::Vector3f::Zero());
    }
    r.depth.assign(pixels, -std::numeric_limits<float>::infinity());
    for_row_bands(height, [&](int row_begin, int row_end) {
        for (Eigen::Index t = 0; t < faces.cols(); ++t) {
            const Eigen::Vector3f a = p.col(faces(0, t)), b = p.col(faces(1, t)), c = p.col(faces(2, t));
            scan_triangle(a.head<2>(), b.head<2>(), c.head<2>(), width, row_begin, row_end, [&](int x, int y, const Eigen::Vector3f& w) {
                const size_t i = static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x);
                const float depth = w[0] * a.z() + w[1] * b.z() + w[2] * c.z();
                if (depth <= r.depth[i]) return;
                r.depth[i] = depth;
                if (!depth_only) r.triangle[i] = static_cast<int>(t), r.weights[i] = w;
            });
        }
    });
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
      raster(rasterize_projected(projected, model.faces, photo.width, photo.height, /*depth_only=*/!with_triangles)),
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
