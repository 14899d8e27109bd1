#pragma once
// The case keys' schema: one declaration per key (io/case_keys.cpp), from
// which everything else about keys is derived — reading and checking a value
// (case files, --set, sweeps), the allowed-values text of every message,
// `dedstream keys` (and --markdown, --json), case.toml, the docs' key
// reference and the bounds tests. A new key is one declaration there plus its
// use in the library.
//
// A declaration gives the key's name, its type, its unit, its range (numbers
// and integers), its default (the default case's value), what it means, the
// modes in which it has an effect (`scope`: a key set away from its default
// outside them draws a warning), and an exclusive partner (another spelling
// of the same quantity: only one of the two may be given).
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/io/toml.hpp"
#include "dedstream/model/case.hpp"

namespace dedstream::io {

// A key's unit: as its name ends, as the allowed text says it, and its SI value.
struct Unit {
    std::string_view suffix;  // "mm": the key's name ends in _mm ("" for a plain number)
    std::string_view words;   // "a number of {words}": "mm", "micrometres", "degrees"
    double si = 1.0;          // a value written in this unit times si is SI
};
namespace unit {
inline constexpr Unit none{"", "", 1.0};
inline constexpr Unit mm{"mm", "mm", units::mm};
inline constexpr Unit um{"um", "micrometres", units::um};
inline constexpr Unit us{"us", "microseconds", units::us};
inline constexpr Unit deg{"deg", "degrees", units::deg};
inline constexpr Unit gpa{"gpa", "GPa", units::gpa};
inline constexpr Unit kg_m3{"kg_m3", "kg/m3", 1.0};
inline constexpr Unit pa_s{"pa_s", "Pa s", 1.0};
inline constexpr Unit m{"m", "m", 1.0};
inline constexpr Unit m_s{"m_s", "m/s", 1.0};
inline constexpr Unit l_min{"l_min", "L/min", units::litre_per_min};
inline constexpr Unit g_min{"g_min", "g/min", units::gram_per_min};
inline constexpr Unit w{"w", "W", 1.0};
inline constexpr Unit nm{"nm", "nm", 1e-9};
inline constexpr Unit kelvin{"k", "K", 1.0};
inline constexpr Unit j_kg_k{"j_kg_k", "J/(kg K)", 1.0};
inline constexpr Unit j_kg{"j_kg", "J/kg", 1.0};
inline constexpr Unit w_m_k{"w_m_k", "W/(m K)", 1.0};
}  // namespace unit

// The values a number or integer key allows, as written (in its unit):
// lo <= value <= hi (or < where open), and 0 besides when `zero_means` says
// what 0 stands for ("0 (no caustic) or ...").
struct Range {
    double lo = 0.0, hi = 0.0;
    bool lo_open = false, hi_open = false;
    std::string_view zero_means;  // non-empty: 0 is allowed too, meaning this
    bool contains(double value) const;
    std::string text() const;  // "0.05 <= value <= 20", "0 < value <= 100"
};
constexpr Range closed(double lo, double hi) { return {lo, hi, false, false, {}}; }
constexpr Range above(double lo, double hi) { return {lo, hi, true, false, {}}; }  // lo < value <= hi
constexpr Range below(double lo, double hi) { return {lo, hi, false, true, {}}; }  // lo <= value < hi
constexpr Range or_zero(Range r, std::string_view meaning) { return {r.lo, r.hi, r.lo_open, r.hi_open, meaning}; }

enum class ValueType { number, integer, boolean, text, choice, number_or_choice, number_list, text_list, table };
std::string_view to_string(ValueType t);

// Where a key has an effect. `holds` is null for a key that always has one.
struct Scope {
    std::string_view text;                        // "with powder.size_distribution = \"mono\""
    bool (*holds)(const model::Case&) = nullptr;  // null: always
    bool always() const { return holds == nullptr; }
};

struct KeyDecl {
    std::string name;  // "section.key"
    ValueType type = ValueType::number;
    Unit unit = unit::none;
    std::optional<Range> range;        // numbers, integers and list items
    std::vector<std::string> choices;  // the names a choice key allows
    std::string allowed;               // what values are allowed (messages, `keys`, docs)
    std::string description;           // what the key means
    Scope scope;                       // where it has an effect
    std::string exclusive_with;        // the other spelling of the same quantity, if any
    std::string exclusive_note;        // why only one ("the diameter is twice the radius")
    bool written = true;               // in case.toml (an alternative spelling is not)
    bool fills_section = false;        // a preset: applied before the other keys
    // Reads, checks and stores a value (a CaseError naming key, value and allowed otherwise).
    std::function<void(model::Case&, const toml::node&, const KeyDecl& self)> apply;
    // Integer keys' bounds (exact: run.seed reaches 2^63 - 1, which a double does not hold).
    std::optional<std::pair<std::int64_t, std::int64_t>> integer_range;
    // The value in a case, as TOML text (case.toml, `keys`' defaults).
    std::function<std::string(const model::Case&)> current;

    std::string_view section() const { return std::string_view(name).substr(0, name.find('.')); }
    std::string_view leaf() const { return std::string_view(name).substr(name.find('.') + 1); }

    // Builder steps for the declarations (they return the declaration).
    KeyDecl&& means(std::string text) &&;
    KeyDecl&& only(Scope s) &&;
    KeyDecl&& alias_of(std::string other, std::string note) &&;  // another spelling, not written
    KeyDecl&& exclusive(std::string other, std::string note) &&;
    KeyDecl&& fills() &&;
};

// Every key, in case.toml's order (sections as they first appear).
const std::vector<KeyDecl>& key_schema();
const KeyDecl* find_key(std::string_view name);

// Adds a key to the schema (for tests, and for extensions of the library):
// it is read, written, listed and documented like every other. Its section
// must exist or comes after the others. A CaseError for a name taken.
void register_key(KeyDecl key);
// Removes a registered key again (tests that add one); false if there was none.
bool unregister_key(std::string_view name);

// The key reference: every key with its type, unit, default, allowed values,
// scope and meaning, as Markdown (docs/reference/keys.md) and as JSON.
std::string keys_markdown();
std::string keys_json();

// How a value was written, for messages: "15", "\"medium\"", "[13, 20]".
std::string show(const toml::node& node);
[[noreturn]] void reject(const KeyDecl& key, const toml::node& value);

}  // namespace dedstream::io
