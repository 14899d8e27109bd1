#!/usr/bin/env python3
"""Hand-made inflow files for testing stream.py (plain python3, no YADE).

  python3 make_inflow.py pair   --out pair.csv [impact options] [--center-mm X,Y,Z] [--delay-steps K]
  python3 make_inflow.py points --out pts.csv  [--grains 200 --radius-um 45 ...]

pair: two grains in the impact.py convention (grain 0 = grain 1 of impact.py),
  placed about --center-mm.  Grain 0 enters at t=0; grain 1 enters at
  t = K*dt (K = --delay-steps, default 0) at the position that makes the pair
  look, at that step, exactly like impact.py's t=0 state (relative to grain 0's
  free-flight position then), so the onset falls (1-P) dt after step K and the
  first overlap is seen at step K+1.  Gravity acts on both alike, so with
  `stream.py --gravity 0` and K=0 the rebound angles equal impact.py's
  deflection_deg.
points: G grains from N outlet points on a circle of radius R in the plane z=0,
  aimed at the focus z_f = R/tan(theta), uniformly on a disc of diameter d
  normal to the axis, tilted by psi uniform in [0, psi_max] about the axis,
  entering at regular times n/rate, outlets in turn; a candidate position that
  would overlap a grain already in flight is redrawn (free flight is checked).
"""
import argparse
import math
import random
import sys


def header():
    return 'grain,time_s,outlet,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,radius_m\n'


def row(g, t, o, x, v, r):
    return '%d,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n' % (g, t, o, x[0], x[1], x[2], v[0], v[1], v[2], r)


def pair(a):
    r1 = a.radius_um * 1e-6
    r2 = (a.radius2_um if a.radius2_um is not None else a.radius_um) * 1e-6
    V, B, f, P = a.relative_speed, a.impact_parameter, a.timestep_factor, a.onset_phase
    dt = f * min(r1, r2) * math.sqrt(a.density / a.young)
    m1 = r1 ** 3
    m2 = r2 ** 3
    M = m1 + m2
    D = r1 + r2
    b = B * D
    sx = math.sqrt(D * D - b * b) + V * (1 - P) * dt
    c = [float(q) * 1e-3 for q in a.center_mm.split(',')]
    dr = [float(q) for q in a.drift.split(',')]
    x1 = [c[0] - m2 / M * sx, c[1] - m2 / M * b, c[2]]
    x2 = [c[0] + m1 / M * sx, c[1] + m1 / M * b, c[2]]
    v1 = [V * m2 / M + dr[0], dr[1], dr[2]]
    v2 = [-V * m1 / M + dr[0], dr[1], dr[2]]
    T = a.delay_steps * dt
    if a.delay_steps:
        # grain 1's position at step K, (its free flight; gravity is common to both, so add it to grain 2 too)
        g = a.gravity
        shift = [v1[0] * T, v1[1] * T, v1[2] * T + 0.5 * g * T * T]
        x2 = [x2[i] + shift[i] for i in range(3)]
        # grain 1's velocity at t=T is v1 + g T; grain 2's must be v2 + g T at its entry
        v2 = [v2[0], v2[1], v2[2] + g * T]
    with open(a.out, 'w') as fh:
        fh.write(header())
        fh.write(row(0, 0.0, 0, x1, v1, r1))
        fh.write(row(1, T, 1, x2, v2, r2))
    sys.stderr.write('pair: dt=%.17g, second grain at step %d\n' % (dt, a.delay_steps))


def points(a):
    rnd = random.Random(a.seed)
    N, R, d = a.outlets, a.outlet_radius_mm * 1e-3, a.outlet_diameter_mm * 1e-3
    th = math.radians(a.theta_deg)
    r = a.radius_um * 1e-6
    g = a.gravity
    rate = a.rate
    G = a.grains
    out = []
    for n in range(G):
        k = n % N
        t = n / rate
        ph = 2 * math.pi * k / N
        ax = [-math.sin(th) * math.cos(ph), -math.sin(th) * math.sin(ph), math.cos(th)]
        # orthonormal basis of the outlet disc
        e1 = [math.cos(th) * math.cos(ph), math.cos(th) * math.sin(ph), math.sin(th)]
        e2 = [-math.sin(ph), math.cos(ph), 0.0]
        c = [R * math.cos(ph), R * math.sin(ph), 0.0]
        # direction: tilt psi about the axis towards azimuth phi_p
        psi = math.radians(a.psi_max_deg) * rnd.random()
        php = 2 * math.pi * rnd.random()
        dirv = [math.cos(psi) * ax[i] + math.sin(psi) * (math.cos(php) * e1[i] + math.sin(php) * e2[i])
                for i in range(3)]
        v = [a.speed * q for q in dirv]
        for attempt in range(1000):
            rr = (d / 2 - r) * math.sqrt(rnd.random())
            al = 2 * math.pi * rnd.random()
            x = [c[i] + rr * (math.cos(al) * e1[i] + math.sin(al) * e2[i]) for i in range(3)]
            ok = True
            for (g0, t0, o0, x0, v0, r0) in out[-4 * N:]:
                tau = t - t0
                p0 = [x0[0] + v0[0] * tau, x0[1] + v0[1] * tau, x0[2] + v0[2] * tau + 0.5 * g * tau * tau]
                if sum((p0[i] - x[i]) ** 2 for i in range(3)) < (r + r0) ** 2 * (1 + 1e-6):
                    ok = False
                    break
            if ok:
                break
        else:
            raise SystemExit('could not place grain %d' % n)
        out.append((n, t, k, x, v, r))
    with open(a.out, 'w') as fh:
        fh.write(header())
        for (n, t, k, x, v, rr) in out:
            fh.write(row(n, t, k, x, v, rr))
    sys.stderr.write('points: %d grains over %.6g s\n' % (G, (G - 1) / rate))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('mode', choices=['pair', 'points'])
    p.add_argument('--out', required=True)
    p.add_argument('--radius-um', type=float, default=None)
    p.add_argument('--radius2-um', type=float, default=None)
    p.add_argument('--relative-speed', type=float, default=3.0)
    p.add_argument('--impact-parameter', type=float, default=0.0)
    p.add_argument('--timestep-factor', type=float, default=1.0)
    p.add_argument('--onset-phase', type=float, default=0.5)
    p.add_argument('--young', type=float, default=208e9)
    p.add_argument('--density', type=float, default=8170.0)
    p.add_argument('--center-mm', default='0,0,5')
    p.add_argument('--drift', default='0,0,0', help='common velocity added to both grains [m/s] (pair)')
    p.add_argument('--delay-steps', type=int, default=0)
    p.add_argument('--gravity', type=float, default=9.81)
    p.add_argument('--grains', type=int, default=200)
    p.add_argument('--outlets', type=int, default=4)
    p.add_argument('--outlet-radius-mm', type=float, default=4.54)
    p.add_argument('--outlet-diameter-mm', type=float, default=1.5)
    p.add_argument('--theta-deg', type=float, default=19.25)
    p.add_argument('--psi-max-deg', type=float, default=5.0)
    p.add_argument('--speed', type=float, default=9.43)
    p.add_argument('--rate', type=float, default=4e5, help='grains per second, all outlets')
    p.add_argument('--seed', type=int, default=1)
    a = p.parse_args()
    if a.radius_um is None:
        a.radius_um = 15.0 if a.mode == 'pair' else 45.0
    (pair if a.mode == 'pair' else points)(a)


main()
