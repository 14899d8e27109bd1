#pragma once
// Case files (TOML) and --set overrides -> a validated model::Case.
//
// Every key a case may hold is declared once, in the key schema
// (io/key_schema.hpp, io/case_keys.cpp); reading, checking, messages,
// `dedstream keys` and the case writer all follow from it. Relations between
// keys are checked by the layers that own them (validate_case).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "dedstream/core/key_text.hpp"
#include "dedstream/io/case_error.hpp"
#include "dedstream/io/toml.hpp"
#include "dedstream/model/case.hpp"

namespace dedstream::io {

struct KeyDoc {
    std::string key;      // "section.key"
    std::string allowed;  // what values are allowed, with the unit
    std::string default_value;
    bool in_case_toml = true;  // false for an alternative spelling (powder.diameter_um)
};

// Reads a TOML case file; a syntax error becomes a CaseError naming the line.
toml::table read_case_file(const std::filesystem::path& path);
toml::table parse_case_text(std::string_view text, std::string_view source_name);

// Applies "section.key=VALUE". VALUE is read as a TOML value; anything that is
// not one (a bare word like medium) is taken as a string.
void apply_override(toml::table& table, std::string_view assignment);

// Applies --set assignments in order; two spellings of one quantity among
// them (powder.radius_um and powder.diameter_um) are refused, as in a file.
void apply_overrides(toml::table& table, const std::vector<std::string>& assignments);

// Sets "section.key" to a TOML value (as --set does, without the parsing).
void assign_key(toml::table& table, std::string_view dotted_key, const toml::node& value);

// Validates every key and builds the case. Unset keys keep the built-in
// default (the paper's nozzle, material and densest case); a preset key
// (nozzle.preset, powder.material) fills its section before explicit keys.
model::Case build_case(const toml::table& table);

// The relations between a case's keys, each checked by the layer whose
// assumption it is (size distribution, nozzle, speeds, domain, contact law,
// work piece, time step, crowding); a CaseError naming the keys otherwise.
void validate_case(const model::Case& c, const KeyText& keys);

// One line per key the table sets away from its default where it has no
// effect in the case built from it (psd_table with a mono powder): warnings
// for stderr, never errors (a case.toml writes every key).
std::vector<std::string> ineffective_keys(const toml::table& table, const model::Case& c);

// The case of a two-grain impact, from a table that may hold nothing but
// impact_keys(): the material (powder.material and the four material keys)
// and the contact law's keys. The stream's keys and their consistency checks
// mean nothing for two grains; the rest of the case is the default.
model::Case build_impact_case(const toml::table& table);
std::vector<std::string> impact_keys();

// The case as a complete TOML document (every key, explicit) and as JSON.
std::string case_to_toml(const model::Case& c);

std::vector<KeyDoc> documented_keys();

// Short text of a number for people: 13 -> "13", 16.5 -> "16.5"; twelve
// significant digits, so that unit round-off does not show. Not exact.
std::string short_number(double value);

// The shortest decimal x, in `unit`s, that reads back exactly: x * unit ==
// value_si bit for bit, as the case reader converts it (13 mm for 0.013 m;
// 13.0000000000001 mm stays that). For case.toml and stand-off names, where
// a rounded number would be another case.
std::string exact_number(double value_si, double unit = 1.0);

}  // namespace dedstream::io
