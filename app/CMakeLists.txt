# What the programs share (apathy, apathy-viewer, apathy-render, the Python module) and a library
# user does not need: where data and models come from (--data, --model, the built-in cohort), the
# person and expression options, and the programs' exit codes.
add_library(apathy_app STATIC sources.cpp)
target_include_directories(apathy_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(apathy_app PUBLIC apathy_core)
