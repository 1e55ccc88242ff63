# A program that builds on an installed apathy, as another project would:
#   cmake --install build --prefix /opt/apathy
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=/opt/apathy && cmake --build build-embed
# The test suite does exactly this (tests/install/embed.sh).
cmake_minimum_required(VERSION 3.20)
project(apathy_embed LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(apathy 0.1 REQUIRED)
add_executable(embed main.cpp)
target_link_libraries(embed PRIVATE apathy::core)
