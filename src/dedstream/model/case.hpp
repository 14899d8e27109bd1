#pragma once
// Plain descriptions of a simulation case, in SI units. `model` knows nothing
// about files: io/case_file turns TOML into a Case (and validates it), and
// presets.hpp holds the paper's nozzle and material.
#include <cstdint>
#include <string>
#include <vector>

namespace dedstream::model {

// A discrete coaxial nozzle head: N outlets on a circle, each inclined towards
// the head axis (SPEC §2).
struct Nozzle {
    std::string preset = "coax12v5";
    int outlets = 4;
    double radial_offset_m = 4.54e-3;     // R: outlet centres from the head axis
    double outlet_diameter_m = 1.5e-3;    // d
    double inclination_rad = 0.33597588;  // theta = 19.25 deg
};

// Grain material and size (SPEC §3). Monodisperse: one radius per run.
struct Powder {
    std::string material = "inconel718";
    double youngs_modulus_pa = 208e9;
    double poisson_ratio = 0.294;  // also K_S/K_N (FrictPhys)
    double density_kg_m3 = 8170.0;
    double friction_coefficient = 0.3;
    double radius_m = 15e-6;
    std::int64_t grains = 10000;
};

enum class SpeedModel { size_independent, size_dependent };
enum class InsertionTiming { regular, poisson };

struct Process {
    double carrier_gas_m3_s = 4.0e-3 / 60.0;     // phi_g, total over all outlets
    double deposition_rate_kg_s = 50e-3 / 60.0;  // m_dot, total over all outlets
    double dispersion_rad = 5.0 * 3.14159265358979323846 / 180.0;  // psi_max
    std::string dispersion_name = "medium";  // "none", "medium", "strong" or "" for a custom angle
    SpeedModel speed_model = SpeedModel::size_independent;
    InsertionTiming insertion = InsertionTiming::regular;
};

struct Domain {
    double half_width_m = 10e-3;  // |x|, |y| <= half width
    double depth_m = 20e-3;       // 0 <= z <= depth
    std::vector<double> standoffs_m = {13e-3, 20e-3};
};

enum class EngineKind { reference, fast };

struct RunSettings {
    std::uint64_t seed = 1;
    EngineKind engine = EngineKind::fast;
    double timestep_factor = 1.0;  // f in dt = f r_min sqrt(rho/E)
};

struct Case {
    Nozzle nozzle;
    Powder powder;
    Process process;
    Domain domain;
    RunSettings run;
};

std::string to_string(SpeedModel m);
std::string to_string(InsertionTiming t);
std::string to_string(EngineKind e);

}  // namespace dedstream::model
