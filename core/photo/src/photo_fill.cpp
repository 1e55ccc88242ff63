#include "photo_fill.hpp"

#include "apathy/materials.hpp"
#include "apathy/morph.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <unordered_map>

namespace apathy::photo_detail {
namespace {

// The mesh's vertex neighbours (compressed rows: neighbours of v are list[start[v] .. start[v+1])).
struct Neighbours {
    std::vector<int> start, list;
};
Neighbours mesh_neighbours(int n, const Eigen::Matrix3Xi& faces) {
    std::vector<std::vector<int>> adjacent(static_cast<size_t>(n));
    for (Eigen::Index t = 0; t < faces.cols(); ++t)
        for (int k = 0; k < 3; ++k) {
            const int a = faces(k, t), b = faces((k + 1) % 3, t);
            adjacent[static_cast<size_t>(a)].push_back(b);
            adjacent[static_cast<size_t>(b)].push_back(a);
        }
    Neighbours out;
    out.start.reserve(static_cast<size_t>(n) + 1);
    out.start.push_back(0);
    for (auto& a : adjacent) {
        std::sort(a.begin(), a.end());
        a.erase(std::unique(a.begin(), a.end()), a.end());
        out.list.insert(out.list.end(), a.begin(), a.end());
        out.start.push_back(static_cast<int>(out.list.size()));
    }
    return out;
}

// Each vertex's mirror partner across the face's midline (the plane x = the vertices' median x of
// the model's mean shape; the kit's head is modelled symmetric): the nearest vertex of the same
// part to its reflection, within `tolerance_mm`, else -1.
std::vector<int> mirror_partners(const Model& model, double tolerance_mm = 2.0) {
    const Eigen::VectorXd& mean = model.hosvd().mean_shape;
    const int n = model.vertex_count();
    std::vector<double> xs(static_cast<size_t>(n));
    for (int v = 0; v < n; ++v) xs[static_cast<size_t>(v)] = mean[3 * v];
    std::nth_element(xs.begin(), xs.begin() + n / 2, xs.end());
    const double mid = xs[static_cast<size_t>(n / 2)];
    const double cell = tolerance_mm;
    auto key = [cell](const Eigen::Vector3d& p) {
        const auto q = (p / cell).array().floor().cast<long long>();
        return (q.x() * 73856093LL) ^ (q.y() * 19349663LL) ^ (q.z() * 83492791LL);
    };
    std::unordered_multimap<long long, int> grid;
    grid.reserve(static_cast<size_t>(n));
    for (int v = 0; v < n; ++v) grid.emplace(key(mean.segment<3>(3 * v)), v);
    auto part = [&](int v) { return model.parts.empty() ? 0 : model.parts.of_vertex[static_cast<size_t>(v)]; };
    std::vector<int> partner(static_cast<size_t>(n), -1);
    for (int v = 0; v < n; ++v) {
        Eigen::Vector3d r = mean.segment<3>(3 * v);
        r.x() = 2 * mid - r.x();
        double best = tolerance_mm * tolerance_mm;
        for (int dx = -1; dx <= 1; ++dx)
            for (int dy = -1; dy <= 1; ++dy)
                for (int dz = -1; dz <= 1; ++dz) {
                    const auto range = grid.equal_range(key(r + cell * Eigen::Vector3d(dx, dy, dz)));
                    for (auto it = range.first; it != range.second; ++it) {
                        const double d = (mean.segment<3>(3 * it->second) - r).squaredNorm();
                        if (d < best && part(it->second) == part(v)) best = d, partner[static_cast<size_t>(v)] = it->second;
                    }
                }
    }
    return partner;
}

// The partners depend on the model's mean shape and parts alone, and every texture and edit of
// every photo asks for them: kept for the last few models, by their content.
std::vector<int> cached_mirror_partners(const Model& model) {
    const Eigen::VectorXd& mean = model.hosvd().mean_shape;
    size_t key = std::hash<size_t>()(static_cast<size_t>(mean.size()));
    auto mix = [&key](size_t value) { key ^= value + 0x9e3779b97f4a7c15ULL + (key << 6) + (key >> 2); };
    for (Eigen::Index i = 0; i < mean.size(); ++i) mix(std::hash<double>()(mean[i]));
    for (int p : model.parts.of_vertex) mix(static_cast<size_t>(p));
    static std::mutex mutex;
    static std::vector<std::pair<size_t, std::shared_ptr<const std::vector<int>>>> cache;
    {
        const std::lock_guard<std::mutex> lock(mutex);
        for (const auto& [k, partners] : cache)
            if (k == key && partners->size() == static_cast<size_t>(model.vertex_count())) return *partners;
    }
    auto partners = std::make_shared<const std::vector<int>>(mirror_partners(model));
    const std::lock_guard<std::mutex> lock(mutex);
    if (cache.size() >= 4) cache.erase(cache.begin());
    cache.emplace_back(key, partners);
    return *partners;
}

constexpr int kNoFill = -1;

// The fill's groups: the scalp and neck fill from the face's skin (one surface in a photo); every
// other part from its own seen vertices, but the inside of the mouth and the eye sockets
// (kNoFill: always their material).
std::vector<int> fill_groups(const Model& model) {
    std::vector<int> group(static_cast<size_t>(model.vertex_count()), 0);
    if (model.parts.empty()) return group;
    int skin = -1;
    for (size_t p = 0; p < model.parts.names.size(); ++p)
        if (model.parts.names[p] == "skin") skin = static_cast<int>(p);
    for (size_t v = 0; v < group.size(); ++v) {
        const int p = model.parts.of_vertex[v];
        const std::string& name = model.parts.names[static_cast<size_t>(p)];
        // The mouth's inside and the eye sockets: what the photo shows where the fitted face has
        // them is mostly teeth, lips or an eyelid, which would be wrong spread over the rest.
        group[v] = name == "head" && skin >= 0 ? skin : name == "mouth" || name == "gums" || name == "eye_socket" ? kNoFill : p;
    }
    return group;
}

PhotoLight fit_light(const Model& model, const PhotoView& view, const Image& photo, const std::vector<char>& seen,
                     const Eigen::Matrix3Xf& normals) {
    Eigen::Matrix4d gram = Eigen::Matrix4d::Zero();
    Eigen::Matrix<double, 4, 3> right = Eigen::Matrix<double, 4, 3>::Zero();
    int samples = 0;
    for (Eigen::Index v = 0; v < model.vertex_count(); ++v) {
        if (!seen[static_cast<size_t>(v)] || !(model.parts.empty() || is_part(model, v, "skin"))) continue;
        const Eigen::Vector4d x(1, normals(0, v), normals(1, v), normals(2, v));
        const Eigen::Vector3d y = sample(photo, view.projected(0, v), view.projected(1, v)).cast<double>();
        gram += x * x.transpose();
        right += x * y.transpose();
        ++samples;
    }
    PhotoLight light;
    if (samples < 50) return light;
    // A little ridge: a face seen from one side only cannot tell its normals' spread apart.
    gram.diagonal().tail<3>().array() += 1e-2 * samples;
    light.coefficients = gram.ldlt().solve(right).transpose().cast<float>();
    light.fitted = light.coefficients.allFinite();
    return light;
}

}  // namespace

Eigen::Vector3f PhotoLight::skin_at(const Eigen::Vector3f& n) const {
    const Eigen::Vector3f ambient = coefficients.col(0);
    const Eigen::Vector3f lit = ambient + coefficients.rightCols<3>() * n;
    // Never darker than a fifth of the ambient (a back-facing normal of a fitted light would be).
    return lit.cwiseMax(0.2f * ambient.cwiseMax(0.0f)).cwiseMin(1.0f);
}

Eigen::Matrix3Xf camera_normals(const Eigen::VectorXd& shape, const Eigen::Matrix3Xi& faces, const PhotoCamera& camera) {
    Eigen::VectorXf normals;
    compute_vertex_normals(shape, faces, normals);
    const Eigen::Matrix3f rotation = camera.rotation.cast<float>();
    Eigen::Matrix3Xf out(3, normals.size() / 3);
    for (Eigen::Index v = 0; v < out.cols(); ++v) out.col(v) = rotation * normals.segment<3>(3 * v);
    return out;
}

Eigen::Vector3f FilledColours::at(Eigen::Index v, const Eigen::Vector3f& camera_normal) const {
    if (source[static_cast<size_t>(v)] != TextureSource::material) return colour.col(v);
    // The photo's own light on the material (its albedo relative to skin), darker deeper in; the
    // inside of the mouth by its ambient light and half the directional one (its normals point
    // every way, and the lips shade it).
    const bool inside = cavity[static_cast<size_t>(v)] < 1;
    const Eigen::Vector3f skin = !light.fitted ? Eigen::Vector3f::Constant(0.6f)
                                 : inside      ? light.skin_at(0.5f * camera_normal)
                                               : light.skin_at(camera_normal);
    return (colour.col(v).cwiseProduct(skin) * cavity[static_cast<size_t>(v)]).cwiseMin(1.0f);
}

namespace {

// The rest of a group the photo showed some of: a smooth fill from its known vertices that
// relaxes, away from them, to the group's typical colour (its known vertices' median), so a
// hairline's or a collar's last seen pixels do not tint the whole scalp or neck. Gauss-Seidel
// sweeps of the screened neighbour average: c = (1 - a) mean(neighbours) + a typical, a decay
// of about seven edges. `known`: 1 seen, 2 mirrored, 0 not known.
void fill_groups_from_known(const Model& model, const std::vector<char>& known, FilledColours& out) {
    const int n = model.vertex_count();
    const std::vector<int> group = fill_groups(model);
    const int groups = 1 + std::max(0, *std::max_element(group.begin(), group.end()));
    std::vector<std::array<std::vector<float>, 3>> group_known(static_cast<size_t>(groups));
    for (Eigen::Index v = 0; v < n; ++v)
        if (known[static_cast<size_t>(v)] && group[static_cast<size_t>(v)] != kNoFill)
            for (int c = 0; c < 3; ++c)
                group_known[static_cast<size_t>(group[static_cast<size_t>(v)])][static_cast<size_t>(c)].push_back(out.colour(c, v));
    std::vector<Eigen::Vector3f> typical(static_cast<size_t>(groups), Eigen::Vector3f::Zero());
    for (size_t g = 0; g < typical.size(); ++g)
        for (int c = 0; c < 3; ++c) {
            std::vector<float>& values = group_known[g][static_cast<size_t>(c)];
            if (values.empty()) continue;
            std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
            typical[g][c] = values[values.size() / 2];
        }
    std::vector<int> unknown;
    for (Eigen::Index v = 0; v < n; ++v) {
        const int g = group[static_cast<size_t>(v)];
        if (known[static_cast<size_t>(v)] == 1) continue;  // what the photo shows, it keeps
        if (g == kNoFill) {
            out.source[static_cast<size_t>(v)] = TextureSource::material;
            continue;
        }
        if (known[static_cast<size_t>(v)] || group_known[static_cast<size_t>(g)][0].empty()) continue;
        out.colour.col(v) = typical[static_cast<size_t>(g)];
        out.source[static_cast<size_t>(v)] = TextureSource::fill;
        unknown.push_back(static_cast<int>(v));
    }
    constexpr float kRelax = 0.02f;
    const Neighbours neighbours = mesh_neighbours(n, model.faces);
    for (int sweep = 0; sweep < 40 && !unknown.empty(); ++sweep)
        for (int v : unknown) {
            Eigen::Vector3f sum = Eigen::Vector3f::Zero();
            int count = 0;
            for (int k = neighbours.start[static_cast<size_t>(v)]; k < neighbours.start[static_cast<size_t>(v) + 1]; ++k) {
                const int u = neighbours.list[static_cast<size_t>(k)];
                if (group[static_cast<size_t>(u)] != group[static_cast<size_t>(v)]) continue;
                sum += out.colour.col(u);
                ++count;
            }
            if (count > 0)
                out.colour.col(v) =
                    (1 - kRelax) * sum / static_cast<float>(count) + kRelax * typical[static_cast<size_t>(group[static_cast<size_t>(v)])];
        }
}

// Parts the photo showed nothing of: their material's albedo relative to skin, lit when drawn;
// inside the mouth, light falls off with the distance from the lips.
void fill_materials(const Model& model, FilledColours& out) {
    const int n = model.vertex_count();
    const Material skin_material = material_of_part("skin");
    const Eigen::Vector3f skin(skin_material.red, skin_material.green, skin_material.blue);
    // Every fourth lip vertex is near enough for a fall-off over centimetres, at a quarter the cost.
    std::vector<int> lips;
    for (Eigen::Index v = 0; v < n; ++v)
        if (is_part(model, v, "lips") && v % 4 == 0) lips.push_back(static_cast<int>(v));
    const Eigen::VectorXd& mean = model.hosvd().mean_shape;
    for (Eigen::Index v = 0; v < n; ++v) {
        if (out.source[static_cast<size_t>(v)] != TextureSource::material) continue;
        const std::string part =
            model.parts.empty() ? "skin" : model.parts.names[static_cast<size_t>(model.parts.of_vertex[static_cast<size_t>(v)])];
        const Material m = material_of_part(part);
        out.colour.col(v) = Eigen::Vector3f(m.red, m.green, m.blue).cwiseQuotient(skin);
        // Inside the mouth, light falls off with the distance from the lips (the mean face's).
        if (!lips.empty() && (part == "mouth" || part == "gums" || part == "teeth")) {
            double nearest = std::numeric_limits<double>::infinity();
            for (int l : lips) nearest = std::min(nearest, (mean.segment<3>(3 * v) - mean.segment<3>(3 * l)).squaredNorm());
            out.cavity[static_cast<size_t>(v)] = static_cast<float>(std::min(0.999, std::max(0.55, std::exp(-std::sqrt(nearest) / 30.0))));
        }
    }
}

}  // namespace

FilledColours fill_colours(const Model& model, const PhotoView& view, const Image& photo, const std::vector<char>& seen,
                           const Eigen::Matrix3Xf& normals) {
    const int n = model.vertex_count();
    FilledColours out;
    out.colour.resize(3, n);
    out.source.assign(static_cast<size_t>(n), TextureSource::material);
    out.cavity.assign(static_cast<size_t>(n), 1.0f);
    out.light = fit_light(model, view, photo, seen, normals);
    std::vector<char> known(static_cast<size_t>(n), 0);
    for (Eigen::Index v = 0; v < n; ++v)
        if (seen[static_cast<size_t>(v)]) {
            out.colour.col(v) = sample(photo, view.projected(0, v), view.projected(1, v));
            out.source[static_cast<size_t>(v)] = TextureSource::photo;
            known[static_cast<size_t>(v)] = 1;
        }
    // The other side of the face, where that was seen (a turned head hides one cheek).
    const std::vector<int> partner = cached_mirror_partners(model);
    for (Eigen::Index v = 0; v < n; ++v) {
        const int m = partner[static_cast<size_t>(v)];
        if (known[static_cast<size_t>(v)] || m < 0 || !seen[static_cast<size_t>(m)]) continue;
        out.colour.col(v) = out.colour.col(m);
        out.source[static_cast<size_t>(v)] = TextureSource::mirror;
        known[static_cast<size_t>(v)] = 2;
    }
    fill_groups_from_known(model, known, out);
    fill_materials(model, out);
    return out;
}

}  // namespace apathy::photo_detail
