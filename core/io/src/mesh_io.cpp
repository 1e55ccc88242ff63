#include "apathy/mesh_io.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"

#include <tiny_obj_loader.h>

#include <sys/stat.h>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <vector>

namespace apathy {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// tinyobjloader turns "nan", "inf" and garbage into 0 without a word, and keeps positions in
// single precision. So the vertex lines are read here, in double precision, with every
// number checked (three finite numbers, or the file and line are reported); tinyobjloader
// supplies the faces (polygons, negative indices, triangulation). Face lines are only hashed
// here, which lets datasets check topology without parsing them again (std::from_chars is
// libstdc++'s fast_float: a 9,409-vertex file reads in well under a millisecond).
ObjPositions scan_obj(const std::string& path, const std::string& text) {
    ObjPositions out;
    std::vector<double> positions;
    uint64_t hash = 1469598103934665603ull;  // FNV-1a over the face lines
    long line_number = 0;
    const char* const begin = text.data();
    const char* const stop = begin + text.size();
    for (const char* line = begin; line < stop;) {
        const char* end = static_cast<const char*>(std::memchr(line, '\n', static_cast<size_t>(stop - line)));
        if (!end) end = stop;
        ++line_number;
        const char* i = line;
        while (i < end && is_space(*i)) ++i;
        if (i + 1 < end && *i == 'v' && is_space(i[1])) {
            const char* cursor = i + 2;
            for (int axis = 0; axis < 3; ++axis) {
                while (cursor < end && is_space(*cursor)) ++cursor;
                if (cursor < end && *cursor == '+') ++cursor;
                double value = 0;
                const auto [after, error] = std::from_chars(cursor, end, value);
                if (error == std::errc::result_out_of_range) throw InputError(path, line_number, "vertex coordinate is out of range");
                if (error != std::errc() || after == cursor) throw InputError(path, line_number, "vertex needs three numbers");
                if (!std::isfinite(value)) throw InputError(path, line_number, "vertex coordinate is not finite");
                if (std::abs(value) > kMaxCoordinate) throw InputError(path, line_number, "vertex coordinate is out of range (|x| <= 1e7)");
                positions.push_back(value);
                cursor = after;
            }
        } else if (i + 1 < end && *i == 'f' && is_space(i[1])) {
            for (const char* c = i; c < end; ++c) hash = (hash ^ static_cast<unsigned char>(*c)) * 1099511628211ull;
            hash = (hash ^ '\n') * 1099511628211ull;
        }
        line = end + 1;
    }
    out.positions = Eigen::Map<const Eigen::VectorXd>(positions.data(), static_cast<Eigen::Index>(positions.size()));
    out.face_hash = hash;
    return out;
}

void check_regular_file(const std::string& path) {
    struct stat info {};
    if (::stat(path.c_str(), &info) != 0) throw InputError(path, "file not found");
    if (!S_ISREG(info.st_mode)) throw InputError(path, "not a regular file");
}

}  // namespace

ObjPositions read_obj_positions(const std::string& path) {
    check_regular_file(path);
    ObjPositions out = scan_obj(path, read_file(path));
    if (out.positions.size() == 0) throw InputError(path, "no vertices");
    return out;
}

Mesh read_obj(const std::string& path) {
    check_regular_file(path);
    std::string text = read_file(path);
    const ObjPositions scanned = scan_obj(path, text);
    const Eigen::VectorXd& positions = scanned.positions;

    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    config.vertex_color = false;
    tinyobj::ObjReader reader;
    if (!reader.ParseFromString(text, "", config)) {
        std::string message = reader.Error();
        while (!message.empty() && (message.back() == '\n' || message.back() == '\r')) message.pop_back();
        for (char& c : message)
            if (c == '\n') c = ' ';
        throw InputError(path, "unreadable OBJ: " + (message.empty() ? std::string("parse error") : message));
    }
    const auto& attrib = reader.GetAttrib();
    if (positions.size() == 0) throw InputError(path, "no vertices");
    if (attrib.vertices.size() != static_cast<size_t>(positions.size())) throw InputError(path, "vertex lines could not be matched up");

    Mesh mesh;
    mesh.positions = positions;
    mesh.face_hash = scanned.face_hash;

    size_t triangle_count = 0;
    for (const auto& shape : reader.GetShapes()) triangle_count += shape.mesh.num_face_vertices.size();
    mesh.faces.resize(3, static_cast<Eigen::Index>(triangle_count));
    Eigen::Index t = 0;
    const int vertex_count = mesh.vertex_count();
    for (const auto& shape : reader.GetShapes()) {
        size_t offset = 0;
        for (unsigned char arity : shape.mesh.num_face_vertices) {
            if (arity != 3) throw InputError(path, "face is not a triangle after triangulation");
            for (int k = 0; k < 3; ++k) {
                int index = shape.mesh.indices[offset + k].vertex_index;
                if (index < 0 || index >= vertex_count) throw InputError(path, "face refers to a missing vertex");
                mesh.faces(k, t) = index;
            }
            offset += 3;
            ++t;
        }
    }
    return mesh;
}

std::string obj_text(const Eigen::Ref<const Eigen::VectorXd>& positions, const Eigen::Matrix3Xi& faces) {
    std::string out;
    out.reserve(static_cast<size_t>(positions.size()) * 12 + static_cast<size_t>(faces.cols()) * 24);
    char line[128];
    for (Eigen::Index i = 0; i + 2 < positions.size(); i += 3) {
        // Shortest text that reads back to the same double: exact round trips, compact files.
        char* cursor = line;
        *cursor++ = 'v';
        for (int axis = 0; axis < 3; ++axis) {
            *cursor++ = ' ';
            cursor = std::to_chars(cursor, line + sizeof line, positions[i + axis]).ptr;
        }
        *cursor++ = '\n';
        out.append(line, static_cast<size_t>(cursor - line));
    }
    for (Eigen::Index f = 0; f < faces.cols(); ++f) {
        int n = std::snprintf(line, sizeof line, "f %d %d %d\n", faces(0, f) + 1, faces(1, f) + 1, faces(2, f) + 1);
        out.append(line, static_cast<size_t>(n));
    }
    return out;
}

void write_obj(const std::string& path, const Eigen::Ref<const Eigen::VectorXd>& positions, const Eigen::Matrix3Xi& faces,
               Existing existing) {
    write_file_atomically(path, obj_text(positions, faces), existing);
}

}  // namespace apathy
