# apathy_core: the model library. Eigen and small parsing and image libraries only; no OpenGL, no window.
add_library(apathy_core
  src/atomic_file.cpp
  src/cohort.cpp
  src/cohort_expressions.cpp
  src/cohort_face.cpp
  src/cohort_landmarks.cpp
  src/dataset_cache.cpp
  src/dataset_io.cpp
  src/emotions.cpp
  src/face_detection.cpp
  src/experiments.cpp
  src/face_asset.cpp
  src/face_kit.cpp
  src/figures.cpp
  src/fit.cpp
  src/folds.cpp
  src/gltf_export.cpp
  src/hosvd.cpp
  src/ict_import.cpp
  src/image.cpp
  src/impute.cpp
  src/landmark_fit.cpp
  src/layouts.cpp
  src/materials.cpp
  src/memory.cpp
  src/mesh_io.cpp
  src/model.cpp
  src/model_file.cpp
  src/morph.cpp
  src/npz.cpp
  src/photo_texture.cpp
  src/planted.cpp
  src/plot.cpp
  src/pts.cpp
  src/pursuit.cpp
  src/rank_selection.cpp
  src/sources.cpp
  src/star.cpp
)
# The default emotion recipe of `apathy import ict`, built in so it needs no install path.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/assets/recipes/ict-bu3dfe.json)
file(READ ${PROJECT_SOURCE_DIR}/assets/recipes/ict-bu3dfe.json APATHY_DEFAULT_RECIPE)
configure_file(src/default_recipe.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/default_recipe.cpp @ONLY)
target_sources(apathy_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/default_recipe.cpp)
# The built-in face (assets/ict/face.npz, a compact ICT-FaceKit derivative), embedded with .incbin;
# OBJECT_DEPENDS rebuilds the embedding when the asset changes (the assembler's include is not a
# header the compiler's dependency scan sees).
set(APATHY_FACE_ASSET ${PROJECT_SOURCE_DIR}/assets/ict/face.npz)
if(NOT EXISTS ${APATHY_FACE_ASSET})
  message(FATAL_ERROR "assets/ict/face.npz is missing (scripts/make-face-asset.sh rebuilds it from an ICT-FaceKit checkout)")
endif()
configure_file(src/face_asset_data.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/face_asset_data.cpp @ONLY)
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/face_asset_data.cpp PROPERTIES OBJECT_DEPENDS ${APATHY_FACE_ASSET})
target_sources(apathy_core PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/face_asset_data.cpp)
target_include_directories(apathy_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(apathy_core
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json PkgConfig::STB ZLIB::ZLIB)

# Face and landmark detection in photos (apathy fit-landmarks --image, the viewer's photo fit).
option(APATHY_WITH_DLIB "Detect faces and landmarks in photos with dlib, when it is installed" ON)
# The 68-point shape predictor: Debian's libdlib-data by default; the environment variable
# APATHY_DLIB_PREDICTOR overrides it at run time.
set(APATHY_DLIB_PREDICTOR /usr/share/dlib/shape_predictor_68_face_landmarks.dat CACHE FILEPATH
    "dlib's shape_predictor_68_face_landmarks.dat (the default; APATHY_DLIB_PREDICTOR in the environment overrides it)")
if(APATHY_WITH_DLIB)
  find_package(dlib CONFIG QUIET)
  if(dlib_FOUND AND EXISTS ${APATHY_DLIB_PREDICTOR})
    target_link_libraries(apathy_core PRIVATE dlib::dlib)
    target_compile_definitions(apathy_core PRIVATE APATHY_HAVE_DLIB APATHY_DEFAULT_PREDICTOR="${APATHY_DLIB_PREDICTOR}")
    message(STATUS "apathy: face detection with dlib ${dlib_VERSION}")
  else()
    message(STATUS "apathy: no dlib, or no shape predictor at ${APATHY_DLIB_PREDICTOR} (libdlib-dev, libdlib-data): --image says so")
  endif()
endif()
