// glTF 2.0 binary writer for a person's blendshapes. Written by hand with nlohmann::json: a .glb
// is a 12-byte header, a JSON chunk and a binary chunk, and owning the layout keeps every
// accessor's min/max equal to the float32 data (the validator checks it bit for bit).
#include "apathy/gltf_export.hpp"

#include "apathy/error.hpp"
#include "apathy/materials.hpp"
#include "apathy/morph.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>

namespace apathy {

namespace {

using json = nlohmann::json;

// glTF constants (glTF 2.0 specification, 5.1 and 5.11).
constexpr int kFloat = 5126, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;

/// The binary chunk and the JSON arrays that describe it, built up one attribute at a time.
class GlbBuilder {
public:
    json buffer_views = json::array(), accessors = json::array();
    std::string bin;

    /// A VEC3 float accessor over `values` (3 per vertex); with_bounds adds min/max (POSITION).
    int add_vec3(const std::vector<float>& values, bool with_bounds) {
        const int view = add_view(values.data(), values.size() * sizeof(float), kArrayBuffer);
        json accessor = {{"bufferView", view}, {"componentType", kFloat}, {"count", values.size() / 3}, {"type", "VEC3"}};
        if (with_bounds) {
            float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
            for (size_t i = 0; i < values.size(); ++i) {
                lo[i % 3] = std::min(lo[i % 3], values[i]);
                hi[i % 3] = std::max(hi[i % 3], values[i]);
            }
            accessor["min"] = {lo[0], lo[1], lo[2]};
            accessor["max"] = {hi[0], hi[1], hi[2]};
        }
        accessors.push_back(accessor);
        return static_cast<int>(accessors.size()) - 1;
    }

    int add_indices(const Eigen::Matrix3Xi& faces) {
        std::vector<uint32_t> indices(static_cast<size_t>(faces.size()));
        for (Eigen::Index i = 0; i < faces.size(); ++i) indices[static_cast<size_t>(i)] = static_cast<uint32_t>(faces.data()[i]);
        const int view = add_view(indices.data(), indices.size() * sizeof(uint32_t), kElementArrayBuffer);
        accessors.push_back({{"bufferView", view}, {"componentType", kUnsignedInt}, {"count", indices.size()}, {"type", "SCALAR"}});
        return static_cast<int>(accessors.size()) - 1;
    }

private:
    int add_view(const void* data, size_t bytes, int target) {
        const size_t offset = bin.size();  // every view starts 4-aligned: all data are 4-byte values
        bin.append(static_cast<const char*>(data), bytes);
        buffer_views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}, {"target", target}});
        return static_cast<int>(buffer_views.size()) - 1;
    }
};

std::vector<float> to_floats(const Eigen::VectorXd& v) {
    std::vector<float> out(static_cast<size_t>(v.size()));
    for (Eigen::Index i = 0; i < v.size(); ++i) out[static_cast<size_t>(i)] = static_cast<float>(v[i]);
    return out;
}

/// Unit normals; a vertex of no triangle (zero normal) gets +z, since glTF requires unit length.
Eigen::VectorXf unit_normals(const Eigen::VectorXd& shape, const Eigen::Matrix3Xi& faces) {
    Eigen::VectorXf normals;
    compute_vertex_normals(shape, faces, normals);
    for (Eigen::Index v = 0; v < normals.size() / 3; ++v)
        if (normals.segment<3>(3 * v).squaredNorm() < 0.5f) normals.segment<3>(3 * v) = Eigen::Vector3f(0, 0, 1);
    return normals;
}

std::vector<float> float_vector(const Eigen::VectorXf& v) { return std::vector<float>(v.data(), v.data() + v.size()); }

void append_chunk(std::string& out, const std::string& data, uint32_t type, char pad) {
    std::string chunk = data;
    chunk.append((4 - chunk.size() % 4) % 4, pad);
    const uint32_t header[2] = {static_cast<uint32_t>(chunk.size()), type};
    out.append(reinterpret_cast<const char*>(header), sizeof header);
    out += chunk;
}

}  // namespace

Blendshapes make_blendshapes(const Model& model, const Eigen::VectorXd& u2, const BlendshapeOptions& options) {
    if (!model.star().available) throw InputError("this model has no emotion levels, so no emotion lines to make blendshapes of");
    if (options.axes && model.pursuit().axes.size() == 0) throw InputError("this model has no apathy-centred axes (--axes)");
    Blendshapes shapes;
    shapes.name = options.name.empty() ? "apathy face" : options.name;
    const Eigen::VectorXd& apathy = model.star().apathy;
    shapes.base = model.synthesize(u2, apathy);
    for (int k = 0; k < static_cast<int>(model.star().lines.size()); ++k) {
        const EmotionLine& line = model.star().lines[static_cast<size_t>(k)];
        const int top = line.levels.back();
        const double top_position = model.star().position_at(k, top);
        shapes.target_names.push_back(line.emotion);
        shapes.targets.push_back(model.synthesize(u2, model.star().point(k, top)) - shapes.base);
        std::vector<std::pair<int, double>> weights;
        for (int level : line.levels) weights.push_back({level, model.star().position_at(k, level) / top_position});
        shapes.level_weights.push_back(weights);
    }
    if (options.axes)
        for (Eigen::Index j = 0; j < model.pursuit().axes.cols(); ++j) {
            shapes.target_names.push_back("axis_" + std::to_string(j + 1));
            shapes.targets.push_back(model.synthesize(u2, apathy + model.pursuit().axes.col(j)) - shapes.base);
        }
    return shapes;
}

std::string glb_bytes(const Model& model, const Blendshapes& shapes) {
    if (model.faces.cols() == 0) throw InputError("this model has no triangles (a point set): glTF needs a mesh");
    GlbBuilder glb;
    const Eigen::VectorXf base_normals = unit_normals(shapes.base, model.faces);
    json attributes = {{"POSITION", glb.add_vec3(to_floats(shapes.base), true)},
                       {"NORMAL", glb.add_vec3(float_vector(base_normals), false)}};
    if (!model.parts.empty()) {
        std::vector<float> colours;
        colours.reserve(static_cast<size_t>(model.vertex_count()) * 3);
        for (int part : model.parts.of_vertex) {
            const Material m = material_of_part(model.parts.names[static_cast<size_t>(part)]);
            colours.insert(colours.end(), {m.red, m.green, m.blue});
        }
        attributes["COLOR_0"] = glb.add_vec3(colours, false);
    }
    const int indices = glb.add_indices(model.faces);

    json targets = json::array();
    for (const Eigen::VectorXd& target : shapes.targets) {
        // The normal displacement is exact at weight 1 (the normals there minus the base's);
        // renderers interpolate it linearly, as they do every morph target.
        const Eigen::VectorXf normal_delta = unit_normals(shapes.base + target, model.faces) - base_normals;
        targets.push_back(
            {{"POSITION", glb.add_vec3(to_floats(target), true)}, {"NORMAL", glb.add_vec3(float_vector(normal_delta), false)}});
    }

    json level_weights = json::object();
    for (size_t k = 0; k < shapes.level_weights.size(); ++k) {
        json levels = json::object();
        for (auto [level, weight] : shapes.level_weights[k]) levels[std::to_string(level)] = weight;
        level_weights[shapes.target_names[k]] = levels;
    }
    json landmarks = json::object();
    for (const auto& [set, vertices] : model.landmarks) landmarks[set] = vertices;

    json primitive = {{"attributes", attributes}, {"indices", indices}, {"material", 0}, {"mode", kTriangles}};
    if (!targets.empty()) primitive["targets"] = targets;
    json mesh = {{"name", shapes.name}, {"primitives", json::array({primitive})}};
    mesh["extras"] = {
        {"targetNames", shapes.target_names},
        {"apathy",
         {{"units", "millimetres; the node's scale of 0.001 gives metres"}, {"levelWeights", level_weights}, {"landmarks", landmarks}}}};
    if (!targets.empty()) mesh["weights"] = std::vector<double>(shapes.targets.size(), 0.0);

    json material = {{"name", "head"},
                     {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 1}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.6}}}};
    json document = {
        {"asset", {{"version", "2.0"}, {"generator", "apathy"}}},
        {"scene", 0},
        {"scenes", json::array({{{"nodes", {0}}}})},
        {"nodes", json::array({{{"name", shapes.name}, {"mesh", 0}, {"scale", {0.001, 0.001, 0.001}}}})},
        {"meshes", json::array({mesh})},
        {"materials", json::array({material})},
        {"accessors", glb.accessors},
        {"bufferViews", glb.buffer_views},
        {"buffers", json::array({{{"byteLength", glb.bin.size()}}})},
    };

    std::string chunks;
    append_chunk(chunks, document.dump(), 0x4E4F534Au /* JSON */, ' ');
    append_chunk(chunks, glb.bin, 0x004E4942u /* BIN */, '\0');
    const uint32_t header[3] = {0x46546C67u /* glTF */, 2, static_cast<uint32_t>(12 + chunks.size())};
    std::string out(reinterpret_cast<const char*>(header), sizeof header);
    return out + chunks;
}

void write_glb(const std::string& path, const Model& model, const Blendshapes& shapes, Existing existing) {
    write_file_atomically(path, glb_bytes(model, shapes), existing);
}

}  // namespace apathy
