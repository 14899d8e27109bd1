// The laser in the powder stream: the beam against its formulas, the
// attenuation of a uniform column of grains against Beer-Lambert, the energy
// budget, and a grain's heating against scipy's solution of the same lumped
// balance (tests/data/heating_reference.py).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/random.hpp"
#include "dedstream/model/case.hpp"
#include "dedstream/motion/flight_law.hpp"
#include "dedstream/observe/axial_optical_depth.hpp"
#include "dedstream/observe/grain_heating.hpp"
#include "dedstream/observe/laser_beam.hpp"
#include "dedstream/observe/laser_report.hpp"

#ifndef DEDSTREAM_SOURCE_DIR
#error "DEDSTREAM_SOURCE_DIR must name the source tree"
#endif

using namespace dedstream;

namespace {

constexpr double g = 9.80665;

// The power in the beam at z: the intensity integrated over the plane, by
// the midpoint rule in r out to 6 w.
double beam_power(const observe::LaserBeam& beam, double z) {
    const double w = beam.radius_m(z);
    const int n = 200000;
    const double dr = 6.0 * w / n;
    double p = 0.0;
    for (int k = 0; k < n; ++k) {
        const double r = (k + 0.5) * dr;
        p += 2.0 * pi * r * beam.intensity_w_m2(r, z) * dr;
    }
    return p;
}

model::Laser laser(model::LaserProfile profile, double waist_diameter_m, double m2) {
    model::Laser l;
    l.power_w = 1000.0;
    l.profile = profile;
    l.waist_diameter_m = waist_diameter_m;
    l.m2 = m2;
    l.focus_z_m = 13e-3;
    return l;
}

TEST(LaserBeam, RadiusFollowsTheGaussianBeamFormula) {
    const model::Laser l = laser(model::LaserProfile::gaussian, 0.6e-3, 25.0);
    const observe::LaserBeam beam(l);
    const double w0 = 0.3e-3, z_r = pi * w0 * w0 / (25.0 * 1070e-9);
    EXPECT_NEAR(beam.rayleigh_length_m(), z_r, 1e-15);
    for (double z : {0.0, 5e-3, 13e-3, 20e-3, 60e-3}) {
        const double u = (z - 13e-3) / z_r;
        EXPECT_NEAR(beam.radius_m(z), w0 * std::sqrt(1.0 + u * u), 1e-15) << z;
    }
    EXPECT_DOUBLE_EQ(beam.radius_m(13e-3), w0);
}

TEST(LaserBeam, IntensityIntegratesToThePower) {
    for (auto profile : {model::LaserProfile::gaussian, model::LaserProfile::top_hat}) {
        const observe::LaserBeam beam(laser(profile, 1e-3, 20.0));
        for (double z : {0.0, 13e-3, 20e-3})
            EXPECT_NEAR(beam_power(beam, z), 1000.0, 1000.0 * 1e-4) << model::to_string(profile) << " z " << z;
    }
}

// A case whose laser is a collimated top hat of 1 mm diameter (z_R = 0.73 m).
model::Case column_case() {
    model::Case c;
    c.laser = laser(model::LaserProfile::top_hat, 1e-3, 1.0);
    c.domain.standoffs_m = {5e-3, 10e-3, 20e-3};
    return c;
}

// Feeds one grain falling straight down from (x, y, 0) at v0 until the domain's depth.
void fall(observe::FlightRecorder& flights, const motion::FlightLaw& law, std::int64_t grain, double x, double y,
          double v0, double radius, double depth_m, double t0 = 0.0) {
    const Vec3 p{x, y, 0.0}, v{0.0, 0.0, v0};
    flights.on_grain_inserted(grain, t0, p, v, radius);
    flights.on_free_flight(grain, t0, p, v);
    const double t = law.time_to_plane_down(p, v, depth_m);
    flights.on_grain_left(grain, t0 + t, law.advance_position(p, v, t), law.advance_velocity(v, t));
}

// A uniform column: four grains over every pixel, at the quarter points,
// falling at 5 m/s from z = 0 under gravity. Its optical depth below z is
// 4 Q pi r^2 t(z) / (T dx dy) everywhere, t(z) = (sqrt(v0^2 + 2 g z) - v0) / g.
struct Column {
    model::Case c = column_case();
    motion::FlightLaw law{Vec3{0.0, 0.0, g}};
    double v0 = 5.0, radius = 15e-6, averaging_time = 0.0;
    observe::FlightRecorder flights{law};
    observe::AxialOpticalDepth depth;
    explicit Column(double tau_at_depth) : depth(observe::laser_depth_settings(c, 5.0), flights) {
        const double a = depth.pixel_m() * depth.pixel_m();
        averaging_time = 4.0 * pi * radius * radius * fall_time(c.domain.depth_m) / (tau_at_depth * a);
        std::int64_t grain = 0;
        for (int iy = 0; iy < depth.pixels(); ++iy)
            for (int ix = 0; ix < depth.pixels(); ++ix)
                for (double dx : {-0.25, 0.25})
                    for (double dy : {-0.25, 0.25})
                        fall(flights, law, grain++, depth.pixel_centre_m(ix) + dx * depth.pixel_m(),
                             depth.pixel_centre_m(iy) + dy * depth.pixel_m(), v0, radius, c.domain.depth_m);
        flights.finish();
        depth.finish(averaging_time);
    }
    double fall_time(double z) const { return (std::sqrt(v0 * v0 + 2.0 * g * z) - v0) / g; }
    double tau(double z) const {
        return 4.0 * pi * radius * radius * fall_time(z) / (averaging_time * depth.pixel_m() * depth.pixel_m());
    }
};

TEST(LaserAttenuation, UniformColumnFollowsBeerLambert) {
    const Column column(1.5);
    const observe::LaserReport r = observe::make_laser_report(column.c, column.depth, nullptr);
    ASSERT_EQ(r.planes.size(), 3u);
    double worst = 0.0;
    for (const observe::LaserPlane& p : r.planes) {
        const double expected = 1.0 - std::exp(-column.tau(p.z_m));
        EXPECT_NEAR(p.attenuation, expected, 0.03 * expected) << "z " << p.z_m;
        EXPECT_NEAR(p.power_w, 1000.0 * (1.0 - expected), 0.03 * 1000.0 * expected) << "z " << p.z_m;
        worst = std::max(worst, std::abs(p.attenuation / expected - 1.0));
    }
    RecordProperty("worst_relative_error", std::to_string(worst));
}

// A random cloud in a Gaussian beam, grains drifting sideways: the power at
// the deepest plane, absorbed and scattered add up to the beam's.
observe::LaserReport random_cloud(const model::Case& c, int n = 20000) {
    motion::FlightLaw law{Vec3{0.0, 0.0, g}};
    observe::FlightRecorder flights(law);
    observe::AxialOpticalDepth depth(observe::laser_depth_settings(c, 5.0), flights);
    RandomGenerator rng(7, RandomStream::grain_placement);
    for (std::int64_t k = 0; k < n; ++k) {
        const double x = (rng.uniform() - 0.5) * 2.4e-3, y = (rng.uniform() - 0.5) * 2.4e-3;
        const Vec3 p{x, y, 0.0}, v{(rng.uniform() - 0.5) * 0.4, (rng.uniform() - 0.5) * 0.4, 5.0};
        const double t0 = k * 1e-6;
        flights.on_grain_inserted(k, t0, p, v, 15e-6);
        flights.on_free_flight(k, t0, p, v);
        const double t = law.time_to_plane_down(p, v, c.domain.depth_m);
        flights.on_grain_left(k, t0 + t, law.advance_position(p, v, t), law.advance_velocity(v, t));
    }
    flights.finish();
    depth.finish(n * 1e-6);
    return observe::make_laser_report(c, depth, nullptr);
}

TEST(LaserAttenuation, EnergyBalanceClosesWithinOnePartInAThousand) {
    model::Case c = column_case();
    c.laser.profile = model::LaserProfile::gaussian;
    const observe::LaserReport r = random_cloud(c);
    const observe::LaserPlane& deepest = r.planes.back();
    EXPECT_GT(deepest.attenuation, 0.05);  // a real shadow
    EXPECT_NEAR(deepest.absorbed_w, c.powder.absorptivity * deepest.extinct_w, 1e-9 * deepest.extinct_w);
    EXPECT_NEAR(deepest.absorbed_w + deepest.scattered_w, deepest.extinct_w, 1e-9 * deepest.extinct_w);
    EXPECT_LT(std::abs(r.energy_balance), 1e-3) << "attenuation " << deepest.attenuation;
    RecordProperty("energy_balance", std::to_string(r.energy_balance));
    RecordProperty("attenuation", std::to_string(deepest.attenuation));
}

// A beam 1.6 times its waist wide at the outlets, narrowing to it at 5 mm
// and spreading to 4 times it at 20 mm (M^2 = 30, z_R = 3.9 mm): its light
// flows along the rays, and the shadow is taken along them too, so the
// budget still closes.
TEST(LaserAttenuation, EnergyBalanceClosesInADivergingBeam) {
    for (auto profile : {model::LaserProfile::gaussian, model::LaserProfile::top_hat}) {
        model::Case c = column_case();
        c.laser.profile = profile;
        c.laser.m2 = 30.0;
        c.laser.waist_diameter_m = 0.4e-3;
        c.laser.focus_z_m = 5e-3;
        const observe::LaserReport r = random_cloud(c, 6000);
        EXPECT_GT(r.planes.back().attenuation, 0.05) << model::to_string(profile);
        EXPECT_LT(std::abs(r.energy_balance), 1e-3)
            << model::to_string(profile) << " attenuation " << r.planes.back().attenuation;
        RecordProperty(fmt::format("{}_energy_balance", model::to_string(profile)), std::to_string(r.energy_balance));
    }
}

struct Reference {
    std::vector<double> time_s, temperature_k;
};
Reference heating_reference() {
    std::ifstream in(std::string(DEDSTREAM_SOURCE_DIR) + "/tests/data/heating_reference.csv");
    Reference r;
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
        std::istringstream row(line);
        std::string t, temp;
        std::getline(row, t, ',');
        std::getline(row, temp, ',');
        r.time_s.push_back(std::stod(t));
        r.temperature_k.push_back(std::stod(temp));
    }
    return r;
}

TEST(LaserHeating, EnthalpyRoundTripsThroughMelting) {
    const observe::GrainHeating h(observe::ThermalProperties::of(model::Case{}));
    for (double t : {293.15, 800.0, 1533.0, 1550.0, 1609.0, 2500.0})
        EXPECT_NEAR(h.temperature_k(h.enthalpy_j_kg(t)), t, 1e-9) << t;
    EXPECT_DOUBLE_EQ(h.melt_fraction(h.enthalpy_j_kg(1571.0)), 0.5);
    EXPECT_EQ(h.melt_fraction(h.enthalpy_j_kg(1500.0)), 0.0);
    EXPECT_EQ(h.melt_fraction(h.enthalpy_j_kg(1700.0)), 1.0);
}

// One grain falling on the axis of a wide collimated top hat (its own shadow
// negligible: a long averaging time), at the reference's intensity: its
// temperature where it crosses the planes it reaches at the reference's
// times, against scipy.
TEST(LaserHeating, SingleGrainInCollimatedBeamMatchesScipy) {
    const Reference ref = heating_reference();
    ASSERT_GT(ref.time_s.size(), 20u) << "tests/data/heating_reference.csv";
    model::Case c;
    c.laser = laser(model::LaserProfile::top_hat, 4e-3, 1.0);
    const double v0 = 5.0;
    c.domain.standoffs_m.clear();
    for (std::size_t k = 1; k < ref.time_s.size(); ++k) {
        const double t = ref.time_s[k];
        c.domain.standoffs_m.push_back(v0 * t + 0.5 * g * t * t);
    }
    motion::FlightLaw law{Vec3{0.0, 0.0, g}};
    const observe::AxialOpticalDepth::Settings s = observe::laser_depth_settings(c, v0);
    // The pixels inside the top hat hold its power: I = P / (their area).
    {
        const observe::FlightRecorder none(law);
        const observe::AxialOpticalDepth probe(s, none);
        int inside = 0;
        for (int iy = 0; iy < probe.pixels(); ++iy)
            for (int ix = 0; ix < probe.pixels(); ++ix)
                if (std::hypot(probe.pixel_centre_m(ix), probe.pixel_centre_m(iy)) <= 2e-3) ++inside;
        c.laser.power_w = 5.0e8 * inside * probe.pixel_m() * probe.pixel_m();
    }
    observe::FlightRecorder flights(law);
    observe::AxialOpticalDepth depth(s, flights);
    fall(flights, law, 0, 0.0, 0.0, v0, 15e-6, c.domain.depth_m);
    flights.finish();
    depth.finish(1e9);
    const observe::LaserReport r = observe::make_laser_report(c, depth, nullptr);
    double worst = 0.0;
    for (std::size_t k = 0; k < c.domain.standoffs_m.size(); ++k) {
        const double t = r.crossing_temperature_k[k][0];
        EXPECT_NEAR(t, ref.temperature_k[k + 1], 0.5) << "t " << ref.time_s[k + 1];
        worst = std::max(worst, std::abs(t - ref.temperature_k[k + 1]));
    }
    EXPECT_GT(r.crossing_melt_fraction.back()[0], 0.99);  // through melting
    RecordProperty("worst_kelvin", std::to_string(worst));
}

}  // namespace
