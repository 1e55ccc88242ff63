# apathy::report: the paper's experiments (transfer errors, classification), the cross-validation
# of ranks and lambdas they share their folds with (src/folds.hpp), and the report's figures.
apathy_layer(report
  src/experiments.cpp
  src/figures.cpp
  src/folds.cpp
  src/mode_statistics.cpp
  src/rank_selection.cpp
  src/streamed_folds.cpp)
target_link_libraries(apathy_report PUBLIC apathy_io apathy_model)
