// toml++'s implementation, compiled once into the library: every other file sees its declarations only
// (TOML_HEADER_ONLY=0, src/CMakeLists.txt), and the program does not load Debian's libtomlplusplus.so, whose
// dependency on libstdc++.so would undo linking libstdc++ statically (DEDSTREAM_STATIC_RUNTIME).
//
// Its internal checks are off in every build: a malformed case file (e.g. a NUL byte in a table header, found by
// fuzz_case_file) trips an assertion before the parser reports the error it then does report. With NDEBUG the
// same checks would become compiler assumptions (TOML_ASSERT_ASSUME), false on such input; with NDEBUG undefined
// and TOML_ASSERT empty, they are neither.
#undef NDEBUG
#define TOML_ASSERT(expr) static_cast<void>(0)
#define TOML_IMPLEMENTATION
#include "dedstream/io/toml.hpp"
