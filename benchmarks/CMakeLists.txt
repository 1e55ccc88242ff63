add_executable(apathy_bench bench_core.cpp)
target_link_libraries(apathy_bench PRIVATE apathy_core benchmark::benchmark)

if(TARGET apathy_headless)
  add_executable(apathy_bench_viewer bench_viewer.cpp)
  target_link_libraries(apathy_bench_viewer PRIVATE apathy_headless benchmark::benchmark)
endif()
