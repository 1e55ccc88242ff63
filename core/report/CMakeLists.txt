# apathy::report: the paper's experiments (transfer errors, classification), the cross-validation
# of ranks and lambdas they share their folds with (src/folds.hpp), and the report's figures.
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
apathy_layer(report
  src/experiments.cpp
  src/figures.cpp
  src/folds.cpp
  src/plot.cpp
  src/mode_statistics.cpp
  src/rank_selection.cpp
  src/streamed_folds.cpp)
target_link_libraries(apathy_report PUBLIC apathy_photo apathy_io apathy_model PRIVATE $<BUILD_INTERFACE:PkgConfig::STB>)
