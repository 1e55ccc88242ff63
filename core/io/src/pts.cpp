// iBUG .pts landmark files: a small, strict reader (errors name the file and line).
#include "apathy/pts.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/mesh_io.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace apathy {
namespace {

std::string trimmed(const std::string& s) {
    const size_t a = s.find_first_not_of(" \t\r"), b = s.find_last_not_of(" \t\r");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

}  // namespace

Eigen::Matrix2Xd parse_pts(const std::string& text, const std::string& source) {
    std::istringstream in(text);
    std::string line;
    long number = 0;
    long count = -1;
    bool open = false, closed = false;
    std::vector<Eigen::Vector2d> points;
    while (std::getline(in, line)) {
        ++number;
        const std::string t = trimmed(line);
        if (t.empty()) continue;
        if (closed) throw InputError(source, number, "text after the closing '}'");
        if (!open) {
            if (t.rfind("version:", 0) == 0) continue;
            if (t.rfind("n_points:", 0) == 0) {
                char* end = nullptr;
                const std::string value = trimmed(t.substr(9));
                errno = 0;
                count = std::strtol(value.c_str(), &end, 10);
                if (value.empty() || *end != '\0' || count <= 0 || errno == ERANGE)
                    throw InputError(source, number, "n_points is not a positive whole number");
                continue;
            }
            if (t == "{") {
                if (count < 0) throw InputError(source, number, "'{' before the n_points line");
                open = true;
                continue;
            }
            throw InputError(source, number, "expected 'version:', 'n_points:' or '{', found '" + t.substr(0, 40) + "'");
        }
        if (t == "}") {
            closed = true;
            continue;
        }
        std::istringstream fields(t);
        double x = 0, y = 0;
        std::string rest;
        // operator>> refuses nan and inf, so every accepted point is finite.
        if (!(fields >> x >> y) || (fields >> rest)) throw InputError(source, number, "expected two numbers 'x y'");
        if (std::abs(x) > kMaxCoordinate || std::abs(y) > kMaxCoordinate)
            throw InputError(source, number, "point out of range (|x| <= 1e7 pixels)");
        points.emplace_back(x, y);
    }
    if (count < 0) throw InputError(source, "not a .pts file (no n_points line)");
    if (!open || !closed) throw InputError(source, number, "missing '}' at the end of the points");
    if (static_cast<long>(points.size()) != count)
        throw InputError(source, "n_points says " + std::to_string(count) + ", the file has " + std::to_string(points.size()));
    Eigen::Matrix2Xd out(2, static_cast<Eigen::Index>(points.size()));
    for (size_t i = 0; i < points.size(); ++i) out.col(static_cast<Eigen::Index>(i)) = points[i];
    return out;
}

Eigen::Matrix2Xd read_pts(const std::string& path) { return parse_pts(read_file(path), path); }

void check_points_on_photo(const Eigen::Matrix2Xd& points, int width, int height, const std::string& source) {
    const double margin = 0.1 * std::max(width, height);
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
        const double x = points(0, i), y = points(1, i);
        if (x < -margin || y < -margin || x > width + margin || y > height + margin) {
            char what[160];
            std::snprintf(what, sizeof what, "point %ld at (%.1f, %.1f) lies off the %d x %d photo", static_cast<long>(i + 1), x, y, width,
                          height);
            throw InputError(source, what);
        }
    }
}

std::string pts_text(const Eigen::Matrix2Xd& points) {
    std::string out = "version: 1\nn_points: " + std::to_string(points.cols()) + "\n{\n";
    char line[96];
    for (Eigen::Index i = 0; i < points.cols(); ++i) {
        std::snprintf(line, sizeof line, "%.6f %.6f\n", points(0, i), points(1, i));
        out += line;
    }
    return out + "}\n";
}

}  // namespace apathy
