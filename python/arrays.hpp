#pragma once
// Eigen <-> numpy for the Python module: shapes cross as (N, 3) arrays, x,y,z per row, which is
// exactly the memory of the library's interleaved 3N vectors, so results are handed over without
// a copy (the array owns the moved vector) and inputs are read in place when already float64.
#include "apathy/error.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <Eigen/Core>

#include <string>
#include <utility>

namespace apathy::python {

namespace py = pybind11;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// A (rows, columns) float64 array that takes ownership of `values` (rows * columns, row-major).
inline py::array_t<double> owning_array(Eigen::VectorXd&& values, py::ssize_t rows, py::ssize_t columns) {
    auto* owned = new Eigen::VectorXd(std::move(values));
    py::capsule free_when_done(owned, [](void* p) { delete static_cast<Eigen::VectorXd*>(p); });
    return py::array_t<double>({rows, columns},
                               {columns * static_cast<py::ssize_t>(sizeof(double)), static_cast<py::ssize_t>(sizeof(double))},
                               owned->data(), free_when_done);
}

/// A 1-D float64 array owning `values`.
inline py::array_t<double> owning_vector(Eigen::VectorXd&& values) {
    auto* owned = new Eigen::VectorXd(std::move(values));
    py::capsule free_when_done(owned, [](void* p) { delete static_cast<Eigen::VectorXd*>(p); });
    return py::array_t<double>({owned->size()}, {static_cast<py::ssize_t>(sizeof(double))}, owned->data(), free_when_done);
}

/// A (3N) shape as the (N, 3) array `apathy synth` writes as OBJ vertices.
inline py::array_t<double> points_array(Eigen::VectorXd&& shape) {
    const auto n = static_cast<py::ssize_t>(shape.size() / 3);
    return owning_array(std::move(shape), n, 3);
}

inline std::string shape_text(const py::array& a) {
    std::string text = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) text += (d ? ", " : "") + std::to_string(a.shape(d));
    return text + (a.ndim() == 1 ? ",)" : ")");
}

/// The (rows, columns) array as a read-only map of its row-major values; InputError naming `what`
/// when it has another shape. rows < 0 accepts any number of rows.
inline Eigen::Map<const Eigen::VectorXd> matrix_values(const DoubleArray& a, py::ssize_t rows, py::ssize_t columns,
                                                       const std::string& what) {
    if (a.ndim() != 2 || a.shape(1) != columns || (rows >= 0 && a.shape(0) != rows))
        throw InputError(what + ": expected an array of shape (" + (rows >= 0 ? std::to_string(rows) : std::string("N")) + ", " +
                         std::to_string(columns) + "), got " + shape_text(a));
    return Eigen::Map<const Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size()));
}

/// A 1-D array of `size` values (size < 0: any), as an Eigen vector.
inline Eigen::VectorXd vector_values(const DoubleArray& a, Eigen::Index size, const std::string& what) {
    if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size))
        throw InputError(what + ": expected " + (size >= 0 ? std::to_string(size) + " values" : std::string("a 1-D array")) +
                         ", got an array of shape " + shape_text(a));
    return Eigen::Map<const Eigen::VectorXd>(a.data(), a.shape(0));
}

}  // namespace apathy::python
