#include "dedstream/engines/time_stepper.hpp"
#include "engines/stepper_test_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dedstream/core/random.hpp"
#include "dedstream/observe/measurements.hpp"

using namespace dedstream;
using namespace dedstream::engines;
using dedstream::engines::test_support::inconel_stepper_config;

namespace {

struct Recorder final : observe::Observer {
    std::vector<observe::ContactRecord> began, ended;
    void on_contact_began(const observe::ContactRecord& c) override { began.push_back(c); }
    void on_contact_ended(const observe::ContactRecord& c) override { ended.push_back(c); }
};
}  // namespace

TEST(TimeStepper, FreeFlightIsTheExactParabolaToRoundOff) {
    const double dt = 3e-9;
    const Vec3 g{0, 0, 9.81};
    Recorder rec;
    TimeStepper s(inconel_stepper_config(dt, g), rec);
    const Vec3 x0{1e-3, -2e-3, 0}, v0{-0.5, 0.3, 9.4};
    s.add_grain(0, x0, v0 - g * (0.5 * dt), 15e-6);  // half-step velocity
    const int steps = 500000;
    for (int i = 0; i < steps; ++i) s.step();
    const double t = steps * dt;
    const Vec3 exact = x0 + v0 * t + g * (0.5 * t * t);
    const Vec3 got = s.grains().position(0);
    EXPECT_LT(norm(got - exact), 1e-12) << "error " << norm(got - exact) << " m after " << steps << " steps";
    // The velocity takes 5e5 additions of g dt to ~9.4 m/s, each rounding by up
    // to half an ulp (9e-16): round-off is at most 4.4e-10 m/s.
    EXPECT_LT(norm(s.grains().velocity(0) - (v0 + g * (t - 0.5 * dt))), 4.4e-10);
    EXPECT_GT(s.neighbour_rebuilds(), 0);
}

TEST(TimeStepper, ReportsTheExactOnsetInstantAndPoint) {
    const double dt = 1e-9;
    Recorder rec;
    TimeStepper s(inconel_stepper_config(dt), rec);
    // Grain 1 approaches grain 0 along -x with an offset in y; touch when |d| = 30 um.
    const double b = 12e-6, gap_x = std::sqrt(30e-6 * 30e-6 - b * b);
    const double v = 2.0, t_touch = 7.3 * dt;
    s.add_grain(0, {0, 0, 0}, {}, 15e-6);
    s.add_grain(1, {gap_x + v * t_touch, b, 0}, {-v, 0, 0}, 15e-6);
    while (rec.began.empty()) s.step();
    EXPECT_NEAR(rec.began[0].onset_time_s, t_touch, 1e-6 * dt);
    const Vec3 n = normalized(Vec3{gap_x, b, 0});
    EXPECT_NEAR(norm(rec.began[0].point - n * 15e-6), 0.0, 1e-15);
    EXPECT_EQ(rec.began[0].velocity_before_j, (Vec3{-v, 0, 0}));
}

TEST(TimeStepper, ThreeGrainChainConservesMomentumAndEnergy) {
    // Newton's cradle with a small gap: grain 0 hits 1, which hits 2; the
    // second contact overlaps the first in time. Every contact ends; momentum
    // is exact, energy converges.
    for (double dt : {3e-10, 3e-11}) {
        Recorder rec;
        TimeStepper s(inconel_stepper_config(dt), rec);
        s.add_grain(0, {-30.01e-6, 0, 0}, {1.0, 0, 0}, 15e-6);
        s.add_grain(1, {0, 0, 0}, {}, 15e-6);
        s.add_grain(2, {30.0e-6 + 1e-12, 0, 0}, {}, 15e-6);
        for (int i = 0; i < 400000 && rec.ended.size() < 2; ++i) s.step();
        for (int i = 0; i < 1000; ++i) s.step();
        ASSERT_GE(rec.ended.size(), 2u);
        const auto& g = s.grains();
        double px = 0, e = 0;
        for (std::size_t i = 0; i < 3; ++i) {
            px += g.mass(i) * g.vx[i];
            e += 0.5 * g.mass(i) * norm2(g.velocity(i));
        }
        const double m = g.mass(0);
        EXPECT_NEAR(px / m, 1.0, 1e-12);
        EXPECT_NEAR(e / (0.5 * m), 1.0, dt < 1e-10 ? 1e-3 : 1e-2);
        EXPECT_GT(g.vx[2], 0.5);  // the impulse went down the chain
        EXPECT_EQ(s.active_contacts(), 0u);
    }
}

TEST(TimeStepper, NeighbourListFindsExactlyTheOverlapsThatBruteForceFinds) {
    // A dense random gas (no gravity, no box) over many rebuilds: before each
    // step the overlapping pairs by brute force must equal the stepper's
    // contacts after that step.
    Recorder rec;
    TimeStepper s(inconel_stepper_config(2e-9), rec);
    RandomGenerator rng(9, RandomStream::grain_placement);
    const int n = 300;
    const double box = 400e-6;
    int added = 0;
    while (added < n) {
        const Vec3 p{rng.uniform(0, box), rng.uniform(0, box), rng.uniform(0, box)};
        if (s.overlaps_any(p, 15e-6)) continue;
        const Vec3 v{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)};
        s.add_grain(added++, p, v, 15e-6);
    }
    long checked_overlaps = 0;
    for (int step = 0; step < 6000; ++step) {
        const auto& g = s.grains();
        std::size_t brute = 0;
        for (std::size_t i = 0; i < g.size(); ++i)
            for (std::size_t j = i + 1; j < g.size(); ++j)
                if (norm2(g.position(j) - g.position(i)) < 30e-6 * 30e-6) ++brute;
        s.step();
        ASSERT_EQ(s.active_contacts(), brute) << "step " << step;
        checked_overlaps += static_cast<long>(brute);
    }
    EXPECT_GT(checked_overlaps, 100);
    EXPECT_GT(s.neighbour_rebuilds(), 5);
    EXPECT_GT(rec.ended.size(), 20u);
}

namespace {
// A uniform extra acceleration through the body-force hook, as a drag or a
// field force would add its kick.
struct UniformPush final : motion::BodyForce {
    Vec3 a;
    mutable int calls = 0;
    explicit UniformPush(Vec3 acc) : a(acc) {}
    void kick(GrainStore& g, double, double dt) const override {
        ++calls;
        for (std::size_t i = 0; i < g.size(); ++i)
            if (g.alive[i]) g.set_velocity(i, g.velocity(i) + a * dt);
    }
};
}  // namespace

// The stepper applies a body force once per step, in the kick: with a uniform
// push the path is the parabola of g + a (and without it, of g alone).
TEST(TimeStepper, BodyForceHookKicksEveryGrainOncePerStep) {
    const double dt = 3e-9;
    const Vec3 g{0, 0, 9.81}, push{120.0, -40.0, 5.0};
    const UniformPush force(push);
    StepperConfig config = inconel_stepper_config(dt, g);
    config.body_force =
        std::shared_ptr<const dedstream::motion::BodyForce>(std::shared_ptr<void>(), &force);  // not owned
    Recorder rec;
    TimeStepper s(config, rec);
    const Vec3 x0{1e-3, -2e-3, 0}, v0{-0.5, 0.3, 9.4};
    const Vec3 a = g + push;
    s.add_grain(0, x0, v0 - a * (0.5 * dt), 15e-6);
    const int steps = 100000;
    for (int i = 0; i < steps; ++i) s.step();
    EXPECT_EQ(force.calls, steps);
    const double t = steps * dt;
    EXPECT_LT(norm(s.grains().position(0) - (x0 + v0 * t + a * (0.5 * t * t))), 1e-12);
}

// An emptied stepper drops its dead slots when it jumps ahead (the fast
// engine's stepper empties and refills thousands of times): a grain added
// then takes the first slot and flies as in a new stepper, bit for bit.
TEST(TimeStepper, AnEmptiedStepperStartsAfreshWhenItJumpsAhead) {
    const double dt = 3e-9;
    const Vec3 g{0, 0, 9.81};
    Recorder rec;
    TimeStepper used(inconel_stepper_config(dt, g), rec);
    for (std::int64_t id = 0; id < 5; ++id) used.add_grain(id, {1e-3 * static_cast<double>(id), 0, 0}, {}, 15e-6);
    for (int i = 0; i < 10; ++i) used.step();
    for (std::size_t slot = 0; slot < 5; ++slot) used.remove_grain(slot);
    used.skip_to_step(1000);
    EXPECT_EQ(used.grains().size(), 0u);
    const Vec3 x0{1e-3, -2e-3, 0}, v0{-0.5, 0.3, 9.4};
    EXPECT_EQ(used.add_grain(7, x0, v0, 15e-6), 0u);

    Recorder rec_new;
    TimeStepper fresh(inconel_stepper_config(dt, g), rec_new);
    fresh.skip_to_step(1000);
    fresh.add_grain(7, x0, v0, 15e-6);
    for (int i = 0; i < 1000; ++i) {
        used.step();
        fresh.step();
    }
    EXPECT_EQ(used.grains().position(0), fresh.grains().position(0));
    EXPECT_EQ(used.grains().velocity(0), fresh.grains().velocity(0));
    EXPECT_EQ(used.grains_in_flight(), 1u);
}
