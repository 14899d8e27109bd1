#pragma once
// Parameter sweeps: the cartesian product of lists of case keys.
//
//   base = "case.toml"                      # optional; the built-in default case otherwise
//   [grid]
//   "process.carrier_gas_l_min" = [2, 4, 6, 8]
//   "powder.radius_um" = [15, 25, 35]
//   [set]
//   "process.dispersion" = "medium"
//
// Keys may also be written as nested tables ([grid.powder] radius_um = [...]).
// Every point is validated as a case before anything runs.
#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "dedstream/io/toml.hpp"
#include "dedstream/model/case.hpp"

namespace dedstream::sweep {

struct GridAxis {
    std::string key;     // "section.key"
    toml::array values;  // in the order given
};

struct SweepSpec {
    toml::table base;            // base case + [set] + command-line --set
    std::vector<GridAxis> axes;  // in the order of the file
};

struct SweepPoint {
    std::vector<std::pair<std::string, std::string>> values;  // (key, value as text), axis order
    model::Case case_;
    std::string case_toml;  // the complete case, every key explicit: identifies the point
    std::string id;         // 16 hex digits, a hash of case_toml
};
// "key = value, key = value": the point in messages.
std::string point_label(const SweepPoint& p);

// Reads a sweep file; `sets` are command-line --set overrides (after [set]).
SweepSpec read_sweep_file(const std::filesystem::path& path, const std::vector<std::string>& sets);
SweepSpec parse_sweep_text(std::string_view text, std::string_view source_name, const std::filesystem::path& base_dir,
                           const std::vector<std::string>& sets);

// All points in row-major order of the axes (the last axis varies fastest).
// Each point's seed is derived from the base seed and its grid values (unless
// run.seed is itself a grid key), never from its position or the thread count.
std::vector<SweepPoint> expand(const SweepSpec& spec);

// Sets a point's case_toml and id from its case_ (after a change of the case).
void identify(SweepPoint& p);

std::uint64_t derive_seed(std::uint64_t base_seed, const std::vector<std::pair<std::string, std::string>>& values);

// A TOML value as it appears in results.csv: numbers short, strings bare.
std::string value_text(const toml::node& value);

}  // namespace dedstream::sweep
