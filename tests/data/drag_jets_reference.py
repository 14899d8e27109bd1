#!/usr/bin/python3
"""Reference solutions for tests/motion/drag_integrators_test.cpp: grains
under gravity and Schiller-Naumann drag in four round jets combined by
Reichardt's hypothesis (gas/flows.hpp's JetsFlow, written out again here),
solved by scipy's solve_ivp (DOP853, rtol 1e-12, atol 1e-14; each jet's kinks,
the end of its core, are crossed by the adaptive step). Regenerate:
/usr/bin/python3 tests/data/drag_jets_reference.py > tests/data/drag_jets_reference.csv

Grain: radius 15 um, 8190 kg/m3; gas: argon (1.633 kg/m3, 22.6e-6 Pa s);
g = 9.81 m/s2 along +z. Jets: exit diameter 1.5 mm, exit speed 9.43 m/s, core
3 diameters, spreading 0.094, from (R cos p, R sin p, 0), R = 4.54 mm, p = 45 +
90 k deg, inclined 19.25 deg towards the axis (z down). Each jet: centreline
speed v0 up to the core's end x_c, v0 x_c / x beyond; profile
exp(-ln 2 rho^2 / r_half^2), r_half = d / 2 + spreading x, zero behind the exit
plane (x < -1 nm) and where the exponent is below -40."""
import math

import numpy as np
from scipy.integrate import solve_ivp

R, RHO_P, RHO_G, MU, G = 15e-6, 8190.0, 1.633, 22.6e-6, 9.81
D = 2 * R
TAU = RHO_P * D * D / (18 * MU)
JET_D, JET_V, CORE, SPREAD, RING, TILT = 1.5e-3, 9.43, 3.0, 0.094, 4.54e-3, math.radians(19.25)
JETS = []
for k in range(4):
    p = math.radians(45 + 90 * k)
    JETS.append((np.array([RING * math.cos(p), RING * math.sin(p), 0.0]),
                 np.array([-math.sin(TILT) * math.cos(p), -math.sin(TILT) * math.sin(p), math.cos(TILT)])))


def jet_velocity(origin, axis, x):
    r = x - origin
    along = r @ axis
    if along < -1e-9:
        return np.zeros(3)
    rho2 = np.sum((r - axis * along) ** 2)
    half = 0.5 * JET_D + SPREAD * along
    exponent = -math.log(2) * rho2 / half ** 2
    if exponent < -40:
        return np.zeros(3)
    core = CORE * JET_D
    centre = JET_V if along <= core else JET_V * core / along
    return axis * centre * math.exp(exponent)


def gas(x):
    m = np.zeros(3)
    for origin, axis in JETS:
        u = jet_velocity(origin, axis, x)
        m += u * np.linalg.norm(u)
    size = np.linalg.norm(m)
    return m / math.sqrt(size) if size > 0 else m


def rhs(t, y):
    x, v = y[:3], y[3:]
    slip = gas(x) - v
    re = RHO_G * np.linalg.norm(slip) * D / MU
    c = 1 + 0.15 * re ** 0.687 if re <= 1000 else 0.44 * re / 24
    return np.concatenate([v, slip * c / TAU + np.array([0, 0, G])])


TIMES = [0.25e-3, 0.5e-3, 0.75e-3, 1e-3]
# Grains 0.3 mm into jets 0 and 1, off their axes, slower than the gas or faster.
STARTS = [
    (JETS[0][0] + JETS[0][1] * 0.3e-3 + np.array([0.2e-3, -0.1e-3, 0.0]), JETS[0][1] * 4.0 + np.array([0.3, 0.2, 0.0])),
    (JETS[0][0] + JETS[0][1] * 0.3e-3 + np.array([-0.3e-3, 0.25e-3, 0.0]), JETS[0][1] * 12.0),
    (JETS[1][0] + JETS[1][1] * 0.3e-3 + np.array([0.1e-3, 0.4e-3, 0.0]), JETS[1][1] * 7.0 + np.array([-0.5, 0.0, 0.4])),
]

if __name__ == '__main__':
    print('grain,t_s,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,x0_m,y0_m,z0_m,vx0_m_s,vy0_m_s,vz0_m_s')
    for g, (x0, v0) in enumerate(STARTS):
        y0 = np.concatenate([x0, v0])
        sol = solve_ivp(rhs, (0, TIMES[-1]), y0, method='DOP853', rtol=1e-12, atol=1e-14, t_eval=TIMES)
        for k, t in enumerate(sol.t):
            print(','.join([str(g), repr(t)] + [repr(v) for v in sol.y[:, k]] + [repr(v) for v in y0]))
