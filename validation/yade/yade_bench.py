# -*- coding: utf-8 -*-
"""YADE speed benchmark: wall time per step and per grain-step for N grains in flight.

    yade -n -x yade_bench.py [--grains 1000,10000] [--steps 2000] [--radius-um 15]
                             [--layout box|column] [--write-inflow DIR] [--threads-note]

For each N, N non-overlapping grains are put at random in the layout region
(box: the whole 20 mm domain, 0.5..19.5 mm deep; column: a cylinder of radius
1 mm about the axis, 0.5..19.5 mm deep), all moving at --speed m/s along +z
tilted by up to --dispersion-deg at random, with gravity.  Then --steps steps
are run twice:
  engine: O.run(steps, True) with only the model's engines (pure YADE cost);
  oracle: the same, driven like stream.py (Python loop of O.step(), DomainLimiter,
          contact check after each step) - what stream.py pays per step.
Grains hardly move (steps*dt*speed is a few tens of um), so N stays constant.

--write-inflow DIR writes DIR/bench_N.csv in the inflow format (all time_s = 0),
so dedstream can time exactly the same state.  Last stdout line: JSON list.
"""
import sys
import os
import json
import math
import time
import random
import argparse

from yade import O
from yade.utils import sphere
from yade.wrapper import (FrictMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, InteractionLoop,
                          Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys,
                          Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator, DomainLimiter)
from yade.minieigenHP import Vector3


def parse(argv):
    p = argparse.ArgumentParser(prog='yade -n -x yade_bench.py', description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--grains', default='1000,10000')
    p.add_argument('--steps', type=int, default=2000)
    p.add_argument('--radius-um', type=float, default=15.0)
    p.add_argument('--speed', type=float, default=9.43)
    p.add_argument('--dispersion-deg', type=float, default=5.0)
    p.add_argument('--layout', choices=['box', 'column'], default='box')
    p.add_argument('--seed', type=int, default=1)
    p.add_argument('--young', type=float, default=208e9)
    p.add_argument('--poisson', type=float, default=0.294)
    p.add_argument('--density', type=float, default=8170.0)
    p.add_argument('--friction', type=float, default=0.3)
    p.add_argument('--timestep-factor', type=float, default=1.0)
    p.add_argument('--verlet-factor', type=float, default=0.5)
    p.add_argument('--write-inflow', default=None)
    p.add_argument('--skip-oracle', action='store_true')
    return p.parse_args([x for x in argv if x != '--'])


def place(n, r, layout, rnd):
    """n non-overlapping centres (hash grid of cell 2r)."""
    cell = 2 * r
    grid = {}
    pts = []
    tries = 0
    while len(pts) < n:
        tries += 1
        if tries > 200 * n + 1000:
            raise SystemExit('cannot place %d grains' % n)
        if layout == 'box':
            x = rnd.uniform(-9.9e-3, 9.9e-3)
            y = rnd.uniform(-9.9e-3, 9.9e-3)
        else:
            rr = 1e-3 * math.sqrt(rnd.random())
            al = 2 * math.pi * rnd.random()
            x, y = rr * math.cos(al), rr * math.sin(al)
        z = rnd.uniform(0.5e-3, 19.5e-3)
        c = (int(math.floor(x / cell)), int(math.floor(y / cell)), int(math.floor(z / cell)))
        ok = True
        for i in (-1, 0, 1):
            for j in (-1, 0, 1):
                for k in (-1, 0, 1):
                    for q in grid.get((c[0] + i, c[1] + j, c[2] + k), ()):
                        if (q[0] - x) ** 2 + (q[1] - y) ** 2 + (q[2] - z) ** 2 < (2 * r) ** 2 * 1.0001:
                            ok = False
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if not ok:
                break
        if ok:
            grid.setdefault(c, []).append((x, y, z))
            pts.append((x, y, z))
    return pts


def setup(a, pts, vels, r, with_limiter):
    O.reset()
    mat = FrictMat(young=a.young, poisson=a.poisson, density=a.density, frictionAngle=math.atan(a.friction))
    O.materials.append(mat)
    dt = a.timestep_factor * r * math.sqrt(a.density / a.young)
    for p, v in zip(pts, vels):
        b = sphere(Vector3(*p), r, material=mat)
        O.bodies.append(b)
        b.state.vel = Vector3(v[0], v[1], v[2] - 0.5 * 9.81 * dt)
    eng = []
    lim = None
    if with_limiter:
        lim = DomainLimiter(lo=(-1e-2, -1e-2, -5e-4), hi=(1e-2, 1e-2, 2e-2), iterPeriod=1, initRun=True)
        eng.append(lim)
    eng += [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=a.verlet_factor * r),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack()]),
        NewtonIntegrator(damping=0.0, gravity=(0, 0, 9.81)),
    ]
    O.engines = eng
    O.dt = dt
    return dt, lim


def main():
    a = parse(sys.argv[1:])
    r = a.radius_um * 1e-6
    out = []
    for n in [int(s) for s in a.grains.split(',') if s.strip()]:
        rnd = random.Random(a.seed)
        pts = place(n, r, a.layout, rnd)
        vels = []
        for _ in range(n):
            psi = math.radians(a.dispersion_deg) * rnd.random()
            ph = 2 * math.pi * rnd.random()
            vels.append((a.speed * math.sin(psi) * math.cos(ph), a.speed * math.sin(psi) * math.sin(ph),
                         a.speed * math.cos(psi)))
        if a.write_inflow:
            os.makedirs(a.write_inflow, exist_ok=True)
            with open(os.path.join(a.write_inflow, 'bench_%d.csv' % n), 'w') as fh:
                fh.write('grain,time_s,outlet,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,radius_m\n')
                for i, (p, v) in enumerate(zip(pts, vels)):
                    fh.write('%d,0,0,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n' % (i, p[0], p[1], p[2], v[0], v[1],
                                                                                     v[2], r))
        res = {'grains': n, 'steps': a.steps, 'radius_m': r, 'layout': a.layout}
        # engine-only
        dt, _ = setup(a, pts, vels, r, False)
        O.step()  # first step: initial sort of the collider, not timed
        t0 = time.time()
        O.run(a.steps, True)
        w = time.time() - t0
        res.update({'dt': dt, 'engine_wall_s': w, 'engine_s_per_step': w / a.steps,
                    'engine_s_per_grain_step': w / a.steps / n, 'real_interactions_end': O.interactions.countReal()})
        if not a.skip_oracle:
            dt, lim = setup(a, pts, vels, r, True)
            O.step()
            countReal = O.interactions.countReal
            step = O.step
            t0 = time.time()
            seen = 0
            for _ in range(a.steps):
                step()
                if countReal():
                    seen += len(O.interactions.all(True))
            w = time.time() - t0
            res.update({'oracle_wall_s': w, 'oracle_s_per_step': w / a.steps,
                        'oracle_s_per_grain_step': w / a.steps / n, 'real_interaction_steps': seen})
        sys.stderr.write('N=%d: engine %.3g s/step %.3g s/grain-step%s\n' %
                         (n, res['engine_s_per_step'], res['engine_s_per_grain_step'],
                          '' if a.skip_oracle else '; oracle loop %.3g s/step %.3g s/grain-step' %
                          (res['oracle_s_per_step'], res['oracle_s_per_grain_step'])))
        out.append(res)
    sys.stdout.write(json.dumps(out) + '\n')


main()
