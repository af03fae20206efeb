# The Python module `sitenav` (pybind11): built into <build>/python/, installed under
# <prefix>/lib/python3/dist-packages/. Built for the system interpreter, where Debian's numpy
# and pytest live (scripts/install-deps.sh).
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimisation (its serial-LTRANS note would be the build's only warning).
pybind11_add_module(sitenav_python NO_EXTRAS sitenav_module.cpp py_args.cpp)
set_target_properties(sitenav_python PROPERTIES OUTPUT_NAME sitenav
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(sitenav_python PRIVATE sitenav sitenav_io)
target_compile_definitions(sitenav_python PRIVATE SITENAV_VERSION="${PROJECT_VERSION}")

install(TARGETS sitenav_python LIBRARY DESTINATION lib/python3/dist-packages)
# The type stubs beside the module (editors complete the API from them).
configure_file(sitenav.pyi ${CMAKE_BINARY_DIR}/python/sitenav.pyi COPYONLY)
install(FILES sitenav.pyi DESTINATION lib/python3/dist-packages)

# The pytest suite (tests/python) against this build's module and CLI.
if(SITENAV_BUILD_TESTS AND TARGET sitenav_cli)
  add_test(NAME PythonModule
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(PythonModule PROPERTIES LABELS "python" TIMEOUT 600 ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SITENAV_CLI=$<TARGET_FILE:sitenav_cli>;SITENAV_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()
