# The core alone through the installed CMake package: find_package(sitenav COMPONENTS core)
# needs Eigen and nothing else, and the target brings C++20 with it (no CMAKE_CXX_STANDARD here).
#   cmake -S examples/embed_core -B build/embed_core -DCMAKE_PREFIX_PATH=<install prefix>
# SITENAV_COMPONENTS (default core) lets `make test-embed` show that asking for io without its
# dependencies fails.
cmake_minimum_required(VERSION 3.25)
project(sitenav_embed_core LANGUAGES CXX)
set(SITENAV_COMPONENTS core CACHE STRING "sitenav components to require")
find_package(sitenav REQUIRED COMPONENTS ${SITENAV_COMPONENTS})
add_executable(plan_demo plan_demo.cpp)
target_link_libraries(plan_demo PRIVATE sitenav::sitenav)
