// The jets tabulated on a tricubic B-spline grid (gas/tabulated_flow.hpp) and
// the integrators (gas.integrator) in the jets: the table's interpolation error
// against the exact JetsFlow at random points in the stream, paths in four
// jets against scipy's solve_ivp (tests/data/drag_jets_reference.csv, made by
// drag_jets_reference.py), and each variant against the default on a short stream.
#include "dedstream/gas/tabulated_flow.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "dedstream/core/constants.hpp"
#include "dedstream/core/input_error.hpp"
#include "dedstream/gas/gas_model.hpp"
#include "dedstream/model/presets.hpp"
#include "dedstream/motion/drag_flight.hpp"
#include "dedstream/simulation.hpp"

using namespace dedstream;

namespace {

constexpr double radius = 15e-6, grain_density = 8190.0;
const Vec3 g{0.0, 0.0, 9.81};

// The reference script's four jets, written out again.
std::shared_ptr<const gas::JetsFlow> script_jets() {
    std::vector<gas::RoundJet> jets;
    const double tilt = 19.25 * M_PI / 180.0;
    for (int k = 0; k < 4; ++k) {
        const double p = (45.0 + 90.0 * k) * M_PI / 180.0;
        jets.push_back({Vec3{4.54e-3 * std::cos(p), 4.54e-3 * std::sin(p), 0.0},
                        Vec3{-std::sin(tilt) * std::cos(p), -std::sin(tilt) * std::sin(p), std::cos(tilt)}, 9.43,
                        1.5e-3, 3.0, 0.094});
    }
    return std::make_shared<const gas::JetsFlow>(std::move(jets));
}

motion::DragFlightLaw law_for(std::shared_ptr<const motion::GasFlow> flow, model::Integrator integrator) {
    return motion::DragFlightLaw(g,
                                 motion::Drag{model::DragLaw::schiller_naumann, 1.633, 22.6e-6, grain_density,
                                              std::move(flow)},
                                 20.0, radius, radius, integrator);
}

struct JetsRow {
    int grain;
    double t;
    Vec3 x, v, x0, v0;
};
std::vector<JetsRow> read_jets_rows() {
    std::ifstream in(std::string(DEDSTREAM_SOURCE_DIR) + "/tests/data/drag_jets_reference.csv");
    EXPECT_TRUE(in) << "tests/data/drag_jets_reference.csv";
    std::vector<JetsRow> rows;
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
        std::stringstream ss(line);
        std::string cell;
        std::vector<double> v;
        while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
        EXPECT_EQ(v.size(), 14u) << line;
        if (v.size() != 14u) continue;
        rows.push_back({static_cast<int>(v[0]),
                        v[1],
                        {v[2], v[3], v[4]},
                        {v[5], v[6], v[7]},
                        {v[8], v[9], v[10]},
                        {v[11], v[12], v[13]}});
    }
    return rows;
}

// A table over the box holding one grain's reference path, with room for its bands.
std::shared_ptr<const gas::TabulatedFlow> table_about(const std::vector<JetsRow>& rows, int grain, double h) {
    Vec3 lo{1.0, 1.0, 1.0}, hi{-1.0, -1.0, -1.0};
    for (const JetsRow& r : rows)
        if (r.grain == grain)
            for (const Vec3& p : {r.x, r.x0}) {
                lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
                hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
            }
    const double margin = (gas::TabulatedFlow::band_nodes + 3) * h + 0.2e-3;
    const Vec3 m{margin, margin, margin};
    return std::make_shared<const gas::TabulatedFlow>(script_jets(), lo - m, hi + m, h);
}

}  // namespace

// At random points of the stream (within one half-width of a jet's axis, in
// tabled cells), the spline against the exact flow: below 3e-6 m/s at 30 um
// (the velocity error a 55 us step turns into 1e-8 m/s, the step tolerance,
// through tau = 18 ms), and a fourth-order method: 16 times less at half the spacing.
TEST(TabulatedJets, InterpolationErrorIsBelowTheStepTolerance) {
    const auto exact = script_jets();
    // About jet 0 from 1 to 9 mm along its axis, both spacings at the same points (those both tabulate).
    const gas::RoundJet& j = exact->jets()[0];
    const Vec3 a = j.origin + j.axis * 1e-3, b = j.origin + j.axis * 9e-3;
    const Vec3 lo{std::min(a.x, b.x) - 2e-3, std::min(a.y, b.y) - 2e-3, a.z - 0.5e-3};
    const Vec3 hi{std::max(a.x, b.x) + 2e-3, std::max(a.y, b.y) + 2e-3, b.z + 0.5e-3};
    const gas::TabulatedFlow coarse(exact, lo, hi, 60e-6), fine(exact, lo, hi, 30e-6);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const Vec3 across = cross(j.axis, Vec3{0.0, 0.0, 1.0});
    const Vec3 e1 = across * (1.0 / norm(across)), e2 = cross(j.axis, e1);
    std::map<double, std::pair<double, double>> errors;  // spacing -> max, rms
    int n = 0;
    while (n < 20000) {
        const double along = 1e-3 + 8e-3 * unit(rng), r = j.half_width(along) * std::sqrt(unit(rng));
        const double phi = 2.0 * M_PI * unit(rng);
        const Vec3 p = j.origin + j.axis * along + e1 * (r * std::cos(phi)) + e2 * (r * std::sin(phi));
        if (!coarse.tabled(p) || !fine.tabled(p)) continue;
        for (const gas::TabulatedFlow* t : {&coarse, &fine}) {
            const double e = norm(t->velocity(p) - exact->velocity(p));
            auto& [worst, sum2] = errors[t->spacing_m()];
            worst = std::max(worst, e);
            sum2 += e * e;
        }
        ++n;
    }
    for (auto& [h, e] : errors) {
        e.second = std::sqrt(e.second / n);
        std::cout << "spacing " << h * 1e6 << " um: interpolation error max " << e.first << " m/s, rms " << e.second
                  << " m/s\n";
    }
    std::cout << "nodes " << coarse.nodes() << " and " << fine.nodes() << "\n";
    EXPECT_LT(errors[30e-6].first, 3e-6);
    EXPECT_GT(errors[60e-6].first / errors[30e-6].first, 8.0);
    EXPECT_LT(errors[60e-6].first / errors[30e-6].first, 32.0);
}

// Within the bands about the kinks and outside the box the table is the exact flow itself.
TEST(TabulatedJets, KinksAndTheOutsideAreExact) {
    const auto exact = script_jets();
    const gas::RoundJet& j = exact->jets()[0];
    const Vec3 at_core_end = j.origin + j.axis * (3.0 * 1.5e-3) + Vec3{0.0, 0.0, 1e-5};
    const gas::TabulatedFlow table(exact, j.origin - Vec3{2e-3, 2e-3, 0.5e-3}, j.origin + Vec3{2e-3, 2e-3, 8e-3},
                                   60e-6);
    EXPECT_FALSE(table.tabled(at_core_end));
    EXPECT_EQ(table.velocity(at_core_end), exact->velocity(at_core_end));
    const Vec3 outside = j.origin + Vec3{0.0, 0.0, 9e-3};
    EXPECT_EQ(table.velocity(outside), exact->velocity(outside));
    // Between the crossings of the other jets' core ends (each rings where its profile is above ~1e-6).
    EXPECT_TRUE(table.tabled(j.origin + j.axis * 2.5e-3));
    const Vec3 a{0.1, 0.2, 3.0}, v{1.0, 2.0, 5.0};
    EXPECT_EQ(table.time_to_kink(j.origin + j.axis * 2.5e-3, v, a, 1e-3),
              exact->time_to_kink(j.origin + j.axis * 2.5e-3, v, a, 1e-3));
    EXPECT_GE(table.max_speed_m_s(), exact->max_speed_m_s());
    // A grid beyond the memory allowed is refused with the key's name.
    try {
        gas::TabulatedFlow(exact, j.origin - Vec3{2e-3, 2e-3, 0.5e-3}, j.origin + Vec3{2e-3, 2e-3, 8e-3}, 60e-6, 1e6);
        ADD_FAILURE() << "a 35 MB table within 1 MB";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("gas.jets_table_um"), std::string::npos) << e.what();
    }
}

// Paths in the four jets against scipy, for both integrators, on the exact
// jets and on the table (30 um about each path): 1e-9 m and 1e-7 m/s, the
// tolerances of the dopri5 tests against scipy (motion/drag_flight_test.cpp).
TEST(TabulatedJets, PathsInTheJetsAgreeWithScipy) {
    const std::vector<JetsRow> rows = read_jets_rows();
    ASSERT_EQ(rows.size(), 12u);
    for (const bool tabulated : {false, true})
        for (const model::Integrator i : {model::Integrator::dopri5, model::Integrator::dop853})
            for (int grain = 0; grain < 3; ++grain) {
                std::shared_ptr<const motion::GasFlow> flow = script_jets();
                if (tabulated) flow = table_about(rows, grain, 30e-6);
                const motion::DragFlightLaw law = law_for(flow, i);
                double worst_x = 0.0, worst_v = 0.0;
                for (const JetsRow& r : rows) {
                    if (r.grain != grain) continue;
                    const motion::FlightState s = law.advance(0.0, r.x0, r.v0, radius, r.t);
                    worst_x = std::max(worst_x, norm(s.position - r.x));
                    worst_v = std::max(worst_v, norm(s.velocity - r.v));
                }
                const std::string what = std::string(tabulated ? "table, " : "exact, ") +
                                         (i == model::Integrator::dop853 ? "dop853" : "dopri5") + ", grain " +
                                         std::to_string(grain);
                EXPECT_LE(worst_x, 1e-9) << what;
                EXPECT_LE(worst_v, 1e-7) << what;
                std::cout << what << ": largest difference from scipy " << worst_x << " m, " << worst_v << " m/s\n";
            }
}

// A short stream of the default case in the jets (no contacts, so that every
// grain's path is one free flight): where each grain leaves the box with each
// variant against the default (dopri5, exact jets), within 1e-9 m.
TEST(TabulatedJets, VariantsFollowTheDefaultOnAShortStream) {
    model::Case c = model::default_case();
    c.powder.grains = 40;
    c.gas.model = model::GasModel::jets;
    c.contact.enabled = false;
    struct Left final : observe::Observer {
        std::map<std::int64_t, Vec3> at;
        void on_grain_left(std::int64_t g, double, const Vec3& x, const Vec3&) override { at[g] = x; }
    };
    auto run = [&](model::Integrator i, double table_m) {
        model::Case v = c;
        v.gas.integrator = i;
        v.gas.jets_table_m = table_m;
        Left log;
        RunOptions o;
        o.keep_contacts = false;
        o.observers = {&log};
        run_case(v, o);
        return log.at;
    };
    const auto reference = run(model::Integrator::dopri5, 0.0);
    ASSERT_EQ(reference.size(), 40u);
    struct Variant {
        const char* name;
        model::Integrator integrator;
        double table_m;
        double tolerance_m;
    };
    // The table at 100 um (the spacing a run's whole box affords, 0.2 GB): its error is the interpolation's.
    for (const Variant& variant : {Variant{"dop853", model::Integrator::dop853, 0.0, 1e-9},
                                   Variant{"table 100 um", model::Integrator::dopri5, 100e-6, 1e-9}}) {
        const auto other = run(variant.integrator, variant.table_m);
        ASSERT_EQ(other.size(), 40u) << variant.name;
        double worst = 0.0;
        for (const auto& [grain, x] : reference) worst = std::max(worst, norm(other.at(grain) - x));
        EXPECT_LE(worst, variant.tolerance_m) << variant.name;
        std::cout << variant.name << ": largest difference from the default where grains leave " << worst << " m\n";
    }
}
