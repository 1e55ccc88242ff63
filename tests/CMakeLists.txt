find_package(doctest CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(doctest)

# doctest's main, compiled once for every test program below.
add_library(apathy_test_main OBJECT test_main.cpp)
target_link_libraries(apathy_test_main PRIVATE doctest::doctest)

# One executable per layer keeps link times short; doctest_discover_tests registers each case.
# The core's tests mirror its layers: tests/core/LAYER/test_FILE.cpp tests core/LAYER/src/FILE.cpp.
add_executable(test_core
  $<TARGET_OBJECTS:apathy_test_main>
  core/model/test_coarse_mesh.cpp core/model/test_fit.cpp core/model/test_hosvd.cpp
  core/model/test_model.cpp core/model/test_morph.cpp core/model/test_person_typicality.cpp
  core/model/test_pursuit.cpp core/model/test_reading.cpp core/model/test_star.cpp
  core/io/test_atomic_file.cpp core/io/test_dataset_io.cpp core/io/test_gltf_export.cpp
  core/io/test_image.cpp core/io/test_layouts.cpp core/io/test_mesh_io.cpp core/io/test_model_file.cpp
  core/io/test_npz.cpp core/io/test_plot.cpp core/io/test_pts.cpp
  core/data/test_cohort.cpp core/data/test_face_asset.cpp core/data/test_ict_import.cpp
  core/data/test_scan_difficulty.cpp
  core/photo/test_landmark_fit.cpp core/photo/test_photo_camera.cpp core/photo/test_photo_edit.cpp
  core/photo/test_photo_expressions.cpp
  core/photo/test_photo_texture.cpp
  core/report/test_experiments.cpp core/report/test_figures.cpp core/report/test_folds.cpp
  core/report/test_rank_selection.cpp
)
# The .glb export is read back with tinygltf, a reader independent of the writer.
find_package(TinyGLTF CONFIG REQUIRED)
target_link_libraries(test_core PRIVATE apathy_core apathy_testing apathy_app doctest::doctest TinyGLTF::TinyGLTF)
# The folds test compares the fold engines of core/report/src/folds.hpp, a private header; the
# shared scratch folder is tests/core/temp_folder.hpp.
target_include_directories(test_core PRIVATE ${PROJECT_SOURCE_DIR}/core/report/src ${CMAKE_CURRENT_SOURCE_DIR}/core)
# The labelled real photos' CSV (tests/photos/expressions.csv) is read from the source tree.
target_compile_definitions(test_core PRIVATE APATHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
doctest_discover_tests(test_core PROPERTIES LABELS core)

if(TARGET apathy)  # the command-line program's tests
  add_executable(test_cli $<TARGET_OBJECTS:apathy_test_main> cli/test_cli.cpp cli/test_no_data_loss.cpp)
  target_link_libraries(test_cli PRIVATE apathy_core apathy_testing doctest::doctest)
  target_compile_definitions(test_cli PRIVATE APATHY_CLI="$<TARGET_FILE:apathy>")
  add_dependencies(test_cli apathy)
  doctest_discover_tests(test_cli PROPERTIES LABELS cli)

  # The model file opened with numpy alone (Debian's python3-numpy; the setup script installs it).
  find_program(APATHY_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(APATHY_SYSTEM_PYTHON)
    add_test(NAME numpy_reads_model
             COMMAND ${APATHY_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/numpy_reads_model.py
                     $<TARGET_FILE:apathy> ${CMAKE_CURRENT_BINARY_DIR}/numpy_reads_model)
    set_tests_properties(numpy_reads_model PROPERTIES LABELS cli)
    add_test(NAME numpy_reads_cache
             COMMAND ${APATHY_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/cli/numpy_reads_cache.py
                     $<TARGET_FILE:apathy> ${CMAKE_CURRENT_BINARY_DIR}/numpy_reads_cache)
    set_tests_properties(numpy_reads_cache PROPERTIES LABELS cli)
  endif()

  # apathy export-gltf checked by the Khronos glTF validator (npm; the setup script installs it).
  add_test(NAME gltf_validator
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/gltf_export.sh $<TARGET_FILE:apathy>
                   ${CMAKE_CURRENT_BINARY_DIR}/gltf_export ${PROJECT_SOURCE_DIR}/tools/gltf-validator)
  set_tests_properties(gltf_validator PROPERTIES LABELS cli)
endif()

# `import apathy` with the Python the module was built for (Debian's, with its numpy).
if(TARGET apathy_python)
  add_test(NAME python_module
           COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/python/test_module.py $<TARGET_FILE:apathy>
                   ${CMAKE_CURRENT_BINARY_DIR}/python_module)
  set_tests_properties(python_module PROPERTIES LABELS python ENVIRONMENT PYTHONPATH=$<TARGET_FILE_DIR:apathy_python>)
endif()

if(APATHY_BUILD_VIEWER AND TARGET apathy)
  # The panels' actions and the scene file, without a window.
  add_executable(test_viewer $<TARGET_OBJECTS:apathy_test_main> viewer/test_app_state.cpp viewer/test_camera.cpp viewer/test_vertex_materials.cpp viewer/test_requests.cpp viewer/test_viewer_files.cpp)
  target_link_libraries(test_viewer PRIVATE apathy_viewer_state apathy_testing apathy_app doctest::doctest)
  doctest_discover_tests(test_viewer PROPERTIES LABELS viewer)

  # Snapshot tests through OSMesa (label render).
  add_executable(test_render $<TARGET_OBJECTS:apathy_test_main> render/test_render.cpp render/test_panel_layout.cpp render/test_thumbnails.cpp)
  target_link_libraries(test_render PRIVATE apathy_headless apathy_testing apathy_app doctest::doctest)
  target_compile_definitions(test_render PRIVATE
    APATHY_BASELINE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/render/baselines"
    APATHY_RENDER_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/render_output")
  doctest_discover_tests(test_render PROPERTIES LABELS render)

  add_executable(test_render_cli $<TARGET_OBJECTS:apathy_test_main> render/test_render_cli.cpp)
  target_link_libraries(test_render_cli PRIVATE apathy_headless doctest::doctest)
  target_compile_definitions(test_render_cli PRIVATE APATHY_RENDER="$<TARGET_FILE:apathy-render>"
                                                     APATHY_VIEWER="$<TARGET_FILE:apathy-viewer>")
  add_dependencies(test_render_cli apathy-render apathy-viewer)
  doctest_discover_tests(test_render_cli PROPERTIES LABELS render)

  # Random panel actions on the GL-free state for a given time (scripts/soak.sh; not in ctest).
  add_executable(soak_viewer_state soak/soak_state.cpp)
  target_link_libraries(soak_viewer_state PRIVATE apathy_viewer_state apathy_testing)

  # The real window driven with xdotool under Xvfb, as a person would (label gui).
  add_executable(png_region_diff gui/png_region_diff.cpp)
  target_link_libraries(png_region_diff PRIVATE apathy_core)
  add_test(NAME gui_end_to_end
           COMMAND xvfb-run -a -s "-screen 0 1280x720x24" bash ${CMAKE_CURRENT_SOURCE_DIR}/gui/gui_e2e.sh
                   $<TARGET_FILE:apathy-viewer> $<TARGET_FILE:png_region_diff> ${CMAKE_CURRENT_BINARY_DIR}/gui_e2e)
  set_tests_properties(gui_end_to_end PROPERTIES LABELS gui TIMEOUT 180)

  # The photo fit end to end: apathy-render's photo, apathy fit-landmarks (dlib), the viewer.
  add_executable(test_photo_fit $<TARGET_OBJECTS:apathy_test_main> render/test_photo_fit.cpp)
  target_link_libraries(test_photo_fit PRIVATE apathy_headless doctest::doctest nlohmann_json::nlohmann_json)
  target_compile_definitions(test_photo_fit PRIVATE APATHY_RENDER="$<TARGET_FILE:apathy-render>"
                                                    APATHY_VIEWER="$<TARGET_FILE:apathy-viewer>" APATHY_CLI="$<TARGET_FILE:apathy>")
  add_dependencies(test_photo_fit apathy-render apathy-viewer apathy)
  doctest_discover_tests(test_photo_fit PROPERTIES LABELS render)
endif()

# find_package(apathy) from an installed tree, and a core-only configure (not under the sanitizers:
# the example is built as a user builds it, without them).
if(NOT APATHY_SANITIZE AND NOT APATHY_FUZZ)
  add_test(NAME install_and_embed
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/embed.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/install_and_embed)
  set_tests_properties(install_and_embed PROPERTIES LABELS install TIMEOUT 300)
endif()

# The layout of every C++ file (.clang-format) and the library's lint (.clang-tidy, over the
# compile commands of this build), with the tools install-deps.sh --tests installs. Not under the
# sanitizers: one check is enough.
find_program(APATHY_CLANG_FORMAT clang-format)
find_program(APATHY_RUN_CLANG_TIDY run-clang-tidy)
if(NOT APATHY_SANITIZE AND NOT APATHY_FUZZ)
  # No function over 80 lines, in any folder (a long function is a list of steps without names).
  find_program(APATHY_PYTHON3 NAMES python3)
  if(APATHY_PYTHON3)
    add_test(NAME function_lengths COMMAND ${APATHY_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/style/function_lengths.py ${PROJECT_SOURCE_DIR} 80)
    set_tests_properties(function_lengths PROPERTIES LABELS style)
  endif()
  if(APATHY_CLANG_FORMAT)
    add_test(NAME clang_format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/style/check_format.sh ${PROJECT_SOURCE_DIR})
    set_tests_properties(clang_format PROPERTIES LABELS style)
  else()
    message(STATUS "clang-format not found: the layout test is left out (scripts/install-deps.sh --tests)")
  endif()
  if(APATHY_RUN_CLANG_TIDY)
    # Four tests of about ten files each, one process apiece: they run beside the rest of the
    # suite rather than holding both cores for a quarter of an hour. COST starts them first.
    foreach(group "core/model" "core/io" "core/data|core/testing" "core/report|core/photo|app")
      string(REGEX REPLACE "[^a-z]+" "_" group_name "${group}")
      add_test(NAME clang_tidy_${group_name}
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/style/check_tidy.sh ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR} "${group}")
      set_tests_properties(clang_tidy_${group_name} PROPERTIES LABELS style TIMEOUT 1200 COST 1000)
    endforeach()
  else()
    message(STATUS "run-clang-tidy not found: the lint test is left out (scripts/install-deps.sh --tests)")
  endif()
endif()

# doctest_discover_tests passes case names through CMake lists: a ';' in a name would register a
# test that filters out its own case and passes having run nothing. Refuse such names.
file(GLOB_RECURSE APATHY_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${APATHY_TEST_SOURCES})
  file(STRINGS ${source} cases REGEX "TEST_CASE\\(\"[^\"]*;")
  if(cases)
    message(FATAL_ERROR "${source}: a TEST_CASE name contains ';' (ctest would run nothing for it)")
  endif()
endforeach()
