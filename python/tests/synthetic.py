"""Synthetic result directories in the layout the C++ program writes (tests only).

The collided fractions are the paper's stated values with known deviations, so
that the report's counts are known in advance (see default_fractions).
"""

import csv
import functools
import json
import math
import os

import numpy as np

# The reference files as shipped: the constructed fractions below are the paper's stated values.
REFERENCE_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                             "data", "paper_reference")
with open(os.path.join(REFERENCE_DIR, "paper_values.csv"), encoding="utf-8") as _f:
    PAPER_VALUES = _f.read()
with open(os.path.join(REFERENCE_DIR, "paper_rebound.csv"), encoding="utf-8") as _f:
    PAPER_REBOUND = _f.read()

DISPERSIONS = ("none", "medium", "strong")
DISPERSION_DEG = {"none": 0.0, "medium": 5.0, "strong": 10.0}
# Not the physical 2.357... m/s per L/min: the figures must show what campaign.json says.
SPEED_PER_FLUX = 1.23
POINT_SECONDS = 1.5
CAMPAIGN_SECONDS = 12.5
META_SECONDS = 123.4
REBOUND_MEANS = {"none": 15.2 + 2.9, "medium": 13.8, "strong": 20.0}   # strong fails

FLUX, RADIUS, RATE = "process.carrier_gas_l_min", "powder.radius_um", "process.deposition_rate_g_min"
SPEED, DISP = "process.speed_model", "process.dispersion"


def base_case(**overrides):
    """A complete case as campaign.json / summary.json write it (nested sections)."""
    case = {"domain": {"depth_mm": 20, "half_width_mm": 10, "standoffs_mm": [13, 20]},
            "nozzle": {"inclination_deg": 19.25, "outlet_diameter_mm": 1.5, "outlets": 4, "preset": "coax12v5",
                       "radial_offset_mm": 4.54},
            "powder": {"grains": 10000, "radius_um": 15},
            "process": {"carrier_gas_l_min": 4, "deposition_rate_g_min": 50, "dispersion": "medium",
                        "insertion": "regular", "speed_model": "size-independent"},
            "run": {"engine": "fast", "seed": 1, "timestep_factor": 1}}
    for key, value in overrides.items():
        section, name = key.split(".")
        case[section][name] = value
    return case


@functools.lru_cache(maxsize=None)
def paper_table():
    """{(fig, panel value, radius, rate, standoff): value} from PAPER_VALUES (le rows -> 0 per rate)."""
    table = {}
    for line in PAPER_VALUES.splitlines():
        if line.startswith("#") or not line.strip():
            continue
        f, flux, speed, disp, r, m, s, v, note = line.split(",")
        keys = {"fig4": float(flux), "fig5": speed, "fig6": disp}
        figs = {"fig4": f.startswith("fig4"), "fig5": f.startswith("fig5") or f == "fig4b",
                "fig6": f.startswith("fig6") or f == "fig4b"}
        rates = [x for x in range(10, 55, 5) if x <= float(m)] if note == "le" else [float(m)]
        for fig, yes in figs.items():
            if yes:
                for rate in rates:
                    table[(fig, keys[fig], float(r), float(rate), float(s))] = 0.0 if note == "le" else float(v)
    return table


def default_fractions(fig, panel, r, m, s):
    """The constructed case: the paper's values, with known deviations."""
    v = paper_table().get((fig, panel, r, m, s))
    if v is None:
        v = 0.0 if r >= 75 and m <= 10 else 0.3 * (20.0 / r) * (m / 50.0) * (s / 20.0)
    if fig == "fig4" and panel == 2.0 and s == 13.0:
        v += 0.3                       # 4 failures: every fig4a value at 13 mm
    if fig == "fig4" and panel == 8.0 and r == 75.0 and m == 10.0 and s == 13.0:
        v = 0.06                       # 1 failure: fig4d 'zero up to 15 g/min' at 13 mm
    if fig == "fig6" and panel == "strong" and r == 15.0 and m == 50.0 and s == 20.0:
        v = 0.59                       # passes: 0.09 <= 20 % of 0.50
    return min(max(v, 0.0), 1.0)


PANEL_KEY = {"fig4": FLUX, "fig5": SPEED, "fig6": DISP}
PANELS = {"fig4": [2, 4, 6, 8], "fig5": ["size-independent", "size-dependent"], "fig6": list(DISPERSIONS)}
FIXED = {"fig4": {DISP: "medium", SPEED: "size-independent"}, "fig5": {FLUX: 4, DISP: "medium"},
         "fig6": {FLUX: 4, SPEED: "size-independent"}}


def _text(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    return f"{v:g}" if isinstance(v, (int, float)) else v


def write_campaign(root, name, axes, base, row, grains=10000, bad_row=None, title=None):
    """DIR/name/results.csv and campaign.json; row(values) -> (f13, f20, contacts, mean_rebound)."""
    d = os.path.join(root, name)
    os.makedirs(d, exist_ok=True)
    keys = list(axes)
    combos = [[]]
    for k in keys:
        combos = [c + [v] for c in combos for v in axes[k]]
    entries = []
    with open(os.path.join(d, "results.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys + ["grains", "seed", "contacts", "mean_rebound_deg", "fraction_13mm", "fraction_20mm",
                           "stderr_13mm", "stderr_20mm"])
        for i, combo in enumerate(combos):
            values = dict(zip(keys, combo))
            f13, f20, contacts, mean = row(values)
            se = [math.sqrt(2 * x * (1 - x) / grains) for x in (f13, f20)]
            cells = [_text(v) for v in combo] + [grains, 1000 + i, contacts, "" if mean is None else mean,
                                                 repr(f13), repr(f20), repr(se[0]), repr(se[1])]
            if bad_row == i:
                cells[len(keys) + 4] = "abc"
            w.writerow(cells)
            case = {**{f"{s}.{k}": v for s, t in base.items() for k, v in t.items()}, **values}
            entries.append({"values": values, "grain_speed_m_s": SPEED_PER_FLUX * float(case[FLUX]),
                            "dispersion_deg": DISPERSION_DEG.get(case[DISP], case[DISP]),
                            "wall_seconds": POINT_SECONDS, "id": f"{i:016x}"})
    desc = {"name": name, "title": title or f"synthetic {name}", "axes": axes, "base": base, "points": entries,
            "timing": {"elapsed_seconds": CAMPAIGN_SECONDS, "computed": len(entries), "reused": 0,
                       "run_seconds": POINT_SECONDS * len(entries)}}
    with open(os.path.join(d, "campaign.json"), "w") as f:
        json.dump(desc, f, indent=1)
    return d


def figure_campaign(root, fig, radii, rates, fractions=default_fractions, bad=False):
    def row(values):
        p = values[PANEL_KEY[fig]]
        p = float(p) if fig == "fig4" else p
        f13, f20 = (fractions(fig, p, float(values[RADIUS]), float(values[RATE]), s) for s in (13.0, 20.0))
        contacts = int(round(f20 * 10000 / 2))
        return f13, f20, contacts, None if contacts == 0 else 14.0
    axes = {PANEL_KEY[fig]: PANELS[fig], RADIUS: list(radii), RATE: list(rates)}
    base = base_case(**{k: v for k, v in FIXED[fig].items()})
    return write_campaign(root, fig, axes, base, row, bad_row=1 if bad else None)


def stream_samples(rng, disp_deg, n):
    """Grain centres of four straight streams from the outlets, slice |y| <= 0.4 mm [mm]."""
    R, theta = 4.54, math.radians(19.25)
    xs, zs = [], []
    while len(xs) < n:
        k = rng.integers(4)
        phi = math.pi / 2 * k
        a = np.array([-math.sin(theta) * math.cos(phi), -math.sin(theta) * math.sin(phi), math.cos(theta)])
        p0 = np.array([R * math.cos(phi), R * math.sin(phi), 0.0])
        u = np.cross(a, [0, 0, 1.0]) if abs(a[2]) < 0.999 else np.array([1.0, 0, 0])
        u /= np.linalg.norm(u)
        v = np.cross(a, u)
        rr, tt = 0.735 * math.sqrt(rng.random()), 2 * math.pi * rng.random()
        p = p0 + rr * (math.cos(tt) * u + math.sin(tt) * v)
        psi, az = math.radians(disp_deg) * rng.random(), 2 * math.pi * rng.random()
        d = math.cos(psi) * a + math.sin(psi) * (math.cos(az) * u + math.sin(az) * v)
        q = p + rng.random() * 25.0 * d
        if abs(q[1]) <= 0.4 and 0 <= q[2] <= 20 and abs(q[0]) <= 10:
            xs.append(q[0])
            zs.append(q[2])
    return np.array(xs), np.array(zs)


CONTACT_HEADER = ("grain_i,grain_j,onset_time_s,x_m,y_m,z_m,end_time_s,duration_s,rebound_i_deg,rebound_j_deg,"
                  "{v}max_overlap_m,steps,sliding,ended_by_exit\n")


def velocity_header(new_names):
    cols = [f"{c}_{g}_{w}" + ("_m_s" if new_names else "") for w in ("before", "after") for g in "ij"
            for c in ("vx", "vy", "vz")]
    return "".join(c + "," for c in cols)


def write_contacts(d, rng, ang, new_names, first_ended_by_exit=False):
    """contacts.csv with one contact per pair of rebound angles, onset points about (0, 0, 13 mm)."""
    vel = ",".join(["1.0"] * 12) + ","
    with open(os.path.join(d, "contacts.csv"), "w") as f:
        f.write(CONTACT_HEADER.format(v=velocity_header(new_names)))
        for i in range(ang.size // 2):
            cx, cy, cz = rng.normal(0, 0.6), rng.normal(0, 0.6), rng.normal(13, 1.2)
            f.write(f"{2 * i},{2 * i + 1},{1e-3 * i},{cx * 1e-3},{cy * 1e-3},{cz * 1e-3},"
                    f"{1e-3 * i + 1e-8},1e-8,{ang[2 * i]!r},{ang[2 * i + 1]!r},{vel}1e-9,5,0,"
                    f"{int(first_ended_by_exit and i == 0)}\n")


def write_run(d, disp, rng, mean, nsamples=400, ncontacts=150, new_names=False, samples=True):
    """A run directory like reproduce's fig7_8/<disp>: summary.json, contacts.csv, samples.csv."""
    os.makedirs(d, exist_ok=True)
    if samples:
        x, z = stream_samples(rng, DISPERSION_DEG[disp], nsamples)
        with open(os.path.join(d, "samples.csv"), "w") as f:
            f.write("x_m,z_m\n")
            for a, b in zip(x, z):
                f.write(f"{a * 1e-3!r},{b * 1e-3!r}\n")
    ang = rng.gamma(2.0, 6.0, size=2 * ncontacts)
    ang = np.abs(ang - ang.mean() + mean)
    ang += mean - ang.mean()
    write_contacts(d, rng, ang, new_names, first_ended_by_exit=True)
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"grains": 10000, "seed": 1, "mean_rebound_deg": float(ang.mean()),
                   "collided_fraction": {"13": 0.4, "20": 0.66}, "contacts": ncontacts,
                   "grain_speed_m_s": SPEED_PER_FLUX * 4,
                   "case": base_case(**{DISP: disp})}, f)
    return ang


def write_run_set(root, dispersions, rng, nsamples=400):
    base = os.path.join(root, "fig7_8")
    os.makedirs(base, exist_ok=True)
    for disp in dispersions:
        write_run(os.path.join(base, disp), disp, rng, REBOUND_MEANS[disp], nsamples)
    desc = {"name": "fig7_8", "title": "synthetic runs", "axes": {DISP: list(dispersions)},
            "base": base_case(), "points": [{"values": {DISP: d}, "grain_speed_m_s": SPEED_PER_FLUX * 4,
                                             "dispersion_deg": DISPERSION_DEG[d], "wall_seconds": POINT_SECONDS,
                                             "dir": d} for d in dispersions],
            "timing": {"elapsed_seconds": 3.0, "computed": len(dispersions), "reused": 0,
                       "run_seconds": POINT_SECONDS * len(dispersions)},
            "density_slice_half_width_mm": 0.4}
    with open(os.path.join(base, "campaign.json"), "w") as f:
        json.dump(desc, f)


def convergence_campaign(root):
    fs = [1.0, 0.5, 0.25]

    def row(values):
        f20 = {"none": 0.75, "medium": 0.59, "strong": 0.45}[values[DISP]]
        return f20 * 0.6, f20, 8000, 15.0 + 0.1 * fs.index(values["run.timestep_factor"])
    return write_campaign(root, "fig8_convergence", {DISP: list(DISPERSIONS), "run.timestep_factor": fs,
                                                     "run.seed": [1]},
                          base_case(**{FLUX: 4, RATE: 50, RADIUS: 15}), row)


def sensitivity_campaign(root):
    def row(values):
        bump = 0.02 if values["process.insertion"] == "poisson" else 0.0
        bump += 0.01 if values["run.timestep_factor"] == 0.25 else 0.0
        return 0.1 + bump, 0.2 + bump, 1000, 15.0
    return write_campaign(root, "sensitivity", {"process.insertion": ["regular", "poisson"],
                                                "run.timestep_factor": [1.0, 0.25], FLUX: [2, 8], RADIUS: [15, 75],
                                                RATE: [10, 50]}, base_case(), row)


def write_reference(d):
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "paper_values.csv"), "w") as f:
        f.write(PAPER_VALUES)
    with open(os.path.join(d, "paper_rebound.csv"), "w") as f:
        f.write(PAPER_REBOUND)
    return d


def make_reproduce(root, radii=(15, 75), rates=(10, 50), with_fig5=True, dispersions=DISPERSIONS,
                   nsamples=400, bad_fig6=False, extra_campaigns=True):
    """A reproduce directory; returns the reference directory written beside it."""
    os.makedirs(root, exist_ok=True)
    with open(os.path.join(root, "meta.json"), "w") as f:
        json.dump({"grains": 10000, "seed": 1, "engine": "fast", "insertion": "regular",
                   "timestep_factor": 1.0, "wall_seconds": META_SECONDS, "dedstream_version": "0.0-test"}, f)
    figure_campaign(root, "fig4", radii, rates)
    if with_fig5:
        figure_campaign(root, "fig5", radii, rates)
    figure_campaign(root, "fig6", radii, rates, bad=bad_fig6)
    if dispersions:
        write_run_set(root, dispersions, np.random.default_rng(7), nsamples)
    if extra_campaigns:
        convergence_campaign(root)
        sensitivity_campaign(root)
    return write_reference(os.path.join(os.path.dirname(root), "_reference"))


def make_plain_sweep(root, rows=None):
    """A plain `dedstream sweep` directory: results.csv and points/, no campaign.json."""
    os.makedirs(os.path.join(root, "points"), exist_ok=True)
    axes = {FLUX: [2, 8], RADIUS: [15, 45, 75], RATE: [20, 50]}
    keys = list(axes)
    combos = [[]]
    for k in keys:
        combos = [c + [v] for c in combos for v in axes[k]]
    with open(os.path.join(root, "results.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys + ["grains", "seed", "contacts", "mean_rebound_deg", "fraction_13mm", "fraction_20mm",
                           "stderr_13mm", "stderr_20mm"])
        for i, combo in enumerate(combos):
            flux, r, m = combo
            f20 = 0.3 * (20.0 / r) * (m / 50.0) * (4.0 / flux)
            w.writerow(combo + [60, 7 + i, 3, 12.0, f20 * 0.6, f20, 0.01, 0.01])
            with open(os.path.join(root, "points", f"{i:016x}.json"), "w") as pf:
                json.dump({"point": {k: _text(v) for k, v in zip(keys, combo)}, "results_revision": 3,
                           "summary": {"grain_speed_m_s": SPEED_PER_FLUX * flux, "wall_seconds": 0.25,
                                       "case": base_case(**{FLUX: flux, RADIUS: r, RATE: m,
                                                            "powder.grains": 60})}}, pf)
    return axes


# ---- the work plane: runs with crossings, and reproduce's two studies ----------------------

GRAIN_MASS_KG = 1.1550065390922871e-10     # a 15 um Inconel 718 grain, as crossings.csv writes it
INSERTION_RATE = 7.2e6                     # grains per second (summary insertion_rate_per_s)
SPOT_SIGMA_MM = {13.0: 0.5, 20.0: 1.5}     # the synthetic spot: a round Gaussian per plane
CROSSING_HEADER = "grain,standoff_m,time_s,x_m,y_m,vx_m_s,vy_m_s,vz_m_s,radius_m,mass_kg,contacts_before\n"


def plane_summary(sigma_mm, grains, crossing, centroid=(0.0, 0.0)):
    """A work_plane entry with the closed-form values of a round Gaussian spot (not measured)."""
    d = 4.0 * sigma_mm
    values = {"mass_fraction": crossing / grains, "centroid_mm": list(centroid), "d4sigma_mm": 1.05 * d, "d86_mm": d,
              "gauss_1e2_mm": d, "peak_flux_kg_m2_s": 100.0 / sigma_mm ** 2, "mean_flux_kg_m2_s": 40.0 / sigma_mm ** 2,
              "catchment": {"0.5": 0.1, "1": 0.3, "2": 0.7, "3": 0.9}}
    se = {"mass_fraction": 0.0, "centroid_mm": [0.01, 0.01], "d4sigma_mm": 0.01, "d86_mm": 0.02, "gauss_1e2_mm": 0.05,
          "peak_flux_kg_m2_s": 1.0, "mean_flux_kg_m2_s": 0.5, "catchment": {"0.5": 0.002, "1": 0.004, "2": 0.004,
                                                                             "3": 0.002}}
    return {"grains_crossing": crossing, "grains_measured": grains, **values, "standard_error": se}


def caustic_summary(waist_z=12.5, waist_d=2.0):
    z = [0.25 * k for k in range(1, 81)]
    return {"z_mm": z, "d4sigma_mm": [waist_d * 1.1 + 0.6 * abs(x - waist_z) for x in z],
            "d86_mm": [waist_d + 0.5 * abs(x - waist_z) for x in z], "waist_z_mm": waist_z, "waist_d86_mm": waist_d}


def write_workplane_run(d, rng, grains=600, crossings=True, contacts=True, enabled=True, paired=False,
                        caustic=True, lost=0.1):
    """A `dedstream run --out` directory with the work plane: summary.json, crossings.csv, profiles.csv,
    contacts.csv. A share `lost` of the grains never crosses the 20 mm plane (grains measured > crossing)."""
    os.makedirs(d, exist_ok=True)
    planes, rows, profile_rows = {}, [], []
    for s, sigma in SPOT_SIGMA_MM.items():
        n = grains if s == 13.0 else int(round(grains * (1 - lost)))
        x, y = rng.normal(0.0, sigma, n), rng.normal(0.0, sigma, n)
        for g in range(n):
            rows.append(f"{g},{s * 1e-3!r},{1e-3 + g * 1e-7!r},{x[g] * 1e-3!r},{y[g] * 1e-3!r},0.1,0.2,9.4,1.5e-05,"
                        f"{GRAIN_MASS_KG!r},{int(g % 3 == 0)}\n")
        planes[f"{s:g}"] = plane_summary(sigma, grains, n)
        seconds = grains / INSERTION_RATE
        r = np.hypot(x, y)
        for k in range(int(np.ceil(1.5 * 4 * sigma / 0.05))):
            a, b = 0.05 * k, 0.05 * (k + 1)
            m = int(np.sum((r >= a) & (r < b)))
            flux = m * GRAIN_MASS_KG / (math.pi * (b * b - a * a) * 1e-6) / seconds
            profile_rows.append(f"{s * 1e-3!r},{a * 1e-3!r},{b * 1e-3!r},{flux!r},{m}\n")
    if crossings:
        with open(os.path.join(d, "crossings.csv"), "w") as f:
            f.write(CROSSING_HEADER + "".join(rows))
        with open(os.path.join(d, "profiles.csv"), "w") as f:
            f.write("standoff_m,r_inner_m,r_outer_m,flux_kg_m2_s,grains\n" + "".join(profile_rows))
    ncontacts = 120 if enabled else 0
    ang = rng.gamma(2.0, 7.0, size=2 * ncontacts).clip(0, 180)
    if contacts:
        write_contacts(d, rng, ang, True)
    outputs = (["contacts"] if contacts else []) + (["crossings"] if crossings else [])
    case = base_case()
    case["contact"] = {"enabled": enabled}
    case["observe"] = {"outputs": outputs, "collision_effect": paired, "caustic_step_mm": 0.25 if caustic else 0}
    summary = {"grains": grains, "seed": 1, "collided_fraction": {"13": 0.3, "20": 0.5}, "contacts": ncontacts,
               "mean_rebound_deg": float(ang.mean()) if ang.size else None, "grain_speed_m_s": 9.43,
               "insertion_rate_per_s": INSERTION_RATE, "work_plane": planes,
               "caustic": caustic_summary() if caustic else caustic_summary() | {"z_mm": [], "d86_mm": [],
                                                                                "d4sigma_mm": []},
               "case": case}
    if paired:
        summary["collision_effect"] = {"without_contacts": {"caustic": caustic_summary(12.0, 2.3)}}
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f)
    return summary


def write_study(root, name, axes, summary, base=None):
    """A study campaign of a reproduce directory: results.csv, campaign.json and points/<id>.json whose
    summaries come from summary(values)."""
    def row(values):
        s = summary(values)
        return s["collided_fraction"]["13"], s["collided_fraction"]["20"], 10, 14.0
    d = write_campaign(root, name, axes, base or base_case(), row,
                       grains=int(axes.get("powder.grains", [2000])[0]))
    with open(os.path.join(d, "campaign.json")) as f:
        desc = json.load(f)
    os.makedirs(os.path.join(d, "points"), exist_ok=True)
    for e in desc["points"]:
        with open(os.path.join(d, "points", f"{e['id']}.json"), "w") as f:
            json.dump({"point": {k: _text(v) for k, v in e["values"].items()}, "summary": summary(e["values"])}, f)
    return d


# The workplane study's constructed changes: (flux, radius, rate, stand-off) -> (delta d86, its SE,
# delta eta(1 mm), its SE); every other point changes by +0.001 +- 0.01 (within noise).
WORKPLANE_AXES = {FLUX: [2, 4], RADIUS: [15, 75], RATE: [10, 50]}
WORKPLANE_CHANGES = {(2, 15, 50, 20): (-0.4, 0.05, 0.03, 0.004), (4, 15, 50, 20): (-0.2, 0.04, 0.02, 0.004),
                     (2, 15, 10, 20): (-0.05, 0.02, 0.009, 0.004),   # 2.5 SE and 2.25 SE: neither hatched nor beyond
                     (2, 75, 10, 13): (0.0, 0.0, 0.0, 0.0)}          # no collision: identical runs


def workplane_summary(values):
    out = {}
    for s in (13, 20):
        d86, e86, eta, eeta = WORKPLANE_CHANGES.get((values[FLUX], values[RADIUS], values[RATE], s),
                                                    (0.001, 0.01, 0.001, 0.01))
        out[str(s)] = {"d86_mm": d86, "catchment": {"0.5": 0.0, "1": eta, "2": 0.0, "3": 0.0},
                       "standard_error": {"d86_mm": e86, "catchment": {"0.5": 0.0, "1": eeta, "2": 0.0, "3": 0.0}}}
    return {"collided_fraction": {"13": 0.2, "20": 0.4}, "standard_error": {"13": 0.01, "20": 0.01},
            "collision_effect": {"work_plane": out}}


BATCH_AXES = {FLUX: [2, 4], "powder.grains": [1000, 10000, 100000]}
# (flux, G) -> batch fraction at 13 and 20 mm; steady state only in the 100 000-grain runs.
BATCH_FRACTIONS = {(2, 1000): (0.50, 0.70), (2, 10000): (0.61, 0.82), (2, 100000): (0.62, 0.84),
                   (4, 1000): (0.37, 0.52), (4, 10000): (0.40, 0.60), (4, 100000): (0.404, 0.61)}
STEADY = {2: (0.623, 0.842, 0.004, 0.003, 32408), 4: (0.405, 0.6103, 0.0027, 0.0027, 66068)}


def batch_summary(values):
    flux, g = values[FLUX], values["powder.grains"]
    f13, f20 = BATCH_FRACTIONS[(flux, g)]
    se = {k: math.sqrt(2 * f * (1 - f) / g) for k, f in (("13", f13), ("20", f20))}
    if g == 100000:
        s13, s20, e13, e20, n = STEADY[flux]
        steady = {"grains": n, "collided_fraction": {"13": s13, "20": s20}, "standard_error": {"13": e13, "20": e20}}
    else:
        steady = {"grains": 0, "collided_fraction": {"13": None, "20": None}, "standard_error": {"13": None, "20": None}}
    return {"collided_fraction": {"13": f13, "20": f20}, "standard_error": se, "steady_state": steady}


def make_studies(root):
    """workplane/, batch_size/ and models/ in a reproduce directory."""
    write_study(root, "workplane", WORKPLANE_AXES, workplane_summary)
    write_study(root, "batch_size", BATCH_AXES, batch_summary)
    write_models_study(root)


# The models study: variants (name, compared with, contact.model, contact.restitution,
# powder.size_distribution, powder.radius_um, nozzle.preset), as campaign.json's "variants" holds them.
MODEL_KEYS = ("contact.model", "contact.restitution", "powder.size_distribution", "powder.radius_um",
              "nozzle.preset")
MODEL_VARIANTS = (("paper", "", "cundall_strack", 1, "mono", 15, "coax12v5"),
                  ("cundall_strack_e0.9", "paper", "cundall_strack", 0.9, "mono", 15, "coax12v5"),
                  ("hertz_mindlin_e0.7", "paper", "hertz_mindlin", 0.7, "mono", 15, "coax12v5"),
                  ("mono_d50", "paper", "cundall_strack", 1, "mono", 16, "coax12v5"),
                  ("lognormal", "mono_d50", "cundall_strack", 1, "lognormal", 16, "coax12v5"),
                  ("annular", "paper", "cundall_strack", 1, "mono", 15, "annular_example"))
MODEL_FLUXES = (4, 2)
MODEL_GRAINS = 10000
# The paper's model's values: f13, f20, rebound +- SE, d86 13/20 +- SE, eta 13/20 +- SE.
MODEL_PAPER = {"f13": 0.40, "f20": 0.60, "rebound": (14.0, 0.3), "d86_13": (2.0, 0.02), "d86_20": (3.0, 0.03),
               "eta_13": (0.30, 0.005), "eta_20": (0.20, 0.005)}
# (variant, flux) -> the values that differ from the paper's model's.
MODEL_CHANGED = {("hertz_mindlin_e0.7", 4): {"f13": 0.36},       # -0.04 +- 0.0097: -4.1 SE
                 ("hertz_mindlin_e0.7", 2): {"f20": 0.65},       # +0.05 +- 0.0097: +5.1 SE
                 ("cundall_strack_e0.9", 4): {"f13": 0.39},      # -0.01: -1.0 SE, within noise
                 ("mono_d50", 4): {"rebound": (14.5, 0.3)},      # +0.5 +- 0.42 against the paper: within noise
                 ("mono_d50", 2): {"rebound": (14.5, 0.3)},
                 ("lognormal", 4): {"rebound": (18.0, 0.4)},     # +3.5 +- 0.5 against mono_d50: +7.0 SE
                 ("lognormal", 2): {"rebound": (14.5, 0.4)},     # 0 against mono_d50 (+0.5 against the paper)
                 ("annular", 4): {"d86_13": (1.5, 0.02)}}        # -0.5 +- 0.028: beyond


def model_summary(variant, flux):
    v = {**MODEL_PAPER, **MODEL_CHANGED.get((variant, flux), {})}
    se = {k: math.sqrt(2 * v[k] * (1 - v[k]) / MODEL_GRAINS) for k in ("f13", "f20")}

    def plane(s):
        d86, e86 = v[f"d86_{s}"]
        eta, eeta = v[f"eta_{s}"]
        return {"d86_mm": d86, "catchment": {"0.5": 0.1, "1": eta, "2": 0.9},
                "standard_error": {"d86_mm": e86, "catchment": {"0.5": 0.01, "1": eeta, "2": 0.01}}}
    return {"collided_fraction": {"13": v["f13"], "20": v["f20"]}, "standard_error": {"13": se["f13"], "20": se["f20"]},
            "mean_rebound_deg": v["rebound"][0], "rebound_standard_error_deg": v["rebound"][1],
            "work_plane": {"13": plane(13), "20": plane(20)}, "grain_speed_m_s": 9.43, "wall_seconds": 0.5}


def write_models_study(root):
    """models/ of a reproduce directory: every flux under every variant (not a cartesian grid), with
    campaign.json's variants, results.csv and points/<id>.json."""
    d = os.path.join(root, "models")
    os.makedirs(os.path.join(d, "points"), exist_ok=True)
    keys = [FLUX, *MODEL_KEYS]
    axes = {FLUX: list(MODEL_FLUXES)}
    for k, key in enumerate(MODEL_KEYS):
        axes[key] = list(dict.fromkeys(v[2 + k] for v in MODEL_VARIANTS))
    entries = []
    with open(os.path.join(d, "results.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys + ["grains", "seed", "contacts", "mean_rebound_deg", "fraction_13mm", "fraction_20mm",
                           "stderr_13mm", "stderr_20mm"])
        for i, (flux, v) in enumerate((flux, v) for flux in MODEL_FLUXES for v in MODEL_VARIANTS):
            s = model_summary(v[0], flux)
            values = {FLUX: flux, **dict(zip(MODEL_KEYS, v[2:]))}
            w.writerow([_text(x) for x in values.values()] +
                       [MODEL_GRAINS, 77 + MODEL_FLUXES.index(flux), 900, s["mean_rebound_deg"],
                        repr(s["collided_fraction"]["13"]), repr(s["collided_fraction"]["20"]),
                        repr(s["standard_error"]["13"]), repr(s["standard_error"]["20"])])
            pid = f"{0xabc000 + i:016x}"
            entries.append({"values": values, "grain_speed_m_s": 9.43, "dispersion_deg": 5.0,
                            "wall_seconds": 0.5, "variant": v[0], "id": pid})
            with open(os.path.join(d, "points", f"{pid}.json"), "w") as p:
                json.dump({"point": {k: _text(x) for k, x in values.items()}, "summary": s}, p)
    desc = {"name": "models", "title": "synthetic models", "axes": axes, "base": base_case(),
            "points": entries, "timing": {"elapsed_seconds": 3.0, "computed": len(entries), "reused": 0,
                                          "run_seconds": 0.5 * len(entries)},
            "variants": [{"name": v[0], "compare_with": v[1], "values": dict(zip(MODEL_KEYS, v[2:]))}
                         for v in MODEL_VARIANTS]}
    with open(os.path.join(d, "campaign.json"), "w") as f:
        json.dump(desc, f, indent=1)
    return d


# --------------------------------------------------------------------------------------
# The laser study: feed rate x power x contacts, the summary's laser section
# --------------------------------------------------------------------------------------

LASER_AXES = {RATE: [10, 30, 50], "laser.power_w": [500, 1000, 2000], "contact.enabled": [True, False]}
LASER_TAU_PER_RATE = 0.0098     # at 13 mm, contacts off; contacts on: x 1.03
LASER_TAU_PER_RATE_20 = 0.022
LASER_MELTED = {500: 0.001, 1000: 0.1, 2000: 0.22}


def laser_summary(values, errors=True):
    """A laser study point's summary; errors=False: without the standard errors (before results revision 9)."""
    rate, power, contacts = float(values[RATE]), float(values["laser.power_w"]), values["contact.enabled"]
    on = contacts is True or contacts == "true"
    tau = LASER_TAU_PER_RATE * rate * (1.03 if on else 1.0)
    melted = LASER_MELTED[int(power)] - 0.0005 * rate + (0.004 if on else 0.0)
    temps = {"mean": 400.0, "p10": 293.0, "p50": 300 + 0.05 * power - 0.1 * rate,
             "p90": 600 + 1.2 * power - 5 * rate + (3 if on else 0)}
    laser = {"power_w": power, "profile": "gaussian", "pixel_mm": 0.05,
             "attenuation": {"13": 1 - math.exp(-tau), "20": 1 - math.exp(-LASER_TAU_PER_RATE_20 * rate)},
             "power_at_plane_w": {"13": power * math.exp(-tau), "20": power * math.exp(-0.022 * rate)},
             "energy_balance": -1e-6 * rate,
             "grain_temperature_k": {"13": temps, "20": {**temps, "p50": temps["p50"] + 100}},
             "melted_mass_fraction": {"13": melted, "20": melted + 0.03}}
    if errors:   # results revision 9 on: the jackknife's standard errors
        se = {"mean": 2.0, "p10": 0.0, "p50": 3.0 + 0.001 * power, "p90": 9.0}
        laser.update({"jackknife_groups": 10,
                      "attenuation_standard_error": {"13": 0.002 + 1e-4 * rate, "20": None},
                      "grain_temperature_standard_error_k": {"13": se, "20": se},
                      "melted_mass_fraction_standard_error": {"13": 0.003, "20": 0.004}})
    return {"collided_fraction": {"13": 0.4, "20": 0.6}, "standard_error": {"13": 0.01, "20": 0.01},
            "laser": laser, "grain_speed_m_s": 9.43, "wall_seconds": 0.5}


def write_laser_study(root):
    """laser/ of a reproduce directory (the grid of rates, powers and contacts on / off)."""
    return write_study(root, "laser", LASER_AXES, laser_summary, base=base_case(**{"powder.grains": 2000}))


# --------------------------------------------------------------------------------------
# The gas study: run directories with crossings.csv and contacts.csv, campaign.json labels
# --------------------------------------------------------------------------------------

GAS_GRAINS = 40
GAS_POINTS = ("fig78_medium", "fig4_2lmin_75um")
GAS_SEEDS = {"fig78_medium": 11, "fig4_2lmin_75um": 12}
GAS_MASS = 1.2e-10


def gas_radius_m(grain, gas):
    """Where a grain crosses both planes (on the x axis): jets focus the stream to half the radius."""
    return (0.05 + 0.05 * grain) * 1e-3 * (0.5 if gas == "jets" else 1.0)


def gas_contacts(gas, wall):
    """(grain_i, grain_j, z_m, rebound_i, rebound_j, wall_rebounded_count) of a run."""
    rows = [(0, 1, 5e-3, 10.0, 20.0, 0), (2, 3, 15e-3 if not wall else 12e-3, 30.0, 40.0, 0)]
    if not wall:
        rows.append((38, 39, -0.04e-3, 10.0, 10.0, 0))    # above the outlets' plane: in no collided fraction
    if gas == "jets":
        rows.append((4, 5, 10e-3, 5.0, 5.0, 0))
    if wall:
        rows += [(6, 7, 12.5e-3, 50.0, 70.0, 1), (8, 9, 11.5e-3, 60.0, 80.0 if gas == "none" else 40.0, 2)]
    return rows


def gas_collided(gas, standoff_mm):
    """The grains with a contact at 0 <= z <= s (the collided fraction's count) of a run without the wall."""
    return sorted({x for c in gas_contacts(gas, False) if 0 <= c[2] <= standoff_mm * 1e-3 for x in c[:2]})


def gas_measures(x_mm, grains_measured):
    """A summary's measure set (value and standard error) of equal grains crossing at x_mm on the x axis: what the
    library writes in work_plane."s" and its .collided / .never_collided parts (written here by hand)."""
    x = np.asarray(x_mm, dtype=float)
    n = x.size
    cx = float(x.mean())
    r = np.sort(np.abs(x - cx))
    d86 = 2 * float(r[math.ceil(0.865 * n * (1 - 1e-9)) - 1])
    eta = float(np.sum(np.abs(x) <= 0.5)) / grains_measured
    return {"grains_crossing": n, "grains_measured": grains_measured, "mass_fraction": n / grains_measured,
            "centroid_mm": [cx, 0.0], "d86_mm": d86, "catchment": {"0.5": 0.0, "1": eta},
            "standard_error": {"mass_fraction": 0.0,
                               "centroid_mm": [float(x.std(ddof=1) / math.sqrt(n)), 0.001],
                               "d86_mm": d86 / (2 * math.sqrt(n)),
                               "catchment": {"0.5": 0.0, "1": math.sqrt(eta * (1 - eta) / grains_measured)}}}


def gas_work_plane(gas):
    out = {}
    x = np.array([gas_radius_m(g, gas) * 1e3 for g in range(GAS_GRAINS)])
    for s in (13, 20):
        collided = np.zeros(GAS_GRAINS, dtype=bool)
        collided[gas_collided(gas, s)] = True
        plane = gas_measures(x, GAS_GRAINS)
        plane["collided"] = gas_measures(x[collided], int(collided.sum()))
        plane["never_collided"] = gas_measures(x[~collided], int((~collided).sum()))
        out[str(s)] = plane
    return out


def _gas_summary(point, gas, wall, contacts):
    g = GAS_GRAINS
    f13 = len({x for c in contacts if 0 <= c[2] <= 13e-3 for x in c[:2]}) / g
    f20 = len({x for c in contacts if 0 <= c[2] <= 20e-3 for x in c[:2]}) / g
    angles = np.array([a for c in contacts for a in c[3:5]])
    s = {"grains": g, "seed": GAS_SEEDS[point], "wall_seconds": 2.0 if gas == "jets" else 0.5,
         "collided_fraction": {"13": f13, "20": f20},
         "standard_error": {"13": math.sqrt(2 * f13 * (1 - f13) / g), "20": math.sqrt(2 * f20 * (1 - f20) / g)},
         "contacts": len(contacts), "mean_rebound_deg": float(angles.mean()),
         "rebound_standard_error_deg": float(angles.std(ddof=1) / math.sqrt(len(contacts))),
         "case": {**base_case(**{"powder.grains": g, "run.seed": GAS_SEEDS[point]}),
                  "gas": {"model": gas}, "substrate": {"standoff_mm": 13 if wall else 0}}}
    if not wall:
        s["work_plane"] = gas_work_plane(gas)
    if wall:
        caught = 0.30 if gas == "none" else 0.45
        s["substrate"] = {"standoff_mm": 13, "behaviour": "rebound", "landed_mass_fraction": 0.05,
                          "caught_mass_fraction": caught, "rebounded_mass_fraction": 1 - caught - 0.05,
                          "rebounded_contacts": {"count": sum(c[5] > 0 for c in contacts)}}
    return s


def write_gas_run(d, point, gas, wall):
    os.makedirs(d, exist_ok=True)
    contacts = gas_contacts(gas, wall)
    with open(os.path.join(d, "contacts.csv"), "w") as f:
        f.write("grain_i,grain_j,onset_time_s,x_m,y_m,z_m,rebound_i_deg,rebound_j_deg"
                + (",wall_rebounded_count\n" if wall else "\n"))
        for i, j, z, a, b, w in contacts:
            f.write(f"{i},{j},0.001,0,0,{z!r},{a},{b}" + (f",{w}\n" if wall else "\n"))
    with open(os.path.join(d, "crossings.csv"), "w") as f:
        f.write("grain,standoff_m,time_s,x_m,y_m,vx_m_s,vy_m_s,vz_m_s,radius_m,mass_kg,contacts_before\n")
        for s in () if wall else (0.013, 0.02):     # the planes at and behind the wall see no grain
            for g in range(GAS_GRAINS):
                f.write(f"{g},{s},0.001,{gas_radius_m(g, gas)!r},0,0,0,9,1.5e-05,{GAS_MASS},0\n")
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(_gas_summary(point, gas, wall, contacts), f)


def write_gas_study(root, seeds=None, split=True):
    """gas/ of a reproduce directory: two points, each with gas none and jets, open and with the wall
    (split=False: the open runs' summaries without work_plane's collided / never_collided parts)."""
    seeds = seeds or GAS_SEEDS
    base = os.path.join(root, "gas")
    entries = []
    for point in GAS_POINTS:
        for gas in ("none", "jets"):
            for wall in (False, True):
                name = f"{point}.gas_{gas}.{'wall13' if wall else 'open'}"
                write_gas_run(os.path.join(base, name), point, gas, wall)
                if not split and not wall:
                    p = os.path.join(base, name, "summary.json")
                    with open(p) as f:
                        s = json.load(f)
                    for plane in s["work_plane"].values():
                        del plane["collided"], plane["never_collided"]
                    with open(p, "w") as f:
                        json.dump(s, f)
                if seeds[point] != GAS_SEEDS[point] and gas == "jets":
                    p = os.path.join(base, name, "summary.json")
                    with open(p) as f:
                        s = json.load(f)
                    s["seed"] = seeds[point]
                    with open(p, "w") as f:
                        json.dump(s, f)
                entries.append({"values": {"gas.model": gas, "substrate.standoff_mm": 13 if wall else 0},
                                "dir": name, "point": point, "gas": gas, "substrate": "wall13" if wall else "open",
                                "wall_seconds": 1.0})
    base_case_ = base_case(**{"powder.grains": GAS_GRAINS})
    base_case_["substrate"] = {"restitution": 0.5, "friction": 0.3, "melt_pool_diameter_mm": 1.0}
    base_case_["gas"] = {"species": "argon", "drag": "schiller_naumann"}
    with open(os.path.join(base, "campaign.json"), "w") as f:
        json.dump({"name": "gas", "title": "gas", "axes": {"gas.model": ["none", "jets"],
                                                           "substrate.standoff_mm": [0, 13]},
                   "base": base_case_, "points": entries}, f)
    return base


# --------------------------------------------------------------------------------------
# A sweep whose results.csv carries the spot (d86_mm@13, d86_mm_se@13, ..., waist_z_mm)
# --------------------------------------------------------------------------------------

SPOT_AXES = {FLUX: [2, 4, 6, 8], RADIUS: [15, 75]}
SPOT_MEASURES = ("mass_fraction", "centroid_x_mm", "d86_mm", "eta_1mm")


def spot_value(name, flux, r, s):
    """(value, SE) of a measure of the synthetic spot sweep: d86 grows with depth and radius, falls with flux."""
    if name == "d86_mm":
        return 1.0 + 0.1 * s + 0.01 * r - 0.05 * flux, 0.02 + 0.002 * flux
    if name == "eta_1mm":
        return 0.4 - 0.01 * s + 0.005 * flux, 0.01
    if name == "mass_fraction":
        return 1.0, 0.0
    return 0.001 * flux, 0.01


def make_spot_sweep(root, missing=((8, 75, "d86_mm", 20),)):
    """A plain sweep (results.csv and points/) with every work-plane column the library writes for a measure
    set at 13 and 20 mm, the waist, and an empty cell for each of `missing` (flux, radius, measure, stand-off)."""
    os.makedirs(os.path.join(root, "points"), exist_ok=True)
    keys = list(SPOT_AXES)
    spot = [f"{m}{se}@{s}" for s in (13, 20) for m in SPOT_MEASURES for se in ("", "_se")]
    with open(os.path.join(root, "results.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys + ["grains", "seed", "seed_hex", "contacts", "mean_rebound_deg", "fraction_13mm",
                           "fraction_20mm", "stderr_13mm", "stderr_20mm"] + spot + ["waist_z_mm", "waist_d86_mm"])
        i = 0
        for flux in SPOT_AXES[FLUX]:
            for r in SPOT_AXES[RADIUS]:
                cells = []
                for s in (13, 20):
                    for m in SPOT_MEASURES:
                        v, e = spot_value(m, flux, r, s)
                        if (flux, r, m, s) in missing:
                            cells += ["", ""]
                        else:
                            cells += [repr(v), repr(e)]
                w.writerow([flux, r, 1000, 7 + i, f"0x{7 + i:016x}", 30, 14.0, 0.3, 0.5, 0.01, 0.012] + cells
                           + [repr(12.0 + 0.1 * flux), repr(2.0 - 0.05 * flux)])
                with open(os.path.join(root, "points", f"{i:016x}.json"), "w") as pf:
                    json.dump({"point": {FLUX: _text(flux), RADIUS: _text(r)}, "results_revision": 4,
                               "summary": {"grain_speed_m_s": SPEED_PER_FLUX * flux, "wall_seconds": 0.25,
                                           "case": base_case(**{FLUX: flux, RADIUS: r, "powder.grains": 1000})}},
                              pf)
                i += 1
    return SPOT_AXES


# --------------------------------------------------------------------------------------
# A run with a work piece: 316L, lognormal, the outlets' jets, a rebounding wall at 13 mm
# --------------------------------------------------------------------------------------

WALL_GRAINS = 400
WALL_CASE = {"powder.material": "316l", "powder.density_kg_m3": 8000, "powder.size_distribution": "lognormal",
             "powder.d10_um": 53, "powder.d50_um": 72, "powder.d90_um": 98, "powder.d_min_um": 0,
             "powder.d_max_um": 0, "process.carrier_gas_l_min": 6, "process.deposition_rate_g_min": 12,
             "gas.model": "jets", "gas.drag": "schiller_naumann", "gas.species": "argon", "gas.shield_l_min": 0,
             "substrate.standoff_mm": 13, "substrate.behaviour": "rebound", "substrate.restitution": 0.5,
             "substrate.friction": 0.3, "substrate.melt_pool_diameter_mm": 1.0}


def wall_case(**overrides):
    case = base_case()
    for k, v in {**WALL_CASE, **overrides}.items():
        section, name = k.split(".")
        case.setdefault(section, {})[name] = v
    case["contact"] = {"enabled": True, "model": "cundall_strack", "restitution": 1}
    return case


def write_wall_run(d, rng, grains=WALL_GRAINS, **overrides):
    """A `dedstream run --out` directory of a run with a work piece: summary.json (no grain crosses the planes
    at and behind the wall), contacts.csv with wall_rebounded_count, substrate.csv, an empty crossings.csv."""
    os.makedirs(d, exist_ok=True)
    case = wall_case(**overrides)
    wall = float(case["substrate"]["standoff_mm"])
    n = grains // 2
    z = np.concatenate([rng.uniform(2.0, wall, n // 3), rng.uniform(0.7 * wall, wall, n - n // 3)])
    count = np.where(np.arange(n) < n // 3, 0, rng.integers(1, 3, n))
    ang = rng.gamma(2.0, 20.0, size=2 * n).clip(0, 180)
    with open(os.path.join(d, "contacts.csv"), "w") as f:
        f.write(CONTACT_HEADER.format(v=velocity_header(True)).rstrip("\n") + ",wall_rebounded_count\n")
        for k in range(n):
            row = [2 * k, 2 * k + 1, 1e-3, float(rng.normal(0.0, 6e-4)), float(rng.normal(0.0, 6e-4)), z[k] * 1e-3,
                   1.1e-3, 1e-6, ang[2 * k], ang[2 * k + 1]]
            row += [1.0] * 12 + [1e-8, 5, 0, 0, int(count[k])]
            f.write(",".join(repr(float(v)) if isinstance(v, float) else str(v) for v in row) + "\n")
    edges = [wall * k / 20 for k in range(21)]
    hist = np.histogram(z[count > 0], bins=edges)[0]
    radius_m = rng.uniform(26e-6, 49e-6, grains)
    impact_r = np.abs(rng.normal(0.0, 0.8, grains)) * 1e-3
    outcome = ["rebounded"] * grains
    for g in range(0, grains, 10):
        outcome[g] = "caught" if impact_r[g] < 0.5e-3 else "landed"
    with open(os.path.join(d, "substrate.csv"), "w") as f:
        f.write("grain,impact,onset_time_s,end_time_s,x_m,y_m,vn_in_m_s,vt_in_m_s,vn_out_m_s,vt_out_m_s,radius_m,"
                "max_overlap_m,steps,sliding,outcome\n")
        for g in range(grains):
            f.write(f"{g},1,1e-3,1e-3,{impact_r[g]!r},0,13,4,6,2,{radius_m[g]!r},1e-8,7,1,{outcome[g]}\n")
            if outcome[g] == "rebounded" and g % 3 == 0:
                f.write(f"{g},2,2e-3,2e-3,{impact_r[g] * 2!r},0,3,1,1,0.5,{radius_m[g]!r},1e-8,7,1,rebounded\n")
    with open(os.path.join(d, "crossings.csv"), "w") as f:
        f.write(CROSSING_HEADER)
    with open(os.path.join(d, "profiles.csv"), "w") as f:
        f.write("standoff_m,r_inner_m,r_outer_m,flux_kg_m2_s,grains\n")
    mass = radius_m ** 3
    frac = {o: float(mass[[x == o for x in outcome]].sum() / mass.sum()) for o in ("landed", "caught", "rebounded")}
    empty = {"grains_crossing": 0, "grains_measured": grains, "mass_fraction": 0.0, "centroid_mm": [None, None],
             "d86_mm": None, "d4sigma_mm": None, "gauss_1e2_mm": None, "catchment": {"1": 0.0}, "standard_error": {}}
    caustic = caustic_summary(12.25, 2.9)
    caustic["d86_mm"] = [v if zz < wall else None for zz, v in zip(caustic["z_mm"], caustic["d86_mm"])]
    caustic["d4sigma_mm"] = [v if zz < wall else None for zz, v in zip(caustic["z_mm"], caustic["d4sigma_mm"])]
    summary = {"grains": grains, "seed": 1, "collided_fraction": {"13": 0.5, "20": 0.5}, "contacts": n,
               "mean_rebound_deg": float(ang.mean()), "rebound_standard_error_deg": 0.5, "grain_speed_m_s": 14.15,
               "insertion_rate_per_s": 1.6e5, "work_plane": {"13": dict(empty), "20": dict(empty)},
               "caustic": caustic,
               "substrate": {"standoff_mm": wall, "behaviour": "rebound", "impacts": len(outcome),
                             "landed_grains": outcome.count("landed"), "caught_grains": outcome.count("caught"),
                             "rebounded_grains": outcome.count("rebounded"),
                             "landed_mass_fraction": frac["landed"], "caught_mass_fraction": frac["caught"],
                             "rebounded_mass_fraction": frac["rebounded"],
                             "rebounded_fraction": outcome.count("rebounded") / grains,
                             "rebounded_contacts": {"count": int((count > 0).sum()),
                                                    "z_mean_mm": float(z[count > 0].mean()),
                                                    "z_p50_mm": float(np.median(z[count > 0])),
                                                    "z_histogram_edges_mm": edges,
                                                    "z_histogram_counts": [int(x) for x in hist]}},
               "case": case}
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f)
    return summary
