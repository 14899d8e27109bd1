// Engine throughput on paper cases: grain-steps per second and wall time.
//
//   build/bench/engine_throughput [--grains N] [--quick]
//
// Prints one row per case: the case, grains, steps, grain-steps, wall seconds,
// grain-steps per second (one core; runs are serial).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/simulation.hpp"

using namespace dedstream;

namespace {
struct Point {
    const char* label;
    double gas_l_min, radius_um, rate_g_min;
};
}  // namespace

int main(int argc, char** argv) {
    std::int64_t grains = 2000;
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--grains" && i + 1 < argc) grains = std::atoll(argv[++i]);
        else if (a == "--quick") quick = true;
        else {
            std::fprintf(stderr, "usage: engine_throughput [--grains N] [--quick]\n");
            return 2;
        }
    }
    std::vector<Point> points = {
        {"densest (2 L/min, 15 um, 50 g/min)", 2, 15, 50},
        {"default (4 L/min, 15 um, 50 g/min)", 4, 15, 50},
        {"sparse  (8 L/min, 75 um, 10 g/min)", 8, 75, 10},
    };
    if (quick) points.resize(1);
    std::printf("%-38s %8s %10s %12s %9s %14s %9s %9s\n", "case", "grains", "steps", "grain-steps", "wall s",
                "grain-steps/s", "f13", "f20");
    for (const Point& p : points) {
        model::Case c = model::default_case();
        c.powder.grains = grains;
        c.process.carrier_gas_m3_s = p.gas_l_min * units::litre_per_min;
        c.powder.radius_m = p.radius_um * units::um;
        c.process.deposition_rate_kg_s = p.rate_g_min * units::gram_per_min;
        RunOptions o;
        o.keep_contacts = false;
        const RunResult r = run_case(c, o);
        std::printf("%-38s %8lld %10lld %12.4g %9.2f %14.4g %9.4f %9.4f\n", p.label,
                    static_cast<long long>(grains), static_cast<long long>(r.stats.steps),
                    static_cast<double>(r.stats.grain_steps), r.wall_seconds,
                    r.stats.grain_steps / r.wall_seconds, r.standoffs[0].fraction, r.standoffs[1].fraction);
    }
    return 0;
}
