#pragma once
// A person's face as glTF 2.0 blendshapes (.glb): the apathy face as the base mesh and one morph
// target per emotion, for Blender, three.js and game engines (docs/GLTF.md).
#include "apathy/atomic_file.hpp"
#include "apathy/model.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace apathy {

struct BlendshapeOptions {
    bool axes = false;  ///< add the apathy-centred pursuit axes as targets ("axis_1", ...)
    std::string name;   ///< the mesh's and node's name (e.g. the person's ID)
};

/// What the .glb holds, in the model's units (millimetres) and vertex order, x,y,z interleaved.
/// The face is affine along each emotion line, so base + w * target is exactly the face at the
/// point w of the way from apathy to the line's strongest training level: w = 1 is that level
/// (strength 4), 0 < w < 1 the weaker levels (at `level_weights`), w > 1 extrapolates and w < 0
/// is the conjugate side.
struct Blendshapes {
    std::string name;
    Eigen::VectorXd base;                   ///< 3N: the person at the point of apathy
    std::vector<std::string> target_names;  ///< emotion names, then axis_1..axis_K
    std::vector<Eigen::VectorXd> targets;   ///< 3N displacements from the base
    /// Per emotion target, the weight that gives each training level (1 for the strongest).
    std::vector<std::vector<std::pair<int, double>>> level_weights;
};

/// The blendshapes of person coefficients u2. InputError when the model has no star (no emotion
/// levels), or no pursuit axes and options.axes is set.
Blendshapes make_blendshapes(const Model& model, const Eigen::VectorXd& u2, const BlendshapeOptions& options = {});

/// The binary glTF: positions, normals, vertex colours from the parts' materials (when the model
/// has parts), triangles, one morph target (POSITION and NORMAL displacements) per blendshape,
/// named in mesh.extras.targetNames, and the landmark vertex sets, level weights and units in
/// mesh.extras.apathy. The node scales millimetres to glTF's metres.
std::string glb_bytes(const Model& model, const Blendshapes& shapes);
void write_glb(const std::string& path, const Model& model, const Blendshapes& shapes, Existing existing = Existing::keep);

}  // namespace apathy
