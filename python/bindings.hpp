#pragma once
// What the module's files share: the Model class's bindings are registered by bind_model.
#include "arrays.hpp"

#include "apathy/model.hpp"

namespace apathy::python {

void bind_model(py::module_& m);

}  // namespace apathy::python
