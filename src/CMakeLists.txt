# The dedstream library: everything that knows physics lives here.
include(GNUInstallDirs)
file(GLOB_RECURSE DEDSTREAM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dedstream/*.cpp)
# With VTK, vtk_field.cpp (the one file that sees VTK's headers) is not in the library but in the VTK plugin
# (libdedstream_vtk.so, below), which the library's vtk_field_plugin.cpp loads when a VTK field is read; without
# VTK, no_vtk_field.cpp refuses such fields. (Top CMakeLists.txt: DEDSTREAM_WITH_VTK, dedstream_plugin.)
list(FILTER DEDSTREAM_SOURCES EXCLUDE REGEX "/gas/(vtk_field|no_vtk_field|vtk_field_plugin|vtk_plugin_entry)\\.cpp$")
if(DEDSTREAM_HAVE_VTK)
  list(APPEND DEDSTREAM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/dedstream/gas/vtk_field_plugin.cpp)
else()
  list(APPEND DEDSTREAM_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/dedstream/gas/no_vtk_field.cpp)
endif()
add_library(dedstream_lib STATIC ${DEDSTREAM_SOURCES})
target_link_libraries(dedstream_lib PRIVATE ${CMAKE_DL_LIBS})  # dlopen (core/plugin.cpp)
# Where core/plugin.cpp looks for plugins (core/plugin.hpp): relative to the program (or _core.so) it is in, from an
# installation's bin/ and from the build tree's top, its subdirectories and its Python module; then the
# installation's and the Debian packages' plugin directories.
file(RELATIVE_PATH dedstream_bin_to_plugins /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${DEDSTREAM_PLUGIN_INSTALL_DIR})
set(dedstream_plugin_relative_dirs ${dedstream_bin_to_plugins} ${DEDSTREAM_PLUGIN_INSTALL_DIR}
                                   ../${DEDSTREAM_PLUGIN_INSTALL_DIR} ../../${DEDSTREAM_PLUGIN_INSTALL_DIR})
list(REMOVE_DUPLICATES dedstream_plugin_relative_dirs)
list(JOIN dedstream_plugin_relative_dirs ":" dedstream_plugin_relative_dirs)
set(dedstream_plugin_install_dirs ${CMAKE_INSTALL_PREFIX}/${DEDSTREAM_PLUGIN_INSTALL_DIR}
                                  ${DEDSTREAM_PACKAGE_PREFIX}/${DEDSTREAM_PLUGIN_INSTALL_DIR})
list(REMOVE_DUPLICATES dedstream_plugin_install_dirs)
list(JOIN dedstream_plugin_install_dirs ":" dedstream_plugin_install_dirs)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dedstream/core/plugin.cpp PROPERTIES COMPILE_DEFINITIONS
  "DEDSTREAM_PLUGIN_RELATIVE_DIRS=\"${dedstream_plugin_relative_dirs}\";DEDSTREAM_PLUGIN_INSTALL_DIRS=\"${dedstream_plugin_install_dirs}\"")
if(DEDSTREAM_HAVE_VTK)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dedstream/gas/vtk_field_plugin.cpp PROPERTIES
                              COMPILE_DEFINITIONS "DEDSTREAM_VTK_VERSION=\"${VTK_VERSION}\"")
endif()
# The version comes from project() in the top CMakeLists.txt, nowhere else.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/dedstream/version.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/generated/dedstream/version.hpp @ONLY)
target_include_directories(dedstream_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                 $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(dedstream_lib PUBLIC nlohmann_json::nlohmann_json ZLIB::ZLIB)
# fmt without libfmt.so either (top CMakeLists.txt): its headers, its implementation compiled once in
# io/fmt_implementation.cpp (header-only fmt compiled the implementation into every file: +40 % build time).
get_target_property(dedstream_fmt_includes fmt::fmt-header-only INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(dedstream_lib SYSTEM PUBLIC $<BUILD_INTERFACE:${dedstream_fmt_includes}>)
# toml++ without libtomlplusplus.so (top CMakeLists.txt): its headers, its implementation compiled in
# io/toml_implementation.cpp (which must not take the precompiled toml++ header, compiled without it).
get_target_property(dedstream_toml_includes tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(dedstream_lib SYSTEM PUBLIC $<BUILD_INTERFACE:${dedstream_toml_includes}>)
target_compile_definitions(dedstream_lib PUBLIC TOML_HEADER_ONLY=0)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dedstream/io/toml_implementation.cpp
                            ${CMAKE_CURRENT_SOURCE_DIR}/dedstream/io/fmt_implementation.cpp PROPERTIES
                            SKIP_PRECOMPILE_HEADERS ON)
# The calibration's optimiser, NLopt: its header, and the shared library loaded on first use by its soname
# (calibrate/nlopt_library.cpp), so that no call but `dedstream calibrate` loads it.
get_target_property(dedstream_nlopt_includes NLopt::nlopt INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(dedstream_lib SYSTEM PRIVATE ${dedstream_nlopt_includes})
get_target_property(dedstream_nlopt_configs NLopt::nlopt IMPORTED_CONFIGURATIONS)
foreach(config IN LISTS dedstream_nlopt_configs)
  get_target_property(dedstream_nlopt_soname NLopt::nlopt IMPORTED_SONAME_${config})
  if(dedstream_nlopt_soname)
    break()
  endif()
endforeach()
if(NOT dedstream_nlopt_soname)
  message(FATAL_ERROR "dedstream: NLopt's shared library has no soname in its CMake package")
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dedstream/calibrate/nlopt_library.cpp PROPERTIES
                            COMPILE_DEFINITIONS "DEDSTREAM_NLOPT_SONAME=\"${dedstream_nlopt_soname}\"")
if(DEDSTREAM_HAVE_OPENMP)
  target_link_libraries(dedstream_lib PRIVATE OpenMP::OpenMP_CXX)  # core/parallel.hpp
endif()
# Installed and exported as dedstream::dedstream (cmake/install.cmake).
set_target_properties(dedstream_lib PROPERTIES OUTPUT_NAME dedstream EXPORT_NAME dedstream POSITION_INDEPENDENT_CODE ON)
add_library(dedstream::dedstream ALIAS dedstream_lib)
dedstream_defaults(dedstream_lib)
if(DEDSTREAM_LTO)
  # Both the IR (for build/dedstream's link-time optimisation) and plain code (for everything else).
  target_compile_options(dedstream_lib PRIVATE -flto=auto -ffat-lto-objects)
  # ... which a program links as plain code only when told: GCC's linker plugin otherwise finds the IR and
  # optimises the whole library again at every link, serially (14 s for a benchmark, 20 s for the test suite
  # or the Python module, 0.3 s with -fno-lto). So every program or module without INTERPROCEDURAL_OPTIMIZATION
  # (the tests, the benchmarks, the plugins, a consumer of the installed package) links with -fno-lto.
  target_link_options(dedstream_lib INTERFACE
                      $<$<NOT:$<BOOL:$<TARGET_PROPERTY:INTERPROCEDURAL_OPTIMIZATION>>>:-fno-lto>)
endif()
if(DEDSTREAM_BUILD_FUZZERS)
  target_compile_options(dedstream_lib PRIVATE -fsanitize=fuzzer-no-link)  # coverage for libFuzzer
endif()
if(DEDSTREAM_PCH)
  # toml++ through io/toml.hpp, as every file includes it (its fix of toml++'s character classes).
  target_precompile_headers(dedstream_lib PRIVATE ${PROJECT_SOURCE_DIR}/src/dedstream/io/toml.hpp <nlohmann/json.hpp>
                            <fmt/format.h> <string> <vector> <filesystem>)
endif()

# The VTK plugin: the VTK reader and its C entry points, with the library's code it calls (the grid flow, the
# transform keys) linked in, and VTK's libraries.
if(DEDSTREAM_HAVE_VTK)
  add_library(dedstream_vtk MODULE ${CMAKE_CURRENT_SOURCE_DIR}/dedstream/gas/vtk_field.cpp
                                   ${CMAKE_CURRENT_SOURCE_DIR}/dedstream/gas/vtk_plugin_entry.cpp)
  target_link_libraries(dedstream_vtk PRIVATE dedstream_lib)
  dedstream_sees_vtk(dedstream_vtk ${CMAKE_CURRENT_SOURCE_DIR}/dedstream/gas/vtk_field.cpp)
  dedstream_plugin(dedstream_vtk)
endif()
