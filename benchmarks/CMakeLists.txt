add_executable(apathy_bench bench_core.cpp)
target_link_libraries(apathy_bench PRIVATE apathy_core benchmark::benchmark)
