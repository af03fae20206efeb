# A program that embeds sitenav through its installed CMake package (the targets bring C++20):
#   cmake -S examples/embed -B build/embed -DCMAKE_PREFIX_PATH=<install prefix> && cmake --build build/embed
cmake_minimum_required(VERSION 3.25)
project(sitenav_embed LANGUAGES CXX)
find_package(sitenav REQUIRED COMPONENTS core io)
add_executable(plan_once plan_once.cpp)
target_link_libraries(plan_once PRIVATE sitenav::sitenav sitenav::io)
