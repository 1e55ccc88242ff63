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
  src/pursuit.cpp
  src/reading.cpp
  src/star.cpp)
target_link_libraries(apathy_model PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
# Eigen's vector width and allocation alignment follow the instruction set (64 bytes with AVX-512):
# whoever links the library must compile for the same one, so -march=native travels with it.
if(APATHY_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(apathy_model INTERFACE -march=native)
endif()
