#pragma once
// A coarser copy of a triangle mesh for small pictures (the viewer's person thumbnails): far
// fewer triangles for a software rasteriser, the same silhouette at 64 pixels.
#include <Eigen/Core>

#include <vector>

namespace apathy {

struct CoarseMesh {
    std::vector<int> kept;   ///< the original index of each kept vertex
    Eigen::Matrix3Xi faces;  ///< triangles over the kept vertices (indices into `kept`)
};

/// Vertex clustering: the vertices are grouped by the cube of a grid they fall in (`cells_across`
/// cubes along the longest side of the bounding box) and by their part (`part_of_vertex`, may be
/// empty), so the eyes and lips never merge with the skin. Each group keeps the vertex nearest
/// its centroid, a real vertex, so that any shape of the model gives the coarse mesh's positions
/// by picking rows. A triangle is kept when its corners fall in three different groups, and
/// faces the side it faced.
CoarseMesh cluster_vertices(const Eigen::VectorXd& positions, const Eigen::Matrix3Xi& faces, const std::vector<int>& part_of_vertex,
                            int cells_across);

}  // namespace apathy
