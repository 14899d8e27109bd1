#include "dedstream/model/presets.hpp"

#include "dedstream/core/constants.hpp"

namespace dedstream::model {

std::optional<Nozzle> nozzle_preset(std::string_view name) {
    if (name == "coax12v5") {  // Fraunhofer COAX 12V5, paper Table 1
        Nozzle n;
        n.preset = "coax12v5";
        n.outlets = 4;
        n.radial_offset_m = 4.54 * units::mm;
        n.outlet_diameter_m = 1.5 * units::mm;
        n.inclination_rad = 19.25 * units::deg;
        return n;
    }
    return std::nullopt;
}

std::optional<Powder> material_preset(std::string_view name) {
    if (name == "inconel718") {  // paper Section 2, friction from its ref. [29]
        Powder p;
        p.material = "inconel718";
        p.youngs_modulus_pa = 208.0 * units::gpa;
        p.poisson_ratio = 0.294;
        p.density_kg_m3 = 8170.0;
        p.friction_coefficient = 0.3;
        return p;
    }
    return std::nullopt;
}

std::vector<std::string> nozzle_preset_names() { return {"coax12v5"}; }
std::vector<std::string> material_preset_names() { return {"inconel718"}; }

std::optional<double> dispersion_preset_deg(std::string_view name) {
    if (name == "none") return 0.0;
    if (name == "medium") return 5.0;
    if (name == "strong") return 10.0;
    return std::nullopt;
}
std::vector<std::string> dispersion_preset_names() { return {"none", "medium", "strong"}; }

Case default_case() {
    Case c;
    c.nozzle = *nozzle_preset("coax12v5");
    Powder material = *material_preset("inconel718");
    c.powder = material;
    c.powder.radius_m = 15.0 * units::um;
    c.powder.grains = 10000;
    c.process.carrier_gas_m3_s = 4.0 * units::litre_per_min;
    c.process.deposition_rate_kg_s = 50.0 * units::gram_per_min;
    c.process.dispersion_name = "medium";
    c.process.dispersion_rad = 5.0 * units::deg;
    c.process.speed_model = SpeedModel::size_independent;
    c.process.insertion = InsertionTiming::regular;
    c.domain = Domain{};
    c.run = RunSettings{};
    return c;
}

std::string to_string(SpeedModel m) {
    return m == SpeedModel::size_independent ? "size-independent" : "size-dependent";
}
std::string to_string(InsertionTiming t) { return t == InsertionTiming::regular ? "regular" : "poisson"; }
std::string to_string(EngineKind e) { return e == EngineKind::reference ? "reference" : "fast"; }

}  // namespace dedstream::model
