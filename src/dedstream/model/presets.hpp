#pragma once
// Named presets: the paper's nozzle (Table 1) and material (Section 2).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dedstream/model/case.hpp"

namespace dedstream::model {

std::optional<Nozzle> nozzle_preset(std::string_view name);
std::optional<Powder> material_preset(std::string_view name);  // sets material fields only
std::vector<std::string> nozzle_preset_names();
std::vector<std::string> material_preset_names();

// Dispersion presets (paper Section 2): half-angle psi_max in degrees.
std::optional<double> dispersion_preset_deg(std::string_view name);
std::vector<std::string> dispersion_preset_names();

// The built-in default case of `dedstream run` (the paper's densest Fig. 7 case).
Case default_case();

}  // namespace dedstream::model
