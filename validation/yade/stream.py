# -*- coding: utf-8 -*-
"""YADE oracle: replay a dedstream inflow file and record every contact.

Run (headless):

    yade -n -x stream.py --inflow inflow.csv --out DIR [options]

All arguments after the script name belong to this script (a "--" is ignored).

Inflow CSV header:
    grain,time_s,outlet,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,radius_m
(position and velocity of each grain at the instant time_s it enters).

Conventions (shared with the C++ engine):
  * z points down, gravity (0,0,+g), g = 9.81 by default.
  * dt = f * r_min * sqrt(rho/E), r_min over the inflow file; step k has time t_k = k dt.
  * Step k, in this order:
      1. (Python, between steps) every grain with time_s in (t_{k-1}, t_k] (step 0:
         time_s <= 0) is inserted at x + v tau + g tau^2/2 with velocity
         v + g (tau - dt/2), tau = t_k - time_s (YADE's velocity is the leapfrog
         half-step velocity: free flight is then an exact parabola);
      2. DomainLimiter removes every grain whose centre is outside
         |x|<=hw, |y|<=hw, -margin<=z<=depth (positions x_k, i.e. after step k-1);
      3. ForceResetter, InsertionSortCollider, InteractionLoop;
      4. NewtonIntegrator(damping=0, gravity=(0,0,g));
      5. (Python, after O.step()) contact bookkeeping for step k.
  * A contact starts at the step k_on at which a real interaction (positive
    penetration) first exists; its time is t_{k_on} = k_on dt and its location the
    ScGeom contactPoint at that step (computed from the positions x_{k_on}).  It
    ends at the step k_end at which the interaction is no longer real (YADE erases
    it in the first step whose penetration is negative, so k_end - k_on = number of
    steps with positive penetration).
  * Velocity "before" = the grain's velocity at step k_on before Newton, i.e. the
    half-step velocity v(t_{k_on} - dt/2), untouched by this contact's force;
    velocity "after" = the velocity at step k_end before Newton, v(t_{k_end} - dt/2),
    which holds the whole contact impulse.  Both are recovered after O.step() as
    v - dt (F/m + g) with F = O.forces.f(id) of that step.  Rebound angle = the
    angle between the two.
  * A contact still open when one grain is removed, or at the end of the run, has
    no rebound angle (empty in contacts.csv, excluded from the mean).

Outputs: DIR/contacts.csv, DIR/contacts_detail.csv, DIR/summary.json.
"""
import sys
import os
import json
import math
import time
import argparse

import yade.config
from yade import O
from yade.utils import sphere
from yade.wrapper import (FrictMat, ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, InteractionLoop,
                          Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys,
                          Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator, DomainLimiter)
from yade.minieigenHP import Vector3


def parse(argv):
    p = argparse.ArgumentParser(prog='yade -n -x stream.py', description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--inflow', required=True)
    p.add_argument('--out', required=True)
    p.add_argument('--young', type=float, default=208e9)
    p.add_argument('--poisson', type=float, default=0.294)
    p.add_argument('--density', type=float, default=8170.0)
    p.add_argument('--friction', type=float, default=0.3)
    p.add_argument('--timestep-factor', type=float, default=1.0)
    p.add_argument('--half-width-mm', type=float, default=10.0)
    p.add_argument('--depth-mm', type=float, default=20.0)
    p.add_argument('--margin-mm', type=float, default=0.5)
    p.add_argument('--standoffs-mm', default='13,20')
    p.add_argument('--gravity', type=float, default=9.81, help='g along +z [m/s^2] (9.81; 0 for tests)')
    p.add_argument('--verlet-factor', type=float, default=0.5,
                   help='collider verletDist = factor * r_min (0.5, as YADE\'s default -0.5)')
    p.add_argument('--max-steps', type=int, default=0, help='stop after this many steps (0: no cap)')
    p.add_argument('--chunk', type=int, default=200000, help='steps per O.run() chunk (progress report)')
    p.add_argument('--timing', action='store_true', help='enable YADE engine timing and report it')
    p.add_argument('--zero-spin-after-contact', action='store_true',
                   help='diagnostic, NOT the model: set a grain\'s angular velocity to 0 when its last open contact '
                        'ends (what dedstream\'s fast engine does when it hands the grain back to free flight)')
    p.add_argument('--quiet', action='store_true')
    return p.parse_args([x for x in argv if x != '--'])


def read_inflow(path):
    rows = []
    with open(path) as fh:
        hdr = fh.readline().strip().split(',')
        want = ['grain', 'time_s', 'outlet', 'x_m', 'y_m', 'z_m', 'vx_m_s', 'vy_m_s', 'vz_m_s', 'radius_m']
        if hdr[:len(want)] != want:
            raise SystemExit('unexpected inflow header: %s' % hdr)
        for line in fh:
            line = line.strip()
            if not line:
                continue
            c = line.split(',')
            rows.append((int(c[0]), float(c[1]), int(c[2]), float(c[3]), float(c[4]), float(c[5]), float(c[6]),
                         float(c[7]), float(c[8]), float(c[9])))
    rows.sort(key=lambda r: (r[1], r[0]))
    return rows


def time_since_touch(d, w, R, max_back):
    """s in [0, max_back] with |d - w s| = R, the later root (overlapping now, apart before)."""
    a = w.dot(w)
    b = d.dot(w)
    c = d.dot(d) - R * R
    disc = b * b - a * c
    if a <= 0.0 or disc < 0.0:
        return 0.0
    root = math.sqrt(disc)
    q = b + math.copysign(root, b)
    s1 = q / a
    s2 = c / q if q != 0.0 else s1
    return min(max(max(s1, s2), 0.0), max_back)


def ang_deg(u, v):
    nu, nv = u.norm(), v.norm()
    if nu == 0 or nv == 0:
        return float('nan')
    c = max(-1.0, min(1.0, u.dot(v) / (nu * nv)))
    return math.degrees(math.acos(c))


def main():
    a = parse(sys.argv[1:])
    inflow = read_inflow(a.inflow)
    if not inflow:
        raise SystemExit('empty inflow')
    os.makedirs(a.out, exist_ok=True)
    E, nu, rho, mu = a.young, a.poisson, a.density, a.friction
    rmin = min(r[9] for r in inflow)
    dt = a.timestep_factor * rmin * math.sqrt(rho / E)
    g = a.gravity
    hw = a.half_width_mm * 1e-3
    depth = a.depth_mm * 1e-3
    margin = a.margin_mm * 1e-3
    standoffs = [float(s) for s in a.standoffs_mm.split(',') if s.strip()]

    O.reset()
    mat = FrictMat(young=E, poisson=nu, density=rho, frictionAngle=math.atan(mu))
    O.materials.append(mat)

    zero_spin = a.zero_spin_after_contact
    grain_of = {}  # YADE body id -> inflow grain number
    born = {}  # YADE body id -> insertion step
    active = {}  # (id1,id2) -> contact record (open contacts)
    finished = []  # all contact records, in onset order
    ninflow = len(inflow)
    gvec = Vector3(0, 0, g)

    def vel_before_newton(bid):
        """velocity of body bid as it was before this step's NewtonIntegrator: v - dt (F/m + g)."""
        b = O.bodies[bid]
        return b.state.vel - (O.forces.f(bid) / b.state.mass + gvec) * dt

    def insert_due(k):
        """insert every grain with time_s <= t_k not inserted yet (i.e. in (t_{k-1}, t_k])."""
        tk = k * dt
        i = st_next[0]
        while i < ninflow and inflow[i][1] <= tk:
            gr, t0, _outl, x, y, z, vx, vy, vz, r = inflow[i]
            tau = tk - t0
            b = sphere(Vector3(x + vx * tau, y + vy * tau, z + vz * tau + 0.5 * g * tau * tau), r, material=mat)
            bid = O.bodies.append(b)
            b.state.vel = Vector3(vx, vy, vz + g * (tau - 0.5 * dt))
            grain_of[bid] = gr
            born[bid] = k
            i += 1
        st_next[0] = i
        return inflow[i][1] if i < ninflow else float('inf')

    def bookkeeping(k):
        """called after step k: open new contacts, close vanished ones."""
        cur = set()
        for I in O.interactions.all(True):
            key = (I.id1, I.id2)
            cur.add(key)
            if key in active:
                continue
            g1, g2 = grain_of[I.id1], grain_of[I.id2]
            v1, v2 = vel_before_newton(I.id1), vel_before_newton(I.id2)
            swapped = g1 > g2  # order the record by grain number
            if swapped:
                g1, g2, v1, v2 = g2, g1, v2, v1
            cp = I.geom.contactPoint
            # Interpolated onset (as dedstream reports it): the positions x_k of this step are
            # pos - vel*dt (Newton did x += v dt), the drift into x_k ran at the velocities before
            # Newton; the overlap began `back` seconds before t_k on that straight drift.
            ra, rb = O.bodies[I.id1].shape.radius, O.bodies[I.id2].shape.radius
            xa = O.bodies[I.id1].state.pos - O.bodies[I.id1].state.vel * dt
            xb = O.bodies[I.id2].state.pos - O.bodies[I.id2].state.vel * dt
            va0, vb0 = vel_before_newton(I.id1), vel_before_newton(I.id2)
            back = time_since_touch(xb - xa, vb0 - va0, ra + rb, dt)
            ta, tb = xa - va0 * back, xb - vb0 * back
            if grain_of[I.id1] < grain_of[I.id2]:
                cpi = ta + (tb - ta).normalized() * ra
            else:
                cpi = tb + (ta - tb).normalized() * rb
            rec = {
                'grain1': g1, 'grain2': g2, 'swapped': swapped,
                'onset_step': k, 'onset_time_s': k * dt,
                'x': cp[0], 'y': cp[1], 'z': cp[2],
                'penetration_onset_m': I.geom.penetrationDepth,
                'onset_time_interp_s': k * dt - back,
                'point_interp': cpi,
                'insertion_overlap': (born[I.id1] == k or born[I.id2] == k),
                'v1_before': v1, 'v2_before': v2,
                'end_step': None, 'ended_by': None,
                'v1_after': None, 'v2_after': None,
                'rebound1_deg': float('nan'), 'rebound2_deg': float('nan'),
            }
            active[key] = rec
            finished.append(rec)
        for key in [kk for kk in active if kk not in cur]:
            rec = active.pop(key)
            rec['end_step'] = k
            i1, i2 = key
            if O.bodies[i1] is not None and O.bodies[i2] is not None:
                va, vb = vel_before_newton(i1), vel_before_newton(i2)
                if rec['swapped']:
                    va, vb = vb, va
                rec['v1_after'], rec['v2_after'] = va, vb
                rec['rebound1_deg'] = ang_deg(rec['v1_before'], va)
                rec['rebound2_deg'] = ang_deg(rec['v2_before'], vb)
                rec['ended_by'] = 'separation'
                if zero_spin:
                    for bid in key:
                        if not any(bid in kk for kk in active):
                            O.bodies[bid].state.angVel = Vector3(0, 0, 0)
            else:
                rec['ended_by'] = 'removal'

    # DomainLimiter is C++ and cheap; NOTE: in YADE 2023.02a it aborts the process
    # ("PyThreadState_Get ... GIL is released") when it deletes a body during O.run();
    # it is safe with O.step() from the main thread, which is why this script drives the
    # steps itself.  PyRunner is avoided too: each call costs ~50 us.
    lim = DomainLimiter(lo=(-hw, -hw, -margin), hi=(hw, hw, depth), iterPeriod=1, initRun=True, label='lim')
    collider = InsertionSortCollider([Bo1_Sphere_Aabb()], verletDist=a.verlet_factor * rmin, label='collider')
    O.engines = [
        lim,
        ForceResetter(),
        collider,
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack()]),
        NewtonIntegrator(damping=0.0, gravity=(0, 0, g)),
    ]
    O.dt = dt
    if a.timing:
        O.timingEnabled = True

    st_next = [0]
    grain_steps = 0
    max_in_flight = 0
    next_t = inflow[0][1]
    countReal = O.interactions.countReal
    step = O.step
    t0 = time.time()
    report = a.chunk
    cap = a.max_steps if a.max_steps else None
    while True:
        k = O.iter  # the step about to run
        if next_t <= k * dt:
            next_t = insert_due(k)
        step()
        nfl = st_next[0] - lim.nDeleted  # grains in flight during step k (after its limiter ran)
        grain_steps += nfl
        if nfl > max_in_flight:
            max_in_flight = nfl
        if active or countReal():
            bookkeeping(k)
        if nfl == 0 and st_next[0] >= ninflow:
            break
        if cap is not None and O.iter >= cap:
            break
        if k + 1 >= report:
            report += a.chunk
            if not a.quiet:
                sys.stderr.write('step %d  t=%.6e s  inserted %d/%d  in flight %d  contacts %d  wall %.1f s\n' %
                                 (O.iter, O.iter * dt, st_next[0], ninflow, nfl, len(finished), time.time() - t0))
    wall = time.time() - t0
    steps = O.iter
    for rec in active.values():
        rec['ended_by'] = 'run_end'

    with open(os.path.join(a.out, 'contacts.csv'), 'w') as fh:
        fh.write('grain1,grain2,onset_time_s,x_m,y_m,z_m,rebound1_deg,rebound2_deg\n')
        for r in finished:
            fh.write('%d,%d,%.17g,%.17g,%.17g,%.17g,%s,%s\n' % (
                r['grain1'], r['grain2'], r['onset_time_s'], r['x'], r['y'], r['z'],
                '' if math.isnan(r['rebound1_deg']) else '%.17g' % r['rebound1_deg'],
                '' if math.isnan(r['rebound2_deg']) else '%.17g' % r['rebound2_deg']))

    def vs(v):
        return ['', '', ''] if v is None else ['%.17g' % c for c in v]

    with open(os.path.join(a.out, 'contacts_detail.csv'), 'w') as fh:
        fh.write('grain1,grain2,onset_step,end_step,ended_by,insertion_overlap,penetration_onset_m,'
                 'v1b_x,v1b_y,v1b_z,v2b_x,v2b_y,v2b_z,v1a_x,v1a_y,v1a_z,v2a_x,v2a_y,v2a_z,'
                 'onset_time_interp_s,xi_m,yi_m,zi_m\n')
        for r in finished:
            fh.write(','.join([str(r['grain1']), str(r['grain2']), str(r['onset_step']),
                               '' if r['end_step'] is None else str(r['end_step']), str(r['ended_by']),
                               str(int(r['insertion_overlap'])), '%.17g' % r['penetration_onset_m']] +
                              vs(r['v1_before']) + vs(r['v2_before']) + vs(r['v1_after']) + vs(r['v2_after']) +
                              ['%.17g' % r['onset_time_interp_s']] + vs(r['point_interp'])) +
                     '\n')

    frac = {}
    for s in standoffs:
        sm = s * 1e-3
        gs = set()
        for r in finished:
            if 0.0 <= r['z'] <= sm:
                gs.add(r['grain1'])
                gs.add(r['grain2'])
        frac['%g' % s] = len(gs) / float(ninflow)
    reb = [x for r in finished for x in (r['rebound1_deg'], r['rebound2_deg']) if not math.isnan(x)]
    summary = {
        'inflow': os.path.abspath(a.inflow),
        'grains': ninflow,
        'contacts': len(finished),
        'contacts_finished': sum(1 for r in finished if r['ended_by'] == 'separation'),
        'contacts_ended_by_removal': sum(1 for r in finished if r['ended_by'] == 'removal'),
        'contacts_open_at_end': sum(1 for r in finished if r['ended_by'] == 'run_end'),
        'insertion_overlaps': sum(1 for r in finished if r['insertion_overlap']),
        'collided_fraction': frac,
        'mean_rebound_deg': (sum(reb) / len(reb)) if reb else None,
        'mean_contact_steps': (sum(r['end_step'] - r['onset_step'] for r in finished if r['end_step'] is not None) /
                               max(1, sum(1 for r in finished if r['end_step'] is not None))),
        'dt': dt,
        'timestep_factor': a.timestep_factor,
        'steps': steps,
        'grains_removed': lim.nDeleted,
        'grain_steps': grain_steps,
        'max_in_flight': max_in_flight,
        'wall_seconds': wall,
        'wall_seconds_per_step': wall / max(1, steps),
        'wall_seconds_per_grain_step': wall / max(1, grain_steps),
        'collider_runs': collider.numAction,
        'verlet_dist_m': collider.verletDist,
        'gravity': g,
        'zero_spin_after_contact': zero_spin,
        'yade_version': yade.config.version,
    }
    if a.timing:
        summary['engine_seconds'] = {('%s:%s' % (type(e).__name__, e.label)): e.execTime * 1e-9 for e in O.engines}
    with open(os.path.join(a.out, 'summary.json'), 'w') as fh:
        json.dump(summary, fh, indent=1)
    sys.stdout.write(json.dumps(summary) + '\n')
    sys.stdout.flush()


main()
