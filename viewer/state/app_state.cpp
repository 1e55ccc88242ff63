#include "app_state.hpp"

#include "apathy/reading.hpp"

#include "apathy/error.hpp"
#include "apathy/face_detection.hpp"
#include "apathy/gltf_export.hpp"
#include "apathy/photo_texture.hpp"
#include "apathy/pts.hpp"
#include "apathy/random.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace apathy::viewer {
namespace {

const Model& model_of(const AppState& s) {
    if (!s.model) throw Error("viewer: no model loaded");
    return *s.model;
}

/// The emotion slider follows the expression wherever it moved (axes, plot, a fit): the nearest
/// line and the strength along it.
void follow_expression(AppState& s) {
    const Model& m = model_of(s);
    if (!m.star().available) return;
    const StarReading r = read_face(m, s.person, s.expression);
    if (r.line < 0) return;
    s.emotion = r.line;
    s.strength = static_cast<float>(r.strength);
}

}  // namespace

void frame_shape(Camera& camera, const Eigen::VectorXd& shape, double radius_share) {
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
    for (Eigen::Index v = 0; v < shape.size() / 3; ++v) {
        lo = lo.cwiseMin(shape.segment<3>(3 * v));
        hi = hi.cwiseMax(shape.segment<3>(3 * v));
    }
    const Eigen::Vector3d centre = 0.5 * (lo + hi);
    camera.frame(glm::vec3(centre.x(), centre.y(), centre.z()), static_cast<float>(radius_share * (hi - lo).norm()));
}

namespace {

// Another person: the photo's colours belong to the fitted face (on another head they land on the
// wrong places: a beard down the neck), so the texture goes off.
void person_changed(AppState& s) {
    ++s.person_version;
    s.photo.textured = false;
}

void apply_weights(AppState& s) {
    const Model& m = model_of(s);
    s.person = m.hosvd().person_basis.transpose() * s.person_weights;
    person_changed(s);
}

}  // namespace

AppState make_state(std::shared_ptr<const Model> model, std::string source) {
    AppState s;
    s.model = std::move(model);
    s.model_source = std::move(source);
    const Model& m = *s.model;
    select_person(s, 0);
    s.morph_b = std::min(1, m.person_count() - 1);
    if (m.star().available)
        set_apathy(s);
    else
        s.expression = m.hosvd().expression_basis.colwise().mean().transpose();
    frame_shape(s.camera, m.hosvd().mean_shape);
    ++s.expression_version, ++s.person_version;
    return s;
}

void reset_view(AppState& s) { frame_shape(s.camera, current_shape(s)); }

bool shows_morph(const AppState& s) {
    const Model& m = model_of(s);
    if (s.person_weights.size() != m.person_count() || s.morph_a < 0 || s.morph_b < 0 || s.morph_a >= m.person_count() ||
        s.morph_b >= m.person_count())
        return false;
    Eigen::VectorXd w = Eigen::VectorXd::Zero(m.person_count());
    w[s.morph_a] += 1 - s.morph_t;
    w[s.morph_b] += s.morph_t;
    return (w - s.person_weights).cwiseAbs().maxCoeff() < 1e-9;
}

void select_person(AppState& s, int person) {
    const Model& m = model_of(s);
    if (person < 0 || person >= m.person_count()) throw InputError("no person " + std::to_string(person));
    s.person_weights = Eigen::VectorXd::Zero(m.person_count());
    s.person_weights[person] = 1;
    s.morph_a = person;
    s.morph_t = 0;
    apply_weights(s);
}

void set_person_weights(AppState& s, const Eigen::VectorXd& weights) {
    const Model& m = model_of(s);
    if (weights.size() != m.person_count() || !weights.allFinite()) throw InputError("person weights do not match the model");
    const double sum = weights.sum();
    if (std::abs(sum) < 1e-12) throw InputError("person weights sum to zero");
    s.person_weights = weights / sum;
    apply_weights(s);
}

void set_person_weight(AppState& s, int person, double weight) {
    const Model& m = model_of(s);
    if (person < 0 || person >= m.person_count()) throw InputError("no person " + std::to_string(person));
    if (s.person_weights.size() != m.person_count()) s.person_weights = Eigen::VectorXd::Zero(m.person_count());
    weight = std::clamp(weight, 0.0, 1.0);
    const double others = s.person_weights.sum() - s.person_weights[person];
    Eigen::VectorXd w = s.person_weights;
    if (others > 1e-12)
        w *= (1 - weight) / others;  // the rest keep their proportions
    else if (m.person_count() > 1)
        w.setConstant((1 - weight) / (m.person_count() - 1));
    w[person] = weight;
    s.person_weights = w;
    apply_weights(s);
}

void morph_persons(AppState& s, int a, int b, float t) {
    const Model& m = model_of(s);
    if (a < 0 || b < 0 || a >= m.person_count() || b >= m.person_count()) throw InputError("no such person");
    s.morph_a = a;
    s.morph_b = b;
    s.morph_t = std::clamp(t, 0.0f, 1.0f);
    Eigen::VectorXd w = Eigen::VectorXd::Zero(m.person_count());
    w[a] += 1 - s.morph_t;
    w[b] += s.morph_t;
    s.person_weights = w;
    apply_weights(s);
}

void random_person(AppState& s, uint64_t seed) {
    const Model& m = model_of(s);
    const Eigen::MatrixXd& U2 = m.hosvd().person_basis;
    const Eigen::RowVectorXd mean = U2.colwise().mean();
    const Eigen::MatrixXd centred = U2.rowwise() - mean;
    Eigen::MatrixXd covariance = centred.transpose() * centred / std::max<Eigen::Index>(1, U2.rows() - 1);
    covariance.diagonal().array() += 1e-12;
    const Eigen::MatrixXd root = covariance.llt().matrixL();
    Random random(seed);
    Eigen::VectorXd z(U2.cols());
    for (Eigen::Index i = 0; i < z.size(); ++i) z[i] = random.normal();
    s.person = mean.transpose() + root * z;
    s.person_weights.resize(0);  // no longer a mix of training persons
    person_changed(s);
}

int axis_count(const AppState& s) { return static_cast<int>(model_of(s).pursuit().axes.cols()); }

double axis_value(const AppState& s, int axis) { return model_of(s).expression_to_axes(s.expression)[axis]; }

void set_axis(AppState& s, int axis, double value) {
    const Model& m = model_of(s);
    Eigen::VectorXd c = m.expression_to_axes(s.expression);
    if (axis < 0 || axis >= c.size()) throw InputError("no axis " + std::to_string(axis));
    c[axis] = value;
    s.expression = m.axes_to_expression(c);
    ++s.expression_version;
    follow_expression(s);
}

void axis_range(const AppState& s, int axis, float& lo, float& hi) {
    const Model& m = model_of(s);
    double a = 0, b = 0;  // apathy (0) is always inside
    for (int j = 0; j < m.expression_count(); ++j) {
        const double c = m.expression_to_axes(m.expression_coefficients(j))[axis];
        a = std::min(a, c);
        b = std::max(b, c);
    }
    // Symmetric about apathy, so that zero sits in the middle of every axis's slider.
    const double reach = 1.5 * std::max(-a, b);
    lo = static_cast<float>(-reach);
    hi = static_cast<float>(reach);
}

void set_emotion_strength(AppState& s, int emotion, float strength) {
    const Model& m = model_of(s);
    if (emotion < 0 || emotion >= static_cast<int>(m.star().lines.size())) throw InputError("no emotion line " + std::to_string(emotion));
    s.emotion = emotion;
    s.strength = strength;
    s.expression = m.star().point(emotion, strength);
    ++s.expression_version;
}

void set_apathy(AppState& s) {
    s.expression = model_of(s).apathy_coefficients();
    s.strength = 0;
    ++s.expression_version;
}

void set_training_expression(AppState& s, int expression) {
    const Model& m = model_of(s);
    if (expression < 0 || expression >= m.expression_count()) throw InputError("no expression " + std::to_string(expression));
    s.expression = m.expression_coefficients(expression);
    const auto& label = m.expressions[static_cast<size_t>(expression)];
    const int line = m.star().line_of(label.emotion);
    if (line >= 0) {
        s.emotion = line;
        s.strength = static_cast<float>(label.level);
    }
    ++s.expression_version;
}

void set_neutral(AppState& s) {
    const int n = model_of(s).neutral_index();
    if (n < 0) throw InputError("this model has no neutral expression");
    set_training_expression(s, n);
}

void set_plot_point(AppState& s, int dim_x, int dim_y, double x, double y) {
    if (dim_x < 0 || dim_y < 0 || dim_x >= s.expression.size() || dim_y >= s.expression.size()) throw InputError("no such plot axis");
    s.expression[dim_x] = x;
    s.expression[dim_y] = y;
    ++s.expression_version;
    follow_expression(s);
}

int training_dot_at(const AppState& s, int dim_x, int dim_y, double x, double y, double radius_x, double radius_y) {
    const Eigen::MatrixXd& U3 = model_of(s).hosvd().expression_basis;
    if (dim_x < 0 || dim_y < 0 || dim_x >= U3.cols() || dim_y >= U3.cols()) return -1;
    int best = -1;
    double best_distance = 1;  // in units of the radius: inside the ellipse only
    for (Eigen::Index j = 0; j < U3.rows(); ++j) {
        const double dx = (U3(j, dim_x) - x) / radius_x, dy = (U3(j, dim_y) - y) / radius_y;
        const double d = std::sqrt(dx * dx + dy * dy);
        if (d <= best_distance) best_distance = d, best = static_cast<int>(j);
    }
    return best;
}

std::string reading_text(const StarReading& r) {
    if (r.line < 0) return "";
    if (r.clarity != Clarity::clear) return "now: " + describe_reading(r);
    char text[160];
    // Below half a per cent the face is on its line up to rounding.
    if (r.off_star < 0.005)
        std::snprintf(text, sizeof text, "now: %s, on its line", describe_reading(r).c_str());
    else
        std::snprintf(text, sizeof text, "now: %s, %.0f%% off the star", describe_reading(r).c_str(), 100 * r.off_star);
    return text;
}

StarReading current_reading(const AppState& s) { return read_face(model_of(s), s.person, s.expression); }

Eigen::VectorXd current_shape(const AppState& s) { return model_of(s).synthesize(s.person, s.expression); }

void open_photo(AppState& s, const std::string& image_path, const std::string& pts_path) {
    try {
        PhotoFit photo;
        photo.path = image_path;
        photo.image = read_image(image_path);
        if (!pts_path.empty()) {
            photo.points = read_pts(pts_path);
            check_points_on_photo(photo.points, photo.image.width, photo.image.height, pts_path);
            photo.points_from = pts_path;
        } else {
            photo.faces = detect_faces(photo.image, image_path);
            photo.points = face_landmarks(photo.image, photo.faces, 0, image_path).landmarks;
            photo.points_from = "dlib";
        }
        photo.generation = s.photo.generation + 1;
        s.photo = std::move(photo);
        s.status = "opened " + image_path + " (" + std::to_string(s.photo.points.cols()) + " landmarks from " + s.photo.points_from + ")";
    } catch (const Error& e) {
        s.error = e.what();
    }
}

void fit_photo(AppState& s) {
    if (s.photo.points.cols() == 0) {
        s.error = "open a photo first";
        return;
    }
    try {
        LandmarkFitOptions options = s.photo.fit_options;
        options.least_focal_px = least_focal_px(s.photo.image.width, s.photo.image.height);
        const LandmarkFit fit = fit_landmarks(*s.model, s.photo.points, options);
        s.photo.camera = fit.camera;
        s.photo.reprojection_error_px = fit.reprojection_error_px;
        s.photo.fitted = s.photo.shown = true;
        s.photo.fitted_shape = s.model->synthesize(fit.shape.u2, fit.shape.u3);
        s.photo.texture = extract_texture(*s.model, s.photo.fitted_shape, fit.camera, s.photo.image, 0).vertex_colours;
        ++s.photo.texture_generation;
        s.photo.edited_stale = true;
        s.photo.editor.reset();  // the next edit makes one for this fit
        s.person = s.photo.fitted_person = fit.shape.u2;
        s.person_weights = fit.shape.p2;
        s.expression = fit.shape.u3;
        ++s.person_version, ++s.expression_version;
        follow_expression(s);
        char line[160];
        std::snprintf(line, sizeof line, "fitted: %.2f px reprojection; head %.2f from the mean person (training: up to %.2f)",
                      fit.reprojection_error_px, fit.head_distance, fit.farthest_training_person);
        s.status = line;
    } catch (const Error& e) {
        s.error = e.what();
    }
}

void set_photo_camera(AppState& s, CameraModel camera) {
    if (s.photo.fit_options.camera == camera) return;
    s.photo.fit_options.camera = camera;
    if (s.photo.fitted) fit_photo(s);
}

void hide_photo(AppState& s) { s.photo.shown = false; }

void choose_photo_face(AppState& s, int face) {
    if (face == s.photo.face || face < 0 || face >= static_cast<int>(s.photo.faces.size())) return;
    try {
        s.photo.points = face_landmarks(s.photo.image, s.photo.faces, face, s.photo.path).landmarks;
        s.photo.face = face;
        s.photo.fitted = s.photo.shown = s.photo.textured = s.photo.edit = false;
        s.status = "face " + std::to_string(face) + " chosen: fit to use it";
    } catch (const Error& e) {
        s.error = e.what();
    }
}

void update_photo_edit(AppState& s) {
    if (!s.photo.edit || !s.photo.fitted) return;
    const bool shows_this_face =
        s.photo.edited_person_version == s.person_version && s.photo.edited_expression_version == s.expression_version;
    if (!s.photo.edited_stale && shows_this_face && s.photo.edited.width > 0) return;
    try {
        if (!s.photo.editor || s.photo.editor_model != s.model) {
            s.photo.editor = std::make_shared<const PhotoEditor>(*s.model, s.photo.fitted_shape, s.photo.camera, s.photo.image);
            s.photo.editor_model = s.model;
        }
        s.photo.editor->edit(current_shape(s), s.photo.edited);  // the last edit's pixels reused
        s.photo.edited_stale = false;
        s.photo.edited_person_version = s.person_version;
        s.photo.edited_expression_version = s.expression_version;
        ++s.photo.generation;
    } catch (const Error& e) {
        s.error = e.what();
        s.photo.edit = false;
    }
}

void export_edited_photo(AppState& s, const std::string& path, Existing existing) {
    try {
        if (!s.photo.fitted) throw InputError("fit a photo first");
        update_photo_edit(s);  // the edit shown, unless the shape changed since it was drawn
        const bool shown = s.photo.edit && s.photo.edited.width > 0;
        write_png(shown ? s.photo.edited : edit_photo(*s.model, s.photo.fitted_shape, current_shape(s), s.photo.camera, s.photo.image),
                  path, existing);
        s.status = "saved " + path;
    } catch (const Error& e) {
        s.error = e.what();
    }
}

namespace {
// Whether the person coefficients are the weights' mix of the training persons (not a photo fit's
// own coefficients, whose weights only say which training persons it is near).
bool person_from_weights(const AppState& s) {
    const Model& m = model_of(s);
    if (s.person_weights.size() != m.person_count() || s.person.size() != m.person_rank()) return false;
    const Eigen::VectorXd mixed = m.hosvd().person_basis.transpose() * s.person_weights;
    return (mixed - s.person).norm() <= 1e-9 * std::max(1.0, s.person.norm());
}

// Whether the person shown is the one the photo fit gave (no person action since).
bool person_fitted_to_photo(const AppState& s) {
    return s.photo.fitted && s.photo.fitted_person.size() == s.person.size() && s.photo.fitted_person == s.person;
}
}  // namespace

std::vector<int> persons_matching(const Model& model, const std::string& filter) {
    auto lower = [](std::string text) {
        for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        return text;
    };
    const std::string wanted = lower(filter);
    std::vector<int> found;
    for (int p = 0; p < model.person_count(); ++p)
        if (lower(model.persons[static_cast<size_t>(p)]).find(wanted) != std::string::npos) found.push_back(p);
    return found;
}

int shown_training_person(const AppState& s) {
    if (!person_from_weights(s)) return -1;
    Eigen::Index best = 0;
    return s.person_weights.maxCoeff(&best) > 1 - 1e-9 ? static_cast<int>(best) : -1;
}

std::string person_text(const AppState& s) {
    const Model& m = model_of(s);
    const int person = shown_training_person(s);
    if (person_fitted_to_photo(s))
        return person >= 0 ? m.persons[static_cast<size_t>(person)] + ", fitted to the photo" : "fitted to the photo";
    if (person >= 0) return m.persons[static_cast<size_t>(person)];
    if (!person_from_weights(s)) return "a random person";
    if (shows_morph(s)) {
        char text[128];
        std::snprintf(text, sizeof text, "%s to %s at %.2f", m.persons[static_cast<size_t>(s.morph_a)].c_str(),
                      m.persons[static_cast<size_t>(s.morph_b)].c_str(), s.morph_t);
        return text;
    }
    int used = 0;
    for (int p = 0; p < m.person_count(); ++p) used += std::abs(s.person_weights[p]) > 5e-4;
    return "a mix of " + std::to_string(used) + " persons";
}

std::string person_name(const AppState& s) {
    const int person = shown_training_person(s);
    const std::string training = person >= 0 ? model_of(s).persons[static_cast<size_t>(person)] : "";
    if (person_fitted_to_photo(s))
        return (person >= 0 ? training + " " : "") + "fitted to " + std::filesystem::path(s.photo.path).filename().string();
    if (person >= 0) return training;
    return person_from_weights(s) ? "person mix" : "random person";
}

void export_gltf(AppState& s, const std::string& path, bool axes, Existing existing) {
    try {
        BlendshapeOptions options;
        options.axes = axes;
        options.name = person_name(s);
        const Blendshapes shapes = make_blendshapes(*s.model, s.person, options);
        write_glb(path, *s.model, shapes, existing);
        s.status = "wrote " + path + " (" + std::to_string(shapes.targets.size()) + " morph targets)";
    } catch (const Error& e) {
        s.error = e.what();
    }
}

}  // namespace apathy::viewer
