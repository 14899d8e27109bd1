// toml++'s implementation, compiled once into the library: every other file sees its declarations only
// (TOML_HEADER_ONLY=0, src/CMakeLists.txt), and the program does not load Debian's libtomlplusplus.so, whose
// dependency on libstdc++.so would undo linking libstdc++ statically (DEDSTREAM_STATIC_RUNTIME).
#define TOML_IMPLEMENTATION
#include <toml++/toml.h>
