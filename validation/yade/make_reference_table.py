#!/usr/bin/env python3
"""Regenerate tests/engines/yade_reference_test.cpp from YADE 2023.02a.

    cd validation/yade && python3 make_reference_table.py [--yade yade] [--out ../../tests/engines/yade_reference_test.cpp]

Runs the CASES below through impact.py (all in one YADE process, impact_batch.py)
and writes a GoogleTest file that embeds YADE's results as %.17g literals and
compares dedstream::engines::simulate_impact with them.  Needs `yade` on PATH;
the test itself does not need YADE.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, '..', '..'))

# (r1 um, r2 um, V m/s, B, f, P)
CASES = [
    (15, 15, 3, 0.0, 1.0, 0.5),
    (15, 15, 3, 0.3, 1.0, 0.1),
    (15, 15, 3, 0.6, 1.0, 0.5),
    (15, 15, 3, 0.6, 1.0, 0.9),
    (15, 15, 3, 0.9, 1.0, 0.5),
    (15, 15, 1, 0.99, 0.3, 0.9),
    (15, 15, 10, 0.6, 0.05, 0.1),
    (15, 15, 10, 0.9, 0.3, 0.5),
    (15, 15, 1, 0.3, 0.05, 0.5),
    (15, 15, 3, 0.99, 0.05, 0.5),
    (15, 15, 3, 0.6, 0.01, 0.5),
    (15, 45, 3, 0.0, 1.0, 0.5),
    (15, 45, 3, 0.5, 0.1, 0.5),
    (15, 45, 3, 0.9, 0.05, 0.9),
    (45, 15, 3, 0.6, 1.0, 0.1),
    (45, 15, 3, 0.99, 0.05, 0.5),
]

HEADER = r'''// dedstream against YADE 2023.02a, impact by impact.
//
// The numbers below are YADE's results for the paper's model (FrictMat,
// Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys,
// Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator(damping=0)), material
// inconel718 (E = 208 GPa, nu = 0.294, rho = 8170 kg/m3, mu = 0.3), set up as
// in validation/yade/impact.py (centre-of-mass frame, grain 1 at -x, onset at
// (1 - P) dt). They were generated, and are regenerated (this whole file), by
//
//     cd validation/yade && python3 make_reference_table.py
//
// (needs `yade`; see validation/yade/README.md and CROSSCHECK.md). Do not edit
// the table by hand. YADE's post velocities and spins are its half-step
// velocities after separation; contact_seconds is YADE's
// contact_seconds_interpolated (onset and separation located on the straight
// drift between two steps), which is what dedstream's contact_seconds means.
// dedstream agrees with these to ~1e-15 relative (1e-12 for the contact
// duration at grazing incidence); the tolerances leave room for compilers.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ostream>
#include <string>

#include "dedstream/engines/two_grain_impact.hpp"
#include "dedstream/model/presets.hpp"

namespace {

using dedstream::Vec3;

struct YadeImpact {
    double r1_um, r2_um, speed_m_s, impact_parameter, timestep_factor, onset_phase;
    std::array<double, 3> v1, v2, w1, w2;  // post velocities [m/s] and spins [rad/s]
    double deflection1_deg, deflection2_deg, energy_ratio;
    std::int64_t contact_steps;
    double contact_seconds;  // YADE contact_seconds_interpolated
};

// clang-format off
constexpr YadeImpact kYade[] = {
'''

FOOTER = r'''};
// clang-format on

// Readable failure messages instead of gtest's byte dump.
void PrintTo(const YadeImpact& y, std::ostream* os) {
    *os << "r1=" << y.r1_um << "um r2=" << y.r2_um << "um V=" << y.speed_m_s << " B=" << y.impact_parameter
        << " f=" << y.timestep_factor << " P=" << y.onset_phase;
}

constexpr double kVelocityRel = 1e-9;
constexpr double kAngleDeg = 1e-9;
constexpr double kEnergyRel = 1e-9;
constexpr double kDurationRel = 1e-9;

double norm(const std::array<double, 3>& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }
double distance(const Vec3& a, const std::array<double, 3>& b) {
    return std::sqrt((a.x - b[0]) * (a.x - b[0]) + (a.y - b[1]) * (a.y - b[1]) + (a.z - b[2]) * (a.z - b[2]));
}

class YadeImpactTable : public ::testing::TestWithParam<YadeImpact> {};

TEST_P(YadeImpactTable, MatchesYadeToRoundOff) {
    const YadeImpact& y = GetParam();
    dedstream::engines::ImpactSetup s;
    s.radius1_m = y.r1_um * 1e-6;
    s.radius2_m = y.r2_um * 1e-6;
    s.relative_speed_m_s = y.speed_m_s;
    s.impact_parameter = y.impact_parameter;
    s.timestep_factor = y.timestep_factor;
    s.onset_phase = y.onset_phase;
    s.material = *dedstream::model::material_preset("inconel718");
    const dedstream::engines::ImpactResult r = dedstream::engines::simulate_impact(s);

    EXPECT_EQ(r.contact_steps, y.contact_steps);
    EXPECT_NEAR(r.deflection_deg[0], y.deflection1_deg, kAngleDeg);
    EXPECT_NEAR(r.deflection_deg[1], y.deflection2_deg, kAngleDeg);
    EXPECT_NEAR(r.energy_ratio, y.energy_ratio, kEnergyRel * y.energy_ratio);
    EXPECT_NEAR(r.contact_seconds, y.contact_seconds, kDurationRel * y.contact_seconds);
    EXPECT_LE(distance(r.post_velocity[0], y.v1), kVelocityRel * norm(y.v1));
    EXPECT_LE(distance(r.post_velocity[1], y.v2), kVelocityRel * norm(y.v2));
    // Spins are exactly zero head-on; otherwise of order V / r.
    const double spin_floor = 1e-12 * y.speed_m_s / (std::min(y.r1_um, y.r2_um) * 1e-6);
    EXPECT_LE(distance(r.post_spin[0], y.w1), kVelocityRel * norm(y.w1) + spin_floor);
    EXPECT_LE(distance(r.post_spin[1], y.w2), kVelocityRel * norm(y.w2) + spin_floor);
}

std::string CaseName(const ::testing::TestParamInfo<YadeImpact>& info) {
    const YadeImpact& y = info.param;
    char buf[160];
    std::snprintf(buf, sizeof buf, "r%g_%g_V%g_B%g_f%g_P%g_%zu", y.r1_um, y.r2_um, y.speed_m_s, y.impact_parameter,
                  y.timestep_factor, y.onset_phase, info.index);
    std::string name(buf);
    std::replace(name.begin(), name.end(), '.', 'p');
    return name;
}

// Full names: YadeReference/YadeImpactTable.MatchesYadeToRoundOff/<case> (--gtest_filter='YadeReference*').
INSTANTIATE_TEST_SUITE_P(YadeReference, YadeImpactTable, ::testing::ValuesIn(kYade), CaseName);

}  // namespace
'''


def g(x):
    return '%.17g' % x


def vec(v):
    return '{' + ', '.join(g(c) for c in v) + '}'


def main():
    p = argparse.ArgumentParser()
    p.add_argument('--yade', default='yade')
    p.add_argument('--out', default=os.path.join(ROOT, 'tests', 'engines', 'yade_reference_test.cpp'))
    a = p.parse_args()
    cases = [dict(radius_um=float(r1), radius2_um=float(r2), relative_speed=float(V), impact_parameter=float(B),
                  timestep_factor=float(f), onset_phase=float(P)) for r1, r2, V, B, f, P in CASES]
    tmp = tempfile.mkdtemp(prefix='yade_ref_')
    cf, rf = os.path.join(tmp, 'cases.json'), os.path.join(tmp, 'results.json')
    with open(cf, 'w') as fh:
        json.dump(cases, fh)
    subprocess.run([a.yade, '-n', '-x', os.path.join(HERE, 'impact_batch.py'), '--cases', cf, '--out', rf],
                   capture_output=True, text=True, check=True)
    with open(rf) as fh:
        res = json.load(fh)
    rows = []
    for c, y in zip(cases, res):
        rows.append('    {%s, %s, %s, %s, %s, %s,\n     %s, %s,\n     %s, %s,\n     %s, %s, %s, %d, %s},' % (
            g(c['radius_um']), g(c['radius2_um']), g(c['relative_speed']), g(c['impact_parameter']),
            g(c['timestep_factor']), g(c['onset_phase']),
            vec(y['post_velocity'][0]), vec(y['post_velocity'][1]), vec(y['post_spin'][0]), vec(y['post_spin'][1]),
            g(y['deflection_deg'][0]), g(y['deflection_deg'][1]), g(y['energy_ratio']), y['contact_steps'],
            g(y['contact_seconds_interpolated'])))
    with open(a.out, 'w') as fh:
        fh.write(HEADER + '\n'.join(rows) + '\n' + FOOTER)
    sys.stdout.write('wrote %s (%d YADE cases)\n' % (a.out, len(rows)))


main()
