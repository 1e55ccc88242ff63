# Fuzz targets: targets/<name>.cpp each define fuzz_targets::<name> (fuzz_target.hpp).
# Added when asked for (APATHY_BUILD_FUZZ; the test command asks): `fuzz_replay <name>` runs the
# committed corpus/<name> and regressions/<name> inputs as the ctest fuzz_corpus_<name>; one
# program for every target, so that a unity build compiles them as one file. With APATHY_FUZZ
# (clang) each target is also a libFuzzer binary fuzz_<name>, and a 10-second run of it is the
# ctest fuzz_run_<name>.
set(APATHY_FUZZ_TARGETS pts recipe model obj bnd fit_result manifest cache image)
if(APATHY_BUILD_VIEWER)
  list(APPEND APATHY_FUZZ_TARGETS scene)  # the scene reader lives in the viewer's logic library
endif()

add_library(apathy_fuzz_support STATIC fuzz_support.cpp)
target_include_directories(apathy_fuzz_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(apathy_fuzz_support PUBLIC apathy_core apathy_testing)
set(replay_sources replay_main.cpp)
foreach(name ${APATHY_FUZZ_TARGETS})
  list(APPEND replay_sources targets/${name}.cpp)
endforeach()
add_executable(fuzz_replay ${replay_sources})
target_link_libraries(fuzz_replay PRIVATE apathy_fuzz_support)
if(APATHY_BUILD_VIEWER)
  target_link_libraries(fuzz_replay PRIVATE apathy_viewer_state)
  target_compile_definitions(fuzz_replay PRIVATE APATHY_FUZZ_SCENE)
endif()

add_executable(fuzz_cache_seeds targets/cache_seeds.cpp)
target_link_libraries(fuzz_cache_seeds PRIVATE apathy_core apathy_testing)

foreach(name ${APATHY_FUZZ_TARGETS})
  set(links apathy_fuzz_support)
  if(name STREQUAL "scene")
    list(APPEND links apathy_viewer_state)
  endif()
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  endif()

  if(APATHY_BUILD_TESTS)
    add_test(NAME fuzz_corpus_${name} COMMAND fuzz_replay ${name} ${inputs})
    set_tests_properties(fuzz_corpus_${name} PROPERTIES LABELS fuzz)
  endif()

  if(APATHY_FUZZ)
    add_executable(fuzz_${name} fuzz_entry.cpp targets/${name}.cpp)
    target_compile_definitions(fuzz_${name} PRIVATE APATHY_FUZZ_TARGET=${name})
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${name} PRIVATE ${links} -fsanitize=fuzzer)
    if(APATHY_BUILD_TESTS)
      # New inputs go to a scratch corpus in the build tree; the committed one is only read.
      set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch_corpus/${name})
      file(MAKE_DIRECTORY ${scratch} ${CMAKE_CURRENT_BINARY_DIR}/findings)
      add_test(NAME fuzz_run_${name}
               COMMAND fuzz_${name} -max_total_time=10 -timeout=20 -rss_limit_mb=2048 -print_final_stats=1
                       -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/findings/${name}- ${scratch} ${inputs})
      set_tests_properties(fuzz_run_${name} PROPERTIES LABELS fuzz TIMEOUT 120)
    endif()
  endif()
endforeach()

# Every fuzz executable, so a build can ask for them by one name (scripts/test-sanitizers.sh).
add_custom_target(apathy_fuzzers)
add_dependencies(apathy_fuzzers fuzz_replay)
if(APATHY_FUZZ)
  foreach(name ${APATHY_FUZZ_TARGETS})
    add_dependencies(apathy_fuzzers fuzz_${name})
  endforeach()
endif()
