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
option(DEDSTREAM_BUILD_FUZZERS "Build the libFuzzer harnesses under tests/fuzz/ (clang only)" OFF)
option(DEDSTREAM_WERROR "Treat compiler warnings as errors" OFF)
option(DEDSTREAM_PCH "Precompile the large third-party headers (toml++, JSON, CLI11, GoogleTest)" ON)
set(DEDSTREAM_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined,float-cast-overflow")
# Start-up (docs/performance.md, "Start-up and small runs"): loading and relocating libstdc++.so cost ~0.8 ms of every
# call of dedstream, libgomp.so ~0.25 ms; build/dedstream links both statically (GCC's libstdc++.a and libgomp.a,
# built position-independent). The unwinder stays shared (libgcc_s), as the plugins and the program share it.
option(DEDSTREAM_STATIC_RUNTIME "Link build/dedstream with libstdc++ and libgomp statically" ON)

# All dependencies are Debian packages (see scripts/install-deps.sh and README).
# toml++'s headers: the library compiles its implementation once (src/dedstream/io/toml_implementation.cpp) rather
# than linking Debian's libtomlplusplus.so, and fmt's (io/fmt_implementation.cpp) rather than libfmt.so: with libstdc++
# linked statically (DEDSTREAM_STATIC_RUNTIME), neither then loads libstdc++.so at start-up.
find_package(tomlplusplus REQUIRED)      # case files and --set values
find_package(CLI11 REQUIRED)             # command line
find_package(fmt REQUIRED)               # formatting of messages and numbers
find_package(nlohmann_json REQUIRED)     # JSON summaries
# MPI (Debian: libopenmpi-dev) only for the front end of `mpirun -n N dedstream sweep` (app/mpi_sweep.cpp);
# the library never sees it. Built when found, unless DEDSTREAM_MPI=OFF.
option(DEDSTREAM_MPI "Build the MPI front end of dedstream sweep when MPI is found" ON)
if(DEDSTREAM_MPI)
  enable_language(C)  # FindMPI's C component (the C API, also used from C++) needs the C compiler
  find_package(MPI COMPONENTS C)
endif()
set(DEDSTREAM_HAVE_MPI OFF)
if(DEDSTREAM_MPI AND MPI_C_FOUND)
  set(DEDSTREAM_HAVE_MPI ON)
endif()
find_package(ZLIB REQUIRED)              # gzip-compressed gas fields (gas.field_file)
# NLopt (Debian: libnlopt-dev) for `dedstream calibrate` (src/dedstream/calibrate): bounded derivative-free
# optimisers (BOBYQA, COBYLA, Sbplx) behind one small C API, packaged and maintained for years.
find_package(NLopt REQUIRED)
# VTK (Debian: libvtk9-dev) for gas fields from VTK files and OpenFOAM cases (src/dedstream/gas/vtk_field.cpp,
# the one translation unit that sees VTK's headers). AUTO: when found; ON: required; OFF: CSV fields only.
set(DEDSTREAM_WITH_VTK AUTO CACHE STRING "Gas fields from VTK files and OpenFOAM cases: AUTO, ON or OFF")
set_property(CACHE DEDSTREAM_WITH_VTK PROPERTY STRINGS AUTO ON OFF)
set(DEDSTREAM_VTK_COMPONENTS CommonCore CommonDataModel CommonExecutionModel FiltersCore IOLegacy IOXML IOGeometry)
set(DEDSTREAM_HAVE_VTK OFF)
if(DEDSTREAM_WITH_VTK STREQUAL "ON")
  find_package(VTK REQUIRED COMPONENTS ${DEDSTREAM_VTK_COMPONENTS})
  set(DEDSTREAM_HAVE_VTK ON)
elseif(DEDSTREAM_WITH_VTK STREQUAL "AUTO")
  find_package(VTK QUIET COMPONENTS ${DEDSTREAM_VTK_COMPONENTS})
  set(DEDSTREAM_HAVE_VTK ${VTK_FOUND})
elseif(NOT DEDSTREAM_WITH_VTK STREQUAL "OFF")
  message(FATAL_ERROR "DEDSTREAM_WITH_VTK = ${DEDSTREAM_WITH_VTK} (allowed: AUTO, ON, OFF)")
endif()
if(DEDSTREAM_HAVE_VTK)
  message(STATUS "dedstream: gas fields from CSV, VTK files and OpenFOAM cases (VTK ${VTK_VERSION})")
else()
  message(STATUS "dedstream: gas fields from CSV only (DEDSTREAM_WITH_VTK=${DEDSTREAM_WITH_VTK}; "
                 "-DDEDSTREAM_WITH_VTK=ON with libvtk9-dev adds VTK files and OpenFOAM cases)")
endif()

# OpenMP for the loops over grains after a run (src/dedstream/core/parallel.hpp: the observers' walks of
# the paths under gas drag); with GCC it is libgomp, part of the compiler; clang needs libomp-dev. Without it
# those loops run on one thread, with the same results.
option(DEDSTREAM_OPENMP "Run the per-grain loops on all cores with OpenMP when it is found" ON)
set(DEDSTREAM_HAVE_OPENMP OFF)
if(DEDSTREAM_OPENMP)
  find_package(OpenMP COMPONENTS CXX)
  set(DEDSTREAM_HAVE_OPENMP ${OpenMP_CXX_FOUND})
endif()
if(DEDSTREAM_HAVE_OPENMP)
  message(STATUS "dedstream: per-grain loops with OpenMP ${OpenMP_CXX_VERSION}")
else()
  message(STATUS "dedstream: per-grain loops on one thread (no OpenMP found, or DEDSTREAM_OPENMP=OFF)")
endif()

# Link-time optimisation lets the event loop inline the contact and geometry
# helpers that live in other files (measured in bench/engine_compare). Only
# the shipped binary is linked with it: the library is compiled to fat LTO
# objects (GCC), which the tests and benchmarks link as plain code, fast
# (with -fno-lto, which the library's interface adds: src/CMakeLists.txt).
include(CheckIPOSupported)
check_ipo_supported(RESULT DEDSTREAM_IPO_SUPPORTED OUTPUT DEDSTREAM_IPO_WHY)
set(DEDSTREAM_LTO_DEFAULT OFF)
if(DEDSTREAM_IPO_SUPPORTED AND CMAKE_BUILD_TYPE STREQUAL "Release" AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(DEDSTREAM_LTO_DEFAULT ON)
endif()
option(DEDSTREAM_LTO "Link-time optimisation of build/dedstream (GCC)" ${DEDSTREAM_LTO_DEFAULT})
option(DEDSTREAM_BENCH_LTO "Link the benchmarks with LTO too, as the README's timings were measured" OFF)
if(DEDSTREAM_LTO AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  message(WARNING "DEDSTREAM_LTO needs GCC's fat LTO objects; building without LTO")
  set(DEDSTREAM_LTO OFF)
endif()

# Warnings, -Werror and sanitizers per target (a dependency's headers or
# targets never get them).
function(dedstream_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${DEDSTREAM_WERROR}>:-Werror>)
  if(DEDSTREAM_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=${DEDSTREAM_SANITIZE} -fno-sanitize-recover=all
                                             -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=${DEDSTREAM_SANITIZE})
  endif()
endfunction()

# One source file of a target sees VTK's headers (as system headers: their warnings are not ours); the target
# links VTK's libraries, and no other file's compile line changes.
function(dedstream_sees_vtk target source)
  get_target_property(includes VTK::CommonCore INTERFACE_INCLUDE_DIRECTORIES)
  list(TRANSFORM includes PREPEND "-isystem;")
  set_source_files_properties(${source} TARGET_DIRECTORY ${target} PROPERTIES COMPILE_OPTIONS "${includes}"
                              SKIP_PRECOMPILE_HEADERS ON)
  foreach(component IN LISTS DEDSTREAM_VTK_COMPONENTS)
    target_link_libraries(${target} PRIVATE $<LINK_ONLY:VTK::${component}>)
  endforeach()
endfunction()

# Plugins (src/dedstream/core/plugin.hpp): the VTK field reader and the MPI transport are shared modules that
# dedstream loads with dlopen when it first needs them, so that neither dedstream nor the library links VTK or MPI
# (dedstream --version loaded 61 libraries with VTK, 17 without, Open MPI's among them). In the build tree they
# land in build/lib/dedstream (beside build/dedstream, as an installation's lib/dedstream is beside its bin/).
include(GNUInstallDirs)
set(DEDSTREAM_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/dedstream)
set(DEDSTREAM_PLUGIN_BUILD_DIR ${PROJECT_BINARY_DIR}/${DEDSTREAM_PLUGIN_INSTALL_DIR})
# The prefix of the Debian packages (cmake/install.cmake), whose plugins a program linked with their libdedstream.a
# finds there.
set(DEDSTREAM_PACKAGE_PREFIX /usr)
# A plugin: a MODULE library (add_library(NAME MODULE ...) first) exporting only its extern "C" entry points (the
# library's code it links stays its own copy: --exclude-libs), installed with the CLI (component runtime).
function(dedstream_plugin target)
  set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${DEDSTREAM_PLUGIN_BUILD_DIR}
                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_link_options(${target} PRIVATE -Wl,--exclude-libs,ALL -Wl,--as-needed)
  if(NOT DEDSTREAM_SANITIZE)
    target_link_options(${target} PRIVATE -Wl,--no-undefined)  # (a sanitizer's runtime comes from the program)
  endif()
  dedstream_defaults(${target})
  install(TARGETS ${target} LIBRARY DESTINATION ${DEDSTREAM_PLUGIN_INSTALL_DIR} COMPONENT runtime)
endfunction()

# An executable linked with LTO over the library's fat objects.
function(dedstream_link_time_optimised target)
  if(DEDSTREAM_LTO)
    set_property(TARGET ${target} PROPERTY INTERPROCEDURAL_OPTIMIZATION ON)
  endif()
endfunction()

add_subdirectory(src)
add_subdirectory(app)
include(cmake/docs.cmake)             # the manual page from docs/, when Sphinx is found

if(DEDSTREAM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DEDSTREAM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(DEDSTREAM_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
add_subdirectory(python)              # the Python module dedstream._core, when pybind11 is found

# cmake --install (binary, library, headers, CMake package, manual page) and cpack -G DEB.
include(cmake/install.cmake)
