#pragma once
// Per-part materials: every part of the head (skin, lips, sclera, iris, pupil, teeth, gums, the
// mouth and eye sockets) its own colour and shine, so eyes read as eyes and an open mouth shows
// teeth in a dark mouth. GL-free: the renderer uploads what this computes.
#include "apathy/dataset.hpp"

#include <Eigen/Core>
#include <string>

namespace apathy::viewer {

struct Material {
    float red = 0.86f, green = 0.70f, blue = 0.60f;  ///< albedo (linear-ish, before the shader's gamma)
    float specular = 0.18f;                          ///< strength of the highlight
    float shininess = 40.0f;                         ///< Blinn-Phong exponent
    bool shows_heat = true;                          ///< the heat map colours it (skin and lips only)
};

/// The material of a named part; unknown names (and datasets without parts) get skin.
Material material_of_part(const std::string& part);

/// Per-vertex material attributes for the renderer: 4 x N (albedo rgb, heat-map weight) and
/// 2 x N (specular strength, shininess).
struct VertexMaterials {
    Eigen::Matrix4Xf albedo_heat;
    Eigen::Matrix2Xf specular;
};
VertexMaterials vertex_materials(const VertexParts& parts, int vertex_count);

}  // namespace apathy::viewer
