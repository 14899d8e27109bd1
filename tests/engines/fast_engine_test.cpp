#include "dedstream/engines/fast_engine.hpp"
#include "dedstream/contact/contact_law.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/engines/engine.hpp"
#include "dedstream/engines/grid_time.hpp"
#include "dedstream/engines/two_grain_impact.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/simulation.hpp"
#include "paired_runs.hpp"

using namespace dedstream;

namespace {

model::Case stream_case(std::int64_t grains, model::EngineKind engine) {
    model::Case c = model::default_case();
    c.powder.grains = grains;
    c.run.engine = engine;
    return c;
}

inflow::InflowGrain grain(std::int64_t id, const Vec3& x, const Vec3& v, double r = 15e-6) {
    inflow::InflowGrain g;
    g.id = id;
    g.time_s = 0.0;
    g.position = x;
    g.velocity = v;
    g.radius_m = r;
    return g;
}

RunResult run_listed(model::EngineKind engine, std::vector<inflow::InflowGrain> grains, double f = 1.0) {
    model::Case c = stream_case(static_cast<std::int64_t>(grains.size()), engine);
    c.run.timestep_factor = f;
    inflow::ListedSupply supply(std::move(grains));
    RunOptions o;
    o.supply = &supply;
    return run_case(c, o);
}

// The collide set-up (centre-of-mass frame, relative speed V along x, offset
// b across), carried 5 mm below the outlets with a common downward drift.
std::vector<inflow::InflowGrain> encounter(double V, double B, double P, double f) {
    const double r = 15e-6, D = 2 * r, b = B * D;
    const double dt = f * r * std::sqrt(8170.0 / 208e9);
    const double sx = std::sqrt(D * D - b * b) + V * (1 - P) * dt;
    const Vec3 centre{0, 0, 5e-3}, drift{0, 0, 9.0};
    return {grain(0, centre + Vec3{-sx / 2, -b / 2, 0}, drift + Vec3{V / 2, 0, 0}),
            grain(1, centre + Vec3{sx / 2, b / 2, 0}, drift + Vec3{-V / 2, 0, 0})};
}

double relative_error(const Vec3& a, const Vec3& b) { return norm(a - b) / std::max(norm(b), 1e-30); }

}  // namespace

// The falling frame's coordinates grow as g t^2 / 2; the cost estimate lets
// the fast engine run up to where their round-off is a millionth of a
// diameter (~83 s for 15 um grains). An encounter there is still the
// collide result, as at t = 0 (at 3000 s a stream lost track of a grain).
TEST(FastEngine, LateEncounterAtThePrecisionLimitEqualsDedstreamCollide) {
    const double f = 1.0, B = 0.6, P = 0.5;
    const double dt = contact::time_step_s(stream_case(2, model::EngineKind::fast));
    const double late = engines::step_time(static_cast<std::int64_t>(80.0 / dt), dt);  // on the grid, as t = 0
    std::vector<inflow::InflowGrain> grains = encounter(3.0, B, P, f);
    for (auto& g : grains) g.time_s = late;
    const RunResult r = run_listed(model::EngineKind::fast, grains, f);
    ASSERT_EQ(r.contact_log.size(), 1u);
    engines::ImpactSetup s;
    s.impact_parameter = B;
    s.onset_phase = P;
    const engines::ImpactResult want = engines::simulate_impact(s);
    const auto& c = r.contact_log[0];
    EXPECT_LT(relative_error(c.velocity_after_j - c.velocity_after_i, want.post_velocity[1] - want.post_velocity[0]),
              1e-5);
    EXPECT_EQ(c.steps, want.contact_steps);
}

TEST(FastEngine, IsolatedEncounterEqualsDedstreamCollide) {
    for (double f : {1.0, 0.2})
        for (double B : {0.0, 0.3, 0.6, 0.9})
            for (double P : {0.1, 0.5, 0.9}) {
                const RunResult r = run_listed(model::EngineKind::fast, encounter(3.0, B, P, f), f);
                ASSERT_EQ(r.contact_log.size(), 1u) << "B " << B << " P " << P;
                const auto& c = r.contact_log[0];
                engines::ImpactSetup s;
                s.contact_case = model::default_case();
                s.impact_parameter = B;
                s.onset_phase = P;
                s.timestep_factor = f;
                const engines::ImpactResult want = engines::simulate_impact(s);
                const Vec3 got_rel = c.velocity_after_j - c.velocity_after_i;
                const Vec3 want_rel = want.post_velocity[1] - want.post_velocity[0];
                EXPECT_LT(relative_error(got_rel, want_rel), 1e-6) << "B " << B << " P " << P << " f " << f;
                EXPECT_NEAR(c.duration_s(), want.contact_seconds, 1e-6 * want.contact_seconds);
                EXPECT_EQ(c.steps, want.contact_steps);
                if (B > 0) {
                    EXPECT_LT(relative_error(c.spin_after_i, want.post_spin[0]), 1e-5);
                }
            }
}

TEST(FastEngine, IsolatedEncounterEqualsTheReferenceEngine) {
    const RunResult a = run_listed(model::EngineKind::reference, encounter(2.0, 0.45, 0.3, 1.0));
    const RunResult b = run_listed(model::EngineKind::fast, encounter(2.0, 0.45, 0.3, 1.0));
    ASSERT_EQ(a.contact_log.size(), 1u);
    ASSERT_EQ(b.contact_log.size(), 1u);
    EXPECT_NEAR(a.contact_log[0].onset_time_s, b.contact_log[0].onset_time_s, 1e-18);
    EXPECT_LT(norm(a.contact_log[0].point - b.contact_log[0].point), 1e-15);
    EXPECT_LT(relative_error(b.contact_log[0].velocity_after_i, a.contact_log[0].velocity_after_i), 1e-9);
    EXPECT_NEAR(a.contact_log[0].rebound_i_deg(), b.contact_log[0].rebound_i_deg(), 1e-6);
}

TEST(FastEngine, ThreeGrainContactMatchesTheReferenceEngine) {
    // Grain 1 hits grain 0 head-on; 3 ns later (within the ~13 ns contact)
    // grain 2 hits grain 0 from the side: a three-grain contact cluster.
    const double r = 15e-6, D = 2 * r;
    const Vec3 centre{0, 0, 6e-3}, drift{0, 0, 9.0};
    const double v1 = 3.0, v2 = 2.0, t1 = 10e-9, t2 = 13e-9;
    const std::vector<inflow::InflowGrain> grains = {
        grain(0, centre, drift),
        grain(1, centre + Vec3{D + v1 * t1, 0, 0}, drift + Vec3{-v1, 0, 0}),
        grain(2, centre + Vec3{0.3 * D, -(std::sqrt(1 - 0.09) * D + v2 * t2), 0}, drift + Vec3{0, v2, 0}),
    };
    const RunResult a = run_listed(model::EngineKind::reference, grains);
    const RunResult b = run_listed(model::EngineKind::fast, grains);
    ASSERT_GE(a.contact_log.size(), 2u);
    ASSERT_GE(b.contact_log.size(), 2u);
    // The two contacts overlap in time: a genuine cluster.
    auto sorted = [](std::vector<observe::ContactRecord> v) {
        std::sort(v.begin(), v.end(), [](auto& x, auto& y) { return x.onset_time_s < y.onset_time_s; });
        return v;
    };
    const auto ca = sorted(a.contact_log), cb = sorted(b.contact_log);
    EXPECT_LT(ca[1].onset_time_s, ca[0].end_time_s);
    // (Much later, grains 1 and 2 graze each other once more; a grazing contact
    // amplifies round-off, so only the cluster itself is compared.)
    for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_EQ(ca[k].grain_i, cb[k].grain_i);
        EXPECT_EQ(ca[k].grain_j, cb[k].grain_j);
        EXPECT_NEAR(ca[k].onset_time_s, cb[k].onset_time_s, 1e-17);
        EXPECT_LT(relative_error(cb[k].velocity_after_i, ca[k].velocity_after_i), 1e-8);
        EXPECT_LT(relative_error(cb[k].velocity_after_j, ca[k].velocity_after_j), 1e-8);
        EXPECT_EQ(ca[k].steps, cb[k].steps);
    }
}

// A grain enters beside a grain already in a contact (a stepped grain, whose
// watch listed its free neighbours before this one existed) and flies into it
// while that contact lasts: the stepped grain's watch must take the newcomer
// in when it is made free, or the touch is missed until the watch is listed
// again, hundreds of steps later (the grains would pass into each other).
TEST(FastEngine, AGrainMadeFreeBesideAContactIsWatchedFromItsFirstStep) {
    const double r = 15e-6, D = 2 * r;
    const Vec3 centre{0, 0, 6e-3}, drift{0, 0, 9.0};
    const Vec3 g{0, 0, standard_gravity_m_s2};
    const double v1 = 3.0, t1 = 10e-9;    // grain 1 hits grain 0 head-on at t1 (a contact of ~13 ns)
    const double t_in = 14e-9;            // grain 2 enters 4 ns into it, 60 nm off grain 0's surface,
    const double v2 = 30.0, gap = 60e-9;  // closing at 30 m/s: it touches grain 0 ~2 ns later
    std::vector<inflow::InflowGrain> grains = {
        grain(0, centre, drift),
        grain(1, centre + Vec3{D + v1 * t1, 0, 0}, drift + Vec3{-v1, 0, 0}),
        grain(2, centre + drift * t_in + g * (0.5 * t_in * t_in) + Vec3{0, -(D + gap), 0}, drift + Vec3{0, v2, 0}),
    };
    grains[2].time_s = t_in;
    const RunResult a = run_listed(model::EngineKind::reference, grains);
    const RunResult b = run_listed(model::EngineKind::fast, grains);
    auto contact = [](const RunResult& run, std::int64_t i, std::int64_t j) -> const observe::ContactRecord* {
        for (const observe::ContactRecord& c : run.contact_log)
            if (std::min(c.grain_i, c.grain_j) == i && std::max(c.grain_i, c.grain_j) == j) return &c;
        return nullptr;
    };
    const observe::ContactRecord* first_a = contact(a, 0, 1);
    const observe::ContactRecord* late_a = contact(a, 0, 2);
    const observe::ContactRecord* late_b = contact(b, 0, 2);
    ASSERT_NE(first_a, nullptr);
    ASSERT_NE(late_a, nullptr);
    ASSERT_NE(late_b, nullptr);
    EXPECT_GT(late_a->onset_time_s, t_in);
    EXPECT_LT(late_a->onset_time_s, first_a->end_time_s);  // while grain 0 is stepped
    EXPECT_NEAR(late_b->onset_time_s, late_a->onset_time_s, 1e-17);
    EXPECT_EQ(late_b->steps, late_a->steps);
    EXPECT_LT(relative_error(late_b->velocity_after_i, late_a->velocity_after_i), 1e-8);
    EXPECT_LT(relative_error(late_b->velocity_after_j, late_a->velocity_after_j), 1e-8);
}

namespace {
struct FreeFlights final : observe::Observer {
    std::map<std::int64_t, std::vector<std::pair<double, std::pair<Vec3, Vec3>>>> starts;
    void on_free_flight(std::int64_t g, double t, const Vec3& x, const Vec3& v) override {
        starts[g].push_back({t, {x, v}});
    }
};
}  // namespace

TEST(FastEngine, ASpinningGrainKeepsItsSpinIntoItsNextContact) {
    // A hits B obliquely: B leaves spinning. Grain C is then aimed at B's free
    // path; the B-C contact depends on B's surface velocity, i.e. its spin.
    const double r = 15e-6;
    const Vec3 centre{0, 0, 3e-3}, drift{0, 0, 9.0};
    std::vector<inflow::InflowGrain> two = {grain(0, centre + Vec3{-40e-6, -15e-6, 0}, drift + Vec3{2, 0, 0}),
                                            grain(1, centre, drift)};
    FreeFlights flights;
    {
        model::Case c = stream_case(2, model::EngineKind::reference);
        inflow::ListedSupply supply(two);
        RunOptions o;
        o.supply = &supply;
        o.observers.push_back(&flights);
        const RunResult first = run_case(c, o);
        ASSERT_EQ(first.contact_log.size(), 1u);
        ASSERT_GT(norm(first.contact_log[0].spin_after_j), 1e3);  // B spins
    }
    // B's free flight after the contact, and where it is 20 us later.
    const auto& [t0, state] = flights.starts.at(1).back();
    const Vec3 g{0, 0, 9.81};
    const double t_hit = t0 + 20e-6;
    const Vec3 b_at = state.first + state.second * (t_hit - t0) + g * (0.5 * (t_hit - t0) * (t_hit - t0));
    // C comes from +y at 3 m/s relative, offset 0.3 of a diameter across.
    const Vec3 b_vel = state.second + g * (t_hit - t0);
    const Vec3 c_vel = b_vel + Vec3{0, -3.0, 0};
    const double t_enter = t_hit - 40e-6 / 3.0;
    const Vec3 c_at_hit = b_at + Vec3{0.3 * 2 * r, std::sqrt(1 - 0.09) * 2 * r, 0};
    const double back = t_hit - t_enter;
    inflow::InflowGrain c3 = grain(2, c_at_hit - c_vel * back + g * (0.5 * back * back), c_vel - g * back);
    c3.time_s = t_enter;
    std::vector<inflow::InflowGrain> three = two;
    three.push_back(c3);
    const RunResult ref = run_listed(model::EngineKind::reference, three);
    const RunResult fast = run_listed(model::EngineKind::fast, three);
    auto bc = [](const RunResult& r) {
        for (const auto& k : r.contact_log)
            if (k.grain_i == 1 && k.grain_j == 2) return k;
        ADD_FAILURE() << "no B-C contact";
        return observe::ContactRecord{};
    };
    const auto a = bc(ref), b = bc(fast);
    EXPECT_LT(relative_error(b.velocity_after_j, a.velocity_after_j), 1e-6);
    EXPECT_LT(relative_error(b.spin_after_i, a.spin_after_i), 1e-6);
}

namespace {
// Records every free-flight segment and every contact onset, to check by
// brute force that no two free grains ever overlapped unnoticed.
struct FlightLog final : observe::Observer {
    struct Segment {
        double anchor_t;
        Vec3 x, v;
    };
    std::map<std::int64_t, std::vector<Segment>> flights;
    std::map<std::int64_t, std::vector<double>> onsets;
    std::map<std::int64_t, double> left;
    std::map<std::int64_t, double> radius;
    void on_grain_inserted(std::int64_t g, double, const Vec3&, const Vec3&, double r) override { radius[g] = r; }
    void on_free_flight(std::int64_t g, double t, const Vec3& x, const Vec3& v) override {
        flights[g].push_back({t, x, v});
    }
    void on_contact_began(const observe::ContactRecord& c) override {
        onsets[c.grain_i].push_back(c.onset_time_s);
        onsets[c.grain_j].push_back(c.onset_time_s);
    }
    void on_grain_left(std::int64_t g, double t, const Vec3&, const Vec3&) override { left[g] = t; }
    // An impact on the work piece ends a free flight as a contact does.
    void on_wall_impact(const observe::WallImpact& w) override { onsets[w.grain].push_back(w.onset_time_s); }
};

// Runs the case with the engine and checks every pair of free-flight pieces
// on every grid step near their closest approach. Returns the run.
RunResult run_checking_no_contact_is_missed(const model::Case& c, engines::Engine& engine) {
    FlightLog log;
    RunOptions o;
    o.observers.push_back(&log);
    o.engine = &engine;
    const RunResult r = run_case(c, o);
    EXPECT_GT(r.contacts, 50);
    const double dt = contact::time_step_s(c);
    const Vec3 g{0, 0, standard_gravity_m_s2};

    // Each segment: present on the grid from step `from` to `to` (exclusive),
    // ending at the grain's next contact onset, next free flight, or exit.
    struct Piece {
        std::int64_t from, to;
        Vec3 x0, v0;
        double t0;
    };
    std::map<std::int64_t, std::vector<Piece>> pieces;
    for (const auto& [grain, segs] : log.flights) {
        for (std::size_t s = 0; s < segs.size(); ++s) {
            const std::int64_t from = engines::first_step_at_or_after(segs[s].anchor_t, dt);
            std::int64_t to = engines::first_step_at_or_after(log.left.at(grain), dt);
            if (s + 1 < segs.size()) to = std::min(to, engines::first_step_at_or_after(segs[s + 1].anchor_t, dt));
            for (double onset : log.onsets[grain])
                if (engines::first_step_after(onset, dt) >= from)
                    to = std::min(to, engines::first_step_after(onset, dt));
            pieces[grain].push_back({from, to, segs[s].x, segs[s].v, segs[s].anchor_t});
        }
    }
    auto at = [&](const Piece& p, std::int64_t k) {
        const double tau = engines::step_time(k, dt) - p.t0;
        return p.x0 + p.v0 * tau + g * (0.5 * tau * tau);
    };
    long pairs_checked = 0;
    for (auto a = pieces.begin(); a != pieces.end(); ++a)
        for (auto b = std::next(a); b != pieces.end(); ++b)
            for (const Piece& p : a->second)
                for (const Piece& q : b->second) {
                    const std::int64_t lo = std::max(p.from, q.from), hi = std::min(p.to, q.to);
                    if (lo >= hi) continue;
                    ++pairs_checked;
                    // Relative motion is linear: check the grid steps around the closest approach.
                    const Vec3 d0 = at(q, lo) - at(p, lo), d1 = at(q, lo + 1) - at(p, lo + 1);
                    const Vec3 w = d1 - d0;  // per step
                    double s = norm2(w) > 0 ? -dot(d0, w) / norm2(w) : 0.0;
                    s = std::clamp(s, 0.0, static_cast<double>(hi - 1 - lo));
                    for (std::int64_t k : {lo, hi - 1, lo + static_cast<std::int64_t>(std::floor(s)),
                                           lo + static_cast<std::int64_t>(std::ceil(s))}) {
                        k = std::clamp(k, lo, hi - 1);
                        const double reach = log.radius.at(a->first) + log.radius.at(b->first);
                        EXPECT_GE(norm(at(q, k) - at(p, k)), reach * (1 - 1e-9))
                            << "grains " << a->first << " and " << b->first << " overlap at step " << k;
                        if (norm(at(q, k) - at(p, k)) < reach * (1 - 1e-9)) return r;
                    }
                }
    EXPECT_GT(pairs_checked, 10000);
    return r;
}

}  // namespace

TEST(FastEngine, NoContactIsMissedBetweenFreeGrains) {
    engines::FastEngine engine;
    run_checking_no_contact_is_missed(stream_case(400, model::EngineKind::fast), engine);
}

// Grains rebounding from a work piece at 13 mm fly back up through the
// stream: none of their touches with it may be missed either.
TEST(FastEngine, NoContactIsMissedBetweenReboundingGrainsAndTheStream) {
    model::Case c = stream_case(400, model::EngineKind::fast);
    c.substrate.standoff_m = 13.0 * units::mm;
    c.substrate.restitution = 0.9;
    engines::FastEngine engine;
    const RunResult r = run_checking_no_contact_is_missed(c, engine);
    ASSERT_TRUE(r.substrate);
    EXPECT_GT(r.substrate->rebounded_grains, 100);
    EXPECT_GT(r.substrate->rebounded_contacts, 5);
}

// Cells only sort the free grains: their shape and drift may change the cost,
// never a prediction. Poor choices (the smallest legal cells, no drift, a
// drift against the stream, long thin cells with a sideways drift) must miss
// nothing and give the very same contacts, bit for bit: simultaneous touches
// run in the order of their grains, whoever found them.
TEST(FastEngine, CellShapeAndDriftChangeTheCostButNotTheResult) {
    model::Case c = stream_case(400, model::EngineKind::fast);
    c.process.carrier_gas_m3_s = 2 * units::litre_per_min;  // the densest stream
    engines::FastEngine tuned;
    RunOptions with_tuned;
    with_tuned.engine = &tuned;
    const RunResult want = run_case(c, with_tuned);
    ASSERT_GT(want.contacts, 50);
    std::vector<engines::FastEngineTuning> poor(4);
    poor[0].lateral_edge_diameters = poor[0].axial_edge_diameters = 1.0;
    poor[1].drift_m_s = Vec3{0, 0, 0};
    poor[2].drift_m_s = Vec3{0, 0, -9.0};
    poor[2].axial_edge_diameters = 20.0;
    poor[3] = {.lateral_edge_diameters = 1.5, .axial_edge_diameters = 30.0, .drift_m_s = Vec3{1.0, -2.0, 5.0}};
    for (const auto& tuning : poor) {
        engines::FastEngine engine(tuning);
        const RunResult got = run_checking_no_contact_is_missed(c, engine);
        ASSERT_EQ(got.contact_log.size(), want.contact_log.size());
        for (std::size_t k = 0; k < want.contact_log.size(); ++k) {
            const auto &x = got.contact_log[k], &y = want.contact_log[k];
            ASSERT_EQ(x.grain_i, y.grain_i) << k;
            ASSERT_EQ(x.grain_j, y.grain_j) << k;
            ASSERT_EQ(x.onset_time_s, y.onset_time_s) << k;
            ASSERT_EQ(x.velocity_after_i, y.velocity_after_i) << k;
            ASSERT_EQ(x.spin_after_j, y.spin_after_j) << k;
        }
        EXPECT_NE(got.stats.events, want.stats.events);  // the cells did change: other crossings
    }
}

// A grain that enters exactly on the bottom face, heading out, leaves at once
// in both engines (the fast engine once looped for ever on it).
TEST(FastEngine, AGrainOnTheBottomFaceLeavesAtOnce) {
    const model::Case c = stream_case(1, model::EngineKind::fast);
    for (auto engine : {model::EngineKind::fast, model::EngineKind::reference}) {
        const RunResult r = run_listed(engine, {grain(0, {0, 0, c.domain.depth_m}, {0, 0, 1.0})});
        EXPECT_EQ(r.stats.grains_left, 1);
        EXPECT_LE(r.stats.simulated_s, 2 * contact::time_step_s(c));
    }
}

TEST(FastEngine, RefusesCellsSmallerThanAGrain) {
    EXPECT_THROW(engines::FastEngine({.lateral_edge_diameters = 0.9, .axial_edge_diameters = 2.0, .drift_m_s = {}}),
                 std::invalid_argument);
    EXPECT_THROW(engines::FastEngine({.lateral_edge_diameters = 16.0, .axial_edge_diameters = 0.0, .drift_m_s = {}}),
                 std::invalid_argument);
}

TEST(FastEngine, SameSeedSameResultAndEveryGrainAccountedFor) {
    const RunResult a = run_case(stream_case(500, model::EngineKind::fast));
    const RunResult b = run_case(stream_case(500, model::EngineKind::fast));
    EXPECT_EQ(a.stats.grains_inserted, 500);
    EXPECT_EQ(a.stats.grains_left, 500);
    ASSERT_EQ(a.contact_log.size(), b.contact_log.size());
    for (std::size_t i = 0; i < a.contact_log.size(); ++i) {
        EXPECT_EQ(a.contact_log[i].onset_time_s, b.contact_log[i].onset_time_s);
        EXPECT_EQ(a.contact_log[i].velocity_after_j, b.contact_log[i].velocity_after_j);
    }
}

TEST(FastEngine, EarlyContactsCoincideWithTheReferenceEngine) {
    // Same inflow, same grid: until round-off has been amplified by a chain of
    // contacts (DEM is chaotic; a grazing contact turns a 1e-15 m difference in
    // position into a visible one), both engines see the same contacts.
    const RunResult a = run_case(stream_case(600, model::EngineKind::reference));
    const RunResult b = run_case(stream_case(600, model::EngineKind::fast));
    auto sorted = [](std::vector<observe::ContactRecord> v) {
        std::sort(v.begin(), v.end(), [](auto& x, auto& y) { return x.onset_time_s < y.onset_time_s; });
        return v;
    };
    const auto ca = sorted(a.contact_log), cb = sorted(b.contact_log);
    ASSERT_GT(ca.size(), 40u);
    for (std::size_t k = 0; k < 20; ++k) {
        EXPECT_EQ(ca[k].grain_i, cb[k].grain_i) << k;
        EXPECT_EQ(ca[k].grain_j, cb[k].grain_j) << k;
        EXPECT_NEAR(ca[k].onset_time_s, cb[k].onset_time_s, 1e-10) << k;  // dt is 3e-9 s
    }
}

// fast = reference on streams across the process window: the collided
// fractions within the tolerance of docs/theory/statistics.md#agreement and, tighter, grain by grain (within
// three standard errors of the paired difference: paired_runs.hpp).
TEST(FastEngine, CollidedFractionsAgreeWithTheReferenceEngineWithinSpecTolerance) {
    struct Variant {
        double gas_l_min, radius_um, rate_g_min, dispersion_deg;
        model::SpeedModel speed;
        std::int64_t grains;
    };
    const std::vector<Variant> variants = {
        {2, 15, 50, 5, model::SpeedModel::size_independent, 600},   // dense
        {4, 25, 50, 0, model::SpeedModel::size_independent, 600},   // no dispersion
        {4, 25, 50, 10, model::SpeedModel::size_independent, 600},  // strong
        {4, 45, 50, 5, model::SpeedModel::size_dependent, 600},     // size-dependent speed
        {8, 45, 20, 5, model::SpeedModel::size_independent, 600},   // sparse
    };
    double z_sum = 0;
    int n = 0;
    for (const Variant& v : variants) {
        model::Case c = model::default_case();
        c.powder.grains = v.grains;
        c.process.carrier_gas_m3_s = v.gas_l_min * units::litre_per_min;
        c.powder.radius_m = v.radius_um * units::um;
        c.process.deposition_rate_kg_s = v.rate_g_min * units::gram_per_min;
        c.process.dispersion_rad = v.dispersion_deg * units::deg;
        c.process.speed_model = v.speed;
        RunOptions o;
        o.keep_contacts = false;
        const test_support::EngineRuns runs(c, o);
        const RunResult &ref = runs.reference, &fast = runs.fast;
        test_support::expect_paired_agreement(runs, std::to_string(v.gas_l_min) + " L/min " +
                                                        std::to_string(v.radius_um) + " um");
        for (std::size_t s = 0; s < ref.standoffs.size(); ++s) {
            const double se = std::hypot(ref.standoffs[s].standard_error, fast.standoffs[s].standard_error);
            const double diff = fast.standoffs[s].fraction - ref.standoffs[s].fraction;
            EXPECT_LT(std::abs(diff), 3 * se + 0.01)
                << v.gas_l_min << " L/min " << v.radius_um << " um: ref " << ref.standoffs[s].fraction << " fast "
                << fast.standoffs[s].fraction;
            if (se > 0) {
                z_sum += diff / se;
                ++n;
            }
        }
    }
    // No bias: the mean difference in units of its error stays within 3/sqrt(n).
    ASSERT_GT(n, 0);
    EXPECT_LT(std::abs(z_sum / n), 3.0 / std::sqrt(n));
}

// The same agreement with the Hertz-Mindlin law, elastic and damped: the fast
// engine hands contacts to the stepper, whatever the law.
TEST(FastEngine, HertzMindlinCollidedFractionsAgreeWithTheReferenceEngineWithinSpecTolerance) {
    struct Variant {
        double gas_l_min, radius_um, dispersion_deg, restitution;
    };
    const std::vector<Variant> variants = {
        {2, 15, 5, 1.0},   // the densest paper point, elastic
        {2, 15, 5, 0.7},   // damped
        {4, 25, 10, 0.9},  // strong dispersion
    };
    double z_sum = 0;
    int n = 0;
    double most_collided = 0;
    for (const Variant& v : variants) {
        model::Case c = model::default_case();
        c.powder.grains = 600;
        c.process.carrier_gas_m3_s = v.gas_l_min * units::litre_per_min;
        c.powder.radius_m = v.radius_um * units::um;
        c.process.dispersion_rad = v.dispersion_deg * units::deg;
        c.contact.model = "hertz_mindlin";
        c.contact.restitution = v.restitution;
        RunOptions o;
        o.keep_contacts = false;
        const test_support::EngineRuns runs(c, o);
        const RunResult &ref = runs.reference, &fast = runs.fast;
        test_support::expect_paired_agreement(runs, "Hertz-Mindlin, e " + std::to_string(v.restitution));
        most_collided = std::max(most_collided, ref.standoffs.back().fraction);
        for (std::size_t s = 0; s < ref.standoffs.size(); ++s) {
            const double se = std::hypot(ref.standoffs[s].standard_error, fast.standoffs[s].standard_error);
            const double diff = fast.standoffs[s].fraction - ref.standoffs[s].fraction;
            EXPECT_LT(std::abs(diff), 3 * se + 0.01)
                << v.gas_l_min << " L/min e " << v.restitution << ": ref " << ref.standoffs[s].fraction << " fast "
                << fast.standoffs[s].fraction;
            if (se > 0) {
                z_sum += diff / se;
                ++n;
            }
        }
    }
    EXPECT_GT(most_collided, 0.05);  // the streams collide: the law was exercised
    ASSERT_GT(n, 0);
    EXPECT_LT(std::abs(z_sum / n), 3.0 / std::sqrt(n));
}

namespace {
// A 15-45 um lognormal powder (D10 20, D50 32, D90 45 um), the densest paper rate.
model::Case polydisperse_case(std::int64_t grains, model::EngineKind engine) {
    model::Case c = stream_case(grains, engine);
    c.powder.size_distribution = model::SizeDistributionKind::lognormal;
    c.powder.d10_m = 20 * units::um;
    c.powder.d50_m = 32 * units::um;
    c.powder.d90_m = 45 * units::um;
    c.process.carrier_gas_m3_s = 2 * units::litre_per_min;
    return c;
}
}  // namespace

// Mixed sizes: cells sized for the largest grain, the touch reach r_i + r_j,
// insertion checks with different radii; by brute force nothing is missed.
TEST(FastEngine, NoContactIsMissedInAPolydisperseStream) {
    engines::FastEngine engine;
    const RunResult r = run_checking_no_contact_is_missed(polydisperse_case(500, model::EngineKind::fast), engine);
    EXPECT_EQ(r.stats.grains_left, 500);
}

// fast = reference on polydisperse streams, to the tolerance of
// docs/theory/statistics.md#agreement (three
// combined standard errors plus 0.01), over all grains and per size class,
// and grain by grain over all grains.
TEST(FastEngine, PolydisperseCollidedFractionsAgreeWithTheReferenceEngine) {
    double z_sum = 0;
    int n = 0;
    for (std::uint64_t seed : {1, 2}) {
        model::Case c = polydisperse_case(400, model::EngineKind::reference);
        c.run.seed = seed;
        RunOptions o;
        o.keep_contacts = false;
        o.work_plane = false;
        const test_support::EngineRuns runs(c, o);
        const RunResult &ref = runs.reference, &fast = runs.fast;
        test_support::expect_paired_agreement(runs, "polydisperse, seed " + std::to_string(seed));
        ASSERT_EQ(ref.size_classes.size(), 4u);
        ASSERT_EQ(fast.size_classes.size(), 4u);
        auto compare = [&](const StandoffResult& a, const StandoffResult& b, const char* what) {
            const double se = std::hypot(a.standard_error, b.standard_error);
            const double diff = b.fraction - a.fraction;
            EXPECT_LT(std::abs(diff), 3 * se + 0.01)
                << what << " seed " << seed << ": ref " << a.fraction << " fast " << b.fraction;
            if (se > 0) {
                z_sum += diff / se;
                ++n;
            }
        };
        for (std::size_t s = 0; s < ref.standoffs.size(); ++s) {
            EXPECT_GT(ref.standoffs[s].fraction, 0.01);
            compare(ref.standoffs[s], fast.standoffs[s], "all");
            for (std::size_t k = 0; k < ref.size_classes.size(); ++k) {
                EXPECT_EQ(ref.size_classes[k].grains, fast.size_classes[k].grains);  // one inflow
                compare(ref.size_classes[k].standoffs[s], fast.size_classes[k].standoffs[s], "class");
            }
        }
    }
    ASSERT_GT(n, 0);
    EXPECT_LT(std::abs(z_sum / n), 3.0 / std::sqrt(n));
}
