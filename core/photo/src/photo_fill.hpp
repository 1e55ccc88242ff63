#pragma once
// (Private to apathy::photo.) A colour for every vertex of a fitted face, the parts the photo
// never showed included: the photo where a vertex was seen, else its mirror partner's colour
// where that was seen, else a smooth fill over the mesh from the part's seen vertices; parts the
// photo showed nothing of (teeth and the mouth behind closed lips) take their material, lit as
// the photo's skin is lit and darker deeper in the mouth. The texture and the edit both use it,
// so neither has a dark default anywhere.
#include "photo_view.hpp"

#include <Eigen/Core>
#include <vector>

namespace apathy::photo_detail {

/// First-order spherical-harmonic light on the photo's skin: colour = a + B n (per channel),
/// n the surface normal in the camera's frame, fitted by least squares on the seen skin.
struct PhotoLight {
    Eigen::Matrix<float, 3, 4> coefficients = Eigen::Matrix<float, 3, 4>::Zero();
    bool fitted = false;
    Eigen::Vector3f skin_at(const Eigen::Vector3f& camera_normal) const;
};

/// Per-vertex unit normals of `shape` in the camera's frame (x right, y up, z towards the camera).
Eigen::Matrix3Xf camera_normals(const Eigen::VectorXd& shape, const Eigen::Matrix3Xi& faces, const PhotoCamera& camera);

struct FilledColours {
    Eigen::Matrix3Xf colour;            ///< 0..1 per vertex; for `material` vertices, the albedo ratio to skin (unlit)
    std::vector<TextureSource> source;  ///< per vertex
    std::vector<float> cavity;          ///< per vertex, 1 at the lips, less deeper in the mouth
    PhotoLight light;
    /// A vertex's colour for a surface facing `camera_normal`: the filled colour, or the material lit.
    Eigen::Vector3f at(Eigen::Index v, const Eigen::Vector3f& camera_normal) const;
};

/// `seen[v]`: the photo shows vertex v (and no occluder covers its pixel). `normals`: the shape's
/// camera-frame normals (for the light fit).
FilledColours fill_colours(const Model& model, const PhotoView& view, const Image& photo, const std::vector<char>& seen,
                           const Eigen::Matrix3Xf& normals);

}  // namespace apathy::photo_detail
