#include "dedstream/gas/field_limits.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "dedstream/core/input_error.hpp"
#include "dedstream/engines/cost_estimate.hpp"
#include "dedstream/io/toml_input.hpp"

namespace dedstream::gas {

namespace {

// A whole number as a header writes a count or an extent: an optional sign and
// digits, nothing else ("1e11" and "8.5" are no counts).
std::optional<std::int64_t> whole_number(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    if (s.empty() || s.size() > 20) return std::nullopt;
    const std::string text(s);
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(text.c_str(), &end, 10);
    if (errno != 0 || end != text.c_str() + text.size() || !(std::isdigit(static_cast<unsigned char>(text.back()))))
        return std::nullopt;
    return static_cast<std::int64_t>(v);
}

// What VTK's XML readers keep for one value of each DataArray type.
std::optional<double> numeric_type_bytes(const std::string& type) {
    static const std::array<std::pair<const char*, double>, 10> types{{{"Int8", 1},
                                                                       {"UInt8", 1},
                                                                       {"Int16", 2},
                                                                       {"UInt16", 2},
                                                                       {"Int32", 4},
                                                                       {"UInt32", 4},
                                                                       {"Int64", 8},
                                                                       {"UInt64", 8},
                                                                       {"Float32", 4},
                                                                       {"Float64", 8}}};
    for (const auto& [name, bytes] : types)
        if (type == name) return bytes;
    return std::nullopt;
}

// One XML element's start (or end) tag: its name and attributes.
struct Tag {
    std::string name;
    bool closing = false, empty = false;  // </Name>, <Name ... />
    std::vector<std::pair<std::string, std::string>> attributes;
    const std::string* get(const std::string& key) const {
        for (const auto& [k, v] : attributes)
            if (k == key) return &v;
        return nullptr;
    }
};

// The markup of an XML file, tag by tag, skipping text, comments and
// declarations; it ends at <AppendedData> (raw bytes follow), or at the end.
class XmlTags {
public:
    explicit XmlTags(const std::string& path) : in_(path, std::ios::binary), path_(path) {}
    bool opened() const { return static_cast<bool>(in_); }

    std::optional<Tag> next() {
        for (;;) {
            int c;
            while ((c = get()) != EOF && c != '<') {}
            if (c == EOF) return std::nullopt;
            std::string text;
            char quote = 0;
            while ((c = get()) != EOF) {
                if (quote) {
                    if (c == quote) quote = 0;
                } else if (c == '"' || c == '\'') {
                    quote = static_cast<char>(c);
                } else if (c == '>') {
                    break;
                }
                text += static_cast<char>(c);
                if (text.size() > max_tag_chars)
                    throw InputError(fmt::format(
                        "gas.field_file = \"{}\": an XML tag longer than {} characters (allowed: a VTK XML file)",
                        shown(path_), max_tag_chars));
                if (text == "!--") {  // a comment: up to -->
                    skip_comment();
                    break;
                }
            }
            if (c == EOF) return std::nullopt;
            if (text.empty() || text[0] == '?' || text[0] == '!') continue;
            Tag t = parse(text);
            if (t.name == "AppendedData") return std::nullopt;
            return t;
        }
    }

private:
    static constexpr std::size_t max_tag_chars = 1 << 20;

    int get() {
        if (pos_ == len_) {
            in_.read(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
            len_ = static_cast<std::size_t>(in_.gcount());
            pos_ = 0;
            if (len_ == 0) return EOF;
        }
        return static_cast<unsigned char>(buffer_[pos_++]);
    }
    void skip_comment() {
        int a = 0, b = 0, c;
        while ((c = get()) != EOF) {
            if (a == '-' && b == '-' && c == '>') return;
            a = b;
            b = c;
        }
    }
    static Tag parse(const std::string& text) {
        Tag t;
        std::size_t i = 0;
        if (text[0] == '/') {
            t.closing = true;
            i = 1;
        }
        if (!text.empty() && text.back() == '/') t.empty = true;
        const auto space = [&](std::size_t k) { return std::isspace(static_cast<unsigned char>(text[k])) != 0; };
        while (i < text.size() && !space(i) && text[i] != '/') t.name += text[i++];
        for (;;) {
            while (i < text.size() && (space(i) || text[i] == '/')) ++i;
            if (i >= text.size()) break;
            std::string key;
            while (i < text.size() && text[i] != '=' && !space(i)) key += text[i++];
            while (i < text.size() && space(i)) ++i;
            if (i >= text.size() || text[i] != '=') continue;
            ++i;
            while (i < text.size() && space(i)) ++i;
            if (i >= text.size() || (text[i] != '"' && text[i] != '\'')) continue;
            const char quote = text[i++];
            std::string value;
            while (i < text.size() && text[i] != quote) value += text[i++];
            ++i;
            t.attributes.emplace_back(std::move(key), std::move(value));
        }
        return t;
    }

    std::ifstream in_;
    std::string path_;
    std::vector<char> buffer_ = std::vector<char>(std::size_t{1} << 20);
    std::size_t pos_ = 0, len_ = 0;
};

[[noreturn]] void bad_header(const std::string& path, const std::string& what, const std::string& allowed) {
    throw InputError(fmt::format("gas.field_file = \"{}\": {} (allowed: {})", shown(path), what, allowed));
}

// Six whole numbers i0 i1 j0 j1 k0 k1 (VTK keeps them as int), each upper one at least its lower one - 1
// (an empty piece); the nodes they span.
double extent_nodes(const std::string& path, const std::string& where, const std::string& value,
                    std::array<double, 3>* per_axis = nullptr) {
    std::vector<std::int64_t> v;
    std::size_t i = 0;
    while (i < value.size()) {
        while (i < value.size() && std::isspace(static_cast<unsigned char>(value[i]))) ++i;
        std::size_t j = i;
        while (j < value.size() && !std::isspace(static_cast<unsigned char>(value[j]))) ++j;
        if (j == i) break;
        const auto n = whole_number(std::string_view(value).substr(i, j - i));
        if (!n || *n < INT32_MIN || *n > INT32_MAX)
            v.push_back(INT64_MIN);
        else
            v.push_back(*n);
        i = j;
    }
    const std::string allowed =
        "six whole numbers i0 i1 j0 j1 k0 k1 within VTK's int range, each upper one at least the lower one - 1";
    if (v.size() != 6 || std::count(v.begin(), v.end(), INT64_MIN) > 0)
        bad_header(path, fmt::format("{} \"{}\"", where, io::clipped(value, 200)), allowed);
    double nodes = 1.0;
    for (int k = 0; k < 3; ++k) {
        const std::int64_t n = v[static_cast<std::size_t>(2 * k + 1)] - v[static_cast<std::size_t>(2 * k)] + 1;
        if (n < 0) bad_header(path, fmt::format("{} \"{}\"", where, io::clipped(value, 200)), allowed);
        if (per_axis) (*per_axis)[static_cast<std::size_t>(k)] = static_cast<double>(n);
        nodes *= static_cast<double>(n);
    }
    return nodes;
}

// A count attribute (NumberOfPoints = "8"): a whole number from 0 to 2^62.
double count_of(const std::string& path, const Tag& t, const char* key) {
    const std::string* v = t.get(key);
    if (!v) return 0.0;
    const auto n = whole_number(*v);
    if (!n || *n < 0 || *n > (std::int64_t{1} << 62))
        bad_header(path, fmt::format("{} {} = \"{}\"", t.name, key, io::clipped(*v, 200)),
                   "a whole number of items, 0 or more");
    return static_cast<double>(*n);
}

}  // namespace

std::string shown(const std::string& text, std::size_t limit) { return io::clipped(text, limit); }

double field_memory_limit_bytes() { return engines::this_machine().memory_bytes; }

std::string bytes_text(double b) {
    if (b >= 1e9) return fmt::format("{:.3g} GB", b / 1e9);
    if (b >= 1e6) return fmt::format("{:.3g} MB", b / 1e6);
    if (b >= 1e3) return fmt::format("{:.3g} kB", b / 1e3);
    return fmt::format("{:.0f} bytes", b);
}

void require_field_fits(const std::string& path, const std::string& what, double estimate_bytes, double limit_bytes) {
    if (estimate_bytes <= limit_bytes) return;
    throw InputError(fmt::format(
        "gas.field_file = \"{}\": {}, an estimated {} to read (allowed: at most {}, what a run may use of this "
        "machine's memory)",
        shown(path), what, bytes_text(estimate_bytes), bytes_text(limit_bytes)));
}

void check_vtk_xml_header(const std::string& path, double limit_bytes) {
    XmlTags tags(path);
    if (!tags.opened()) return;  // the reader says why
    enum class Section { none, point_data, cell_data, points, cells, coordinates, field_data };
    Section section = Section::none;
    double points = 0.0, cells = 0.0, whole_points = 0.0, whole_cells = 0.0, arrays = 0.0;
    double piece_points = 0.0, piece_cells = 0.0;
    std::array<double, 3> axis{};
    while (const std::optional<Tag> t = tags.next()) {
        const std::string& n = t->name;
        if (t->closing) {
            if (n == "PointData" || n == "CellData" || n == "Points" || n == "Cells" || n == "Coordinates" ||
                n == "FieldData" || n == "Verts" || n == "Lines" || n == "Strips" || n == "Polys")
                section = Section::none;
            continue;
        }
        if (const std::string* whole = t->get("WholeExtent")) {
            std::array<double, 3> a{};
            whole_points = extent_nodes(path, n + " WholeExtent", *whole, &a);
            whole_cells = std::max(a[0] - 1, 0.0) * std::max(a[1] - 1, 0.0) * std::max(a[2] - 1, 0.0);
        }
        if (n == "Piece") {
            if (const std::string* e = t->get("Extent")) {
                piece_points = extent_nodes(path, "Piece Extent", *e, &axis);
                piece_cells = std::max(axis[0] - 1, 0.0) * std::max(axis[1] - 1, 0.0) * std::max(axis[2] - 1, 0.0);
            } else {
                piece_points = count_of(path, *t, "NumberOfPoints");
                piece_cells = count_of(path, *t, "NumberOfCells");
                for (const char* k : {"NumberOfVerts", "NumberOfLines", "NumberOfStrips", "NumberOfPolys"})
                    piece_cells += count_of(path, *t, k);
            }
            points += piece_points;
            cells += piece_cells;
        }
        Section opened = Section::none;
        if (n == "PointData") opened = Section::point_data;
        if (n == "CellData") opened = Section::cell_data;
        if (n == "Points") opened = Section::points;
        if (n == "Cells" || n == "Verts" || n == "Lines" || n == "Strips" || n == "Polys") opened = Section::cells;
        if (n == "Coordinates") opened = Section::coordinates;
        if (n == "FieldData") opened = Section::field_data;
        if (opened != Section::none && !t->empty) section = opened;
        if (n != "DataArray" && n != "Array") continue;
        const std::string* name = t->get("Name");
        const std::string array = name ? fmt::format("the array \"{}\"", io::clipped(*name, 100)) : "an array";
        const std::string* type = t->get("type");
        if (!type) continue;  // the reader says so
        const std::optional<double> value_bytes = numeric_type_bytes(*type);
        if (!value_bytes)
            bad_header(path, fmt::format("{} has type \"{}\"", array, io::clipped(*type, 100)),
                       "numeric arrays: Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, "
                       "Float64; VTK's reader fails on others");
        double components = 1.0;
        if (const std::string* c = t->get("NumberOfComponents")) {
            const auto k = whole_number(*c);
            if (!k || *k < 1 || *k > (std::int64_t{1} << 31))
                bad_header(path, fmt::format("{} has NumberOfComponents = \"{}\"", array, io::clipped(*c, 100)),
                           "a whole number from 1 to 2^31");
            components = static_cast<double>(*k);
        }
        double tuples = count_of(path, *t, "NumberOfTuples");
        if (!t->get("NumberOfTuples")) switch (section) {
                case Section::point_data:
                case Section::points: tuples = piece_points; break;
                case Section::cell_data: tuples = piece_cells; break;
                case Section::cells: tuples = 8.0 * piece_cells; break;  // connectivity: up to 8 points a cell
                case Section::coordinates: tuples = std::max({axis[0], axis[1], axis[2]}); break;
                case Section::field_data:
                case Section::none: tuples = 1.0; break;
            }
        arrays += tuples * components * *value_bytes;
    }
    points = std::max(points, whole_points);
    cells = std::max(cells, whole_cells);
    require_field_fits(path, fmt::format("it declares {:.4g} points and {:.4g} cells", points, cells),
                       arrays + points * vtk_bytes_per_point + cells * vtk_bytes_per_cell, limit_bytes);
}

namespace {

// A legacy .vtk file as VTK's reader walks it: text tokens (keywords and counts, read with >> as VTK does) and
// data, text or (BINARY) raw bytes after the keyword's line.
class LegacyFile {
public:
    explicit LegacyFile(const std::string& path) : in_(path, std::ios::binary) {}
    bool opened() const { return static_cast<bool>(in_); }
    bool binary = false;

    int get() {
        if (pos_ == len_ && !fill()) return EOF;
        return static_cast<unsigned char>(buffer_[pos_++]);
    }
    // The next whitespace-delimited token ("" at the end).
    std::string token() {
        int c;
        while ((c = get()) != EOF && std::isspace(c)) {}
        std::string t;
        for (; c != EOF && !std::isspace(c); c = get()) {
            if (t.size() < 256) t += static_cast<char>(c);
        }
        if (c == '\n')
            at_line_start_ = true;
        else
            at_line_start_ = false;
        return t;
    }
    std::string lower_token() {
        std::string t = token();
        for (char& ch : t) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        return t;
    }
    // The rest of the line (its newline consumed).
    std::string line() {
        std::string l;
        if (at_line_start_) {
            at_line_start_ = false;
            return l;
        }
        for (int c; (c = get()) != EOF && c != '\n';)
            if (l.size() < 4096) l += static_cast<char>(c);
        return l;
    }
    // Skips `n` bytes; false at the end of the file.
    bool skip_bytes(double n) {
        while (n > 0) {
            if (pos_ == len_ && !fill()) return false;
            const double take = std::min(n, static_cast<double>(len_ - pos_));
            pos_ += static_cast<std::size_t>(take);
            n -= take;
            if (n > static_cast<double>(buffer_.size())) {  // far: seek
                in_.seekg(static_cast<std::streamoff>(n), std::ios::cur);
                if (!in_) return false;
                n = 0;
            }
        }
        return true;
    }
    // A big-endian int32 (BINARY cell data).
    std::optional<std::int64_t> binary_int() {
        std::uint32_t v = 0;
        for (int k = 0; k < 4; ++k) {
            const int c = get();
            if (c == EOF) return std::nullopt;
            v = (v << 8) | static_cast<std::uint32_t>(c);
        }
        return static_cast<std::int32_t>(v);
    }

private:
    bool fill() {
        in_.read(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
        len_ = static_cast<std::size_t>(in_.gcount());
        pos_ = 0;
        if (len_ == 0) in_.clear(in_.rdstate() & ~std::ios::failbit);  // at the end: seekg works again
        return len_ > 0;
    }
    std::ifstream in_;
    std::vector<char> buffer_ = std::vector<char>(std::size_t{1} << 16);
    std::size_t pos_ = 0, len_ = 0;
    bool at_line_start_ = false;
};

// Bytes per value of a legacy data type ("bit": an eighth); nothing for a type VTK will refuse itself.
std::optional<double> legacy_type_bytes(std::string type) {
    for (char& c : type) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (type == "bit") return 0.125;
    if (type == "unsigned_char" || type == "char") return 1;
    if (type == "unsigned_short" || type == "short") return 2;
    if (type == "unsigned_int" || type == "int" || type == "float") return 4;
    if (type == "unsigned_long" || type == "long" || type == "double" || type == "vtktypeint64" ||
        type == "vtktypeuint64" || type == "vtkidtype")
        return 8;
    return std::nullopt;
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

[[noreturn]] void legacy_file_ends(const std::string& path, const std::string& keyword) {
    bad_header(path, fmt::format("it ends within {}", keyword.empty() ? "its header" : keyword),
               "a whole legacy VTK file");
}

}  // namespace

void check_vtk_legacy_header(const std::string& path, double limit_bytes) {
    LegacyFile f(path);
    if (!f.opened()) return;  // the reader says why
    const std::string first = f.line();
    const std::size_t at = first.find("Version");
    if (!starts_with(first, "# vtk DataFile") || at == std::string::npos) return;  // VTK refuses it
    const bool modern = std::atof(first.c_str() + at + 7) >= 5.0;  // CELLS as OFFSETS and CONNECTIVITY arrays
    f.line();                                                      // the title
    // VTK takes the format by its first letters ("ASCIIDataArray" is ASCII to it: a fuzzed file read so went
    // unwalked into a crash), so the walk does too.
    const std::string format = f.lower_token();
    if (!starts_with(format, "ascii") && !starts_with(format, "binary")) return;  // VTK refuses it
    f.binary = starts_with(format, "binary");
    // VTK 9.1's legacy readers read on past their own errors (data cut short, a type they do not know, a cell
    // list past its block), into crashes and heap corruption: the file is walked here first, keyword by
    // keyword as they match them (by prefix), and whatever this walk cannot follow is refused.
    std::string keyword;  // the one being walked, for messages
    const std::string allowed_keywords =
        "a legacy VTK file of DATASET, DIMENSIONS, ORIGIN, SPACING, POINTS, X/Y/Z_COORDINATES, CELLS, CELL_TYPES, "
        "VERTICES, LINES, POLYGONS, TRIANGLE_STRIPS, FIELD, METADATA, then POINT_DATA and CELL_DATA with SCALARS, "
        "COLOR_SCALARS, VECTORS, NORMALS, TENSORS, TEXTURE_COORDINATES, GLOBAL_IDS, PEDIGREE_IDS, LOOKUP_TABLE, "
        "FIELD; or a .vtu";
    const auto ends = [&] { legacy_file_ends(path, keyword); };
    double nodes = 0.0, cells = -1.0, bytes = 0.0;
    const auto count = [&](const char* what) {
        const std::string t = f.token();
        if (t.empty()) ends();
        const auto v = whole_number(t);
        if (!v || *v < 0 || *v > (std::int64_t{1} << 62))
            bad_header(path, fmt::format("{} {} \"{}\"", keyword, what, io::clipped(t, 60)),
                       "a whole number, 0 or more");
        return static_cast<double>(*v);
    };
    const auto word = [&] {
        std::string t = f.token();
        if (t.empty()) ends();
        return t;
    };
    const auto fits = [&] {
        require_field_fits(path,
                           cells >= 0 ? fmt::format("it declares {:.4g} points and {:.4g} cells", nodes, cells)
                                      : fmt::format("it declares {:.4g} points", nodes),
                           bytes + nodes * (vtk_bytes_per_point + 48.0) + std::max(cells, 0.0) * vtk_bytes_per_cell,
                           limit_bytes);
    };
    // Skips `n` values of `type`: raw bytes after the keyword's line, or text, each a number read whole
    // (points cut short let VTK read the next keyword as a coordinate, fail, and read on into a crash).
    // `binary_bytes`: what a value takes in BINARY when the type does not say (colours: one byte).
    const auto skip = [&](double n, const std::string& type, double binary_bytes = 0.0) {
        const std::optional<double> size = binary_bytes > 0 ? std::optional(binary_bytes) : legacy_type_bytes(type);
        if (!size)
            bad_header(path, fmt::format("{}: data type \"{}\"", keyword, io::clipped(type, 60)),
                       "bit, char, unsigned_char, short, unsigned_short, int, unsigned_int, long, unsigned_long, "
                       "float, double, vtktypeint64, vtktypeuint64, vtkIdType");
        bytes += 8.0 * n;
        fits();
        if (f.binary) {
            f.line();
            if (!f.skip_bytes(std::ceil(n * *size))) ends();
            return;
        }
        for (double k = 0; k < n; ++k) {
            const std::string t = f.token();
            if (t.empty()) ends();
            char* end = nullptr;
            std::strtod(t.c_str(), &end);
            if (end != t.c_str() + t.size())
                bad_header(path, fmt::format("{}: value {:.0f} of {:.0f} is \"{}\"", keyword, k, n, io::clipped(t, 60)),
                           fmt::format("{:.0f} numbers after {}", n, keyword));
        }
    };
    // A 4.x cell block (CELLS, and the polygons' blocks): `n` lists "count id..." in `size` values. VTK 9.1
    // reads the `size` values, then walks n lists through them unchecked: a list past them overran its buffer
    // (CELLS 8 0 crashed it, CELLS 1 2 corrupted its heap).
    const auto cell_block = [&](double n, double size) {
        bytes += 8.0 * size;
        fits();
        if (f.binary) f.line();
        const std::string block = fmt::format("{} {:.0f} {:.0f}", keyword, n, size);
        const std::string allowed =
            fmt::format("{} n size, then n lists \"count id...\" of size values in all", keyword);
        double used = 0;
        for (double k = 0; k < n; ++k) {
            std::optional<std::int64_t> c;
            if (f.binary) {
                c = f.binary_int();
                if (!c) legacy_file_ends(path, keyword);
            } else {
                const std::string t = word();
                c = whole_number(t);
                if (!c)
                    bad_header(path, fmt::format("{}: cell {:.0f}'s point count \"{}\"", block, k, io::clipped(t, 60)),
                               allowed);
            }
            if (*c < 0 || used + 1 + static_cast<double>(*c) > size)
                bad_header(path,
                           fmt::format("{}: cell {:.0f} of {:.0f} ({} points) ends past the block's {:.0f} values",
                                       block, k, n, *c, size),
                           allowed);
            used += 1 + static_cast<double>(*c);
            if (f.binary) {
                if (!f.skip_bytes(4.0 * static_cast<double>(*c))) ends();
            } else {
                for (std::int64_t i = 0; i < *c; ++i)
                    if (!whole_number(word()))
                        bad_header(path, fmt::format("{}: cell {:.0f}'s point ids", block, k), "whole numbers");
            }
        }
        if (used != size)
            bad_header(path, fmt::format("{}: its {:.0f} lists hold {:.0f} values", block, n, used), allowed);
    };
    const auto field = [&] {  // FIELD name n, then n arrays "name components tuples type" and their values
        word();
        const double arrays = count("arrays");
        for (double a = 0; a < arrays; ++a) {
            if (word() == "NULL_ARRAY") continue;
            const double components = count("components"), tuples = count("tuples");
            skip(components * tuples, word());
        }
    };
    const auto metadata = [&] {  // lines up to an empty one
        f.line();
        for (int n = 0; n < 100000; ++n) {
            const std::string l = f.line();
            if (l.find_first_not_of(" \t\r") == std::string::npos) break;
        }
    };
    double attribute_tuples = -1.0;  // in POINT_DATA or CELL_DATA: its count
    for (int keywords = 0; keywords < 100000; ++keywords) {
        const std::string k = f.lower_token();
        if (k.empty()) break;
        keyword = shown(k, 60);
        for (char& ch : keyword) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
        if (starts_with(k, "point_data") || starts_with(k, "cell_data")) {
            attribute_tuples = count("count");
        } else if (starts_with(k, "field")) {
            field();
        } else if (starts_with(k, "metadata")) {
            metadata();
        } else if (attribute_tuples < 0) {  // the dataset's structure
            if (starts_with(k, "dataset")) {
                word();
            } else if (starts_with(k, "dimensions")) {
                double product = 1.0;
                for (int axis = 0; axis < 3; ++axis) {
                    const std::string w = word();
                    const auto v = whole_number(w);
                    if (!v || *v < 0 || *v > INT32_MAX)
                        bad_header(path, fmt::format("DIMENSIONS \"{}\"", io::clipped(w, 60)),
                                   "three whole numbers of nodes, 0 or more");
                    product *= static_cast<double>(*v);
                }
                nodes = std::max(nodes, product);
                fits();
            } else if (starts_with(k, "origin") || starts_with(k, "spacing") || starts_with(k, "aspect_ratio")) {
                for (int axis = 0; axis < 3; ++axis) word();
            } else if (starts_with(k, "points")) {
                nodes = std::max(nodes, count("count"));
                fits();  // before its data is skipped
                skip(3 * nodes, word());
            } else if (starts_with(k, "x_coordinate") || starts_with(k, "y_coordinate") ||
                       starts_with(k, "z_coordinate")) {
                const double n = count("count");
                skip(n, word());
            } else if (starts_with(k, "cells") || starts_with(k, "vertices") || starts_with(k, "lines") ||
                       starts_with(k, "polygons") || starts_with(k, "triangle_strips")) {
                const double a = count("count"), b = count("size");
                if (modern) {  // OFFSETS type, a values; CONNECTIVITY type, b values
                    cells = std::max(cells, 0.0) + std::max(a - 1, 0.0);
                    if (!starts_with(f.lower_token(), "offsets"))
                        bad_header(path, fmt::format("{} without OFFSETS", keyword), allowed_keywords);
                    skip(a, word());
                    if (!starts_with(f.lower_token(), "connectivity"))
                        bad_header(path, fmt::format("{} without CONNECTIVITY", keyword), allowed_keywords);
                    skip(b, word());
                } else {
                    cells = std::max(cells, 0.0) + a;
                    cell_block(a, b);
                }
            } else if (starts_with(k, "cell_types")) {
                const double n = count("count");
                if (cells >= 0 && n != cells)
                    bad_header(path, fmt::format("CELL_TYPES {:.0f} for {:.0f} cells", n, cells),
                               "a type for each cell of CELLS");
                skip(n, "int");
            } else {
                bad_header(path, fmt::format("the keyword \"{}\"", keyword), allowed_keywords);
            }
        } else {  // an attribute of attribute_tuples tuples
            const double n = attribute_tuples;
            if (starts_with(k, "scalars")) {  // SCALARS name type [components] LOOKUP_TABLE table
                word();
                const std::string type = word();
                std::string key = f.lower_token();
                double components = 1.0;
                if (key != "lookup_table") {
                    const auto c = whole_number(key);
                    if (!c || *c < 1)
                        bad_header(path, fmt::format("SCALARS components \"{}\"", io::clipped(key, 60)),
                                   "a whole number, 1 or more, then LOOKUP_TABLE");
                    components = static_cast<double>(*c);
                    key = f.lower_token();
                }
                if (key != "lookup_table")
                    bad_header(path, "SCALARS without LOOKUP_TABLE",
                               "SCALARS name type [components] LOOKUP_TABLE name");
                word();
                skip(n * components, type);
            } else if (starts_with(k, "color_scalars")) {
                word();
                skip(n * count("values"), "float", f.binary ? 1.0 : 0.0);
            } else if (starts_with(k, "vectors") || starts_with(k, "normals")) {
                word();
                skip(3 * n, word());
            } else if (starts_with(k, "tensors6")) {
                word();
                skip(6 * n, word());
            } else if (starts_with(k, "tensors")) {
                word();
                skip(9 * n, word());
            } else if (starts_with(k, "texture_coordinates")) {
                word();
                const double dimension = count("dimension");
                skip(dimension * n, word());
            } else if (starts_with(k, "global_ids") || starts_with(k, "pedigree_ids") || starts_with(k, "edge_flags")) {
                word();
                skip(n, word());
            } else if (starts_with(k, "lookup_table")) {
                word();
                skip(4 * count("size"), "float", f.binary ? 1.0 : 0.0);
            } else {
                bad_header(path, fmt::format("the keyword \"{}\"", keyword), allowed_keywords);
            }
        }
    }
    fits();
}

void check_openfoam_mesh_header(const std::filesystem::path& case_dir, const std::string& path, double limit_bytes) {
    const std::filesystem::path mesh = case_dir / "constant" / "polyMesh";
    double bytes = 0.0;
    std::string declared;
    for (const auto& [name, per_item] : {std::pair<const char*, double>{"points", 24.0 * 2 + vtk_bytes_per_point},
                                         {"faces", 128.0},
                                         {"owner", 16.0},
                                         {"neighbour", 16.0}}) {
        std::filesystem::path file = mesh / name;
        std::error_code ec;
        if (!std::filesystem::is_regular_file(file, ec)) file += ".gz";
        if (!std::filesystem::is_regular_file(file, ec)) continue;  // the reader says what is missing
        gzFile f = gzopen(file.c_str(), "rb");
        if (!f) continue;
        std::string head(1 << 16, '\0');
        const int got = gzread(f, head.data(), static_cast<unsigned>(head.size()));
        gzclose(f);
        head.resize(got > 0 ? static_cast<std::size_t>(got) : 0);
        // Past comments and the FoamFile { ... } dictionary: the list's length, then "(" (ASCII or binary).
        std::size_t i = 0;
        int depth = 0;
        std::optional<std::int64_t> count;
        std::string token;
        while (i < head.size()) {
            if (head.compare(i, 2, "//") == 0) {
                i = head.find('\n', i);
                if (i == std::string::npos) break;
                continue;
            }
            if (head.compare(i, 2, "/*") == 0) {
                i = head.find("*/", i + 2);
                if (i == std::string::npos) break;
                i += 2;
                continue;
            }
            const char c = head[i];
            if (c == '{') ++depth;
            if (c == '}') --depth;
            if (depth == 0 && c != '}' && !std::isspace(static_cast<unsigned char>(c))) {
                std::size_t j = i;
                while (j < head.size() && !std::isspace(static_cast<unsigned char>(head[j])) && head[j] != '(' &&
                       head[j] != '{')
                    ++j;
                token = head.substr(i, j - i);
                if (token != "FoamFile") {
                    count = whole_number(token);
                    if (!count || *count < 0)
                        bad_header(path,
                                   fmt::format("{}: the list's length \"{}\"", shown(file.string()),
                                               io::clipped(token, 60)),
                                   "a whole number of items, 0 or more");
                    break;
                }
                i = j;
                continue;
            }
            ++i;
        }
        if (!count) continue;
        bytes += static_cast<double>(*count) * per_item;
        declared += fmt::format("{}{} {}", declared.empty() ? "" : ", ", *count, name);
    }
    require_field_fits(path, fmt::format("its mesh declares {}", declared.empty() ? "nothing" : declared), bytes,
                       limit_bytes);
}

}  // namespace dedstream::gas
