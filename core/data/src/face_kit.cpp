#include "apathy/face_kit.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/mesh_io.hpp"
#include "apathy/parallel_for.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>

namespace apathy {
namespace fs = std::filesystem;

namespace {

constexpr double kMillimetresPerKitUnit = 10;  // the kit is in centimetres

int region_vertices(IctRegion region, int total) {
    switch (region) {
        case IctRegion::face:
            return std::min(total, 9409);
        case IctRegion::narrow:
            return std::min(total, 6706);
        case IctRegion::head:
            return std::min(total, 24591);
        case IctRegion::full:
            break;
    }
    return total;
}

// What the generic neutral mesh's text holds beyond positions: the texture coordinates, each
// polygon's vertex and UV indices (split into triangles), and the material of every vertex.
struct NeutralTopology {
    Eigen::Matrix2Xd uv;
    Eigen::Matrix3Xi faces, face_uv;
    std::vector<std::string> vertex_material;
};

NeutralTopology scan_neutral_topology(const std::string& path, const std::string& text, int vertex_count) {
    NeutralTopology out;
    out.vertex_material.assign(static_cast<size_t>(vertex_count), "");
    std::vector<double> uv;
    std::vector<int> faces, face_uv;
    std::string material;
    std::istringstream in(text);
    std::string line;
    long number = 0;
    while (std::getline(in, line)) {
        ++number;
        if (line.rfind("vt ", 0) == 0) {
            double u = 0, v = 0;
            if (std::sscanf(line.c_str() + 3, "%lf %lf", &u, &v) != 2) throw InputError(path, number, "vt needs two numbers");
            uv.push_back(u);
            uv.push_back(v);
        } else if (line.rfind("usemtl ", 0) == 0) {
            material = line.substr(7);
            while (!material.empty() && (material.back() == '\r' || material.back() == ' ')) material.pop_back();
        } else if (line.rfind("f ", 0) == 0) {
            std::vector<std::pair<int, int>> corners;  // (vertex, uv), 0-based
            std::istringstream items(line.substr(2));
            for (std::string item; items >> item;) {
                char* end = nullptr;
                const long v = std::strtol(item.c_str(), &end, 10);
                const long t = *end == '/' ? std::strtol(end + 1, nullptr, 10) : 0;
                if (v < 1 || v > vertex_count || t < 1) throw InputError(path, number, "face corner '" + item + "' is not v/vt");
                corners.emplace_back(static_cast<int>(v - 1), static_cast<int>(t - 1));
            }
            if (corners.size() < 3) throw InputError(path, number, "face with fewer than three corners");
            for (size_t k = 1; k + 1 < corners.size(); ++k)
                for (size_t c : {size_t{0}, k, k + 1}) {
                    faces.push_back(corners[c].first);
                    face_uv.push_back(corners[c].second);
                }
            for (const auto& [v, t] : corners) out.vertex_material[static_cast<size_t>(v)] = material;
        }
    }
    const auto uv_count = static_cast<Eigen::Index>(uv.size() / 2);
    if (!face_uv.empty() && *std::max_element(face_uv.begin(), face_uv.end()) >= uv_count)
        throw InputError(path, "a face names a texture coordinate the file does not have");
    out.uv = Eigen::Map<const Eigen::Matrix2Xd>(uv.data(), 2, uv_count);
    out.faces = Eigen::Map<const Eigen::Matrix3Xi>(faces.data(), 3, static_cast<Eigen::Index>(faces.size() / 3));
    out.face_uv = Eigen::Map<const Eigen::Matrix3Xi>(face_uv.data(), 3, static_cast<Eigen::Index>(face_uv.size() / 3));
    return out;
}

double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
    return (a + t * ab - p).norm();
}

// Inside the closed polygon, or within `margin` of its border.
bool inside_polygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& p, double margin) {
    bool inside = false;
    for (size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
        const Eigen::Vector2d &a = polygon[i], &b = polygon[j];
        if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x()) inside = !inside;
        if (distance_to_segment(p, a, b) < margin) return true;
    }
    return inside;
}

// The parts a renderer gives materials to. The kit's materials name skin, gums and tongue, teeth,
// sclera and iris; its README's vertex ranges split the skin into the face area ("skin") and the
// rest of the head and neck ("head", the same material), and name the mouth and eye sockets
// (inside the back-head material); the lips are the face vertices inside the outer lip contour (landmarks
// 48-59, widened by 1.5 mm: the contour runs along the lip's border) seen from the front; the
// eyes' iris and pupil are found below.
VertexParts kit_parts(const std::vector<std::string>& material, const Eigen::VectorXd& neutral, const std::vector<int>& landmarks) {
    VertexParts parts;
    parts.names = {"skin", "lips", "head", "mouth", "eye_socket", "gums", "teeth", "sclera", "iris", "pupil", "other"};
    auto id = [&](const char* name) {
        return static_cast<int>(std::find(parts.names.begin(), parts.names.end(), name) - parts.names.begin());
    };
    const int n = static_cast<int>(material.size());
    parts.of_vertex.assign(static_cast<size_t>(n), id("other"));
    auto position = [&](int v) { return Eigen::Vector3d(neutral.segment<3>(3 * v)); };
    for (int v = 0; v < n; ++v) {
        const std::string& m = material[static_cast<size_t>(v)];
        int part = id("other");
        if (m == "M_Face" || m == "M_BackHead") part = v < 9409 ? id("skin") : id("head");  // the face area, and the rest
        if (m == "M_GumsTongue") part = id("gums");
        if (m == "M_Teeth") part = id("teeth");
        if (m.rfind("M_Sclera", 0) == 0) part = id("sclera");
        if (m.rfind("M_Iris", 0) == 0) part = id("iris");
        if (v >= 11248 && v <= 13293) part = id("mouth");
        if (v >= 13294 && v <= 14061) part = id("eye_socket");
        parts.of_vertex[static_cast<size_t>(v)] = part;
    }
    std::vector<Eigen::Vector2d> lip_contour;
    double lip_front = -1e300;
    for (int k = 48; k < 60; ++k) {
        const Eigen::Vector3d p = position(landmarks[static_cast<size_t>(k)]);
        lip_contour.push_back(p.head<2>());
        lip_front = std::max(lip_front, p.z());
    }
    for (int v = 0; v < std::min(n, 9409); ++v)  // the face area only
        if (parts.of_vertex[static_cast<size_t>(v)] == id("skin") && position(v).z() > lip_front - 25 &&
            inside_polygon(lip_contour, position(v).head<2>(), 1.5))
            parts.of_vertex[static_cast<size_t>(v)] = id("lips");
    // Each eyeball is two shells: an outer one (the kit's sclera material) that bulges into a
    // cornea, and an inner one carrying the iris texture. Drawn opaque, the outer shell hides the
    // inner: so each shell's front cap shows the iris and pupil as one sees them through the
    // cornea, by their distance from the eye's axis (the cornea's apex, the eye looking along +z):
    // an iris 11.6 mm across with a 4 mm pupil, as in an adult eye.
    for (int eye_begin : {21451, 23021}) {
        const int eye_end = eye_begin + 1570;
        if (eye_end > n) continue;
        int apex = eye_begin;
        for (int v = eye_begin; v < eye_end; ++v)
            if (position(v).z() > position(apex).z()) apex = v;
        for (int v = eye_begin; v < eye_end; ++v) {
            const Eigen::Vector3d p = position(v);
            const double off_axis = (p.head<2>() - position(apex).head<2>()).norm();
            int part = id("sclera");
            if (p.z() > position(apex).z() - 6 && off_axis < 5.8) part = off_axis < 2.0 ? id("pupil") : id("iris");
            parts.of_vertex[static_cast<size_t>(v)] = part;
        }
    }
    return parts;
}

}  // namespace

IctRegion parse_ict_region(const std::string& name) {
    if (name == "face") return IctRegion::face;
    if (name == "narrow") return IctRegion::narrow;
    if (name == "head") return IctRegion::head;
    if (name == "full") return IctRegion::full;
    throw InputError("--region must be face, narrow, head or full, not '" + name + "'");
}

int FaceKit::shape_index(const std::string& name, const std::string& source) const {
    const auto it = std::find(shape_names.begin(), shape_names.end(), name);
    if (it == shape_names.end()) throw InputError(source, "names shape '" + name + "', which the face kit does not have");
    return static_cast<int>(it - shape_names.begin());
}

std::vector<int> read_ict_landmarks(const std::string& readme_path) {
    if (!fs::exists(readme_path)) throw InputError(readme_path, "file not found (the kit's README lists the 68 landmark indices)");
    std::istringstream in(read_file(readme_path));
    std::string line;
    long number = 0;
    bool next = false;
    while (std::getline(in, line)) {
        ++number;
        if (line.find("Multi-PIE 68 point facial landmarks indices") != std::string::npos) {
            next = true;
            continue;
        }
        if (!next || line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::vector<int> indices;
        std::stringstream list(line);
        for (std::string item; std::getline(list, item, ',');) {
            try {
                indices.push_back(std::stoi(item));
            } catch (const std::exception&) {
                throw InputError(readme_path, number, "landmark index '" + item + "' is not a number");
            }
        }
        if (indices.size() != 68) throw InputError(readme_path, number, std::to_string(indices.size()) + " landmark indices, expected 68");
        return indices;
    }
    throw InputError(readme_path, "no 'Multi-PIE 68 point facial landmarks indices' list");
}

FaceKit read_facekit(const std::string& facekit_dir, IctRegion region, const std::set<std::string>& shape_names) {
    const fs::path kit = fs::path(facekit_dir) / "FaceXModel";
    if (!fs::is_directory(kit)) throw InputError(facekit_dir, "not an ICT-FaceKit checkout (no FaceXModel/ folder)");
    const std::string neutral_path = (kit / "generic_neutral_mesh.obj").string();
    if (!fs::exists(neutral_path)) throw InputError(neutral_path, "file not found");
    const std::string neutral_text = read_file(neutral_path);
    const ObjPositions neutral = read_obj_positions(neutral_path);
    const int total = static_cast<int>(neutral.positions.size() / 3);
    const NeutralTopology topology = scan_neutral_topology(neutral_path, neutral_text, total);
    const Eigen::Index N = region_vertices(region, total);

    auto delta_of = [&](const std::string& path) {
        ObjPositions shape = read_obj_positions(path);
        if (shape.positions.size() != neutral.positions.size())
            throw InputError(
                path, std::to_string(shape.positions.size() / 3) + " vertices, the generic neutral mesh has " + std::to_string(total));
        if (shape.face_hash != neutral.face_hash) throw InputError(path, "faces differ from generic_neutral_mesh.obj");
        return Eigen::VectorXd(kMillimetresPerKitUnit * (shape.positions - neutral.positions).head(3 * N));
    };

    FaceKit out;
    out.neutral = kMillimetresPerKitUnit * neutral.positions.head(3 * N);
    std::vector<std::string> shape_files;
    for (const auto& entry : fs::directory_iterator(kit)) {
        const std::string name = entry.path().stem().string();
        if (entry.path().extension() != ".obj" || name == "generic_neutral_mesh") continue;
        if (std::regex_match(name, std::regex("identity[0-9]{3}")))
            out.identity_names.push_back(name);
        else if (shape_names.empty() || shape_names.count(name))
            out.shape_names.push_back(name);
    }
    std::sort(out.identity_names.begin(), out.identity_names.end());
    std::sort(out.shape_names.begin(), out.shape_names.end());
    if (out.identity_names.empty()) throw InputError(kit.string(), "no identity modes (identity000.obj ...)");
    for (const std::string& name : shape_names)
        if (!std::binary_search(out.shape_names.begin(), out.shape_names.end(), name))
            throw InputError(kit.string(), "has no expression shape '" + name + "' (" + name + ".obj)");
    out.identity.resize(3 * N, static_cast<Eigen::Index>(out.identity_names.size()));
    out.shapes.resize(3 * N, static_cast<Eigen::Index>(out.shape_names.size()));
    const long count = static_cast<long>(out.identity_names.size() + out.shape_names.size());
    parallel_for(static_cast<long>(count), 1, [&](long i) {
        const bool is_identity = i < static_cast<long>(out.identity_names.size());
        const size_t k = is_identity ? static_cast<size_t>(i) : static_cast<size_t>(i) - out.identity_names.size();
        const std::string& name = is_identity ? out.identity_names[k] : out.shape_names[k];
        (is_identity ? out.identity : out.shapes).col(static_cast<Eigen::Index>(k)) = delta_of((kit / (name + ".obj")).string());
    });

    // Triangles inside the region, with their texture corners.
    std::vector<Eigen::Index> kept;
    for (Eigen::Index t = 0; t < topology.faces.cols(); ++t)
        if (topology.faces.col(t).maxCoeff() < N) kept.push_back(t);
    out.faces.resize(3, static_cast<Eigen::Index>(kept.size()));
    out.face_uv.resize(3, static_cast<Eigen::Index>(kept.size()));
    for (size_t i = 0; i < kept.size(); ++i) {
        out.faces.col(static_cast<Eigen::Index>(i)) = topology.faces.col(kept[i]);
        out.face_uv.col(static_cast<Eigen::Index>(i)) = topology.face_uv.col(kept[i]);
    }
    out.uv = topology.uv;
    const std::string readme = (fs::path(facekit_dir) / "README.md").string();
    out.landmarks = read_ict_landmarks(readme);
    if (*std::max_element(out.landmarks.begin(), out.landmarks.end()) >= N)
        throw InputError(readme, "a landmark lies outside the chosen region");
    out.parts = kit_parts({topology.vertex_material.begin(), topology.vertex_material.begin() + N}, out.neutral, out.landmarks);
    return out;
}

}  // namespace apathy
