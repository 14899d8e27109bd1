# -*- coding: utf-8 -*-
"""YADE speed on the state of a dedstream stream at one instant (for extrapolating long runs).

    yade -n -x stream_sample.py --inflow inflow.csv --time-s 1.39e-3[,3.5e-4,...] [--steps 2000]
        [--margin-mm 0.2773 --half-width-mm 10 --depth-mm 20] [options as stream.py]

For each time T: the grains of the inflow file that have entered by step
k0 = ceil(T/dt) are placed on their free-flight parabolas at t_k0 (as stream.py
inserts them; collisions before T are ignored), grains outside the box are
dropped, and of any overlapping pair the later one is dropped (counted in
`dropped_overlap`).  That state is then stepped --steps times twice:

  engine: O.run(steps, True) with the model's engines only (ForceResetter,
          InsertionSortCollider, InteractionLoop, NewtonIntegrator): plain YADE;
  oracle: stream.py's way: Python loop of O.step(), DomainLimiter, check of the
          real interactions after each step (no insertions: at the dense
          instants sampled they are < 0.03 per step).

The grains in flight and their spatial distribution are those of the stream,
so s/grain-step at T is what a full run pays there.  Last stdout line: JSON list.
"""
import sys
import json
import math
import time
import argparse

from yade import O
from yade.utils import sphere
from yade.wrapper import (FrictMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, InteractionLoop,
                          Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys,
                          Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator, DomainLimiter)
from yade.minieigenHP import Vector3


def parse(argv):
    p = argparse.ArgumentParser(prog='yade -n -x stream_sample.py', description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--inflow', required=True)
    p.add_argument('--time-s', required=True, help='comma-separated instants T [s]')
    p.add_argument('--steps', type=int, default=2000)
    p.add_argument('--young', type=float, default=208e9)
    p.add_argument('--poisson', type=float, default=0.294)
    p.add_argument('--density', type=float, default=8170.0)
    p.add_argument('--friction', type=float, default=0.3)
    p.add_argument('--timestep-factor', type=float, default=1.0)
    p.add_argument('--half-width-mm', type=float, default=10.0)
    p.add_argument('--depth-mm', type=float, default=20.0)
    p.add_argument('--margin-mm', type=float, default=0.5)
    p.add_argument('--gravity', type=float, default=9.81)
    p.add_argument('--verlet-factor', type=float, default=0.5)
    p.add_argument('--skip-oracle', action='store_true')
    return p.parse_args([x for x in argv if x != '--'])


def read_inflow(path):
    rows = []
    with open(path) as fh:
        fh.readline()
        for line in fh:
            c = line.strip().split(',')
            if len(c) >= 10:
                rows.append((int(c[0]), float(c[1])) + tuple(float(x) for x in c[3:10]))
    rows.sort(key=lambda r: (r[1], r[0]))
    return rows


def state_at(a, inflow, dt, k0):
    g = a.gravity
    hw, depth, margin = a.half_width_mm * 1e-3, a.depth_mm * 1e-3, a.margin_mm * 1e-3
    tk = k0 * dt
    cell = 2 * max(r[8] for r in inflow)
    grid = {}
    pts = []
    dropped_box = dropped_overlap = 0
    for gr, t0, x, y, z, vx, vy, vz, r in inflow:
        if t0 > tk:
            break
        tau = tk - t0
        p = (x + vx * tau, y + vy * tau, z + vz * tau + 0.5 * g * tau * tau)
        if not (abs(p[0]) <= hw and abs(p[1]) <= hw and -margin <= p[2] <= depth):
            dropped_box += 1
            continue
        c = tuple(int(math.floor(q / cell)) for q in p)
        hit = False
        for i in (-1, 0, 1):
            for j in (-1, 0, 1):
                for k in (-1, 0, 1):
                    for q, rq in grid.get((c[0] + i, c[1] + j, c[2] + k), ()):
                        if sum((q[m] - p[m]) ** 2 for m in range(3)) < (r + rq) ** 2:
                            hit = True
        if hit:
            dropped_overlap += 1
            continue
        grid.setdefault(c, []).append((p, r))
        pts.append((p, (vx, vy, vz + g * (tau - 0.5 * dt)), r))
    return pts, dropped_box, dropped_overlap


def setup(a, pts, dt, rmin, with_limiter):
    O.reset()
    mat = FrictMat(young=a.young, poisson=a.poisson, density=a.density, frictionAngle=math.atan(a.friction))
    O.materials.append(mat)
    for p, v, r in pts:
        b = sphere(Vector3(*p), r, material=mat)
        O.bodies.append(b)
        b.state.vel = Vector3(*v)
    eng = []
    if with_limiter:
        hw, depth, margin = a.half_width_mm * 1e-3, a.depth_mm * 1e-3, a.margin_mm * 1e-3
        eng.append(DomainLimiter(lo=(-hw, -hw, -margin), hi=(hw, hw, depth), iterPeriod=1, initRun=True))
    eng += [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=a.verlet_factor * rmin),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack()]),
        NewtonIntegrator(damping=0.0, gravity=(0, 0, a.gravity)),
    ]
    O.engines = eng
    O.dt = dt


def main():
    a = parse(sys.argv[1:])
    inflow = read_inflow(a.inflow)
    rmin = min(r[8] for r in inflow)
    dt = a.timestep_factor * rmin * math.sqrt(a.density / a.young)
    out = []
    for T in [float(s) for s in a.time_s.split(',') if s.strip()]:
        k0 = int(math.ceil(T / dt))
        pts, db, do = state_at(a, inflow, dt, k0)
        n = len(pts)
        res = {'time_s': T, 'step': k0, 'grains': n, 'dropped_outside': db, 'dropped_overlap': do, 'dt': dt,
               'steps': a.steps}
        setup(a, pts, dt, rmin, False)
        O.step()  # initial collider sort, not timed
        t0 = time.time()
        O.run(a.steps, True)
        w = time.time() - t0
        res.update({'engine_wall_s': w, 'engine_s_per_step': w / a.steps, 'engine_s_per_grain_step': w / a.steps / n,
                    'bodies_end': len([b for b in O.bodies if b is not None])})
        if not a.skip_oracle:
            setup(a, pts, dt, rmin, True)
            O.step()
            countReal = O.interactions.countReal
            step = O.step
            seen = 0
            t0 = time.time()
            for _ in range(a.steps):
                step()
                if countReal():
                    seen += len(O.interactions.all(True))
            w = time.time() - t0
            res.update({'oracle_wall_s': w, 'oracle_s_per_step': w / a.steps,
                        'oracle_s_per_grain_step': w / a.steps / n, 'real_interaction_steps': seen})
        sys.stderr.write('T=%g s: %d grains (dropped %d outside, %d overlapping): engine %.3g s/step %.3g s/grain-step%s\n'
                         % (T, n, db, do, res['engine_s_per_step'], res['engine_s_per_grain_step'],
                            '' if a.skip_oracle else '; oracle %.3g s/step %.3g s/grain-step' %
                            (res['oracle_s_per_step'], res['oracle_s_per_grain_step'])))
        out.append(res)
    sys.stdout.write(json.dumps(out) + '\n')


main()
