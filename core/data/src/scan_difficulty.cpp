#include "apathy/scan_difficulty.hpp"

#include "apathy/error.hpp"
#include "apathy/random.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace apathy {

ScanDifficulty parse_scan_difficulty(const std::string& text, const std::string& what) {
    ScanDifficulty d;
    if (text.empty() || text == "none") return d;
    // The presets (docs/COHORT.md says where each figure comes from).
    if (text == "mild") return {0.2, 0.1, 0.1, 0.3, 0.1, 0.05};
    if (text == "strong") return {0.4, 0.2, 0.25, 0.8, 0.3, 0.15};
    std::stringstream items(text);
    for (std::string item; std::getline(items, item, ',');) {
        const size_t eq = item.find('=');
        if (eq == std::string::npos) throw InputError(what + ": '" + item + "' is not NAME=VALUE (or none, mild, strong)");
        const std::string name = item.substr(0, eq), value_text = item.substr(eq + 1);
        char* end = nullptr;
        const double value = std::strtod(value_text.c_str(), &end);
        const double high = name == "holes" ? 1.0 : 10.0;
        if (value_text.empty() || *end != '\0' || !std::isfinite(value) || value < 0 || value > high)
            throw InputError(what + ": " + name + " needs a number in 0.." + (name == "holes" ? "1" : "10") + ", not '" + value_text + "'");
        if (name == "style")
            d.style = value;
        else if (name == "asymmetry")
            d.asymmetry = value;
        else if (name == "levels")
            d.levels = value;
        else if (name == "drift")
            d.drift_mm = value;
        else if (name == "noise")
            d.noise_mm = value;
        else if (name == "holes")
            d.holes = value;
        else
            throw InputError(what + ": unknown knob '" + name + "' (style, asymmetry, levels, drift, noise, holes)");
    }
    return d;
}

std::string describe_scan_difficulty(const ScanDifficulty& d) {
    if (!d.any()) return "none";
    char text[256];
    std::snprintf(text, sizeof text, "style=%g,asymmetry=%g,levels=%g,drift=%g,noise=%g,holes=%g", d.style, d.asymmetry, d.levels,
                  d.drift_mm, d.noise_mm, d.holes);
    return text;
}

Eigen::MatrixXd smooth_fields(const Eigen::VectorXd& positions) {
    const Eigen::Index n = positions.size() / 3;
    const Eigen::Map<const Eigen::Matrix3Xd> points(positions.data(), 3, n);
    const Eigen::Vector3d low = points.rowwise().minCoeff(), size = (points.rowwise().maxCoeff() - low).cwiseMax(1e-9);
    // Orders (i, j, k) along x, y, z with 1 <= i + j + k <= 2.
    const int orders[9][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {1, 1, 0}, {1, 0, 1}, {0, 1, 1}};
    Eigen::MatrixXd fields(n, 9);
    for (Eigen::Index v = 0; v < n; ++v) {
        const Eigen::Vector3d u = (points.col(v) - low).cwiseQuotient(size);
        for (int f = 0; f < 9; ++f)
            fields(v, f) =
                std::cos(M_PI * orders[f][0] * u.x()) * std::cos(M_PI * orders[f][1] * u.y()) * std::cos(M_PI * orders[f][2] * u.z());
    }
    fields.rowwise() -= fields.colwise().mean();
    // Orthonormal over the vertices' mean: Q^T Q / n = I.
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(fields);
    Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(n, 9);
    return q * std::sqrt(static_cast<double>(n));
}

Dataset scanned_shapes(const FactoredDataset& cohort, const ScanDifficulty& difficulty, uint64_t seed,
                       std::vector<std::vector<int>>* hole_vertices) {
    Dataset data = cohort.dense();
    const Eigen::Index columns = data.shapes.cols();
    if (difficulty.noise_mm > 0) {
        Random noise(seed ^ 0x6E6F697365ull);  // "noise": a stream of its own
        for (Eigen::Index c = 0; c < columns; ++c)
            for (Eigen::Index i = 0; i < data.shapes.rows(); ++i) data.shapes(i, c) += noise.normal(0, difficulty.noise_mm);
    }
    std::vector<std::vector<int>> missing(static_cast<size_t>(columns));
    if (difficulty.holes > 0) {
        Random holes(seed ^ 0x686F6C6573ull);  // "holes"
        std::vector<int> skin = data.parts.vertices_of("skin");
        if (skin.empty())
            for (int v = 0; v < data.vertex_count(); ++v) skin.push_back(v);
        const Eigen::VectorXd& rest = cohort.offset;  // patches are drawn on the kit's neutral
        for (Eigen::Index c = 0; c < columns; ++c) {
            const bool holed = holes.uniform() < difficulty.holes;
            const int centre = skin[static_cast<size_t>(holes.uniform() * static_cast<double>(skin.size()))];
            if (!holed) continue;
            for (int v = 0; v < data.vertex_count(); ++v)
                if ((rest.segment<3>(3 * v) - rest.segment<3>(3 * centre)).norm() <= kHoleRadiusMm)
                    missing[static_cast<size_t>(c)].push_back(v);
        }
        for (Eigen::Index c = 0; c < columns; ++c)
            for (int v : missing[static_cast<size_t>(c)]) data.shapes.col(c).segment<3>(3 * v).setConstant(std::nan(""));
        impute_missing_vertices(data, missing, 30);
    }
    if (hole_vertices) *hole_vertices = std::move(missing);
    return data;
}

}  // namespace apathy
