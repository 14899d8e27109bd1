#include "dedstream/engines/reference_engine.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/observe/measurements.hpp"
#include "dedstream/simulation.hpp"

using namespace dedstream;

namespace {
// A small, dense version of the paper's default case: enough contacts to test
// on, fast enough for a unit test.
model::Case dense_case(std::int64_t grains = 300) {
    model::Case c = model::default_case();
    c.powder.grains = grains;
    c.run.engine = model::EngineKind::reference;
    return c;
}

struct EntryTimes final : observe::Observer {
    std::map<std::int64_t, double> entered;
    std::set<std::int64_t> left;
    void on_grain_inserted(std::int64_t g, double t, const Vec3&, const Vec3&, double) override { entered[g] = t; }
    void on_grain_left(std::int64_t g, double, const Vec3&, const Vec3&) override { left.insert(g); }
};
}  // namespace

TEST(ReferenceEngine, EveryGrainEntersAndLeaves) {
    EntryTimes times;
    RunOptions o;
    o.observers.push_back(&times);
    const RunResult r = run_case(dense_case(), o);
    EXPECT_EQ(r.stats.grains_inserted, 300);
    EXPECT_EQ(r.stats.grains_left, 300);
    EXPECT_EQ(times.entered.size(), 300u);
    EXPECT_EQ(times.left.size(), 300u);
    EXPECT_GT(r.contacts, 10);
}

// A grain whose place on the outlet a grain in flight has taken (one knocked
// off its inflow path by a contact at the outlet: the inflow keeps new grains
// clear of the paths it drew only) is placed again, in both engines. Large
// grains, fed as fast as the case allows onto small outlets, with strong
// dispersion so that they meet right after entering: some must be redrawn.
TEST(ReferenceEngine, InsertionNeverCreatesAContact) {
    for (const char* engine : {"reference", "fast"}) {
        toml::table t;
        for (const std::string& set :
             std::vector<std::string>{"powder.radius_um=40", "nozzle.outlet_diameter_mm=0.5",
                                      "process.deposition_rate_g_min=1000", "process.carrier_gas_l_min=2",
                                      "process.dispersion=10", "powder.grains=600",
                                      std::string("run.engine=") + engine})
            io::apply_override(t, set);
        EntryTimes times;
        RunOptions o;
        o.observers.push_back(&times);
        const RunResult r = run_case(io::build_case(t), o);
        EXPECT_GT(r.stats.insertion_redraws, 0) << engine;
        ASSERT_GT(r.contact_log.size(), 0u);
        for (const auto& c : r.contact_log) {
            // A grain inserted overlapping another would "touch" before it existed.
            EXPECT_GT(c.onset_time_s, times.entered.at(c.grain_i)) << engine;
            EXPECT_GT(c.onset_time_s, times.entered.at(c.grain_j)) << engine;
        }
    }
}

TEST(ReferenceEngine, SameSeedGivesTheSameContactsBitForBit) {
    const RunResult a = run_case(dense_case());
    const RunResult b = run_case(dense_case());
    ASSERT_EQ(a.contact_log.size(), b.contact_log.size());
    for (std::size_t i = 0; i < a.contact_log.size(); ++i) {
        EXPECT_EQ(a.contact_log[i].grain_i, b.contact_log[i].grain_i);
        EXPECT_EQ(a.contact_log[i].onset_time_s, b.contact_log[i].onset_time_s);
        EXPECT_EQ(a.contact_log[i].point, b.contact_log[i].point);
        EXPECT_EQ(a.contact_log[i].velocity_after_i, b.contact_log[i].velocity_after_i);
    }
    model::Case other = dense_case();
    other.run.seed = 2;
    const RunResult c = run_case(other);
    EXPECT_NE(c.contact_log.size() == a.contact_log.size() &&
                  c.contact_log.front().onset_time_s == a.contact_log.front().onset_time_s,
              true);
}

TEST(ReferenceEngine, CollidedFractionCountsDistinctGrainsWithContactsAboveEachStandoff) {
    const RunResult r = run_case(dense_case());
    for (const auto& s : r.standoffs) {
        std::set<std::int64_t> grains;
        for (const auto& c : r.contact_log)
            if (c.point.z >= 0 && c.point.z <= s.standoff_m) {
                grains.insert(c.grain_i);
                grains.insert(c.grain_j);
            }
        EXPECT_EQ(s.collided_grains, static_cast<std::int64_t>(grains.size()));
        EXPECT_DOUBLE_EQ(s.fraction, grains.size() / 300.0);
    }
    EXPECT_LE(r.standoffs[0].fraction, r.standoffs[1].fraction);
}

TEST(ReferenceEngine, ContactsHappenAroundTheFocusWithoutDispersion) {
    model::Case c = dense_case();
    c.process.dispersion_rad = 0.0;
    c.process.dispersion_name = "none";
    const RunResult r = run_case(c);
    ASSERT_GT(r.contact_log.size(), 5u);
    // Paper Fig. 7a: with parallel grains no contact happens above the stream
    // intersection. Neighbouring streams (0.75 mm radius, 19.25 deg) first
    // touch at z = (4.54 - 1.093) / tan(19.25 deg) = 9.87 mm.
    for (const auto& k : r.contact_log) EXPECT_GT(k.point.z, 9.8e-3);
    // Each stream's cylinder is symmetric under point reflection through the
    // focus (13 mm, on every axis), so the region where two overlap is too
    // (z -> 2 focus - z): a contact of two grains that met none before is
    // above 2 * 13 - 9.8 mm as well. (A grain deflected earlier can meet
    // another deeper: the deepest contact here is at 17.8 mm.)
    const double focus = inflow::focus_depth_m(c.nozzle);
    ASSERT_NEAR(focus, 13e-3, 0.01e-3);
    std::vector<observe::ContactRecord> by_onset(r.contact_log.begin(), r.contact_log.end());
    std::sort(by_onset.begin(), by_onset.end(),
              [](const auto& a, const auto& b) { return a.onset_time_s < b.onset_time_s; });
    std::set<std::int64_t> touched;
    std::vector<double> z;
    for (const auto& k : by_onset) {
        if (!touched.contains(k.grain_i) && !touched.contains(k.grain_j)) {
            EXPECT_LT(k.point.z, 2 * focus - 9.8e-3) << k.grain_i << ", " << k.grain_j;
        }
        touched.insert({k.grain_i, k.grain_j});
        z.push_back(k.point.z);
    }
    std::nth_element(z.begin(), z.begin() + z.size() / 2, z.end());
    const double median = z[z.size() / 2];
    // The band is centred on the focus, where all four streams overlap: the
    // median contact is there, to ~4 of its standard errors (~0.13 mm: the
    // middle half of the 128 contacts spans 1.6 mm).
    EXPECT_NEAR(median, focus, 0.5e-3);
}

TEST(ReferenceEngine, RunsInEveryValidConfiguration) {
    for (auto timing : {model::InsertionTiming::regular, model::InsertionTiming::poisson})
        for (auto speed : {model::SpeedModel::size_independent, model::SpeedModel::size_dependent}) {
            model::Case c = dense_case(100);
            c.powder.radius_m = 25e-6;
            c.process.insertion = timing;
            c.process.speed_model = speed;
            const RunResult r = run_case(c);
            EXPECT_EQ(r.stats.grains_left, 100);
            EXPECT_EQ(r.case_.process.insertion, timing);
        }
}
