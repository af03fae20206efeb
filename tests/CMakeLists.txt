# One GoogleTest executable per pipeline stage: tests/<stage>/*.cpp -> test_<stage>.
# Files named slow_*.cpp go to test_<stage>_slow, labelled `slow` (skipped in the sanitizer run);
# files named threads_*.cpp (code called from several threads at once) to test_<stage>_threads,
# labelled `threads` (the ThreadSanitizer run, `make test-tsan`).
find_package(GTest REQUIRED)
include(GoogleTest)

add_library(sitenav_testsupport INTERFACE)
# Tests may include the library's internal headers (src/<stage>/, e.g. grid/astar.hpp).
target_include_directories(sitenav_testsupport INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}
                           ${PROJECT_SOURCE_DIR}/src)
if(TARGET sitenav_cli)
  set(SITENAV_CLI_FILE "$<TARGET_FILE:sitenav_cli>")
else()
  set(SITENAV_CLI_FILE "")
endif()
target_compile_definitions(sitenav_testsupport INTERFACE
  SITENAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SITENAV_CLI_PATH="${SITENAV_CLI_FILE}")

file(GLOB SITENAV_TEST_STAGES LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(stage_dir ${SITENAV_TEST_STAGES})
  if(NOT IS_DIRECTORY ${stage_dir})
    continue()
  endif()
  get_filename_component(stage ${stage_dir} NAME)
  if(stage STREQUAL "support")
    continue()
  endif()
  if(stage STREQUAL "cli" AND NOT TARGET sitenav_cli)
    continue()
  endif()
  file(GLOB all_sources CONFIGURE_DEPENDS ${stage_dir}/*.cpp)
  set(fast_sources "")
  set(slow_sources "")
  set(threads_sources "")
  foreach(src ${all_sources})
    get_filename_component(fname ${src} NAME)
    if(fname MATCHES "^slow_")
      list(APPEND slow_sources ${src})
    elseif(fname MATCHES "^threads_")
      list(APPEND threads_sources ${src})
    else()
      list(APPEND fast_sources ${src})
    endif()
  endforeach()
  foreach(kind fast slow threads)
    if(NOT ${kind}_sources)
      continue()
    endif()
    if(kind STREQUAL "fast")
      set(target test_${stage})
    else()
      set(target test_${stage}_${kind})
    endif()
    add_executable(${target} ${${kind}_sources})
    if(kind STREQUAL "threads")  # the core library alone: the sanitized build compiles no more
      list(APPEND SITENAV_THREADED_TESTS ${target})
      target_link_libraries(${target} PRIVATE sitenav sitenav_testsupport GTest::gtest
                            GTest::gtest_main GTest::gmock)
    else()
      target_link_libraries(${target} PRIVATE sitenav sitenav_io sitenav_render
                            sitenav_testsupport GTest::gtest GTest::gtest_main GTest::gmock)
    endif()
    if(TARGET sitenav_cli)
      add_dependencies(${target} sitenav_cli)
    endif()
    if(kind STREQUAL "fast")
      gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "${stage}")
    else()
      gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "${kind};${stage}")
    endif()
  endforeach()
endforeach()
# The threaded tests alone (the ThreadSanitizer build builds only these, `make test-tsan`).
add_custom_target(threaded_tests DEPENDS ${SITENAV_THREADED_TESTS})

# The pipeline's stages include only themselves and earlier stages (docs/ARCHITECTURE.md).
add_test(NAME StageOrder COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-stage-order.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(StageOrder PROPERTIES LABELS "structure")

# Every C++ file is formatted with the repository's .clang-format (scripts/check-format.sh).
add_test(NAME Format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(Format PROPERTIES LABELS "structure")

# No function over 80 lines in src/ or include/ (scripts/check-function-length.py names each).
add_test(NAME FunctionLength COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/check-function-length.py
         ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include)
set_tests_properties(FunctionLength PROPERTIES LABELS "structure")
