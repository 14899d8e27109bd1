// The laser's errors: the delete-a-group jackknife over groups of consecutive
// grains (observe/laser_report.hpp, docs/theory/laser.md), against brute
// force, against the spread over seeds, and whatever the thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>
#include <vector>

#include "dedstream/core/parallel.hpp"
#include "dedstream/core/sphere.hpp"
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

// A small laser case: the default stream (contacts on) in a 1000 W beam.
model::Case laser_case(std::int64_t grains) {
    model::Case c = model::default_case();
    c.powder.grains = grains;
    c.laser.power_w = 1000.0;
    return c;
}

// A run with a recorder of its own flights (the run's laser reads the same).
struct RecordedRun {
    model::Case c;
    std::shared_ptr<const motion::DragFlightLaw> drag;
    FlightRecorder flights;
    RunResult result;
    explicit RecordedRun(const model::Case& the_case)
        : c(the_case),
          drag(inflow::ResolvedStream(c).drag),
          flights(motion::FlightLaw::of(c), drag),
          result(run(c, flights)) {
        flights.finish();
    }
    static RunResult run(const model::Case& c, FlightRecorder& rec) {
        RunOptions o;
        o.observers.push_back(&rec);
        return run_case(c, o);
    }
    // The time n grains stand for, n / rate (the run's T for all of them).
    double averaging_time_s(std::int64_t n) const { return static_cast<double>(n) / result.insertion_rate_per_s; }
};

// The laser report of a recorder's grains over averaging time T.
LaserReport report_of(const RecordedRun& run, const FlightRecorder& rec, double averaging_time_s) {
    AxialOpticalDepth depth(laser_depth_settings(run.c, run.result.grain_speed_m_s), rec);
    depth.finish(averaging_time_s);
    return make_laser_report(run.c, depth, run.drag);
}

// The mass-weighted mean temperature and melted fraction of the crossings at plane k of the grains `keep` accepts.
template <typename Keep>
std::pair<double, double> crossing_means(const LaserReport& r, const FlightRecorder& rec, double density, std::size_t k,
                                         Keep keep) {
    double mass = 0.0, heat = 0.0, melted = 0.0;
    for (std::int64_t g = 0; g < rec.grains(); ++g) {
        const double t = r.crossing_temperature_k[k][static_cast<std::size_t>(g)];
        if (std::isnan(t) || !keep(g)) continue;
        const double m = sphere_mass_kg(density, rec.radius_m(g));
        mass += m;
        heat += m * t;
        melted += m * r.crossing_melt_fraction[k][static_cast<std::size_t>(g)];
    }
    return {heat / mass, melted / mass};
}

}  // namespace

// Each leave-one-group-out value against the measure from scratch without
// the group: the other grains' flights in a recorder of their own, their
// optical depth binned anew over the time they stand for, (N - n_k) / rate,
// and the report made anew from it.
//
// The attenuation is the integral of I e^-tau over the plane, tau the others'
// depth: the jackknife's (tau - tau_k) N / (N - n_k) sums the same samples
// in another order (every grain, less the group's), so it agrees to
// round-off (measured: 2.2e-16 of the attenuation; asserted 1e-12).
//
// The extinction without the group is what does not reach the plane, the
// full one moved by the change of P(s): it agrees to the energy balance's
// residual (measured: 6e-4 of its error; asserted 1e-4 of the beam's power).
//
// The grains' measures (melted fraction, temperatures) are the crossings of
// the others as they heated in the full stream's light, so against the same
// crossings without the group they agree to round-off too (measured 9e-15).
// From scratch the others would heat in their own, less shadowed light; in
// this dense stream (about 40 % of the beam gone at 13 mm) that moves a
// leave-one-out by up to 0.57 of the melted fraction's error and 0.48 of the
// mean temperature's, and the jackknife over those values is smaller (melted
// 0.0048 against 0.0072 at 13 mm, 0.0044 against 0.0103 at 20 mm): the
// reason the grains' errors are conservative (see the calibration below).
TEST(LaserJackknife, LeaveOneGroupOutMatchesTheMeasureWithoutTheGroup) {
    model::Case c = laser_case(2000);
    c.gas.model = model::GasModel::uniform;  // under drag: the laser walks the drag law's pieces
    c.gas.velocity_m_s = {0.0, 0.0, 3.0};
    const RecordedRun run(c);
    ASSERT_TRUE(run.result.laser.has_value());
    const std::int64_t numbers = run.flights.grains();
    ASSERT_EQ(numbers, 2000);
    const LaserReport full = report_of(run, run.flights, run.averaging_time_s(numbers));
    ASSERT_EQ(full.groups, laser_jackknife_groups);
    for (std::size_t k = 0; k < full.planes.size(); ++k) {  // the run's report is this one
        EXPECT_EQ(full.planes[k].attenuation, run.result.laser->planes[k].attenuation);
        EXPECT_EQ(full.planes[k].attenuation_se, run.result.laser->planes[k].attenuation_se);
        EXPECT_EQ(full.planes[k].melted_mass_fraction_se, run.result.laser->planes[k].melted_mass_fraction_se);
    }
    double worst_attenuation = 0, worst_grains = 0, shadow_melted = 0, shadow_temperature = 0, extinct = 0;
    // The leave-one-out values from scratch in the others' own light, per plane.
    std::vector<std::vector<double>> own_light_melted(full.planes.size()), own_light_temperature(full.planes.size());
    for (int group = 0; group < full.groups; ++group) {
        const auto others = [&](std::int64_t g) { return jackknife_group(g, full.groups, numbers) != group; };
        FlightRecorder rest(motion::FlightLaw::of(c), run.drag);
        replay_flights(run.flights, rest, others);
        std::int64_t left_out = 0;
        for (std::int64_t g = 0; g < numbers; ++g) left_out += others(g) ? 0 : 1;
        ASSERT_GT(left_out, 0);
        const LaserReport scratch = report_of(run, rest, run.averaging_time_s(numbers - left_out));
        for (std::size_t k = 0; k < full.planes.size(); ++k) {
            own_light_melted[k].push_back(scratch.planes[k].melted_mass_fraction);
            own_light_temperature[k].push_back(scratch.planes[k].temperature_k.mean);
        }
        for (std::size_t k = 0; k < full.planes.size(); ++k) {
            const LaserPlane& p = full.planes[k];
            const auto g = static_cast<std::size_t>(group);
            ASSERT_EQ(p.leave_one_out.attenuation.size(), static_cast<std::size_t>(full.groups));
            EXPECT_NEAR(p.leave_one_out.attenuation[g], scratch.planes[k].attenuation, 1e-12 * p.attenuation);
            worst_attenuation = std::max(worst_attenuation,
                                         std::abs(p.leave_one_out.attenuation[g] / scratch.planes[k].attenuation - 1));
            const auto [temperature, melted] = crossing_means(full, run.flights, c.powder.density_kg_m3, k, others);
            EXPECT_NEAR(p.leave_one_out.temperature_k[g].mean, temperature, 1e-12 * temperature);
            EXPECT_NEAR(p.leave_one_out.melted_mass_fraction[g], melted, 1e-12 * melted);
            worst_grains = std::max({worst_grains, std::abs(p.leave_one_out.temperature_k[g].mean / temperature - 1),
                                     std::abs(p.leave_one_out.melted_mass_fraction[g] / melted - 1)});
            // From scratch in the others' own light: the group's shadow, a small share of the error.
            const auto share = [](double a, double b, double se) { return std::abs(a - b) / se; };
            shadow_melted =
                std::max(shadow_melted, share(p.leave_one_out.melted_mass_fraction[g],
                                              scratch.planes[k].melted_mass_fraction, p.melted_mass_fraction_se));
            shadow_temperature =
                std::max(shadow_temperature, share(p.leave_one_out.temperature_k[g].mean,
                                                   scratch.planes[k].temperature_k.mean, p.temperature_se_k.mean));
            // The extinction without the group: what does not reach the plane, to the integration's residual.
            extinct =
                std::max(extinct, share(p.leave_one_out.extinct_w[g], scratch.planes[k].extinct_w, p.extinct_se_w));
            EXPECT_NEAR(p.leave_one_out.extinct_w[g], scratch.planes[k].extinct_w, 1e-4 * full.power_w);
        }
    }
    std::printf(
        "worst relative difference: attenuation %.2g, grains' measures %.2g; the largest difference as a "
        "share of the error: extinction %.3g; from scratch in the others' own light: melted %.3f, mean T "
        "%.3f\n",
        worst_attenuation, worst_grains, extinct, shadow_melted, shadow_temperature);
    for (std::size_t k = 0; k < full.planes.size(); ++k)
        std::printf(
            "z %.0f mm: errors in the full light / in each leave-one-out's own: melted %.3g / %.3g, mean T "
            "%.3g / %.3g K\n",
            full.planes[k].z_m * 1e3, full.planes[k].melted_mass_fraction_se,
            jackknife_standard_error(own_light_melted[k]), full.planes[k].temperature_se_k.mean,
            jackknife_standard_error(own_light_temperature[k]));
    EXPECT_LT(shadow_melted, 0.8);
    EXPECT_LT(shadow_temperature, 0.8);
}

// A group per grain below ten grains; one grain, or depth without the
// stand-offs' groups: no errors (NaN), the measures as ever.
TEST(LaserJackknife, FewGrainsMakeFewerGroupsAndNoGroupsNoErrors) {
    const RecordedRun five(laser_case(5));
    ASSERT_TRUE(five.result.laser.has_value());
    EXPECT_EQ(five.result.laser->groups, 5);
    for (const LaserPlane& p : five.result.laser->planes) {
        EXPECT_EQ(p.leave_one_out.attenuation.size(), 5u);
        EXPECT_TRUE(std::isfinite(p.attenuation_se));
    }
    AxialOpticalDepth::Settings s = laser_depth_settings(five.c, five.result.grain_speed_m_s);
    s.group_planes_m.clear();
    AxialOpticalDepth depth(s, five.flights);
    depth.finish(five.averaging_time_s(5));
    const LaserReport without = make_laser_report(five.c, depth, five.drag);
    EXPECT_EQ(without.groups, 0);
    for (std::size_t k = 0; k < without.planes.size(); ++k) {
        const LaserPlane& p = without.planes[k];
        EXPECT_EQ(p.attenuation, five.result.laser->planes[k].attenuation);
        EXPECT_EQ(p.melted_mass_fraction, five.result.laser->planes[k].melted_mass_fraction);
        EXPECT_TRUE(std::isnan(p.attenuation_se) && std::isnan(p.extinct_se_w) && std::isnan(p.temperature_se_k.mean) &&
                    std::isnan(p.melted_mass_fraction_se));
        EXPECT_TRUE(p.leave_one_out.attenuation.empty());
    }
    const RecordedRun one(laser_case(1));
    ASSERT_TRUE(one.result.laser.has_value());
    EXPECT_EQ(one.result.laser->groups, 0);
    for (const LaserPlane& p : one.result.laser->planes) EXPECT_TRUE(std::isnan(p.attenuation_se));
}

// The errors are calibrated: over independent seeds of a small stream (3000
// grains of the default case, contacts on, 1000 W, seeds 2000 to 2015), the
// spread of each plane's attenuation and melted fraction from seed to seed
// against the root mean square of the runs' own jackknife errors. Measured
// (ratio = rms SE / sd over seeds; the bar: within a factor of 2):
//
//   measure       z mm   mean     sd over seeds   rms SE    ratio
//   attenuation   13     0.3937   0.0109          0.0088    0.81
//   melted        13     0.0762   0.0029          0.0045    1.55
//   mean T        13     626.7 K  9.0 K           9.5 K     1.06
//   attenuation   20     0.6812   0.0086          0.0091    1.05
//   melted        20     0.1105   0.0037          0.0058    1.57
//   mean T        20     828.8 K  6.8 K           11.8 K    1.75
//
// The attenuation's error is calibrated (0.94-1.12 over 48 seeds in two
// blocks). The grains' are conservative in this dense stream (39 % of the
// beam gone at 13 mm): they take the light the grains heated in as given,
// while without a group the others would stand in less shadow, which partly
// cancels the group's own share; heated anew in their own light the
// leave-one-outs give 0.95 / 1.04 for the melted fraction (bench/laser_errors
// --own-light; docs/notes/2026-12-25-laser-errors.md has every variant).
TEST(LaserJackknife, StandardErrorMatchesTheSpreadOverSeeds) {
    model::Case c = laser_case(3000);
    const int seeds = 16;
    struct Tally {
        double sum = 0, squares = 0, se_squares = 0;
        void add(double v, double se) {
            sum += v;
            squares += v * v;
            se_squares += se * se;
        }
    };
    std::vector<Tally> attenuation(2), melted(2), temperature(2);
    for (int s = 0; s < seeds; ++s) {
        c.run.seed = 2000 + static_cast<std::uint64_t>(s);
        const RunResult r = run_case(c);
        ASSERT_TRUE(r.laser.has_value());
        ASSERT_EQ(r.laser->planes.size(), 2u);
        for (std::size_t k = 0; k < 2; ++k) {
            const LaserPlane& p = r.laser->planes[k];
            ASSERT_TRUE(std::isfinite(p.attenuation_se) && std::isfinite(p.melted_mass_fraction_se));
            attenuation[k].add(p.attenuation, p.attenuation_se);
            melted[k].add(p.melted_mass_fraction, p.melted_mass_fraction_se);
            temperature[k].add(p.temperature_k.mean, p.temperature_se_k.mean);
        }
    }
    const auto check = [&](const char* name, const Tally& t, double z_mm, double low, double high) {
        const double mean = t.sum / seeds;
        const double spread = std::sqrt((t.squares - seeds * mean * mean) / (seeds - 1));
        const double rms_se = std::sqrt(t.se_squares / seeds);
        std::printf("%-12s z %2.0f mm: mean %.5g, sd over seeds %.4g, rms jackknife se %.4g, ratio %.2f\n", name, z_mm,
                    mean, spread, rms_se, rms_se / spread);
        EXPECT_LT(rms_se, high * spread) << name << " " << z_mm;
        EXPECT_GT(rms_se, low * spread) << name << " " << z_mm;
    };
    for (std::size_t k = 0; k < 2; ++k) {
        const double z = k == 0 ? 13.0 : 20.0;
        check("attenuation", attenuation[k], z, 0.5, 2.0);
        check("melted", melted[k], z, 0.5, 2.0);
        check("mean T", temperature[k], z, 0.5, 2.0);
    }
}

// The same errors whatever the threads: the groups' depth is binned in the
// flights' order (one thread), the grains' sums in grain order.
TEST(LaserJackknife, ErrorsAreTheSameWhateverTheThreadCount) {
    const RecordedRun run(laser_case(2000));
    const double averaging = run.averaging_time_s(2000);
    const int threads = parallel_threads();
    set_parallel_threads(1);
    const LaserReport one = report_of(run, run.flights, averaging);
    set_parallel_threads(2);
    const LaserReport two = report_of(run, run.flights, averaging);
    set_parallel_threads(threads);
    ASSERT_EQ(one.planes.size(), two.planes.size());
    for (std::size_t k = 0; k < one.planes.size(); ++k) {
        const LaserPlane &a = one.planes[k], &b = two.planes[k];
        EXPECT_TRUE(std::isfinite(a.attenuation_se) && std::isfinite(a.melted_mass_fraction_se));
        EXPECT_EQ(a.attenuation, b.attenuation);
        EXPECT_EQ(a.leave_one_out.attenuation, b.leave_one_out.attenuation);
        EXPECT_EQ(a.leave_one_out.extinct_w, b.leave_one_out.extinct_w);
        EXPECT_EQ(a.leave_one_out.melted_mass_fraction, b.leave_one_out.melted_mass_fraction);
        EXPECT_EQ(a.attenuation_se, b.attenuation_se);
        EXPECT_EQ(a.extinct_se_w, b.extinct_se_w);
        EXPECT_EQ(a.absorbed_se_w, b.absorbed_se_w);
        EXPECT_EQ(a.melted_mass_fraction_se, b.melted_mass_fraction_se);
        EXPECT_EQ(a.temperature_se_k.mean, b.temperature_se_k.mean);
        EXPECT_EQ(a.temperature_se_k.p50, b.temperature_se_k.p50);
    }
}
