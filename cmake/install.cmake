# What `cmake --install` puts in place, and the Debian packages `cpack -G DEB` builds from it.
#
#   component runtime     -> package dedstream:     bin/dedstream, lib/dedstream/libdedstream_{vtk,mpi}.so (the
#                            plugins, loaded by dedstream on first use: src/dedstream/core/plugin.hpp; their install
#                            rules are in dedstream_plugin(), top CMakeLists.txt), share/man/man1/dedstream.1.gz
#                            (when the build found Sphinx: cmake/docs.cmake)
#   component development -> package dedstream-dev: lib/libdedstream.a, include/dedstream/**.hpp,
#                            lib/cmake/dedstream/ (find_package(dedstream) -> dedstream::dedstream)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# `cmake --install` and cpack build only what they install (scripts/check-deb.sh builds just the CLI and the
# library first), not every test and benchmark.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

install(TARGETS dedstream RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
# The manual page (target dedstream_man, part of the default build). OPTIONAL: a build of the CLI alone
# (scripts/build.sh dedstream) installs without it; scripts/check-deb.sh builds it and checks the package has it.
if(DEDSTREAM_MAN_PAGE)
  install(FILES ${DEDSTREAM_MAN_PAGE} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT runtime OPTIONAL)
endif()

install(TARGETS dedstream_lib EXPORT dedstreamTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/dedstream DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development
        FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/src/generated/dedstream/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/dedstream COMPONENT development)

set(DEDSTREAM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/dedstream)
install(EXPORT dedstreamTargets NAMESPACE dedstream:: DESTINATION ${DEDSTREAM_CMAKE_DIR} COMPONENT development)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/dedstreamConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/dedstreamConfig.cmake INSTALL_DESTINATION ${DEDSTREAM_CMAKE_DIR})
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/dedstreamConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/dedstreamConfig.cmake ${PROJECT_BINARY_DIR}/dedstreamConfigVersion.cmake
        DESTINATION ${DEDSTREAM_CMAKE_DIR} COMPONENT development)

# ---- Python module (pybind11) and the figure package: install rules go here, component `python`
# ---- (package python3-dedstream), owned by the Python module's work (issue 12, item 1).
# ---- Until then the installed dedstream's `reproduce` and `plot` find the figure package
# ---- only in the source tree they were built from (app/CMakeLists.txt, DEDSTREAM_PYTHON_DIR).

# ---- Debian packages: cpack -G DEB (scripts/check-deb.sh builds, installs and runs them).
set(CPACK_PACKAGE_NAME dedstream)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "dedstream")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "DEM simulation of the powder stream of a directed energy deposition nozzle")
set(CPACK_PACKAGE_DESCRIPTION
    "dedstream simulates, grain by grain with the Discrete Element Method, the powder stream that a discrete "
    "coaxial DED nozzle blows onto a part: contacts between grains, where they happen and how they turn the grains.")
set(CPACK_PACKAGE_CONTACT "dedstream maintainers <dedstream@localhost>")
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "dedstream maintainers <dedstream@localhost>")
set(CPACK_PACKAGING_INSTALL_PREFIX ${DEDSTREAM_PACKAGE_PREFIX})  # top CMakeLists.txt
set(CPACK_STRIP_FILES ON)  # as Debian ships binaries (a RelWithDebInfo dedstream is 50 MB with its symbols)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime development)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # dedstream_0.1.0_amd64.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME dedstream)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_NAME dedstream-dev)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION science)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_SECTION libdevel)
# The shared libraries of the binary (libz, libc; libstdc++ and libgomp are static) and of the plugins (VTK's,
# libopenmpi) from dpkg-shlibdeps; NLopt, which `dedstream calibrate` loads by its soname, named here (shlibdeps
# sees only what is linked).
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_DEPENDS "libnlopt0")
# Python 3 with numpy, scipy and matplotlib draw the figures of `reproduce` and `plot`; runs need none of it.
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SUGGESTS "python3-numpy, python3-scipy, python3-matplotlib")
# The static library's public dependencies are header libraries (fmt's and toml++'s declarations: their
# implementations are in the library), zlib and NLopt (config: find_dependency).
# (VTK is no dependency of the library: it loads the runtime package's VTK plugin when a program reads a VTK field.)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS
    "dedstream (= ${PROJECT_VERSION}), libfmt-dev, nlohmann-json3-dev, libtomlplusplus-dev, zlib1g-dev, libnlopt-dev")
set(CPACK_COMPONENT_RUNTIME_DESCRIPTION "the dedstream command line")
set(CPACK_COMPONENT_DEVELOPMENT_DESCRIPTION "the dedstream C++ library, its headers and CMake package")
include(CPack)
