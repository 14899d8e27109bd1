# CTest labels: every test has one tier, which presets and CI select by (ctest -L / -LE, a preset's
# filter.include/exclude.label; CMakePresets.json, .ci/run):
#   unit         the GoogleTest suite's tests of one piece each (physics against closed forms, YADE and scipy
#                references, file formats, inputs), seconds in all per file: every build runs them
#   stream       the GoogleTest tests that run streams through both engines or check against brute force
#                (fast-vs-reference comparisons, determinism repeats, the reference engine's stream statistics),
#                the long ones: the release suite runs them, the sanitizer build does not
#   cli          the command line as a user meets it (tests/app/cli_test.sh)
#   python       the Python package (python/tests) and module (python/tests_core)
#   distributed  sweeps across processes: --shard and mpirun (tests/app/distributed_test.sh)
#   install      cmake --install and a project built against it (tests/install)
#   docs         the documentation: the key reference is current, the site and manual page build
#   validation   a second label on the stream tier's long validations (tests/stream_tests.cmake): the release
#                preset (the README's test command, CI) leaves them out; `ctest --preset validation` runs them
# The stream tier is a list of exact test names (tests/stream_tests.cmake): GoogleTest's tests are known only when
# the executable is built, so the suite is discovered twice, each time with a filter, each with its label and
# COST (ctest starts the costly first: a clean build has no timings of its own); a name on the list that the
# suite does not have stops ctest with a message (tests/check_stream_tests.cmake), so a renamed test cannot drop
# out of its tier unnoticed.
include(${CMAKE_CURRENT_SOURCE_DIR}/stream_tests.cmake)  # DEDSTREAM_STREAM_TESTS

# One test file per library file, in the same layer folder.
file(GLOB_RECURSE DEDSTREAM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# gas/vtk_field_test.cpp writes its datasets with VTK's own writers: the only test file that sees VTK's headers,
# in its own executable (dedstream_vtk_tests, in a build with VTK), so that the suite's ~450 processes do not load
# VTK's 61 libraries each. Without VTK, gas/flows_test.cpp checks the error a VTK path gives.
list(FILTER DEDSTREAM_TEST_SOURCES EXCLUDE REGEX "/gas/vtk_field_test\\.cpp$")
function(dedstream_test_executable target)
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE dedstream_lib GTest::gtest_main)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  dedstream_defaults(${target})
  # The suite's own code (checks, references, brute force) at -O1 in a release build, the library it tests at -O3
  # as users get it: the test files compile in 28 % less time (most of CI's test stage is this build), and their
  # results are the same (IEEE arithmetic on SSE2, no FMA contraction at the default -march, at any -O).
  # GCC 12 at -O1 reports std::string's inlined copies as out of bounds (-Warray-bounds, -Wstringop-overflow;
  # its PR 105651: false positives in operator+ of string temporaries, not seen at -O3); the sanitizer build,
  # which runs the suite under ASan, is the check of real ones.
  target_compile_options(
      ${target} PRIVATE $<$<CONFIG:Release>:-O1>
                        $<$<AND:$<CONFIG:Release>,$<CXX_COMPILER_ID:GNU>>:-Wno-array-bounds -Wno-stringop-overflow>)
  if(DEDSTREAM_PCH)
    target_precompile_headers(${target} PRIVATE <gtest/gtest.h> <nlohmann/json.hpp>
                              ${PROJECT_SOURCE_DIR}/src/dedstream/io/toml.hpp <fmt/format.h> <vector> <string>
                              <filesystem>)
  endif()
  # Golden outputs recorded before a refactor (tests/golden/golden_output_test.cpp); the source tree's data.
  target_compile_definitions(${target} PRIVATE
      DEDSTREAM_GOLDEN_FILE="${CMAKE_CURRENT_SOURCE_DIR}/golden/golden_outputs.txt"
      DEDSTREAM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endfunction()
dedstream_test_executable(dedstream_tests ${DEDSTREAM_TEST_SOURCES})
if(DEDSTREAM_HAVE_VTK)
  dedstream_test_executable(dedstream_vtk_tests ${CMAKE_CURRENT_SOURCE_DIR}/gas/vtk_field_test.cpp)
  dedstream_sees_vtk(dedstream_vtk_tests ${CMAKE_CURRENT_SOURCE_DIR}/gas/vtk_field_test.cpp)
  add_dependencies(dedstream_vtk_tests dedstream_vtk)  # which gas::read_vtk_field loads (build/lib/dedstream)
endif()
include(GoogleTest)
list(JOIN DEDSTREAM_STREAM_TESTS ":" dedstream_stream_filter)
gtest_discover_tests(dedstream_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${dedstream_stream_filter}"
                     TEST_LIST dedstream_unit_tests PROPERTIES LABELS unit)
gtest_discover_tests(dedstream_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${dedstream_stream_filter}"
                     TEST_LIST dedstream_stream_tests PROPERTIES LABELS stream COST 60)
if(DEDSTREAM_HAVE_VTK)
  gtest_discover_tests(dedstream_vtk_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endif()
# After the discovered tests are defined (TEST_INCLUDE_FILES in order): the stream list against them.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/check_stream_tests.cmake)

# The command line, as a user meets it: exit codes and messages.
add_test(NAME cli_interface
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/cli_test.sh $<TARGET_FILE:dedstream>)
set_tests_properties(cli_interface PROPERTIES LABELS cli COST 90)

# The Python package python/dedstream: figures, report, KDE, readers (Debian's python3
# with numpy, scipy, matplotlib and pytest).
add_test(NAME python_figures
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests)
set_tests_properties(python_figures PROPERTIES ENVIRONMENT "MPLBACKEND=Agg;PYTHONPATH=${PROJECT_SOURCE_DIR}/python"
                                                LABELS python COST 180)

# Sweeps beyond one process (tests/app/distributed_test.sh): --shard K/N tasks at once, and an MPI job
# when MPI was found; each against the threaded sweep's results.csv, and resumed after a kill.
add_test(NAME sweep_shards COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/distributed_test.sh $<TARGET_FILE:dedstream> shards)
set_tests_properties(sweep_shards PROPERTIES LABELS distributed COST 40)
if(DEDSTREAM_HAVE_MPI)
  add_test(NAME sweep_mpi COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/app/distributed_test.sh $<TARGET_FILE:dedstream> mpi
                                  ${MPIEXEC_EXECUTABLE})
  # (COST: first, while both processors are free; it waits for two, and came last)
  set_tests_properties(sweep_mpi PROPERTIES PROCESSORS 2 LABELS distributed COST 200)
endif()
# cmake --install, then a project outside dedstream built against find_package(dedstream).
add_test(NAME install_consumer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/consumer_test.sh ${PROJECT_BINARY_DIR}
                                       ${PROJECT_VERSION})
set_tests_properties(install_consumer PROPERTIES LABELS install COST 40)

# The documentation (label docs): the key reference docs/reference/keys.md is what `dedstream keys` gives
# (scripts/update-key-reference.sh regenerates it), and the site and the manual page build with warnings as
# errors (when Sphinx is found; ~10 s).
add_test(NAME docs_key_reference_current
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/update-key-reference.sh --check $<TARGET_FILE_DIR:dedstream>)
set_tests_properties(docs_key_reference_current PROPERTIES LABELS docs)
if(DEDSTREAM_SPHINX_BUILD)
  add_test(NAME docs_build COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/build-docs.sh --out ${CMAKE_CURRENT_BINARY_DIR}/docs)
  set_tests_properties(docs_build PROPERTIES LABELS docs)
endif()
