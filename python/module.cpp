// `import apathy`: the model library from Python (pybind11). Training, loading and saving, and
// the errors; the Model class is bound in model_bindings.cpp.
#include "bindings.hpp"

#include "apathy/atomic_file.hpp"
#include "apathy/error.hpp"
#include "apathy/face_detection.hpp"
#include "apathy/image.hpp"
#include "apathy/landmark_fit.hpp"
#include "apathy/model_file.hpp"
#include "apathy/pts.hpp"
#include "sources.hpp"

#include <pybind11/stl.h>

#include <algorithm>
#include <cstdio>
#include <numeric>

namespace apathy::python {

namespace {

TrainOptions train_options(const std::optional<int>& person_rank, const std::optional<int>& expression_rank) {
    TrainOptions options;
    if (person_rank) options.ranks.person_rank = *person_rank;
    if (expression_rank) options.ranks.expression_rank = *expression_rank;
    return options;
}

/// A Dataset from a (P, E, N, 3) array, its labels and triangles, in the library's canonical
/// order (persons sorted, neutral first, then emotions by name and level).
Dataset dataset_from_arrays(const py::array& shapes_in, const std::vector<std::string>& persons_in,
                            const std::vector<std::string>& expressions_in, const py::object& faces_in,
                            const std::map<std::string, std::vector<int>>& landmarks) {
    const DoubleArray shapes = DoubleArray::ensure(shapes_in);
    if (!shapes || shapes.ndim() != 4 || shapes.shape(3) != 3)
        throw InputError("train: expected shapes as an array of shape (persons, expressions, vertices, 3), got " + shape_text(shapes_in));
    const py::ssize_t P = shapes.shape(0), E = shapes.shape(1), N = shapes.shape(2);
    if (static_cast<py::ssize_t>(persons_in.size()) != P)
        throw InputError("train: " + std::to_string(persons_in.size()) + " person IDs for " + std::to_string(P) + " persons in the array");
    if (static_cast<py::ssize_t>(expressions_in.size()) != E)
        throw InputError("train: " + std::to_string(expressions_in.size()) + " expression labels for " + std::to_string(E) +
                         " expressions in the array");
    std::vector<ExpressionLabel> labels;
    for (const std::string& text : expressions_in) labels.push_back(parse_expression_label(text));
    std::vector<int> person_order(static_cast<size_t>(P)), expression_order_(static_cast<size_t>(E));
    std::iota(person_order.begin(), person_order.end(), 0);
    std::iota(expression_order_.begin(), expression_order_.end(), 0);
    std::sort(person_order.begin(), person_order.end(), [&](int a, int b) { return persons_in[a] < persons_in[b]; });
    std::sort(expression_order_.begin(), expression_order_.end(), [&](int a, int b) { return expression_order(labels[a], labels[b]); });

    Dataset data;
    for (int p : person_order) data.persons.push_back(persons_in[static_cast<size_t>(p)]);
    for (int e : expression_order_) data.expressions.push_back(labels[static_cast<size_t>(e)]);
    data.shapes.resize(3 * N, P * E);
    for (py::ssize_t e = 0; e < E; ++e)
        for (py::ssize_t p = 0; p < P; ++p)
            data.shapes.col(data.column(static_cast<int>(p), static_cast<int>(e))) = Eigen::Map<const Eigen::VectorXd>(
                shapes.data(person_order[static_cast<size_t>(p)], expression_order_[static_cast<size_t>(e)], 0, 0), 3 * N);
    if (!faces_in.is_none()) {
        const auto faces = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(faces_in);
        if (!faces || faces.ndim() != 2 || faces.shape(1) != 3)
            throw InputError("train: expected faces as an array of shape (T, 3), got " + shape_text(py::array::ensure(faces_in)));
        data.faces = Eigen::Map<const Eigen::Matrix3Xi>(faces.data(), 3, faces.shape(0));
    }
    data.landmarks = landmarks;
    validate_dataset(data, "train(arrays)");
    return data;
}

// The errors: apathy.Error and apathy.InputError (and FileExistsError) for the library's.
void bind_errors(py::module_& m) {
    // Errors carry the same messages as the CLI's one-line reports (without its "apathy: " prefix).
    static py::exception<Error> error(m, "Error", PyExc_RuntimeError);
    static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const FileExistsError& e) {
            PyErr_SetString(PyExc_FileExistsError, e.what());
        } catch (const InputError& e) {
            input_error(e.what());
        } catch (const Error& e) {
            error(e.what());
        }
    });
    m.attr("Error").attr("__doc__") = "An error inside apathy (the CLI's exit code 1).";
    m.attr("InputError").attr("__doc__") =
        "Bad input: a file, an argument, an ID (the CLI's exit code 2). The message names the file and line where there is one.";
}

// Reading models, landmark files and photos' landmarks.
void bind_readers(py::module_& m) {
    m.def(
        "load_model",
        [](const std::string& path) {
            py::gil_scoped_release unlocked;
            return std::make_shared<Model>(load_model(path));
        },
        py::arg("path"), "Reads a model file written by `apathy train` or Model.save.");

    m.def(
        "read_pts",
        [](const std::string& path) {
            Eigen::Matrix2Xd points = read_pts(path);
            return owning_array(Eigen::Map<Eigen::VectorXd>(points.data(), points.size()), points.cols(), 2);
        },
        py::arg("path"), "Reads an iBUG .pts file as an (n, 2) array of pixels (y down), for Model.fit_landmarks.");

    m.def(
        "detect_landmarks",
        [](const std::string& image_path, int face) {
            DetectedFace found;
            {
                py::gil_scoped_release unlocked;
                found = detect_face_landmarks(read_image(image_path), image_path, face);
            }
            py::dict out;
            out["points"] =
                owning_array(Eigen::Map<Eigen::VectorXd>(found.landmarks.data(), found.landmarks.size()), found.landmarks.cols(), 2);
            out["box"] = py::make_tuple(found.box.left, found.box.top, found.box.width, found.box.height);
            out["confidence"] = found.box.confidence;
            out["faces_found"] = found.faces_found;
            return out;
        },
        py::arg("image_path"), py::arg("face") = 0,
        R"(Finds faces in a photo with dlib and returns face `face`'s 68 iBUG points (0 = the most confident).

Returns {"points": (68, 2) pixels, "box": (left, top, width, height), "confidence": ..., "faces_found": ...};
InputError when there is no such face, or when this build has no dlib.)");
}

void bind_train(py::module_& m) {
    m.def(
        "train",
        [](const py::object& dataset, const std::optional<std::vector<std::string>>& expressions,
           const std::optional<std::vector<std::string>>& persons, const py::object& faces,
           const std::map<std::string, std::vector<int>>& landmarks, std::optional<int> person_rank, std::optional<int> expression_rank) {
            const TrainOptions options = train_options(person_rank, expression_rank);
            if (py::isinstance<py::str>(dataset)) {
                const std::string source = dataset.cast<std::string>();
                py::gil_scoped_release unlocked;
                return std::make_shared<Model>(train_on_data(source, options));
            }
            if (!expressions) throw InputError("train: arrays need expressions=[labels such as 'neutral_0', 'happiness_3']");
            std::vector<std::string> ids;
            if (persons) {
                ids = *persons;
            } else {
                const py::ssize_t P = py::array::ensure(dataset) ? py::array::ensure(dataset).shape(0) : 0;
                for (py::ssize_t p = 0; p < P; ++p) {
                    char id[24];
                    std::snprintf(id, sizeof id, "p%03d", static_cast<int>(p));
                    ids.push_back(id);
                }
            }
            const Dataset data = dataset_from_arrays(py::array::ensure(dataset), ids, *expressions, faces, landmarks);
            py::gil_scoped_release unlocked;
            return std::make_shared<Model>(train_model(data, options));
        },
        py::arg("dataset"), py::kw_only(), py::arg("expressions") = py::none(), py::arg("persons") = py::none(),
        py::arg("faces") = py::none(), py::arg("landmarks") = std::map<std::string, std::vector<int>>{},
        py::arg("person_rank") = py::none(), py::arg("expression_rank") = py::none(),
        R"(Trains a model (HOSVD, the star of emotion lines, the apathy-centred pursuit axes).

dataset: "builtin" (the built-in real face), "procedural", a dataset folder (manifest.csv and
OBJ files, docs/DATASET.md), or a float64 array of shape (persons, expressions, vertices, 3).
For an array, `expressions` gives one label per expression ("neutral_0", "happiness_1" ...
"surprise_4"), `persons` the IDs (default p000, p001, ...), `faces` the (T, 3) triangles and
`landmarks` named vertex index lists (e.g. {"ibug68": [...]}).
person_rank, expression_rank: the ranks L2, L3 (default: the built-in face's recorded ranks, else
the energy rule; `apathy train` cross-validates them, docs/MODEL.md "Ranks", and a model file it
wrote keeps them).)");
}

}  // namespace

PYBIND11_MODULE(apathy, m) {
    m.doc() = R"(Star-shaped tensor face models (Grasshof et al., "Apathy is the Root of all Expressions", FG 2017).

A model factorises face shapes (persons x expressions) by HOSVD; each emotion's strength levels lie
on a line, and the lines meet at the point of apathy. Shapes are (N, 3) float64 arrays in the
model's vertex order, in millimetres.

    import apathy
    model = apathy.train("builtin")                  # or a dataset folder, or arrays
    face = model.synthesize(person="p007", emotion="happiness", strength=2.5)
    fit = model.fit(face)                            # fit.emotion == "happiness"
)";

    bind_errors(m);
    bind_model(m);
    bind_readers(m);
    bind_train(m);
}

}  // namespace apathy::python
