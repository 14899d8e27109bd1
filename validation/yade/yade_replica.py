#!/usr/bin/env python3
"""Plain-Python replica of YADE 2023.02a's step for two free spheres
(Ig2_Sphere_Sphere_ScGeom + Ip2_FrictMat_FrictMat_FrictPhys +
Law2_ScGeom_FrictPhys_CundallStrack + NewtonIntegrator, no damping/gravity).

It documents, in executable form, exactly what YADE computes, and checks it
against a per-step trace written by `yade -n -x impact.py --trace FILE`:

    yade -n -x impact.py --impact-parameter 0.6 --trace /tmp/tr.csv
    python3 yade_replica.py /tmp/tr.csv [same impact options as impact.py]

Prints the largest relative difference of positions, velocities and spins
over all steps (about 1e-15 when the replica is exact).
"""
import argparse
import csv
import math


def add(a, b): return [a[i] + b[i] for i in range(3)]
def sub(a, b): return [a[i] - b[i] for i in range(3)]
def mul(a, s): return [a[i] * s for i in range(3)]
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def cross(a, b): return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
def norm(a): return math.sqrt(dot(a, a))


def simulate(r1, r2, V, B, f, P, E, nu, rho, mu, nsteps, twist_new_normal=False, spin1=(0, 0, 0), spin2=(0, 0, 0)):
    dt = f * min(r1, r2) * math.sqrt(rho / E)
    m = [rho * 4 / 3 * math.pi * r ** 3 for r in (r1, r2)]
    I = [0.4 * m[0] * r1 ** 2, 0.4 * m[1] * r2 ** 2]
    M = m[0] + m[1]
    D = r1 + r2
    b = B * D
    sx = math.sqrt(D * D - b * b) + V * (1 - P) * dt
    x = [[-m[1] / M * sx, -m[1] / M * b, 0.0], [m[0] / M * sx, m[0] / M * b, 0.0]]
    v = [[V * m[1] / M, 0.0, 0.0], [-V * m[0] / M, 0.0, 0.0]]
    w = [list(map(float, spin1)), list(map(float, spin2))]
    # FrictPhys: k = E1 D1 E2 D2 / (E1 D1 + E2 D2), ks the same with E*nu
    kn = 2 * E * r1 * E * r2 / (E * r1 + E * r2)
    ks = 2 * E * nu * r1 * E * nu * r2 / (E * nu * r1 + E * nu * r2)
    tanphi = math.tan(math.atan(mu))
    inter = None  # dict(normal=..., fs=...) while the interaction exists
    rows = []
    for k in range(nsteps):
        F = [[0.0] * 3, [0.0] * 3]
        T = [[0.0] * 3, [0.0] * 3]
        d = sub(x[1], x[0])
        dist = norm(d)
        pen = r1 + r2 - dist
        real = 0
        if inter is None and pen < 0:
            pass  # Ig2 fast check: no geometry for a non-real interaction without overlap
        else:
            isnew = inter is None
            n = mul(d, 1.0 / dist)
            if isnew:
                inter = {'normal': n, 'fs': [0.0] * 3}
                orth = [0.0] * 3
                twist = [0.0] * 3
            else:
                nold = inter['normal']
                orth = cross(nold, n)
                nref = n if twist_new_normal else nold
                ang = dt * 0.5 * dot(nref, add(w[0], w[1]))
                twist = mul(nref, ang)
            inter['normal'] = n
            # shear increment, avoidGranularRatcheting=True (YADE default)
            alpha = (r1 + r2) / (r1 + r2 - pen)
            rv = add(sub(mul(sub(v[1], v[0]), alpha), cross(w[1], mul(n, r2))), mul(cross(w[0], mul(n, r1)), -1.0))
            rv = sub(rv, mul(n, dot(n, rv)))
            sinc = mul(rv, dt)
            if pen < 0:  # Law2: erase, no force
                inter = None
            else:
                real = 1
                fn = mul(n, kn * max(pen, 0.0))
                fs = inter['fs']
                fs = sub(fs, cross(fs, orth))  # ScGeom::rotate (first order)
                fs = sub(fs, cross(fs, twist))
                fs = sub(fs, mul(sinc, ks))
                maxfs2 = dot(fn, fn) * tanphi ** 2
                if dot(fs, fs) > maxfs2:
                    fs = mul(fs, math.sqrt(maxfs2) / norm(fs))
                inter['fs'] = fs
                force = sub(mul(fn, -1.0), fs)  # force on body 1
                F[0] = force
                F[1] = mul(force, -1.0)
                T[0] = mul(cross(n, force), r1 - 0.5 * pen)
                T[1] = mul(cross(n, force), r2 - 0.5 * pen)
        for i in range(2):  # NewtonIntegrator, leapfrog, spheres
            v[i] = add(v[i], mul(F[i], dt / m[i]))
            w[i] = add(w[i], mul(T[i], dt / I[i]))
            x[i] = add(x[i], mul(v[i], dt))
        rows.append((k, real, x[0] + v[0] + w[0] + x[1] + v[1] + w[1]))
    return rows


def main():
    p = argparse.ArgumentParser()
    p.add_argument('trace')
    p.add_argument('--radius-um', type=float, default=15.0)
    p.add_argument('--radius2-um', type=float, default=None)
    p.add_argument('--relative-speed', type=float, default=3.0)
    p.add_argument('--impact-parameter', type=float, default=0.0)
    p.add_argument('--timestep-factor', type=float, default=1.0)
    p.add_argument('--onset-phase', type=float, default=0.5)
    p.add_argument('--young', type=float, default=208e9)
    p.add_argument('--poisson', type=float, default=0.294)
    p.add_argument('--density', type=float, default=8170.0)
    p.add_argument('--friction', type=float, default=0.3)
    p.add_argument('--spin1', default='0,0,0')
    p.add_argument('--spin2', default='0,0,0')
    a = p.parse_args()
    with open(a.trace) as fh:
        tr = list(csv.DictReader(fh))
    r1 = a.radius_um * 1e-6
    r2 = (a.radius2_um if a.radius2_um is not None else a.radius_um) * 1e-6
    keys = []
    for g in (1, 2):
        keys += ['%s%d' % (q, g) for q in ('x', 'y', 'z', 'vx', 'vy', 'vz', 'wx', 'wy', 'wz')]
    for variant in (True, False):
        rows = simulate(r1, r2, a.relative_speed, a.impact_parameter, a.timestep_factor, a.onset_phase, a.young,
                        a.poisson, a.density, a.friction, len(tr), twist_new_normal=variant,
                        spin1=a.spin1.split(','), spin2=a.spin2.split(','))
        worst = {'pos': 0.0, 'vel': 0.0, 'spin': 0.0}
        scale = {'pos': r1 + r2, 'vel': a.relative_speed, 'spin': a.relative_speed / min(r1, r2)}
        real_mismatch = 0
        for row, t in zip(rows, tr):
            yv = [float(t[k]) for k in keys]
            if int(float(t['real'])) != row[1]:
                real_mismatch += 1
            for j, (u, q) in enumerate(zip(row[2], yv)):
                kind = ('pos', 'vel', 'spin')[(j % 9) // 3]
                worst[kind] = max(worst[kind], abs(u - q) / scale[kind])
        print('twist about %s normal: max rel diff pos %.2e vel %.2e spin %.2e; real-flag mismatches %d' %
              ('new' if variant else 'old', worst['pos'], worst['vel'], worst['spin'], real_mismatch))


main()
