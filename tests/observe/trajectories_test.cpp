#include "dedstream/observe/trajectories.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "dedstream/core/parallel.hpp"
#include "dedstream/gas/gas_model.hpp"
#include "dedstream/inflow/inflow_source.hpp"
#include "dedstream/inflow/resolved_stream.hpp"
#include "dedstream/io/case_file.hpp"
#include "dedstream/simulation.hpp"

using namespace dedstream;
using namespace dedstream::observe;

namespace {

const motion::FlightLaw gravity(Vec3{0, 0, 9.81});

// The test's own parabola-plane intersection: z0 + vz t + g t^2 / 2 = s, the later root.
double crossing_time(double z0, double vz, double s, double g = 9.81) {
    return (-vz + std::sqrt(vz * vz + 2 * g * (s - z0))) / g;
}

model::Case contact_free(std::int64_t grains, model::EngineKind engine) {
    toml::table t;
    io::apply_override(t, "powder.grains=" + std::to_string(grains));
    io::apply_override(t, "contact.enabled=false");
    io::apply_override(t, "process.dispersion=strong");
    model::Case c = io::build_case(t);
    c.run.engine = engine;
    return c;
}

// The points of many planes at once equal the plane-by-plane search, bit for bit.
void expect_same_points(const TrajectoryRecorder::PlanePoints& all, const std::vector<double>& x,
                        const std::vector<double>& y, const std::vector<std::int64_t>& g, double plane) {
    ASSERT_EQ(all.size(), g.size()) << "plane " << plane;
    for (std::size_t i = 0; i < g.size(); ++i) {
        EXPECT_EQ(all[i].grain, g[i]) << "plane " << plane;
        EXPECT_EQ(all[i].x, x[i]) << "plane " << plane;
        EXPECT_EQ(all[i].y, y[i]) << "plane " << plane;
    }
}

// Where gravity alone puts grain 0 of begin_a_contact at its contact's onset (0.5 us).
constexpr double onset_s = 0.5e-6;
constexpr double ballistic_onset_z = 4.999e-3 + 1.0 * onset_s + 0.5 * 9.81 * onset_s * onset_s;

// A crossing of plane s on the straight drift ending at (t1, x1): its time
// and position follow from the drift's velocity and that end alone.
void expect_on_the_drift_ending_at(const Crossing& c, double s, double t1, const Vec3& x1) {
    EXPECT_NEAR(c.position.z, s, 1e-18);
    EXPECT_NEAR(c.time_s, t1 - (x1.z - s) / c.velocity.z, 1e-18);
    EXPECT_NEAR(c.position.x, x1.x - c.velocity.x * (t1 - c.time_s), 1e-18);
}

// Under drag the drift's start, the onset, lies beyond gravity's parabola by
// a t^2 / 2 with the drag's acceleration at entry a = (u - v) f(Re) / tau
// (Schiller-Naumann: f = 1 + 0.15 Re^0.687; tau = rho d^2 / (18 mu)): ~6e-11 m.
// The next term, a' t^3 / 6 with a' ~ -1.3 (f / tau) a (f grows as Re^0.3
// here), is -1.3e-15 m.
void expect_drift_starts_at_the_dragged_onset(const Crossing& c, const model::Case& k, const Vec3& v0, double t1,
                                              const Vec3& x1) {
    const double d = 30e-6;  // begin_a_contact's grain
    const Vec3 relative = Vec3{k.gas.velocity_m_s[0], k.gas.velocity_m_s[1], k.gas.velocity_m_s[2]} - v0;
    const double re = k.gas.density_kg_m3 * d * norm(relative) / k.gas.viscosity_pa_s;
    const double tau = k.powder.density_kg_m3 * d * d / (18 * k.gas.viscosity_pa_s);
    const Vec3 a = relative * ((1 + 0.15 * std::pow(re, 0.687)) / tau);
    const Vec3 start = x1 - c.velocity * (t1 - onset_s);
    EXPECT_NEAR(start.z, ballistic_onset_z + 0.5 * a.z * onset_s * onset_s, 3e-15);
    EXPECT_NEAR(start.x, v0.x * onset_s + 0.5 * a.x * onset_s * onset_s, 3e-15);
}

// Grain 0 from z = 4.999 mm at 1 m/s down; a contact with grain 1 begins at
// 0.5 us; the stepper's drifts: (1 us, z = 4.9996 mm), then across z = 5 mm
// sideways to (2 us, 5.0006 mm); then free again, sideways at 1 m/s, until `left_s`.
void begin_a_contact(TrajectoryRecorder& rec, const Vec3& v = {0, 0, 1.0}) {
    rec.on_grain_inserted(0, 0.0, {0, 0, 4.999e-3}, v, 15e-6);
    rec.on_free_flight(0, 0.0, {0, 0, 4.999e-3}, v);
    ContactRecord c;
    c.grain_i = 0;
    c.grain_j = 1;
    c.onset_time_s = 0.5e-6;
    rec.on_contact_began(c);
}

void fly_through_a_contact(TrajectoryRecorder& rec, double left_s) {
    begin_a_contact(rec);
    rec.on_contact_motion(0, 1e-6, {0, 0, 4.9996e-3}, 2e-6, {2e-6, 0, 5.0006e-3});
    rec.on_free_flight(0, 2e-6, {2e-6, 0, 5.0006e-3}, {1.0, 0, 1.0});
    rec.on_grain_left(0, left_s, {}, {});
    rec.finish();
}

// The points of two recorders' planes, equal to the bit plane by plane; how many there are.
std::size_t equal_plane_points(const std::vector<TrajectoryRecorder::PlanePoints>& a,
                               const std::vector<TrajectoryRecorder::PlanePoints>& b,
                               const std::vector<double>& planes) {
    EXPECT_EQ(a.size(), b.size());
    std::size_t points = 0;
    for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
        EXPECT_EQ(a[k].size(), b[k].size()) << planes[k];
        for (std::size_t i = 0; i < std::min(a[k].size(), b[k].size()); ++i) {
            EXPECT_EQ(a[k][i].grain, b[k][i].grain) << planes[k];
            EXPECT_EQ(a[k][i].x, b[k][i].x);
            EXPECT_EQ(a[k][i].y, b[k][i].y);
        }
        points += a[k].size();
    }
    return points;
}

}  // namespace

// A contact-free stream: every grain's crossing of each stand-off is the
// analytical parabola-plane intersection from its entry state, in both engines.
TEST(Trajectories, CrossingsOfAContactFreeStreamAreTheParabolasIntersections) {
    for (auto engine : {model::EngineKind::fast, model::EngineKind::reference}) {
        const model::Case c = contact_free(engine == model::EngineKind::fast ? 2000 : 150, engine);
        RunOptions o;
        o.keep_crossings = true;
        const RunResult r = run_case(c, o);
        EXPECT_EQ(r.contacts, 0);
        std::vector<inflow::InflowGrain> grains;
        inflow::InflowSource source(c);
        while (auto g = source.next()) grains.push_back(*g);
        ASSERT_EQ(r.stream.crossings.size(), 2u);
        for (std::size_t k = 0; k < 2; ++k) {
            const double s = c.domain.standoffs_m[k];
            const auto& crossings = r.stream.crossings[k];
            ASSERT_EQ(crossings.size(), grains.size());  // strong dispersion still lands inside 20 mm
            double worst = 0;
            for (const Crossing& x : crossings) {
                const inflow::InflowGrain& g = grains[static_cast<std::size_t>(x.grain)];
                const double tau = crossing_time(g.position.z, g.velocity.z, s);
                EXPECT_NEAR(x.time_s, g.time_s + tau, 1e-15);
                worst = std::max({worst, std::abs(x.position.x - (g.position.x + g.velocity.x * tau)),
                                  std::abs(x.position.y - (g.position.y + g.velocity.y * tau)),
                                  std::abs(x.position.z - s)});
                EXPECT_EQ(x.contacts_before, 0);
            }
            EXPECT_LE(worst, 1e-12) << "engine " << model::to_string(engine) << ", plane " << s;
        }
    }
}

// Under drag too: with Stokes drag in a uniform gas u the path has a closed
// form, x(t) = x0 + w t + tau (v0 - w)(1 - exp(-t / tau)) with w = u + g tau
// (written out here, not the library's), and every crossing the recorder
// reports (found on the path's quintic pieces, in both engines' runs) is its
// root to the pieces' accuracy: 1e-9 m, 1e-12 s, 1e-7 m/s.
TEST(Trajectories, CrossingsUnderStokesDragAreTheClosedFormsRoots) {
    for (auto engine : {model::EngineKind::fast, model::EngineKind::reference}) {
        model::Case c = contact_free(engine == model::EngineKind::fast ? 400 : 40, engine);
        c.gas.model = model::GasModel::uniform;
        c.gas.drag = model::DragLaw::stokes;
        c.gas.velocity_m_s = {0.6, -0.3, 4.0};
        RunOptions o;
        o.keep_crossings = true;
        const RunResult r = run_case(c, o);
        std::vector<inflow::InflowGrain> grains;
        inflow::InflowSource source(c);
        while (auto g = source.next()) grains.push_back(*g);
        const Vec3 u{0.6, -0.3, 4.0};
        ASSERT_EQ(r.stream.crossings.size(), 2u);
        for (std::size_t k = 0; k < 2; ++k) {
            const double s = c.domain.standoffs_m[k];
            const auto& crossings = r.stream.crossings[k];
            ASSERT_GT(crossings.size(), grains.size() * 9 / 10);
            for (const Crossing& x : crossings) {
                const inflow::InflowGrain& g = grains[static_cast<std::size_t>(x.grain)];
                const double d = 2.0 * g.radius_m;
                const double tau = c.powder.density_kg_m3 * d * d / (18.0 * c.gas.viscosity_pa_s);
                const Vec3 w = u + Vec3{0.0, 0.0, 9.81} * tau;  // g = 9.81 m/s2 along +z: docs/theory/frame.md#frame
                const auto at = [&](double t) {
                    const double decay = 1.0 - std::exp(-t / tau);
                    return g.position + w * t + (g.velocity - w) * (tau * decay);
                };
                double lo = 0.0, hi = 1e-2;  // z rises monotonically here (w.z > 0, v0.z > 0)
                for (int i = 0; i < 200; ++i) ((at(0.5 * (lo + hi)).z < s) ? lo : hi) = 0.5 * (lo + hi);
                const double t = 0.5 * (lo + hi);
                const Vec3 v = w + (g.velocity - w) * std::exp(-t / tau);
                EXPECT_NEAR(x.time_s, g.time_s + t, 1e-12) << x.grain;
                EXPECT_LT(norm(x.position - at(t)), 1e-9) << x.grain;
                EXPECT_LT(norm(x.velocity - v), 1e-7) << x.grain;
            }
        }
    }
}

// A grain whose contact carries it across a plane crosses on the stepper's
// straight drifts: from the onset point to the first overlapping step, then step by step.
TEST(Trajectories, ACrossingInsideAContactIsOnTheDriftLine) {
    TrajectoryRecorder rec(gravity, 2, {5e-3});
    // The contact begins 0.5 us later, 0.5e-6 m further down (and a little gravity).
    fly_through_a_contact(rec, 1e-3);
    const auto x = rec.first_crossing(0, 5e-3);
    ASSERT_TRUE(x);
    const double u = (5e-3 - 4.9996e-3) / (5.0006e-3 - 4.9996e-3);
    EXPECT_NEAR(x->time_s, 1e-6 + u * 1e-6, 1e-18);
    EXPECT_NEAR(x->position.x, u * 2e-6, 1e-18);
    EXPECT_EQ(x->contacts_before, 1);
    // The plane passed on the free flight after the contact is not its first crossing.
    std::int64_t visited = 0;
    rec.for_each_first_crossing(5e-3, [&](std::int64_t g, double t, const Vec3&, const Vec3&) {
        ++visited;
        EXPECT_EQ(g, 0);
        EXPECT_NEAR(t, x->time_s, 1e-18);
    });
    EXPECT_EQ(visited, 1);
    // A plane crossed on the partial drift (onset to the first step) is found there.
    TrajectoryRecorder rec2(gravity, 2, {4.99955e-3});
    begin_a_contact(rec2);
    rec2.on_contact_motion(0, 1e-6, {0, 0, 4.9999e-3}, 2e-6, {0, 0, 5.0e-3});
    rec2.finish();
    const auto y = rec2.first_crossing(0, 4.99955e-3);  // the onset is at z = 4.9995 mm
    ASSERT_TRUE(y);
    // On the line from the onset (on gravity's parabola) to the step: an
    // eighth of the way, but for gravity's 1.2e-12 m (1.3e-12 s sooner).
    const double w = (4.99955e-3 - ballistic_onset_z) / (4.9999e-3 - ballistic_onset_z);
    EXPECT_NEAR(y->time_s, onset_s + w * (1e-6 - onset_s), 1e-18);
    EXPECT_NEAR(y->position.z, 4.99955e-3, 1e-18);
    EXPECT_EQ(y->position.x, 0.0);
    EXPECT_EQ(y->position.y, 0.0);
    EXPECT_NEAR(y->velocity.z, (4.9999e-3 - ballistic_onset_z) / (1e-6 - onset_s), 1e-9);
}

// Many planes at once along a path with a contact: the planes crossed on the
// onset's partial drift and on the stepper's drifts, then the deeper ones on
// the free flight after the contact (found only if the walk took the drift
// crossings in order); a grain that starts below every plane and rises above
// them first; all as the plane-by-plane search finds them.
TEST(Trajectories, ManyPlanesAtOnceFollowContactDrifts) {
    const std::vector<double> planes = {4.99955e-3, 5e-3, 5.0003e-3, 5.5e-3, 6.5e-3};
    TrajectoryRecorder rec(gravity, 2, planes);
    rec.on_grain_inserted(0, 0.0, {0, 0, 4.999e-3}, {0, 0, 1.0}, 15e-6);
    rec.on_free_flight(0, 0.0, {0, 0, 4.999e-3}, {0, 0, 1.0});
    ContactRecord c;
    c.grain_i = 0;
    c.grain_j = 1;
    c.onset_time_s = 0.5e-6;
    rec.on_grain_inserted(1, 0.0, {0, 0, 6e-3}, {0, 0, -0.5}, 15e-6);
    rec.on_free_flight(1, 0.0, {0, 0, 6e-3}, {0, 0, -0.5});  // below all but the last, rising
    rec.on_contact_began(c);
    rec.on_contact_motion(0, 1e-6, {0, 0, 4.9996e-3}, 2e-6, {2e-6, 0, 5.0006e-3});
    rec.on_free_flight(0, 2e-6, {2e-6, 0, 5.0006e-3}, {1.0, 0, 1.0});
    rec.on_free_flight(1, 2e-6, {0, 0, 6e-3}, {0, 0, -0.5});
    rec.finish();
    std::vector<TrajectoryRecorder::PlanePoints> all;
    rec.first_crossing_points(planes, all);
    for (std::size_t k = 0; k < planes.size(); ++k) {
        std::vector<double> x, y;
        std::vector<std::int64_t> g;
        rec.first_crossing_points(planes[k], x, y, g);
        expect_same_points(all[k], x, y, g, planes[k]);
    }
    // Grain 0 crosses every plane (the first three on drifts); grain 1 all of them after its rise.
    for (std::size_t k = 0; k < planes.size(); ++k) EXPECT_EQ(all[k].size(), 2u) << planes[k];
    const double u = (5e-3 - 4.9996e-3) / (5.0006e-3 - 4.9996e-3);
    EXPECT_EQ(all[1][0].grain, 0);
    EXPECT_NEAR(all[1][0].x, u * 2e-6, 1e-18);
}

// Grains that rise back up and fall again cross once (the first downward
// crossing); grains that never reach a plane, or leave the box first, do not.
TEST(Trajectories, OnlyTheFirstDownwardCrossingCounts) {
    TrajectoryRecorder rec(gravity, 3, {});
    // Grain 0: starts below the plane (z = 1.1 mm) moving up, rises above it,
    // then falls back through it: one downward crossing.
    rec.on_free_flight(0, 0.0, {0, 0, 1.1e-3}, {0, 0, -0.2});
    // Grain 1: leaves (sideways) before it reaches the plane.
    rec.on_free_flight(1, 0.0, {0, 0, 0.0}, {1.0, 0, 0.01});
    rec.on_grain_left(1, 1e-4, {}, {});
    // Grain 2: below the plane, moving down.
    rec.on_free_flight(2, 0.0, {0, 0, 2e-3}, {0, 0, 1.0});
    rec.finish();
    const auto a = rec.first_crossing(0, 1e-3);
    ASSERT_TRUE(a);
    EXPECT_GT(a->velocity.z, 0.0);
    EXPECT_NEAR(a->position.z, 1e-3, 1e-15);
    EXPECT_FALSE(rec.first_crossing(1, 1e-3));
    EXPECT_FALSE(rec.first_crossing(2, 1e-3));
}

// The caustic asks many planes at once: one walk along each grain's path must
// give exactly what the plane-by-plane search gives, on a dense stream with
// many contacts (crossings on contact drifts, grains turned back up) and with
// planes through the outlet discs (grains that start below them).
TEST(Trajectories, ManyPlanesAtOnceEqualOnePlaneAtATime) {
    toml::table t;
    io::apply_override(t, "powder.grains=1500");
    io::apply_override(t, "process.carrier_gas_l_min=2");  // the densest stream
    io::apply_override(t, "process.dispersion=strong");
    const model::Case c = io::build_case(t);
    std::vector<double> planes = {-0.1e-3, 0.0, 0.1e-3};
    for (int k = 1; k <= 80; ++k) planes.push_back(0.25e-3 * k);
    TrajectoryRecorder rec(motion::FlightLaw::of(c), c.powder.grains, planes);
    RunOptions o;
    o.observers.push_back(&rec);
    const RunResult r = run_case(c, o);
    ASSERT_GT(r.contacts, 100);
    rec.finish();
    std::vector<TrajectoryRecorder::PlanePoints> all;
    rec.first_crossing_points(planes, all);
    ASSERT_EQ(all.size(), planes.size());
    std::size_t points = 0;
    for (std::size_t k = 0; k < planes.size(); ++k) {
        std::vector<double> x, y;
        std::vector<std::int64_t> g;
        rec.first_crossing_points(planes[k], x, y, g);
        expect_same_points(all[k], x, y, g, planes[k]);
        points += g.size();
    }
    EXPECT_GT(points, 60u * 1500u);
    // A plane not watched on the drifts, and planes out of order, take the plane-by-plane path.
    const std::vector<double> odd = {5e-3, 1e-3, 7.777e-3};
    rec.first_crossing_points(odd, all);
    for (std::size_t k = 0; k < odd.size(); ++k) {
        std::vector<double> x, y;
        std::vector<std::int64_t> g;
        rec.first_crossing_points(odd[k], x, y, g);
        expect_same_points(all[k], x, y, g, odd[k]);
    }
}

// The stepper reports contact drifts only when an observer wants them (the
// paths do; the paper's measurements do not), and the list forwards them only
// to those that do.
TEST(Trajectories, ContactDriftsGoOnlyToObserversThatWantThem) {
    struct Counting final : Observer {
        explicit Counting(bool wants) : wants_(wants) {}
        void on_contact_motion(std::int64_t, double, const Vec3&, double, const Vec3&) override { ++calls; }
        bool wants_contact_motion() const override { return wants_; }
        bool wants_;
        int calls = 0;
    };
    Counting plain(false), wanting(true);
    ObserverList list;
    list.add(plain);
    EXPECT_FALSE(list.wants_contact_motion());
    list.add(wanting);
    EXPECT_TRUE(list.wants_contact_motion());
    list.on_contact_motion(0, 0.0, {}, 1.0, {});
    EXPECT_EQ(plain.calls, 0);
    EXPECT_EQ(wanting.calls, 1);
    // Through a dense run: the drifts reach a wanting observer.
    toml::table t;
    io::apply_override(t, "powder.grains=300");
    io::apply_override(t, "process.carrier_gas_l_min=2");
    const model::Case c = io::build_case(t);
    Counting in_run(true);
    RunOptions o;
    o.observers.push_back(&in_run);
    o.work_plane = false;
    ASSERT_GT(run_case(c, o).contacts, 0);
    EXPECT_GT(in_run.calls, 0);
}

namespace {

// The jets at the densest point: many contacts, so drift crossings and
// onsets inside the caustic's planes.
model::Case jets_with_contacts(std::int64_t grains) {
    toml::table t;
    io::apply_override(t, "powder.grains=" + std::to_string(grains));
    io::apply_override(t, "gas.model=\"jets\"");
    io::apply_override(t, "process.carrier_gas_l_min=2");
    io::apply_override(t, "powder.radius_um=7.5");
    return io::build_case(t);
}

std::vector<double> watched_planes(const model::Case& c) {
    std::vector<double> w = caustic_planes_m(c);
    w.insert(w.end(), c.domain.standoffs_m.begin(), c.domain.standoffs_m.end());
    std::sort(w.begin(), w.end());
    w.erase(std::unique(w.begin(), w.end()), w.end());
    return w;
}

}  // namespace

// Under gas drag finish() keeps every watched plane's first crossings from one
// walk of each path: the stand-offs' (kept in full) are the one-grain search's
// to the bit, the other planes' points within single precision.
TEST(Trajectories, UnderDragTheKeptCrossingsAreTheSearchedOnes) {
    const model::Case c = jets_with_contacts(500);
    const std::vector<double> planes = watched_planes(c);
    TrajectoryRecorder rec(motion::FlightLaw::of(c), c.powder.grains, planes, inflow::ResolvedStream(c).drag,
                           c.domain.standoffs_m);
    RunOptions o;
    o.work_plane = false;
    o.observers = {&rec};
    const RunResult r = run_case(c, o);
    ASSERT_GT(r.contacts, 50);
    ASSERT_TRUE(rec.paths_integrated());
    rec.finish();
    EXPECT_FALSE(rec.paths_integrated());
    // The stand-offs: for_each_first_crossing from the kept table against first_crossing's walk.
    for (const double s : c.domain.standoffs_m) {
        std::int64_t seen = 0;
        rec.for_each_first_crossing(s, [&](std::int64_t g, double t, const Vec3& x, const Vec3& v) {
            const auto walked = rec.first_crossing(g, s);
            ASSERT_TRUE(walked) << "grain " << g;
            EXPECT_EQ(t, walked->time_s);
            EXPECT_EQ(x.x, walked->position.x);
            EXPECT_EQ(x.y, walked->position.y);
            EXPECT_EQ(x.z, walked->position.z);
            EXPECT_EQ(v.x, walked->velocity.x);
            EXPECT_EQ(v.z, walked->velocity.z);
            ++seen;
        });
        std::int64_t crossing = 0;
        for (std::int64_t g = 0; g < rec.grains(); ++g) crossing += rec.first_crossing(g, s) ? 1 : 0;
        EXPECT_EQ(seen, crossing) << "plane " << s;
        EXPECT_GT(seen, 400);
    }
    // Every watched plane's points; those crossed first inside a contact (on a drift) counted.
    std::vector<TrajectoryRecorder::PlanePoints> points;
    rec.first_crossing_points(planes, points);
    ASSERT_EQ(points.size(), planes.size());
    std::int64_t compared = 0;
    for (std::size_t k = 0; k < planes.size(); ++k) {
        std::size_t at = 0;
        for (std::int64_t g = 0; g < rec.grains(); ++g) {
            const auto walked = rec.first_crossing(g, planes[k]);
            if (!walked) continue;
            ASSERT_LT(at, points[k].size()) << "plane " << planes[k];
            const TrajectoryRecorder::PlanePoint& p = points[k][at++];
            ASSERT_EQ(p.grain, g);
            const double ulp = std::ldexp(1.0, -24);
            EXPECT_LE(std::abs(p.x - walked->position.x), ulp * std::abs(walked->position.x)) << planes[k];
            EXPECT_LE(std::abs(p.y - walked->position.y), ulp * std::abs(walked->position.y)) << planes[k];
            ++compared;
        }
        EXPECT_EQ(at, points[k].size()) << "plane " << planes[k];
    }
    EXPECT_GT(compared, 30000);
}

// The kept crossings do not depend on the thread count: two recorders of one
// run, finished on one thread and on two, give the same numbers to the bit.
TEST(Trajectories, UnderDragTheKeptCrossingsAreTheSameOnOneThreadAndOnTwo) {
    const model::Case c = jets_with_contacts(300);
    const std::vector<double> planes = watched_planes(c);
    TrajectoryRecorder one(motion::FlightLaw::of(c), c.powder.grains, planes, inflow::ResolvedStream(c).drag,
                           c.domain.standoffs_m);
    TrajectoryRecorder two(motion::FlightLaw::of(c), c.powder.grains, planes, inflow::ResolvedStream(c).drag,
                           c.domain.standoffs_m);
    RunOptions o;
    o.work_plane = false;
    o.observers = {&one, &two};
    run_case(c, o);
    const int threads = parallel_threads();
    const std::int64_t threshold = parallel_min_items();
    set_parallel_threads(1);
    one.finish();
    set_parallel_threads(2);
    set_parallel_min_items(0);  // 300 grains: below the threshold they would stay on one thread
    two.finish();
    set_parallel_min_items(threshold);
    set_parallel_threads(threads);
    std::vector<TrajectoryRecorder::PlanePoints> a, b;
    one.first_crossing_points(planes, a);
    two.first_crossing_points(planes, b);
    EXPECT_GT(equal_plane_points(a, b, planes), 10000u);
    std::vector<double> ta, tb;
    for (const double s : c.domain.standoffs_m) {
        one.for_each_first_crossing(s, [&](std::int64_t, double t, const Vec3& x, const Vec3&) {
            ta.push_back(t);
            ta.push_back(x.x);
        });
        two.for_each_first_crossing(s, [&](std::int64_t, double t, const Vec3& x, const Vec3&) {
            tb.push_back(t);
            tb.push_back(x.x);
        });
    }
    EXPECT_EQ(ta, tb);
}

// Under drag too a contact's drifts carry crossings: the onset's partial
// drift (its start, the free flight's end at the onset, found only in
// finish()), the stepper's drifts, then the free flight after the contact;
// the kept crossings are those the one-grain search finds.
TEST(Trajectories, UnderDragTheKeptCrossingsFollowContactDrifts) {
    toml::table t;
    io::apply_override(t, "gas.model=\"uniform\"");
    io::apply_override(t, "gas.velocity_m_s=[0.0, 0.0, 6.0]");
    const model::Case c = io::build_case(t);
    const std::vector<double> planes = {4.99955e-3, 5e-3, 5.5e-3, 6.5e-3};
    TrajectoryRecorder rec(motion::FlightLaw::of(c), 2, planes, inflow::ResolvedStream(c).drag, {5e-3});
    fly_through_a_contact(rec, 3e-3);
    ASSERT_FALSE(rec.paths_integrated());
    // The partial drift from the onset (z = 4.9995 mm) to the first step.
    std::vector<TrajectoryRecorder::PlanePoints> points;
    rec.first_crossing_points(planes, points);
    for (std::size_t k = 0; k < planes.size(); ++k) {
        const auto walked = rec.first_crossing(0, planes[k]);
        ASSERT_TRUE(walked) << planes[k];
        ASSERT_EQ(points[k].size(), 1u) << planes[k];
        EXPECT_LE(std::abs(points[k][0].x - walked->position.x), std::ldexp(std::abs(walked->position.x), -24))
            << planes[k];  // single precision
    }
    const auto partial = rec.first_crossing(0, 4.99955e-3);
    ASSERT_TRUE(partial);
    expect_on_the_drift_ending_at(*partial, 4.99955e-3, 1e-6, {0, 0, 4.9996e-3});
    expect_drift_starts_at_the_dragged_onset(*partial, c, {0, 0, 1.0}, 1e-6, {0, 0, 4.9996e-3});
    // The stepper's drift, kept in full: on the drift line, as without gas.
    std::int64_t visited = 0;
    rec.for_each_first_crossing(5e-3, [&](std::int64_t g, double time, const Vec3& x, const Vec3& v) {
        ++visited;
        EXPECT_EQ(g, 0);
        const double u = (5e-3 - 4.9996e-3) / (5.0006e-3 - 4.9996e-3);
        EXPECT_NEAR(time, 1e-6 + u * 1e-6, 1e-18);
        EXPECT_NEAR(x.x, u * 2e-6, 1e-18);
        EXPECT_NEAR(v.x, 2.0, 1e-9);
    });
    EXPECT_EQ(visited, 1);
    // The free flight after the contact, sideways at 1 m/s: 0.5 mm down at ~0.5 ms.
    EXPECT_GT(points[2][0].x, 1e-4);
    EXPECT_GT(rec.first_crossing(0, 5.5e-3)->time_s, 2e-6);
}

namespace {

// Two recorders of one run, one following the engine's pieces (on_drag_piece)
// and one walking every path again in finish() (the reference): the same
// kept rows to the bit, every watched plane's points and the stand-offs'
// times, positions and velocities. Returns the grains the first followed.
std::int64_t expect_engine_pieces_give_the_reference_rows(const model::Case& c, std::int64_t min_contacts) {
    const std::vector<double> planes = watched_planes(c);
    TrajectoryRecorder online(motion::FlightLaw::of(c), c.powder.grains, planes, inflow::ResolvedStream(c).drag,
                              c.domain.standoffs_m);
    TrajectoryRecorder reference(motion::FlightLaw::of(c), c.powder.grains, planes, inflow::ResolvedStream(c).drag,
                                 c.domain.standoffs_m);
    reference.follow_engine_pieces(false);
    EXPECT_TRUE(online.wants_drag_pieces());
    EXPECT_FALSE(reference.wants_drag_pieces());
    RunOptions o;
    o.work_plane = false;
    o.observers = {&online, &reference};
    const RunResult r = run_case(c, o);
    EXPECT_GT(r.contacts, min_contacts);
    online.finish();
    reference.finish();
    EXPECT_EQ(reference.followed_online(), 0);
    std::vector<TrajectoryRecorder::PlanePoints> a, b;
    online.first_crossing_points(planes, a);
    reference.first_crossing_points(planes, b);
    EXPECT_GT(equal_plane_points(a, b, planes), 10u * static_cast<std::size_t>(c.powder.grains));
    for (const double s : c.domain.standoffs_m) {
        std::vector<double> ta, tb;
        online.for_each_first_crossing(s, [&](std::int64_t g, double t, const Vec3& x, const Vec3& v) {
            ta.insert(ta.end(), {static_cast<double>(g), t, x.x, x.y, x.z, v.x, v.y, v.z});
        });
        reference.for_each_first_crossing(s, [&](std::int64_t g, double t, const Vec3& x, const Vec3& v) {
            tb.insert(tb.end(), {static_cast<double>(g), t, x.x, x.y, x.z, v.x, v.y, v.z});
        });
        EXPECT_EQ(ta, tb) << s;
        EXPECT_GT(ta.size(), 8u * static_cast<std::size_t>(c.powder.grains) / 2) << s;
    }
    return online.followed_online();
}

}  // namespace

// The crossings found on the engine's own pieces as it hands them over are
// those of the walk of every path from its anchors after the run: the jets,
// with many contacts (drift crossings, onsets inside the caustic's planes).
TEST(Trajectories, UnderDragTheEnginePiecesGiveTheReferenceRowsInTheJets) {
    const model::Case c = jets_with_contacts(400);
    const std::int64_t followed = expect_engine_pieces_give_the_reference_rows(c, 50);
    EXPECT_GT(followed, c.powder.grains * 9 / 10);  // nearly all: the rest (doubtful orders) walked in finish()
}

// The same in a uniform gas, integrated (Schiller-Naumann) and in closed form
// (Stokes: the onsets from the exact solution, the pieces from it too).
TEST(Trajectories, UnderDragTheEnginePiecesGiveTheReferenceRowsInAUniformGas) {
    for (const char* law : {"schiller_naumann", "stokes"}) {
        toml::table t;
        io::apply_override(t, "powder.grains=400");
        io::apply_override(t, "gas.model=\"uniform\"");
        io::apply_override(t, std::string("gas.drag=\"") + law + "\"");
        io::apply_override(t, "gas.velocity_m_s=[0.5, 0.0, 4.0]");
        io::apply_override(t, "process.carrier_gas_l_min=2");
        io::apply_override(t, "powder.radius_um=7.5");
        const model::Case c = io::build_case(t);
        const std::int64_t followed = expect_engine_pieces_give_the_reference_rows(c, 50);
        EXPECT_GT(followed, c.powder.grains * 9 / 10) << law;
    }
}

// A flight's end at a contact's onset found on handed-over pieces, as
// free_position finds it from the anchor: the pieces handed over with a
// bound well before the end (the walk and the onset's piece wait for the
// end), one past it, or none past it (the recorder integrates on). The
// crossing on the onset's partial drift is the reference's to the bit.
TEST(Trajectories, UnderDragTheOnsetFromHandedOverPiecesIsTheReferences) {
    toml::table t;
    io::apply_override(t, "gas.model=\"uniform\"");
    io::apply_override(t, "gas.velocity_m_s=[0.3, 0.0, 6.0]");
    const model::Case c = io::build_case(t);
    const auto drag = inflow::ResolvedStream(c).drag;
    const std::vector<double> planes = {4.99955e-3, 5e-3, 5.5e-3};
    auto feed = [&](TrajectoryRecorder& rec) {  // no pieces: the paths are walked in finish()
        begin_a_contact(rec, {0.2, 0, 1.0});
        rec.on_contact_motion(0, 1e-6, {1e-7, 0, 4.9996e-3}, 2e-6, {2e-6, 0, 5.0006e-3});
        rec.on_free_flight(0, 2e-6, {2e-6, 0, 5.0006e-3}, {1.0, 0, 1.0});
        rec.on_grain_left(0, 3e-3, {}, {});
        rec.finish();
    };
    // The first flight's pieces from its anchor up to (and `extra` past) the onset's, each handed over with
    // `bound` as the flight's least end; three of the second flight's.
    auto run = [&](TrajectoryRecorder& rec, int extra, double bound) {
        rec.on_grain_inserted(0, 0.0, {0, 0, 4.999e-3}, {0.2, 0, 1.0}, 15e-6);
        rec.on_free_flight(0, 0.0, {0, 0, 4.999e-3}, {0.2, 0, 1.0});
        motion::DragPiece q = drag->first_piece(0.0, {0, 0, 4.999e-3}, {0.2, 0, 1.0}, 15e-6);
        for (;;) {
            rec.on_drag_piece(0, q, bound);
            if (!(q.t1() < onset_s) && extra-- <= 0) break;
            q = drag->next_piece(q);
        }
        ContactRecord contact;
        contact.grain_i = 0;
        contact.grain_j = 1;
        contact.onset_time_s = onset_s;
        rec.on_contact_began(contact);
        rec.on_contact_motion(0, 1e-6, {1e-7, 0, 4.9996e-3}, 2e-6, {2e-6, 0, 5.0006e-3});
        rec.on_free_flight(0, 2e-6, {2e-6, 0, 5.0006e-3}, {1.0, 0, 1.0});
        q = drag->first_piece(2e-6, {2e-6, 0, 5.0006e-3}, {1.0, 0, 1.0}, 15e-6);
        for (int k = 0; k < 3; ++k, q = drag->next_piece(q)) rec.on_drag_piece(0, q, 2e-6);
        rec.on_grain_left(0, 3e-3, {}, {});
        rec.finish();
    };
    TrajectoryRecorder reference(motion::FlightLaw::of(c), 2, planes, drag, {5e-3});
    reference.follow_engine_pieces(false);
    feed(reference);
    // The last: an end promised after the onset (an engine breaking its promise): the grain is walked in
    // finish() after all, with the same rows.
    const struct {
        int extra;
        double bound;
        std::int64_t followed;
    } feeds[] = {{0, 0.0, 1}, {2, 0.0, 1}, {0, 0.4e-6, 1}, {2, 3e-6, 0}};
    for (const auto& [extra, bound, followed] : feeds) {
        TrajectoryRecorder online(motion::FlightLaw::of(c), 2, planes, drag, {5e-3});
        run(online, extra, bound);
        EXPECT_EQ(online.followed_online(), followed) << bound;
        const auto a = online.first_crossing(0, 4.99955e-3), b = reference.first_crossing(0, 4.99955e-3);
        ASSERT_TRUE(a && b);
        expect_on_the_drift_ending_at(*a, 4.99955e-3, 1e-6, {1e-7, 0, 4.9996e-3});
        expect_drift_starts_at_the_dragged_onset(*a, c, {0.2, 0, 1.0}, 1e-6, {1e-7, 0, 4.9996e-3});
        EXPECT_EQ(a->time_s, b->time_s);
        EXPECT_EQ(a->position.x, b->position.x);
        EXPECT_EQ(a->velocity.x, b->velocity.x);
        std::vector<TrajectoryRecorder::PlanePoints> pa, pb;
        online.first_crossing_points(planes, pa);
        reference.first_crossing_points(planes, pb);
        for (std::size_t k = 0; k < planes.size(); ++k) {
            ASSERT_EQ(pa[k].size(), 1u);
            ASSERT_EQ(pb[k].size(), 1u);
            EXPECT_EQ(pa[k][0].x, pb[k][0].x) << planes[k];
        }
    }
}
