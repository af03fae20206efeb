cmake_minimum_required(VERSION 3.25)
project(sitenav VERSION 0.1.0 LANGUAGES CXX)

option(SITENAV_BUILD_APPS "Build the sitenav CLI" ON)
option(SITENAV_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SITENAV_BUILD_BENCH "Build the Google Benchmark suites and the peers (OMPL, BGL)" OFF)
option(SITENAV_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SITENAV_TSAN "Build with ThreadSanitizer (the threaded tests, make test-tsan)" OFF)
option(SITENAV_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(SITENAV_BUILD_PYTHON "Build the Python module sitenav (pybind11, numpy)" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wpedantic)

if(SITENAV_SANITIZE OR SITENAV_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SITENAV_TSAN)
  if(SITENAV_SANITIZE OR SITENAV_FUZZ)
    message(FATAL_ERROR "SITENAV_TSAN cannot be combined with SITENAV_SANITIZE or SITENAV_FUZZ")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PNG REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(Threads REQUIRED)

# --- core library: the pipeline, standard library and Eigen only -------------------------------
file(GLOB_RECURSE SITENAV_CORE_SOURCES CONFIGURE_DEPENDS
  src/core/*.cpp src/grid/*.cpp src/planning/*.cpp src/trajectory/*.cpp
  src/tracking/*.cpp src/navigation/*.cpp src/simulation/*.cpp src/localization/*.cpp)
add_library(sitenav ${SITENAV_CORE_SOURCES})
# The distance field's per-corner sqrt and selects vectorize only without errno and FP traps
# (neither changes a value: src/grid/obstacle_field.cpp, cornerValue).
set_source_files_properties(src/grid/obstacle_field.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
add_library(sitenav::sitenav ALIAS sitenav)
target_include_directories(sitenav PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(sitenav PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(sitenav PUBLIC Eigen3::Eigen Threads::Threads)
# Users of the installed package compile the headers as C++20 too (std::span, std::numbers).
target_compile_features(sitenav PUBLIC cxx_std_20)

# --- io: map loaders, YAML/JSON files ---------------------------------------------------------
file(GLOB_RECURSE SITENAV_IO_SOURCES CONFIGURE_DEPENDS src/io/*.cpp)
if(SITENAV_IO_SOURCES)
  add_library(sitenav_io ${SITENAV_IO_SOURCES})
  target_link_libraries(sitenav_io PUBLIC sitenav yaml-cpp nlohmann_json::nlohmann_json
                        PRIVATE PNG::PNG ZLIB::ZLIB)
else()
  add_library(sitenav_io INTERFACE)
  target_link_libraries(sitenav_io INTERFACE sitenav)
endif()
add_library(sitenav::io ALIAS sitenav_io)

# --- render: Cairo pictures (PNG/SVG) ---------------------------------------------------------
file(GLOB_RECURSE SITENAV_RENDER_SOURCES CONFIGURE_DEPENDS src/render/*.cpp)
if(SITENAV_RENDER_SOURCES)
  add_library(sitenav_render ${SITENAV_RENDER_SOURCES})
  target_link_libraries(sitenav_render PUBLIC sitenav PRIVATE PkgConfig::CAIRO)
else()
  add_library(sitenav_render INTERFACE)
  target_link_libraries(sitenav_render INTERFACE sitenav)
endif()
add_library(sitenav::render ALIAS sitenav_render)
set_target_properties(sitenav_io PROPERTIES EXPORT_NAME io)
set_target_properties(sitenav_render PROPERTIES EXPORT_NAME render)

if(SITENAV_BUILD_APPS AND NOT SITENAV_FUZZ)
  find_package(CLI11 REQUIRED)
  file(GLOB SITENAV_APP_SOURCES CONFIGURE_DEPENDS apps/sitenav/*.cpp)
  add_executable(sitenav_cli ${SITENAV_APP_SOURCES})
  set_target_properties(sitenav_cli PROPERTIES OUTPUT_NAME sitenav)
  target_link_libraries(sitenav_cli PRIVATE sitenav sitenav_io sitenav_render CLI11::CLI11
                        nlohmann_json::nlohmann_json yaml-cpp)
  target_compile_definitions(sitenav_cli PRIVATE SITENAV_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
                            SITENAV_VERSION="${PROJECT_VERSION}")
endif()

# Development tools (not installed): tools/closed_loop_eval drives generated manoeuvres.
if(SITENAV_BUILD_APPS AND NOT SITENAV_FUZZ AND NOT SITENAV_SANITIZE AND NOT SITENAV_TSAN)
  add_executable(closed_loop_eval tools/closed_loop_eval.cpp)
  target_link_libraries(closed_loop_eval PRIVATE sitenav sitenav_io CLI11::CLI11 yaml-cpp)
  add_executable(live_eval tools/live_eval.cpp)
  target_link_libraries(live_eval PRIVATE sitenav sitenav_io CLI11::CLI11 yaml-cpp)
  add_executable(crossing_eval tools/crossing_eval.cpp)
  target_link_libraries(crossing_eval PRIVATE sitenav sitenav_io CLI11::CLI11 yaml-cpp Threads::Threads)
endif()

# --- install: headers, libraries, the CLI and the CMake package with the components core
# (sitenav::sitenav, Eigen only), io (sitenav::io) and render (sitenav::render), each its own
# export set so that find_package(sitenav COMPONENTS core) looks for Eigen alone -----------------
if(NOT SITENAV_FUZZ AND NOT SITENAV_SANITIZE AND NOT SITENAV_TSAN)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  foreach(component core io render)
    if(component STREQUAL "core")
      set(component_target sitenav)
    else()
      set(component_target sitenav_${component})
    endif()
    install(TARGETS ${component_target} EXPORT sitenav-${component}-targets
            ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
    install(EXPORT sitenav-${component}-targets NAMESPACE sitenav::
            DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sitenav)
  endforeach()
  if(TARGET sitenav_cli)
    install(TARGETS sitenav_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  configure_package_config_file(cmake/sitenavConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/sitenavConfig.cmake
                                INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sitenav)
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sitenavConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sitenavConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/sitenavConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sitenav)
endif()

if(SITENAV_BUILD_TESTS AND NOT SITENAV_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()

# --- the Python module (not in the sanitizer and fuzzing builds: Python is not instrumented) ---
if(SITENAV_BUILD_PYTHON AND NOT SITENAV_FUZZ AND NOT SITENAV_SANITIZE AND NOT SITENAV_TSAN)
  # The system interpreter, whose packages scripts/install-deps.sh installs, unless one is named
  # (a pyenv or venv python first on PATH has no Debian numpy).
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  add_subdirectory(python)
endif()

# MCAP logs read back by Foxglove's own reader and schemas (npm, installed into the build tree).
if(SITENAV_BUILD_TESTS AND TARGET sitenav_cli)
  if(TARGET sitenav_python)
    set(SITENAV_MCAP_PYTHONPATH $<TARGET_FILE_DIR:sitenav_python>)
  else()
    set(SITENAV_MCAP_PYTHONPATH "")
  endif()
  add_test(NAME McapFoxglove COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-mcap.sh
           $<TARGET_FILE:sitenav_cli> ${CMAKE_BINARY_DIR}/node ${SITENAV_MCAP_PYTHONPATH})
  set_tests_properties(McapFoxglove PROPERTIES LABELS "mcap" TIMEOUT 900 SKIP_RETURN_CODE 77)
endif()

if(SITENAV_FUZZ)
  add_subdirectory(fuzz)
endif()

if(SITENAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
