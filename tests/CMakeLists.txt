find_package(doctest CONFIG REQUIRED)
include(doctest)

# One executable per layer keeps link times short; doctest_discover_tests registers each case.
add_executable(test_core
  test_main.cpp
  core/test_dataset_io.cpp
  core/test_fit.cpp
  core/test_hosvd.cpp
  core/test_model_file.cpp
  core/test_pursuit.cpp
  core/test_star.cpp
)
target_link_libraries(test_core PRIVATE apathy_core doctest::doctest)
doctest_discover_tests(test_core PROPERTIES LABELS core)

add_executable(test_cli test_main.cpp cli/test_cli.cpp)
target_link_libraries(test_cli PRIVATE apathy_core doctest::doctest)
target_compile_definitions(test_cli PRIVATE APATHY_CLI="$<TARGET_FILE:apathy>")
add_dependencies(test_cli apathy)
doctest_discover_tests(test_cli PROPERTIES LABELS cli)
