cmake_minimum_required(VERSION 3.20)
project(apathy VERSION 0.1.0 LANGUAGES CXX)

# Star-shaped tensor face models (Grasshof et al., FG 2017).
# Layers: core/ (Eigen + small parsers, no GL) <- cli/ <- viewer/ (later).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(APATHY_NATIVE "Optimise for the building machine's CPU (-march=native)" ON)
option(APATHY_BUILD_TESTS "Build the doctest suite" ON)
option(APATHY_BUILD_BENCHMARKS "Build the Google Benchmark program" ON)
option(APATHY_SANITIZE "Instrument the whole build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(APATHY_FUZZ "Also build the libFuzzer targets in fuzz/ (clang; implies APATHY_SANITIZE)" OFF)
if(APATHY_SANITIZE OR APATHY_FUZZ)
  # Undefined behaviour aborts, so a test that hits it fails instead of printing and passing.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(APATHY_FUZZ)
  # Every library the targets link is instrumented for coverage, or the fuzzer is blind there.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

if(APATHY_NATIVE AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-march=native)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-Wall -Wextra)
endif()
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports false positives inside its own AVX-512 headers.
  add_compile_options(-Wno-maybe-uninitialized -Wno-uninitialized)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tinyobjloader CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)
find_package(ZLIB REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

add_subdirectory(core)
add_subdirectory(cli)
option(APATHY_BUILD_VIEWER "Build the GLFW viewer and the OSMesa renderer" ON)
if(APATHY_BUILD_VIEWER)
  add_subdirectory(viewer)
endif()

option(APATHY_BUILD_PYTHON "Build the Python module (pybind11)" ON)
if(APATHY_BUILD_PYTHON)
  # The module is a shared library: the core it links must be position-independent.
  set_target_properties(apathy_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(python)
endif()

if(APATHY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)  # the replay programs in every build; libFuzzer binaries with APATHY_FUZZ
if(APATHY_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG QUIET)
  if(benchmark_FOUND)
    add_subdirectory(benchmarks)
  else()
    message(STATUS "Google Benchmark not found: benchmarks/ skipped")
  endif()
endif()
