#!/usr/bin/python3
"""Reference solutions for tests/motion/drag_flight_test.cpp: one grain under
gravity and gas drag, solved by scipy's solve_ivp (DOP853, rtol 1e-13,
atol 1e-16). Regenerate: /usr/bin/python3 tests/data/drag_reference.py > tests/data/drag_reference.csv
and, the first downward crossings of the planes z = 5, 13 and 20 mm (solve_ivp's
events, located on DOP853's dense output): /usr/bin/python3
tests/data/drag_reference.py crossings > tests/data/drag_crossings.csv

Grain: radius 15 um, 8190 kg/m3 (inconel718); gas: argon (1.633 kg/m3,
22.6e-6 Pa s); g = 9.81 m/s2 along +z. Flows: 'uniform' u = (0.5, -0.3, 6.0)
m/s; 'gauss' u = (0, 0, 8 exp(-(x^2 + y^2) / (0.8 mm)^2)) m/s, a round jet
without decay (the test builds the same flow)."""
import sys

import numpy as np
from scipy.integrate import solve_ivp

R, RHO_P, RHO_G, MU, G = 15e-6, 8190.0, 1.633, 22.6e-6, 9.81
D = 2 * R
TAU = RHO_P * D * D / (18 * MU)


def correction(law, re):
    if law == 'schiller_naumann':
        return 1 + 0.15 * re ** 0.687 if re <= 1000 else 0.44 * re / 24
    if law == 'putnam':
        return 1 + re ** (2 / 3) / 6 if re <= 1000 else 0.424 * re / 24
    return 1.0


def flow(name, x):
    if name == 'uniform':
        return np.array([0.5, -0.3, 6.0])
    return np.array([0.0, 0.0, 8.0 * np.exp(-(x[0] ** 2 + x[1] ** 2) / 0.8e-3 ** 2)])


def rhs(law, name):
    def f(t, y):
        x, v = y[:3], y[3:]
        slip = flow(name, x) - v
        re = RHO_G * np.linalg.norm(slip) * D / MU
        a = slip * correction(law, re) / TAU + np.array([0, 0, G])
        return np.concatenate([v, a])
    return f


TIMES = [0.25e-3, 0.5e-3, 1e-3, 2e-3, 3e-3]
PLANES = [5e-3, 13e-3, 20e-3]
y0 = np.array([1e-3, -0.4e-3, 0.0, -1.2, 0.6, 9.4])


def states():
    print('law,flow,t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s')
    for law in ('schiller_naumann', 'putnam', 'stokes'):
        for name in ('uniform', 'gauss'):
            sol = solve_ivp(rhs(law, name), (0, TIMES[-1]), y0, method='DOP853', rtol=1e-13, atol=1e-16,
                            t_eval=TIMES)
            for k, t in enumerate(sol.t):
                print(','.join([law, name, repr(t)] + [repr(v) for v in sol.y[:, k]]))


def crossings():
    print('law,flow,plane_m,t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s')
    for law in ('schiller_naumann', 'putnam', 'stokes'):
        for name in ('uniform', 'gauss'):
            for s in PLANES:
                def event(t, y, s=s):
                    return y[2] - s
                event.terminal, event.direction = True, 1  # z grows downwards: the first downward crossing
                sol = solve_ivp(rhs(law, name), (0, 10e-3), y0, method='DOP853', rtol=1e-13, atol=1e-16,
                                events=event)
                t, y = sol.t_events[0][0], sol.y_events[0][0]
                print(','.join([law, name, repr(s), repr(t)] + [repr(v) for v in y]))


if __name__ == '__main__':
    crossings() if sys.argv[1:] == ['crossings'] else states()
