#include "dedstream/motion/flight_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dedstream/core/random.hpp"
#include "dedstream/model/presets.hpp"

using namespace dedstream;
using namespace dedstream::motion;

namespace {

const FlightLaw law(Vec3{0, 0, 9.81});

Vec3 parabola(const Vec3& x, const Vec3& v, double s) { return x + v * s + Vec3{0, 0, 9.81} * (0.5 * s * s); }

Vec3 random_vec(RandomGenerator& rng, double scale) {
    return {rng.uniform(-scale, scale), rng.uniform(-scale, scale), rng.uniform(-scale, scale)};
}

}  // namespace

TEST(FlightLaw, OfACaseIsStandardGravityDown) {
    const FlightLaw l = FlightLaw::of(model::default_case());
    EXPECT_EQ(l.gravity(), (Vec3{0, 0, 9.81}));
    EXPECT_EQ(l.acceleration_bound(), 0.0);
}

// A path started from a state passes through it and follows the parabola, in
// the lab and (as a straight line) in the falling frame.
TEST(FlightLaw, PathsAreTheParabolaThroughTheirState) {
    RandomGenerator rng(1, RandomStream::grain_placement);
    for (int n = 0; n < 500; ++n) {
        const Vec3 x = random_vec(rng, 1e-2), v = random_vec(rng, 10.0);
        const double t0 = rng.uniform(0.0, 5e-3), s = rng.uniform(0.0, 3e-3);
        const FreeFlight f = law.start(t0, x, v);
        EXPECT_LT(norm(law.position(f, t0 + s) - parabola(x, v, s)), 1e-15) << n;
        EXPECT_LT(norm(law.velocity(f, t0 + s) - (v + Vec3{0, 0, 9.81 * s})), 1e-13) << n;
        const FlightState a = law.advance(x, v, s);
        EXPECT_EQ(a.position, law.advance_position(x, v, s));
        EXPECT_EQ(a.velocity, law.advance_velocity(v, s));
        EXPECT_LT(norm(a.position - parabola(x, v, s)), 1e-17) << n;
        // Falling frame: X = x - g t^2 / 2 moves on a line.
        const Vec3 X0 = law.to_falling_frame(law.position(f, t0), t0);
        const Vec3 X1 = law.to_falling_frame(law.position(f, t0 + s), t0 + s);
        EXPECT_LT(norm(X1 - X0 - f.U * s), 1e-15) << n;
        EXPECT_LT(norm(law.falling_frame_position(f, t0 + s) - X1), 1e-15) << n;
    }
}

// On the step grid the leapfrog holds v(t - dt/2); the free velocity at t is
// half a step of gravity later.
TEST(FlightLaw, HalfStepVelocitiesAreHalfAStepOfGravityApart) {
    const FreeFlight f = law.start(1e-4, {1e-3, 2e-3, 3e-3}, {1.0, -2.0, 9.0});
    const double dt = 3e-9, t = 2e-4;
    const Vec3 half = law.half_step_velocity(f, t, dt);
    EXPECT_LT(norm(half - law.velocity(f, t - 0.5 * dt)), 1e-15);
    EXPECT_LT(norm(law.velocity_from_half_step(half, dt) - law.velocity(f, t)), 1e-14);
}

// leave_cell: the first exit from a box of a drifting frame, against brute
// force sampling of the path in that frame.
TEST(FlightLaw, LeaveCellMatchesBruteForceInADriftingFrame) {
    RandomGenerator rng(2, RandomStream::grain_placement);
    const Vec3 edge{480e-6, 480e-6, 60e-6}, drift{0.0, 0.0, 8.9};
    int crossings_checked = 0;
    for (int n = 0; n < 400; ++n) {
        const double t_now = rng.uniform(0.0, 2e-3);
        const Vec3 v = Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(8.0, 10.0)};
        // Start somewhere inside the cell at the origin of cell coordinates.
        const Vec3 y{rng.uniform(0, 1) * edge.x, rng.uniform(0, 1) * edge.y, rng.uniform(0, 1) * edge.z};
        const Vec3 x = y + drift * t_now;
        const FreeFlight f = law.start(t_now, x, v);
        const CellExit e = law.leave_cell(f, t_now, {0, 0, 0}, edge, drift);
        ASSERT_GE(e.axis, 0) << n;
        // Just before the exit every coordinate is inside; just after, the exit axis is beyond its wall.
        auto cell_coord = [&](double t) { return law.position(f, t) - drift * t; };
        const Vec3 before = cell_coord(t_now + e.tau * (1 - 1e-9));
        const Vec3 after = cell_coord(t_now + e.tau * (1 + 1e-6) + 1e-15);
        const double b[3] = {before.x, before.y, before.z}, a[3] = {after.x, after.y, after.z};
        const double hi[3] = {edge.x, edge.y, edge.z};
        for (int k = 0; k < 3; ++k) {
            EXPECT_GE(b[k], -1e-15) << n;
            EXPECT_LE(b[k], hi[k] + 1e-15) << n;
        }
        if (e.side > 0)
            EXPECT_GT(a[e.axis], hi[e.axis]) << n;
        else
            EXPECT_LT(a[e.axis], 0.0) << n;
        // No earlier exit: sample the interval densely.
        for (int s = 1; s < 200; ++s) {
            const Vec3 p = cell_coord(t_now + e.tau * s / 200.0);
            EXPECT_TRUE(p.x >= -1e-15 && p.x <= edge.x + 1e-15 && p.y >= -1e-15 && p.y <= edge.y + 1e-15 &&
                        p.z >= -1e-15 && p.z <= edge.z + 1e-15)
                << n << " " << s;
        }
        ++crossings_checked;
    }
    EXPECT_EQ(crossings_checked, 400);
}

// touch_after: the first instant two free grains are a contact distance
// apart, or negative when they never are.
TEST(FlightLaw, TouchAfterIsTheFirstContactOfTwoFreePaths) {
    RandomGenerator rng(3, RandomStream::grain_placement);
    const double R = 30e-6;
    int touching = 0, missing = 0;
    for (int n = 0; n < 2000; ++n) {
        const double t_now = rng.uniform(0.0, 1e-3);
        const Vec3 xi = random_vec(rng, 2e-4), xj = random_vec(rng, 2e-4);
        if (norm(xj - xi) <= R) continue;
        // Half the pairs aimed at each other (to touch or graze), half random.
        const Vec3 vi = random_vec(rng, 3.0);
        const Vec3 vj = n % 2 ? random_vec(rng, 3.0) : vi + normalized(xi - xj) * 2.0 + random_vec(rng, 0.3);
        const FreeFlight fi = law.start(t_now, xi, vi), fj = law.start(t_now, xj, vj);
        const double s = law.touch_after(fi, fj, t_now, R);
        auto gap = [&](double t) { return norm(law.position(fj, t) - law.position(fi, t)) - R; };
        if (s < 0) {
            ++missing;
            for (int k = 1; k <= 400; ++k) EXPECT_GT(gap(t_now + 1e-3 * k / 400.0), -1e-15) << n;
        } else {
            ++touching;
            EXPECT_NEAR(gap(t_now + s), 0.0, 1e-13) << n;
            for (int k = 0; k < 100; ++k) EXPECT_GT(gap(t_now + s * k / 100.0), -1e-15) << n;
        }
    }
    EXPECT_GT(touching, 50);
    EXPECT_GT(missing, 50);
}

// The cells' reject, two pairs at a time: a lane it rejects is a pair
// touch_after finds no touch for (it never hides a touch), and it rejects
// exactly the pairs apart now that recede or pass by (classified here in long
// double; pairs within 1e-9 of either boundary are not judged).
TEST(FlightLaw, TouchCandidatesRejectThePairsThatRecedeOrPassByAndNoOther) {
    RandomGenerator rng(31, RandomStream::grain_placement);
    int rejected = 0, kept = 0, touches_kept = 0;
    for (int n = 0; n < 20000; ++n) {
        const double t_now = rng.uniform(0.0, 2e-3);
        const double ri = rng.uniform(10e-6, 40e-6);
        const FreeFlight fi = law.start(t_now, random_vec(rng, 3e-4), random_vec(rng, 3.0));
        FlightPair pair;
        FreeFlight fj[2];
        double rj[2];
        for (int lane = 0; lane < 2; ++lane) {
            const Vec3 x = law.position(fi, t_now) + random_vec(rng, 3e-4);
            // A third aimed at grain i (to touch or graze), the rest random.
            const Vec3 v = n % 3 == 0 ? law.velocity(fi, t_now) + normalized(law.position(fi, t_now) - x) * 2.0 +
                                            random_vec(rng, 0.2)
                                      : random_vec(rng, 3.0);
            fj[lane] = law.start(t_now, x, v);
            rj[lane] = rng.uniform(10e-6, 40e-6);
            pair.set(lane, fj[lane], rj[lane]);
        }
        const unsigned candidates = FlightLaw::touch_candidates(fi, ri, pair, t_now);
        for (int lane = 0; lane < 2; ++lane) {
            const bool candidate = (candidates >> lane) & 1u;
            const double s = law.touch_after(fi, fj[lane], t_now, ri + rj[lane]);
            if (!candidate) {  // never hides a touch
                EXPECT_LT(s, 0.0) << n << " lane " << lane;
            }
            using LD = long double;
            LD d[3], w[3];
            const Vec3 D = (fj[lane].P - fi.P) + (fj[lane].U - fi.U) * t_now, W = fj[lane].U - fi.U;
            d[0] = D.x, d[1] = D.y, d[2] = D.z, w[0] = W.x, w[1] = W.y, w[2] = W.z;
            const LD R = static_cast<LD>(ri) + static_cast<LD>(rj[lane]);
            const LD dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2], dw = d[0] * w[0] + d[1] * w[1] + d[2] * w[2],
                     ww = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
            const LD c = dd - R * R, miss2 = dd - dw * dw / ww;  // the closest approach's squared distance
            const bool borderline = std::fabs(c) < 1e-9L * R * R || std::fabs(dw) < 1e-9L * std::sqrt(dd * ww) ||
                                    std::fabs(miss2 - R * R) < 1e-9L * R * R;
            if (borderline) continue;
            const bool should_reject = c > 0 && (dw > 0 || miss2 > R * R);
            EXPECT_EQ(candidate, !should_reject) << n << " lane " << lane;
            (candidate ? kept : rejected) += 1;
            if (candidate && s >= 0.0) ++touches_kept;
        }
    }
    EXPECT_GT(rejected, 10000);
    EXPECT_GT(kept, 1000);
    EXPECT_GT(touches_kept, 500);
}

// Which lanes overlap a sphere: exactly the scalar test's verdict on each lane's own flight.
TEST(FlightLaw, OverlappingLanesAreTheScalarTestsVerdicts) {
    RandomGenerator rng(32, RandomStream::grain_placement);
    int inside = 0, outside = 0;
    for (int n = 0; n < 20000; ++n) {
        const double t = rng.uniform(0.0, 2e-3), r = rng.uniform(10e-6, 40e-6);
        const Vec3 X = random_vec(rng, 1e-4);
        FlightPair pair;
        FreeFlight f[2];
        double rl[2];
        for (int lane = 0; lane < 2; ++lane) {
            f[lane] = law.start(t, X + random_vec(rng, 8e-5), random_vec(rng, 3.0));
            rl[lane] = rng.uniform(10e-6, 40e-6);
            pair.set(lane, f[lane], rl[lane]);
        }
        const unsigned lanes = FlightLaw::overlapping(pair, X, r, t);
        for (int lane = 0; lane < 2; ++lane) {
            const double reach = r + rl[lane];
            const bool scalar = norm2(law.falling_frame_position(f[lane], t) - X) < reach * reach;
            EXPECT_EQ(((lanes >> lane) & 1u) != 0, scalar) << n << " lane " << lane;
            (scalar ? inside : outside) += 1;
        }
    }
    EXPECT_GT(inside, 2000);
    EXPECT_GT(outside, 2000);
}

TEST(FlightLaw, TimeToExitIsFromNowAlongThePath) {
    const DomainBox box{10e-3, -1e-3, 20e-3};
    const FreeFlight f = law.start(1e-3, {0, 0, 5e-3}, {0, 0, 10.0});
    const double tau = law.time_to_exit(f, 1e-3, box);
    EXPECT_NEAR(law.position(f, 1e-3 + tau).z, 20e-3, 1e-15);
    EXPECT_EQ(law.time_to_exit(f, 1e-3, box), time_to_exit({0, 0, 5e-3}, {0, 0, 10.0}, law.gravity(), box));
}
