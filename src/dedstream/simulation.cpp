#include "dedstream/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include "dedstream/core/helper_thread.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/inflow/resolved_stream.hpp"
#include "dedstream/inflow/steady_state.hpp"
#include "dedstream/model/size_distribution.hpp"
#include "dedstream/motion/flight_law.hpp"
#include "dedstream/observe/axial_optical_depth.hpp"
#include "dedstream/observe/laser_report.hpp"
#include "dedstream/observe/measurements.hpp"
#include "dedstream/observe/size_classes.hpp"
#include "dedstream/observe/stream_report.hpp"
#include "dedstream/observe/substrate_report.hpp"
#include "dedstream/observe/trajectories.hpp"
#include "dedstream/slabs.hpp"

namespace dedstream {

std::vector<double> caustic_planes_m(const model::Case& c, double spawn_height_m) {
    // From the first plane below the outlet discs (a plane through a tilted
    // disc would see only the grains spawned above it) to the domain depth.
    const double step = c.observe.caustic_step_m;
    if (!(step > 0.0)) return {};  // no caustic
    std::vector<double> planes;
    for (auto k = static_cast<std::int64_t>(std::floor(spawn_height_m / step)) + 1;; ++k) {
        const double z = static_cast<double>(k) * step;
        if (z > c.domain.depth_m * (1.0 + 1e-12)) break;
        planes.push_back(std::min(z, c.domain.depth_m));
    }
    return planes;
}

std::vector<double> caustic_planes_m(const model::Case& c) {
    return caustic_planes_m(c, inflow::spawn_height_m(c.nozzle));
}

namespace {

observe::StreamReportSettings report_settings(const model::Case& c, const inflow::ResolvedStream& stream,
                                              bool keep_crossings, bool keep_influence) {
    observe::StreamReportSettings s;
    s.standoffs_m = c.domain.standoffs_m;
    s.caustic_planes_m = caustic_planes_m(c, stream.spawn_height_m);
    s.work_plane.melt_pool_diameters_m = c.observe.melt_pool_diameters_m;
    s.work_plane.profile_bin_m = c.observe.profile_bin_m;
    s.work_plane.insertion_rate_per_s = stream.insertion_rate_per_s;
    s.work_plane.keep_influence = keep_influence;
    s.flight_time_s = stream.flight_time_s;
    s.density_kg_m3 = c.powder.density_kg_m3;
    s.keep_crossings = keep_crossings;
    s.split_by_collision = c.observe.split_by_collision;
    s.seed = c.run.seed;
    return s;
}

std::vector<observe::PairedDifference> paired(const std::vector<observe::PlaneReport>& with,
                                              const std::vector<observe::PlaneReport>& without) {
    std::vector<observe::PairedDifference> out;
    for (std::size_t k = 0; k < with.size() && k < without.size(); ++k)
        out.push_back(observe::paired_difference(with[k].measures, without[k].measures));
    return out;
}

RunResult run_resolved(const model::Case& c, const inflow::ResolvedStream& stream, const RunOptions& options);

// The same inflow without contacts, for the collision effect: the twin's
// case differs in contacts and outputs alone, so it reads the same stream.
RunResult::CollisionEffect collision_effect(const model::Case& c, const inflow::ResolvedStream& stream,
                                            const RunResult& with, const inflow::GrainSupply& supply,
                                            const RunOptions& options) {
    model::Case twin = c;
    twin.contact.enabled = false;
    twin.observe.collision_effect = false;
    std::erase(twin.observe.outputs, std::string("camera"));  // its image would be thrown away
    std::unique_ptr<inflow::GrainSupply> again = supply.restart();
    RunOptions o;
    o.keep_contacts = false;
    o.supply = again.get();
    o.keep_influence = true;
    o.engine = options.engine;
    RunResult::CollisionEffect e;
    e.without_contacts = run_resolved(twin, stream, o).stream;
    e.work_plane = paired(with.stream.work_plane, e.without_contacts.work_plane);
    e.steady_state = paired(with.stream.steady_state.work_plane, e.without_contacts.steady_state.work_plane);
    return e;
}

}  // namespace

namespace {

// The size classes' edges: observe.size_classes_um, or the powder's D10, D50,
// D90; none for a mono powder.
std::vector<double> size_class_edges_m(const model::Case& c) {
    const model::SizeDistribution sizes = model::SizeDistribution::of(c.powder);
    if (sizes.is_mono()) return {};
    return c.observe.size_class_edges_m.empty() ? sizes.default_class_edges_m() : c.observe.size_class_edges_m;
}

// The grains' launch speeds against the carrier gas's, and the coupling
// ratios at the outlets: powder over carrier-gas mass flow, and momentum flux
// (the powder's mass-weighted mean speed). A mono powder's grains all leave
// at one speed; a distribution's are summed by the size classes' tally.
void launch_speeds(const model::Case& c, const inflow::LaunchSpeeds& speeds, const observe::SizeClassTally* tally,
                   RunResult& r) {
    const double v_gas = speeds.carrier_gas_m_s();
    double mean_speed = speeds.of_radius_m_s(c.powder.radius_m), mass_mean_speed = mean_speed;
    if (tally) {
        double n = 0, speed = 0, cubed = 0, cubed_speed = 0;
        for (std::size_t k = 0; k < tally->classes(); ++k) {
            n += static_cast<double>(tally->grains(k));
            speed += tally->speed_sum_m_s(k);
            cubed += tally->cubed_diameters_m3(k);
            cubed_speed += tally->cubed_speed_sum(k);
        }
        mean_speed = n > 0 ? speed / n : std::numeric_limits<double>::quiet_NaN();
        mass_mean_speed = cubed > 0 ? cubed_speed / cubed : std::numeric_limits<double>::quiet_NaN();
    }
    r.carrier_gas_speed_m_s = v_gas;
    r.mean_slip_ratio = mean_speed / v_gas;
    const double gas_mass_flow = c.gas.density_kg_m3 * c.process.carrier_gas_m3_s;
    r.coupling.mass_loading = c.process.deposition_rate_kg_s / gas_mass_flow;
    r.coupling.momentum_ratio = c.process.deposition_rate_kg_s * mass_mean_speed / (gas_mass_flow * v_gas);
}

std::vector<SizeClassResult> size_class_results(const model::Case& c, double carrier_gas_m_s,
                                                const observe::SizeClassTally& tally,
                                                const observe::CollidedFraction& fractions) {
    const model::SizeDistribution sizes = model::SizeDistribution::of(c.powder);
    double all_cubed = 0.0;
    std::int64_t all = 0;
    for (std::size_t k = 0; k < tally.classes(); ++k) {
        all_cubed += tally.cubed_diameters_m3(k);
        all += tally.grains(k);
    }
    std::vector<SizeClassResult> out;
    const auto& edges = tally.edges_m();
    for (std::size_t k = 0; k < tally.classes(); ++k) {
        SizeClassResult r;
        r.d_lo_m = k == 0 ? 2.0 * sizes.min_radius_m() : edges[k - 1];
        r.d_hi_m = k == edges.size() ? 2.0 * sizes.max_radius_m() : edges[k];
        r.grains = tally.grains(k);
        const double n = static_cast<double>(r.grains);
        r.number_fraction = all > 0 ? n / static_cast<double>(all) : 0.0;
        r.mass_fraction = all_cubed > 0 ? tally.cubed_diameters_m3(k) / all_cubed : 0.0;
        for (std::size_t s = 0; s < c.domain.standoffs_m.size(); ++s) {
            StandoffResult one;
            one.standoff_m = c.domain.standoffs_m[s];
            for (std::int64_t g = 0; g < fractions.total_grains(); ++g)
                if (tally.class_of_grain(g) == static_cast<int>(k) && fractions.collided(s, g)) ++one.collided_grains;
            one.fraction =
                r.grains > 0 ? static_cast<double>(one.collided_grains) / n : std::numeric_limits<double>::quiet_NaN();
            one.standard_error = r.grains > 0 ? std::sqrt(2.0 * one.fraction * (1.0 - one.fraction) / n)
                                              : std::numeric_limits<double>::quiet_NaN();
            r.standoffs.push_back(one);
        }
        r.mean_rebound_deg = tally.mean_rebound_deg(k);
        r.rebounds = tally.rebounds(k);
        r.mean_slip_ratio =
            r.grains > 0 ? tally.speed_sum_m_s(k) / (n * carrier_gas_m_s) : std::numeric_limits<double>::quiet_NaN();
        out.push_back(r);
    }
    return out;
}

}  // namespace

double detail::mean_standard_error(const std::vector<double>& values, std::int64_t samples) {
    if (values.size() < 2 || samples < 2) return std::numeric_limits<double>::quiet_NaN();
    double mean = 0.0;
    for (double v : values) mean += v;
    mean /= static_cast<double>(values.size());
    double squares = 0.0;
    for (double v : values) squares += (v - mean) * (v - mean);
    const double sd = std::sqrt(squares / static_cast<double>(values.size() - 1));
    return sd / std::sqrt(static_cast<double>(samples));
}

namespace {

// The camera's image of a run: the steady-state window's grains when it has
// any (a stream that never stops), else all; T = their count / N_dot, with
// N_dot the case's insertion rate, or a supplied inflow's own, (G - 1) / the
// span of its entry times.
observe::CameraImage camera_image(const model::Case& c, const inflow::ResolvedStream& stream,
                                  const observe::FlightRecorder& flights, bool supplied) {
    const std::int64_t entered = flights.grains_entered();
    double first = std::numeric_limits<double>::infinity(), last = -first;
    for (std::int64_t g = 0; g < flights.grains(); ++g) {
        if (!flights.entered(g)) continue;
        first = std::min(first, flights.entry_time_s(g));
        last = std::max(last, flights.entry_time_s(g));
    }
    const double rate = supplied ? (entered > 1 && last > first ? static_cast<double>(entered - 1) / (last - first)
                                                                : std::numeric_limits<double>::quiet_NaN())
                                 : stream.insertion_rate_per_s;
    const inflow::SteadyWindow window = inflow::steady_state_window(stream.flight_time_s, first, last);
    std::vector<std::int64_t> imaged, all;
    for (std::int64_t g = 0; g < flights.grains(); ++g) {
        if (!flights.entered(g)) continue;
        all.push_back(g);
        if (window.contains(flights.entry_time_s(g))) imaged.push_back(g);
    }
    if (imaged.empty()) imaged = all;
    std::sort(imaged.begin(), imaged.end());
    const double window_s = static_cast<double>(imaged.size()) / rate;
    return observe::render_camera(flights, observe::camera_grid_of(c), c.observe.camera_extinction,
                                  std::isfinite(window_s) ? window_s : 0.0, imaged,
                                  caustic_planes_m(c, stream.spawn_height_m));
}

}  // namespace

RunResult run_case(const model::Case& c, const RunOptions& options) {
    if (c.run.slab_grains > 0) return run_in_slabs(c, options);
    return run_resolved(c, inflow::ResolvedStream(c), options);
}

namespace {

// One serial run of c, reading its derived quantities from `stream`.
RunResult run_resolved(const model::Case& c, const inflow::ResolvedStream& stream, const RunOptions& options) {
    observe::ObserverList observers;
    observe::ContactLog log;
    inflow::SourceSupply own_supply(c, stream);
    inflow::GrainSupply& supply = options.supply ? *options.supply : own_supply;
    const std::int64_t grains = supply.total();
    observe::CollidedFraction fractions(c.domain.standoffs_m, grains);
    observe::ReboundAngles rebounds;
    observe::SizeClassTally classes(size_class_edges_m(c), grains);
    const bool by_class = !classes.edges_m().empty();
    if (by_class) observers.add(classes);
    std::vector<double> watched = caustic_planes_m(c, stream.spawn_height_m);
    watched.insert(watched.end(), c.domain.standoffs_m.begin(), c.domain.standoffs_m.end());
    observe::TrajectoryRecorder paths(stream.law, grains, watched, stream.drag, c.domain.standoffs_m);
    observers.add(fractions);
    observers.add(rebounds);
    if (options.work_plane) observers.add(paths);
    if (options.keep_contacts) observers.add(log);
    observe::SubstrateMeasure substrate(c.powder.density_kg_m3);
    if (c.substrate.enabled()) observers.add(substrate);
    const bool with_camera =
        std::find(c.observe.outputs.begin(), c.observe.outputs.end(), "camera") != c.observe.outputs.end();
    // The camera and the laser integrate over the free flights after the run: one recorder keeps them for both.
    observe::FlightRecorder flights(stream.law, stream.drag);
    if (with_camera || c.laser.enabled()) observers.add(flights);
    for (observe::Observer* o : options.observers) observers.add(*o);

    std::unique_ptr<engines::Engine> own_engine = options.engine ? nullptr : engines::make_engine(c.run.engine);
    engines::Engine* engine = options.engine ? options.engine : own_engine.get();
    const auto start = std::chrono::steady_clock::now();
    // The report shares its loops with the helper: started during the run, nudged awake at its end.
    const bool report_shared =
        options.work_plane && static_cast<std::size_t>(grains) >= observe::shared_report_min_grains;
    if (report_shared) detail::start_helper();
    RunResult r;
    r.stats = engine->run(c, stream, supply, observers, options.progress);
    if (report_shared) detail::nudge_helper();

    r.case_ = c;
    r.engine = engine->name();
    const double G = static_cast<double>(grains);
    r.case_.powder.grains = grains;
    for (std::size_t s = 0; s < c.domain.standoffs_m.size(); ++s) {
        StandoffResult out;
        out.standoff_m = c.domain.standoffs_m[s];
        out.collided_grains = fractions.collided_grains(s);
        out.fraction = fractions.fraction(s);
        out.standard_error = std::sqrt(2.0 * out.fraction * (1.0 - out.fraction) / G);
        r.standoffs.push_back(out);
    }
    r.contacts = rebounds.count() / 2;
    r.mean_rebound_deg = rebounds.mean_deg();
    r.rebound_standard_error_deg = detail::mean_standard_error(rebounds.angles_deg(), r.contacts);
    r.grain_speed_m_s = stream.speeds.typical_m_s();
    r.insertion_rate_per_s = stream.insertion_rate_per_s;
    r.contacts_ended_by_exit = rebounds.ended_by_exit();
    r.contact_log = log.take();
    if (by_class) r.size_classes = size_class_results(c, stream.speeds.carrier_gas_m_s(), classes, fractions);
    launch_speeds(c, stream.speeds, by_class ? &classes : nullptr, r);
    if (c.substrate.enabled()) r.substrate = substrate.report();
    flights.finish();
    if (with_camera) r.camera = camera_image(c, stream, flights, options.supply != nullptr);
    if (c.laser.enabled()) {
        observe::AxialOpticalDepth beam_depth(observe::laser_depth_settings(c, stream.speeds.typical_m_s()), flights);
        beam_depth.finish(G / r.insertion_rate_per_s);
        r.laser = observe::make_laser_report(c, beam_depth, stream.drag, by_class ? &classes.grain_classes() : nullptr,
                                             by_class ? classes.classes() : 0);
    }
    if (!options.work_plane) {
        r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return r;
    }
    paths.finish();
    const bool twin = c.observe.collision_effect && c.contact.enabled;
    observe::StreamReportSettings settings =
        report_settings(c, stream, options.keep_crossings, twin || options.keep_influence);
    if (by_class) {
        settings.grain_class = &classes.grain_classes();
        settings.classes = classes.classes();
    }
    std::vector<observe::Landing> landings;
    if (c.substrate.enabled()) {
        landings = substrate.first_landings();
        settings.wall_landings = &landings;
        settings.wall_z_m = c.substrate.standoff_m;
    }
    r.stream = observe::make_stream_report(paths, fractions, settings);
    for (std::size_t k = 0; k < r.size_classes.size() && k < r.stream.class_work_plane.size(); ++k)
        r.size_classes[k].work_plane = r.stream.class_work_plane[k];
    if (twin) r.collision_effect = collision_effect(c, stream, r, supply, options);
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
}

}  // namespace

}  // namespace dedstream
