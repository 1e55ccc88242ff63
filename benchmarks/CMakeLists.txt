# One benchmark program for every speed and memory target of the issues (docs/BENCHMARKS.md):
# the core (load, train, fit, synth, landmark fit, evaluate, the large tensor) and, when the
# viewer is built, its slider update, frame, snapshot and face detection.
set(APATHY_BENCH_SOURCES bench_core.cpp bench_interop.cpp bench_large.cpp bench_photo.cpp)
if(TARGET apathy_headless)
  list(APPEND APATHY_BENCH_SOURCES bench_viewer.cpp bench_start.cpp)
endif()
add_executable(apathy_bench ${APATHY_BENCH_SOURCES})
target_link_libraries(apathy_bench PRIVATE apathy_core apathy_testing apathy_app benchmark::benchmark)
if(TARGET apathy_headless)
  target_link_libraries(apathy_bench PRIVATE apathy_headless)
  # The start-up benchmarks launch the real programs, as a user does.
  target_compile_definitions(apathy_bench PRIVATE APATHY_VIEWER_PATH="$<TARGET_FILE:apathy-viewer>" APATHY_CLI_PATH="$<TARGET_FILE:apathy>")
  add_dependencies(apathy_bench apathy-viewer apathy)
endif()

# The rank choice's validation table of docs/MODEL.md (not a timing: a report on cohorts with a known truth).
add_executable(apathy_validate_ranks validate_ranks.cpp)
target_link_libraries(apathy_validate_ranks PRIVATE apathy_core apathy_testing apathy_app)
target_compile_definitions(apathy_validate_ranks PRIVATE APATHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The photo benchmark with ground truth (docs/PHOTO_BENCHMARK.md): unseen heads rendered with photo
# skin, through dlib and fit_landmarks, scored against the truth (a report, not a timing).
add_executable(apathy_photo_truth photo_truth.cpp)
target_link_libraries(apathy_photo_truth PRIVATE apathy_core apathy_app)
target_compile_definitions(apathy_photo_truth PRIVATE APATHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The photo edit on the real example photos (docs/PHOTO_EDITS.md): holes and specks, and drawn
# marks that must stay in place, over every face and six emotions (a report, not a timing).
add_executable(apathy_photo_edits photo_edits.cpp)
target_link_libraries(apathy_photo_edits PRIVATE apathy_core apathy_testing apathy_app)

# The reproduction table's mechanism (docs/REPRODUCTION.md): the built-in cohort's scan-difficulty
# knobs swept at fixed ranks, the classification and transfer gaps read off (a report, not a timing).
add_executable(apathy_difficulty_sweep difficulty_sweep.cpp)
target_link_libraries(apathy_difficulty_sweep PRIVATE apathy_core apathy_app)
