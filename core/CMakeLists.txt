# apathy_core: the model library. Eigen and small parsing and image libraries only; no OpenGL, no window.
add_library(apathy_core
  src/atomic_file.cpp
  src/cohort.cpp
  src/cohort_expressions.cpp
  src/cohort_face.cpp
  src/cohort_landmarks.cpp
  src/dataset_io.cpp
  src/experiments.cpp
  src/figures.cpp
  src/fit.cpp
  src/hosvd.cpp
  src/image.cpp
  src/landmark_fit.cpp
  src/memory.cpp
  src/mesh_io.cpp
  src/model.cpp
  src/model_file.cpp
  src/morph.cpp
  src/npz.cpp
  src/planted.cpp
  src/plot.cpp
  src/pts.cpp
  src/pursuit.cpp
  src/sources.cpp
  src/star.cpp
)
target_include_directories(apathy_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(apathy_core
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE tinyobjloader::tinyobjloader nlohmann_json::nlohmann_json PkgConfig::STB)
