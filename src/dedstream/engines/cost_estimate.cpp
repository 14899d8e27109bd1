#include "dedstream/engines/cost_estimate.hpp"

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "dedstream/contact/contact_law.hpp"
#include "dedstream/core/constants.hpp"
#include "dedstream/core/input_error.hpp"
#include "dedstream/engines/engine.hpp"
#include "dedstream/engines/fast_engine.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/inflow/speed.hpp"
#include "dedstream/model/size_distribution.hpp"
#include "dedstream/observe/density_sampler.hpp"
#include "dedstream/observe/events.hpp"

namespace dedstream::engines {

namespace {

// Measured by bench/engine_compare on the project's 2-core machine (one core
// per run), rounded towards slower: 0.5-0.7 us per event, 1.8e8 grain-steps/s
// for the reference engine, ~1 us per step of the fast engine's small stepper.
constexpr double seconds_per_event = 1.0e-6;
constexpr double seconds_per_reference_grain_step = 1.0 / 1.5e8;
constexpr double seconds_per_fast_grain_step = 0.5e-6;
// A grain in the reference stepper: GrainStore, reference positions, its grid
// slot, its slot-map entry and ~10 neighbour pairs.
constexpr double reference_bytes_per_grain_in_flight = 512.0;
constexpr double queued_event_bytes_per_grain_in_flight = 320.0;  // ~10 predictions of 32 bytes
// With gas drag (gas.model other than "none"), measured by bench/gas_cost and
// `dedstream run` (one core, default case with the jets): the fast engine
// integrates every free path (112 us of CPU a grain for 10^6 grains), and the
// recorder walked them once more for the work plane's and the caustic's
// crossings (now found on the engine's own pieces as it hands them over:
// docs/notes/2026-12-25-drag-crossings-online.md): the whole run of 10^6 grains took 153-216 s
// of wall time on 2 cores (196-245 s of CPU; 349 s before that walk was
// one), between the two here. The reference engine evaluates
// the gas at every grain-step: 20x its no-gas cost a grain-step with the
// jets (5.8x with a uniform gas), taken for every flow.
constexpr double seconds_per_grain_under_drag = 1.8e-4;
constexpr double reference_grain_step_factor_under_drag = 20.0;
// A free path under drag holds up to 8 pieces of ~330 bytes (FastRun::path_pieces,
// motion::DragPath); every grain of the supply has a DragPath (~150 bytes).
constexpr double drag_path_bytes_per_grain_in_flight = 8.0 * 330.0;
constexpr double drag_path_bytes_per_grain = 150.0;
// The crossings the recorder keeps under drag (observe/trajectories.hpp): per
// grain, 8 bytes for each of the caustic's planes, 56 for each stand-off.
constexpr double kept_point_bytes = 8.0;
constexpr double kept_crossing_bytes = 56.0;
// A density sample: its position on the path, and its row of samples.csv.
constexpr double seconds_per_density_sample = 2e-7;
// k dt is exact, and k -> k dt monotonic, for integer k up to 2^53; keep a margin.
constexpr double max_grid_steps = 0x1p50;
// The fast engine's falling-frame coordinates round off by ~4 ulps of their
// largest term (g t^2 / 2 after a long insertion). Below a millionth of a
// grain diameter its cells never lose a grain (it failed at ~1e-3 in tests).
constexpr double max_frame_roundoff_diameters = 1e-6;
constexpr double frame_roundoff_ulps = 4.0;

std::string duration_text(double s) {
    if (s < 120.0) return fmt::format("{:.3g} s", s);
    if (s < 7200.0) return fmt::format("{:.3g} min", s / 60.0);
    if (s < 2.0 * 86400.0) return fmt::format("{:.3g} h", s / 3600.0);
    if (s < 2.0 * 365.0 * 86400.0) return fmt::format("{:.3g} days", s / 86400.0);
    return fmt::format("{:.3g} years", s / (365.0 * 86400.0));
}

std::string bytes_text(double b) {
    if (b < 1e6) return fmt::format("{:.3g} kB", b / 1e3);
    if (b < 1e9) return fmt::format("{:.3g} MB", b / 1e6);
    return fmt::format("{:.3g} GB", b / 1e9);
}

// The slowest undeflected flight from the top of the box to its bottom:
// L = v_z t + g t^2 / 2 with the outlets' axial speed.
double crossing_time_s(const model::Case& c, const inflow::LaunchSpeeds& speeds) {
    const double vz = speeds.slowest_m_s() * std::cos(inflow::max_inclination_rad(c.nozzle));
    const double length =
        c.domain.depth_m + inflow::inlet_margin_m(c.nozzle, model::SizeDistribution::of(c.powder).max_radius_m());
    const double g = standard_gravity_m_s2;
    return 2.0 * length / (vz + std::sqrt(vz * vz + 2.0 * g * length));
}

// The longest simulated time T at which 4 ulps of g T^2 / 2 + drift T + box
// stay within a millionth of a diameter: the root of a quadratic in T.
double precision_limit_s(const model::Case& c, const inflow::LaunchSpeeds& speeds) {
    const double allowed = max_frame_roundoff_diameters * 2.0 * model::SizeDistribution::of(c.powder).min_radius_m() /
                           (frame_roundoff_ulps * std::numeric_limits<double>::epsilon());
    const double drift = speeds.typical_m_s() * std::cos(c.nozzle.inclination_rad);
    const double extent = c.domain.depth_m + c.domain.half_width_m;
    const double room = std::max(allowed - extent, 0.0);
    const double a = 0.5 * standard_gravity_m_s2;
    return 2.0 * room / (drift + std::sqrt(drift * drift + 4.0 * a * room));
}

// Events per grain of the fast engine: entry, exit and a few touch predictions,
// plus crossings of its cells (without gas the engine's choice for the
// stream's density, FastEngine's ballistic_cell_edges_diameters, columns that
// span the domain across the axis: no sideways crossings; with gas, as
// calibrated against the runs with drag, 16 diameters across the axis and 2
// along it): a grain flies from its outlet across the axis, and gravity speeds
// it up against the cells' drift. (The base, 4, from counted runs of 2000
// grains of 15, 45 and 75 um: 9.9, 4.0 and 3.0 events a grain.)
// The cells are sized for the largest grain (a size distribution's r_max).
double fast_events_per_grain(const model::Case& c, const inflow::LaunchSpeeds& speeds, double crossing_s) {
    const double d = 2.0 * model::SizeDistribution::of(c.powder).max_radius_m();
    const double v = speeds.typical_m_s();
    const Vec3 cells = c.gas.model == model::GasModel::none
                           ? ballistic_cell_edges_diameters(
                                 stream_grains_per_diameter(inflow::insertion_rate_per_s(c.powder, c.process), d, v))
                           : Vec3{16.0, 16.0, 2.0};
    const double head =
        c.nozzle.kind == model::NozzleKind::annular ? c.nozzle.annulus_outer_m : c.nozzle.radial_offset_m;
    const double sideways = 2.0 * head + v * std::sin(c.process.dispersion_rad) * crossing_s;
    const double along = 0.5 * standard_gravity_m_s2 * crossing_s * crossing_s;
    return 4.0 + sideways / (cells.x * d) + along / (cells.z * d);  // sideways / infinity = 0 for columns
}

// The contacts of a run, from the streams crossing each other (the outlets'
// jets, or the ring's sectors, meet near the focus): a grain of jet a
// crossing jet b (width w, grains at n_b = N_b / (v A_b)) at the angle
// alpha_ab meets P = n_b sigma v_rel L / v = 4 N_b sigma / (pi v w cos(alpha/2))
// of its grains (v_rel = 2 v sin(alpha/2), path L = w / sin alpha, cross
// section sigma = pi <(r_i + r_j)^2> over the number distribution). Summed
// over the other jets and halved (two grains per contact). The jet's width
// at the focus is its outlet (the gap's radial width) plus the dispersion's
// spread over the way there (to the focus, or to the domain's depth when the
// focus lies beyond it, as for parallel outlets: 0 inclination); a ring is
// 360 jets of its radial width.
// Measured against counted runs (the CostEstimate tests): 0.75-1.05 of the
// contacts from 0.05 to 1.1 contacts per grain (discrete), 0.83 of the ring's
// 3.2 per grain.

double expected_contacts(const model::Case& c, const inflow::LaunchSpeeds& speeds, double grains) {
    const model::SizeDistribution sizes = model::SizeDistribution::of(c.powder);
    const double r1 = sizes.number_mean([](double r) { return r; });
    const double r2 = sizes.number_mean([](double r) { return r * r; });
    const double sigma = pi * (2.0 * r2 + 2.0 * r1 * r1);
    const double rate = inflow::insertion_rate_per_s(c.powder, c.process);
    const double v = speeds.typical_m_s();
    const double theta = c.nozzle.inclination_rad;
    const double path = std::min(inflow::focus_depth_m(c.nozzle), c.domain.depth_m) / std::max(std::cos(theta), 1e-3);
    const bool ring = c.nozzle.kind == model::NozzleKind::annular;
    const double exit_width =
        ring ? (c.nozzle.annulus_outer_m - c.nozzle.annulus_inner_m) * std::cos(theta) : c.nozzle.outlet_diameter_m;
    const double width = exit_width + path * std::tan(c.process.dispersion_rad);
    // The other jets, each with its share of the rate: sum of share / cos(alpha/2).
    const int jets = ring ? 360 : c.nozzle.outlets;
    double crossings = 0.0;
    for (int b = 1; b < jets; ++b) {
        const double phi = 2.0 * pi * b / jets;
        const double cos_alpha = std::cos(theta) * std::cos(theta) + std::sin(theta) * std::sin(theta) * std::cos(phi);
        crossings += (1.0 / jets) / std::cos(0.5 * std::acos(std::clamp(cos_alpha, -1.0, 1.0)));
    }
    const double per_grain = 4.0 * rate * sigma * crossings / (pi * v * width);
    return 0.5 * grains * per_grain;
}

// Steps a grain spends in one contact: the law's contact duration between
// two grains of the number-mean radius (a Hertz contact lasts longer at lower
// speeds, a linear one does not depend on it), at the relative speed of
// grains from opposite outlets, 2 v sin(theta), whose normal part is smaller
// in oblique impacts: a Hertz duration goes as v_n^(-1/5), whose mean over
// impact parameters (b^2 uniform) is that of v_n = 0.9^5 v_rel. Over the step.
double steps_per_contact(const model::Case& c, const inflow::LaunchSpeeds& speeds, double timestep_s) {
    const model::SizeDistribution sizes = model::SizeDistribution::of(c.powder);
    const double r = sizes.number_mean([](double x) { return x; });
    const double m = c.powder.density_kg_m3 * 4.0 / 3.0 * pi * r * r * r;
    const contact::ContactLaw law = contact::make_contact_law(c);
    const double v_rel = 2.0 * speeds.typical_m_s() * std::max(std::sin(c.nozzle.inclination_rad), 0.05);
    const double oblique = std::pow(0.9, 5.0);
    return law.contact_duration_s(contact::PairGrains{r, r, m, m}, oblique * v_rel) / timestep_s;
}

double memory_bytes(const model::Case& c, const RunDemand& d, const CostEstimate& e, bool keep_contacts) {
    const double G = static_cast<double>(d.grains);
    double bytes = G * static_cast<double>(c.domain.standoffs_m.size());  // collided flags
    bytes += e.contacts * (2.0 * sizeof(double) + (keep_contacts ? sizeof(observe::ContactRecord) : 0.0));
    if (d.listed) bytes += 2.0 * G * sizeof(inflow::InflowGrain);  // read, then held by the supply
    if (c.run.engine == model::EngineKind::fast) {
        const double buckets = static_cast<double>(std::bit_ceil(
            std::clamp<std::size_t>(static_cast<std::size_t>(4.0 * e.grains_in_flight), 1024, std::size_t{1} << 24)));
        bytes += G * static_cast<double>(FastEngine::bytes_per_grain()) + buckets * sizeof(std::int64_t) +
                 e.grains_in_flight * queued_event_bytes_per_grain_in_flight;
    } else {
        bytes += e.grains_in_flight * reference_bytes_per_grain_in_flight;
    }
    if (c.gas.model != model::GasModel::none) {
        if (c.run.engine == model::EngineKind::fast)
            bytes += G * drag_path_bytes_per_grain + e.grains_in_flight * drag_path_bytes_per_grain_in_flight;
        // The caustic's planes: at most one every observe.caustic_step_mm down to the domain's depth.
        const double step = c.observe.caustic_step_m;
        const double planes = step > 0.0 ? std::floor(c.domain.depth_m / step) : 0.0;
        bytes +=
            G * (planes * kept_point_bytes + static_cast<double>(c.domain.standoffs_m.size()) * kept_crossing_bytes);
    }
    return bytes;
}

}  // namespace

RunDemand demand_of_case(const model::Case& c) {
    RunDemand d;
    d.grains = c.powder.grains;
    const double rate = inflow::insertion_rate_per_s(c.powder, c.process);
    // Poisson gaps: the last entry lies within a few standard deviations of G / N_dot.
    const double G = static_cast<double>(c.powder.grains);
    const double spread = c.process.insertion == model::InsertionTiming::poisson ? 1.0 + 5.0 / std::sqrt(G) : 1.0;
    d.last_entry_s = G / rate * spread;
    d.origin = fmt::format(
        "powder.grains = {} entering at process.deposition_rate_g_min = {:.6g} ({:.4g} grains/s "
        "of r = {:.6g} um, rho = {:.6g} kg/m3)",
        c.powder.grains, c.process.deposition_rate_kg_s / units::gram_per_min, rate,
        model::SizeDistribution::of(c.powder).typical_radius_m() / units::um, c.powder.density_kg_m3);
    return d;
}

CostEstimate estimate_cost(const model::Case& c, const RunDemand& d, bool keep_contacts) {
    CostEstimate e;
    const double G = static_cast<double>(d.grains);
    const inflow::LaunchSpeeds speeds(c);
    e.timestep_s = contact::time_step_s(c);
    e.crossing_s = crossing_time_s(c, speeds);
    e.end_s = d.last_entry_s + e.crossing_s;
    e.grid_steps = e.end_s / e.timestep_s;
    const double rate = d.last_entry_s > 0.0 ? G / d.last_entry_s : std::numeric_limits<double>::infinity();
    e.grains_in_flight = std::min(G, rate * e.crossing_s + 1.0);
    e.contacts = expected_contacts(c, speeds, G);
    const double contact_grain_steps = e.contacts * 2.0 * (steps_per_contact(c, speeds, e.timestep_s) + 1.0);
    e.precision_limit_s = precision_limit_s(c, speeds);
    if (c.run.engine == model::EngineKind::fast) {
        // ... and one event per step of its contact stepper: contacts rarely overlap in time.
        e.events =
            G * fast_events_per_grain(c, speeds, e.crossing_s) + std::min(e.grid_steps, 0.5 * contact_grain_steps);
        e.grain_steps = contact_grain_steps;
        e.seconds = e.events * seconds_per_event + e.grain_steps * seconds_per_fast_grain_step;
        if (c.gas.model != model::GasModel::none) e.seconds += G * seconds_per_grain_under_drag;
    } else {
        e.grain_steps = G * (e.crossing_s / e.timestep_s) + contact_grain_steps;
        e.seconds = e.grain_steps * seconds_per_reference_grain_step *
                    (c.gas.model != model::GasModel::none ? reference_grain_step_factor_under_drag : 1.0);
    }
    // The Fig. 7 density samples, when asked for: every grain in flight at
    // every sampling time at most (those in the slice only, in fact), each
    // held in memory and written as a row of samples.csv.
    const auto& outputs = c.observe.outputs;
    if (std::find(outputs.begin(), outputs.end(), "density") != outputs.end()) {
        e.density_samples = std::floor(e.end_s / c.observe.density_interval_s) * e.grains_in_flight;
        e.seconds += e.density_samples * seconds_per_density_sample;
    }
    e.bytes = memory_bytes(c, d, e, keep_contacts) + e.density_samples * sizeof(observe::DensitySampler::Sample);
    return e;
}

MachineLimits this_machine() {
    MachineLimits m;
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    m.memory_bytes = pages > 0 && page > 0 ? 0.8 * static_cast<double>(pages) * static_cast<double>(page)
                                           : std::numeric_limits<double>::infinity();
    return m;
}

void require_feasible(const model::Case& c, const RunDemand& d, const CostEstimate& e, const MachineLimits& m) {
    const bool fast = c.run.engine == model::EngineKind::fast;
    // A refusal quotes the estimate: one that is not a number is a bug of the estimate, never the user's.
    for (const double x : {e.end_s, e.grid_steps, e.grains_in_flight, e.contacts, e.events, e.grain_steps,
                           e.density_samples, e.bytes, e.seconds, e.precision_limit_s})
        if (std::isnan(x)) throw std::logic_error("cost estimate: not a number for " + d.origin);
    if (!(e.grid_steps <= max_grid_steps))
        throw InputError(fmt::format(
            "cannot run {}: the run spans {:.4g} s of simulated time, {:.4g} steps of dt = {:.4g} s (allowed: at most "
            "2^50 = {:.4g} steps, beyond which the step grid t_k = k dt is no longer exact); use fewer grains or a "
            "higher rate",
            d.origin, e.end_s, e.grid_steps, e.timestep_s, max_grid_steps));
    if (fast && !(e.end_s <= e.precision_limit_s))
        throw InputError(fmt::format(
            "cannot run {} with run.engine = \"fast\": the run spans {:.4g} s of simulated time (allowed: at most "
            "{:.4g} s for grains of r = {:.6g} um: beyond it the round-off of the fast engine's falling-frame "
            "coordinates, which grow as g t^2 / 2, exceeds a millionth of a grain diameter); use fewer grains, a "
            "higher rate, or run.engine = \"reference\"",
            d.origin, e.end_s, e.precision_limit_s, model::SizeDistribution::of(c.powder).min_radius_m() / units::um));
    const double density_bytes = e.density_samples * sizeof(observe::DensitySampler::Sample);
    if (!(e.bytes <= m.memory_bytes) && density_bytes > 0.5 * e.bytes)
        throw InputError(fmt::format(
            "cannot run {} with observe.density_interval_us = {:.6g}: its density samples (observe.outputs "
            "\"density\", up to {:.3g}) need about {} of memory (allowed: at most {}, 80 % of this machine's); use a "
            "longer observe.density_interval_us or fewer grains",
            d.origin, c.observe.density_interval_s / units::us, e.density_samples, bytes_text(e.bytes),
            bytes_text(m.memory_bytes)));
    if (!(e.bytes <= m.memory_bytes))
        throw InputError(fmt::format(
            "cannot run {}: it needs about {} of memory (allowed: at most {}, 80 % of this machine's); use fewer "
            "grains{}",
            d.origin, bytes_text(e.bytes), bytes_text(m.memory_bytes), fast ? "" : " or a shorter insertion"));
    if (!(e.seconds <= m.max_seconds))
        throw InputError(fmt::format(
            "cannot run {} with run.engine = \"{}\": it would take about {} ({:.3g} {}; allowed: runs estimated at "
            "under {}); use fewer grains{}",
            d.origin, model::to_string(c.run.engine), duration_text(e.seconds),
            fast ? e.events + e.grain_steps : e.grain_steps, fast ? "events and grain-steps" : "grain-steps",
            duration_text(m.max_seconds),
            fast ? " or a larger run.timestep_factor" : ", a larger run.timestep_factor or run.engine = \"fast\""));
}

std::string describe(const CostEstimate& e) {
    return fmt::format("~{}, ~{} of memory", duration_text(e.seconds), bytes_text(e.bytes));
}

}  // namespace dedstream::engines
