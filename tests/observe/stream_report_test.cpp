#include "dedstream/observe/stream_report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/helper_thread.hpp"
#include "dedstream/core/random.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/simulation.hpp"
#include "engines/paired_runs.hpp"

using namespace dedstream;
using namespace dedstream::observe;

namespace {

model::Case with(const std::vector<std::string>& sets) {
    toml::table t;
    for (const auto& s : sets) io::apply_override(t, s);
    return io::build_case(t);
}

// Every grain's entry time, as the engine reports it.
class EntryTimes final : public Observer {
public:
    explicit EntryTimes(std::int64_t grains) : times_s(static_cast<std::size_t>(grains), -1.0) {}
    void on_grain_inserted(std::int64_t grain, double time_s, const Vec3&, const Vec3&, double) override {
        times_s[static_cast<std::size_t>(grain)] = time_s;
    }
    std::vector<double> times_s;
};

}  // namespace

// A synthetic converging cone without gravity: grains start on a ring of
// radius 4 mm at z = 0 and fly in straight lines through (jittered) points
// near the axis at z = 10 mm. The caustic's waist is the plane through those
// points, and its d86 there is the jitter's.
TEST(StreamReport, TheWaistOfAConvergingConeIsAtItsFocus) {
    const motion::FlightLaw no_gravity(Vec3{0, 0, 0});
    constexpr std::int64_t n = 4000;
    TrajectoryRecorder rec(no_gravity, n, {});
    RandomGenerator rng(3, RandomStream::grain_placement);
    const double focus = 10e-3, jitter = 0.1e-3;
    for (std::int64_t g = 0; g < n; ++g) {
        const double a = 2 * pi * rng.uniform();
        const Vec3 start{4e-3 * std::cos(a), 4e-3 * std::sin(a), 0.0};
        const Vec3 through{jitter * (rng.uniform() - 0.5), jitter * (rng.uniform() - 0.5), focus};
        const Vec3 v = (through - start) * (10.0 / focus);  // 10 m/s axially
        rec.on_grain_inserted(g, 0.0, start, v, 15e-6);
        rec.on_free_flight(g, 0.0, start, v);
        rec.on_grain_left(g, 3e-3, {}, {});
    }
    rec.finish();
    CollidedFraction none({}, n);
    StreamReportSettings s;
    for (int k = 1; k <= 80; ++k) s.caustic_planes_m.push_back(k * 0.25e-3);
    s.density_kg_m3 = 8170;
    s.work_plane.insertion_rate_per_s = 1e6;
    s.flight_time_s = 1e-3;
    const StreamReport r = make_stream_report(rec, none, s);
    ASSERT_EQ(r.caustic.z_m.size(), 80u);
    // The waist: the parabola through the smallest d86 and its neighbours, about the focus (the cone is
    // symmetric about it, so the vertex sits there to within the bootstrap's error).
    EXPECT_FALSE(r.caustic.waist.outside_domain);
    EXPECT_NEAR(r.caustic.waist.z_m, focus, 3 * r.caustic.waist.z_standard_error_m + 1e-6);
    EXPECT_GT(r.caustic.waist.z_standard_error_m, 0.0);
    EXPECT_LT(r.caustic.waist.z_standard_error_m, 0.25e-3);
    // d86 of a uniform square of side L about its centre: the circle holding
    // 86.5 % of its area, pi R^2 - 4 (R^2 acos(L / 2R) - (L / 2) sqrt(R^2 - L^2 / 4))
    // = 0.865 L^2, has 2R = 1.0717 L; its standard error at 4000 grains is
    // 0.006 L (delta method and Monte Carlo alike): four of them.
    EXPECT_NEAR(r.caustic.waist.d86_m, 1.0717 * jitter, 0.025 * jitter);
    // Away from the focus the cone widens linearly: d86 at 5 mm about half that at 0.25 mm... and
    // symmetric: d86 at 5 mm and at 15 mm are the same to sampling error.
    const auto at = [&](double z) { return r.caustic.d86_m[static_cast<std::size_t>(std::lround(z / 0.25e-3)) - 1]; };
    EXPECT_NEAR(at(5e-3), at(15e-3), 0.03 * at(5e-3));
    EXPECT_NEAR(at(5e-3), 2 * 4e-3 * 0.5, 0.05 * 4e-3);  // the ring's radius halved: d86 of a ring ~ its diameter
    // All grains entered at once: no steady state.
    EXPECT_EQ(r.steady_state.grains, 0);
}

// The steady-state values are those of the grains entered in the window.
TEST(StreamReport, SteadyStateUsesOnlyTheWindowsGrains) {
    const model::Case c = with({"run.steady_state_grains=3000", "process.deposition_rate_g_min=50"});
    const std::int64_t total = inflow::InflowSource(c).total();
    CollidedFraction collided(c.domain.standoffs_m, total);
    EntryTimes entries(total);
    RunOptions o;
    o.observers = {&collided, &entries};
    const RunResult r = run_case(c, o);
    const auto& s = r.stream.steady_state;
    EXPECT_EQ(s.grains, 3000);
    ASSERT_EQ(s.work_plane.size(), 2u);
    EXPECT_EQ(s.work_plane[0].measures.grains_measured, 3000);
    EXPECT_NEAR(s.window_end_s - s.window_begin_s, 2999 / r.insertion_rate_per_s, 2 / r.insertion_rate_per_s);
    EXPECT_EQ(s.work_plane[1].measures.grains_measured, 3000);
    // Its fractions count the window's grains only: n / 3000 exactly.
    EXPECT_DOUBLE_EQ(s.collided_fraction[1] * 3000, static_cast<double>(s.collided_grains[1]));
    EXPECT_LE(s.collided_grains[1], r.standoffs[1].collided_grains);
    // Recounted from the test's own observers: the grains entered within
    // [window_begin, window_end], and of those the ones that collided.
    ASSERT_EQ(s.collided_grains.size(), c.domain.standoffs_m.size());
    for (std::size_t k = 0; k < c.domain.standoffs_m.size(); ++k) {
        std::int64_t in_window = 0, collided_in_window = 0;
        for (std::int64_t g = 0; g < total; ++g) {
            const double t = entries.times_s[static_cast<std::size_t>(g)];
            if (t < s.window_begin_s || t > s.window_end_s) continue;
            ++in_window;
            collided_in_window += collided.collided(k, g) ? 1 : 0;
        }
        EXPECT_EQ(in_window, 3000);
        EXPECT_EQ(s.collided_grains[k], collided_in_window) << "stand-off " << k;
        EXPECT_EQ(collided.collided_grains(k), r.standoffs[k].collided_grains) << "stand-off " << k;
        EXPECT_LT(collided_in_window, collided.collided_grains(k)) << "stand-off " << k;  // the window is a part
    }
}

// contact.enabled = false: no contacts, the same inflow, in both engines.
TEST(StreamReport, WithoutContactsGrainsPassThroughEachOther) {
    for (auto engine : {"fast", "reference"}) {
        const model::Case c = with({"powder.grains=300", "contact.enabled=false", std::string("run.engine=") + engine});
        struct Entries final : Observer {
            std::vector<Vec3> at;
            void on_grain_inserted(std::int64_t, double, const Vec3& x, const Vec3&, double) override {
                at.push_back(x);
            }
        } entries;
        RunOptions o;
        o.observers.push_back(&entries);
        const RunResult r = run_case(c, o);
        EXPECT_EQ(r.contacts, 0) << engine;
        EXPECT_EQ(r.standoffs[1].collided_grains, 0) << engine;
        inflow::InflowSource source(c);
        std::size_t k = 0;
        while (auto g = source.next()) EXPECT_EQ(entries.at[k++], g->position) << engine;
        EXPECT_EQ(k, entries.at.size());
    }
}

// Both engines give the same work plane on a stream with contacts. Both run
// the same inflow, so the measures are compared as paired differences over
// the grains (engines/paired_runs.hpp): only the grains whose crossings the
// engines' contacts made differ count, not the sampling error of the whole
// stream (at 400 grains that would allow a d86 gap 1000 times the actual).
TEST(StreamReport, FastAndReferenceEnginesAgreeOnTheWorkPlane) {
    RunResult r[2];
    RunOptions o;
    o.keep_influence = true;
    int i = 0;
    for (auto engine : {"fast", "reference"})
        r[i++] =
            run_case(with({"powder.grains=400", "process.carrier_gas_l_min=2", std::string("run.engine=") + engine}),
                     o);
    ASSERT_GT(r[0].contacts, 50);
    for (std::size_t k = 0; k < 2; ++k) {
        const auto& a = r[0].stream.work_plane[k].measures;
        const auto& b = r[1].stream.work_plane[k].measures;
        test_support::expect_paired_work_plane_agreement(a, b, "plane " + std::to_string(k));
        EXPECT_EQ(a.value.mass_fraction, b.value.mass_fraction);  // every grain crosses in both: 1 and 1
    }
    // The caustic too (no errors reported: within 5 %).
    ASSERT_EQ(r[0].stream.caustic.d86_m.size(), r[1].stream.caustic.d86_m.size());
    for (std::size_t k = 0; k < r[0].stream.caustic.d86_m.size(); ++k)
        EXPECT_NEAR(r[0].stream.caustic.d86_m[k], r[1].stream.caustic.d86_m[k], 0.05 * r[1].stream.caustic.d86_m[k])
            << k;
}

// The collision effect: the twin run without contacts, and paired differences
// whose value is the difference of the two runs' measures.
TEST(StreamReport, TheCollisionEffectIsThePairedDifferenceOfTheTwoRuns) {
    const model::Case c = with({"powder.grains=2000", "process.carrier_gas_l_min=2", "observe.collision_effect=true"});
    const RunResult r = run_case(c);
    ASSERT_TRUE(r.collision_effect);
    model::Case twin = c;
    twin.contact.enabled = false;
    twin.observe.collision_effect = false;
    const RunResult without = run_case(twin);
    for (std::size_t k = 0; k < 2; ++k) {
        const auto& d = r.collision_effect->work_plane[k];
        EXPECT_DOUBLE_EQ(d.value.d86_m, r.stream.work_plane[k].measures.value.d86_m -
                                            without.stream.work_plane[k].measures.value.d86_m);
        EXPECT_DOUBLE_EQ(r.collision_effect->without_contacts.work_plane[k].measures.value.d86_m,
                         without.stream.work_plane[k].measures.value.d86_m);
        EXPECT_GT(d.standard_error.d86_m, 0.0);
        // Paired over the same grains: tighter than the two errors combined.
        EXPECT_LT(d.standard_error.d86_m, std::hypot(r.stream.work_plane[k].measures.standard_error.d86_m,
                                                     without.stream.work_plane[k].measures.standard_error.d86_m));
    }
    EXPECT_FALSE(run_case(twin).collision_effect);  // only with contacts, only when asked
}

// observe.split_by_collision: the grains that collided before a plane and
// those that never did partition the batch, and their crossings, masses and
// catchments add up to the whole batch's; the collided ones are the
// collided fraction's count.
TEST(StreamReport, TheCollisionSplitPartitionsTheBatch) {
    const RunResult r = run_case(with({"powder.grains=1500", "observe.split_by_collision=true"}));
    ASSERT_EQ(r.stream.collision_split.size(), r.stream.work_plane.size());
    for (std::size_t k = 0; k < r.stream.work_plane.size(); ++k) {
        const WorkPlaneMeasures& all = r.stream.work_plane[k].measures;
        const CollisionSplit& s = r.stream.collision_split[k];
        EXPECT_EQ(s.collided.grains_measured, r.standoffs[k].collided_grains);
        EXPECT_EQ(s.collided.grains_measured + s.never_collided.grains_measured, all.grains_measured);
        EXPECT_EQ(s.collided.grains_crossing + s.never_collided.grains_crossing, all.grains_crossing);
        const double nc = static_cast<double>(s.collided.grains_measured),
                     nn = static_cast<double>(s.never_collided.grains_measured),
                     n = static_cast<double>(all.grains_measured);
        EXPECT_NEAR(s.collided.value.mass_fraction * nc + s.never_collided.value.mass_fraction * nn,
                    all.value.mass_fraction * n, 1e-9 * n);
        for (std::size_t d = 0; d < all.value.catchment.size(); ++d)
            EXPECT_NEAR(s.collided.value.catchment[d] * nc + s.never_collided.value.catchment[d] * nn,
                        all.value.catchment[d] * n, 1e-9 * n);
        // The centroid of the whole is the mass-weighted mean of the parts' (mono powder: by crossings).
        const double cc = static_cast<double>(s.collided.grains_crossing),
                     cn = static_cast<double>(s.never_collided.grains_crossing);
        EXPECT_NEAR((s.collided.value.centroid_x_m * cc + s.never_collided.value.centroid_x_m * cn) / (cc + cn),
                    all.value.centroid_x_m, 1e-12);
        // Each part's fluxes are per second of the whole insertion: they add up too.
        EXPECT_GT(s.collided.value.peak_flux_kg_m2_s, 0.0);
    }
    EXPECT_TRUE(run_case(with({"powder.grains=200"})).stream.collision_split.empty()) << "off by default";
}

// The caustic's loops run on the caller and the helper thread
// (core/helper_thread.hpp): its planes, spots, waist and the waist's
// bootstrap errors are the same bit for bit on one thread, on two, and on two
// with the helper taking no share; so are the stand-offs' measures (computed
// beside the caustic). A lognormal powder (spot_size with masses) of 4500
// grains (from shared_report_min_grains on, the report is shared): its 80
// planes come in four blocks, the bootstrap's planes from a second walk.
TEST(StreamReport, TheReportIsTheSameOnOneThreadAndTwo) {
    ASSERT_LE(shared_report_min_grains, 4500u);
    const model::Case c = with({"powder.grains=4500", "powder.size_distribution=lognormal"});
    const int threads = parallel_threads();
    auto report = [&](int n, bool helper_takes) {
        set_parallel_threads(n);
        detail::set_helper_takes_jobs(helper_takes);
        const RunResult r = run_case(c);
        detail::set_helper_takes_jobs(true);
        set_parallel_threads(threads);
        return r;
    };
    const RunResult one = report(1, true), two = report(2, true), withdrawn = report(2, false);
    ASSERT_TRUE(std::isfinite(one.stream.caustic.waist.z_standard_error_m));
    for (const RunResult* r : {&two, &withdrawn}) {
        EXPECT_EQ(r->stream.caustic.z_m, one.stream.caustic.z_m);
        EXPECT_EQ(r->stream.caustic.d4sigma_m, one.stream.caustic.d4sigma_m);
        EXPECT_EQ(r->stream.caustic.d86_m, one.stream.caustic.d86_m);
        EXPECT_EQ(r->stream.caustic.waist.z_m, one.stream.caustic.waist.z_m);
        EXPECT_EQ(r->stream.caustic.waist.z_standard_error_m, one.stream.caustic.waist.z_standard_error_m);
        EXPECT_EQ(r->stream.caustic.waist.d86_standard_error_m, one.stream.caustic.waist.d86_standard_error_m);
        ASSERT_EQ(r->stream.work_plane.size(), one.stream.work_plane.size());
        for (std::size_t k = 0; k < one.stream.work_plane.size(); ++k) {
            EXPECT_EQ(r->stream.work_plane[k].measures.value.d86_m, one.stream.work_plane[k].measures.value.d86_m);
            EXPECT_EQ(r->stream.work_plane[k].measures.standard_error.d86_m,
                      one.stream.work_plane[k].measures.standard_error.d86_m);
        }
    }
}
