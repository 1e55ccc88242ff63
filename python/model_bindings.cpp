// apathy.Model and the fit results: synthesis, dense and landmark fits, save, glTF export.
#include "bindings.hpp"

#include "apathy/fit.hpp"
#include "apathy/gltf_export.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/model_file.hpp"

#include <pybind11/stl.h>

#include <optional>

namespace apathy::python {

namespace {

using ModelPtr = std::shared_ptr<Model>;

/// A fit with its nearest emotion as Python's None when there is none.
struct Fit {
    FitResult result;
    std::optional<std::string> emotion;
};

struct PhotoFit {
    LandmarkFit result;
    Fit shape;
};

Fit named_fit(FitResult&& result) {
    Fit fit{std::move(result), std::nullopt};
    if (!fit.result.reading.emotion.empty()) fit.emotion = fit.result.reading.emotion;
    return fit;
}

py::object optional_vector(const Eigen::VectorXd& v) {
    if (v.size() == 0) return py::none();
    return owning_vector(Eigen::VectorXd(v));
}

/// u2 from exactly one of a person ID, weights over training persons (a dict ID -> weight, or P
/// values in model.persons order) or coefficients (L2 values).
Eigen::VectorXd person_of(const Model& model, const py::object& person, const py::object& weights, const py::object& coefficients) {
    const int given = !person.is_none() + !weights.is_none() + !coefficients.is_none();
    if (given > 1) throw InputError("give one of person, person_weights, person_coefficients");
    if (!person.is_none()) return model.person_coefficients(model.person_index(person.cast<std::string>()));
    if (!weights.is_none()) {
        std::vector<std::pair<std::string, double>> mix;
        if (py::isinstance<py::dict>(weights)) {
            for (const auto& [id, w] : weights.cast<py::dict>()) mix.emplace_back(id.cast<std::string>(), w.cast<double>());
        } else {
            const Eigen::VectorXd w = vector_values(DoubleArray::ensure(weights), model.person_count(), "person_weights");
            for (int p = 0; p < model.person_count(); ++p)
                if (w[p] != 0) mix.emplace_back(model.persons[static_cast<size_t>(p)], w[p]);
        }
        return model.person_mix(mix);
    }
    if (!coefficients.is_none()) return vector_values(DoubleArray::ensure(coefficients), model.person_rank(), "person_coefficients");
    throw InputError("needs person=ID, person_weights={ID: weight, ...} or person_coefficients");
}

/// u3 from exactly one of a training expression label, an emotion with a strength, apathy,
/// apathy-centred axis coordinates or coefficients (L3 values).
Eigen::VectorXd expression_of(const Model& model, const py::object& expression, const py::object& emotion, const py::object& strength,
                              bool apathy, const py::object& axes, const py::object& coefficients) {
    if (emotion.is_none() != strength.is_none()) throw InputError("emotion and strength go together");
    const int given = !expression.is_none() + !emotion.is_none() + apathy + !axes.is_none() + !coefficients.is_none();
    if (given > 1) throw InputError("give one of expression, emotion with strength, apathy, axes, expression_coefficients");
    if (!expression.is_none()) return model.expression_coefficients(model.expression_index(expression.cast<std::string>()));
    if (!emotion.is_none()) return model.emotion_coefficients(emotion.cast<std::string>(), strength.cast<double>());
    if (apathy) return model.apathy_coefficients();
    if (!axes.is_none()) return model.axes_to_expression(vector_values(DoubleArray::ensure(axes), -1, "axes"));
    if (!coefficients.is_none())
        return vector_values(DoubleArray::ensure(coefficients), model.expression_rank(), "expression_coefficients");
    throw InputError("needs expression=LABEL, emotion=NAME with strength=S, apathy=True, axes or expression_coefficients");
}

// How far off the star a face is, or None when the reading did not measure it (read_star's).
py::object off_star_or_none(const StarReading& r) { return r.off_star_measured ? py::object(py::float_(r.off_star)) : py::none(); }
std::string clarity_text(const StarReading& r) { return r.off_star_measured ? clarity_name(r.clarity) : "not measured"; }

void bind_fit(py::module_& m) {
    py::class_<Fit>(m, "Fit", "The result of Model.fit: coefficients, weights, error and the nearest emotion.")
        .def_property_readonly(
            "method", [](const Fit& f) { return fit_method_name(f.result.method); }, "baseline, prop1 or prop2.")
        .def_property_readonly(
            "person_coefficients", [](const Fit& f) { return owning_vector(Eigen::VectorXd(f.result.u2)); },
            "u2 (L2 values): pass to Model.synthesize(person_coefficients=...).")
        .def_property_readonly(
            "expression_coefficients", [](const Fit& f) { return owning_vector(Eigen::VectorXd(f.result.u3)); },
            "u3 (L3 values): pass to Model.synthesize(expression_coefficients=...).")
        .def_property_readonly(
            "person_weights", [](const Fit& f) { return optional_vector(f.result.p2); },
            "Weights over the training persons (model.persons order; prop1 and prop2), None for baseline.")
        .def_property_readonly(
            "expression_weights", [](const Fit& f) { return optional_vector(f.result.p3); },
            "Weights over the training expressions (prop1), else None.")
        .def_property_readonly(
            "axes", [](const Fit& f) { return optional_vector(f.result.axes); },
            "Apathy-centred axis coordinates of the expression, or None when the model has no axes.")
        .def_property_readonly(
            "relative_error", [](const Fit& f) { return f.result.relative_error; }, "Eq. 7: |fitted - shape| / |shape - mean shape|.")
        .def_property_readonly(
            "emotion", [](const Fit& f) { return f.emotion; }, "The nearest emotion line's name (None without a star).")
        .def_property_readonly(
            "strength", [](const Fit& f) { return f.result.reading.strength; },
            "Strength along that line: 0 apathy, 1..4 the training levels, < 0 the conjugate side.")
        .def_property_readonly(
            "line_distance", [](const Fit& f) { return f.result.reading.distance; },
            "Distance of the expression from that line, in expression coordinates.")
        .def_property_readonly(
            "off_star", [](const Fit& f) { return off_star_or_none(f.result.reading); },
            "How far the face lies off its nearest line, over its distance from apathy (0 on the line, about 1 at right angles).")
        .def_property_readonly(
            "clarity", [](const Fit& f) { return clarity_text(f.result.reading); },
            "'clear' (one emotion), 'neutral', 'between' (two lines) or 'unclear' (no clear emotion).")
        .def_property_readonly(
            "reading", [](const Fit& f) { return describe_reading(f.result.reading); },
            "What the face reads as: 'happiness 3.43', 'neutral', 'between happiness and surprise', 'no clear emotion (...)'.")
        .def_property_readonly(
            "nearest_lines",
            [](const Fit& f) {
                const StarReading& r = f.result.reading;
                py::list lines;
                if (r.line >= 0) lines.append(py::make_tuple(r.emotion, r.strength, off_star_or_none(r)));
                if (r.second_line >= 0) lines.append(py::make_tuple(r.second_emotion, r.second_strength, r.second_off_star));
                return lines;
            },
            "The two nearest emotion lines as (emotion, strength, off_star); off_star None where not measured.")
        .def_property_readonly(
            "iterations", [](const Fit& f) { return f.result.iterations; }, "Alternating least-squares steps.")
        .def("__repr__", [](const Fit& f) {
            return "<apathy.Fit " + std::string(fit_method_name(f.result.method)) +
                   " relative_error=" + std::to_string(f.result.relative_error) + " reading='" + describe_reading(f.result.reading) + "'>";
        });
}

void bind_camera(py::module_& m) {
    py::class_<PhotoCamera>(m, "Camera",
                            "A photo's camera, q = rotation * X: scaled orthographic, image = scale * (q.x, -q.y) + translation, or "
                            "(distance > 0) a pinhole, image = scale * distance / (distance - q.z) * (q.x, -q.y) + translation "
                            "(pixels, y down).")
        .def_property_readonly(
            "rotation",
            [](const PhotoCamera& c) {
                Eigen::Matrix<double, 3, 3, Eigen::RowMajor> r = c.rotation;
                return owning_array(Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(r.data(), 9)), 3, 3);
            },
            "3 x 3 rotation matrix.")
        .def_property_readonly(
            "scale", [](const PhotoCamera& c) { return c.scale; }, "Pixels per millimetre (at the model origin's depth).")
        .def_property_readonly(
            "distance", [](const PhotoCamera& c) { return c.distance; },
            "The pinhole's distance from the model's origin in millimetres; 0 for the orthographic camera.")
        .def_property_readonly(
            "focal_px", [](const PhotoCamera& c) { return c.focal_px(); },
            "The pinhole's focal length in pixels; 0 for the orthographic camera.")
        .def_property_readonly(
            "translation", [](const PhotoCamera& c) { return owning_vector(Eigen::VectorXd(c.translation)); }, "Pixel offset (2 values).")
        .def_property_readonly(
            "yaw_pitch_roll",
            [](const PhotoCamera& c) {
                const Eigen::Vector3d a = c.yaw_pitch_roll();
                return py::make_tuple(a[0], a[1], a[2]);
            },
            "Degrees; rotation = Rz(roll) Rx(pitch) Ry(yaw), yaw turns the face to the image's right.")
        .def(
            "project",
            [](const PhotoCamera& c, const DoubleArray& points) {
                const auto values = matrix_values(points, -1, 3, "project: points");
                Eigen::VectorXd out(values.size() / 3 * 2);
                for (Eigen::Index i = 0; i < values.size() / 3; ++i) out.segment<2>(2 * i) = c.project(values.segment<3>(3 * i));
                return owning_array(std::move(out), static_cast<py::ssize_t>(values.size() / 3), 2);
            },
            py::arg("points"), "Projects (N, 3) model points to (N, 2) pixels.");
}

void bind_landmark_fit(py::module_& m) {
    py::class_<PhotoFit>(m, "LandmarkFit", "The result of Model.fit_landmarks: the camera, and the face as a Fit.")
        .def_property_readonly(
            "camera", [](const PhotoFit& f) { return f.result.camera; }, "The fitted Camera.")
        .def_property_readonly(
            "shape", [](const PhotoFit& f) { return f.shape; }, "The person and expression fit (a Fit).")
        .def_property_readonly(
            "person_coefficients", [](const PhotoFit& f) { return owning_vector(Eigen::VectorXd(f.result.shape.u2)); }, "u2.")
        .def_property_readonly(
            "expression_coefficients", [](const PhotoFit& f) { return owning_vector(Eigen::VectorXd(f.result.shape.u3)); }, "u3.")
        .def_property_readonly(
            "person_weights", [](const PhotoFit& f) { return optional_vector(f.result.shape.p2); },
            "Weights over the training persons, or None.")
        .def_property_readonly(
            "emotion", [](const PhotoFit& f) { return f.shape.emotion; }, "Nearest emotion (None without a star).")
        .def_property_readonly(
            "strength", [](const PhotoFit& f) { return f.result.shape.reading.strength; }, "Strength along it.")
        .def_property_readonly(
            "off_star", [](const PhotoFit& f) { return off_star_or_none(f.result.shape.reading); },
            "How far the face lies off its nearest line, over its distance from apathy.")
        .def_property_readonly(
            "clarity", [](const PhotoFit& f) { return clarity_text(f.result.shape.reading); },
            "'clear', 'neutral', 'between' or 'unclear'; 'not measured' for a reading in coordinates.")
        .def_property_readonly(
            "reading", [](const PhotoFit& f) { return describe_reading(f.result.shape.reading); }, "What the face reads as.")
        .def_property_readonly(
            "reprojection_error_px", [](const PhotoFit& f) { return f.result.reprojection_error_px; },
            "RMS distance of the projected landmark vertices from the points, in pixels.")
        .def_property_readonly(
            "vertices", [](const PhotoFit& f) { return f.result.vertices; },
            "The vertex matched to each landmark (jaw points slide along the contour).")
        .def_property_readonly(
            "iterations", [](const PhotoFit& f) { return f.result.iterations; }, "Camera/shape rounds.")
        .def_property_readonly(
            "head_distance", [](const PhotoFit& f) { return f.result.head_distance; },
            "The fitted head's apathy face's distance from the mean training person's, in the training persons' RMS distances.")
        .def_property_readonly(
            "farthest_training_person", [](const PhotoFit& f) { return f.result.farthest_training_person; },
            "head_distance of the training person farthest from the mean: a head beyond it is one nobody trained has.")
        .def("__repr__", [](const PhotoFit& f) {
            return "<apathy.LandmarkFit reprojection_error_px=" + std::to_string(f.result.reprojection_error_px) +
                   " emotion=" + f.shape.emotion.value_or("None") + " strength=" + std::to_string(f.result.shape.reading.strength) + ">";
        });
}

// The model's data: IDs, labels, ranks, the star's lines, landmarks.
void bind_model_data(py::class_<Model, ModelPtr>& model_class) {
    model_class
        .def_property_readonly(
            "persons", [](const Model& model) { return model.persons; }, "Training person IDs, sorted.")
        .def_property_readonly(
            "expressions",
            [](const Model& model) {
                std::vector<std::string> names;
                for (const ExpressionLabel& e : model.expressions) names.push_back(e.name());
                return names;
            },
            "Training expression labels: neutral_0 first, then emotion_level by emotion and level.")
        .def_property_readonly(
            "emotions",
            [](const Model& model) {
                std::vector<std::string> names;
                for (const EmotionLine& line : model.star().lines) names.push_back(line.emotion);
                return names;
            },
            "The emotions with a fitted line through the point of apathy.")
        .def_property_readonly("vertex_count", &Model::vertex_count, "N, the vertices of every shape.")
        .def_property_readonly(
            "ranks", [](const Model& model) { return py::make_tuple(model.person_rank(), model.expression_rank()); },
            "(L2, L3): the person and expression ranks of the HOSVD.")
        .def_property_readonly(
            "faces",
            [](py::object self) {
                const Model& model = self.cast<const Model&>();
                // The model's own triangle memory (3 x T column-major is (T, 3) row-major), read-only, kept alive by the model.
                py::array_t<int> faces({static_cast<py::ssize_t>(model.faces.cols()), py::ssize_t{3}},
                                       {static_cast<py::ssize_t>(3 * sizeof(int)), static_cast<py::ssize_t>(sizeof(int))},
                                       model.faces.data(), self);
                py::detail::array_proxy(faces.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
                return faces;
            },
            "Triangles as a read-only (T, 3) int32 array of vertex indices.")
        .def_property_readonly(
            "landmarks",
            [](const Model& model) {
                py::dict sets;
                for (const auto& [name, vertices] : model.landmarks)
                    sets[py::str(name)] = py::array_t<int>(static_cast<py::ssize_t>(vertices.size()), vertices.data());
                return sets;
            },
            "Named landmark sets, e.g. {'ibug68': array of 68 vertex indices}.");
}

// What a model does with shapes: synthesize and fit.
void bind_model_shapes(py::class_<Model, ModelPtr>& model_class) {
    model_class
        .def(
            "synthesize",
            [](const Model& model, const py::object& person, const py::object& person_weights, const py::object& person_coefficients,
               const py::object& expression, const py::object& emotion, const py::object& strength, bool apathy, const py::object& axes,
               const py::object& expression_coefficients) {
                const Eigen::VectorXd u2 = person_of(model, person, person_weights, person_coefficients);
                const Eigen::VectorXd u3 = expression_of(model, expression, emotion, strength, apathy, axes, expression_coefficients);
                Eigen::VectorXd shape;
                {
                    py::gil_scoped_release unlocked;
                    shape = model.synthesize(u2, u3);
                }
                return points_array(std::move(shape));
            },
            py::kw_only(), py::arg("person") = py::none(), py::arg("person_weights") = py::none(),
            py::arg("person_coefficients") = py::none(), py::arg("expression") = py::none(), py::arg("emotion") = py::none(),
            py::arg("strength") = py::none(), py::arg("apathy") = false, py::arg("axes") = py::none(),
            py::arg("expression_coefficients") = py::none(),
            R"(The shape of a person with an expression, as an (N, 3) float64 array (what `apathy synth` writes).

Person: one of person="p007", person_weights={"p000": 0.5, "p001": 0.5} (or P values in
model.persons order), person_coefficients=u2.
Expression: one of expression="happiness_3", emotion="fear" with strength=2.5 (0 apathy, 1..4 the
training levels, > 4 extrapolates, < 0 the conjugate side), apathy=True, axes=[c1, c2, ...]
(apathy-centred pursuit axes), expression_coefficients=u3.)")
        .def(
            "fit",
            [](const Model& model, const DoubleArray& shape, const std::string& method, int max_iterations, double tolerance) {
                const Eigen::VectorXd values = matrix_values(shape, model.vertex_count(), 3, "fit: shape");
                const FitMethod how = parse_fit_method(method);
                FitOptions options;
                options.max_iterations = max_iterations;
                options.tolerance = tolerance;
                py::gil_scoped_release unlocked;
                return named_fit(fit_shape(model, values, how, options));
            },
            py::arg("shape"), py::arg("method") = "prop1", py::kw_only(), py::arg("max_iterations") = 500, py::arg("tolerance") = 1e-10,
            R"(Fits person and expression coefficients to an (N, 3) shape in the model's vertex order.

method: "baseline" (Eq. 2), "prop1" (Eq. 5, Tikhonov and sum-to-one priors) or "prop2" (prop1
about apathy). Returns a Fit: person_weights, expression_coefficients, relative_error, emotion,
strength, ...)");
}

// What a model does with photos and files: fit_landmarks, save, export.
void bind_model_files(py::class_<Model, ModelPtr>& model_class) {
    model_class
        .def(
            "fit_landmarks",
            [](const Model& model, const DoubleArray& points, const std::optional<std::string>& method, const std::string& landmark_set,
               bool slide_contour, bool exact_points, const std::string& camera, double focal_px,
               const std::optional<std::pair<int, int>>& image_size) {
                const auto it = model.landmarks.find(landmark_set);
                if (it == model.landmarks.end()) throw InputError("this model has no landmark set '" + landmark_set + "'");
                const auto values = matrix_values(points, static_cast<py::ssize_t>(it->second.size()), 2, "fit_landmarks: points");
                const Eigen::Matrix2Xd image_points = Eigen::Map<const Eigen::Matrix2Xd>(values.data(), 2, values.size() / 2);
                LandmarkFitOptions options = exact_points ? exact_point_options() : LandmarkFitOptions{};
                if (method) options.method = parse_fit_method(*method);
                options.landmark_set = landmark_set;
                options.slide_contour = slide_contour;
                options.camera = parse_camera_model(camera);
                options.focal_px = focal_px;
                if (image_size) options.least_focal_px = least_focal_px(image_size->first, image_size->second);
                py::gil_scoped_release unlocked;
                PhotoFit fit{fit_landmarks(model, image_points, options), {}};
                fit.shape = named_fit(FitResult(fit.result.shape));
                return fit;
            },
            py::arg("points"), py::arg("method") = py::none(), py::kw_only(), py::arg("landmark_set") = "ibug68",
            py::arg("slide_contour") = false, py::arg("exact_points") = false, py::arg("camera") = "auto", py::arg("focal_px") = 0.0,
            py::arg("image_size") = py::none(),
            R"(Fits a camera and the face to 2D landmarks on a photo: (68, 2) pixels, y down, in iBUG order.

method: "prop2" (the default: the expression's prior pulls towards apathy) or "prop1" (the default
with exact_points). The priors suit a detector's points (dlib's, or a hand's in iBUG's convention); exact_points=True
is for synthetic points that are the model's own landmark vertices projected: light priors, every
point alike and on its vertex (without it, on the built-in face, each point is placed where dlib puts
it against its vertex). camera: "auto" (the default: the pinhole where it draws the points clearly closer than the
orthographic camera, as for a face near the lens), "orthographic" or "pinhole"; focal_px > 0 gives the
pinhole's focal length; image_size (width, height) keeps an estimated focal length to a field of view of
at most 90 degrees across the photo's longer side. Returns a LandmarkFit: camera (rotation, scale, translation, distance, focal_px, yaw_pitch_roll, project),
the face's person_weights, expression_coefficients, emotion, strength, reprojection_error_px and
head_distance.)")
        .def(
            "save",
            [](const Model& model, const std::string& path, bool overwrite) {
                py::gil_scoped_release unlocked;
                save_model(model, path, overwrite ? Existing::replace : Existing::keep);
            },
            py::arg("path"), py::kw_only(), py::arg("overwrite") = false,
            "Writes the model file (atomically). An existing file is a FileExistsError unless overwrite=True.")
        .def(
            "export_gltf",
            [](const Model& model, const std::string& path, const py::object& person, const py::object& person_weights,
               const py::object& person_coefficients, bool axes, bool overwrite) {
                BlendshapeOptions options;
                options.axes = axes;
                options.name = person.is_none() ? "person mix" : person.cast<std::string>();
                const Eigen::VectorXd u2 = person_of(model, person, person_weights, person_coefficients);
                py::gil_scoped_release unlocked;
                write_glb(path, model, make_blendshapes(model, u2, options), overwrite ? Existing::replace : Existing::keep);
            },
            py::arg("path"), py::kw_only(), py::arg("person") = py::none(), py::arg("person_weights") = py::none(),
            py::arg("person_coefficients") = py::none(), py::arg("axes") = false, py::arg("overwrite") = false,
            R"(Writes the person's blendshapes as glTF 2.0 binary (.glb), as `apathy export-gltf` does: the apathy
face, one morph target per emotion (weight 1 = strength 4, named in mesh.extras.targetNames), with
axes=True the pursuit axes too.)")
        .def("__repr__", [](const Model& model) {
            return "<apathy.Model " + std::to_string(model.person_count()) + " persons x " + std::to_string(model.expression_count()) +
                   " expressions x " + std::to_string(model.vertex_count()) + " vertices, ranks (" + std::to_string(model.person_rank()) +
                   ", " + std::to_string(model.expression_rank()) + ")>";
        });
}

}  // namespace

void bind_model(py::module_& m) {
    bind_fit(m);
    bind_camera(m);
    bind_landmark_fit(m);
    py::class_<Model, ModelPtr> model_class(m, "Model", "A trained star-shaped tensor face model (apathy.train, apathy.load_model).");
    bind_model_data(model_class);
    bind_model_shapes(model_class);
    bind_model_files(model_class);
}

}  // namespace apathy::python
