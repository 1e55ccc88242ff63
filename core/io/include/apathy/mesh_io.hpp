#pragma once
// Wavefront OBJ in and out. Reading goes through tinyobjloader; a line scan first
// checks every `v` line so that NaN/Inf or malformed numbers are reported with their
// line (tinyobjloader silently reads them as 0).
#include "apathy/atomic_file.hpp"
#include "apathy/dataset.hpp"  // kMaxCoordinate

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace apathy {

struct Mesh {
    Eigen::VectorXd positions;  ///< 3N, x,y,z interleaved
    Eigen::Matrix3Xi faces;     ///< triangles, 0-based; empty for a point set
    uint64_t face_hash = 0;     ///< of the face lines' text, as ObjPositions::face_hash
    int vertex_count() const { return static_cast<int>(positions.size() / 3); }
};

/// Reads an OBJ file (polygons are triangulated). Throws InputError naming the file
/// (and line) when it is missing, unreadable, or holds a non-finite coordinate.
Mesh read_obj(const std::string& path);

/// Vertex positions only (faces are not parsed) and a hash of the face lines: what a dataset
/// needs from its second and later files, whose topology must match the first's.
struct ObjPositions {
    Eigen::VectorXd positions;
    uint64_t face_hash = 0;
};
ObjPositions read_obj_positions(const std::string& path);

/// Serialises positions (and faces, when non-empty) as OBJ text; coordinates are written in
/// the shortest form that reads back exactly.
std::string obj_text(const Eigen::Ref<const Eigen::VectorXd>& positions, const Eigen::Matrix3Xi& faces);

/// Writes an OBJ file atomically (see write_file_atomically).
void write_obj(const std::string& path, const Eigen::Ref<const Eigen::VectorXd>& positions, const Eigen::Matrix3Xi& faces,
               Existing existing = Existing::keep);

}  // namespace apathy
