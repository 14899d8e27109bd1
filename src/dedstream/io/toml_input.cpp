#include "dedstream/io/toml_input.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "dedstream/io/case_error.hpp"

namespace dedstream::io {

namespace {

// Index just past the string that starts at text[i] (a quote), or text.size()
// if it never ends (the parser reports that).
std::size_t skip_string(std::string_view text, std::size_t i) {
    const char quote = text[i];
    const bool triple = text.substr(i, 3) == std::string(3, quote);
    const std::string_view end = triple ? text.substr(i, 3) : text.substr(i, 1);
    for (std::size_t k = i + end.size(); k < text.size(); ++k) {
        if (quote == '"' && text[k] == '\\') {
            ++k;  // an escaped character never ends the string
            continue;
        }
        if (!triple && text[k] == '\n') return k;  // unterminated: let the parser say so
        if (text.substr(k, end.size()) == end) return k + end.size();
    }
    return text.size();
}

// The scan behind toml_nesting_depth: tracks whether a key or a value is
// being read, and the levels opened by enclosing headers, keys and brackets.
class DepthScan {
public:
    std::size_t run(std::string_view text) {
        for (std::size_t i = 0; i < text.size(); ++i) {
            const char c = text[i];
            if (c == '"' || c == '\'') {
                i = skip_string(text, i) - 1;
            } else if (c == '#') {
                while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
            } else if (c == '\n') {
                if (frames_.empty()) start_key();  // a key/value pair ends with its line
            } else if (in_key_) {
                key_char(c);
            } else {
                value_char(c);
            }
        }
        return deepest_;
    }

private:
    void start_key() {
        in_key_ = true;
        key_dots_ = 0;
    }
    void note(std::size_t depth) { deepest_ = std::max(deepest_, depth); }
    std::size_t open_levels() const {
        std::size_t levels = header_levels_;
        for (std::size_t f : frames_) levels += f;
        return levels;
    }
    void key_char(char c) {
        if (c == '.') {
            ++key_dots_;
            note(open_levels() + key_dots_ + 1);
        } else if (c == '[' && frames_.empty()) {
            in_header_ = true;
            key_dots_ = 0;
        } else if (c == ']' && in_header_) {
            in_header_ = false;
            header_levels_ = key_dots_ + 1;
            key_dots_ = 0;
        } else if (c == '=' && !in_header_) {
            in_key_ = false;
            value_levels_ = key_dots_ + 1;  // the value sits below every part of its key
            note(open_levels() + value_levels_);
        }
    }
    void value_char(char c) {
        if (c == '[' || c == '{') {
            frames_.push_back(value_levels_);
            brackets_.push_back(c);
            value_levels_ = 1;
            note(open_levels() + 1);
            if (c == '{') start_key();
        } else if ((c == ']' || c == '}') && !frames_.empty()) {
            frames_.pop_back();
            brackets_.pop_back();
            value_levels_ = 1;
        } else if (c == ',' && !brackets_.empty() && brackets_.back() == '{') {
            start_key();
        }
    }

    bool in_key_ = true, in_header_ = false;
    std::size_t key_dots_ = 0, header_levels_ = 0, value_levels_ = 1, deepest_ = 0;
    std::vector<std::size_t> frames_;  // levels each open bracket's key added
    std::vector<char> brackets_;
};

}  // namespace

std::size_t toml_nesting_depth(std::string_view text) { return DepthScan{}.run(text); }

std::string clipped(std::string_view text, std::size_t limit) {
    // Control characters are shown escaped: a NUL would end the message where it stands.
    auto escaped = [](std::string_view t) {
        std::string out;
        for (const char c : t) {
            const auto u = static_cast<unsigned char>(c);
            if (u < 0x20 || u == 0x7f)
                out += fmt::format("\\x{:02x}", u);
            else
                out += c;
        }
        return out;
    };
    if (text.size() <= limit) return escaped(text);
    return fmt::format("{}... ({} characters)", escaped(text.substr(0, limit)), text.size());
}

toml::table parse_bounded_toml(std::string_view text, std::string_view source, std::string_view what) {
    if (text.size() > max_toml_bytes)
        throw CaseError(
            fmt::format("{}: the {} is {} bytes (allowed: at most {} bytes; dedstream's files are a few "
                        "hundred)",
                        source, what, text.size(), max_toml_bytes));
    if (const std::size_t depth = toml_nesting_depth(text); depth > max_toml_depth)
        throw CaseError(
            fmt::format("{}: the {} nests {} levels deep (allowed: at most {} levels of dotted keys, "
                        "tables and brackets)",
                        source, what, depth, max_toml_depth));
    try {
        return toml::parse(text, source);
    } catch (const toml::parse_error& e) {
        throw CaseError(fmt::format("{}:{}:{}: malformed {}: {}", source, e.source().begin.line,
                                    e.source().begin.column, what, e.description()));
    }
}

std::string read_input_file(const std::filesystem::path& path, std::string_view what) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    const std::string name = path.string();
    if (name.empty()) throw CaseError(fmt::format("cannot read {} \"\": no file named (allowed: a file's path)", what));
    if (ec || !std::filesystem::exists(status))
        throw CaseError(fmt::format("cannot read {} {}: no such file", what, name));
    if (std::filesystem::is_directory(status))
        throw CaseError(fmt::format("cannot read {} {}: it is a directory (allowed: a regular file)", what, name));
    if (!std::filesystem::is_regular_file(status))
        throw CaseError(
            fmt::format("cannot read {} {}: not a regular file (a FIFO, device or socket; allowed: a "
                        "regular file)",
                        what, name));
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec && size > max_toml_bytes)
        throw CaseError(fmt::format("cannot read {} {}: it is {} bytes (allowed: at most {} bytes)", what, name, size,
                                    max_toml_bytes));
    std::ifstream f(path, std::ios::binary);
    if (!f) throw CaseError(fmt::format("cannot read {} {}: {}", what, name, std::strerror(errno)));
    std::ostringstream text;
    text << f.rdbuf();
    if (f.bad()) throw CaseError(fmt::format("cannot read {} {}: {}", what, name, std::strerror(errno)));
    return text.str();
}

}  // namespace dedstream::io
