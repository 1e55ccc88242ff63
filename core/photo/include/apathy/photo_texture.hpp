#pragma once
// The photo on the fitted face (paper Sec. VI, Fig. 6b) and the photo edited to a new expression
// (Fig. 7 in the photo itself). Both rasterise the mesh on the CPU at the photo's own pixels
// through the fitted scaled-orthographic camera, so that a round trip returns the photo's pixels
// exactly and every pixel the face does not move is left as it was.
#include "apathy/image.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/model.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace apathy {

/// The front-most triangle at every pixel centre (x, y integers, the photo's pixel grid) of a
/// shape seen through a camera, with its barycentric weights and depth (larger is nearer).
struct Raster {
    int width = 0, height = 0;
    std::vector<int> triangle;             ///< per pixel, row-major; -1 where no triangle is
    std::vector<Eigen::Vector3f> weights;  ///< per pixel, where a triangle is (undefined elsewhere)
    std::vector<float> depth;
    int at(int x, int y) const { return triangle[static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)]; }
};
Raster rasterize(const Eigen::VectorXd& shape, const Eigen::Matrix3Xi& faces, const PhotoCamera& camera, int width, int height);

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

/// Where a vertex's colour came from: the photo (seen there), its mirror partner across the
/// face's midline (seen), a smooth fill from the part's seen vertices (the far cheek, the scalp
/// and neck in the skin's tone), or the part's material in the photo's light (the mouth's inside).
enum class TextureSource : uint8_t { photo, mirror, fill, material };

/// The fitted face coloured from its photo.
struct FaceTexture {
    Eigen::Matrix3Xf vertex_colours;    ///< 0..1, every vertex (see `source`)
    std::vector<char> seen;             ///< per vertex: the photo shows it, and no occluder covers it
    std::vector<TextureSource> source;  ///< per vertex
    Image atlas;                        ///< in the model's UV layout (empty when the model has none)
    Eigen::Matrix2Xd atlas_uv;          ///< the atlas's texture coordinates, [0, 1]^2, per model uv
    Eigen::Matrix3Xi atlas_face_uv;     ///< per triangle, its corners' indices into atlas_uv
    int seen_count() const;
};

/// Colours the shape (3N, the fitted face) from `photo` through `camera`. With the model's UVs,
/// also paints an atlas: one `tile_pixels` square per UV tile, plus one for the eyes (which the
/// kit's layout stacks on the face's tile; tile_pixels 0: no atlas). Occluders (find_occluders,
/// strict) give no colour; what the photo never saw is filled (TextureSource): no dark default,
/// no hair or background on the skin.
FaceTexture extract_texture(const Model& model, const Eigen::VectorXd& shape, const PhotoCamera& camera, const Image& photo,
                            int tile_pixels = 512, const PhotoVisibility& visibility = {});

/// Writes `path` (OBJ with vt where there is an atlas, per-vertex colours "v x y z r g b" where
/// not), its .mtl and the atlas as a PNG beside it (same stem), each atomically.
void write_textured_obj(const std::string& path, const Eigen::VectorXd& shape, const Eigen::Matrix3Xi& faces, const FaceTexture& texture,
                        Existing existing = Existing::keep);
/// The files write_textured_obj writes: the OBJ, its .mtl and, with an atlas, the PNG.
std::vector<std::string> textured_obj_paths(const std::string& path, bool atlas);

struct PhotoEditOptions {
    /// In the edit, every surface the photo shows keeps its own pixels, edge-on ones and hair
    /// included (they are where they were); only what was hidden takes the filled texture.
    PhotoVisibility visibility{3.0, 0.0, false};
    double moved_mm = 1.0;  ///< a vertex moved this far is wholly re-rendered; less, in part
    /// What lies in front of the skin (hair, a hat's brim, a hand, marks drawn on the photo) stays
    /// where it is and on top: find_occluders.
    bool keep_occluders = true;
    /// The re-rendered face is blended in the gradient domain (its gradients, the photo's colours
    /// at the edit's border; pixels the face uncovers filled smoothly from around them). Off: the
    /// older feathered alpha blend.
    bool gradient_blend = true;
    int feather_pixels = 4;  ///< the alpha blend's box-blur radius (applied twice)
};

/// Pixels (row-major, the photo's size) in front of the fitted face's skin, scalp or neck that are
/// not skin: colours far from a skin model learned from the fitted face's own seen centre
/// (chromaticity beyond `spread` robust deviations, or darker than `dark_share` of the skin's
/// median), away from the brows, eyes, nose and mouth (which are neither skin-coloured nor
/// occluders, unless an occluder found outside them runs on into them in a colour no skin has),
/// without patches smaller than a 500th of the skin (a fold's shadow) and grown by one pixel.
/// Paint over the skin (one exact colour filling whole neighbourhoods over 40 pixels or more: a
/// drawn bar or box) is an occluder whatever its colour.
/// Each is kInFrontOfFace (over the face's skin: hair, a hat, a hand, a mark) or kInFrontOfHead
/// (over the scalp or neck: hair, a collar, which the face itself may move in front of). Empty
/// when the photo shows too little skin to learn from. The edit keeps them in place; the texture
/// (stricter: 4 and 0.5) takes none of their colours.
constexpr char kInFrontOfFace = 1, kInFrontOfHead = 2;
/// The edit's limits (the texture's are stricter): a dark hat's brim or hair is under 0.3 of the
/// lit skin, a fold's shadow rarely. On the forehead (the skin above the eyes) the dark share is at
/// least kOccluderForeheadDarkShare: a brim or fringe in the skin's own hue over darker skin is
/// under half its brightness, and the forehead's shallow folds are not.
constexpr double kOccluderSpread = 6.0, kOccluderDarkShare = 0.25, kOccluderForeheadDarkShare = 0.5;
std::vector<char> find_occluders(const Model& model, const Eigen::VectorXd& fitted, const PhotoCamera& camera, const Image& photo,
                                 double spread = kOccluderSpread, double dark_share = kOccluderDarkShare);

/// A rectangle of pixels, [x0, x1) x [y0, y1).
struct PixelWindow {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
};

/// The edited face's re-render, before blending, and what the blend needs to know of it.
struct PhotoRender {
    Image image;                     ///< RGBA, alpha 255 where the face covers
    std::vector<float> moved;        ///< per pixel, 0..1: how much the face moved there
    std::vector<char> occluder;      ///< per pixel: the occluders kept on top (empty when none are kept)
    std::vector<char> uncovered;     ///< per pixel: the fitted face covered it, the edited face moved off it
    std::vector<char> inside_mouth;  ///< per pixel: the edited face shows its mouth's inside, teeth or gums
    PixelWindow window;              ///< every pixel the edit may change lies inside (empty: none)
};

/// The edits of one fitted photo: what does not depend on the new expression (the photo's view of
/// the fitted face, its occluders, the filled texture) is found once, so that each new expression
/// (a slider step in the viewer) costs only its own render and blend. It refers to `model`, which
/// must outlive it; copies share their state.
class PhotoEditor {
public:
    PhotoEditor(const Model& model, Eigen::VectorXd fitted, const PhotoCamera& camera, Image photo, const PhotoEditOptions& options = {});
    /// The photo edited to `edited` (3N): see edit_photo.
    Image edit(const Eigen::VectorXd& edited) const;
    /// The same into `out`, whose pixels are reused when it already has the photo's size (a live
    /// edit's frames: no fresh memory per step). `out` is untouched when the shape is rejected.
    void edit(const Eigen::VectorXd& edited, Image& out) const;
    /// The re-render alone: see render_with_photo.
    PhotoRender render(const Eigen::VectorXd& edited) const;
    const Image& photo() const;

private:
    struct State;
    std::shared_ptr<const State> state_;
};

/// The photo with the fitted face (`fitted`, 3N) changed to `edited` (3N, same person and camera):
/// the edited face is rendered with the photo's own pixels, sampled where the fitted face's
/// surface was seen (projective texturing at the fitted pose), and a filled texture where it was
/// not (the mirror side, a smooth fill from the seen skin, or the part's material in the photo's
/// light for an opened mouth), then blended into the photo (see PhotoEditOptions) wherever the
/// face moves. Occluders keep their pixels exactly. `fitted == edited` returns the photo.
Image edit_photo(const Model& model, const Eigen::VectorXd& fitted, const Eigen::VectorXd& edited, const PhotoCamera& camera,
                 const Image& photo, const PhotoEditOptions& options = {});

/// The edited face's re-render alone, before blending, and where it covers.
PhotoRender render_with_photo(const Model& model, const Eigen::VectorXd& fitted, const Eigen::VectorXd& edited, const PhotoCamera& camera,
                              const Image& photo, const PhotoEditOptions& options = {});

/// Holes and specks in an edit: the share of the changed pixels whose luminance lies far (more
/// than 0.16) from the median of their 5 x 5 neighbourhood, by more (0.1) than the photo's own
/// pixel there lies from its neighbourhood. `ignored` (per pixel, or empty): pixels not counted,
/// e.g. mouth_pixels (an opened mouth's teeth in its dark inside are not specks). 0 when nothing
/// changed.
double speckle_fraction(const Image& photo, const Image& edited, const std::vector<char>& ignored = {});
/// Pixels where the shape seen through the camera shows the inside of its mouth, teeth or gums,
/// and the two pixels beside them (the lips' inner edge).
std::vector<char> mouth_pixels(const Model& model, const Eigen::VectorXd& shape, const PhotoCamera& camera, int width, int height);

}  // namespace apathy
