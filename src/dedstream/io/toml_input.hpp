#pragma once
// TOML text as it may reach the parser: bounded in size and nesting.
//
// Debian's toml++ 3.3 recurses once per level of a dotted key or table header
// and has no limit of its own for them: `a.a.a...a = 1` 50 000 deep overflows
// the stack. dedstream's files are a few hundred bytes, two or three levels
// deep, so generous bounds cost nothing and turn a crash into a message.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "dedstream/io/toml.hpp"

namespace dedstream::io {

inline constexpr std::size_t max_toml_bytes = std::size_t{1} << 20;  // 1 MiB
inline constexpr std::size_t max_toml_depth = 32;                    // keys and brackets nested

// An upper bound of how deep TOML text nests: the keys and brackets on the
// path to its deepest value (`a = 1` is 1 deep, `a.b = [1]` 3). Dots inside
// quoted keys, strings and comments open no level.
std::size_t toml_nesting_depth(std::string_view text);

// Parses TOML text after checking its size and nesting; errors (CaseError)
// name `source` and, for malformed text, the line and column. `what` says
// what the text is ("case file", "sweep file", "--set value").
toml::table parse_bounded_toml(std::string_view text, std::string_view source, std::string_view what);

// The whole of a regular file of at most max_toml_bytes. Errors name the path
// and why: no such file, a directory, not a regular file (a FIFO or device
// would block or read nothing), permission, size.
std::string read_input_file(const std::filesystem::path& path, std::string_view what);

// At most `limit` characters of `text` for a message, with how long it was.
std::string clipped(std::string_view text, std::size_t limit = 60);

}  // namespace dedstream::io
