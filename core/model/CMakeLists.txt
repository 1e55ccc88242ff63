# apathy::model: the method itself, on shapes in memory. Eigen and OpenMP only.
apathy_layer(model
  src/coarse_mesh.cpp
  src/dataset.cpp
  src/emotions.cpp
  src/fit.cpp
  src/hosvd.cpp
  src/impute.cpp
  src/memory.cpp
  src/model.cpp
  src/morph.cpp
  src/person_typicality.cpp
  src/pursuit.cpp
  src/reading.cpp
  src/star.cpp)
target_link_libraries(apathy_model PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# Eigen's allocation alignment would follow the instruction set (64 bytes with AVX-512, 16 with
# SSE2): memory Eigen allocated in the library and freed in a program built for another CPU (or
# the reverse) would then be freed the wrong way, and fixed-size members laid out differently.
# So the alignment travels with the library instead of -march=native (which stays the build's own,
# APATHY_NATIVE): library and programs agree whatever each is compiled for.
target_compile_definitions(apathy_model PUBLIC EIGEN_MAX_ALIGN_BYTES=64 EIGEN_MAX_STATIC_ALIGN_BYTES=64)
