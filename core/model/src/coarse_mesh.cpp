#include "apathy/coarse_mesh.hpp"

#include "apathy/error.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace apathy {

CoarseMesh cluster_vertices(const Eigen::VectorXd& positions, const Eigen::Matrix3Xi& faces, const std::vector<int>& part_of_vertex,
                            int cells_across) {
    const Eigen::Index n = positions.size() / 3;
    if (positions.size() != 3 * n || n == 0) throw InputError("cluster_vertices: positions are not 3N coordinates");
    if (!part_of_vertex.empty() && static_cast<Eigen::Index>(part_of_vertex.size()) != n)
        throw InputError("cluster_vertices: parts do not match the vertex count");
    if (cells_across < 1) throw InputError("cluster_vertices: cells_across must be at least 1");
    if (faces.size() > 0 && (faces.minCoeff() < 0 || faces.maxCoeff() >= n)) throw InputError("cluster_vertices: a face names no vertex");

    const Eigen::Map<const Eigen::Matrix3Xd> points(positions.data(), 3, n);
    const Eigen::Vector3d low = points.rowwise().minCoeff(), high = points.rowwise().maxCoeff();
    const double cell = std::max((high - low).maxCoeff() / cells_across, std::numeric_limits<double>::min());
    const long long side = cells_across + 1;  // a point on the high face falls in cell cells_across

    // Group: (part, cell) -> group number, in the order groups are first met.
    std::unordered_map<long long, int> group_of_key;
    std::vector<int> group(static_cast<size_t>(n));
    std::vector<Eigen::Vector3d> centroid;
    std::vector<int> members;
    for (Eigen::Index v = 0; v < n; ++v) {
        const Eigen::Vector3d c = ((points.col(v) - low) / cell).array().floor();
        const long long part = part_of_vertex.empty() ? 0 : part_of_vertex[static_cast<size_t>(v)];
        const long long key =
            ((part * side + static_cast<long long>(c.x())) * side + static_cast<long long>(c.y())) * side + static_cast<long long>(c.z());
        const auto [it, added] = group_of_key.emplace(key, static_cast<int>(centroid.size()));
        if (added) {
            centroid.emplace_back(Eigen::Vector3d::Zero());
            members.push_back(0);
        }
        group[static_cast<size_t>(v)] = it->second;
        centroid[static_cast<size_t>(it->second)] += points.col(v);
        ++members[static_cast<size_t>(it->second)];
    }
    for (size_t g = 0; g < centroid.size(); ++g) centroid[g] /= members[g];

    // Each group's vertex nearest its centroid.
    CoarseMesh coarse;
    coarse.kept.assign(centroid.size(), -1);
    std::vector<double> best(centroid.size(), std::numeric_limits<double>::infinity());
    for (Eigen::Index v = 0; v < n; ++v) {
        const size_t g = static_cast<size_t>(group[static_cast<size_t>(v)]);
        const double d = (points.col(v) - centroid[g]).squaredNorm();
        if (d < best[g]) best[g] = d, coarse.kept[g] = static_cast<int>(v);
    }

    std::vector<Eigen::Vector3i> kept_faces;
    for (Eigen::Index f = 0; f < faces.cols(); ++f) {
        const int a = group[static_cast<size_t>(faces(0, f))], b = group[static_cast<size_t>(faces(1, f))],
                  c = group[static_cast<size_t>(faces(2, f))];
        if (a == b || b == c || a == c) continue;
        // Moving the corners to their groups' vertices can turn a small triangle over; it keeps
        // the side the original faced, so front and back (and the shading) stay right.
        auto corner = [&](Eigen::Index v) { return points.col(v); };
        auto kept_corner = [&](int g) { return points.col(coarse.kept[static_cast<size_t>(g)]); };
        const Eigen::Vector3d before = (corner(faces(1, f)) - corner(faces(0, f))).cross(corner(faces(2, f)) - corner(faces(0, f)));
        const Eigen::Vector3d after = (kept_corner(b) - kept_corner(a)).cross(kept_corner(c) - kept_corner(a));
        if (before.dot(after) < 0)
            kept_faces.emplace_back(a, c, b);
        else
            kept_faces.emplace_back(a, b, c);
    }
    coarse.faces.resize(3, static_cast<Eigen::Index>(kept_faces.size()));
    for (size_t f = 0; f < kept_faces.size(); ++f) coarse.faces.col(static_cast<Eigen::Index>(f)) = kept_faces[f];
    return coarse;
}

}  // namespace apathy
