# CMake generated Testfile for 
# Source directory: /work/main/tests
# Build directory: /work/main/build/tests
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
include("/work/main/build/tests/dedstream_tests[1]_include.cmake")
add_test([=[cli_interface]=] "bash" "/work/main/tests/app/cli_test.sh" "/work/main/build/dedstream")
set_tests_properties([=[cli_interface]=] PROPERTIES  _BACKTRACE_TRIPLES "/work/main/tests/CMakeLists.txt;10;add_test;/work/main/tests/CMakeLists.txt;0;")
