// The densest paper point's cost (issue 27 item 4): 2 L/min, 15 um grains,
// 50 g/min, no gas, one thread, as `dedstream run` runs it.
//
//   build/bench/densest_point [--grains N] [--repeats R] [--engine-only]
//                             [--lateral D] [--axial D] [--carrier L]
//                             [--radius UM] [--rate G_MIN]
//
// Runs the point R times (default 5) with the work plane, caustic and steady
// state (as the CLI does) and, alternating with those, with the engine alone
// (--engine-only: only the latter), and prints for each the median wall and
// CPU time, the fast engine's work per grain (events, cell crossings, pair
// predictions, grain steps) and the collided fractions, which must not change
// whatever the cells. --lateral and --axial set the cells' edges in grain
// diameters (default: the engine's choice for the stream), to try other shapes; under
// callgrind, run with --repeats 1 (docs/notes/2026-12-24-densest-point.md).
// --carrier sets the carrier gas in L/min (default 2; 4 is the default case),
// to check a change made for the densest point on a sparser stream; --radius
// (um, default 15) and --rate (g/min, default 50) likewise.
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/parallel.hpp"
#include "dedstream/engines/fast_engine.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/simulation.hpp"

using namespace dedstream;

namespace {

double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Timed {
    RunResult result;
    double wall_s = 0.0, cpu_s = 0.0;
};

Timed run(const model::Case& c, engines::Engine& engine, bool work_plane) {
    RunOptions o;
    o.keep_contacts = false;
    o.work_plane = work_plane;
    o.engine = &engine;
    const double cpu0 = cpu_seconds();
    Timed t;
    t.result = run_case(c, o);
    t.cpu_s = cpu_seconds() - cpu0;
    t.wall_s = t.result.wall_seconds;
    return t;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

void print_row(const char* label, const std::vector<Timed>& runs, std::int64_t grains) {
    std::vector<double> wall, cpu;
    for (const Timed& t : runs) {
        wall.push_back(t.wall_s);
        cpu.push_back(t.cpu_s);
    }
    const engines::RunStats& s = runs.front().result.stats;
    const engines::EngineWork& w = s.work;
    const double g = static_cast<double>(grains);
    auto per = [&](std::int64_t n) { return static_cast<double>(n) / g; };
    std::printf("%-22s %8.4f %8.4f %8.1f %8.1f %8.1f %8.1f %8.1f %8.4f %8.4f\n", label, median(wall), median(cpu),
                per(s.events), per(w.events[2]), per(w.crossings_lateral + w.crossings_axial), per(w.pair_predictions),
                per(s.grain_steps), runs.front().result.standoffs[0].fraction,
                runs.front().result.standoffs[1].fraction);
}

}  // namespace

int main(int argc, char** argv) {
    std::int64_t grains = 10000;
    int repeats = 5;
    bool engine_only = false;
    engines::FastEngineTuning tuning;
    double carrier_l_min = 2.0;
    double radius_um = 15.0, rate_g_min = 50.0;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--grains" && i + 1 < argc)
            grains = std::atoll(argv[++i]);
        else if (a == "--repeats" && i + 1 < argc)
            repeats = std::max(1, std::atoi(argv[++i]));
        else if (a == "--engine-only")
            engine_only = true;
        else if (a == "--lateral" && i + 1 < argc)
            tuning.lateral_edge_diameters = std::atof(argv[++i]);
        else if (a == "--axial" && i + 1 < argc)
            tuning.axial_edge_diameters = std::atof(argv[++i]);
        else if (a == "--carrier" && i + 1 < argc)
            carrier_l_min = std::atof(argv[++i]);
        else if (a == "--radius" && i + 1 < argc)
            radius_um = std::atof(argv[++i]);
        else if (a == "--rate" && i + 1 < argc)
            rate_g_min = std::atof(argv[++i]);
        else {
            std::fprintf(stderr,
                         "usage: densest_point [--grains N] [--repeats R] [--engine-only] [--lateral D] [--axial D] "
                         "[--carrier L] [--radius UM] [--rate G_MIN]\n");
            return 2;
        }
    }
    set_parallel_threads(1);
    model::Case c = model::default_case();  // 15 um, 50 g/min, no gas
    c.powder.grains = grains;
    c.process.carrier_gas_m3_s = carrier_l_min * units::litre_per_min;
    c.powder.radius_m = radius_um * units::um;
    c.process.deposition_rate_kg_s = rate_g_min * units::gram_per_min;
    c.run.engine = model::EngineKind::fast;
    engines::FastEngine engine(tuning);

    std::vector<Timed> full, alone;
    for (int k = 0; k < repeats; ++k) {  // alternating, so that a slow spell of the machine hits both
        if (!engine_only) full.push_back(run(c, engine, true));
        alone.push_back(run(c, engine, false));
    }
    const std::string cells = tuning.lateral_edge_diameters || tuning.axial_edge_diameters
                                  ? "cells " + std::to_string(tuning.lateral_edge_diameters.value_or(0.0)) + " x " +
                                        std::to_string(tuning.axial_edge_diameters.value_or(0.0)) +
                                        " diameters (0: the engine's choice)"
                                  : "the engine's cells (engines::ballistic_cell_edges_diameters)";
    std::printf("densest point: %g L/min, %g um, %g g/min, %lld grains, one thread, %s, median of %d\n", carrier_l_min,
                radius_um, rate_g_min, static_cast<long long>(grains), cells.c_str(), repeats);
    std::printf("%-22s %8s %8s %8s %8s %8s %8s %8s %8s %8s\n", "run", "wall s", "cpu s", "events", "touches", "walls",
                "pairs", "g-steps", "f13", "f20");
    std::printf("%-22s %8s %8s %8s %8s %8s %8s %8s\n", "", "", "", "/grain", "/grain", "/grain", "/grain", "/grain");
    if (!engine_only) print_row("as dedstream run", full, grains);
    print_row("engine alone", alone, grains);
    return 0;
}
