# What the programs share (apathy, apathy-viewer, apathy-render, the Python module) and a library
# user does not need: where data and models come from (--data, --model, the built-in cohort), the
# person and expression options, and the programs' exit codes.
add_library(apathy_app STATIC sources.cpp)
target_include_directories(apathy_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(apathy_app PUBLIC apathy_core)
# The programs write a reading's JSON with the library's own helper (core/internal/apathy/reading_json.hpp).
find_package(nlohmann_json 3 REQUIRED)
target_include_directories(apathy_app PUBLIC ${PROJECT_SOURCE_DIR}/core/internal)
target_link_libraries(apathy_app PUBLIC nlohmann_json::nlohmann_json)
