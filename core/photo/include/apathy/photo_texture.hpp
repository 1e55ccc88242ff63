#pragma once
// The photo on the fitted face (paper Sec. VI, Fig. 6b) and the photo edited to a new expression
// (Fig. 7 in the photo itself). Both rasterise the mesh on the CPU at the photo's own pixels
// through the fitted scaled-orthographic camera, so that a round trip returns the photo's pixels
// exactly and every pixel the face does not move is left as it was.
#include "apathy/image.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/model.hpp"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace apathy {

/// The front-most triangle at every pixel centre (x, y integers, the photo's pixel grid) of a
/// shape seen through a camera, with its barycentric weights and depth (larger is nearer).
struct Raster {
    int width = 0, height = 0;
    std::vector<int> triangle;  ///< per pixel, row-major; -1 where no triangle is
    std::vector<Eigen::Vector3f> weights;
    std::vector<float> depth;
    int at(int x, int y) const { return triangle[static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)]; }
};
Raster rasterize(const Eigen::VectorXd& shape, const Eigen::Matrix3Xi& faces, const OrthoCamera& camera, int width, int height);

struct PhotoVisibility {
    /// A vertex is seen when no other surface is in front of it at its pixel (within
    /// `depth_tolerance_mm`) and its surface faces the camera more steeply than `grazing_degrees`
    /// from edge-on, inside the photo.
    double depth_tolerance_mm = 1.5;
    double grazing_degrees = 15;
    /// Only the face takes the photo's colours: over the scalp and the neck (the part "head")
    /// a photo shows hair and clothes, not skin.
    bool face_only = true;
};

/// The fitted face coloured from its photo.
struct FaceTexture {
    Eigen::Matrix3Xf vertex_colours;  ///< 0..1: the photo where seen, the part's material elsewhere
    std::vector<char> seen;           ///< per vertex
    Image atlas;                      ///< in the model's UV layout (empty when the model has none)
    Eigen::Matrix2Xd atlas_uv;        ///< the atlas's texture coordinates, [0, 1]^2, per model uv
    Eigen::Matrix3Xi atlas_face_uv;   ///< per triangle, its corners' indices into atlas_uv
    int seen_count() const;
};

/// Colours the shape (3N, the fitted face) from `photo` through `camera`. With the model's UVs,
/// also paints an atlas: one `tile_pixels` square per UV tile, plus one for the eyes (which the
/// kit's layout stacks on the face's tile; tile_pixels 0: no atlas). What the photo never saw (teeth behind closed lips,
/// the far cheek) takes the part's material colour, scaled to the photo's skin exposure.
FaceTexture extract_texture(const Model& model, const Eigen::VectorXd& shape, const OrthoCamera& camera, const Image& photo,
                            int tile_pixels = 512, const PhotoVisibility& visibility = {});

/// Writes `path` (OBJ with vt where there is an atlas, per-vertex colours "v x y z r g b" where
/// not), its .mtl and the atlas as a PNG beside it (same stem), each atomically.
void write_textured_obj(const std::string& path, const Eigen::VectorXd& shape, const Eigen::Matrix3Xi& faces, const FaceTexture& texture,
                        Existing existing = Existing::keep);
/// The files write_textured_obj writes: the OBJ, its .mtl and, with an atlas, the PNG.
std::vector<std::string> textured_obj_paths(const std::string& path, bool atlas);

struct PhotoEditOptions {
    /// In the edit, every surface the photo shows keeps its own pixels, edge-on ones and hair
    /// included (they are where they were); only what was hidden takes a material.
    PhotoVisibility visibility{3.0, 0.0, false};
    double moved_mm = 1.0;   ///< a vertex moved this far is wholly re-rendered; less, in part
    int feather_pixels = 4;  ///< box-blur radius of the blend mask (applied twice)
};

/// The photo with the fitted face (`fitted`, 3N) changed to `edited` (3N, same person and camera):
/// the edited face is rendered with the photo's own pixels, sampled where the fitted face's
/// surface was seen (projective texturing at the fitted pose), and the part's material where it
/// was not (an opened mouth's teeth and interior), then blended into the photo with a feathered
/// mask that is zero wherever the face does not move. `fitted == edited` returns the photo.
Image edit_photo(const Model& model, const Eigen::VectorXd& fitted, const Eigen::VectorXd& edited, const OrthoCamera& camera,
                 const Image& photo, const PhotoEditOptions& options = {});

/// The edited face's re-render alone, before blending, and where it covers (for tests and tools).
struct PhotoRender {
    Image image;               ///< RGBA, alpha 255 where the face covers
    std::vector<float> moved;  ///< per pixel, 0..1: how much the face moved there
};
PhotoRender render_with_photo(const Model& model, const Eigen::VectorXd& fitted, const Eigen::VectorXd& edited, const OrthoCamera& camera,
                              const Image& photo, const PhotoEditOptions& options = {});

}  // namespace apathy
