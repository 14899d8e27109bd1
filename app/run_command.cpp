// dedstream run [CASE.toml] [--set KEY=VALUE]... [--out DIR] [--json] [--quiet] [--threads N]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "commands.hpp"
#include "dedstream/core/constants.hpp"
#include "dedstream/core/parallel.hpp"
#include "dedstream/engines/cost_estimate.hpp"
#include "dedstream/inflow/grain_supply.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/io/case_error.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/io/key_schema.hpp"
#include "dedstream/io/results.hpp"
#include "dedstream/io/run_directory.hpp"
#include "dedstream/io/run_request.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/model/size_distribution.hpp"
#include "dedstream/simulation.hpp"
#include "huge_page_restart.hpp"
#include "interrupt.hpp"
#include "mpi_slabs.hpp"
#include "mpi_sweep.hpp"
#include "number_options.hpp"
#include "progress_bar.hpp"

namespace dedstream::app {

namespace {

struct RunArgs {
    std::string case_file;
    std::vector<std::string> sets;
    std::string out_dir;
    bool out_given = false;  // --out "" is an error, not "no --out"
    bool json = false;
    bool quiet = false;
    bool write_inflow = false;
    bool vtk = false;
    std::vector<std::string> outputs;
    std::string inflow_file;
    std::string threads = "0";
};

// A measure as the summary line prints it: "d86 2.511 +- 0.021 mm".
// A measure as the summary line prints it: "d86 2.511 +- 0.021 mm"; one that
// does not exist is "d86 none" (never "nan"), and an error that does not, left out.
std::string printed(const observe::MeasureInfo& m, const observe::PlaneValues& v, const observe::PlaneValues& e) {
    auto number = [&](double x) {
        return m.digits > 0 ? fmt::format("{:.{}f}", x, m.digits) : fmt::format("{:.4g}", x);
    };
    const double x = observe::in_unit(v, m.id), dx = observe::in_unit(e, m.id);
    if (!std::isfinite(x)) return fmt::format("{} none", m.label);
    std::string out = fmt::format("{} {}", m.label, number(x));
    if (m.with_error && std::isfinite(dx)) out += fmt::format(" +- {}", number(dx));
    if (!m.unit.empty()) out += fmt::format(" {}", m.unit);
    return out;
}

void print_plane(const char* label, const observe::PlaneReport& p, const model::Case& c) {
    const observe::PlaneValues& v = p.measures.value;
    const observe::PlaneValues& e = p.measures.standard_error;
    if (p.measures.grains_crossing == 0) {
        fmt::print("  {}{:>4} mm: no grain crosses it{}\n", label, io::short_number(p.z_m / units::mm),
                   p.measures.undefined_reason.empty() || p.measures.undefined_reason == "no grain crosses the plane"
                       ? std::string()
                       : fmt::format(" ({})", p.measures.undefined_reason));
        return;
    }
    std::string line;
    for (const observe::MeasureInfo& m : observe::plane_measures)
        if (!m.label.empty()) line += (line.empty() ? "" : ", ") + printed(m, v, e);
    if (p.measures.peak_from_largest_bin)
        line += std::isfinite(p.measures.gauss_fit_r2)
                    ? fmt::format(" (poor fit: not a Gaussian spot, R2 {:.2f}; peak flux of the largest bin)",
                                  p.measures.gauss_fit_r2)
                    : std::string(" (no Gaussian fit: too few bins; peak flux of the largest bin)");
    fmt::print("  {}{:>4} mm: {}", label, io::short_number(p.z_m / units::mm), line);
    for (std::size_t k = 0; k < v.catchment.size(); ++k)
        fmt::print("{} eta({} mm) {:.3f}", k == 0 ? "\n      catchment:" : ",",
                   io::short_number(c.observe.melt_pool_diameters_m[k] / units::mm), v.catchment[k]);
    fmt::print("\n");
}

void print_work_plane(const RunResult& r) {
    const model::Case& c = r.case_;
    for (const auto& p : r.stream.work_plane) print_plane("work plane at ", p, c);
    const auto& caustic = r.stream.caustic;
    const observe::Waist& waist = caustic.waist;
    if (waist.outside_domain)
        fmt::print(
            "  caustic: no waist inside the domain (the smallest d86 is at its {} plane, z = {} mm; {} planes, "
            "every {} mm)\n",
            waist.plane == 0 ? "first" : "last", io::short_number(caustic.z_m[waist.plane] / units::mm),
            caustic.z_m.size(), io::short_number(c.observe.caustic_step_m / units::mm));
    else if (std::isfinite(waist.z_m))
        fmt::print("  caustic: waist at z = {:.2f} +- {:.2f} mm, d86 {:.3f} +- {:.3f} mm ({} planes, every {} mm)\n",
                   waist.z_m / units::mm, waist.z_standard_error_m / units::mm, waist.d86_m / units::mm,
                   waist.d86_standard_error_m / units::mm, caustic.z_m.size(),
                   io::short_number(c.observe.caustic_step_m / units::mm));
    const auto& s = r.stream.steady_state;
    if (s.grains == 0) {
        fmt::print(
            "  steady state: none: the batch's entries span {:.3g} ms, less than twice the longest flight "
            "({:.3g} ms); set run.steady_state_grains for a long enough batch\n",
            (s.window_end_s - s.window_begin_s + 2 * s.flight_time_s) * 1e3, s.flight_time_s * 1e3);
    } else {
        fmt::print("  steady state: {} grains entered in [{:.4g}, {:.4g}] ms\n", s.grains, s.window_begin_s * 1e3,
                   s.window_end_s * 1e3);
        for (std::size_t k = 0; k < s.collided_fraction.size(); ++k)
            fmt::print("    collided fraction within {:>4} mm: {:.4f} +- {:.4f}\n",
                       io::short_number(c.domain.standoffs_m[k] / units::mm), s.collided_fraction[k],
                       s.standard_error[k]);
        for (const auto& p : s.work_plane) print_plane("  work plane at ", p, c);
    }
    if (r.collision_effect)
        for (std::size_t k = 0; k < r.collision_effect->work_plane.size(); ++k) {
            const auto& d = r.collision_effect->work_plane[k];
            fmt::print("  collisions change, at {} mm: d86 by {:+.3f} +- {:.3f} mm, mass by {:+.4f} +- {:.4f}\n",
                       io::short_number(c.domain.standoffs_m[k] / units::mm), d.value.d86_m / units::mm,
                       d.standard_error.d86_m / units::mm, d.value.mass_fraction, d.standard_error.mass_fraction);
        }
}

// The work piece: where the powder went at it, and the rebounded grains' collisions.
void print_substrate(const RunResult& r) {
    if (!r.substrate) return;
    const observe::SubstrateReport& s = *r.substrate;
    fmt::print("  work piece at {} mm ({}): landed {:.4f}, caught {:.4f}, rebounded {:.4f} of the mass ({} impacts)\n",
               io::short_number(r.case_.substrate.standoff_m / units::mm),
               model::to_string(r.case_.substrate.behaviour), s.landed_mass_fraction, s.caught_mass_fraction,
               s.rebounded_mass_fraction, s.impacts);
    if (s.rebounded_contacts > 0)
        fmt::print("    contacts of rebounded grains: {}, median z {:.2f} mm\n", s.rebounded_contacts,
                   observe::quantile_m(s.rebounded_contact_z_m, 0.5) / units::mm);
    else
        fmt::print("    contacts of rebounded grains: 0\n");
}

// " ± SE" of the width at z when the image measured one in z's row (a caustic plane's), else nothing.
std::string width_error(const observe::CameraImage& image, double z_m) {
    for (const auto& w : image.width14)
        if (image.row_nearest(w.z_m) == image.row_nearest(z_m) && std::isfinite(w.width_se_m))
            return fmt::format(" ± {:.3f}", w.width_se_m / units::mm);
    return "";
}

// The camera's view: the stream's width at 14 % of each row's peak optical depth (± its jackknife standard
// error), at the stand-offs.
void print_camera(const RunResult& r) {
    if (!r.camera) return;
    const observe::CameraImage& image = *r.camera;
    std::string widths;
    for (double s : r.case_.domain.standoffs_m) {
        const double w = image.width14_m(s);  // NaN: no grain's shadow in that row (e.g. below a work piece)
        widths += fmt::format("{}{} at {} mm", widths.empty() ? "" : ", ",
                              std::isfinite(w) ? fmt::format("{:.3f}{} mm", w / units::mm, width_error(image, s))
                                               : "none (no shadow)",
                              io::short_number(s / units::mm));
    }
    const double peak =
        image.optical_depth.empty() ? 0.0 : *std::max_element(image.optical_depth.begin(), image.optical_depth.end());
    fmt::print("  camera: width14 {} (largest optical depth {:.3g}; {} grains over {:.4g} ms, {} mm pixels)\n", widths,
               peak, image.grains, image.window_s * 1e3, io::short_number(image.grid.pixel_m / units::mm));
}

// " ± SE" to `decimals` places when the jackknife gave an error, else nothing.
std::string plus_minus(double se, int decimals) {
    return std::isfinite(se) ? fmt::format(" ± {:.{}f}", se, decimals) : "";
}

// The laser: per stand-off, what reaches it and the grains' state there (± the jackknife's standard errors).
void print_laser(const RunResult& r) {
    if (!r.laser) return;
    const observe::LaserReport& l = *r.laser;
    const model::Laser& c = r.case_.laser;
    fmt::print("  laser {} W ({}, waist {} mm at z = {} mm, M2 {}): energy balance {:.2g}\n",
               io::short_number(c.power_w), model::to_string(c.profile),
               io::short_number(c.waist_diameter_m / units::mm), io::short_number(c.focus_z_m / units::mm),
               io::short_number(c.m2), l.energy_balance);
    for (const observe::LaserPlane& p : l.planes)
        fmt::print(
            "    at {:>4} mm: attenuation {:.4f}{} ({:.1f}{} W reach it), grains' T mean {:.0f}{} K, p10/p50/p90 "
            "{:.0f}/{:.0f}{}/{:.0f} K, melted {:.4f}{} of their mass\n",
            io::short_number(p.z_m / units::mm), p.attenuation, plus_minus(p.attenuation_se, 4), p.power_w,
            plus_minus(p.power_se_w, 1), p.temperature_k.mean, plus_minus(p.temperature_se_k.mean, 0),
            p.temperature_k.p10, p.temperature_k.p50, plus_minus(p.temperature_se_k.p50, 0), p.temperature_k.p90,
            p.melted_mass_fraction, plus_minus(p.melted_mass_fraction_se, 4));
}

// Every measure per size class: grains, collided fractions, rebound, d86.
void print_size_classes(const RunResult& r) {
    for (const SizeClassResult& k : r.size_classes) {
        std::string line = fmt::format("  class {:.3g}-{:.3g} um: {} grains ({:.1f} % of the mass)", k.d_lo_m * 1e6,
                                       k.d_hi_m * 1e6, k.grains, 100.0 * k.mass_fraction);
        for (const auto& s : k.standoffs)
            line += fmt::format(", collided within {} mm {:.4f} +- {:.4f}", io::short_number(s.standoff_m / units::mm),
                                s.fraction, s.standard_error);
        if (std::isfinite(k.mean_rebound_deg)) line += fmt::format(", mean rebound {:.2f} deg", k.mean_rebound_deg);
        for (const auto& p : k.work_plane)
            line += fmt::format(", d86 at {} mm {:.3f} mm", io::short_number(p.z_m / units::mm),
                                p.measures.value.d86_m / units::mm);
        fmt::print("{}\n", line);
    }
}

void print_human_summary(const RunResult& r) {
    const model::Case& c = r.case_;
    std::string dispersion = c.process.dispersion_name.empty()
                                 ? fmt::format("{} deg", io::short_number(c.process.dispersion_rad / units::deg))
                                 : fmt::format("{} ({} deg)", c.process.dispersion_name,
                                               io::short_number(c.process.dispersion_rad / units::deg));
    if (c.process.dispersion_distribution != model::DispersionDistribution::uniform_angle &&
        c.process.dispersion_rad > 0)
        dispersion += fmt::format(", {}", model::to_string(c.process.dispersion_distribution));
    fmt::print("dedstream run: {} engine, {} grains, seed {}, insertion {}, f = {} (dt = {:.3g} s)\n", r.engine,
               c.powder.grains, c.run.seed, model::to_string(c.process.insertion), c.run.timestep_factor,
               r.stats.timestep_s);
    const std::string outlets =
        c.nozzle.kind == model::NozzleKind::annular
            ? fmt::format("annular gap {} to {} mm", io::short_number(c.nozzle.annulus_inner_m / units::mm),
                          io::short_number(c.nozzle.annulus_outer_m / units::mm))
            : fmt::format("{} outlets", c.nozzle.outlets);
    const model::SizeDistribution sizes = model::SizeDistribution::of(c.powder);
    const std::string size =
        sizes.is_mono() ? fmt::format("r = {} um", io::short_number(c.powder.radius_m / units::um))
                        : fmt::format("d = {:.3g} to {:.3g} um ({}, volume D50 {:.3g} um)", 2e6 * sizes.min_radius_m(),
                                      2e6 * sizes.max_radius_m(), model::to_string(c.powder.size_distribution),
                                      sizes.volume_quantile_m(0.5) * 1e6);
    if (c.nozzle.kind == model::NozzleKind::annular) {
        // Its channels are parallel: the gap's edges cross the axis at r / tan(theta), a focus of finite length.
        const double t = std::tan(c.nozzle.inclination_rad);
        const bool own_preset = model::nozzle_preset(c.nozzle.preset) &&
                                model::nozzle_preset(c.nozzle.preset)->kind == model::NozzleKind::annular;
        fmt::print(
            "  nozzle {} ({} at {} deg, its channels crossing the axis from {:.2f} to {:.2f} mm), {} grains of "
            "{}\n",
            own_preset ? c.nozzle.preset : "annular", outlets, io::short_number(c.nozzle.inclination_rad / units::deg),
            c.nozzle.annulus_inner_m / t / units::mm, c.nozzle.annulus_outer_m / t / units::mm, c.powder.material,
            size);
    } else {
        fmt::print("  nozzle {} ({}, focus at {:.2f} mm), {} grains of {}\n", c.nozzle.preset, outlets,
                   inflow::focus_depth_m(c.nozzle) / units::mm, c.powder.material, size);
    }
    fmt::print("  carrier gas {} L/min -> grains at {:.2f} m/s ({}), {} g/min = {:.4g} grains/s, dispersion {}\n",
               io::short_number(c.process.carrier_gas_m3_s / units::litre_per_min), r.grain_speed_m_s,
               model::to_string(c.process.speed_model),
               io::short_number(c.process.deposition_rate_kg_s / units::gram_per_min), r.insertion_rate_per_s,
               dispersion);
    if (c.process.speed_model == model::SpeedModel::channel)
        fmt::print("    exit speeds from the {} mm channel: mean {:.3f} of the gas's {:.2f} m/s\n",
                   io::short_number(c.nozzle.channel_length_m / units::mm), r.mean_slip_ratio, r.carrier_gas_speed_m_s);
    if (r.coupling.mass_loading > one_way_coupling_limit || r.coupling.momentum_ratio > one_way_coupling_limit)
        fmt::print(
            "  coupling: the powder carries {:.3g} x the carrier gas's mass flow and {:.3g} x its momentum: the "
            "gas would be carried by the powder, which this one-way model leaves out\n",
            r.coupling.mass_loading, r.coupling.momentum_ratio);
    if (c.run.slab_grains > 0) {
        const auto& s = r.stream.steady_state;
        const std::int64_t slabs = (s.grains + c.run.slab_grains - 1) / c.run.slab_grains;
        fmt::print(
            "  time slabs: {} of {} measured grains each (the steady state's {}), each with {:.3g} ms of lead-in and "
            "lead-out; the measures below are the steady state's (no caustic)\n",
            slabs, c.run.slab_grains, s.grains, s.flight_time_s * 1e3);
    }
    for (const auto& s : r.standoffs)
        fmt::print("  collided fraction within {:>4} mm: {:.4f} +- {:.4f}  ({} grains)\n",
                   io::short_number(s.standoff_m / units::mm), s.fraction, s.standard_error, s.collided_grains);
    if (std::isfinite(r.mean_rebound_deg))
        fmt::print("  contacts: {}, mean rebound angle {:.2f} deg\n", r.contacts, r.mean_rebound_deg);
    else
        fmt::print("  contacts: 0\n");
    print_work_plane(r);
    print_size_classes(r);
    print_substrate(r);
    print_camera(r);
    print_laser(r);
    if (r.stats.events > 0)  // event-driven: steps only inside contacts, so count events
        fmt::print("  simulated {:.3f} ms in {:.2f} s ({} events, {:.3g} per grain; {} steps inside contacts)\n",
                   r.stats.simulated_s * 1e3, r.wall_seconds, r.stats.events,
                   static_cast<double>(r.stats.events) /
                       static_cast<double>(std::max<std::int64_t>(r.case_.powder.grains, 1)),
                   r.stats.steps);
    else
        fmt::print("  simulated {:.3f} ms in {:.2f} s ({} steps, {:.3g} grain-steps/s)\n", r.stats.simulated_s * 1e3,
                   r.wall_seconds, r.stats.steps, r.wall_seconds > 0 ? r.stats.grain_steps / r.wall_seconds : 0.0);
}

// "  wrote DIR: summary.json, case.toml, contacts.csv (N contacts), ...": the files of the run's outputs.
std::string wrote(const RunArgs& args, const RunResult& r) {
    std::string files = "summary.json, case.toml";
    if (r.case_.run.slab_grains > 0) return fmt::format("  wrote {}: {}", args.out_dir, files);  // time slabs: no more
    for (const std::string& name : r.case_.observe.outputs)
        for (const std::string& file : io::output_files(name)) {
            files += ", " + file;
            if (file == "contacts.csv") files += fmt::format(" ({} contacts)", r.contact_log.size());
            if (file == "inflow.csv") files += fmt::format(" ({} grains)", r.case_.powder.grains);
            if (file == "vtk") files += "/ (for ParaView: grains.pvd, contacts.vtp, flux_*.vti)";
        }
    if (r.laser && std::find(r.case_.observe.outputs.begin(), r.case_.observe.outputs.end(), "laser") !=
                       r.case_.observe.outputs.end())
        for (const observe::LaserPlane& p : r.laser->planes) files += fmt::format(", {}", io::laser_plane_file(p.z_m));
    return fmt::format("  wrote {}: {}", args.out_dir, files);
}

int run_interruptible(const RunArgs& args, const std::vector<std::filesystem::path>& created);

// Ctrl-C of a run: the engine's progress reports and the steps of writing --out look for it, and the run
// ends there, with nothing of it written (exit 130).
struct RunInterrupted {};
class StopOnInterrupt final : public engines::ProgressSink {
public:
    explicit StopOnInterrupt(engines::ProgressSink* bar) : bar_(bar) {}
    void update(double fraction, double simulated_s) override {
        check();
        if (bar_) bar_->update(fraction, simulated_s);
    }
    static void check() {
        if (interrupt_flag().load()) throw RunInterrupted{};
    }

private:
    engines::ProgressSink* bar_;
};

// The directories `run --out DIR` will create: DIR and those of its parents that do not exist yet, innermost
// first (empty if DIR exists).
std::vector<std::filesystem::path> directories_to_create(const std::string& dir) {
    std::vector<std::filesystem::path> out;
    std::error_code ec;
    for (std::filesystem::path p = std::filesystem::absolute(dir, ec); !ec && !p.empty(); p = p.parent_path()) {
        if (std::filesystem::exists(p, ec) || p == p.parent_path()) break;
        out.push_back(p);
    }
    return out;
}

int run(const RunArgs& args) {
    const InterruptGuard guard("\ndedstream: stopping (Ctrl-C again to quit now)\n");
    const std::vector<std::filesystem::path> created =
        args.out_given ? directories_to_create(args.out_dir) : std::vector<std::filesystem::path>{};
    try {
        return run_interruptible(args, created);
    } catch (const RunInterrupted&) {
        // The run's files are gone (write_run_directory takes back what it wrote); so go the directories it
        // made, each only while empty (what else is in them is not the run's).
        for (const std::filesystem::path& d : created) {
            std::error_code ec;
            if (!std::filesystem::remove(d, ec)) break;
        }
        fmt::print(stderr, "dedstream: interrupted: nothing written\n");
        return 130;
    }
}

int run_interruptible(const RunArgs& args, const std::vector<std::filesystem::path>& created) {
    const auto threads =
        integer_option("--threads", args.threads, 0, 1024, "an integer from 0 to 1024; 0 for all cores");
    if (threads > 0) set_parallel_threads(static_cast<int>(threads));
    io::RunRequest request;
    request.case_file = args.case_file;
    request.sets = args.sets;
    // --output NAME, --write-inflow and --vtk add to the case's observe.outputs.
    request.outputs = args.outputs;
    if (args.write_inflow) request.outputs.push_back("inflow");
    if (args.vtk) request.outputs.push_back("vtk");
    if (args.out_given) request.out = args.out_dir;
    // Without a directory to write them in, these would be computed and silently dropped.
    if (!args.out_given && (args.write_inflow || args.vtk || !args.outputs.empty()))
        throw io::CaseError(fmt::format("{} needs --out DIR (allowed: with --out, the directory to write it in)",
                                        args.vtk ? "--vtk" : (args.write_inflow ? "--write-inflow" : "--output")));
    request.inflow_file = args.inflow_file;
    const io::PreparedRun prepared = io::prepare_run(request);  // refuses what cannot run before any work
    restart_on_huge_pages_if_large(prepared.estimate.seconds, args.quiet, created);  // before any output
    for (const std::string& w : prepared.warnings) fmt::print(stderr, "dedstream run: warning: {}\n", w);
    StopOnInterrupt::check();
    const engines::CostEstimate& estimate = prepared.estimate;
    if (!args.quiet && (estimate.seconds > 10.0 || estimate.bytes > 1e9))
        fmt::print(stderr, "dedstream run: {} grains, {} engine: estimated {} (bench/engine_compare's speed)\n",
                   prepared.demand.grains, model::to_string(prepared.case_.run.engine), engines::describe(estimate));
    ProgressBar bar(!args.quiet);
    StopOnInterrupt stop(args.quiet ? nullptr : &bar);
    RunOptions options;
    options.keep_contacts = prepared.keep_contacts;
    options.progress = &stop;
    std::optional<RunResult> result;
    try {
        if (mpi_launched_ranks() > 1) {
            // Under mpirun the ranks share the time slabs; rank 0 alone prints and writes.
            const model::Case& c = prepared.case_;
            if (c.run.slab_grains <= 0)
                throw io::CaseError(
                    "dedstream run under mpirun needs run.slab_grains > 0 (allowed: time slabs, which the ranks "
                    "share; without them every rank would run the same serial run)");
            std::string no_mpi;
            if (!mpi_available(no_mpi)) throw io::CaseError(fmt::format("dedstream run under mpirun: {}", no_mpi));
            if (prepared.listed) throw io::CaseError("--inflow under mpirun (allowed: one serial run, without mpirun)");
            const std::filesystem::path store_dir = std::filesystem::path(args.out_dir) / "slabs";
            MpiSlabOutcome m = run_mpi_slabs(c, threads > 0 ? static_cast<int>(threads) : 1, options.progress,
                                             args.out_given ? &store_dir : nullptr, io::slab_store_key(c));
            if (m.rank != 0) return 0;
            result = std::move(m.result);
            if (args.out_given) {
                io::write_run_directory(args.out_dir, io::FinishedRun{*result, nullptr}, {});
                std::filesystem::remove_all(store_dir);
            }
        } else {
            result = io::execute(prepared, options);
        }
        StopOnInterrupt::check();  // after the run without --out: nothing printed either
    } catch (const RunInterrupted&) {
        bar.finish();
        throw;
    }
    const RunResult& r = *result;
    bar.finish();  // the summary starts on a line of its own
    if (args.json)
        std::cout << io::summary_json(r).dump() << std::endl;
    else
        print_human_summary(r);
    // The camera's picture is drawn by the figures layer from camera_side.csv;
    // without Python the run still has the image's numbers.
    std::string drawn;
    if (args.out_given && r.camera) {
        std::error_code ec;
        std::filesystem::remove(std::filesystem::path(args.out_dir) / "camera_side.png", ec);  // not an older run's
        if (draw_run_figures(args.out_dir, "camera") == 0)
            drawn = ", camera_side.png (and .svg)";
        else
            fmt::print(stderr,
                       "dedstream run: warning: camera_side.png not drawn (it needs python3 with matplotlib); "
                       "camera_side.csv holds the image, `dedstream plot {}` draws it\n",
                       args.out_dir);
    }
    // Say what --out holds (stdout carries only the JSON object with --json).
    if (args.out_given && !(args.json && args.quiet))
        fmt::print(args.json ? stderr : stdout, "{}{}\n", wrote(args, r), drawn);
    return 0;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
    auto args = std::make_shared<RunArgs>();
    CLI::App* cmd = app.add_subcommand("run", "Run one case (the built-in default case without CASE)");
    cmd->add_option("case", args->case_file, "Case file (TOML)");
    cmd->add_option("--set", args->sets, "Override a case key: section.key=VALUE (VALUE is TOML)")
        ->type_name("KEY=VALUE")
        ->allow_extra_args(false);
    CLI::Option* out = cmd->add_option("--out", args->out_dir,
                                       "Write summary.json, case.toml and the outputs (observe.outputs) into DIR")
                           ->type_name("DIR");
    cmd->add_flag("--json", args->json, "Print one JSON object on stdout");
    cmd->add_flag("--quiet", args->quiet, "No progress bar");
    cmd->add_flag("--write-inflow", args->write_inflow, "Also write DIR/inflow.csv (every grain's entry)");
    cmd->add_option("--output", args->outputs,
                    fmt::format("Also write an output into DIR (as observe.outputs): {}",
                                fmt::join(io::output_names(), ", ")))
        ->type_name("NAME");
    cmd->add_flag("--vtk", args->vtk, "Also write DIR/vtk/ for ParaView (--output vtk)");
    cmd->add_option("--threads", args->threads,
                    "Threads for the time slabs (run.slab_grains) or else the loops over grains after the run (the "
                    "engine is serial), 0 to 1024 (default 0: OMP_NUM_THREADS, else all cores; under mpirun 1 per "
                    "rank); results do not depend on it")
        ->type_name("N");
    cmd->add_option("--inflow", args->inflow_file, "Replay the grains of an inflow.csv instead of the case's inflow")
        ->type_name("FILE");
    cmd->callback([args, out, &exit_code] {
        args->out_given = out->count() > 0;
        exit_code = run(*args);
    });
}

void add_measures_command(CLI::App& app, int& exit_code) {
    CLI::App* cmd =
        app.add_subcommand("measures", "List the work-plane measures of summary.json, their units and meaning");
    auto markdown = std::make_shared<bool>(false), json = std::make_shared<bool>(false);
    cmd->add_flag("--markdown", *markdown, "As Markdown (docs/reference/measures.md)");
    cmd->add_flag("--json", *json, "As a JSON array");
    cmd->callback([&exit_code, markdown, json] {
        if (*markdown && *json)
            throw io::CaseError("measures: --markdown and --json are both given (allowed: one of them)");
        if (*markdown)
            fmt::print("{}", io::measures_markdown());
        else if (*json)
            fmt::print("{}\n", io::measures_json().dump(2));
        else
            for (const auto& m : io::measures_json())
                fmt::print("{:<22} {:<8} {}\n", m["name"].get<std::string>(), m["unit"].get<std::string>(),
                           m["description"].get<std::string>());
        exit_code = 0;
    });
}

void add_keys_command(CLI::App& app, int& exit_code) {
    CLI::App* cmd = app.add_subcommand("keys", "List every case key, its unit and allowed values, and its default");
    auto markdown = std::make_shared<bool>(false), json = std::make_shared<bool>(false);
    cmd->add_flag("--markdown", *markdown, "The key reference as Markdown (docs/reference/keys.md)");
    cmd->add_flag("--json", *json, "Every key's declaration as a JSON array");
    cmd->callback([&exit_code, markdown, json] {
        if (*markdown && *json)
            throw io::CaseError("keys: --markdown and --json are both given (allowed: one of them)");
        if (*markdown)
            fmt::print("{}", io::keys_markdown());
        else if (*json)
            fmt::print("{}", io::keys_json());
        else {
            const model::Case defaults = model::default_case();
            for (const io::KeyDecl& k : io::key_schema()) {
                const std::string applies = k.scope.always() ? "" : fmt::format("; applies {}", k.scope.text);
                fmt::print("{:<32} default {:<20} {}{}{}{}\n", k.name, k.current(defaults), k.description,
                           k.description.empty() ? "" : "; allowed: ", k.allowed, applies);
            }
        }
        exit_code = 0;
    });
}

}  // namespace dedstream::app
