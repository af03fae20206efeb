# Google Benchmark suites: bench/bench_<name>.cpp -> bench_<name>. Peers (OMPL, BGL) in bench/peers/.
find_package(benchmark REQUIRED)
file(GLOB SITENAV_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${SITENAV_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sitenav sitenav_io benchmark::benchmark)
  # The library's internal headers too (src/<stage>/, e.g. planning/heuristic.hpp).
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name} PRIVATE SITENAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/peers/CMakeLists.txt)
  add_subdirectory(peers)
endif()

# The held-out manoeuvres as files for scripts/heldout-eval.sh (not a benchmark binary itself).
add_executable(heldout_export heldout_export.cpp)
target_link_libraries(heldout_export PRIVATE sitenav sitenav_io)
