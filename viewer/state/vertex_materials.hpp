#pragma once
// Per-vertex material attributes for the renderer, from the model's parts and core's material
// table (apathy/materials.hpp). GL-free: the renderer uploads what this computes.
#include "apathy/dataset.hpp"
#include "apathy/materials.hpp"

#include <Eigen/Core>

namespace apathy::viewer {

/// 4 x N (albedo rgb, heat-map weight) and 2 x N (specular strength, shininess).
struct VertexMaterials {
    Eigen::Matrix4Xf albedo_heat;
    Eigen::Matrix2Xf specular;
};
VertexMaterials vertex_materials(const VertexParts& parts, int vertex_count);
/// Colours from a photo (3 x N, 0..1): no heat map, a faint highlight (the photo has its own light).
VertexMaterials photo_materials(const Eigen::Matrix3Xf& colours);

}  // namespace apathy::viewer
