#pragma once
// A linear face model as the ICT-FaceKit defines one: a neutral mesh, identity modes and named
// expression shapes, each a displacement from the neutral. It comes from a user's kit checkout
// (read_facekit) or from the compact derivative built into apathy (assets/ict/face.npz, MIT, see
// assets/ict/README.md), and every cohort drawn from it is linear in its shapes.
#include "apathy/dataset.hpp"

#include <Eigen/Core>
#include <set>
#include <string>
#include <vector>

namespace apathy {

/// Which of the kit's vertices a face is made of (the kit README's vertex ranges).
enum class IctRegion {
    face,    ///< [0:9408]: the face area
    narrow,  ///< [0:6705]: the narrow face area
    head,    ///< [0:24590]: face, head and neck, mouth and eye sockets, gums and tongue, teeth, eyeballs
    full,    ///< all 26,719 (adds lacrimal fluid, eye blend, occlusion and eyelash layers)
};
IctRegion parse_ict_region(const std::string& name);

struct FaceKit {
    Eigen::VectorXd neutral;                  ///< 3N, millimetres
    std::vector<std::string> identity_names;  ///< identity000, identity001, ...
    Eigen::MatrixXd identity;                 ///< 3N x I: one unit of each identity mode
    std::vector<std::string> shape_names;     ///< expression shapes (jawOpen, mouthSmile_L, ...), sorted
    Eigen::MatrixXd shapes;                   ///< 3N x S: each shape at activation 1
    Eigen::Matrix3Xi faces;                   ///< triangles (the kit's quads split 0-1-2, 0-2-3)
    Eigen::Matrix2Xd uv;                      ///< texture coordinates (the kit's UV layout)
    Eigen::Matrix3Xi face_uv;                 ///< per triangle corner, an index into uv
    VertexParts parts;                        ///< skin, lips, mouth, eye_socket, gums, teeth, sclera, iris, pupil, other
    std::vector<int> landmarks;               ///< the Multi-PIE 68 points (iBUG order)

    int vertex_count() const { return static_cast<int>(neutral.size() / 3); }
    /// Column of a named expression shape; InputError naming `source` when the kit lacks it.
    int shape_index(const std::string& name, const std::string& source) const;
};

/// Reads a kit checkout (the folder holding FaceXModel/ and README.md): the generic neutral mesh
/// with its UVs and materials, every identity mode present, and the expression shapes named in
/// `shape_names` (every one the kit has when empty), cut to `region`. InputError naming the file
/// for a missing or malformed kit file.
FaceKit read_facekit(const std::string& facekit_dir, IctRegion region, const std::set<std::string>& shape_names = {});

/// The kit README's Multi-PIE 68 landmark vertex indices.
std::vector<int> read_ict_landmarks(const std::string& readme_path);

/// Resolution of the asset's displacements (int16) and of its neutral mesh (int32), in mm.
constexpr double kAssetDisplacementMm = 0.01;
constexpr double kAssetNeutralMm = 0.0001;

/// The asset archive (a zlib-compressed .npz that numpy reads, see assets/ict/README.md) of a kit
/// checkout's head region with all its identity modes and expression shapes. The same kit gives
/// the same bytes.
std::string build_face_asset(const std::string& facekit_dir);
/// Reads an asset archive; InputError naming `source` when it is not one.
FaceKit read_face_asset(const std::string& bytes, const std::string& source);
/// The asset built into apathy (assets/ict/face.npz, embedded at build time), read once.
const FaceKit& builtin_face();
/// The embedded asset's bytes, as committed.
std::string builtin_face_asset_bytes();

}  // namespace apathy
