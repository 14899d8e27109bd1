# The Python module dedstream._core (pybind11) and the package around it.
#
# Built when Debian's pybind11-dev and python3-dev are present (scripts/install-deps.sh
# installs them), for /usr/bin/python3. The build directory then holds
# build/python/dedstream: the pure-Python package (copied from python/dedstream on
# every build) with _core beside it, so that
#   PYTHONPATH=build/python /usr/bin/python3 -c "import dedstream"
# works from the checkout; `cmake --install` puts the package into Debian's
# dist-packages (DEDSTREAM_PYTHON_INSTALL_DIR).
set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for (Debian's)")
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "dedstream: no Python module (needs pybind11-dev and python3-dev: bash scripts/install-deps.sh)")
  set(DEDSTREAM_PYTHON_MODULE OFF PARENT_SCOPE)
  return()
endif()
set(DEDSTREAM_PYTHON_MODULE ON PARENT_SCOPE)

set(package_dir ${PROJECT_BINARY_DIR}/python/dedstream)
# pybind11 links a module with -flto unless told otherwise: over the library's fat LTO objects that is a second
# whole-library link-time optimisation beside build/dedstream's (~40 s of CPU in CI's release build). On by default
# with DEDSTREAM_LTO, as before; CI (.ci/run) turns it off: the module then links the library's plain code, as the
# tests and benchmarks do.
option(DEDSTREAM_PYTHON_LTO "Link the Python module with link-time optimisation (pybind11's default)" ${DEDSTREAM_LTO})
# Defined either way, so that pybind11_add_module sets the module's INTERPROCEDURAL_OPTIMIZATION from it rather
# than adding -flto itself: the library's -fno-lto for a target without it (src/CMakeLists.txt) then agrees.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ${DEDSTREAM_PYTHON_LTO})
pybind11_add_module(dedstream_core MODULE ${CMAKE_CURRENT_SOURCE_DIR}/core/module.cpp)
target_link_libraries(dedstream_core PRIVATE dedstream_lib)
dedstream_defaults(dedstream_core)
set_target_properties(dedstream_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${package_dir})

# The pure-Python package beside the module (a copy, refreshed on every build).
add_custom_target(dedstream_python_package ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${CMAKE_CURRENT_SOURCE_DIR}/dedstream ${package_dir}
  COMMENT "python/dedstream -> ${package_dir}")
add_dependencies(dedstream_core dedstream_python_package)

# Installed where Debian's /usr/bin/python3 looks: /usr/lib/python3/dist-packages for
# the prefix /usr (the .deb), <prefix>/lib/python3.X/dist-packages otherwise
# (/usr/local/lib/python3.11/dist-packages is on Debian's sys.path).
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(python_site lib/python3/dist-packages)
else()
  set(python_site lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(DEDSTREAM_PYTHON_INSTALL_DIR ${python_site} CACHE STRING
    "Where cmake --install puts the dedstream package, relative to the install prefix")
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/dedstream DESTINATION ${DEDSTREAM_PYTHON_INSTALL_DIR}
        COMPONENT python PATTERN __pycache__ EXCLUDE)
install(TARGETS dedstream_core LIBRARY DESTINATION ${DEDSTREAM_PYTHON_INSTALL_DIR}/dedstream COMPONENT python)

# Tests of the module (python/tests_core, pytest), with the build's package and CLI.
if(DEDSTREAM_BUILD_TESTS)
  add_test(NAME python_module
           COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests_core)
  set_tests_properties(python_module PROPERTIES ENVIRONMENT
    "MPLBACKEND=Agg;PYTHONPATH=${PROJECT_BINARY_DIR}/python;DEDSTREAM_CLI=$<TARGET_FILE:dedstream>"
    LABELS python COST 15)  # (the CTest labels: tests/CMakeLists.txt)
endif()
