#!/usr/bin/env python3
"""Run the impact.py matrix of the README (plain python3; calls `yade` per case).

    python3 run_impacts.py [--yade yade] [--out impacts.json] [--phase-sweep N]

Prints a Markdown table; writes all JSON results to --out.
"""
import argparse
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def run(yade, **kw):
    cmd = [yade, '-n', '-x', os.path.join(HERE, 'impact.py'), '--quiet']
    for k, v in kw.items():
        cmd += ['--' + k.replace('_', '-'), str(v)]
    out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main():
    p = argparse.ArgumentParser()
    p.add_argument('--yade', default='yade')
    p.add_argument('--out', default='impacts.json')
    p.add_argument('--phase-sweep', type=int, default=0, help='also sweep P over N values in (0,1] for B=0.6, f=1')
    a = p.parse_args()
    cases = []
    for B in (0.0, 0.3, 0.6, 0.9):
        for f in (1.0, 0.1, 0.05):
            cases.append(dict(radius_um=15, relative_speed=3, impact_parameter=B, timestep_factor=f, onset_phase=0.5))
    # extra: convergence check of the B=0 duration and energy
    cases.append(dict(radius_um=15, relative_speed=3, impact_parameter=0.0, timestep_factor=0.01, onset_phase=0.5))
    cases.append(dict(radius_um=15, relative_speed=3, impact_parameter=0.6, timestep_factor=0.01, onset_phase=0.5))
    cases.append(dict(radius_um=15, radius2_um=45, relative_speed=3, impact_parameter=0.5, timestep_factor=0.1,
                      onset_phase=0.5))
    cases.append(dict(radius_um=15, radius2_um=45, relative_speed=3, impact_parameter=0.5, timestep_factor=0.01,
                      onset_phase=0.5))
    results = []
    print('| r1 um | r2 um | B | f | steps | defl1 deg | defl2 deg | E_after/E_before | t_c steps*dt ns | t_c interp ns '
          '| pi sqrt(m*/kn) ns | Js/Jn | slip steps |')
    print('|---|---|---|---|---|---|---|---|---|---|---|---|---|')
    for c in cases:
        r = run(a.yade, **c)
        r['case'] = c
        results.append(r)
        print('| %g | %g | %g | %g | %d | %.4f | %.4f | %.6f | %.4f | %.4f | %.4f | %.4f | %d |' %
              (r['radius_m'][0] * 1e6, r['radius_m'][1] * 1e6, c['impact_parameter'], c['timestep_factor'],
               r['contact_steps'], r['deflection_deg'][0], r['deflection_deg'][1], r['energy_ratio'],
               r['contact_seconds'] * 1e9, r['contact_seconds_interpolated'] * 1e9,
               r['contact_seconds_theory_B0'] * 1e9, r['tangential_normal_impulse_ratio'], r['slip_steps']))
        sys.stdout.flush()
    if a.phase_sweep:
        print()
        print('| P | steps | defl deg | E ratio |')
        print('|---|---|---|---|')
        lo = [1e9, 1e9]
        hi = [-1e9, -1e9]
        for i in range(a.phase_sweep):
            P = (i + 1) / a.phase_sweep
            r = run(a.yade, radius_um=15, relative_speed=3, impact_parameter=0.6, timestep_factor=1.0, onset_phase=P)
            r['case'] = dict(sweep=True, onset_phase=P)
            results.append(r)
            d, e = r['deflection_deg'][0], r['energy_ratio']
            lo = [min(lo[0], d), min(lo[1], e)]
            hi = [max(hi[0], d), max(hi[1], e)]
            print('| %.4f | %d | %.4f | %.6f |' % (P, r['contact_steps'], d, e))
        print('\nB=0.6 f=1 phase sweep: deflection %.3f..%.3f deg, energy ratio %.4f..%.4f' %
              (lo[0], hi[0], lo[1], hi[1]))
    with open(a.out, 'w') as fh:
        json.dump(results, fh, indent=1)


main()
