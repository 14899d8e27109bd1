// The cost of gas drag, measured: the fast engine with gas.model none,
// jets and uniform at the densest paper point and the default case, the
// reference engine with the same gas on fewer grains (its cost per grain
// scaled up), and a long run with the jets.
//
//   build/bench/gas_cost [--grains N] [--reference-grains M] [--long-grains L] [--long-point densest|default]
//                        [--only densest|default] [--gas none,jets,uniform] [--repeats R] [--work-plane]
//                        [--report-grains K] [--work] [--integrator dopri5|dop853] [--jets-table-um H]
//
// Part 1: per case and gas, the fast engine's CPU time (user + sys of the
// process over the run, median of R = 3: on a shared machine wall time
// measures the neighbours), its wall time, events per grain, the collided
// fractions, the ratio to the same case without gas, and the reference
// engine's CPU time on M grains scaled to N (its cost is linear in the
// grains: every grain is stepped every step; M = 0 skips it) with the
// speed-up. Part 2: one case with the jets at L grains (default 10^6, the
// default case): CPU and wall time, microseconds per grain and the process's
// peak resident memory. Engines alone unless --work-plane (then the work
// plane, caustic and steady state are measured too, as `dedstream run` does).
// Part 3: the default case with the jets at K grains (default 20 000; 0
// skips it), engine alone and with the work plane, caustic and steady state,
// the latter on one thread and on all (the recorder's walk of every path
// after the run is the one parallel loop): wall and CPU time, and the
// observers' share (with minus without), median of R. --work adds, after
// Part 1, what the fast engine did per grain in each run (engines::EngineWork:
// events by kind, cell crossings, pair predictions and how they were settled,
// paths planned and renewed, pieces integrated): where the time goes, counted.
// --integrator and --jets-table-um set gas.integrator and gas.jets_table_um in
// every case run (the variants of docs/notes/2026-12-24-integrators.md).
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/parallel.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/simulation.hpp"

using namespace dedstream;

namespace {

model::Integrator integrator = model::Integrator::dopri5;
double jets_table_m = 0.0;

struct Point {
    const char* key;
    const char* label;
    double gas_l_min;
};

model::Case make_case(const Point& p, model::GasModel gas, std::int64_t grains, model::EngineKind engine) {
    model::Case c = model::default_case();  // 15 um, 50 g/min
    c.powder.grains = grains;
    c.process.carrier_gas_m3_s = p.gas_l_min * units::litre_per_min;
    c.run.engine = engine;
    c.gas.model = gas;
    if (gas == model::GasModel::uniform) c.gas.velocity_m_s = {0.0, 0.0, 6.0};  // a slower gas than the grains
    c.gas.integrator = integrator;
    c.gas.jets_table_m = jets_table_m;
    return c;
}

bool with_work_plane = false;

// One row of the --work table: engines::EngineWork per grain.
void print_work(const char* label, const char* gas, const engines::EngineWork& w, std::int64_t grains) {
    const double g = static_cast<double>(grains);
    auto per = [&](std::int64_t n) { return static_cast<double>(n) / g; };
    const std::int64_t crossings = w.crossings_lateral + w.crossings_axial;
    std::printf("%-34s %-8s %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f %6.1f%% %7.1f %6.2f %7.2f %7.1f\n",
                label, gas, per(w.events[0] + w.events[1] + w.events[2] + w.events[3] + w.events[4] + w.events[5]),
                per(w.events[2]), per(w.events[3]), per(w.events[4]), per(w.events[5]), per(crossings),
                per(w.crossings_lateral), per(w.crossings_axial), per(w.pair_predictions),
                w.pair_predictions > 0
                    ? 100.0 * static_cast<double>(w.pairs_apart_by_tubes) / static_cast<double>(w.pair_predictions)
                    : 0.0,
                per(w.touch_bounds), per(w.path_plans), per(w.path_renewals), per(w.pieces));
}

double cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Timed {
    RunResult result;
    double cpu_s = 0.0, wall_s = 0.0;
};

Timed run(const model::Case& c) {
    RunOptions o;
    o.keep_contacts = false;
    o.work_plane = with_work_plane;
    const double cpu0 = cpu_seconds();
    Timed t;
    t.result = run_case(c, o);
    t.cpu_s = cpu_seconds() - cpu0;
    t.wall_s = t.result.wall_seconds;
    return t;
}

// The run with the median CPU time of `repeats`.
Timed median_run(const model::Case& c, int repeats) {
    std::vector<Timed> runs;
    for (int k = 0; k < repeats; ++k) runs.push_back(run(c));
    std::sort(runs.begin(), runs.end(), [](const Timed& a, const Timed& b) { return a.cpu_s < b.cpu_s; });
    return runs[runs.size() / 2];
}

double peak_rss_mib() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) / 1024.0;
}

const char* name(model::GasModel g) {
    switch (g) {
        case model::GasModel::none: return "none";
        case model::GasModel::jets: return "jets";
        case model::GasModel::uniform: return "uniform";
        case model::GasModel::field: return "field";
    }
    return "?";
}

}  // namespace

int main(int argc, char** argv) {
    std::int64_t grains = 10000, reference_grains = 200, long_grains = 1000000, report_grains = 20000;
    bool with_work = false;
    std::string only, gas_list = "none,jets,uniform", long_point = "default";
    int repeats = 3;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--grains" && i + 1 < argc)
            grains = std::atoll(argv[++i]);
        else if (a == "--only" && i + 1 < argc)
            only = argv[++i];
        else if (a == "--gas" && i + 1 < argc)
            gas_list = argv[++i];
        else if (a == "--long-point" && i + 1 < argc)
            long_point = argv[++i];
        else if (a == "--repeats" && i + 1 < argc)
            repeats = std::max(1, std::atoi(argv[++i]));
        else if (a == "--reference-grains" && i + 1 < argc)
            reference_grains = std::atoll(argv[++i]);
        else if (a == "--long-grains" && i + 1 < argc)
            long_grains = std::atoll(argv[++i]);
        else if (a == "--work-plane")
            with_work_plane = true;
        else if (a == "--report-grains" && i + 1 < argc)
            report_grains = std::atoll(argv[++i]);
        else if (a == "--work")
            with_work = true;
        else if (a == "--integrator" && i + 1 < argc &&
                 (std::string(argv[i + 1]) == "dopri5" || std::string(argv[i + 1]) == "dop853"))
            integrator = std::string(argv[++i]) == "dop853" ? model::Integrator::dop853 : model::Integrator::dopri5;
        else if (a == "--jets-table-um" && i + 1 < argc)
            jets_table_m = std::atof(argv[++i]) * 1e-6;
        else {
            std::fprintf(stderr,
                         "usage: gas_cost [--grains N] [--reference-grains M] [--long-grains L] [--long-point "
                         "densest|default] [--only densest|default] [--gas none,jets,uniform] [--repeats R] "
                         "[--work-plane] [--report-grains K] [--work] [--integrator dopri5|dop853] "
                         "[--jets-table-um H]\n");
            return 2;
        }
    }
    const std::vector<Point> all_points = {{"densest", "densest: 2 L/min, 15 um, 50 g/min", 2},
                                           {"default", "default: 4 L/min, 15 um, 50 g/min", 4}};
    std::vector<Point> points;
    for (const Point& p : all_points)
        if (only.empty() || only == p.key) points.push_back(p);
    std::vector<model::GasModel> gases;
    for (model::GasModel g : {model::GasModel::none, model::GasModel::jets, model::GasModel::uniform})
        if (gas_list.find(name(g)) != std::string::npos) gases.push_back(g);
    if (gas_list.find("none") == std::string::npos) gases.insert(gases.begin(), model::GasModel::none);

    std::printf("Part 1: gas drag in the fast engine, %lld grains%s; reference on %lld grains, scaled\n",
                static_cast<long long>(grains), with_work_plane ? ", with the work plane" : " (engines alone)",
                static_cast<long long>(reference_grains));
    std::printf("%-34s %-8s %9s %9s %9s %8s %8s %9s %12s %9s\n", "case", "gas", "fast cpu", "wall s", "ev/grain", "f13",
                "f20", "x no gas", "ref cpu/scal", "speed-up");
    struct WorkRow {
        const char* label;
        const char* gas;
        engines::EngineWork work;
    };
    std::vector<WorkRow> work_rows;
    for (const Point& p : points) {
        double no_gas = 0.0;
        for (model::GasModel gas : gases) {
            const Timed fast = median_run(make_case(p, gas, grains, model::EngineKind::fast), repeats);
            work_rows.push_back({p.label, name(gas), fast.result.stats.work});
            if (gas == model::GasModel::none) no_gas = fast.cpu_s;
            double ref_scaled = 0.0;
            if (reference_grains > 0) {
                const Timed ref = run(make_case(p, gas, reference_grains, model::EngineKind::reference));
                ref_scaled = ref.cpu_s * static_cast<double>(grains) / static_cast<double>(reference_grains);
            }
            std::printf("%-34s %-8s %9.3f %9.3f %9.1f %8.4f %8.4f %8.2fx %12.1f %8.0fx\n", p.label, name(gas),
                        fast.cpu_s, fast.wall_s,
                        static_cast<double>(fast.result.stats.events) / static_cast<double>(grains),
                        fast.result.standoffs[0].fraction, fast.result.standoffs[1].fraction, fast.cpu_s / no_gas,
                        ref_scaled, ref_scaled / fast.cpu_s);
            std::fflush(stdout);
        }
    }
    if (with_work) {
        std::printf("\nPart 1, work per grain (the fast engine's counts; the same in every repeat)\n");
        std::printf("%-34s %-8s %7s %7s %7s %7s %7s %7s %7s %7s %7s %7s %7s %6s %7s %7s\n", "case", "gas", "events",
                    "touch", "step", "cross", "renew", "walls", "lateral", "axial", "pairs", "tubes", "bounds", "plans",
                    "renews", "pieces");
        for (const WorkRow& r : work_rows) print_work(r.label, r.gas, r.work, grains);
        std::fflush(stdout);
    }

    if (long_grains > 0) {
        const Point& p = long_point == "densest" ? all_points[0] : all_points[1];
        std::printf("\nPart 2: %s with the jets, %lld grains (fast engine)\n", p.label,
                    static_cast<long long>(long_grains));
        const Timed t = run(make_case(p, model::GasModel::jets, long_grains, model::EngineKind::fast));
        const RunResult& r = t.result;
        std::printf(
            "cpu %.1f s, wall %.1f s, %.2f us (cpu) per grain, %.1f events per grain, f13 %.4f, f20 %.4f, peak RSS "
            "%.1f MiB\n",
            t.cpu_s, t.wall_s, 1e6 * t.cpu_s / static_cast<double>(long_grains),
            static_cast<double>(r.stats.events) / static_cast<double>(long_grains), r.standoffs[0].fraction,
            r.standoffs[1].fraction, peak_rss_mib());
    }

    if (report_grains > 0) {
        const model::Case c = make_case(all_points[1], model::GasModel::jets, report_grains, model::EngineKind::fast);
        const int all = parallel_threads();
        std::printf("\nPart 3: %s with the jets, %lld grains: the work plane, caustic and steady state (%s)\n",
                    all_points[1].label, static_cast<long long>(report_grains),
                    parallel_build() ? "OpenMP" : "a build without OpenMP: one thread");
        std::printf("%-36s %9s %9s %12s %12s\n", "run", "wall s", "cpu s", "report wall", "report cpu");
        with_work_plane = false;
        const Timed engine = median_run(c, repeats);
        std::printf("%-36s %9.3f %9.3f\n", "engine alone", engine.wall_s, engine.cpu_s);
        with_work_plane = true;
        for (const int threads : {1, all}) {
            set_parallel_threads(threads);
            const Timed t = median_run(c, repeats);
            const std::string label = "with the work plane, " + std::to_string(threads) + " thread(s)";
            std::printf("%-36s %9.3f %9.3f %12.3f %12.3f\n", label.c_str(), t.wall_s, t.cpu_s, t.wall_s - engine.wall_s,
                        t.cpu_s - engine.cpu_s);
            if (all == 1) break;
        }
        set_parallel_threads(all);
    }
    return 0;
}
