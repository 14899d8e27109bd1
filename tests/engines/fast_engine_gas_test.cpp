// The fast engine under gas drag (docs/theory/fast-engine.md#under-drag): free paths integrated ahead as
// pieces, touches predicted from per-path deviation bounds. Against the
// reference engine (which steps every grain with the drag body force) on
// contact-free grains and on a stream, and by brute force: no two free grains
// ever overlap on the step grid unnoticed, for a uniform gas, the jets and a
// CFD-like field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <vector>

#include "dedstream/contact/contact_law.hpp"
#include "dedstream/core/constants.hpp"
#include "dedstream/engines/domain_box.hpp"
#include "dedstream/engines/fast_engine.hpp"
#include "dedstream/engines/grid_time.hpp"
#include "dedstream/gas/gas_model.hpp"
#include "dedstream/inflow/resolved_stream.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/simulation.hpp"
#include "paired_runs.hpp"

using namespace dedstream;

namespace {

model::Case gas_case(model::GasModel gas, std::int64_t grains, model::EngineKind engine) {
    model::Case c = model::default_case();
    c.powder.grains = grains;
    c.run.engine = engine;
    c.gas.model = gas;
    if (gas == model::GasModel::uniform) c.gas.velocity_m_s = {0.8, -0.5, 7.0};
    return c;
}

// A jet-like field with swirl on a 1 mm grid over the whole domain: uz a
// Gaussian of the distance from the axis, (ux, uy) a rotation about it.
std::string write_swirl_field() {
    const auto path = std::filesystem::temp_directory_path() / "dedstream_swirl_field.csv";
    std::ofstream out(path);
    out << "x,y,z,ux,uy,uz\n";
    for (int k = 0; k <= 24; ++k)
        for (int j = 0; j <= 22; ++j)
            for (int i = 0; i <= 22; ++i) {
                const double x = (i - 11) * 1e-3, y = (j - 11) * 1e-3, z = (k - 2) * 1e-3;
                const double uz = 2.0 + 9.0 * std::exp(-(x * x + y * y) / (2.5e-3 * 2.5e-3));
                out << x << ',' << y << ',' << z << ',' << -400.0 * y << ',' << 400.0 * x << ',' << uz << '\n';
            }
    return path.string();
}

// Every free-flight segment (its anchor) and every contact onset, as the engines report them.
struct FlightLog final : observe::Observer {
    struct Anchor {
        double t;
        Vec3 x, v;
    };
    std::map<std::int64_t, std::vector<Anchor>> flights;
    std::map<std::int64_t, std::vector<double>> onsets;
    std::map<std::int64_t, double> left, radius;
    std::map<std::int64_t, Vec3> left_at, left_velocity;
    void on_grain_inserted(std::int64_t g, double, const Vec3&, const Vec3&, double r) override { radius[g] = r; }
    void on_free_flight(std::int64_t g, double t, const Vec3& x, const Vec3& v) override {
        flights[g].push_back({t, x, v});
    }
    void on_contact_began(const observe::ContactRecord& c) override {
        onsets[c.grain_i].push_back(c.onset_time_s);
        onsets[c.grain_j].push_back(c.onset_time_s);
    }
    void on_grain_left(std::int64_t g, double t, const Vec3& x, const Vec3& v) override {
        left[g] = t;
        left_at[g] = x;
        left_velocity[g] = v;
    }
};

// One free segment on the step grid [from, to), along the drag path from its
// anchor: the pieces first_piece/next_piece give (the engine's own path).
struct Segment {
    std::int64_t from, to;
    std::vector<motion::DragPiece> pieces;
};

const motion::DragPiece& piece_at(const Segment& s, double t) {
    const auto after = std::upper_bound(s.pieces.begin(), s.pieces.end(), t,
                                        [](double time, const motion::DragPiece& p) { return time < p.t0; });
    return after == s.pieces.begin() ? s.pieces.front() : *(after - 1);
}

// Runs the case with the fast engine and checks by brute force, on every grid
// step where two free segments could be within reach, that they never
// overlap. The walk prunes a stretch of steps only when no overlap is
// possible on it: |d| minus the farthest the pair can close in that time
// (relative speed now plus twice the law's acceleration bound) stays beyond reach.
RunResult run_checking_no_contact_is_missed(const model::Case& c, long* pairs_checked_out = nullptr) {
    FlightLog log;
    RunOptions o;
    o.observers.push_back(&log);
    o.work_plane = false;
    const RunResult r = run_case(c, o);
    EXPECT_GT(r.contacts, 30);
    const auto law = inflow::ResolvedStream(c).drag;
    const double dt = contact::time_step_s(c);
    const double A = 4.0 * law->acceleration_bound();  // generous: two grains, and a factor 2 more

    std::map<std::int64_t, std::vector<Segment>> segments;
    for (const auto& [grain, anchors] : log.flights)
        for (std::size_t s = 0; s < anchors.size(); ++s) {
            Segment seg;
            seg.from = engines::first_step_at_or_after(anchors[s].t, dt);
            seg.to = engines::first_step_at_or_after(log.left.at(grain), dt);
            if (s + 1 < anchors.size())
                seg.to = std::min(seg.to, engines::first_step_at_or_after(anchors[s + 1].t, dt));
            for (double onset : log.onsets[grain])
                if (engines::first_step_after(onset, dt) >= seg.from)
                    seg.to = std::min(seg.to, engines::first_step_after(onset, dt));
            if (seg.to <= seg.from) continue;
            seg.pieces.push_back(law->first_piece(anchors[s].t, anchors[s].x, anchors[s].v, log.radius.at(grain)));
            while (seg.pieces.back().t1() < engines::step_time(seg.to, dt))
                seg.pieces.push_back(law->next_piece(seg.pieces.back()));
            segments[grain].push_back(std::move(seg));
        }

    long pairs_checked = 0, steps_checked = 0;
    bool missed = false;
    for (auto a = segments.begin(); a != segments.end() && !missed; ++a)
        for (auto b = std::next(a); b != segments.end() && !missed; ++b) {
            const double reach = log.radius.at(a->first) + log.radius.at(b->first);
            for (const Segment& p : a->second)
                for (const Segment& q : b->second) {
                    const std::int64_t lo = std::max(p.from, q.from), hi = std::min(p.to, q.to);
                    if (lo >= hi || missed) continue;
                    ++pairs_checked;
                    auto separation = [&](std::int64_t k, Vec3* w) {
                        const double t = engines::step_time(k, dt);
                        const motion::DragPiece &pp = piece_at(p, t), &pq = piece_at(q, t);
                        if (w) *w = law->velocity(pq, t) - law->velocity(pp, t);
                        return law->position(pq, t) - law->position(pp, t);
                    };
                    // Stretches [k0, k1): pruned, split in 16, or (short) checked step by step.
                    std::vector<std::pair<std::int64_t, std::int64_t>> todo = {{lo, hi}};
                    while (!todo.empty() && !missed) {
                        const auto [k0, k1] = todo.back();
                        todo.pop_back();
                        if (k1 - k0 <= 16) {
                            for (std::int64_t k = k0; k < k1; ++k) {
                                ++steps_checked;
                                const double d = norm(separation(k, nullptr));
                                if (d < reach * (1 - 1e-9)) {
                                    ADD_FAILURE() << "grains " << a->first << " and " << b->first
                                                  << " overlap unnoticed at step " << k << ": " << d << " < " << reach;
                                    missed = true;
                                    break;
                                }
                            }
                            continue;
                        }
                        Vec3 w;
                        const double d = norm(separation(k0, &w));
                        const double span = static_cast<double>(k1 - k0) * dt;
                        if (d - (norm(w) + A * span) * span > reach) continue;
                        const std::int64_t part = (k1 - k0 + 15) / 16;
                        for (std::int64_t k = k0; k < k1; k += part) todo.push_back({k, std::min(k + part, k1)});
                    }
                }
        }
    EXPECT_FALSE(missed);
    EXPECT_GT(pairs_checked, 10000);
    EXPECT_GT(steps_checked, 20000);  // the walk did come close to many pairs, step by step
    if (pairs_checked_out) *pairs_checked_out = pairs_checked;
    return r;
}

}  // namespace

TEST(FastEngineGas, NoContactIsMissedInUniformGas) {
    model::Case c = gas_case(model::GasModel::uniform, 400, model::EngineKind::fast);
    c.process.carrier_gas_m3_s = 2 * units::litre_per_min;  // the densest stream
    run_checking_no_contact_is_missed(c);
}

// The test above is weak: in a gentle uniform gas equal grains curve alike,
// and touch bounds that ignore the curving (A / 1000, broken on purpose)
// still pass it. Here a fast gas (15 m/s, the grains' ~7) drives 15-45 um
// grains apart (the drag's acceleration goes as 1/r^2), so that paths curve
// relative to each other by hundreds of m/s^2. With A / 1000 this test fails
// (missed touches found late, deep in overlap, throw grains beyond the drag
// law's acceleration bound); with the bounds as they are it passes.
TEST(FastEngineGas, NoContactIsMissedInAFastUniformGasOverMixedSizes) {
    model::Case c = gas_case(model::GasModel::uniform, 1200, model::EngineKind::fast);
    c.process.carrier_gas_m3_s = 2 * units::litre_per_min;
    c.gas.velocity_m_s = {1.0, -0.5, 15.0};
    c.powder.size_distribution = model::SizeDistributionKind::lognormal;
    c.powder.d10_m = 20 * units::um;
    c.powder.d50_m = 32 * units::um;
    c.powder.d90_m = 45 * units::um;
    run_checking_no_contact_is_missed(c);
}

TEST(FastEngineGas, NoContactIsMissedInTheJets) {
    model::Case c = gas_case(model::GasModel::jets, 400, model::EngineKind::fast);
    c.process.carrier_gas_m3_s = 2 * units::litre_per_min;
    run_checking_no_contact_is_missed(c);
}

TEST(FastEngineGas, NoContactIsMissedInAField) {
    model::Case c = gas_case(model::GasModel::field, 400, model::EngineKind::fast);
    c.process.carrier_gas_m3_s = 2 * units::litre_per_min;
    c.gas.field_file = write_swirl_field();
    run_checking_no_contact_is_missed(c);
}

// Grains that fly freely (contacts off) follow the same drag path in both
// engines: the fast engine's pieces against the reference engine's leapfrog
// steps with the drag kick, for each gas model and drag law. What is
// compared is each engine's own state where it removes a grain, at its first
// step outside the box, with the box ending at the 13 mm stand-off and at the
// case's 20 mm: agreement to 1e-7 m and 1e-5 m/s, the leapfrog's error with
// the drag kicked from the half-step velocity (first order in dt = 3e-9 s:
// ~1e-9 m and 1e-6 m/s over a 3 ms flight, 3e-8 m at most), against the
// pieces' 1e-9 m. (The work plane's crossings are not compared here: the
// recorder finds them by walking the same drag law from the same inflow
// state in both engines, so they agree by construction.)
TEST(FastEngineGas, ContactFreeGrainsFollowTheReferenceEnginesPath) {
    struct Gas {
        model::GasModel model;
        model::DragLaw law;
    };
    for (const Gas gas : {Gas{model::GasModel::jets, model::DragLaw::schiller_naumann},
                          Gas{model::GasModel::uniform, model::DragLaw::putnam},
                          Gas{model::GasModel::field, model::DragLaw::schiller_naumann}}) {
        for (const double depth_mm : {13.0, 20.0}) {
            model::Case c = gas_case(gas.model, 60, model::EngineKind::reference);
            if (gas.model == model::GasModel::field) c.gas.field_file = write_swirl_field();
            c.gas.drag = gas.law;
            c.contact.enabled = false;
            c.domain.depth_m = depth_mm * units::mm;
            c.domain.standoffs_m = {0.5 * depth_mm * units::mm, depth_mm * units::mm};
            const std::string what =
                std::string(model::to_string(gas.model)) + ", box to " + std::to_string(depth_mm) + " mm";
            FlightLog ref_log, fast_log;
            RunOptions o;
            o.observers = {&ref_log};
            run_case(c, o);
            c.run.engine = model::EngineKind::fast;
            o.observers = {&fast_log};
            run_case(c, o);
            ASSERT_EQ(ref_log.left.size(), 60u) << what;
            ASSERT_EQ(fast_log.left.size(), 60u) << what;
            int at_the_bottom = 0;
            for (const auto& [g, x] : ref_log.left_at) {
                EXPECT_LT(norm(fast_log.left_at.at(g) - x), 1e-7) << what << ", grain " << g;
                EXPECT_LT(norm(fast_log.left_velocity.at(g) - ref_log.left_velocity.at(g)), 1e-5)
                    << what << ", grain " << g;
                at_the_bottom += x.z > c.domain.depth_m;
            }
            EXPECT_GT(at_the_bottom, 50) << what << ": most grains leave through the plane compared";
            // The drag did act: the paths are not the ballistic ones.
            model::Case still = c;
            still.gas.model = model::GasModel::none;
            FlightLog ballistic;
            o.observers = {&ballistic};
            run_case(still, o);
            EXPECT_GT(norm(ballistic.left_velocity.at(0) - fast_log.left_velocity.at(0)), 1e-2) << what;
        }
    }
}

// A dense stream in the jets: the collided fractions of both engines agree
// within the tolerance of docs/theory/statistics.md#agreement and grain by grain (paired_runs.hpp), and every
// work-plane measure within three paired standard errors (the same inflow:
// only the grains whose crossings differ count).
TEST(FastEngineGas, StreamInTheJetsAgreesWithTheReferenceEngine) {
    // 250 grains: the reference engine steps every grain through the jets (80 s of CI's test stage at 400).
    model::Case c = gas_case(model::GasModel::jets, 250, model::EngineKind::reference);
    c.process.carrier_gas_m3_s = 2 * units::litre_per_min;
    RunOptions o;
    o.keep_contacts = false;
    o.keep_influence = true;
    o.keep_crossings = true;
    const test_support::EngineRuns runs(c, o);
    const RunResult &ref = runs.reference, &fast = runs.fast;
    ASSERT_EQ(ref.standoffs.size(), fast.standoffs.size());
    test_support::expect_paired_agreement(runs, "jets");
    for (std::size_t s = 0; s < ref.standoffs.size(); ++s) {
        const double se = std::hypot(ref.standoffs[s].standard_error, fast.standoffs[s].standard_error);
        EXPECT_GT(ref.standoffs[s].fraction, 0.02);
        EXPECT_LT(std::abs(fast.standoffs[s].fraction - ref.standoffs[s].fraction), 3 * se + 0.01)
            << "ref " << ref.standoffs[s].fraction << " fast " << fast.standoffs[s].fraction;
        // The grains no contact touched cross at the same points in both
        // engines (measured: exactly), but their distances from the centroid,
        // which the collided grains shift, move with it: d86, one grain's
        // distance from it, by up to twice the shift (1.2e-7 m here at the
        // first plane, where d86 moves 2.4e-7 m), which the paired error,
        // counting the collided grains' own crossings only, leaves out.
        std::map<std::int64_t, Vec3> untouched;
        for (const observe::Crossing& x : ref.stream.crossings[s])
            if (x.contacts_before == 0) untouched[x.grain] = x.position;
        double apart = 0.0;
        for (const observe::Crossing& x : fast.stream.crossings[s])
            if (auto it = untouched.find(x.grain); x.contacts_before == 0 && it != untouched.end())
                apart = std::max(apart, norm(x.position - it->second));
        EXPECT_EQ(apart, 0.0);
        const observe::WorkPlaneMeasures &a = ref.stream.work_plane[s].measures,
                                         &b = fast.stream.work_plane[s].measures;
        const double centroid_shift =
            std::hypot(a.value.centroid_x_m - b.value.centroid_x_m, a.value.centroid_y_m - b.value.centroid_y_m);
        test_support::expect_paired_work_plane_agreement(a, b, "jets, stand-off " + std::to_string(s),
                                                         2.0 * centroid_shift);
    }
}

// What the engine counts of its own work (engines::EngineWork, bench/gas_cost
// --work): for one grain in the jets, exactly the pieces of its path from its
// anchor to the piece in which it leaves the box (walked here with the law),
// one plan and a renewal per renew event; for streams, counts that add up.
TEST(FastEngineGas, TheEngineCountsItsWork) {
    model::Case one = gas_case(model::GasModel::jets, 1, model::EngineKind::fast);
    FlightLog log;
    RunOptions o;
    o.observers = {&log};
    o.work_plane = false;
    const engines::EngineWork w = run_case(one, o).stats.work;
    ASSERT_EQ(log.flights.at(0).size(), 1u);
    const FlightLog::Anchor& a = log.flights.at(0).front();
    const auto law = inflow::ResolvedStream(one).drag;
    const engines::DomainBox box = engines::domain_box_of(one);
    std::int64_t pieces = 0;
    law->walk(a.t, a.x, a.v, log.radius.at(0), [&](const motion::DragPiece& p) {
        ++pieces;
        return !(law->time_to_exit(p, p.t0, box) < std::numeric_limits<double>::infinity());
    });
    EXPECT_GT(pieces, 20);
    EXPECT_EQ(w.pieces, pieces);
    EXPECT_EQ(w.path_plans, 1);
    EXPECT_EQ(w.path_renewals, w.events[5]);
    EXPECT_EQ(w.path_renewals, (pieces - 2) / 7);  // the plan holds 8 pieces, each renewal 7 more (8, the kept one)
    EXPECT_EQ(w.pair_predictions, 0);

    for (const model::GasModel gas : {model::GasModel::none, model::GasModel::jets}) {
        const model::Case c = gas_case(gas, 300, model::EngineKind::fast);
        const RunResult r = run_case(c, o);
        const engines::EngineWork& s = r.stats.work;
        const std::string what = model::to_string(gas);
        std::int64_t events = 0;
        for (const std::int64_t n : s.events) events += n;
        EXPECT_EQ(events, r.stats.events) << what;
        EXPECT_EQ(s.events[0], 300) << what;  // one insertion each
        if (gas == model::GasModel::none) {
            EXPECT_EQ(s.crossings_lateral, 0) << what;  // columns: cells span the domain across the axis
        } else {
            EXPECT_GT(s.crossings_lateral, 0) << what;
        }
        EXPECT_GT(s.crossings_axial, 0) << what;
        EXPECT_LE(s.crossings_lateral + s.crossings_axial, s.events[4]) << what;
        EXPECT_GT(s.pair_predictions, 300) << what;
        if (gas == model::GasModel::none) {
            EXPECT_EQ(s.pieces + s.path_plans + s.path_renewals + s.pairs_apart_by_tubes + s.touch_bounds, 0) << what;
        } else {
            // Each entry, and after each contact its grains' new flights (none for a grain that leaves in contact).
            EXPECT_GT(s.path_plans, 300) << what;
            EXPECT_LE(s.path_plans, 300 + 2 * r.contacts) << what;
            EXPECT_GT(s.path_renewals, 300) << what;
            EXPECT_GT(s.pieces, 20 * 300) << what;
            EXPECT_GT(s.pairs_apart_by_tubes, s.pair_predictions / 2) << what;
            EXPECT_LT(s.pairs_apart_by_tubes, s.pair_predictions) << what;
            EXPECT_GT(s.touch_bounds, 0) << what;
        }
    }
}
