// The landmark fit drawn over its photo (`apathy fit-landmarks --overlay`).
#include "apathy/landmark_fit.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <utility>
#include <vector>

namespace apathy {

Figure landmark_fit_overlay(const Model& m, const LandmarkFit& fit, const Eigen::Matrix2Xd& points, int width, int height) {
    Figure f(width, height);
    const Eigen::VectorXd shape = m.synthesize(fit.shape.u2, fit.shape.u3);
    auto vertex = [&](int v) { return Eigen::Vector3d(shape.segment<3>(3 * static_cast<Eigen::Index>(v))); };
    const double dot = std::max(1.0, std::min(width, height) / 240.0);
    const Colour mesh{255, 255, 255, 70};
    std::vector<std::pair<int, int>> edges;
    for (Eigen::Index t = 0; t < m.faces.cols(); ++t) {
        const Eigen::Vector3d a = vertex(m.faces(0, t)), b = vertex(m.faces(1, t)), c = vertex(m.faces(2, t));
        if (!fit.camera.faces_camera(a, (b - a).cross(c - a))) continue;
        for (int e = 0; e < 3; ++e) {
            const int i = m.faces(e, t), j = m.faces((e + 1) % 3, t);
            edges.push_back({std::min(i, j), std::max(i, j)});
        }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    for (const auto& [i, j] : edges) {
        const Eigen::Vector2d a = fit.camera.project(vertex(i)), b = fit.camera.project(vertex(j));
        f.line(a.x(), a.y(), b.x(), b.y(), mesh, 0.6);
    }
    if (m.faces.cols() == 0)  // a point set: its points
        for (int v = 0; v < m.vertex_count(); ++v) {
            const Eigen::Vector2d p = fit.camera.project(vertex(v));
            f.circle(p.x(), p.y(), 0.8, mesh);
        }
    for (Eigen::Index i = 0; i < points.cols(); ++i) f.circle(points(0, i), points(1, i), 1.6 * dot, {40, 220, 60});
    for (size_t i = 0; i < fit.vertices.size(); ++i) {  // the fitted points: each vertex plus its offset
        const Eigen::Vector3d offset = i < fit.point_offsets.size() ? fit.point_offsets[i] : Eigen::Vector3d::Zero();
        const Eigen::Vector2d p = fit.camera.project(vertex(fit.vertices[i]) + offset);
        f.circle(p.x(), p.y(), 1.0 * dot, {230, 30, 30});
    }
    return f;
}

}  // namespace apathy
