# apathy::io: every file apathy reads or writes, each written atomically (atomic_file.hpp).
find_package(tinyobjloader CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
apathy_layer(io
  src/atomic_file.cpp
  src/dataset_cache.cpp
  src/dataset_io.cpp
  src/gltf_export.cpp
  src/image.cpp
  src/layouts.cpp
  src/materials.cpp
  src/mesh_io.cpp
  src/model_file.cpp
  src/npz.cpp
  src/pts.cpp)
# Header-only libraries (JSON, stb) are needed to build the layer, not to link against it.
target_link_libraries(apathy_io PUBLIC apathy_model
  PRIVATE tinyobjloader::tinyobjloader ZLIB::ZLIB $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
          $<BUILD_INTERFACE:PkgConfig::STB>)
