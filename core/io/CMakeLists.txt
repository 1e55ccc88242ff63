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
  src/plot.cpp
  src/pts.cpp)
# JSON is header-only: needed to build the layer, not to link against it. Debian's stb is a
# library (libstb.so, pkg-config's -lstb): a consumer of the installed static layer links it by
# name (without it, read_image and write_png were undefined symbols in a user's program).
target_link_libraries(apathy_io PUBLIC apathy_model
  PRIVATE tinyobjloader::tinyobjloader ZLIB::ZLIB $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>
          $<BUILD_INTERFACE:PkgConfig::STB> $<INSTALL_INTERFACE:stb>)
