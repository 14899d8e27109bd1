// Gas flows (gas/flows.hpp): the jets against their own formulas, the CSV
// field's reader, transform, trilinear interpolation and its errors.
#include "dedstream/gas/flows.hpp"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <vector>

#include <fmt/format.h>

#include "dedstream/core/input_error.hpp"
#include "dedstream/gas/field_limits.hpp"
#include "dedstream/gas/vtk_field.hpp"
#include "dedstream/inflow/nozzle_geometry.hpp"
#include "dedstream/inflow/speed.hpp"
#include "dedstream/model/presets.hpp"

using namespace dedstream;

namespace {

// u = A x + b on a grid (x fastest), written in the field's own frame.
std::string write_linear_field(const std::string& name, double unit = 1.0) {
    const auto path = std::filesystem::temp_directory_path() / name;
    std::ofstream out(path);
    out << "# a linear field\nx,y,z,ux,uy,uz\n";
    for (int k = 0; k < 9; ++k)
        for (int j = 0; j < 11; ++j)
            for (int i = 0; i < 11; ++i) {
                const double x = (-10 + 2 * i) * 1e-3 / unit, y = (-10 + 2 * j) * 1e-3 / unit,
                             z = (-1 + 3 * k) * 1e-3 / unit;
                out << x << ',' << y << ',' << z << ',' << 1 + 100 * x - 30 * z << ',' << -2 + 50 * y << ','
                    << 7 + 10 * x + 20 * y + 40 * z << '\n';
            }
    return path.string();
}

// A file's text as zlib reads it (plain or gzip).
std::string read_gzip_text(const std::string& path) {
    gzFile f = gzopen(path.c_str(), "rb");
    std::string out;
    char buf[4096];
    int n;
    while (f && (n = gzread(f, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
    if (f) gzclose(f);
    return out;
}

}  // namespace

TEST(RoundJet, CentrelineAndProfileFollowTheirFormulas) {
    const gas::RoundJet j{Vec3{0, 0, 0}, Vec3{0, 0, 1}, 9.0, 1.5e-3, 5.0, 0.094};
    EXPECT_DOUBLE_EQ(norm(j.velocity({0, 0, 2e-3})), 9.0);                    // in the core
    EXPECT_DOUBLE_EQ(norm(j.velocity({0, 0, 15e-3})), 9.0 * 7.5e-3 / 15e-3);  // v x_c / x
    const double rh = 0.75e-3 + 0.094 * 15e-3;
    EXPECT_NEAR(norm(j.velocity({rh, 0, 15e-3})), 0.5 * 9.0 * 0.5, 1e-12);  // half at r_half
    EXPECT_NEAR(norm(j.velocity({0, 2 * rh, 15e-3})), 4.5 * std::exp(-4 * std::log(2.0)), 1e-12);
    EXPECT_EQ(norm(j.velocity({0, 0, -1e-3})), 0.0);  // nothing behind the exit
    EXPECT_EQ(norm(j.velocity({0, 0, -2e-9})), 0.0);
    EXPECT_DOUBLE_EQ(norm(j.velocity({0, 0, -1e-19})), 9.0);  // on the exit plane (to round-off): in the jet
    // Left out beyond exp(-40) of the centreline speed, and only there.
    const double rho_cut = rh * std::sqrt(gas::RoundJet::max_exponent / std::log(2.0));
    EXPECT_GT(norm(j.velocity({0.999 * rho_cut, 0, 15e-3})), 0.0);
    EXPECT_LT(norm(j.velocity({0.999 * rho_cut, 0, 15e-3})), 4.5 * 5e-18);
    EXPECT_EQ(norm(j.velocity({1.001 * rho_cut, 0, 15e-3})), 0.0);
}

// An inclined jet off the axis: the velocity at a point is along the jet's
// axis, with the centreline speed at its distance along the axis and the
// Gaussian profile of its distance from the axis, both worked out here.
TEST(RoundJet, AnInclinedJetProjectsOntoItsOwnAxis) {
    const Vec3 origin{1.2e-3, -0.4e-3, 0.0};
    const Vec3 axis = normalized(Vec3{-0.35, 0.1, 1.0});
    const gas::RoundJet j{origin, axis, 8.0, 1.5e-3, 5.0, 0.094};
    for (const Vec3& p : {Vec3{0.5e-3, 0.1e-3, 4e-3}, Vec3{-3e-3, 0.4e-3, 13e-3}, Vec3{-6e-3, 2e-3, 20e-3}}) {
        const Vec3 r = p - origin;
        const double x = r.x * axis.x + r.y * axis.y + r.z * axis.z;
        const Vec3 off{r.x - axis.x * x, r.y - axis.y * x, r.z - axis.z * x};
        const double rho2 = off.x * off.x + off.y * off.y + off.z * off.z;
        const double core = 5.0 * 1.5e-3, half = 0.75e-3 + 0.094 * x;
        const double speed = (x <= core ? 8.0 : 8.0 * core / x) * std::exp(-std::log(2.0) * rho2 / (half * half));
        const Vec3 u = j.velocity(p);
        EXPECT_NEAR(u.x, speed * axis.x, 1e-12 * 8.0) << p.z;
        EXPECT_NEAR(u.y, speed * axis.y, 1e-12 * 8.0) << p.z;
        EXPECT_NEAR(u.z, speed * axis.z, 1e-12 * 8.0) << p.z;
        EXPECT_GT(speed, 1e-6) << "a point the jet reaches";
    }
}

// The flow of several jets combines their momentum fluxes (Reichardt):
// M = sum u_i |u_i|, u = M / sqrt(|M|); its speed bound sqrt(sum U_i^2).
TEST(JetsFlow, CombinesItsJetsByMomentumFlux) {
    const gas::RoundJet a{Vec3{1e-3, 0, 0}, normalized(Vec3{-0.3, 0, 1}), 9.0, 1.5e-3, 5.0, 0.094};
    const gas::RoundJet b{Vec3{-1e-3, 0, 0}, normalized(Vec3{0.3, 0, 1}), 6.0, 1.5e-3, 5.0, 0.094};
    const gas::JetsFlow flow({a, b});
    for (const Vec3& p : {Vec3{0, 0, 3e-3}, Vec3{0.2e-3, 0.1e-3, 10e-3}, Vec3{-1e-3, 0, 16e-3}}) {
        const Vec3 ua = a.velocity(p), ub = b.velocity(p);
        const Vec3 m = ua * norm(ua) + ub * norm(ub);
        const Vec3 want = m / std::sqrt(norm(m));
        EXPECT_NEAR(norm(flow.velocity(p) - want), 0.0, 1e-12 * norm(want));
        EXPECT_LT(norm(flow.velocity(p)), norm(ua + ub)) << "less than the vectors' sum";
        EXPECT_GT(norm(ua), 0.1);  // both jets reach these points
        EXPECT_GT(norm(ub), 0.1);
    }
    EXPECT_DOUBLE_EQ(flow.max_speed_m_s(), std::sqrt(81.0 + 36.0));
    // One jet alone is that jet.
    const gas::JetsFlow one({a});
    const Vec3 p{0.3e-3, 0, 5e-3};
    EXPECT_NEAR(norm(one.velocity(p) - a.velocity(p)), 0.0, 1e-15);
}

// JetsFlow evaluates its jets two at a time from flat records (the drag
// integration's most frequent call); it must give RoundJet's velocities,
// summed in the jets' order, to the bit: with odd and even counts (the last
// record half empty), points behind a jet's exit plane, beyond its exp(-40)
// cut, in its core and past it, and the kinks of the same jets.
TEST(JetsFlow, TwoJetsAtATimeAreRoundJetsSumToTheBit) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t count = 1; count <= 11; ++count) {
        std::vector<gas::RoundJet> jets;
        for (std::size_t k = 0; k < count; ++k) {
            const double a = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(count);
            jets.push_back({Vec3{4e-3 * std::cos(a), 4e-3 * std::sin(a), 1e-3 * u(rng)},
                            normalized(Vec3{-0.4 * std::cos(a), -0.4 * std::sin(a), 1.0}), 8.0 + u(rng),
                            1.5e-3 * (1.0 + 0.2 * u(rng)), 4.0 + u(rng), 0.094});
        }
        const gas::JetsFlow flow(jets);
        for (int n = 0; n < 400; ++n) {
            const Vec3 p{8e-3 * u(rng), 8e-3 * u(rng), 12e-3 + 14e-3 * u(rng)};
            Vec3 m{};
            for (const gas::RoundJet& j : jets) {
                const Vec3 uj = j.velocity(p);
                m += uj * norm(uj);
            }
            const double size = norm(m);
            const Vec3 want = size > 0.0 ? m / std::sqrt(size) : Vec3{};
            const Vec3 got = flow.velocity(p);
            ASSERT_EQ(got.x, want.x) << count << " jets at " << p.x << ", " << p.y << ", " << p.z;
            ASSERT_EQ(got.y, want.y);
            ASSERT_EQ(got.z, want.z);
            // The kinks: each jet's exit plane and core end, as RoundJet's members place them.
            const Vec3 v{u(rng), u(rng), 8.0 + u(rng)}, a{50.0 * u(rng), 50.0 * u(rng), 200.0 * u(rng)};
            double kink = std::numeric_limits<double>::infinity();
            for (const gas::RoundJet& j : jets) {
                const double along = dot(p - j.origin, j.axis);
                for (const double plane : {gas::RoundJet::exit_plane_m, j.core_diameters * j.diameter_m})
                    kink = std::min(kink, motion::first_plane_crossing(along - plane, dot(v, j.axis), dot(a, j.axis),
                                                                       kink < 1e-3 ? kink : 1e-3));
            }
            ASSERT_EQ(flow.time_to_kink(p, v, a, 1e-3), kink);
        }
    }
}

// Two equal jets on one line (the same jet twice) give sqrt(2) times one
// jet's speed on their common axis, not twice it.
TEST(JetsFlow, TwoEqualJetsOnOneLineGiveTheSquareRootOfTwo) {
    const gas::RoundJet j{Vec3{0, 0, 0}, Vec3{0, 0, 1}, 8.0, 1.5e-3, 5.0, 0.094};
    const gas::JetsFlow two({j, j});
    for (const double z : {1e-3, 6e-3, 13e-3})
        EXPECT_NEAR(two.velocity({0, 0, z}).z, std::sqrt(2.0) * j.velocity({0, 0, z}).z, 1e-12);
}

// The stagnation flow above a work piece: zero normal speed at the wall, the
// free flow's axial speed on the axis where it starts, and continuous:
// div u = 0 (central differences, to their truncation error).
TEST(JetsFlow, TheStagnationFlowAboveTheWorkPieceIsContinuous) {
    model::Case c = model::default_case();
    c.gas.model = model::GasModel::jets;
    c.substrate.standoff_m = 13e-3;
    const auto flow =
        gas::jets_flow_of(c, inflow::carrier_gas_speed_m_s(c.nozzle, c.process), inflow::outlet_frames(c.nozzle));
    ASSERT_TRUE(flow->impingement());
    const gas::Impingement& w = *flow->impingement();
    EXPECT_NEAR(w.height_m, gas::combined_half_width_m(*flow, 13e-3), 1e-15) << "the default H";
    EXPECT_GT(w.height_m, 0.3e-3);
    EXPECT_LT(w.height_m, 3e-3);
    const double s = w.wall_z_m, top = s - w.height_m;
    EXPECT_NEAR(flow->velocity({0, 0, top}).z, flow->free_velocity({0, 0, top}).z, 1e-12) << "matched on the axis";
    EXPECT_NEAR(flow->velocity({0.4e-3, 0.2e-3, s}).z, 0.0, 1e-15) << "no flow through the wall";
    const double h = 1e-7;
    for (const Vec3& p : {Vec3{0, 0, s - 0.5 * w.height_m}, Vec3{0.3e-3, -0.2e-3, s - 0.2 * w.height_m},
                          Vec3{2e-3, 1e-3, s - 0.7 * w.height_m}, Vec3{0.05e-3, 0, s - 0.9 * w.height_m}}) {
        const double div = (flow->velocity(p + Vec3{h, 0, 0}).x - flow->velocity(p - Vec3{h, 0, 0}).x +
                            flow->velocity(p + Vec3{0, h, 0}).y - flow->velocity(p - Vec3{0, h, 0}).y +
                            flow->velocity(p + Vec3{0, 0, h}).z - flow->velocity(p - Vec3{0, 0, h}).z) /
                           (2 * h);
        const double scale = w.axis_speed_m_s / w.height_m;  // each term's size
        EXPECT_NEAR(div, 0.0, 1e-6 * scale) << p.x << " " << p.z;
        EXPECT_LE(norm(flow->velocity(p)), flow->max_speed_m_s());
    }
    // Near the axis it is the textbook stagnation-point flow u_r = U0 r / 2H.
    const Vec3 near{1e-6, 0, s - 0.5 * w.height_m};
    EXPECT_NEAR(flow->velocity(near).x, w.axis_speed_m_s * 1e-6 / (2 * w.height_m), 1e-9);
    // Without a work piece the jets are free.
    c.substrate.standoff_m = 0;
    EXPECT_FALSE(
        gas::jets_flow_of(c, inflow::carrier_gas_speed_m_s(c.nozzle, c.process), inflow::outlet_frames(c.nozzle))
            ->impingement());
}

// One jet per outlet, from its centre along its axis at the carrier gas's
// exit speed and the outlet's diameter; the shield gas one more on the head
// axis, at its flow over its nozzle's area.
TEST(JetsFlow, OneJetPerOutletAtTheCarrierGasSpeed) {
    model::Case c = model::default_case();
    const auto jets =
        gas::jets_of(c, inflow::carrier_gas_speed_m_s(c.nozzle, c.process), inflow::outlet_frames(c.nozzle));
    const auto outlets = inflow::outlet_frames(c.nozzle);
    ASSERT_EQ(jets.size(), 4u);
    ASSERT_EQ(outlets.size(), 4u);
    const double vg = inflow::carrier_gas_speed_m_s(c.nozzle, c.process);
    for (std::size_t k = 0; k < jets.size(); ++k) {
        EXPECT_DOUBLE_EQ(jets[k].exit_speed_m_s, vg);
        EXPECT_DOUBLE_EQ(jets[k].diameter_m, c.nozzle.outlet_diameter_m);
        EXPECT_LT(norm(jets[k].origin - outlets[k].centre), 1e-15) << k;
        EXPECT_LT(norm(jets[k].axis - outlets[k].axis), 1e-15) << k;
        EXPECT_NEAR(jets[k].axis.z, std::cos(c.nozzle.inclination_rad), 1e-12) << k;  // inclined towards the focus
    }
    c.gas.shield_m3_s = 5.0 / 60000.0;
    c.gas.shield_diameter_m = 6e-3;
    const auto with_shield =
        gas::jets_of(c, inflow::carrier_gas_speed_m_s(c.nozzle, c.process), inflow::outlet_frames(c.nozzle));
    ASSERT_EQ(with_shield.size(), 5u);
    const gas::RoundJet& shield = with_shield.back();
    EXPECT_NEAR(shield.exit_speed_m_s, (5.0 / 60000.0) / (M_PI * 0.25 * 36e-6), 1e-12);  // 2.947 m/s
    EXPECT_DOUBLE_EQ(shield.diameter_m, 6e-3);
    EXPECT_LT(norm(shield.origin), 1e-15);
    EXPECT_LT(norm(shield.axis - Vec3{0, 0, 1}), 1e-15);
}

// A field that is not linear: trilinear interpolation gives each node's own
// value, a cell's centre the mean of its 8 corners, and is continuous across
// the node planes of each axis and at the grid's last node.
TEST(GridFlow, InterpolatesNodesCentresAndFacesOfACurvedField) {
    gas::GridData grid;
    grid.origin = {-2e-3, -1e-3, 0.5e-3};
    grid.spacing = {0.5e-3, 0.25e-3, 1e-3};
    grid.count = {5, 7, 4};
    const auto node_value = [](std::size_t i, std::size_t j, std::size_t k) {  // a fixed, curved pattern
        const double a = static_cast<double>(i), b = static_cast<double>(j), c = static_cast<double>(k);
        return Vec3{std::sin(1.3 * a + 0.7 * b) + c * c, std::cos(a * b) - 0.5 * c, 3.0 + a * b * c / 10.0};
    };
    for (std::size_t k = 0; k < 4; ++k)
        for (std::size_t j = 0; j < 7; ++j)
            for (std::size_t i = 0; i < 5; ++i) grid.u.push_back(node_value(i, j, k));
    const gas::GridFlow f(grid, true);
    const auto node = [&](std::size_t i, std::size_t j, std::size_t k) {
        return Vec3{grid.origin[0] + grid.spacing[0] * static_cast<double>(i),
                    grid.origin[1] + grid.spacing[1] * static_cast<double>(j),
                    grid.origin[2] + grid.spacing[2] * static_cast<double>(k)};
    };
    for (std::size_t k = 0; k < 4; ++k)
        for (std::size_t j = 0; j < 7; ++j)
            for (std::size_t i = 0; i < 5; ++i)
                EXPECT_LT(norm(f.velocity(node(i, j, k)) - node_value(i, j, k)), 1e-12) << i << " " << j << " " << k;
    // The centre of cell (1, 2, 1): the mean of its corners.
    Vec3 mean{};
    for (std::size_t dk = 0; dk < 2; ++dk)
        for (std::size_t dj = 0; dj < 2; ++dj)
            for (std::size_t di = 0; di < 2; ++di) mean += node_value(1 + di, 2 + dj, 1 + dk) * 0.125;
    const Vec3 centre = (node(1, 2, 1) + node(2, 3, 2)) * 0.5;
    EXPECT_LT(norm(f.velocity(centre) - mean), 1e-12);
    // Across a node plane of each axis, inside the grid: no jump.
    const Vec3 inside = node(2, 3, 1) + Vec3{0.31 * 0.5e-3, 0.27 * 0.25e-3, 0.43e-3};
    for (int axis = 0; axis < 3; ++axis) {
        Vec3 a = inside, b = inside;
        const double plane = axis == 0 ? node(2, 0, 0).x : (axis == 1 ? node(0, 3, 0).y : node(0, 0, 2).z);
        (axis == 0 ? a.x : (axis == 1 ? a.y : a.z)) = plane - 1e-12;
        (axis == 0 ? b.x : (axis == 1 ? b.y : b.z)) = plane + 1e-12;
        EXPECT_LT(norm(f.velocity(a) - f.velocity(b)), 1e-7) << "axis " << axis;
        EXPECT_GT(norm(f.velocity(a) - f.velocity(inside)), 1e-3) << "the field varies there";
    }
    // The last node, where the last cell is clamped.
    EXPECT_LT(norm(f.velocity(node(4, 6, 3)) - node_value(4, 6, 3)), 1e-12);
    EXPECT_THROW(f.velocity(node(4, 6, 3) + Vec3{0, 0, 1e-6}), InputError);
}

TEST(GridFlow, ExactForALinearFieldAfterTheTransform) {
    model::Gas g;
    g.field_length_unit_m = 1e-3;       // the file is in mm
    g.field_axes = {"+y", "-x", "+z"};  // dedstream x = field y, dedstream y = -field x
    g.field_origin_m = {1e-3, 0.0, 0.5e-3};
    const gas::GridFlow f(gas::read_field_csv(write_linear_field("lin_mm.csv", 1e-3), g), false);
    for (Vec3 p : {Vec3{0.3e-3, -2.7e-3, 4.1e-3}, Vec3{5.5e-3, 8.1e-3, 19e-3}, Vec3{-8.2e-3, 0.01e-3, 0.2e-3}}) {
        // The field's own coordinates (metres) of p, and its linear velocity, rotated into dedstream's axes.
        const double fx = -(p.y - 0.0), fy = p.x - 1e-3, fz = p.z - 0.5e-3;
        // The file's numbers are mm: its velocities follow u(x_mm), rotated into dedstream's axes.
        const Vec3 u = f.velocity(p);
        const double fxm = fx * 1e3, fym = fy * 1e3, fzm = fz * 1e3;
        const Vec3 exact{-2 + 50 * fym, -(1 + 100 * fxm - 30 * fzm), 7 + 10 * fxm + 20 * fym + 40 * fzm};
        EXPECT_NEAR(u.x, exact.x, 1e-9 * (1 + std::abs(exact.x)));
        EXPECT_NEAR(u.y, exact.y, 1e-9 * (1 + std::abs(exact.y)));
        EXPECT_NEAR(u.z, exact.z, 1e-9 * (1 + std::abs(exact.z)));
    }
}

TEST(GridFlow, ContinuousAcrossCellFaces) {
    model::Gas g;
    const gas::GridFlow f(gas::read_field_csv(write_linear_field("lin_m.csv"), g), false);
    const double face = 2e-3;  // a node plane along x
    const Vec3 a = f.velocity({face - 1e-12, 0.7e-3, 3.3e-3}), b = f.velocity({face + 1e-12, 0.7e-3, 3.3e-3});
    EXPECT_LE(norm(a - b), 1e-8);
    EXPECT_EQ(norm(f.velocity({0.0, 0.0, 30e-3})), 0.0);  // beyond the grid: still gas
    const gas::GridFlow strict(gas::read_field_csv(write_linear_field("lin_m2.csv"), g), true);
    EXPECT_THROW(strict.velocity({0.0, 0.0, 30e-3}), InputError);
}

TEST(GridFlow, ClearErrorsForBadFiles) {
    model::Gas g;
    auto message = [&](const std::string& text) {
        const auto path = (std::filesystem::temp_directory_path() / "bad_field.csv").string();
        std::ofstream(path) << text;
        try {
            gas::read_field_csv(path, g);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message("x,y,u\n").find("header"), std::string::npos);
    EXPECT_NE(message("x,y,z,ux,uy,uz\n0,0,0,1,2\n").find("line 2"), std::string::npos);
    EXPECT_NE(
        message("x,y,z,ux,uy,uz\n0,0,0,1,2,3\n1,0,0,1,2,3\n0,1,0,1,2,3\n1,1,0,1,2,3\n0,0,1,1,2,3\n").find("rows for a"),
        std::string::npos);
    const std::string uneven = message("x,y,z,ux,uy,uz\n0,0,0,1,2,3\n1,0,0,1,2,3\n3,0,0,1,2,3\n0,1,0,1,2,3\n");
    EXPECT_NE(uneven.find("not evenly spaced (steps of 1 from 0, then 3 after 1;"), std::string::npos) << uneven;
    try {
        gas::read_field_csv("/nonexistent/field.csv", g);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("gas.field_file"), std::string::npos);
    }
    // A field that does not reach the outlets (z from -1 to 23 mm, but |x|, |y| <= 1 mm here).
    model::Case c = model::default_case();
    c.gas.model = model::GasModel::field;
    c.gas.field_file = write_linear_field("small.csv", 10.0);
    try {
        gas::flow_of(c);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("does not cover the outlets"), std::string::npos);
    }
    // A field that covers them, with speeds no gas nozzle has (velocities written in mm/s, say).
    const auto fast = (std::filesystem::temp_directory_path() / "fast_field.csv").string();
    {
        std::ofstream out(fast);
        out << "x,y,z,ux,uy,uz\n";
        for (int k = 0; k < 9; ++k)
            for (int j = 0; j < 11; ++j)
                for (int i = 0; i < 11; ++i)
                    out << (-10 + 2 * i) * 1e-3 << ',' << (-10 + 2 * j) * 1e-3 << ',' << (-1 + 3 * k) * 1e-3 << ",0,0,"
                        << (i == 5 && j == 5 ? 4500.0 : 4.5) << '\n';
    }
    c.gas.field_file = fast;
    try {
        gas::flow_of(c);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("a gas speed of 4500 m/s (allowed: at most 1000 m/s"), std::string::npos)
            << e.what();
    }
}

// A row is six finite numbers and nothing else, its nodes within reach: what is not is refused with the file,
// the line and the column where it goes wrong (a seventh column and "5.0junk" were read as the six numbers
// before them; x nodes at +-1e308, whose span no double holds, crashed the reader).
TEST(GridFlow, RowsAreSixNumbersWithinReachOrNamedByLineAndColumn) {
    model::Gas g;
    const auto path = (std::filesystem::temp_directory_path() / "bad_rows.csv").string();
    auto message = [&](const std::string& text) {
        std::ofstream(path) << text;
        try {
            gas::read_field_csv(path, g);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    // A 2 x 2 x 2 grid whose last row is `last`.
    auto grid = [](const std::string& last) {
        return std::string(
                   "x,y,z,ux,uy,uz\n0,0,0,1,2,3\n1,0,0,1,2,3\n0,1,0,1,2,3\n1,1,0,1,2,3\n0,0,1,1,2,3\n"
                   "1,0,1,1,2,3\n0,1,1,1,2,3\n") +
               last + "\n";
    };
    EXPECT_EQ(message(grid("1,1,1,1,2,3")), "no error");
    EXPECT_EQ(message(grid("1, 1 ,1,\t1,2,3 \t")), "no error");  // blanks around the numbers
    const auto has = [&](const std::string& m, std::initializer_list<const char*> parts) {
        for (const char* part : parts)
            if (m.find(part) == std::string::npos) return ::testing::AssertionFailure() << m << " lacks " << part;
        return ::testing::AssertionSuccess();
    };
    const std::string file = "gas.field_file = \"" + path + "\", line 9, column ";
    EXPECT_TRUE(has(message(grid("1,1,1,1,2,3.0junk")), {(file + "14:").c_str(), "3.0junk", "nothing after them"}));
    EXPECT_TRUE(has(message(grid("1,1,1,1,2,3,7")), {(file + "12:").c_str(), "text after the sixth number"}));
    EXPECT_TRUE(has(message(grid("1,1,1,1junk,2,3")), {(file + "8:").c_str(), "separated by commas"}));
    EXPECT_TRUE(has(message(grid("1,1,1,1,,3")), {(file + "9:").c_str(), "six finite numbers"}));
    // x nodes at -1e308 and 1e308: each a double, their span not.
    std::string huge = "x,y,z,ux,uy,uz\n";
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (const char* x : {"-1e308", "1e308"}) huge += fmt::format("{},{},{},1,2,3\n", x, j, k);
    EXPECT_TRUE(has(message(huge), {"gas.field_file = \"", "line 2, column 1: x = -1e+308 is 1e+308 m from",
                                    "allowed: nodes within 1000 m", "gas.field_length_unit_m = 1 m"}));
    // The bound is on dedstream's frame, after the transform: 500 km in the file's unit of mm is 500 m.
    std::string far = "x,y,z,ux,uy,uz\n";
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) far += fmt::format("{},{},{},1,2,3\n", 5e5 * i, j, k);
    EXPECT_TRUE(has(message(far), {"line 3, column 1: x = 500000 is 5e+05 m from"}));
    g.field_length_unit_m = 1e-3;
    EXPECT_EQ(message(far), "no error");
}

// A gzip cut short is refused as one: cut in its data it was read as far as it went (and blamed on the
// half line it ended in), without its CRC and size trailer it was accepted.
TEST(GridFlow, ATruncatedGzipIsRefusedAsOne) {
    const std::string csv = read_gzip_text(write_linear_field("whole.csv"));
    const auto dir = std::filesystem::temp_directory_path();
    const std::string whole = (dir / "whole.csv.gz").string();
    {
        gzFile f = gzopen(whole.c_str(), "wb9");
        ASSERT_NE(f, nullptr);
        ASSERT_EQ(gzwrite(f, csv.data(), static_cast<unsigned>(csv.size())), static_cast<int>(csv.size()));
        gzclose(f);
    }
    std::string bytes;
    {
        std::ifstream in(whole, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    model::Gas g;
    EXPECT_EQ(gas::read_field_csv(whole, g).u.size(), 11u * 11u * 9u);
    auto message = [&](const std::string& name, const std::string& content) {
        const std::string path = (dir / name).string();
        std::ofstream(path, std::ios::binary) << content;
        try {
            gas::read_field_csv(path, g);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    for (const auto& [name, cut] : {std::pair<std::string, std::size_t>{"half.csv.gz", bytes.size() / 2},
                                    {"no_trailer.csv.gz", bytes.size() - 8},
                                    {"half_trailer.csv.gz", bytes.size() - 3}}) {
        const std::string m = message(name, bytes.substr(0, cut));
        EXPECT_NE(m.find("gas.field_file = \"" + (dir / name).string() + "\": a truncated gzip"), std::string::npos)
            << name << ": " << m;
    }
    std::string bad_crc = bytes;
    bad_crc[bad_crc.size() - 6] = static_cast<char>(bad_crc[bad_crc.size() - 6] ^ 0x55);
    EXPECT_NE(message("bad_crc.csv.gz", bad_crc).find("a corrupt gzip stream"), std::string::npos);
}

// The rows are counted before any is read: more than the memory limit holds are refused with the file and
// the estimate (a 3 MB gzip of 3 GB took 4.2 GB before its grid error; under a memory limit, std::bad_alloc).
TEST(GridFlow, RowsBeyondTheMemoryLimitAreRefusedBeforeTheyAreRead) {
    const std::string path = (std::filesystem::temp_directory_path() / "many_rows.csv.gz").string();
    {
        gzFile f = gzopen(path.c_str(), "wb1");
        ASSERT_NE(f, nullptr);
        gzputs(f, "x,y,z,ux,uy,uz\n");
        std::string block;
        for (int i = 0; i < 1000; ++i) block += "0.001,0.002,0.003,1.0,2.0,3.0\n";
        for (int i = 0; i < 1000; ++i) gzwrite(f, block.data(), static_cast<unsigned>(block.size()));
        gzclose(f);
    }
    model::Gas g;
    std::string m;
    try {
        gas::read_field_csv(path, g, 1e6);
    } catch (const InputError& e) {
        m = e.what();
    }
    const std::string want = fmt::format(
        "gas.field_file = \"{}\": {} rows or more, an estimated 1 MB to read "
        "(allowed: at most 1 MB, what a run may use of this machine's memory)",
        path, 10001);
    EXPECT_EQ(m, want);
    // Within the limit, the same file reaches its grid's check (all rows are one node).
    try {
        gas::read_field_csv(path, g, 1e9);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("1 distinct x value"), std::string::npos) << e.what();
    }
    // The limit of the two-argument reader is this machine's.
    EXPECT_GT(gas::field_memory_limit_bytes(), 1e8);
    EXPECT_EQ(gas::bytes_text(2.5e9), "2.5 GB");
    EXPECT_EQ(gas::bytes_text(340e6), "340 MB");
    EXPECT_EQ(gas::bytes_text(800), "800 bytes");
}

// Control characters from a file or its name (an ESC in the header, a binary file's bytes) are shown escaped,
// as case-file values are: they reached the terminal raw.
TEST(GridFlow, ControlCharactersFromFilesAreShownEscaped) {
    model::Gas g;
    const auto message = [&](const std::string& name, const std::string& text) {
        const auto path = (std::filesystem::temp_directory_path() / name).string();
        std::ofstream(path, std::ios::binary) << text;
        try {
            gas::read_field_csv(path, g);
        } catch (const InputError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string header = message("esc_header.csv", "x,y,\x1b[31mz,ux,uy,uz\n0,0,0,1,2,3\n");
    EXPECT_NE(header.find("header \"x,y,\\x1b[31mz,ux,uy,uz\""), std::string::npos) << header;
    const std::string binary = message("binary.csv", std::string("\x7f"
                                                                 "ELF\x02\x01\x00\x1b[2J\n",
                                                                 12));
    EXPECT_NE(binary.find("header \"\\x7fELF\\x02\\x01\\x00\\x1b[2J\""), std::string::npos) << binary;
    const std::string row = message("esc_row.csv", "x,y,z,ux,uy,uz\n0,0,0,1,2,3\x07\n");
    EXPECT_NE(row.find("\"0,0,0,1,2,3\\x07\" has text after the sixth number"), std::string::npos) << row;
    const std::string named = message("esc\x1b]0;title\x07.csv", "x,y\n");
    EXPECT_NE(named.find("esc\\x1b]0;title\\x07.csv\", line 1: header"), std::string::npos) << named;
    for (const std::string& m : {header, binary, row, named})
        for (const char c : m) EXPECT_FALSE(static_cast<unsigned char>(c) < 0x20 || c == 0x7f) << m;
}

// A cell-centred export: nodes at the centres of 0.25 mm cells, so that its first nodes lie half a cell inside
// the domain the outlets sit on. It was refused as not covering the outlets; now within half a cell of its
// nodes it is taken to reach (each point the velocity of its nearest nodes), said once on stderr, and a grid
// that stops further short is refused as before.
TEST(GridFlow, ACellCentredExportReachesHalfACellBeyondItsNodes) {
    model::Case c = model::default_case();
    c.gas.model = model::GasModel::field;
    double z_min = 1.0;  // the outlet discs' lowest point the check tries
    for (const inflow::OutletFrame& f : inflow::outlet_frames(c.nozzle))
        for (double sr : {-0.5, 0.5})
            for (int dir = 0; dir < 2; ++dir)
                z_min =
                    std::min(z_min, (f.centre + (dir ? f.radial : f.tangential) * (sr * c.nozzle.outlet_diameter_m)).z);
    const double h = 0.25e-3;
    // Cells of side h from the domain's wall at z_min - `gap` (nodes at their centres, gap + h/2 above it).
    const auto write = [&](const std::string& name, double gap) {
        const auto path = (std::filesystem::temp_directory_path() / name).string();
        std::ofstream out(path);
        out << "x,y,z,ux,uy,uz\n";
        for (int k = 0; k < 6; ++k)
            for (int j = 0; j < 49; ++j)
                for (int i = 0; i < 49; ++i)
                    out << fmt::format("{:.17g},{:.17g},{:.17g},0,0,{}\n", (i - 24) * h, (j - 24) * h,
                                       z_min - gap + (k + 0.5) * h, 2.0 + k);
        return path;
    };
    c.gas.field_file = write("cell_centred.csv", 0.0);
    testing::internal::CaptureStderr();
    const auto flow = gas::flow_of(c);
    const auto again = gas::flow_of(c);
    const std::string said = testing::internal::GetCapturedStderr();
    EXPECT_EQ(said.find("dedstream: note: gas.field_file = \"" + c.gas.field_file +
                        "\": the outlets reach up to half a cell beyond the field's nodes"),
              0u)
        << said;
    EXPECT_EQ(said.find("dedstream: note", 1), std::string::npos) << "said twice: " << said;  // once
    const Vec3 below{0.0, 0.0, z_min + 0.1 * h};  // between the wall and the first nodes: their velocity
    EXPECT_DOUBLE_EQ(flow->velocity(below).z, 2.0);
    EXPECT_DOUBLE_EQ(again->velocity(below).z, 2.0);
    EXPECT_DOUBLE_EQ(flow->velocity({0.0, 0.0, z_min + 1.0 * h}).z, 2.5);  // inside: trilinear as before
    // Nodes from 0.6 cells beyond the outlets: not a cell-centred export of their domain.
    c.gas.field_file = write("short_of_the_outlets.csv", -0.1 * h);
    try {
        gas::flow_of(c);
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("does not cover the outlets"), std::string::npos) << e.what();
    }
    // A grid that covers its outlets is read without a margin (grains beyond it meet still gas, as before).
    c.gas.field_file = write("covering.csv", 1.0 * h);
    const auto covering = gas::flow_of(c);
    EXPECT_EQ(covering->velocity({0.0, 0.0, z_min - 0.6 * h}).z, 0.0);  // 0.1 cells below its first nodes
}

// A UTF-8 byte order mark before the header (spreadsheets write one) is not part of it: the header was refused.
TEST(GridFlow, AByteOrderMarkBeforeTheHeaderIsNoPartOfIt) {
    const auto path = (std::filesystem::temp_directory_path() / "bom.csv").string();
    std::ofstream(path) << "\xEF\xBB\xBFx,y,z,ux,uy,uz\n0,0,0,1,2,3\n1,0,0,1,2,3\n0,1,0,1,2,3\n1,1,0,1,2,3\n"
                           "0,0,1,1,2,3\n1,0,1,1,2,3\n0,1,1,1,2,3\n1,1,1,1,2,3";  // and no newline at the end
    const gas::GridData g = gas::read_field_csv(path, model::Gas{});
    EXPECT_EQ(g.u.size(), 8u);
    std::ofstream(path) << "\xEF\xBB\xBF";  // only the mark: no header
    try {
        gas::read_field_csv(path, model::Gas{});
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("no header x,y,z,ux,uy,uz"), std::string::npos) << e.what();
    }
}

// In a build without VTK a VTK file or OpenFOAM case is refused with what this build reads and how to get the
// rest (with VTK, gas/vtk_field_test.cpp reads them).
TEST(FieldFile, VtkPathsWithoutVtkAreAClearError) {
    EXPECT_TRUE(gas::is_vtk_field_path("a/b.vtu"));
    EXPECT_TRUE(gas::is_vtk_field_path("case.foam"));
    EXPECT_TRUE(gas::is_vtk_field_path(std::filesystem::temp_directory_path().string()));  // a case directory
    EXPECT_FALSE(gas::is_vtk_field_path("field.csv.gz"));
    if (!gas::vtk_version().empty()) GTEST_SKIP() << "built with " << gas::vtk_version();
    model::Case c = model::default_case();
    c.gas.model = model::GasModel::field;
    c.gas.field_file = "flow.vtu";
    try {
        gas::flow_of(c);
        FAIL();
    } catch (const InputError& e) {
        const std::string m = e.what();
        for (const char* part : {"gas.field_file = \"flow.vtu\"", "reads CSV fields only", "allowed here: a CSV",
                                 "-DDEDSTREAM_WITH_VTK=ON", "libvtk9-dev"})
            EXPECT_NE(m.find(part), std::string::npos) << m;
    }
}

// Where the flows are not smooth (GasFlow::time_to_kink): a parabola's
// crossing of a plane, the jets' exit plane and core end, the grid's node planes.
TEST(Kinks, APlaneCrossingIsTheParabolasFirstRootPastTheMinimum) {
    EXPECT_DOUBLE_EQ(motion::first_plane_crossing(-1.0, 2.0, 0.0, 1.0), 0.5);  // a line
    // -1 + 0 s + 2 s^2 / 2 = 0 at s = 1 (and -1, which does not count).
    EXPECT_DOUBLE_EQ(motion::first_plane_crossing(-1.0, 0.0, 2.0, 2.0), 1.0);
    // 0.25 - s + s^2 / 2... roots 1 -/+ sqrt(0.5): the first one.
    EXPECT_NEAR(motion::first_plane_crossing(0.25, -1.0, 1.0, 2.0), 1.0 - std::sqrt(0.5), 1e-15);
    EXPECT_TRUE(std::isinf(motion::first_plane_crossing(-1.0, 2.0, 0.0, 0.4)));   // not within
    EXPECT_TRUE(std::isinf(motion::first_plane_crossing(1.0, 0.0, 1.0, 10.0)));   // never reaches it
    EXPECT_TRUE(std::isinf(motion::first_plane_crossing(-1e-9, 1.0, 0.0, 1.0)));  // closer than min_kink_s
    // Reached exactly at the end of `within` (the cheap reject of planes out of reach keeps it), or just not.
    EXPECT_DOUBLE_EQ(motion::first_plane_crossing(-1.5, 1.0, 1.0, 1.0), 1.0);  // -1.5 + s + s^2 / 2 = 0 at s = 1
    EXPECT_TRUE(std::isinf(motion::first_plane_crossing(-1.5, 1.0, 1.0, 1.0 - 1e-6)));
    // Decelerating towards a plane it turns back from before reaching: never.
    EXPECT_TRUE(std::isinf(motion::first_plane_crossing(-1.0, 1.0, -1.0, 10.0)));
}

TEST(Kinks, AJetsKinksAreItsExitPlaneAndTheEndOfItsCore) {
    const gas::JetsFlow f({gas::RoundJet{Vec3{0, 0, 0}, Vec3{0, 0, 1}, 9.0, 1.5e-3, 5.0, 0.094}});
    // Along the axis at 5 m/s from 1 mm: the core ends at 7.5 mm, 1.3 ms on.
    EXPECT_NEAR(f.time_to_kink({0, 0, 1e-3}, {0, 0, 5.0}, {}, 2e-3), 1.3e-3, 1e-15);
    EXPECT_TRUE(std::isinf(f.time_to_kink({0, 0, 1e-3}, {0, 0, 5.0}, {}, 1e-3)));
    // From behind the exit: the exit plane first (at x = -1 nm).
    EXPECT_NEAR(f.time_to_kink({0.2e-3, 0, -1e-3}, {0, 0, 5.0}, {}, 2e-3), (1e-3 - 1e-9) / 5.0, 1e-15);
}

TEST(Kinks, AGridsKinksAreItsNodePlanesWithinIt) {
    model::Gas g;
    const gas::GridFlow f(gas::read_field_csv(write_linear_field("kinks.csv"), g),
                          false);  // nodes every 2 mm (x, y), 3 mm (z)
    // From x = 0.5 mm at 1 m/s along x: the node plane at x = 2 mm after 1.5 ms.
    EXPECT_NEAR(f.time_to_kink({0.5e-3, 0.1e-3, 0.1e-3}, {1.0, 0, 0}, {}, 5e-3), 1.5e-3, 1e-12);
    // Backwards along z from 0.5 mm: the plane z = -1 mm (the grid's first) after 1.5 ms; nothing beyond it.
    EXPECT_NEAR(f.time_to_kink({0.1e-3, 0.1e-3, 0.5e-3}, {0, 0, -1.0}, {}, 5e-3), 1.5e-3, 1e-12);
    EXPECT_TRUE(std::isinf(f.time_to_kink({0.1e-3, 0.1e-3, -2e-3}, {0, 0, -1.0}, {}, 5e-3)));
}
