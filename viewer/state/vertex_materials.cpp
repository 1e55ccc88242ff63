#include "vertex_materials.hpp"

#include <vector>

namespace apathy::viewer {

VertexMaterials vertex_materials(const VertexParts& parts, int vertex_count) {
    VertexMaterials out;
    out.albedo_heat.resize(4, vertex_count);
    out.specular.resize(2, vertex_count);
    std::vector<Material> by_part;
    for (const std::string& name : parts.names) by_part.push_back(material_of_part(name));
    const Material skin = material_of_part("skin");
    for (int v = 0; v < vertex_count; ++v) {
        const bool known = !parts.empty() && static_cast<size_t>(v) < parts.of_vertex.size();
        const Material& m = known ? by_part[static_cast<size_t>(parts.of_vertex[static_cast<size_t>(v)])] : skin;
        out.albedo_heat.col(v) << m.red, m.green, m.blue, m.shows_heat ? 1.0f : 0.0f;
        out.specular.col(v) << m.specular, m.shininess;
    }
    return out;
}

VertexMaterials photo_materials(const Eigen::Matrix3Xf& colours) {
    VertexMaterials out;
    out.albedo_heat.resize(4, colours.cols());
    out.albedo_heat.topRows(3) = colours;
    out.albedo_heat.row(3).setZero();
    out.specular.resize(2, colours.cols());
    out.specular.row(0).setConstant(0.05f);
    out.specular.row(1).setConstant(30.0f);
    return out;
}

}  // namespace apathy::viewer
