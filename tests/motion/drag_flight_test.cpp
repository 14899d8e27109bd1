// Free flight under gas drag (motion/drag_flight.hpp) against the closed form
// (Stokes drag, uniform gas) and against scipy's solve_ivp (tests/data/drag_reference.csv).
#include "dedstream/motion/drag_flight.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "dedstream/gas/flows.hpp"

using namespace dedstream;
using motion::Drag;
using motion::DragFlightLaw;

namespace {

constexpr double radius = 15e-6, grain_density = 8190.0;
const Vec3 g{0.0, 0.0, 9.81};

// u = (0, 0, 8 exp(-(x^2 + y^2) / (0.8 mm)^2)): the reference script's 'gauss' flow.
class GaussFlow final : public motion::GasFlow {
public:
    Vec3 velocity(const Vec3& x) const override {
        return {0.0, 0.0, 8.0 * std::exp(-(x.x * x.x + x.y * x.y) / (0.8e-3 * 0.8e-3))};
    }
    double max_speed_m_s() const override { return 8.0; }
};

DragFlightLaw law_for(model::DragLaw law, std::shared_ptr<const motion::GasFlow> flow,
                      model::Integrator integrator = model::Integrator::dopri5) {
    return DragFlightLaw(g, Drag{law, 1.633, 22.6e-6, grain_density, std::move(flow)}, 20.0, radius, radius,
                         integrator);
}
std::shared_ptr<const motion::GasFlow> uniform() { return std::make_shared<gas::UniformFlow>(Vec3{0.5, -0.3, 6.0}); }

const Vec3 x0{1e-3, -0.4e-3, 0.0}, v0{-1.2, 0.6, 9.4};

// A row of one of tests/data's files written by drag_reference.py: the line,
// its law and flow as a DragFlightLaw, and its numbers after the two names.
struct ScipyRow {
    std::string line;
    DragFlightLaw law;
    std::vector<double> values;
};
std::vector<ScipyRow> read_scipy_rows(const std::string& file,
                                      model::Integrator integrator = model::Integrator::dopri5) {
    std::ifstream in(std::string(DEDSTREAM_SOURCE_DIR) + "/tests/data/" + file);
    EXPECT_TRUE(in) << "tests/data/" << file;
    std::vector<ScipyRow> rows;
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
        std::stringstream ss(line);
        std::string law_name, flow_name, cell;
        std::getline(ss, law_name, ',');
        std::getline(ss, flow_name, ',');
        std::vector<double> values;
        while (std::getline(ss, cell, ',')) values.push_back(std::stod(cell));
        const model::DragLaw law = law_name == "putnam"   ? model::DragLaw::putnam
                                   : law_name == "stokes" ? model::DragLaw::stokes
                                                          : model::DragLaw::schiller_naumann;
        std::shared_ptr<const motion::GasFlow> flow =
            flow_name == "gauss" ? std::shared_ptr<const motion::GasFlow>(std::make_shared<GaussFlow>()) : uniform();
        rows.push_back({line, law_for(law, flow, integrator), std::move(values)});
    }
    return rows;
}

}  // namespace

TEST(DragFlight, StokesInUniformGasIsTheExponentialRelaxation) {
    const DragFlightLaw law = law_for(model::DragLaw::stokes, uniform());
    ASSERT_TRUE(law.closed_form());
    const double T = grain_density * 4 * radius * radius / (18 * 22.6e-6);
    const Vec3 w = Vec3{0.5, -0.3, 6.0} + g * T;
    motion::DragPiece p = law.first_piece(0.0, x0, v0, radius);
    for (double t : {1e-5, 3.3e-4, 1e-3, 2.5e-3, 4e-3}) {
        // x(t) = x0 + w t + T (v0 - w)(1 - e^{-t/T}), v(t) = w + (v0 - w) e^{-t/T}, written out here.
        const Vec3 x = x0 + w * t + (v0 - w) * (T * (1.0 - std::exp(-t / T)));
        const Vec3 v = w + (v0 - w) * std::exp(-t / T);
        while (p.t1() < t) p = law.next_piece(p);
        const Vec3 xp = law.position(p, t), vp = law.velocity(p, t);
        EXPECT_LE(norm(xp - x), 1e-12 * norm(x - x0)) << t;
        EXPECT_LE(norm(vp - v), 1e-12 * norm(v)) << t;
        const motion::FlightState a = law.advance(0.0, x0, v0, radius, t);
        EXPECT_LE(norm(a.position - x), 1e-12 * norm(x - x0)) << t;
    }
}

// Either integrator (gas.integrator), the same tolerances: 1e-9 m, 1e-7 m/s.
class DragFlightScipy : public ::testing::TestWithParam<model::Integrator> {};
INSTANTIATE_TEST_SUITE_P(Integrators, DragFlightScipy,
                         ::testing::Values(model::Integrator::dopri5, model::Integrator::dop853), [](const auto& info) {
                             return info.param == model::Integrator::dopri5 ? "dopri5" : "dop853";
                         });

TEST_P(DragFlightScipy, AgreesWithScipyForEveryLawAndFlow) {
    int rows = 0;
    double worst_x = 0.0, worst_v = 0.0;
    for (const ScipyRow& row : read_scipy_rows("drag_reference.csv", GetParam())) {
        const std::vector<double>& v = row.values;  // t, x, y, z, vx, vy, vz
        ASSERT_EQ(v.size(), 7u) << row.line;
        const motion::FlightState s = row.law.advance(0.0, x0, v0, radius, v[0]);
        worst_x = std::max(worst_x, norm(s.position - Vec3{v[1], v[2], v[3]}));
        worst_v = std::max(worst_v, norm(s.velocity - Vec3{v[4], v[5], v[6]}));
        EXPECT_LE(norm(s.position - Vec3{v[1], v[2], v[3]}), 1e-9) << row.line;
        EXPECT_LE(norm(s.velocity - Vec3{v[4], v[5], v[6]}), 1e-7) << row.line;
        ++rows;
    }
    EXPECT_EQ(rows, 30);
    std::cout << "largest difference from scipy: " << worst_x << " m, " << worst_v << " m/s\n";
}

// The first downward crossings of z = 5, 13 and 20 mm for every law and
// flow against solve_ivp's events (tests/data/drag_crossings.csv): the
// plane search on the path's pieces, which the work plane and the stand-offs
// use, checked against an independent solution. Time within 1e-12 s,
// position within 1e-10 m, velocity 1e-7 m/s (seen: 7e-14 s at most).
TEST_P(DragFlightScipy, PlaneCrossingsAgreeWithScipysEvents) {
    int rows = 0;
    for (const ScipyRow& row : read_scipy_rows("drag_crossings.csv", GetParam())) {
        const std::vector<double>& v = row.values;  // plane, t, x, y, z, vx, vy, vz
        ASSERT_EQ(v.size(), 8u) << row.line;
        const auto c = row.law.plane_down(0.0, x0, v0, radius, v[0], 1.0);
        ASSERT_TRUE(std::isfinite(c.tau)) << row.line;
        EXPECT_NEAR(c.tau, v[1], 1e-12) << row.line;
        EXPECT_LE(norm(c.state.position - Vec3{v[2], v[3], v[4]}), 1e-10) << row.line;
        EXPECT_LE(norm(c.state.velocity - Vec3{v[5], v[6], v[7]}), 1e-7) << row.line;
        ++rows;
    }
    EXPECT_EQ(rows, 18);
}

// C_D Re / 24 of each law, written out here (not the library's): Schiller-
// Naumann 1 + 0.15 Re^0.687 up to Re = 1000, 0.44 Re / 24 above; Putnam
// (OpenFOAM's sphereDrag) 1 + Re^(2/3) / 6 up to 1000, 0.424 Re / 24 above;
// Stokes 1.
static double correction_by_hand(model::DragLaw law, double re) {
    switch (law) {
        case model::DragLaw::schiller_naumann:
            return re <= 1000.0 ? 1.0 + 0.15 * std::pow(re, 0.687) : 0.44 * re / 24.0;
        case model::DragLaw::putnam: return re <= 1000.0 ? 1.0 + std::pow(re, 2.0 / 3.0) / 6.0 : 0.424 * re / 24.0;
        case model::DragLaw::stokes: return 1.0;
    }
    return 0.0;
}

// Every branch of each law, both sides of Re = 1000, against the values
// written out above and (at Re = 0, 1, 1000) against numbers worked by hand.
TEST(DragLaws, CorrectionsAreTheLawsFormulas) {
    for (model::DragLaw law : {model::DragLaw::schiller_naumann, model::DragLaw::putnam, model::DragLaw::stokes})
        for (double re : {0.0, 1e-3, 1.0, 8.5, 100.0, 999.0, 1000.0, 1000.5, 2000.0, 1e5})
            EXPECT_NEAR(motion::drag_correction(law, re), correction_by_hand(law, re),
                        1e-14 * correction_by_hand(law, re))
                << model::to_string(law) << " at Re = " << re;
    EXPECT_DOUBLE_EQ(motion::drag_correction(model::DragLaw::schiller_naumann, 0.0), 1.0);
    EXPECT_DOUBLE_EQ(motion::drag_correction(model::DragLaw::schiller_naumann, 1.0), 1.15);
    EXPECT_NEAR(motion::drag_correction(model::DragLaw::schiller_naumann, 1000.0), 18.26201, 1e-5);
    EXPECT_NEAR(motion::drag_correction(model::DragLaw::schiller_naumann, 2000.0), 0.44 * 2000.0 / 24.0, 1e-12);
    EXPECT_DOUBLE_EQ(motion::drag_correction(model::DragLaw::putnam, 1.0), 1.0 + 1.0 / 6.0);
    EXPECT_NEAR(motion::drag_correction(model::DragLaw::putnam, 1000.0), 1.0 + 100.0 / 6.0, 1e-12);
    EXPECT_NEAR(motion::drag_correction(model::DragLaw::putnam, 2000.0), 0.424 * 2000.0 / 24.0, 1e-12);
    EXPECT_DOUBLE_EQ(motion::drag_correction(model::DragLaw::stokes, 500.0), 1.0);
}

// In still gas a grain settles at v_t with g tau = v_t (C_D Re / 24)(v_t),
// tau = rho_p d^2 / (18 mu) and Re = rho_g v_t d / mu, all written out here
// (Stokes: v_t = g tau). The library's integration must reach it.
TEST(DragFlight, SettlesAtTheTerminalVelocity) {
    const double gas_density = 1.633, viscosity = 22.6e-6, d = 2.0 * radius;
    const double tau = grain_density * d * d / (18.0 * viscosity);
    for (model::DragLaw law : {model::DragLaw::schiller_naumann, model::DragLaw::putnam, model::DragLaw::stokes}) {
        const DragFlightLaw f = law_for(law, std::make_shared<gas::UniformFlow>(Vec3{}));
        double lo = 0.0, hi = 9.81 * tau;  // v_t <= g tau: the corrections are >= 1
        for (int i = 0; i < 200; ++i) {
            const double mid = 0.5 * (lo + hi);
            (mid * correction_by_hand(law, gas_density * mid * d / viscosity) < 9.81 * tau ? lo : hi) = mid;
        }
        if (law == model::DragLaw::stokes) {
            EXPECT_NEAR(lo, 9.81 * tau, 1e-12 * lo);
        }
        const motion::FlightState s = f.advance(0.0, Vec3{}, Vec3{}, radius, 40.0 * tau);
        EXPECT_NEAR(s.velocity.z, lo, 1e-9 * lo) << model::to_string(law);
        EXPECT_NEAR(s.velocity.x, 0.0, 1e-12);
        EXPECT_NEAR(s.velocity.y, 0.0, 1e-12);
    }
}

// A piece's crossing of a plane is where its position reaches the plane.
TEST(DragFlight, PlaneCrossingLiesOnThePlane) {
    const DragFlightLaw f = law_for(model::DragLaw::schiller_naumann, std::make_shared<GaussFlow>());
    const auto c = f.plane_down(0.0, x0, v0, radius, 13e-3, 1.0);
    ASSERT_TRUE(std::isfinite(c.tau));
    EXPECT_NEAR(c.state.position.z, 13e-3, 1e-15);
    const motion::FlightState a = f.advance(0.0, x0, v0, radius, c.tau);
    EXPECT_LE(norm(a.position - c.state.position), 1e-15);
    EXPECT_FALSE(std::isfinite(f.plane_down(0.0, x0, v0, radius, 13e-3, 0.9 * c.tau).tau));
}

// Cell exits within a piece: the position there is on the wall, and before it inside.
TEST(DragFlight, LeavesACellOnItsWall) {
    const DragFlightLaw f = law_for(model::DragLaw::putnam, std::make_shared<GaussFlow>());
    motion::DragPiece p = f.first_piece(0.0, x0, v0, radius);
    for (int i = 0; i < 5; ++i) p = f.next_piece(p);
    const Vec3 at = f.position(p, p.t0);
    const Vec3 lo = at - Vec3{1e-6, 1e-6, 1e-6}, edge{2e-6, 2e-6, 2e-6};
    const motion::CellExit e = f.leave_cell(p, p.t0, lo, edge, Vec3{});
    ASSERT_GE(e.axis, 0);
    ASSERT_LT(e.tau, p.h);
    const Vec3 x = f.position(p, p.t0 + e.tau);
    const double coord = e.axis == 0 ? x.x : (e.axis == 1 ? x.y : x.z);
    const double wall = (e.axis == 0 ? lo.x : (e.axis == 1 ? lo.y : lo.z)) + (e.side > 0 ? 2e-6 : 0.0);
    EXPECT_NEAR(coord, wall, 1e-15);
    const Vec3 before = f.position(p, p.t0 + 0.99 * e.tau);
    EXPECT_TRUE(before.x > lo.x && before.x < lo.x + 2e-6 && before.y > lo.y && before.y < lo.y + 2e-6 &&
                before.z > lo.z && before.z < lo.z + 2e-6);
}

// A step ends just past a kink of the flow (the end of a jet's core), so that
// no step straddles it: the crossing lies within 1e-7 s before a piece's end.
TEST_P(DragFlightScipy, AStepEndsJustPastAKinkOfTheFlow) {
    auto jets = std::make_shared<gas::JetsFlow>(
        std::vector<gas::RoundJet>{gas::RoundJet{Vec3{0, 0, 0}, Vec3{0, 0, 1}, 20.0, 1.5e-3, 5.0, 0.094}});
    const DragFlightLaw f = law_for(model::DragLaw::schiller_naumann, jets, GetParam());
    const auto c = f.plane_down(0.0, Vec3{0.1e-3, 0, 0}, Vec3{0, 0, 3.0}, radius, 7.5e-3, 1.0);  // the core's end
    ASSERT_TRUE(std::isfinite(c.tau));
    double nearest_end_after = std::numeric_limits<double>::infinity();
    f.walk(0.0, Vec3{0.1e-3, 0, 0}, Vec3{0, 0, 3.0}, radius, [&](const motion::DragPiece& p) {
        if (p.t1() >= c.tau) nearest_end_after = std::min(nearest_end_after, p.t1() - c.tau);
        return p.t0 < c.tau + 1e-3;
    });
    EXPECT_LT(nearest_end_after, 1e-7);
}
