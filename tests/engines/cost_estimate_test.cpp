#include "dedstream/engines/cost_estimate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/input_error.hpp"
#include "dedstream/engines/fast_engine.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/simulation.hpp"

using namespace dedstream;
using namespace dedstream::engines;

namespace {
model::Case with_grains(std::int64_t grains, double rate_g_min = 50.0, double radius_um = 15.0) {
    model::Case c = model::default_case();
    c.powder.grains = grains;
    c.process.deposition_rate_kg_s = rate_g_min * units::gram_per_min;
    c.powder.radius_m = radius_um * units::um;
    return c;
}

// A case from --set overrides: the common ones, then a variant's.
model::Case case_with(const std::vector<std::string>& common, const std::vector<std::string>& variant) {
    toml::table t;
    for (const auto& s : common) io::apply_override(t, s);
    for (const auto& s : variant) io::apply_override(t, s);
    return io::build_case(t);
}
std::string joined(const std::vector<std::string>& sets) {
    std::string name;
    for (const auto& s : sets) name += s + " ";
    return name;
}

// The message of require_feasible, or "" when the run is feasible.
std::string refusal(const model::Case& c, MachineLimits m = this_machine()) {
    const RunDemand d = demand_of_case(c);
    try {
        require_feasible(c, d, estimate_cost(c, d, false), m);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(CostEstimate, DemandOfTheCaseIsGOverTheInsertionRate) {
    const model::Case c = with_grains(10000);
    const RunDemand d = demand_of_case(c);
    EXPECT_EQ(d.grains, 10000);
    EXPECT_DOUBLE_EQ(d.last_entry_s, 10000 / inflow::insertion_rate_per_s(c.powder, c.process));
    EXPECT_NE(d.origin.find("powder.grains = 10000"), std::string::npos) << d.origin;
}

// The paper's densest case, its sparsest and the README's long insertion all run.
TEST(CostEstimate, ThePapersCasesAreFeasible) {
    EXPECT_EQ(refusal(with_grains(10000)), "");
    EXPECT_EQ(refusal(with_grains(10000, 10.0, 75.0)), "");
    EXPECT_EQ(refusal(with_grains(4000, 0.005)), "");  // 5.5 s of insertion (bench/engine_compare Part 5)
    model::Case reference = with_grains(10000);
    reference.run.engine = model::EngineKind::reference;
    EXPECT_EQ(refusal(reference), "");
}

// Parallel outlets (0 inclination: the focus at infinity) without dispersion
// once gave a NaN width of the jets (infinity times tan 0) and a refusal
// quoting "-nan GB": the jets' way is now bounded by the domain's depth.
TEST(CostEstimate, ParallelOutletsWithoutDispersionAreEstimatedAndFeasible) {
    const std::vector<std::vector<std::string>> variants = {{},
                                                            {"nozzle.preset=annular_example"},
                                                            {"nozzle.outlets=2"},
                                                            {"powder.size_distribution=lognormal"},
                                                            {"run.engine=reference"},
                                                            {"gas.model=jets"}};
    for (const auto& sets : variants) {
        const std::string name = joined(sets);
        const model::Case c =
            case_with({"powder.grains=200", "process.dispersion=0", "nozzle.inclination_deg=0"}, sets);
        const CostEstimate e = estimate_cost(c, demand_of_case(c), false);
        for (const double x : {e.contacts, e.events, e.grain_steps, e.bytes, e.seconds})
            EXPECT_TRUE(std::isfinite(x) && x >= 0.0) << name << x;
        EXPECT_LT(e.bytes, 1e9) << name;
        EXPECT_EQ(refusal(c), "") << name;
    }
}

// The Fig. 7 density samples at a tiny interval once grew without bound
// (5.5 GB in a minute for 10^4 grains at 0.01 us, no estimate): they are
// estimated now, and refused with the key when they cannot fit.
TEST(CostEstimate, DensitySamplesAreEstimatedAndRefusedWithTheirKey) {
    model::Case c = with_grains(10000);
    c.observe.outputs = {"contacts", "density"};
    const CostEstimate usual = estimate_cost(c, demand_of_case(c), false);
    EXPECT_GT(usual.density_samples, 1e5);  // 20 us over ~3 ms: ~100 sampling times of thousands of grains
    EXPECT_LT(usual.density_samples, 1e8);
    EXPECT_EQ(refusal(c), "");
    c.observe.density_interval_s = 0.01 * units::us;
    const CostEstimate tiny = estimate_cost(c, demand_of_case(c), false);
    EXPECT_NEAR(tiny.density_samples / usual.density_samples, 2000.0, 20.0);
    const std::string why = refusal(c);
    EXPECT_NE(why.find("observe.density_interval_us = 0.01"), std::string::npos) << why;
    EXPECT_NE(why.find("use a longer observe.density_interval_us"), std::string::npos) << why;
    c.observe.outputs = {"contacts"};  // not asked for: not counted
    EXPECT_EQ(estimate_cost(c, demand_of_case(c), false).density_samples, 0.0);
}

// 2000 grains of 15 um at 4.6e-6 g/min (3000 s) ended in "grain 1691 has left
// its cell unnoticed": the fast engine's falling frame had lost precision.
TEST(CostEstimate, InsertionsBeyondTheFastEnginesPrecisionAreRefusedWithTheLimit) {
    model::Case c = with_grains(1000000, 0.001);  // 6900 s of insertion
    const std::string msg = refusal(c);
    EXPECT_NE(msg.find("with run.engine = \"fast\""), std::string::npos) << msg;
    EXPECT_NE(msg.find("powder.grains = 1000000"), std::string::npos) << msg;
    EXPECT_NE(msg.find("process.deposition_rate_g_min = 0.001"), std::string::npos) << msg;
    EXPECT_NE(msg.find("for grains of r = 15 um"), std::string::npos) << msg;
    const CostEstimate e = estimate_cost(c, demand_of_case(c), false);
    EXPECT_GT(e.precision_limit_s, 60.0);  // ~83 s for 15 um grains
    EXPECT_LT(e.precision_limit_s, 100.0);
    c.run.engine = model::EngineKind::reference;  // no falling frame: it runs
    EXPECT_EQ(refusal(c), "");
}

TEST(CostEstimate, RunsThatDoNotFitTheMemoryAreRefusedWithTheEstimate) {
    const model::Case c = with_grains(100000000);
    const CostEstimate e = estimate_cost(c, demand_of_case(c), false);
    EXPECT_GT(e.bytes, 100000000.0 * FastEngine::bytes_per_grain());
    MachineLimits small;
    small.memory_bytes = 8e9;
    const std::string msg = refusal(c, small);
    EXPECT_NE(msg.find("needs about "), std::string::npos) << msg;
    EXPECT_NE(msg.find("GB of memory (allowed: at most 8 GB"), std::string::npos) << msg;
}

// The README measured 173 MiB of peak memory for 10^6 fast-engine grains.
TEST(CostEstimate, MemoryEstimateIsNearTheMeasuredPeak) {
    const model::Case c = with_grains(1000000);
    const double bytes = estimate_cost(c, demand_of_case(c), false).bytes;
    EXPECT_GT(bytes, 0.5 * 173 * 1048576.0);
    EXPECT_LT(bytes, 2.0 * 173 * 1048576.0);
}

TEST(CostEstimate, RunsOfYearsAreRefusedWithTheEstimate) {
    model::Case c = with_grains(1000000);
    c.run.engine = model::EngineKind::reference;
    c.run.timestep_factor = 0.001;
    const std::string msg = refusal(c);
    EXPECT_NE(msg.find("would take about"), std::string::npos) << msg;
    EXPECT_NE(msg.find("days"), std::string::npos) << msg;
    EXPECT_NE(msg.find("run.engine = \"fast\""), std::string::npos) << msg;
    c.run.engine = model::EngineKind::fast;  // steps only inside contacts: hours, not months
    EXPECT_EQ(refusal(c), "");
}

TEST(CostEstimate, StepGridsBeyondTwoToTheFiftyAreRefused) {
    model::Case c = with_grains(100000000, 0.001, 75.0);  // 8.7e7 s of insertion
    c.run.engine = model::EngineKind::reference;
    c.run.timestep_factor = 0.001;
    const std::string msg = refusal(c);
    EXPECT_NE(msg.find("2^50"), std::string::npos) << msg;
}

// The estimate is an order of magnitude: events and time against a real run.
TEST(CostEstimate, FastEngineEventsAreEstimatedWithinAFactorOfTwo) {
    for (double radius_um : {15.0, 45.0, 75.0}) {
        const model::Case c = with_grains(2000, 50.0, radius_um);
        const CostEstimate e = estimate_cost(c, demand_of_case(c), false);
        const RunResult r = run_case(c);
        const double events = static_cast<double>(r.stats.events);
        EXPECT_GT(e.events, 0.5 * events) << radius_um;
        EXPECT_LT(e.events, 2.0 * events) << radius_um;
    }
}

TEST(CostEstimate, DescribeGivesTimeAndMemory) {
    CostEstimate e;
    e.seconds = 2700;
    e.bytes = 14.1e9;
    EXPECT_EQ(describe(e), "~45 min, ~14.1 GB of memory");
}

// The work the estimate predicts against a run's counted work (deterministic
// counts, never wall time): contacts and the contact stepper's grain-steps
// within a factor of 2, for both contact laws, a polydisperse powder, the
// densest and a sparse point and the annular nozzle (measured at 10 000
// grains: 0.63-1.06 of the counts, 0.62 at 4000 grains; before, the Hertz-Mindlin grain-steps were
// 0.15-0.38 of them and a sparse point's contacts 20 times too many).
TEST(CostEstimate, ContactWorkIsEstimatedWithinAFactorOfTwo) {
    const std::vector<std::vector<std::string>> variants = {{},
                                                            {"contact.model=hertz_mindlin"},
                                                            {"powder.size_distribution=lognormal"},
                                                            {"process.carrier_gas_l_min=2",
                                                             "contact.model=hertz_mindlin", "contact.restitution=0.7"},
                                                            {"powder.radius_um=45", "process.deposition_rate_g_min=20"},
                                                            {"nozzle.preset=annular_example"}};
    for (const auto& sets : variants) {
        const std::string name = joined(sets);
        const model::Case c = case_with({"powder.grains=4000"}, sets);
        const CostEstimate e = estimate_cost(c, demand_of_case(c), false);
        RunOptions o;
        o.keep_contacts = false;
        const RunResult r = run_case(c, o);
        const double contacts = static_cast<double>(r.contacts);
        const double grain_steps = static_cast<double>(r.stats.grain_steps);
        EXPECT_GT(e.contacts, contacts / 2.0) << name;
        EXPECT_LT(e.contacts, contacts * 2.0) << name;
        EXPECT_GT(e.grain_steps, grain_steps / 2.0) << name;
        EXPECT_LT(e.grain_steps, grain_steps * 2.0) << name;
    }
}

// With gas drag: against runs measured on the project's machine (2 cores). `dedstream run` of 10^6
// grains at the default case with the jets took 153 s of wall time (196 s of CPU: the recorder's walk
// of the paths runs on the second core) and 1653 MiB at its peak (the kept crossings); the reference
// engine with the jets at the densest point (2 L/min), 1270 s for 10^4 grains (bench/gas_cost, scaled
// from 100). Without the drag terms both estimates are 11-12x short.
TEST(CostEstimate, WithGasDragTheEstimateIsNearTheMeasuredRuns) {
    model::Case c = with_grains(1000000);
    c.gas.model = model::GasModel::jets;
    const CostEstimate fast = estimate_cost(c, demand_of_case(c), false);
    EXPECT_GT(fast.seconds, 0.5 * 153.0);
    EXPECT_LT(fast.seconds, 2.0 * 153.0);
    EXPECT_GT(fast.bytes, 0.5 * 1653 * 1048576.0);
    EXPECT_LT(fast.bytes, 2.0 * 1653 * 1048576.0);
    model::Case r = with_grains(10000);
    r.gas.model = model::GasModel::jets;
    r.process.carrier_gas_m3_s = 2.0 * units::litre_per_min;
    r.run.engine = model::EngineKind::reference;
    const CostEstimate ref = estimate_cost(r, demand_of_case(r), false);
    EXPECT_GT(ref.seconds, 0.5 * 1270.0);
    EXPECT_LT(ref.seconds, 2.0 * 1270.0);
}
