#pragma once
// Plain descriptions of a simulation case, in SI units. `model` knows nothing
// about files: io/case_file turns TOML into a Case (and validates it).
// Default-constructed, a Case is the paper's Fig. 7/8 case: its nozzle and
// material come from preset_tables.hpp (their one definition). Defaults are
// written as value * unit, exactly as the case reader converts a case file's
// numbers, so that case.toml reads back bit for bit.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/model/preset_tables.hpp"

namespace dedstream::model {

// discrete: N outlet discs on a circle; annular: one continuous gap about the axis.
enum class NozzleKind { discrete, annular };

// A coaxial nozzle head. Discrete (the paper's): N outlets on a circle, each
// inclined towards the head axis. Annular (a continuous coaxial nozzle): the
// powder leaves the gap between two circles in the plane z = 0 along the
// gap's conical channel, at the inclination to the axis (parallel walls).
struct Nozzle {
    std::string preset{coax12v5.name};
    int outlets = coax12v5.outlets;
    double radial_offset_m = coax12v5.radial_offset_mm * units::mm;      // R: outlet centres from the head axis
    double outlet_diameter_m = coax12v5.outlet_diameter_mm * units::mm;  // d
    double inclination_rad = coax12v5.inclination_deg * units::deg;      // theta
    NozzleKind kind = NozzleKind::discrete;
    // The annular gap (used when kind == annular), from the annular preset.
    double annulus_inner_m = annular_preset.inner_radius_mm * units::mm;
    double annulus_outer_m = annular_preset.outer_radius_mm * units::mm;
    // The powder channel before the outlets (process.speed_model = "channel").
    double channel_length_m = coax12v5.channel_length_mm * units::mm;
};

// mono: one radius (the paper); lognormal: from a certificate's volume-weighted
// D10/D50/D90; table: a cumulative volume distribution (laser diffraction).
enum class SizeDistributionKind { mono, lognormal, table };

// Grain material and size (docs/theory/powder.md#material). The size: model/size_distribution.hpp.
struct Powder {
    std::string material{inconel718.name};
    double youngs_modulus_pa = inconel718.youngs_modulus_gpa * units::gpa;
    double poisson_ratio = inconel718.poisson_ratio;  // also K_S/K_N (FrictPhys)
    double density_kg_m3 = inconel718.density_kg_m3;
    double friction_coefficient = inconel718.friction_coefficient;
    double radius_m = 15.0 * units::um;
    std::int64_t grains = 10000;
    SizeDistributionKind size_distribution = SizeDistributionKind::mono;
    // lognormal: the certificate's volume-weighted diameters, and the
    // truncation (0: the volume-weighted 1st and 99th percentiles).
    double d10_m = 20.0 * units::um, d50_m = 32.0 * units::um, d90_m = 45.0 * units::um;
    double d_min_m = 0.0, d_max_m = 0.0;
    // table: diameters (increasing) and the cumulative volume percent below
    // each (non-decreasing, from 0 to 100).
    std::vector<double> psd_diameters_m, psd_cumulative_percent;
    // Thermal properties, for the laser's heating only (preset_tables.hpp).
    double absorptivity = inconel718_thermal.absorptivity;  // at the laser's wavelength
    double emissivity = inconel718_thermal.emissivity;
    double specific_heat_j_kg_k = inconel718_thermal.specific_heat_j_kg_k;
    double latent_heat_j_kg = inconel718_thermal.latent_heat_j_kg;
    double solidus_k = inconel718_thermal.solidus_k;
    double liquidus_k = inconel718_thermal.liquidus_k;
};

// size_independent, size_dependent: the paper's (Fig. 3); channel: the drag
// law along the powder channel (inflow/channel_speed.hpp).
enum class SpeedModel { size_independent, size_dependent, channel };
// How the dispersion angle psi is drawn: uniform in [0, psi_max] (the paper's),
// uniform over the cone's solid angle, or Rayleigh (Gaussian directions).
enum class DispersionDistribution { uniform_angle, uniform_cone, gaussian };
enum class InsertionTiming { regular, poisson };

struct Process {
    double carrier_gas_m3_s = 4.0 * units::litre_per_min;      // phi_g, total over all outlets
    double deposition_rate_kg_s = 50.0 * units::gram_per_min;  // m_dot, total over all outlets
    double dispersion_rad = 5.0 * units::deg;                  // psi_max
    std::string dispersion_name = "medium";                    // "none", "medium", "strong" or "" for a custom angle
    SpeedModel speed_model = SpeedModel::size_independent;
    InsertionTiming insertion = InsertionTiming::regular;
    DispersionDistribution dispersion_distribution = DispersionDistribution::uniform_angle;
    double feed_speed_m_s = 0.0;  // the grains' speed entering the channel (speed_model channel)
};

struct Domain {
    double half_width_m = 10.0 * units::mm;  // |x|, |y| <= half width
    double depth_m = 20.0 * units::mm;       // 0 <= z <= depth
    // Written as the case reader converts them, so that case.toml reads back
    // bit for bit (13e-3 and 13 * 1e-3 differ in the last bit).
    std::vector<double> standoffs_m = {13.0 * units::mm, 20.0 * units::mm};
};

enum class EngineKind { reference, fast };

struct RunSettings {
    std::uint64_t seed = 1;
    EngineKind engine = EngineKind::fast;
    double timestep_factor = 1.0;  // f in dt = f r_min sqrt(rho/E)
    // When > 0: powder.grains is as many grains as it takes to have this many
    // in the steady-state window (inflow/steady_state.hpp).
    std::int64_t steady_state_grains = 0;
    // When > 0: the steady-state sample is cut into time slabs of this many
    // grains, run side by side (slabs.hpp); 0: one serial run.
    std::int64_t slab_grains = 0;
};

// How grains interact.
struct Contact {
    bool enabled = true;  // false: grains pass through each other (same inflow)
    // The contact law by its name (contact/contact_law.hpp lists them).
    std::string model = "cundall_strack";
    // Head-on coefficient of restitution e, 0 < e <= 1; 1: elastic (the paper).
    double restitution = 1.0;
    // hertz_mindlin only: YADE's es, the tangential restitution; 0: the same as
    // `restitution` (YADE's es = en when only en is given).
    double shear_restitution = 0.0;
};

// What a run measures beyond the paper's numbers and which files it writes
// into a run directory (io/outputs.hpp names them).
struct Observe {
    std::vector<std::string> outputs = {"contacts"};
    // The Fig. 7 density samples ("density"): grain centres in the slice
    // |y| <= half thickness, every interval.
    double density_interval_s = 20.0 * units::us;
    double density_half_thickness_m = 0.4 * units::mm;
    // The work plane (docs/theory/work-plane.md#plane-measures): catchment discs centred on the axis, the
    // radial profile's bins, the caustic's plane spacing.
    std::vector<double> melt_pool_diameters_m = {0.5 * units::mm, 1.0 * units::mm, 2.0 * units::mm, 3.0 * units::mm};
    double profile_bin_m = 0.05 * units::mm;
    double caustic_step_m = 0.25 * units::mm;
    // Edges (diameters) of the size classes every measure is also given for;
    // empty: the powder's D10, D50, D90. A mono powder has no classes.
    std::vector<double> size_class_edges_m;
    // Also run the case without contacts (same inflow) and report the
    // difference with paired standard errors (collision_effect).
    bool collision_effect = false;
    // Also give every stand-off's measures for the grains that collided
    // before it (a contact at z <= s, the collided fraction's count) and for
    // those that never did.
    bool split_by_collision = false;
    // ParaView snapshots ("vtk"): grain states every interval; 0 spreads 50
    // frames over the run's simulated span.
    double frame_interval_s = 0.0;
    // The camera's view ("camera"): square pixels of this edge over the
    // domain's x and z, each grain shadowing extinction * pi r^2.
    double camera_pixel_m = 0.05 * units::mm;
    double camera_extinction = 1.0;
};

// The carrier and shield gas (one-way: the gas moves grains, never the
// reverse). Off by default (model none: the paper's case).
enum class DragLaw { schiller_naumann, putnam, stokes };
enum class GasModel { none, uniform, jets, field };
// The Runge-Kutta pair that makes a drag path's pieces (motion/drag_flight.hpp).
enum class Integrator { dopri5, dop853 };
struct Gas {
    GasModel model = GasModel::none;
    DragLaw drag = DragLaw::schiller_naumann;
    std::string species = "argon";
    double density_kg_m3 = 1.633;  // argon at 25 C, 1 atm
    double viscosity_pa_s = 22.6e-6;
    // For the laser's convective cooling only: argon at 25 C, 1 atm.
    double conductivity_w_m_k = 0.01772;
    double specific_heat_j_kg_k = 520.3;
    std::array<double, 3> velocity_m_s{0.0, 0.0, 0.0};  // uniform
    double jet_core_diameters = 3.0;                    // x_c / d (fitted to a RANS field: docs/validation/openfoam)
    double jet_spreading = 0.094;                       // d r_half / d x
    double shield_m3_s = 0.0;                           // shield gas on the head axis (0: none)
    double shield_diameter_m = 6.0 * units::mm;
    // The jets' stagnation region above a work piece (0: the combined jet's half-width at the wall).
    double impingement_height_m = 0.0;
    std::string field_file;
    std::string field_array;           // a VTK file's velocity array; empty: "U", else its only 3-component array
    double field_length_unit_m = 1.0;  // the field's coordinates times this are metres
    std::array<std::string, 3> field_axes{"+x", "+y", "+z"};  // the field's axis along dedstream's x, y, z
    std::array<double, 3> field_origin_m{0.0, 0.0, 0.0};      // dedstream position of the field's origin
    bool outside_error = false;                               // beyond the field: still gas (false) or an error
    Integrator integrator = Integrator::dopri5;
    double jets_table_m = 0.0;  // the jets tabulated on a grid of this spacing (0: evaluated exactly)
};

// The work piece (docs/theory/work-piece.md): a flat immovable wall at z = standoff, off by
// default (0: no wall, the paper's model). absorb: a grain that touches it
// lands (stops, leaves the simulation); rebound: the contact law against the
// wall (contact/wall_contact.hpp). With a melt pool (> 0), grains touching the
// wall inside the disc of that diameter about the axis are caught, the others
// rebound.
enum class SubstrateBehaviour { absorb, rebound };
struct Substrate {
    double standoff_m = 0.0;  // 0: no wall
    SubstrateBehaviour behaviour = SubstrateBehaviour::rebound;
    double restitution = 0.5;  // head-on, normal, against the wall
    double friction = inconel718.friction_coefficient;
    double melt_pool_diameter_m = 0.0;  // 0: no pool
    // What ends a rebounding grain's life at the wall (see wall_contact.hpp):
    // its Nth impact lands it.
    std::int64_t max_impacts = 20;
    bool enabled() const { return standoff_m > 0.0; }
};

// A coaxial laser beam down the head axis from z = 0 (off with power 0:
// nothing of a run changes). The beam's radius w(z) grows from its waist w0
// at focus_z as a Gaussian beam's of quality M^2.
enum class LaserProfile { gaussian, top_hat };
struct Laser {
    double power_w = 0.0;
    double wavelength_m = 1070.0 * 1e-9;
    LaserProfile profile = LaserProfile::gaussian;
    double waist_diameter_m = 1.0 * units::mm;  // 2 w0
    double focus_z_m = 13.0 * units::mm;
    double m2 = 1.0;
    double extinction_efficiency = 1.0;  // Q: a grain's shadow is Q pi r^2
    double ambient_k = 293.15;           // the grains' entry and the gas's temperature
    bool enabled() const { return power_w > 0.0; }
};

struct Case {
    Nozzle nozzle;
    Powder powder;
    Process process;
    Domain domain;
    RunSettings run;
    Contact contact;
    Observe observe;
    Gas gas;
    Substrate substrate;
    Laser laser;
};

std::string to_string(SpeedModel m);
std::string to_string(DispersionDistribution d);
std::string to_string(InsertionTiming t);
std::string to_string(EngineKind e);
std::string to_string(GasModel m);
std::string to_string(DragLaw d);
std::string to_string(NozzleKind k);
std::string to_string(SizeDistributionKind k);
std::string to_string(SubstrateBehaviour b);
std::string to_string(LaserProfile p);

}  // namespace dedstream::model
