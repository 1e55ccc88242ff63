#pragma once
// Everything the viewer shows, as one plain struct, and the actions the panels perform on it.
// No GL and no ImGui here: every click and drag is a function that tests can call.
#include "camera.hpp"

#include "apathy/face_detection.hpp"
#include "apathy/image.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/model.hpp"
#include "apathy/morph.hpp"
#include "apathy/photo_texture.hpp"
#include "apathy/star.hpp"

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace apathy::viewer {

struct DisplayOptions {
    bool wireframe = false;
    bool landmarks = false;
    bool heat_map = false;  ///< colour by distance from the person's apathy shape
    float heat_max_mm = 6;  ///< top of the heat-map scale
    bool show_ui = true;
};

/// The "Fit photo" panel's state: a photo, its faces, the chosen face's 68 landmarks, and the
/// camera fitted to them. While `shown`, the mesh is drawn over the photo through that camera;
/// `textured` colours the face from the photo (seen from any view); `edit` shows the photo
/// itself edited to the current expression instead (Fig. 7 in the photo).
struct PhotoFit {
    std::string path;
    Image image;
    std::vector<FaceBox> faces;  ///< dlib's, most confident first (empty with a .pts file)
    int face = 0;                ///< the chosen one
    Eigen::Matrix2Xd points;     ///< 2 x 68, pixels (from a .pts file or dlib)
    std::string points_from;
    bool fitted = false, shown = false, textured = false, edit = false;
    /// How the points are fitted: as a detector's by default (synthetic points that are the
    /// model's own vertices take exact_point_options()).
    LandmarkFitOptions fit_options;
    PhotoCamera camera;
    double reprojection_error_px = 0;
    Eigen::VectorXd fitted_shape;   ///< 3N: the source of the texture and of the edit
    Eigen::VectorXd fitted_person;  ///< the person coefficients the fit gave
    Eigen::Matrix3Xf texture;       ///< per-vertex colours from the photo (3 x N)
    Image edited;                   ///< the photo edited to the current shape (while `edit`)
    /// What every edit of this fit shares (made on the first edit), with the model it refers to.
    std::shared_ptr<const PhotoEditor> editor;
    std::shared_ptr<const Model> editor_model;
    bool edited_stale = true;
    uint64_t edited_person_version = 0, edited_expression_version = 0;  ///< of the face `edited` shows
    uint64_t generation = 0;                                            ///< changes with the image shown, so the renderer re-uploads it
    uint64_t texture_generation = 0;
};

struct AppState {
    std::shared_ptr<const Model> model;
    std::string model_source;  ///< a model path, a dataset folder, or "builtin"

    // Person: the coefficients u2, and the weights over training persons that made them
    // (empty after a random person).
    Eigen::VectorXd person;
    Eigen::VectorXd person_weights;  ///< P, summing to one
    int morph_a = 0, morph_b = 1;
    float morph_t = 0;

    // Expression: the coefficients u3 (the truth), and the emotion slider's state.
    Eigen::VectorXd expression;
    int emotion = 0;  ///< index into model->star().lines
    float strength = 0;

    DisplayOptions display;
    Camera camera;
    PhotoFit photo;
    std::string error;  ///< shown in the window; the state stays as it was
    std::string status;

    // How often the person and the expression have changed. What shows the face (the mesh view,
    // the photo edit) keeps the counts it last showed and catches up when they differ: drawing
    // reads a const state, and two views of one state never clear each other's flags.
    uint64_t person_version = 1, expression_version = 1;
};

/// A fresh state for a model: person p000, expression at apathy (or the mean expression when
/// the model has no star), camera framed on the mean shape.
AppState make_state(std::shared_ptr<const Model> model, std::string source);

/// Frames the camera from the front on a shape's bounding box: a sphere of `radius_share` of its
/// diagonal fills the view (0.4 shows the whole head; less frames the face closer).
void frame_shape(Camera& camera, const Eigen::VectorXd& shape, double radius_share = 0.4);

/// The camera from the front, framed on the current face (the View panel's reset, key F); the pan
/// is undone too.
void reset_view(AppState& s);

// Person actions (weights are renormalised to sum to one). Each turns the photo's texture off:
// its colours belong to the fitted face.
void select_person(AppState& s, int person);
void set_person_weights(AppState& s, const Eigen::VectorXd& weights);
void set_person_weight(AppState& s, int person, double weight);  ///< the others scale to keep the sum at one
void morph_persons(AppState& s, int a, int b, float t);
void random_person(AppState& s, uint64_t seed);  ///< u2 drawn from the training persons' Gaussian
/// Whether the person shown is the A-to-B morph of the Person panel (not a pick, a mix or random).
bool shows_morph(const AppState& s);
/// The training persons whose ID contains `filter` (case-insensitive; all for ""), in the model's
/// order: the Person panel's list and the A and B pickers.
std::vector<int> persons_matching(const Model& model, const std::string& filter);
/// The training person shown, or -1: a mix, a morph, a random person or a photo fit (whose
/// weights may favour one training person, though its face is its own).
int shown_training_person(const AppState& s);
/// What the Person panel says the face is: "p014", "p012 to p050 at 0.30", "a mix of 3 persons",
/// "a random person", or after a photo fit "fitted to the photo" ("p014, fitted to the photo" when
/// the fit chose a training person).
std::string person_text(const AppState& s);
/// The name exports give the person: a training person's, "fitted to PHOTO.jpg" (after the
/// training person's name when the fit chose one), "person mix" or "random person".
std::string person_name(const AppState& s);

// Expression actions.
int axis_count(const AppState& s);
double axis_value(const AppState& s, int axis);
void set_axis(AppState& s, int axis, double value);
/// Range of an axis slider, symmetric about apathy (0): half as far again as the farthest training
/// expression along it.
void axis_range(const AppState& s, int axis, float& lo, float& hi);
void set_emotion_strength(AppState& s, int emotion, float strength);
void set_apathy(AppState& s);
void set_training_expression(AppState& s, int expression);
void set_neutral(AppState& s);
/// The Fig. 1 plot: expression coordinates (dims i, j of u3) of the training expressions, and
/// a click at (x, y) moves those two coordinates of the current expression there.
void set_plot_point(AppState& s, int dim_x, int dim_y, double x, double y);
/// The training expression whose dot in the plot (dims i, j) is nearest to (x, y), if it is within
/// `radius` (in the plot's coordinates), else -1: a click on a dot selects that expression.
int training_dot_at(const AppState& s, int dim_x, int dim_y, double x, double y, double radius_x, double radius_y);
/// Where the current expression sits: nearest emotion line and strength.
StarReading current_reading(const AppState& s);
/// The Expression panel's read-out of a reading: "now: happiness 2.50, on its line",
/// "now: happiness 2.50, 18% off the star", "now: neutral", "now: between happiness and surprise",
/// "now: no clear emotion (nearest happiness, surprise)".
std::string reading_text(const StarReading& r);

// Photo actions: errors go to s.error and leave the state as it was.
/// Loads a photo and its landmarks: from `pts_path` when given, else found with dlib.
void open_photo(AppState& s, const std::string& image_path, const std::string& pts_path = "");
/// Fits camera, person and expression to the photo's landmarks (the fit options' method, prop2 by
/// default), shows the mesh over the photo, and sets the person and expression so the sliders go
/// on from the fitted face.
void fit_photo(AppState& s);
/// The photo fit's camera (auto, orthographic or pinhole); a fitted photo is fitted again with it.
void set_photo_camera(AppState& s, CameraModel camera);
/// Back to the orbit camera (the fitted person and expression stay).
void hide_photo(AppState& s);
/// Picks another of the photo's detected faces (its landmarks; fit again to use it).
void choose_photo_face(AppState& s, int face);
/// The photo edited to the current shape, recomputed when the shape changed (call before drawing).
void update_photo_edit(AppState& s);
/// Writes the edited photo (PNG, atomically); errors go to s.error.
void export_edited_photo(AppState& s, const std::string& path, Existing existing);

/// Writes the current person's blendshapes as .glb (export-gltf's: the apathy face and one morph
/// target per emotion, with the pursuit axes when `axes`); errors go to s.error.
void export_gltf(AppState& s, const std::string& path, bool axes, Existing existing);

/// Shape (3N) of the current state, and the person's apathy shape (for the heat map).
Eigen::VectorXd current_shape(const AppState& s);

}  // namespace apathy::viewer
