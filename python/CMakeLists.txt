# `import apathy`: the pybind11 module (Debian's pybind11-dev and python3-dev), built as
# build/python/apathy.cpython-*.so; tests/python runs it with the system Python.
# Debian's /usr/bin/python3 (with Debian's numpy) unless another is asked for: a pyenv or venv
# python3 earlier on PATH would find no numpy and no matching headers.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

pybind11_add_module(apathy_python module.cpp model_bindings.cpp)
set_target_properties(apathy_python PROPERTIES OUTPUT_NAME apathy LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(apathy_python PRIVATE apathy_app)
