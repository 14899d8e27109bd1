// A single grain's impact on the work piece against closed forms: the contact
// law of contact/wall_contact.hpp, stepped by the TimeStepper as both engines
// step it (engines/substrate_wall.hpp).
#include "dedstream/contact/wall_contact.hpp"
#include "engines/stepper_test_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dedstream/contact/cundall_strack.hpp"
#include "dedstream/core/constants.hpp"
#include "dedstream/core/sphere.hpp"
#include "dedstream/engines/time_stepper.hpp"

using namespace dedstream;
using dedstream::engines::test_support::inconel_stepper_config;

namespace {

constexpr double radius = 15e-6, density = 8170.0, youngs = 208e9, poisson = 0.294;
const double mass = sphere_mass_kg(density, radius);
const double wall_z = 1e-3;

struct ImpactLog final : observe::Observer {
    std::vector<observe::WallImpact> impacts;
    std::vector<double> left;
    void on_wall_impact(const observe::WallImpact& w) override { impacts.push_back(w); }
    void on_grain_left(std::int64_t, double t, const Vec3&, const Vec3&) override { left.push_back(t); }
};

model::Powder inconel() {
    model::Powder p;
    p.youngs_modulus_pa = youngs;
    p.poisson_ratio = poisson;
    p.density_kg_m3 = density;
    return p;
}

engines::StepperConfig wall_config(double e, double mu, double f, Vec3 gravity = {}) {
    const double dt = f * radius * std::sqrt(density / youngs);
    engines::StepperConfig c = inconel_stepper_config(dt, gravity);
    c.substrate.standoff_m = wall_z;
    c.substrate.restitution = e;
    c.substrate.friction = mu;
    c.substrate.max_impacts = 1000;
    c.wall_material = inconel();
    return c;
}

// One grain hitting the wall at velocity v (no gravity), its first impact;
// the grain touches 3.3 steps after the start.
observe::WallImpact impact(const Vec3& v, double e, double mu, double f = 0.005) {
    const engines::StepperConfig config = wall_config(e, mu, f);
    ImpactLog log;
    engines::TimeStepper s(config, log);
    const double z0 = wall_z - radius - v.z * 3.3 * config.timestep_s;
    s.add_grain(0, {0, 0, z0}, v, radius);
    for (long k = 0; k < 10000000 && log.impacts.empty(); ++k) s.step();
    if (log.impacts.empty()) return {};  // (fails the caller's checks)
    return log.impacts[0];
}

// The wall's K_N is YADE's for a sphere against a Wall (both radii the sphere's): E r.
double wall_stiffness() { return youngs * radius; }

}  // namespace

TEST(WallContact, TheWallsStiffnessIsYadesForASphereOnAWall) {
    model::Substrate s;
    s.restitution = 1.0;
    const contact::WallProperties p = contact::wall_properties(inconel(), s, radius, mass);
    EXPECT_DOUBLE_EQ(p.normal_stiffness, youngs * radius);
    EXPECT_NEAR(p.shear_stiffness, poisson * youngs * radius, 1e-9 * youngs * radius);
    EXPECT_EQ(p.normal_damping, 0.0);
}

TEST(WallContact, HeadOnRestitutionIsE) {
    for (double e : {1.0, 0.8, 0.5, 0.2}) {
        const observe::WallImpact w = impact({0, 0, 2.0}, e, 0.3);
        EXPECT_EQ(w.outcome, observe::WallOutcome::rebounded);
        EXPECT_NEAR(-w.velocity_after.z / 2.0, e, 2e-3) << "e = " << e;
        EXPECT_NEAR(w.velocity_after.x, 0.0, 1e-12);
        EXPECT_FALSE(w.sliding);
    }
}

TEST(WallContact, ElasticContactLastsPiSqrtMassOverKn) {
    const double expected = pi * std::sqrt(mass / wall_stiffness());
    const observe::WallImpact w = impact({0, 0, 2.0}, 1.0, 0.3);
    EXPECT_NEAR((w.end_time_s - w.onset_time_s) / expected, 1.0, 2e-3);
    // The damped one lasts pi / omega_d.
    const double e = 0.5, beta = -std::log(e) / std::sqrt(pi * pi + std::log(e) * std::log(e));
    const observe::WallImpact d = impact({0, 0, 2.0}, e, 0.3);
    EXPECT_NEAR((d.end_time_s - d.onset_time_s) / (expected / std::sqrt(1 - beta * beta)), 1.0, 2e-3);
}

// At a grazing angle the contact point slides throughout: the tangential
// impulse is mu times the compressive normal impulse, mu (1 + e) m v_n when
// elastic. With a dashpot the normal force pulls (F < 0) after its
// compressive part, which ends where the rebound speed is largest, so the
// Coulomb impulse is mu m (v_n + max rebound speed). (The dashpot also gives
// F_N = c v_n at once, while the shear spring needs K_S w t = mu c v_n to
// reach the cap: 0.4 ns at w = 5 m/s, 0.75 % of the impulse; at 50 m/s, 0.06 %.)
TEST(WallContact, GrazingImpactSlidesThroughoutAtTheCoulombLimit) {
    const double vn = 1.0, vt = 5.0, mu = 0.3;
    const observe::WallImpact w = impact({vt, 0, vn}, 1.0, mu);
    EXPECT_TRUE(w.sliding);
    EXPECT_NEAR(vt - w.velocity_after.x, mu * (1 + 1.0) * vn, 2e-3 * mu * vn);
    EXPECT_NEAR(-w.velocity_after.z, vn, 2e-3);

    const double e = 0.6;
    const double omega = std::sqrt(wall_stiffness() / mass);
    const double zeta = -std::log(e) / std::sqrt(pi * pi + std::log(e) * std::log(e));
    const double omega_d = omega * std::sqrt(1 - zeta * zeta);
    double fastest_rebound = 0.0;  // -du/dt of the damped oscillator, its largest value in contact
    for (int k = 0; k <= 100000; ++k) {
        const double t = k * (pi / omega_d) / 100000;
        const double du = vn * std::exp(-zeta * omega * t) *
                          (std::cos(omega_d * t) - zeta / std::sqrt(1 - zeta * zeta) * std::sin(omega_d * t));
        fastest_rebound = std::max(fastest_rebound, -du);
    }
    EXPECT_GT(fastest_rebound, e * vn);
    const observe::WallImpact d = impact({10 * vt, 0, vn}, e, mu);
    EXPECT_NEAR(-d.velocity_after.z, e * vn, 2e-3);
    EXPECT_NEAR(10 * vt - d.velocity_after.x, mu * (vn + fastest_rebound), 3e-3 * mu * vn);
}

// Near normal incidence the contact point sticks: the tangential spring
// (K_S = nu K_N) against the grain's tangential inertia m_t = m / (1 + m r^2 / I)
// = 2m/7 oscillates at omega_t = sqrt(K_S / m_t) = sqrt(3.5 nu) omega_n, and
// the contact point's tangential speed ends as w0 cos(pi omega_t / omega_n):
// the centre's loses (2/7) w0 (1 - cos(pi sqrt(3.5 nu))).
TEST(WallContact, NearNormalImpactSticksAsATangentialSpring) {
    const double vn = 1.0, vt = 0.05, mu = 0.3;
    const observe::WallImpact w = impact({vt, 0, vn}, 1.0, mu);
    const double expected = (2.0 / 7.0) * vt * (1 - std::cos(pi * std::sqrt(3.5 * poisson)));
    EXPECT_NEAR((vt - w.velocity_after.x) / expected, 1.0, 1e-2);
    // Far below the sliding bound mu (1 + e) v_n.
    EXPECT_LT(vt - w.velocity_after.x, 0.2 * mu * 2 * vn);
}

TEST(WallContact, ElasticFrictionlessImpactConservesEnergy) {
    const Vec3 v{1.3, -0.4, 2.0};
    const observe::WallImpact w = impact(v, 1.0, 0.0);
    EXPECT_NEAR(norm(w.velocity_after) / norm(v), 1.0, 1e-4);
    EXPECT_DOUBLE_EQ(w.velocity_after.x, v.x);  // no tangential force at all
    EXPECT_DOUBLE_EQ(w.velocity_after.y, v.y);
}

// A grain bouncing with e = 0.5 lands at the impact whose rebound would lift
// it by less than its diameter, v_n,out^2 < 4 g r. Gravity is raised to
// 1e5 m/s^2 so that the flights between bounces take few steps; then
// sqrt(4 g r) = 2.45 m/s, and from 20 m/s the rebounds are 10, 5, 2.5 and
// 1.25 m/s: the 4th impact lands it.
TEST(SubstrateWall, ABouncingGrainLandsWhenItCanNoLongerRiseByItsDiameter) {
    const double g = 1e5;
    const engines::StepperConfig config = wall_config(0.5, 0.3, 0.05, {0, 0, g});
    ImpactLog log;
    engines::TimeStepper s(config, log);
    s.add_grain(0, {0, 0, wall_z - radius - 1e-8}, {0, 0, 20.0}, radius);
    for (long k = 0; k < 20000000 && log.left.empty(); ++k) s.step();  // a bound: fail, never hang
    ASSERT_FALSE(log.left.empty());
    ASSERT_EQ(log.impacts.size(), 4u);
    for (std::size_t k = 0; k + 1 < log.impacts.size(); ++k) {
        EXPECT_EQ(log.impacts[k].outcome, observe::WallOutcome::rebounded) << k;
        EXPECT_NEAR(-log.impacts[k].velocity_after.z, 20.0 / std::pow(2.0, static_cast<double>(k + 1)), 0.05) << k;
    }
    EXPECT_EQ(log.impacts.back().outcome, observe::WallOutcome::landed);
    EXPECT_NEAR(-log.impacts.back().velocity_after.z, 1.25, 0.01);
    EXPECT_DOUBLE_EQ(log.left[0], log.impacts.back().end_time_s);
    EXPECT_EQ(s.grains_in_flight(), 0u);
}

TEST(SubstrateWall, TheLastAllowedImpactLandsTheGrain) {
    engines::StepperConfig config = wall_config(1.0, 0.3, 0.05, {0, 0, 1e5});
    config.substrate.max_impacts = 3;
    ImpactLog log;
    engines::TimeStepper s(config, log);
    s.add_grain(0, {0, 0, wall_z - radius - 1e-8}, {0, 0, 5.0}, radius);
    for (long k = 0; k < 20000000 && log.left.empty(); ++k) s.step();  // a bound: fail, never hang
    ASSERT_FALSE(log.left.empty());
    ASSERT_EQ(log.impacts.size(), 3u);
    EXPECT_EQ(log.impacts[2].impact, 3);
    EXPECT_EQ(log.impacts[1].outcome, observe::WallOutcome::rebounded);
    EXPECT_EQ(log.impacts[2].outcome, observe::WallOutcome::landed);
}

// Strongly damped, a grain set down at rest on the wall under gravity never
// leaves it (the overlap settles at m g / K_N, about 4e-12 m at the raised
// gravity): after 10 head-on durations it rests there and is landed.
TEST(SubstrateWall, AGrainHeldAgainstTheWallRestsThereAndLands) {
    const engines::StepperConfig config = wall_config(0.05, 0.3, 0.05, {0, 0, 1e5});
    ImpactLog log;
    engines::TimeStepper s(config, log);
    s.add_grain(0, {0, 0, wall_z - radius}, {}, radius);
    for (int k = 0; k < 100000 && log.left.empty(); ++k) s.step();
    ASSERT_EQ(log.impacts.size(), 1u);
    EXPECT_EQ(log.impacts[0].outcome, observe::WallOutcome::landed);
    const contact::WallProperties p = contact::wall_properties(inconel(), config.substrate, radius, mass);
    // The damped spring's head-on duration pi / (omega sqrt(1 - beta^2)), written out (not the library's).
    const double omega = std::sqrt(p.normal_stiffness / mass);
    const double beta = p.normal_damping / (2.0 * std::sqrt(mass * p.normal_stiffness));
    const double duration = M_PI / (omega * std::sqrt(1.0 - beta * beta));
    EXPECT_NEAR(contact::wall_contact_duration_s(p, mass), duration, 1e-12 * duration);
    const double held = log.impacts[0].end_time_s - log.impacts[0].onset_time_s;
    EXPECT_GT(held, 10 * duration);
    EXPECT_LT(held, 10 * duration + 2 * config.timestep_s);
}
