# The apathy library, in layers that each build on the ones before:
#   apathy::model   HOSVD, star, pursuit, fits, morphs, the dataset in memory (Eigen and OpenMP only)
#   apathy::io      files: npz, model files, OBJ, pts, images, plots, datasets, layouts, glTF, atomic writes
#   apathy::data    cohorts: the built-in real face, the procedural face, ICT-FaceKit import
#   apathy::photo   photos: face detection (the only dlib user), landmark fits, texture and edit
#   apathy::report  the paper's experiments, rank and lambda cross-validation, the report's figures
#   apathy::core    all of them (what the programs link; the installed umbrella apathy/apathy.hpp)
# No layer has OpenGL or window code. Headers a layer keeps to itself stay in its src/; the ones
# several layers share without publishing them (memory accounting, the model's kernels the folds
# reuse, the parallel loop, JSON helpers) are in internal/, which is not installed.
include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# apathy_layer(NAME sources...): the target apathy_NAME (apathy::NAME), its public headers in
# NAME/include, its private ones in NAME/src.
function(apathy_layer name)
  add_library(apathy_${name} ${ARGN})
  add_library(apathy::${name} ALIAS apathy_${name})
  # Position-independent, so that a shared library (the Python module, another project's plugin)
  # can link the installed archives; C++17, which the headers need, required of whoever uses them.
  set_target_properties(apathy_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(apathy_${name} PUBLIC cxx_std_17)
  target_include_directories(apathy_${name}
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${APATHY_CORE_DIR}/internal)
endfunction()
set(APATHY_CORE_DIR ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(model)
add_subdirectory(io)
add_subdirectory(data)
add_subdirectory(photo)
add_subdirectory(report)

add_library(apathy_core INTERFACE)
add_library(apathy::core ALIAS apathy_core)
set_target_properties(apathy_core PROPERTIES EXPORT_NAME core)
target_include_directories(apathy_core INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(apathy_core INTERFACE apathy_model apathy_io apathy_data apathy_photo apathy_report)

# Planted data with known structure, for the tests, benchmarks and fuzz seeds: not installed.
add_library(apathy_testing STATIC testing/src/planted.cpp testing/src/planted_photo.cpp)
target_include_directories(apathy_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/testing/include)
target_link_libraries(apathy_testing PUBLIC apathy_model apathy_photo PRIVATE apathy_io)

include(install.cmake)
