#include "dedstream/inflow/steady_state.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/inflow/entry_times.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/inflow/speed.hpp"
#include "dedstream/io/case_error.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/model/presets.hpp"

using namespace dedstream;
using namespace dedstream::inflow;

namespace {

model::Case with(const std::vector<std::string>& sets) {
    toml::table t;
    for (const auto& s : sets) io::apply_override(t, s);
    return io::build_case(t);
}

// The batch's window count, by brute force over its entry times.
std::int64_t in_window(const model::Case& c, std::int64_t grains) {
    EntryTimes e(c, insertion_rate_per_s(c.powder, c.process));
    std::vector<double> t;
    for (std::int64_t g = 0; g < grains; ++g, e.next()) t.push_back(e.time_s());
    const SteadyWindow w = steady_state_window(steady_state_flight_time_s(c), t.front(), t.back());
    std::int64_t n = 0;
    for (double x : t) n += w.contains(x) ? 1 : 0;
    return n;
}

}  // namespace

// T_f: the slowest grain, from the highest point of its disc, tilted furthest from the axis.
TEST(SteadyState, FlightTimeIsTheSlowestUndeflectedFlight) {
    const model::Case c = model::default_case();  // 9.43 m/s, theta 19.25 deg, psi 5 deg, 20 mm
    const double vz = inflow::grain_speed_m_s(c, 15e-6) * std::cos((19.25 + 5.0) * units::deg);
    const double h = 20e-3 + 0.75e-3 * std::sin(19.25 * units::deg);
    const double want = (-vz + std::sqrt(vz * vz + 2 * 9.81 * h)) / 9.81;
    EXPECT_NEAR(steady_state_flight_time_s(c), want, 1e-15);
    // Slower (size-dependent 75 um grains) or wider (strong dispersion): longer.
    EXPECT_GT(steady_state_flight_time_s(with({"process.dispersion=strong"})), want);
    EXPECT_GT(steady_state_flight_time_s(with({"process.speed_model=size-dependent", "powder.radius_um=75"})), want);
    // To a shallower plane: shorter.
    EXPECT_LT(longest_flight_time_s(c, LaunchSpeeds(c), 13e-3), want);
}

// A hand-built schedule: entries at t = 0, 1, ..., 9 (exact in binary), T_f = 2: the window is [2, 7].
TEST(SteadyState, TheWindowOfAHandBuiltSchedule) {
    const SteadyWindow w = steady_state_window(2.0, 0.0, 9.0);
    EXPECT_EQ(w.begin_s, 2.0);
    EXPECT_EQ(w.end_s, 7.0);
    int n = 0;
    for (int k = 0; k <= 9; ++k) n += w.contains(k) ? 1 : 0;
    EXPECT_EQ(n, 6);  // 2, 3, 4, 5, 6, 7
    EXPECT_FALSE(w.empty());
    EXPECT_TRUE(steady_state_window(2.0, 0.0, 3.9).empty());   // shorter than 2 T_f: none
    EXPECT_FALSE(steady_state_window(2.0, 0.5, 4.5).empty());  // exactly 2 T_f: the grain at 2.5 only
}

// run.steady_state_grains = N gives the smallest batch with N grains in its
// window (exactly N with regular timing; with Poisson timing one more grain
// can bring several into the window at once: at least N).
TEST(SteadyState, GrainsForSteadyStateIsTheSmallestBatchWithNInTheWindow) {
    for (const char* timing : {"regular", "poisson"}) {
        const model::Case c = with({std::string("process.insertion=") + timing});
        for (std::int64_t n : {1, 17, 500}) {
            const std::int64_t g = grains_for_steady_state(c, n);
            if (std::string(timing) == "regular")
                EXPECT_EQ(in_window(c, g), n) << timing << " " << n;
            else
                EXPECT_GE(in_window(c, g), n) << timing << " " << n;
            EXPECT_LT(in_window(c, g - 1), n) << timing << " " << n;
        }
    }
}

// The key: powder.grains becomes that batch; read back (both keys set) it must agree.
TEST(SteadyState, TheCaseKeySetsTheBatchAndRoundTrips) {
    const model::Case c = with({"run.steady_state_grains=500"});
    EXPECT_EQ(c.powder.grains, grains_for_steady_state(model::default_case(), 500));
    EXPECT_EQ(in_window(c, c.powder.grains), 500);
    const model::Case back = io::build_case(io::parse_case_text(io::case_to_toml(c), "case.toml"));
    EXPECT_EQ(back.powder.grains, c.powder.grains);
    try {
        with({"run.steady_state_grains=500", "powder.grains=1000"});
        FAIL() << "accepted contradicting keys";
    } catch (const io::CaseError& e) {
        EXPECT_NE(std::string(e.what()).find("run.steady_state_grains"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("powder.grains"), std::string::npos) << e.what();
    }
}
