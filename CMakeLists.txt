cmake_minimum_required(VERSION 3.20)
project(apathy VERSION 0.1.0 LANGUAGES CXX)

# Star-shaped tensor face models (Grasshof et al., FG 2017).
# Layers: core/ (the library, itself layered: core/CMakeLists.txt; no GL) <- app/ (what the
# programs share) <- cli/, viewer/, python/.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)  # for clang-tidy (ctest -L style) and editors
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

option(APATHY_BUILD_CLI "Build the apathy command-line program" ON)
option(APATHY_BUILD_VIEWER "Build the GLFW viewer and the OSMesa renderer" ON)
option(APATHY_BUILD_PYTHON "Build the Python module (pybind11)" ON)
option(APATHY_BUILD_FUZZ "Build fuzz/: replays of the committed corpora as tests (and libFuzzer binaries with APATHY_FUZZ)" OFF)
if(APATHY_BUILD_PYTHON)
  # The module is a shared library: the static libraries it links must be position-independent.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
endif()

# Each directory finds the packages it uses: core/ needs Eigen, OpenMP and small parsers only;
# CLI11 is the programs', GL the viewer's.
add_subdirectory(core)
if(APATHY_BUILD_CLI OR APATHY_BUILD_VIEWER OR APATHY_BUILD_PYTHON OR APATHY_BUILD_TESTS OR APATHY_BUILD_BENCHMARKS)
  add_subdirectory(app)  # what the programs share
endif()
if(APATHY_BUILD_CLI)
  add_subdirectory(cli)
endif()
if(APATHY_BUILD_VIEWER)
  add_subdirectory(viewer)
endif()
if(APATHY_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(APATHY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(APATHY_BUILD_FUZZ OR APATHY_FUZZ)
  add_subdirectory(fuzz)
endif()
if(APATHY_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG QUIET)
  if(benchmark_FOUND)
    add_subdirectory(benchmarks)
  else()
    message(STATUS "Google Benchmark not found: benchmarks/ skipped")
  endif()
endif()
