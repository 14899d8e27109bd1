#pragma once
// Plugins: the parts of dedstream that need a large library of their own (VTK's
// readers for gas fields, an MPI implementation for `mpirun -n N dedstream
// sweep`) are shared modules loaded with dlopen on first use, so that a run
// that needs neither (and `dedstream --version`) loads only libc, libm, libgcc_s
// and libz (libstdc++ and libgomp are linked statically: DEDSTREAM_STATIC_RUNTIME;
// NLopt is loaded by `dedstream calibrate`: calibrate/nlopt_library.hpp). A plugin is libdedstream_<name>.so;
// its entry points are extern "C" functions found by name (dlsym). It is built
// from the same sources as the program that loads it: `dedstream_plugin_abi()`
// must return plugin_abi(), else it is refused (a plugin of another version).
//
// Where plugins are looked for, in order (the first directory holding the file wins):
//   1. $DEDSTREAM_PLUGIN_DIR, when set (then only there);
//   2. beside the program or shared object this library is linked into, at the
//      build's relative paths: ../lib/dedstream (an installation's bin/; the
//      build tree's tests/ and bench/), lib/dedstream (the build tree's top,
//      where build/dedstream is), ../../lib/dedstream (the build tree's Python module);
//   3. the installation's plugin directories: <install prefix>/lib/dedstream and
//      the Debian packages' /usr/lib/dedstream (a program linked with the
//      installed libdedstream.a).
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dedstream::plugins {

// What a plugin and its loader must agree on: the version and the compiler
// (C++ objects such as a gas flow cross the boundary).
const char* plugin_abi();

// The directories searched, in order (see above).
std::vector<std::filesystem::path> search_dirs();
// "a, b, c": the directories searched, for messages.
std::string search_dirs_text();

// The file name of plugin `name`: libdedstream_<name>.so.
std::string file_name(std::string_view name);

// Where plugin `name` is (the first search directory holding it), without
// loading it; nullopt when none holds it.
std::optional<std::filesystem::path> find(std::string_view name);

// The address of `symbol` in plugin `name`, loaded on the first call (and never
// unloaded); nullptr when the plugin is not found, cannot be loaded, is of
// another build or lacks the symbol, with why in `error` ("libdedstream_vtk.so
// not found in a, b", dlerror's text, ...). `global`: its symbols are made
// available to the libraries it loads itself (an MPI library's components may need it).
void* symbol(std::string_view name, const char* symbol, std::string& error, bool global = false);

}  // namespace dedstream::plugins
