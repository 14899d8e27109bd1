cmake_minimum_required(VERSION 3.25)
project(dedstream VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(DEDSTREAM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DEDSTREAM_BUILD_BENCH "Build the benchmark programs under bench/" ON)

# All dependencies are Debian packages (see scripts/install-deps.sh and README).
find_package(tomlplusplus REQUIRED)      # case files and --set values
find_package(CLI11 REQUIRED)             # command line
find_package(fmt REQUIRED)               # formatting of messages and numbers
find_package(nlohmann_json REQUIRED)     # JSON summaries

add_compile_options(-Wall -Wextra -Wpedantic)

# Link-time optimisation lets the event loop inline the contact and geometry
# helpers that live in other files (measured in bench/engine_compare).
include(CheckIPOSupported)
check_ipo_supported(RESULT DEDSTREAM_IPO OUTPUT DEDSTREAM_IPO_WHY)
if(DEDSTREAM_IPO AND CMAKE_BUILD_TYPE STREQUAL "Release")
  set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
endif()

add_subdirectory(src)
add_subdirectory(app)

if(DEDSTREAM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DEDSTREAM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
