#include "dedstream/inflow/resolved_stream.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/engines/fast_engine.hpp"
#include "dedstream/gas/flows.hpp"
#include "dedstream/inflow/entry_times.hpp"
#include "dedstream/inflow/grain_supply.hpp"
#include "dedstream/inflow/steady_state.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/motion/drag_flight.hpp"
#include "dedstream/observe/events.hpp"
#include "dedstream/simulation.hpp"

using namespace dedstream;
using namespace dedstream::inflow;

namespace {

model::Case with(std::vector<std::string> sets) {
    toml::table t;
    for (const auto& s : sets) io::apply_override(t, s);
    return io::build_case(t);
}

// A lognormal powder of D10/D50/D90 = 20/32/45 um, with more keys.
model::Case lognormal(std::vector<std::string> sets) {
    for (const char* k :
         {"powder.size_distribution=lognormal", "powder.d10_um=20", "powder.d50_um=32", "powder.d90_um=45"})
        sets.emplace_back(k);
    return with(sets);
}

model::Case annular() {
    model::Case c = model::default_case();
    c.nozzle = *model::nozzle_preset("annular_example");
    return c;
}

}  // namespace

// The default case in closed form: 4 outlets of 1.5 mm, 6.0 l/min, 15 um
// Inconel 718 grains at 15 g/min.
TEST(ResolvedStream, TheDefaultCaseInClosedForm) {
    const model::Case c = model::default_case();
    const ResolvedStream s(c);
    const double area = 4 * pi * 1.5e-3 * 1.5e-3 / 4.0;
    EXPECT_NEAR(s.speeds.carrier_gas_m_s(), c.process.carrier_gas_m3_s / area, 1e-12);
    // Size-independent speeds: every grain leaves at the carrier gas's speed.
    EXPECT_EQ(s.speeds.typical_m_s(), s.speeds.carrier_gas_m_s());
    EXPECT_EQ(s.speeds.slowest_m_s(), s.speeds.carrier_gas_m_s());
    const double grain_mass = c.powder.density_kg_m3 * 4.0 / 3.0 * pi * std::pow(c.powder.radius_m, 3);
    EXPECT_NEAR(s.insertion_rate_per_s, c.process.deposition_rate_kg_s / grain_mass, 1e-9 * s.insertion_rate_per_s);
    EXPECT_NEAR(s.spawn_height_m, 0.75e-3 * std::sin(c.nozzle.inclination_rad), 1e-18);
    ASSERT_EQ(s.outlets.size(), 4u);
    for (const OutletFrame& f : s.outlets) {
        EXPECT_NEAR(std::hypot(f.centre.x, f.centre.y), c.nozzle.radial_offset_m, 1e-15);
        EXPECT_NEAR(norm(f.axis), 1.0, 1e-15);
    }
    EXPECT_EQ(s.drag, nullptr);  // no gas: ballistic flight
}

// T_f is the time the slowest undeflected grain takes from the highest spawn
// point to the deepest stand-off plane: its parabola reaches that plane then.
TEST(ResolvedStream, TheFlightTimeReachesTheDeepestPlane) {
    for (const model::Case& c : {model::default_case(), lognormal({"process.speed_model=size-dependent"}), annular()}) {
        const ResolvedStream s(c);
        const double vz = s.speeds.slowest_m_s() * std::cos(c.nozzle.inclination_rad + c.process.dispersion_rad);
        const double T = s.flight_time_s, g = standard_gravity_m_s2;
        const double deepest = *std::max_element(c.domain.standoffs_m.begin(), c.domain.standoffs_m.end());
        EXPECT_NEAR(-s.spawn_height_m + vz * T + 0.5 * g * T * T, deepest, 1e-15);
    }
}

// The size-dependent speeds of Fig. 3: v_g at 15 um, v_g / 2 at 75 um; the
// slowest grain of a distribution is its largest.
TEST(ResolvedStream, LaunchSpeedsFollowTheSpeedModel) {
    const ResolvedStream s(lognormal({"process.speed_model=size-dependent"}));
    const double v_g = s.speeds.carrier_gas_m_s();
    EXPECT_DOUBLE_EQ(s.speeds.of_radius_m_s(15e-6), v_g);
    EXPECT_DOUBLE_EQ(s.speeds.of_radius_m_s(75e-6), 0.5 * v_g);
    EXPECT_DOUBLE_EQ(s.speeds.of_radius_m_s(45e-6), 0.75 * v_g);
    EXPECT_LT(s.speeds.slowest_m_s(), s.speeds.typical_m_s());
    EXPECT_LT(s.speeds.typical_m_s(), v_g);
}

// The front ends' one-number functions and the resolved stream are one formula.
TEST(ResolvedStream, FrontEndsReadTheSameNumbers) {
    for (const model::Case& c : {model::default_case(), lognormal({"process.speed_model=channel"}), annular()}) {
        const ResolvedStream s(c);
        EXPECT_EQ(s.speeds.carrier_gas_m_s(), carrier_gas_speed_m_s(c.nozzle, c.process));
        EXPECT_EQ(s.speeds.typical_m_s(), typical_grain_speed_m_s(c));
        EXPECT_EQ(s.speeds.of_radius_m_s(20e-6), grain_speed_m_s(c, 20e-6));
        EXPECT_EQ(s.insertion_rate_per_s, insertion_rate_per_s(c.powder, c.process));
        EXPECT_EQ(s.flight_time_s, steady_state_flight_time_s(c));
        EXPECT_EQ(caustic_planes_m(c, s.spawn_height_m), caustic_planes_m(c));
    }
}

// The jets start at the resolved outlets at the resolved carrier-gas speed,
// and the drag law's speed bound covers them.
TEST(ResolvedStream, TheGasFlowIsBuiltFromTheResolvedOutlets) {
    const ResolvedStream s(with({"gas.model=jets"}));
    ASSERT_NE(s.drag, nullptr);
    const auto* jets = dynamic_cast<const gas::JetsFlow*>(s.drag->drag().flow.get());
    ASSERT_NE(jets, nullptr);
    ASSERT_EQ(jets->jets().size(), s.outlets.size());
    for (std::size_t k = 0; k < s.outlets.size(); ++k) {
        EXPECT_EQ(jets->jets()[k].exit_speed_m_s, s.speeds.carrier_gas_m_s());
        EXPECT_EQ(jets->jets()[k].origin.x, s.outlets[k].centre.x);
        EXPECT_EQ(jets->jets()[k].axis.z, s.outlets[k].axis.z);
    }
}

// A run reports the resolved quantities, and an engine handed the run's
// stream gives what one that resolves its own gives, bit for bit.
TEST(ResolvedStream, TheRunAndTheEngineReadIt) {
    // Size-dependent speeds: the typical grain is neither the slowest nor the carrier gas.
    model::Case c = lognormal({"process.speed_model=size-dependent"});
    c.powder.grains = 300;
    const ResolvedStream s(c);
    const RunResult r = run_case(c);
    EXPECT_EQ(r.grain_speed_m_s, s.speeds.typical_m_s());
    EXPECT_EQ(r.insertion_rate_per_s, s.insertion_rate_per_s);
    EXPECT_EQ(r.carrier_gas_speed_m_s, s.speeds.carrier_gas_m_s());
    EXPECT_EQ(r.stream.steady_state.flight_time_s, s.flight_time_s);

    engines::FastEngine engine;
    observe::ObserverList none;
    SourceSupply given(c, s);
    const engines::RunStats a = engine.run(c, s, given, none, nullptr);
    const engines::RunStats b = engine.run(c, none, nullptr);
    EXPECT_EQ(a.events, b.events);
    EXPECT_EQ(a.simulated_s, b.simulated_s);
    EXPECT_EQ(a.grains_left, b.grains_left);
    EXPECT_EQ(a.events, r.stats.events);
}
