#include "dedstream/observe/waist.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/random.hpp"
#include "dedstream/observe/stream_report.hpp"

using namespace dedstream;
using namespace dedstream::observe;

namespace {

// A stream whose spot is narrowest at z_waist: grains leave a ring of radius
// 4 mm at z = 0 in straight lines through jittered points of a disc at the
// waist (no gravity), so d86(z) is a rounded V about it.
StreamReport cone(double z_waist, double plane_step, std::uint64_t seed, std::int64_t n = 3000) {
    const motion::FlightLaw no_gravity(Vec3{0, 0, 0});
    TrajectoryRecorder rec(no_gravity, n, {});
    RandomGenerator rng(seed, RandomStream::grain_placement);
    const double jitter = 0.3e-3;
    for (std::int64_t g = 0; g < n; ++g) {
        const double a = 2 * pi * rng.uniform(), b = 2 * pi * rng.uniform(), r = jitter * std::sqrt(rng.uniform());
        const Vec3 start{4e-3 * std::cos(a), 4e-3 * std::sin(a), 0.0};
        const Vec3 through{r * std::cos(b), r * std::sin(b), z_waist};
        const Vec3 v = (through - start) * (10.0 / z_waist);
        rec.on_grain_inserted(g, 0.0, start, v, 15e-6);
        rec.on_free_flight(g, 0.0, start, v);
        rec.on_grain_left(g, 3e-3, {}, {});
    }
    rec.finish();
    CollidedFraction none({}, n);
    StreamReportSettings s;
    for (int k = 1; k * plane_step <= 20e-3 + 1e-12; ++k) s.caustic_planes_m.push_back(k * plane_step);
    s.density_kg_m3 = 8170;
    s.work_plane.insertion_rate_per_s = 1e6;
    s.flight_time_s = 1e-3;
    s.seed = seed;
    return make_stream_report(rec, none, s);
}

}  // namespace

TEST(Waist, TheParabolasVertexIsExactForAParabola) {
    auto d = [](double z) { return 2.0 + 3.0 * (z - 1.37) * (z - 1.37); };
    const Vertex v = parabola_vertex(1.0, d(1.0), 1.25, d(1.25), 1.5, d(1.5));
    EXPECT_NEAR(v.z, 1.37, 1e-12);
    EXPECT_NEAR(v.d, 2.0, 1e-12);
    const Vertex uneven = parabola_vertex(1.0, d(1.0), 1.3, d(1.3), 1.45, d(1.45));
    EXPECT_NEAR(uneven.z, 1.37, 1e-12);
    // Collinear or concave points: the middle point.
    EXPECT_EQ(parabola_vertex(0, 1, 1, 1, 2, 1).z, 1.0);
}

TEST(Waist, ASmallestD86AtTheDomainsEdgeIsNoWaist) {
    const std::vector<double> z = {1, 2, 3, 4, 5};
    const Waist falling = waist_of(z, {5, 4, 3, 2, 1});
    EXPECT_TRUE(falling.outside_domain);
    EXPECT_TRUE(std::isnan(falling.z_m));
    EXPECT_EQ(falling.plane, 4u);
    EXPECT_TRUE(waist_of(z, {1, 2, 3, 4, 5}).outside_domain);
    // Planes without a spot (behind a wall) do not count as the domain's edge.
    const Waist walled = waist_of({1, 2, 3, 4, 5, 6}, {5, 3, 2, 3, NAN, NAN});
    EXPECT_FALSE(walled.outside_domain);
    EXPECT_NEAR(walled.z_m, 3.0, 1e-12);
    EXPECT_TRUE(waist_of({1, 2, 3, 4, 5, 6}, {5, 4, 3, 2, NAN, NAN}).outside_domain);
}

// The waist moved 0.4 mm when the planes were refined (the grid plane of the
// smallest d86): the parabola's vertex does not, within its error.
TEST(Waist, ThePlaneSpacingDoesNotMoveTheWaist) {
    const double z_waist = 12.37e-3;  // between the 0.25 mm planes
    const StreamReport coarse = cone(z_waist, 0.25e-3, 5), fine = cone(z_waist, 0.05e-3, 5);
    const Waist &a = coarse.caustic.waist, &b = fine.caustic.waist;
    ASSERT_TRUE(std::isfinite(a.z_m) && std::isfinite(b.z_m));
    const double se = std::hypot(a.z_standard_error_m, b.z_standard_error_m);
    EXPECT_NEAR(a.z_m, b.z_m, 2.0 * se) << "coarse " << a.z_m << " fine " << b.z_m << " se " << se;
    // (The narrowest spot lies a little above z_waist: there the jitter disc, scaled by z / z_waist, is smaller,
    // while the ring has not yet closed. So the fine planes, not z_waist, are the reference.)
    EXPECT_NEAR(a.z_m, z_waist, 0.2e-3);
    EXPECT_NEAR(a.d86_m, b.d86_m, 3.0 * std::hypot(a.d86_standard_error_m, b.d86_standard_error_m));
}

// The bootstrap's standard errors match the spread of the waist over
// independent streams (20 of them: the SD of 20 values is known to ~16 %).
TEST(Waist, BootstrapErrorsMatchTheSpreadOverIndependentStreams) {
    std::vector<double> z, d, se_z, se_d;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        const Waist w = cone(12.37e-3, 0.25e-3, seed, 1500).caustic.waist;
        ASSERT_TRUE(std::isfinite(w.z_m));
        z.push_back(w.z_m);
        d.push_back(w.d86_m);
        se_z.push_back(w.z_standard_error_m);
        se_d.push_back(w.d86_standard_error_m);
    }
    auto sd = [](const std::vector<double>& x) {
        double m = 0, s = 0;
        for (double v : x) m += v / static_cast<double>(x.size());
        for (double v : x) s += (v - m) * (v - m);
        return std::sqrt(s / static_cast<double>(x.size() - 1));
    };
    auto mean = [](const std::vector<double>& x) {
        double m = 0;
        for (double v : x) m += v / static_cast<double>(x.size());
        return m;
    };
    EXPECT_NEAR(mean(se_z) / sd(z), 1.0, 0.5) << "reported " << mean(se_z) << " spread " << sd(z);
    EXPECT_NEAR(mean(se_d) / sd(d), 1.0, 0.5) << "reported " << mean(se_d) << " spread " << sd(d);
}

TEST(Waist, TheResamplesAreTheSameWhateverIsAskedOfThem) {
    PlaneRadii p;
    for (std::uint32_t i = 0; i < 100; ++i) {
        p.r2.push_back(1e-8 * i);
        p.sample_index.push_back(i);
    }
    const std::vector<double> mass(100, 1.0);
    const auto a = resampled_d86({p}, mass, 7, 50), b = resampled_d86({p, p}, mass, 7, 50);
    for (std::size_t k = 0; k < 50; ++k) {
        EXPECT_EQ(a[k][0], b[k][0]);
        EXPECT_EQ(b[k][0], b[k][1]) << "the same weights at every plane";
    }
    // Unit weights give the plane's own d86 (the 87th of 100 radii: 86.5 % of the mass).
    EXPECT_NE(a[0][0], a[1][0]) << "resamples differ";
}

// The resamples' fast path (counts looked up by the draws' top bits, weighted masses drawn once, sixteen resamples
// summed side by side as vectors, running sums kept every 16 crossings and the search finished by adding again)
// against the plain computation it replaced: Poisson(1) counts by comparing uniform() with the cdf, one running
// sum per resample, std::lower_bound. Equal to the last bit, over uneven masses, a shuffled sample order, more
// resamples than a multiple of sixteen, planes that miss some grains or hold fewer crossings than a stretch of
// kept sums (or a whole number of them), whether the resamples are kept or drawn again at each call.
TEST(Waist, ResampledD86IsThePlainSumsAndSearchBitForBit) {
    const std::size_t grains = 3000;
    RandomGenerator rng(3, RandomStream::grain_placement);
    std::vector<double> mass(grains);
    for (double& m : mass) m = 1e-12 * (0.5 + rng.uniform());
    const std::vector<std::size_t> sizes = {grains, grains - 50, 700, 64, 33, 16, 15, 1};
    std::vector<PlaneRadii> planes(sizes.size());
    for (std::size_t p = 0; p < planes.size(); ++p) {
        for (std::uint32_t i = 0; i < sizes[p]; ++i) {
            planes[p].r2.push_back(1e-9 * i * (1.0 + 0.1 * static_cast<double>(p)));
            planes[p].sample_index.push_back(static_cast<std::uint32_t>((i * 337 + p) % grains));
        }
    }
    const int resamples = 27;
    const auto kept = Resamples(mass, 11, resamples).d86(planes);
    const auto drawn = Resamples(mass, 11, resamples, 0).d86(planes);
    std::vector<double> cdf;
    for (double term = 0.36787944117144233, sum = 0.0; cdf.size() < 13; term /= static_cast<double>(cdf.size()))
        cdf.push_back(sum += term);
    for (int b = 0; b < resamples; ++b) {
        RandomGenerator draws(11, RandomStream::bootstrap, static_cast<std::uint64_t>(b));
        std::vector<double> w(grains);
        for (double& x : w) {
            const double u = draws.uniform();
            int k = 0;
            while (k < 13 && u >= cdf[static_cast<std::size_t>(k)]) ++k;
            x = k;
        }
        for (std::size_t p = 0; p < planes.size(); ++p) {
            std::vector<double> cum;
            double sum = 0.0;
            for (std::size_t i = 0; i < planes[p].r2.size(); ++i)
                cum.push_back(sum += w[planes[p].sample_index[i]] * mass[planes[p].sample_index[i]]);
            const double target = d86_fraction * sum * (1.0 - d86_slack);
            const auto i = static_cast<std::size_t>(std::lower_bound(cum.begin(), cum.end(), target) - cum.begin());
            const double plain = sum > 0.0 ? 2.0 * std::sqrt(planes[p].r2[std::min(i, cum.size() - 1)])
                                           : std::numeric_limits<double>::quiet_NaN();
            const auto at = static_cast<std::size_t>(b);
            if (std::isnan(plain)) {
                EXPECT_TRUE(std::isnan(kept[at][p]) && std::isnan(drawn[at][p])) << "resample " << b << ", plane " << p;
                continue;
            }
            EXPECT_EQ(kept[at][p], plain) << "resample " << b << ", plane " << p;
            EXPECT_EQ(drawn[at][p], plain) << "resample " << b << ", plane " << p << " (drawn again)";
        }
    }
}
