// Micro-benchmarks of the hot kernels (Google Benchmark).
//   build/bench/kernels_bench
#include <benchmark/benchmark.h>

#include <algorithm>
#include <bit>
#include <vector>

#include "dedstream/contact/contact_law.hpp"
#include "dedstream/core/radix_sort.hpp"
#include "dedstream/core/random.hpp"
#include "dedstream/engines/time_stepper.hpp"
#include "dedstream/engines/two_grain_impact.hpp"
#include "dedstream/model/presets.hpp"

using namespace dedstream;

static void BM_CundallStrackStep(benchmark::State& state) {
    contact::ContactState s;
    contact::PairKinematics k;
    k.radius_i = k.radius_j = 15e-6;
    k.position_j = {30e-6 - 1e-8, 1e-7, 0};
    k.velocity_j = {-1, 0.5, 0.1};
    const contact::PairProperties p{3.12e6, 0.9e6, 0.3};
    for (auto _ : state) {
        auto f = contact::cundall_strack_step(s, k, p, 3e-9);
        benchmark::DoNotOptimize(f);
    }
}
BENCHMARK(BM_CundallStrackStep);

// Free flight of N grains (no contacts): the drift loop and list upkeep.
static void BM_StepFreeFlight(benchmark::State& state) {
    struct Null final : observe::Observer {
    } null;
    engines::StepperConfig c;
    c.timestep_s = 3e-9;
    c.gravity_m_s2 = {0, 0, 9.81};
    c.law = contact::make_contact_law(model::default_case());
    c.density_kg_m3 = 8170;
    c.max_radius_m = 15e-6;
    engines::TimeStepper s(c, null);
    RandomGenerator rng(1, RandomStream::grain_placement);
    const auto n = static_cast<int>(state.range(0));
    for (int i = 0; i < n;) {
        const Vec3 p{rng.uniform(0, 0.02), rng.uniform(0, 0.02), rng.uniform(0, 0.02)};
        if (!s.overlaps_any(p, 15e-6)) s.add_grain(i++, p, {0, 0, 9.4}, 15e-6);  // an overlap would explode
    }
    const auto rebuilds_before = s.neighbour_rebuilds();
    for (auto _ : state) s.step();
    state.counters["rebuilds_per_step"] =
        static_cast<double>(s.neighbour_rebuilds() - rebuilds_before) / static_cast<double>(state.iterations());
    state.counters["grain_steps_per_s"] =
        benchmark::Counter(static_cast<double>(n) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StepFreeFlight)->Arg(1000)->Arg(10000)->Arg(100000);

static void BM_TwoGrainImpact(benchmark::State& state) {
    engines::ImpactSetup s;
    s.contact_case = model::default_case();
    s.impact_parameter = 0.6;
    for (auto _ : state) benchmark::DoNotOptimize(engines::simulate_impact(s));
}
BENCHMARK(BM_TwoGrainImpact);

// The caustic's sort of a plane's squared radii (observe/stream_report.cpp): std::sort against the radix sort
// it uses, on N crossings of a uniform spot (--benchmark_filter=Sort). Sixteen spots in turn: sorting the same
// one again and again, the branch predictor learns its comparisons (std::sort of 1000 took 6 us, not 30-40).
namespace {
struct Radius {
    double r2;
    std::uint32_t index;
};
std::vector<std::vector<Radius>> spots_radii(std::size_t n) {
    RandomGenerator rng(2, RandomStream::grain_placement);
    std::vector<std::vector<Radius>> spots(16, std::vector<Radius>(n));
    for (std::vector<Radius>& radii : spots)
        for (std::size_t k = 0; k < n; ++k) {
            const double x = 1e-3 * (rng.uniform() - 0.5), y = 1e-3 * (rng.uniform() - 0.5);
            radii[k] = {x * x + y * y, static_cast<std::uint32_t>(k)};
        }
    return spots;
}
}  // namespace

static void BM_SortRadiiStdSort(benchmark::State& state) {
    const auto spots = spots_radii(static_cast<std::size_t>(state.range(0)));
    std::vector<Radius> work;
    std::size_t next = 0;
    for (auto _ : state) {
        work = spots[next++ % spots.size()];
        std::sort(work.begin(), work.end(), [](const Radius& a, const Radius& b) { return a.r2 < b.r2; });
        benchmark::DoNotOptimize(work.data());
    }
}
BENCHMARK(BM_SortRadiiStdSort)->Arg(1000)->Arg(100000);

static void BM_SortRadiiRadix(benchmark::State& state) {
    const auto spots = spots_radii(static_cast<std::size_t>(state.range(0)));
    std::vector<Radius> work, spare;
    std::size_t next = 0;
    for (auto _ : state) {
        work = spots[next++ % spots.size()];
        radix_sort_by_key(work, spare, [](const Radius& r) { return std::bit_cast<std::uint64_t>(r.r2); });
        benchmark::DoNotOptimize(work.data());
    }
}
BENCHMARK(BM_SortRadiiRadix)->Arg(1000)->Arg(100000);

BENCHMARK_MAIN();
