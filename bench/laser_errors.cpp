// The laser's standard errors against the spread over seeds: the default
// case in a 1000 W beam, run with consecutive seeds; per stand-off and
// measure, the mean, the standard deviation from seed to seed, the root mean
// square of the runs' own jackknife errors and their ratio (1: calibrated;
// above: conservative). docs/notes/2026-12-25-laser-errors.md quotes it.
//
//   build/bench/laser_errors [--grains N] [--seeds S] [--first-seed F] [--rate G_MIN]
//                            [--contacts on|off] [--poisson] [--own-light]
//
// --own-light also recomputes every run's grain measures without each group
// from scratch, heated in the other groups' own light (the report made anew
// from a recorder of the others' flights: G more heatings per run), and
// prints that jackknife's ratio beside the run's.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "dedstream/inflow/resolved_stream.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/motion/flight_law.hpp"
#include "dedstream/observe/axial_optical_depth.hpp"
#include "dedstream/observe/jackknife.hpp"
#include "dedstream/observe/laser_report.hpp"
#include "dedstream/simulation.hpp"

using namespace dedstream;
using namespace dedstream::observe;

namespace {

struct Options {
    std::int64_t grains = 3000;
    int seeds = 16;
    std::uint64_t first_seed = 2000;
    double rate_g_min = 0;  // 0: the case's
    bool contacts = true, poisson = false, own_light = false;
};

Options parse(int argc, char** argv) {
    Options o;
    for (int k = 1; k < argc; ++k) {
        const std::string a = argv[k];
        const auto next = [&] {
            if (k + 1 >= argc) {
                std::fprintf(stderr, "%s needs a value\n", a.c_str());
                std::exit(2);
            }
            return std::string(argv[++k]);
        };
        if (a == "--grains") {
            o.grains = std::stoll(next());
        } else if (a == "--seeds") {
            o.seeds = std::stoi(next());
        } else if (a == "--first-seed") {
            o.first_seed = std::stoull(next());
        } else if (a == "--rate") {
            o.rate_g_min = std::stod(next());
        } else if (a == "--contacts") {
            o.contacts = next() != "off";
        } else if (a == "--poisson") {
            o.poisson = true;
        } else if (a == "--own-light") {
            o.own_light = true;
        } else {
            std::fprintf(stderr,
                         "usage: laser_errors [--grains N] [--seeds S] [--first-seed F] [--rate G_MIN] "
                         "[--contacts on|off] [--poisson] [--own-light]\n");
            std::exit(2);
        }
    }
    return o;
}

// A measure's values and errors over the seeds.
struct Tally {
    double sum = 0, squares = 0, se_squares = 0;
    int n = 0;
    void add(double value, double se) {
        sum += value;
        squares += value * value;
        se_squares += se * se;
        ++n;
    }
    double mean() const { return sum / n; }
    double spread() const { return std::sqrt((squares - n * mean() * mean()) / (n - 1)); }
    double rms_se() const { return std::sqrt(se_squares / n); }
};

// The melted fraction and mean temperature at each plane without each group, heated in the others' own light.
struct OwnLight {
    std::vector<double> melted_se, temperature_se;  // per plane
};

OwnLight own_light_errors(const model::Case& c, const RunResult& r, const FlightRecorder& rec,
                          const std::shared_ptr<const motion::DragFlightLaw>& drag) {
    const std::int64_t n = rec.grains();
    const std::size_t planes = c.domain.standoffs_m.size();
    std::vector<std::vector<double>> melted(planes), temperature(planes);
    for (int group = 0; group < laser_jackknife_groups; ++group) {
        FlightRecorder rest(motion::FlightLaw::of(c), drag);
        std::int64_t left_out = 0;
        for (std::int64_t g = 0; g < n; ++g) left_out += jackknife_group(g, laser_jackknife_groups, n) == group;
        replay_flights(rec, rest,
                       [&](std::int64_t g) { return jackknife_group(g, laser_jackknife_groups, n) != group; });
        AxialOpticalDepth depth(laser_depth_settings(c, r.grain_speed_m_s), rest);
        depth.finish(static_cast<double>(n - left_out) / r.insertion_rate_per_s);
        const LaserReport report = make_laser_report(c, depth, drag);
        for (std::size_t k = 0; k < planes; ++k) {
            melted[k].push_back(report.planes[k].melted_mass_fraction);
            temperature[k].push_back(report.planes[k].temperature_k.mean);
        }
    }
    OwnLight out;
    for (std::size_t k = 0; k < planes; ++k) {
        out.melted_se.push_back(jackknife_standard_error(melted[k]));
        out.temperature_se.push_back(jackknife_standard_error(temperature[k]));
    }
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    const Options o = parse(argc, argv);
    model::Case c = model::default_case();
    c.powder.grains = o.grains;
    c.laser.power_w = 1000.0;
    c.contact.enabled = o.contacts;
    if (o.rate_g_min > 0) c.process.deposition_rate_kg_s = o.rate_g_min * units::gram_per_min;
    if (o.poisson) c.process.insertion = model::InsertionTiming::poisson;
    const std::size_t planes = c.domain.standoffs_m.size();
    const char* names[] = {"attenuation", "absorbed W", "melted", "mean T K", "p50 T K", "p90 T K"};
    constexpr int measures = 6;
    std::vector<Tally> tally(planes * measures), own(planes * 2);
    for (int s = 0; s < o.seeds; ++s) {
        c.run.seed = o.first_seed + static_cast<std::uint64_t>(s);
        const std::shared_ptr<const motion::DragFlightLaw> drag = inflow::ResolvedStream(c).drag;
        FlightRecorder rec(motion::FlightLaw::of(c), drag);
        RunOptions run_options;
        if (o.own_light) run_options.observers.push_back(&rec);
        const RunResult r = run_case(c, run_options);
        OwnLight own_light;
        if (o.own_light) {
            rec.finish();
            own_light = own_light_errors(c, r, rec, drag);
        }
        for (std::size_t k = 0; k < planes; ++k) {
            const LaserPlane& p = r.laser->planes[k];
            Tally* t = &tally[k * measures];
            t[0].add(p.attenuation, p.attenuation_se);
            t[1].add(p.absorbed_w, p.absorbed_se_w);
            t[2].add(p.melted_mass_fraction, p.melted_mass_fraction_se);
            t[3].add(p.temperature_k.mean, p.temperature_se_k.mean);
            t[4].add(p.temperature_k.p50, p.temperature_se_k.p50);
            t[5].add(p.temperature_k.p90, p.temperature_se_k.p90);
            if (o.own_light) {
                own[k * 2].add(p.melted_mass_fraction, own_light.melted_se[k]);
                own[k * 2 + 1].add(p.temperature_k.mean, own_light.temperature_se[k]);
            }
        }
    }
    std::printf("%lld grains, seeds %llu..%llu, contacts %s, %s insertion, %g g/min\n",
                static_cast<long long>(o.grains), static_cast<unsigned long long>(o.first_seed),
                static_cast<unsigned long long>(o.first_seed + static_cast<std::uint64_t>(o.seeds) - 1),
                o.contacts ? "on" : "off", o.poisson ? "Poisson" : "regular",
                c.process.deposition_rate_kg_s / units::gram_per_min);
    std::printf("%-6s %-12s %12s %12s %12s %7s\n", "z mm", "measure", "mean", "sd seeds", "rms SE", "ratio");
    for (std::size_t k = 0; k < planes; ++k) {
        for (int m = 0; m < measures; ++m) {
            const Tally& t = tally[k * measures + static_cast<std::size_t>(m)];
            std::printf("%-6g %-12s %12.5g %12.4g %12.4g %7.2f\n", c.domain.standoffs_m[k] * 1e3, names[m], t.mean(),
                        t.spread(), t.rms_se(), t.rms_se() / t.spread());
        }
        if (o.own_light)
            for (int m = 0; m < 2; ++m) {
                const Tally& t = own[k * 2 + static_cast<std::size_t>(m)];
                std::printf("%-6g %-12s %12.5g %12.4g %12.4g %7.2f  (own light)\n", c.domain.standoffs_m[k] * 1e3,
                            m == 0 ? "melted" : "mean T K", t.mean(), t.spread(), t.rms_se(), t.rms_se() / t.spread());
            }
    }
    return 0;
}
