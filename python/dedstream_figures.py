#!/usr/bin/python3
"""Figures and the comparison report for a `dedstream reproduce` output directory.

Usage (Debian's interpreter, which has numpy, scipy and matplotlib):

    /usr/bin/python3 python/dedstream_figures.py DIR --reference REFDIR [--figures 4,5,6,7,8]

DIR is the directory written by `dedstream reproduce --out DIR`:

    DIR/meta.json
    DIR/fig4/results.csv  DIR/fig5/results.csv  DIR/fig6/results.csv
    DIR/fig7_8/{none,medium,strong}/{samples.csv,contacts.csv,summary.json}

REFDIR holds paper_values.csv and paper_rebound.csv (the values stated in the text
of Mede & Godec 2024).  Everything is written into DIR:

    fig4.png/.pdf/.csv  fig5.png/.pdf/.csv  fig6.png/.pdf/.csv
    fig7.png/.pdf  fig7_<d>_density.csv   fig8.png/.pdf/.csv   report.md

A missing directory or file is skipped with a message on stderr; the exit status
is non-zero only when some data present is malformed (status 1).
"""

import argparse
import csv
import datetime
import json
import math
import os
import re
import sys

import numpy as np

# --------------------------------------------------------------------------------------
# Constants of the paper's campaigns (SPEC.md sections 2, 4, 9)
# --------------------------------------------------------------------------------------

OUTLETS = 4
OUTLET_DIAMETER_M = 1.5e-3
RADII_UM = (15, 25, 35, 45, 55, 65, 75)
RATES_G_MIN = (10, 15, 20, 25, 30, 35, 40, 45, 50)
FLUXES_L_MIN = (2, 4, 6, 8)
SPEED_MODELS = ("size-independent", "size-dependent")
DISPERSIONS = ("none", "medium", "strong")
DISPERSION_DEG = {"none": 0.0, "medium": 5.0, "strong": 10.0}
PAPER_GRAINS = 10000          # the paper's batch size, for the paper's own standard error
SLICE_HALF_WIDTH_MM = 0.4     # the x-z slice of Fig. 7: |y| <= 0.4 mm
DOMAIN_HALF_WIDTH_MM = 10.0
DOMAIN_DEPTH_MM = 20.0
FRACTION_ABS_TOL = 0.05
FRACTION_REL_TOL = 0.20
REBOUND_REL_TOL = 0.20

KEY_FLUX = "process.carrier_gas_l_min"
KEY_RADIUS = "powder.radius_um"
KEY_RATE = "process.deposition_rate_g_min"
KEY_SPEED = "process.speed_model"
KEY_DISP = "process.dispersion"

# Fixed settings of each figure's campaign and the key its panels vary.
FIGURES = {
    "fig4": {"panel_key": KEY_FLUX, "panels": FLUXES_L_MIN,
             "fixed": {KEY_SPEED: "size-independent", KEY_DISP: "medium"}},
    "fig5": {"panel_key": KEY_SPEED, "panels": SPEED_MODELS,
             "fixed": {KEY_FLUX: 4.0, KEY_DISP: "medium"}},
    "fig6": {"panel_key": KEY_DISP, "panels": DISPERSIONS,
             "fixed": {KEY_FLUX: 4.0, KEY_SPEED: "size-independent"}},
}
CASE_KEYS = (KEY_FLUX, KEY_SPEED, KEY_DISP, KEY_RADIUS, KEY_RATE)
NUMERIC_KEYS = (KEY_FLUX, KEY_RADIUS, KEY_RATE)

FIG78_CASE = "φ_g = 4 L/min, ṁ = 50 g/min, r_p = 15 µm, size-independent speeds"

FRACTION_COLUMN = re.compile(r"^fraction_(\d+(?:\.\d+)?)mm$")


class DataError(Exception):
    """Data that is present but cannot be used (malformed)."""


def note(msg):
    print("dedstream_figures: " + msg, file=sys.stderr)


# --------------------------------------------------------------------------------------
# Small helpers
# --------------------------------------------------------------------------------------

def gas_speed_m_s(flux_l_min):
    """Carrier gas speed at the outlets, v_g = phi_g / (N pi d^2 / 4)."""
    return flux_l_min * 1e-3 / 60.0 / (OUTLETS * math.pi * OUTLET_DIAMETER_M ** 2 / 4.0)


def fmt_num(x, digits=3):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "—"
    return f"{x:.{digits}f}"


def fmt_g(x):
    return f"{x:g}"


def thousands(n):
    return f"{int(n):,}".replace(",", "\u2009")


def norm_value(key, value):
    """Case-key value as used in lookups: numbers as rounded floats, strings stripped."""
    if key in NUMERIC_KEYS:
        return round(float(value), 6)
    if key == KEY_DISP:
        v = str(value).strip().strip('"').strip("'")
        try:  # a half-angle in degrees names the preset when it matches one
            deg = float(v)
        except ValueError:
            return v
        for name, d in DISPERSION_DEG.items():
            if abs(d - deg) < 1e-9:
                return name
        return fmt_g(deg)
    return str(value).strip().strip('"').strip("'")


def parse_float(text, what, allow_empty=False):
    s = "" if text is None else str(text).strip()
    if s == "" or s.lower() in ("nan", "null", "none"):
        if allow_empty:
            return float("nan")
        raise DataError(f"{what}: empty value")
    try:
        return float(s)
    except ValueError:
        raise DataError(f"{what}: not a number: {s!r}") from None


def read_json(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise DataError(f"{path}: malformed JSON ({e})") from None



def visible_len(word):
    """Approximate printed length of a word that may hold mathtext ($...$)."""
    w = re.sub(r"\\(varphi|psi|dot|phi)", "x", word)
    w = re.sub(r"[${}]", "", w)
    w = re.sub(r"_(\w+)", lambda m: m.group(1)[: max(1, len(m.group(1)) * 2 // 3)], w)
    return len(w)


def wrap_note(text, width=110):
    """Greedy wrap on printed length; ' = ' is kept together (no break beside '=')."""
    words = text.replace(" = ", "\u00a0=\u00a0").split(" ")
    lines, cur, n = [], [], 0
    for w in words:
        k = visible_len(w)
        if cur and n + 1 + k > width:
            lines.append(" ".join(cur))
            cur, n = [w], k
        else:
            n = n + (1 if cur else 0) + k
            cur.append(w)
    if cur:
        lines.append(" ".join(cur))
    return "\n".join(lines)


def letters(n):
    return "abcdefghijklmnopqrstuvwxyz"[:n]


# --------------------------------------------------------------------------------------
# Reading the campaign results
# --------------------------------------------------------------------------------------

def read_results(path, fig):
    """Rows of DIR/<fig>/results.csv as dicts: case keys (normalised), standoffs, etc."""
    spec = FIGURES[fig]
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        header = reader.fieldnames or []
        header = [h.strip() for h in header]
        reader.fieldnames = header
        needed = [KEY_RADIUS, KEY_RATE, spec["panel_key"]]
        missing = [k for k in needed if k not in header]
        if missing:
            raise DataError(f"{path}: missing column(s) {', '.join(missing)}")
        standoffs = []
        for h in header:
            m = FRACTION_COLUMN.match(h)
            if m:
                standoffs.append((float(m.group(1)), m.group(1)))
        if not standoffs:
            raise DataError(f"{path}: no fraction_<s>mm column")
        standoffs.sort()
        rows = []
        for lineno, raw in enumerate(reader, start=2):
            if raw is None or all((v is None or str(v).strip() == "") for v in raw.values()):
                continue
            where = f"{path}:{lineno}"
            case = dict(spec["fixed"])
            for k in CASE_KEYS:
                if k in raw and raw[k] is not None and str(raw[k]).strip() != "":
                    case[k] = raw[k]
            try:
                case = {k: norm_value(k, v) for k, v in case.items()}
            except ValueError:
                raise DataError(f"{where}: bad grid-key value") from None
            grains = parse_float(raw.get("grains"), f"{where} grains", allow_empty=True)
            seed = raw.get("seed")
            row = {"case": case, "grains": grains,
                   "seed": None if seed is None or str(seed).strip() == "" else str(seed).strip(),
                   "contacts": parse_float(raw.get("contacts"), f"{where} contacts", allow_empty=True),
                   "wall_seconds": parse_float(raw.get("wall_seconds"), f"{where} wall_seconds",
                                               allow_empty=True),
                   "mean_rebound_deg": parse_float(raw.get("mean_rebound_deg"),
                                                   f"{where} mean_rebound_deg", allow_empty=True),
                   "fraction": {}, "stderr": {}}
            for s, label in standoffs:
                fr = parse_float(raw.get(f"fraction_{label}mm"), f"{where} fraction_{label}mm")
                if not (-1e-9 <= fr <= 1 + 1e-9):
                    raise DataError(f"{where}: fraction_{label}mm = {fr} outside [0, 1]")
                se = parse_float(raw.get(f"stderr_{label}mm"), f"{where} stderr_{label}mm",
                                 allow_empty=True)
                if not math.isfinite(se) and math.isfinite(grains) and grains > 0:
                    se = math.sqrt(2.0 * fr * (1.0 - fr) / grains)
                row["fraction"][s] = fr
                row["stderr"][s] = se
            rows.append(row)
    return rows


def case_tuple(case):
    return tuple(case.get(k) for k in CASE_KEYS)


def aggregate(rows, source):
    """One point per case; repeated rows of one case (e.g. several seeds) are pooled."""
    points = {}
    for r in rows:
        points.setdefault(case_tuple(r["case"]), []).append(r)
    out = {}
    for key, group in points.items():
        if len(group) == 1:
            p = dict(group[0])
        else:
            note(f"{source}: {len(group)} rows for one point {key}; pooled (grain-weighted mean)")
            g = np.array([r["grains"] if math.isfinite(r["grains"]) else 1.0 for r in group])
            p = {"case": group[0]["case"], "grains": float(g.sum()),
                 "seed": ",".join(str(r["seed"]) for r in group),
                 "contacts": float(np.nansum([r["contacts"] for r in group])),
                 "wall_seconds": float(np.nansum([r["wall_seconds"] for r in group])),
                 "mean_rebound_deg": float("nan"), "fraction": {}, "stderr": {}}
            for s in group[0]["fraction"]:
                fr = np.array([r["fraction"][s] for r in group])
                se = np.array([r["stderr"][s] for r in group])
                p["fraction"][s] = float((g * fr).sum() / g.sum())
                p["stderr"][s] = float(math.sqrt(((g * se) ** 2).sum()) / g.sum())
        p["source"] = source
        out[key] = p
    return out


def load_campaign(outdir):
    """{fig: {case tuple: point}} for the results.csv files present; errors collected."""
    campaign, errors = {}, []
    for fig in FIGURES:
        path = os.path.join(outdir, fig, "results.csv")
        if not os.path.isfile(path):
            note(f"{fig}: {os.path.relpath(path, outdir)} not found, skipped")
            continue
        try:
            rows = read_results(path, fig)
        except DataError as e:
            errors.append(str(e))
            note(str(e))
            continue
        if not rows:
            note(f"{fig}: {os.path.relpath(path, outdir)} has no rows, skipped")
            continue
        campaign[fig] = aggregate(rows, f"{fig}/results.csv")
    return campaign, errors


def find_point(campaign, case, prefer):
    """The point of a case, from the preferred figure's file first, then any other."""
    key = case_tuple({k: norm_value(k, v) for k, v in case.items()})
    order = [prefer] + [f for f in FIGURES if f != prefer]
    for fig in order:
        if fig in campaign and key in campaign[fig]:
            return campaign[fig][key]
    return None


def read_meta(outdir):
    path = os.path.join(outdir, "meta.json")
    if not os.path.isfile(path):
        note("meta.json not found; run metadata taken from the results where possible")
        return {}
    meta = read_json(path)
    if not isinstance(meta, dict):
        raise DataError(f"{path}: not a JSON object")
    return meta


# --------------------------------------------------------------------------------------
# Kernel density estimates (scipy.stats.gaussian_kde's estimator, Scott's rule)
# --------------------------------------------------------------------------------------

def scott_covariance(data):
    """Kernel covariance of scipy.stats.gaussian_kde with Scott's rule.

    data has shape (d, n).  scipy: factor = n**(-1/(d+4)), kernel covariance =
    (unbiased) data covariance * factor**2.
    """
    data = np.atleast_2d(np.asarray(data, dtype=float))
    d, n = data.shape
    cov = np.atleast_2d(np.cov(data, rowvar=True, bias=False))
    return cov * n ** (-2.0 / (d + 4))


def fast_gaussian_kde(data, axes, cutoff=6.0, resolution=4.0, max_fine_nodes=4096):
    """Gaussian KDE of `data` (shape (d, n), d = 1 or 2) on the regular grid `axes`.

    The same estimator as scipy.stats.gaussian_kde(data)(grid points) with its default
    bandwidth (Scott's rule, full covariance), computed by linear binning of the points
    onto a regular grid no coarser than sigma_min / `resolution` (a refinement of the
    evaluation grid, whose nodes are a subset of it) and an FFT convolution with the
    kernel sampled at the node offsets, cut at `cutoff` standard deviations.
    Returns an array of shape tuple(len(a) for a in axes) (indexing 'ij').
    """
    from scipy.signal import fftconvolve

    data = np.atleast_2d(np.asarray(data, dtype=float))
    d, n = data.shape
    if d != len(axes):
        raise ValueError("one axis per data dimension")
    if n < 2:
        raise ValueError("at least two points are needed")
    cov = scott_covariance(data)
    try:
        inv = np.linalg.inv(cov)
        det = np.linalg.det(cov)
    except np.linalg.LinAlgError:
        raise ValueError("singular data covariance") from None
    if not (det > 0 and np.all(np.isfinite(inv))):
        raise ValueError("singular data covariance")
    sigma_min = math.sqrt(max(np.linalg.eigvalsh(cov).min(), 0.0))
    sig_axis = np.sqrt(np.diag(cov))

    fine_axes, eval_index = [], []
    for a in range(d):
        ax = np.asarray(axes[a], dtype=float)
        if ax.size < 2:
            raise ValueError("each axis needs two nodes or more")
        h = (ax[-1] - ax[0]) / (ax.size - 1)
        k = max(1, int(math.ceil(resolution * h / sigma_min))) if sigma_min > 0 else 1
        k = min(k, max(1, (max_fine_nodes - 1) // (ax.size - 1)))
        hf = h / k
        lo = max(data[a].min(), ax[0] - cutoff * sig_axis[a])
        hi = min(data[a].max(), ax[-1] + cutoff * sig_axis[a])
        pad_lo = max(0, int(math.ceil((ax[0] - lo) / hf))) + 1
        pad_hi = max(0, int(math.ceil((hi - ax[-1]) / hf))) + 1
        nf = pad_lo + (ax.size - 1) * k + 1 + pad_hi
        f0 = ax[0] - pad_lo * hf
        fine_axes.append((f0, hf, nf))
        eval_index.append(pad_lo + k * np.arange(ax.size))

    # linear binning
    shape = tuple(nf for (_, _, nf) in fine_axes)
    keep = np.ones(n, dtype=bool)
    pos = []
    for a, (f0, hf, nf) in enumerate(fine_axes):
        u = (data[a] - f0) / hf
        keep &= (u >= 0) & (u < nf - 1)
        pos.append(u)
    idx0, frac = [], []
    for a in range(d):
        u = pos[a][keep]
        i = np.floor(u).astype(np.int64)
        idx0.append(i)
        frac.append(u - i)
    weights = np.zeros(int(np.prod(shape)))
    for corner in range(2 ** d):
        w = np.ones(idx0[0].size)
        ids = []
        for a in range(d):
            bit = (corner >> a) & 1
            w = w * (frac[a] if bit else 1.0 - frac[a])
            ids.append(idx0[a] + bit)
        flat = np.ravel_multi_index(ids, shape)
        weights += np.bincount(flat, weights=w, minlength=weights.size)
    weights = weights.reshape(shape)

    # kernel on the node offsets
    offs = []
    for a, (_, hf, nf) in enumerate(fine_axes):
        half = int(math.ceil(cutoff * sig_axis[a] / hf))
        half = min(half, nf - 1)
        offs.append(np.arange(-half, half + 1) * hf)
    mesh = np.meshgrid(*offs, indexing="ij")
    q = np.zeros(mesh[0].shape)
    for a in range(d):
        for b in range(d):
            q += mesh[a] * inv[a, b] * mesh[b]
    kernel = np.exp(-0.5 * q) / math.sqrt((2 * math.pi) ** d * det)

    dens = fftconvolve(weights, kernel, mode="same") / n
    dens = dens[np.ix_(*eval_index)]
    return np.clip(dens, 0.0, None)


def kde_1d(values, grid):
    """scipy.stats.gaussian_kde with Scott's rule on a 1-D grid (None if impossible)."""
    from scipy.stats import gaussian_kde
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size < 2 or np.ptp(v) == 0:
        return None
    if v.size > 200000:  # same estimator, fast path
        return fast_gaussian_kde(v[None, :], [grid])
    return gaussian_kde(v)(grid)


# --------------------------------------------------------------------------------------
# Matplotlib set-up
# --------------------------------------------------------------------------------------

def pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({
        "font.size": 8.5, "axes.titlesize": 9, "axes.labelsize": 9,
        "xtick.labelsize": 8, "ytick.labelsize": 8, "legend.fontsize": 8,
        "figure.dpi": 100, "savefig.dpi": 300, "axes.linewidth": 0.7,
        "lines.linewidth": 1.3, "pdf.fonttype": 42, "font.family": "DejaVu Sans",
        "mathtext.fontset": "dejavusans",
    })
    return plt


def radius_colour(r_um):
    from matplotlib import cm
    t = (float(r_um) - RADII_UM[0]) / (RADII_UM[-1] - RADII_UM[0])
    return cm.viridis(0.92 * min(max(t, 0.0), 1.0))


def standoff_style(s):
    return {20.0: "-", 13.0: ":"}.get(float(s), "--")


PNG_DPI = 300


def save(fig, outdir, name):
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(outdir, f"{name}.{ext}"), bbox_inches="tight", pad_inches=0.03,
                    dpi=PNG_DPI)


# --------------------------------------------------------------------------------------
# Figures 4-6: collided fraction against deposition rate
# --------------------------------------------------------------------------------------

def panel_title(fig, value):
    if fig == "fig4":
        return rf"$\varphi_g$ = {fmt_g(value)} L/min ($v$ = {gas_speed_m_s(value):.2f} m/s)"
    if fig == "fig5":
        return {"size-independent": "size-independent speeds",
                "size-dependent": "size-dependent speeds"}.get(value, f"speed model: {value}")
    if fig == "fig6":
        names = {"none": "no", "medium": "medium", "strong": "strong"}
        if value in names:
            return f"{names[value]} dispersion"
        return rf"dispersion $\psi_{{max}}$ = {value}°"
    return str(value)


def fraction_panels(campaign, fig):
    """[(letter, value, [points], sources)] for the panels of one figure with data.

    A panel takes its points from the figure's own results.csv and, for cases it lacks,
    from another figure's file with the identical case (fig4b == fig5a == fig6b).
    """
    spec = FIGURES[fig]
    pk = spec["panel_key"]
    fixed = {k: norm_value(k, v) for k, v in spec["fixed"].items()}
    canon = [norm_value(pk, v) for v in spec["panels"]]

    def matches(case):
        return all(case.get(k) == v for k, v in fixed.items())

    values = []
    for f, pts in campaign.items():
        for p in pts.values():
            if matches(p["case"]):
                v = p["case"][pk]
                if v not in values and (f == fig or v in canon):
                    values.append(v)
    ordered = [v for v in canon if v in values]
    extra = [v for v in values if v not in canon]
    try:
        extra.sort(key=float)
    except (TypeError, ValueError):
        extra.sort(key=str)
    panels = []
    lettering = dict(zip(canon + extra, letters(len(canon) + len(extra))))
    for v in ordered + extra:
        chosen = {}
        for f in [fig] + [g for g in FIGURES if g != fig]:
            for key, p in campaign.get(f, {}).items():
                if matches(p["case"]) and p["case"][pk] == v and key not in chosen:
                    chosen[key] = p
        pts = sorted(chosen.values(), key=lambda p: (p["case"][KEY_RADIUS], p["case"][KEY_RATE]))
        sources = sorted({p["source"] for p in pts})
        panels.append((lettering[v], v, pts, sources))
    return panels


def run_summary(points):
    """'G = 10 000 grains per run, seed 1' from the points (ranges when they differ)."""
    grains = sorted({int(p["grains"]) for p in points if math.isfinite(p["grains"])})
    seeds = sorted({p["seed"] for p in points if p["seed"] is not None},
                   key=lambda s: (len(s), s))
    parts = []
    if grains:
        g = thousands(grains[0]) if len(grains) == 1 else f"{thousands(grains[0])}–{thousands(grains[-1])}"
        parts.append(f"G = {g} grains per run")
    if seeds:
        # A sweep derives one seed per point from its base seed: say so, not list them.
        parts.append(f"seed {seeds[0]}" if len(seeds) == 1 else f"one derived seed per point ({len(seeds)} points)")
    return ", ".join(parts) if parts else "grains and seed not recorded"


def paper_marks(reference, fig, letter):
    """Paper text values for one panel: [(radius, rate, standoff, value)]."""
    if not reference:
        return []
    out = []
    name = fig + letter
    alias = {"fig5a": "fig4b", "fig6b": "fig4b"}
    for r in reference.get("values", []):
        if r["figure"] == name or alias.get(name) == r["figure"]:
            if r["le"]:
                for m in RATES_G_MIN:
                    if m <= r["rate"] + 1e-9:
                        out.append((r["radius"], m, r["standoff"], 0.0))
            else:
                out.append((r["radius"], r["rate"], r["standoff"], r["value"]))
    return out


def make_fraction_figure(campaign, fig, outdir, meta, reference=None):
    panels = fraction_panels(campaign, fig)
    if not panels:
        note(f"{fig}: no points to plot, skipped")
        return False
    plt = pyplot()
    from matplotlib.lines import Line2D

    npan = len(panels)
    ncols = 2 if (fig == "fig4" and npan == 4) else min(npan, 3)
    nrows = int(math.ceil(npan / ncols))
    width = 7.0 if ncols >= 2 else 4.8
    panel_h = 2.45 if ncols >= 2 else 3.0
    all_points = [p for (_, _, pts, _) in panels for p in pts]
    fixed_txt = {"fig4": r"medium dispersion ($\psi_p$ uniform on [0°, 5°]), size-independent speeds",
                 "fig5": r"$\varphi_g$ = 4 L/min ($v_g$ = 9.43 m/s), medium dispersion",
                 "fig6": r"$\varphi_g$ = 4 L/min ($v_p$ = 9.43 m/s), size-independent speeds; "
                         r"$\psi_p$ uniform on [0, $\psi_{max}$], $\psi_{max}$ = 0°, 5°, 10° "
                         "for no, medium, strong dispersion"}[fig]
    borrowed = []
    for letter, value, pts, sources in panels:
        others = [s for s in sources if not s.startswith(fig + "/")]
        if others:
            borrowed.append(f"({letter}) from {', '.join(others)}")
    txt = (f"dedstream: {run_summary(all_points)}; {fixed_txt}; "
           f"{meta_phrase(meta)}. Error bars ±1 standard error.")
    if borrowed:
        txt += " Same case reused: " + "; ".join(borrowed) + "."
    standoffs = sorted({s for p in all_points for s in p["fraction"]})
    radii = sorted({p["case"][KEY_RADIUS] for p in all_points})
    ymax = max((p["fraction"][s] + (p["stderr"][s] if math.isfinite(p["stderr"][s]) else 0.0)
                for p in all_points for s in p["fraction"]), default=1.0)
    marks_all = {letter: paper_marks(reference, fig, letter) for (letter, _, _, _) in panels}
    ymax = max([ymax] + [m[3] for ms in marks_all.values() for m in ms])
    n_handles = len(radii) + len(standoffs) + (1 if any(marks_all.values()) else 0)
    ncol = min(n_handles, 5 if n_handles > 6 else 6)
    legend_rows = int(math.ceil(n_handles / ncol))
    note_text = wrap_note(txt, int(96 * width / 7.0))
    foot_h = 0.3 + 0.19 * legend_rows + 0.155 * (note_text.count("\n") + 1)
    fig_h = nrows * panel_h + foot_h
    figure = plt.figure(figsize=(width, fig_h))
    gs = figure.add_gridspec(nrows + 1, ncols, height_ratios=[panel_h] * nrows + [foot_h])
    ytop = 1.0 if ymax > 0.5 else max(0.05, math.ceil(ymax * 1.1 * 20) / 20)
    rates = sorted({p["case"][KEY_RATE] for p in all_points})
    xlo, xhi = min(rates + [10.0]), max(rates + [50.0])

    axes = []
    tidy = []
    any_marks = False
    for i, (letter, value, pts, sources) in enumerate(panels):
        ax = figure.add_subplot(gs[i // ncols, i % ncols],
                                sharey=axes[0] if axes else None)
        axes.append(ax)
        for r in radii:
            sel = [p for p in pts if p["case"][KEY_RADIUS] == r]
            if not sel:
                continue
            x = np.array([p["case"][KEY_RATE] for p in sel])
            for s in standoffs:
                y = np.array([p["fraction"].get(s, np.nan) for p in sel])
                e = np.array([p["stderr"].get(s, np.nan) for p in sel])
                ax.errorbar(x, y, yerr=np.where(np.isfinite(e), e, 0.0), color=radius_colour(r),
                            linestyle=standoff_style(s), marker="o", markersize=2.2,
                            elinewidth=0.7, capsize=0, linewidth=1.1)
                for p, yy, ee in zip(sel, y, e):
                    tidy.append((f"{fig}{letter}", fmt_g(r), fmt_g(p["case"][KEY_RATE]), fmt_g(s),
                                 repr(float(yy)), "" if not math.isfinite(ee) else repr(float(ee))))
        for (r, m, s, v) in marks_all[letter]:
            ax.plot([m], [v], marker="x", markersize=4.5, markeredgewidth=1.0, linestyle="none",
                    color=radius_colour(r) if r in RADII_UM or r in radii else "k", zorder=5)
            any_marks = True
        ax.set_title(f"({letter}) " + panel_title(fig, value), loc="left", pad=3)
        ax.set_xlim(xlo - 1.5, xhi + 1.5)
        ax.set_ylim(0.0, ytop)
        ax.set_xticks([t for t in RATES_G_MIN if xlo <= t <= xhi] if xhi - xlo >= 10 else rates)
        ax.grid(True, linewidth=0.3, alpha=0.5)
        ax.tick_params(direction="in", top=True, right=True, length=3)
        if i // ncols == nrows - 1 or i + ncols >= npan:
            ax.set_xlabel("deposition rate $\\dot{m}$ [g/min]")
        if i % ncols == 0:
            ax.set_ylabel("collided fraction [–]")
        else:
            plt.setp(ax.get_yticklabels(), visible=False)

    # legend + note row
    lax = figure.add_subplot(gs[nrows, :])
    lax.axis("off")
    handles = [Line2D([], [], color=radius_colour(r), linewidth=1.6, label=f"$r_p$ = {fmt_g(r)} µm")
               for r in radii]
    for s in sorted(standoffs, reverse=True):
        handles.append(Line2D([], [], color="0.2", linestyle=standoff_style(s), linewidth=1.3,
                              label=f"within {fmt_g(s)} mm"))
    if any_marks:
        handles.append(Line2D([], [], color="0.2", marker="x", linestyle="none", markersize=5,
                              label="paper (text)"))
    lax.legend(handles=handles, loc="upper center", ncol=ncol, frameon=False,
               handlelength=2.2, columnspacing=1.2, bbox_to_anchor=(0.5, 1.02))
    lax.text(0.5, 0.0, note_text, ha="center", va="bottom", fontsize=8,
             transform=lax.transAxes, color="0.25", linespacing=1.3)
    figure.tight_layout(pad=0.4, h_pad=0.8, w_pad=0.6)
    save(figure, outdir, fig)
    plt.close(figure)

    with open(os.path.join(outdir, f"{fig}.csv"), "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["panel", "radius_um", "deposition_rate_g_min", "standoff_mm", "fraction", "stderr"])
        w.writerows(tidy)
    return True


def meta_phrase(meta):
    parts = []
    if meta.get("engine"):
        parts.append(f"{meta['engine']} engine")
    if meta.get("insertion"):
        parts.append(f"{meta['insertion']} insertion")
    if meta.get("timestep_factor") is not None:
        parts.append(f"f = {fmt_g(float(meta['timestep_factor']))}")
    return ", ".join(parts) if parts else "run metadata not recorded"


# --------------------------------------------------------------------------------------
# Figures 7 and 8: the 4 L/min, 50 g/min, 15 um runs
# --------------------------------------------------------------------------------------

def read_numeric_csv(path, columns, optional=()):
    """Columns of a numeric CSV file as float arrays (header names), fast."""
    with open(path, encoding="utf-8") as f:
        header = f.readline().strip().split(",")
    header = [h.strip() for h in header]
    missing = [c for c in columns if c not in header]
    if missing:
        raise DataError(f"{path}: missing column(s) {', '.join(missing)}")
    want = list(columns) + [c for c in optional if c in header]
    use = [header.index(c) for c in want]
    try:
        arr = np.loadtxt(path, delimiter=",", skiprows=1, usecols=use, ndmin=2, dtype=float)
    except ValueError as e:
        raise DataError(f"{path}: malformed ({e})") from None
    return {c: arr[:, i] for i, c in enumerate(want)}


def read_contacts(path):
    """Contact locations [mm] and the rebound angles of both grains [deg]."""
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        header = [h.strip() for h in (reader.fieldnames or [])]
        reader.fieldnames = header
        need = ["x_m", "z_m", "rebound_i_deg", "rebound_j_deg"]
        missing = [c for c in need if c not in header]
        if missing:
            raise DataError(f"{path}: missing column(s) {', '.join(missing)}")
        x, y, z, angles, by_exit = [], [], [], [], 0
        for lineno, row in enumerate(reader, start=2):
            where = f"{path}:{lineno}"
            x.append(parse_float(row["x_m"], where + " x_m") * 1e3)
            z.append(parse_float(row["z_m"], where + " z_m") * 1e3)
            y.append(parse_float(row.get("y_m"), where + " y_m", allow_empty=True) * 1e3)
            for c in ("rebound_i_deg", "rebound_j_deg"):
                angles.append(parse_float(row[c], f"{where} {c}", allow_empty=True))
            e = str(row.get("ended_by_exit", "")).strip().lower()
            by_exit += e in ("1", "true")
    return {"x_mm": np.array(x), "y_mm": np.array(y), "z_mm": np.array(z),
            "angles_deg": np.array(angles), "ended_by_exit": by_exit, "has_y": "y_m" in header}


def load_fig78(outdir):
    """{dispersion: {"samples": (x_mm, z_mm) | None, "contacts": dict | None, "summary": dict | None}}."""
    base = os.path.join(outdir, "fig7_8")
    runs, errors = {}, []
    if not os.path.isdir(base):
        note("fig7_8/ not found; figures 7 and 8 and the rebound comparison skipped")
        return runs, errors
    for d in DISPERSIONS:
        rd = os.path.join(base, d)
        if not os.path.isdir(rd):
            note(f"fig7_8/{d}/ not found, skipped")
            continue
        run = {"samples": None, "contacts": None, "summary": None}
        try:
            p = os.path.join(rd, "summary.json")
            if os.path.isfile(p):
                run["summary"] = read_json(p)
                if not isinstance(run["summary"], dict):
                    raise DataError(f"{p}: not a JSON object")
            p = os.path.join(rd, "contacts.csv")
            if os.path.isfile(p):
                run["contacts"] = read_contacts(p)
            p = os.path.join(rd, "samples.csv")
            if os.path.isfile(p):
                cols = read_numeric_csv(p, ["x_m", "z_m"], optional=["y_m"])
                keep = np.ones(cols["x_m"].size, dtype=bool)
                if "y_m" in cols:
                    keep = np.abs(cols["y_m"]) * 1e3 <= SLICE_HALF_WIDTH_MM + 1e-9
                run["samples"] = (cols["x_m"][keep] * 1e3, cols["z_m"][keep] * 1e3)
        except DataError as e:
            errors.append(str(e))
            note(str(e))
            continue
        runs[d] = run
    return runs, errors


DISP_TITLE = {"none": "no dispersion", "medium": "medium dispersion", "strong": "strong dispersion"}
DISP_COLOUR = {"none": "#1f77b4", "medium": "#d95f02", "strong": "#1b9e77"}


def density_extent(runs):
    """Common half-width [mm] of the x axis of Fig. 7 (whole domain at most)."""
    q = 0.0
    for run in runs.values():
        if run["samples"] is not None and run["samples"][0].size:
            q = max(q, float(np.quantile(np.abs(run["samples"][0]), 0.999)))
    if q == 0.0:
        return DOMAIN_HALF_WIDTH_MM
    return float(min(DOMAIN_HALF_WIDTH_MM, max(3.0, math.ceil(q + 0.5))))


def make_fig7(runs, outdir, contacts_mode="slice", grid=200):
    have = [d for d in DISPERSIONS if d in runs and runs[d]["samples"] is not None]
    for d in DISPERSIONS:
        if d in runs and runs[d]["samples"] is None:
            note(f"fig7_8/{d}/samples.csv not found; no density map for it")
    if not have:
        note("fig7: no samples, skipped")
        return False
    plt = pyplot()
    half = density_extent(runs)
    xs = np.linspace(-half, half, grid)
    zs = np.linspace(0.0, DOMAIN_DEPTH_MM, grid)

    # layout in inches: three panels of the true x:z aspect, a colour bar, a note
    W = 7.0
    left, gap, cb_gap, cb_w, cb_room, right = 0.5, 0.12, 0.14, 0.12, 0.55, 0.05
    pw = (W - left - 2 * gap - cb_gap - cb_w - cb_room - right) / 3
    ph = pw * DOMAIN_DEPTH_MM / (2 * half)
    projected = contacts_mode != "slice" or any(
        runs[d]["contacts"] is not None and not runs[d]["contacts"]["has_y"] for d in have)
    mode = ("all contacts, projected onto the x–z plane" if projected
            else "contacts with |y| ≤ 0.4 mm at onset")
    nsamp = ", ".join(thousands(runs[d]["samples"][0].size) for d in have)
    txt = (r"$\varphi_g$ = 4 L/min, $\dot{m}$ = 50 g/min, $r_p$ = 15 µm, size-independent speeds. "
           f"Time-averaged density of grain centres in the slice |y| ≤ 0.4 mm ({nsamp} samples): "
           "Gaussian KDE (Scott's rule), normalised to each panel's maximum. "
           f"Yellow dots: {mode}.")
    note_text = wrap_note(txt)
    nlines = note_text.count("\n") + 1
    top, bottom_axis, note_h = 0.25, 0.42, 0.16 * nlines + 0.08
    H = top + ph + bottom_axis + note_h
    figure = plt.figure(figsize=(W, H))
    y0 = (note_h + bottom_axis) / H
    mesh = None
    axs = []
    for i, d in enumerate(have):
        ax = figure.add_axes([(left + i * (pw + gap)) / W, y0, pw / W, ph / H])
        axs.append(ax)
        x, z = runs[d]["samples"]
        try:
            dens = fast_gaussian_kde(np.vstack([x, z]), [xs, zs])
        except ValueError as e:
            note(f"fig7 {d}: density not computed ({e})")
            dens = np.zeros((xs.size, zs.size))
        peak = dens.max()
        rel = dens / peak if peak > 0 else dens
        X, Z = np.meshgrid(xs, zs, indexing="ij")
        np.savetxt(os.path.join(outdir, f"fig7_{d}_density.csv"),
                   np.column_stack([X.ravel(), Z.ravel(), rel.ravel()]), delimiter=",",
                   fmt="%.6g", header="x_mm,z_mm,density", comments="")
        mesh = ax.pcolormesh(xs, zs, rel.T, shading="gouraud", cmap="viridis", vmin=0, vmax=1,
                             rasterized=True)
        c = runs[d]["contacts"]
        label = "no contacts.csv"
        if c is not None:
            sel = np.ones(c["x_mm"].size, dtype=bool)
            if not projected:
                sel = np.abs(c["y_mm"]) <= SLICE_HALF_WIDTH_MM + 1e-9
            ax.scatter(c["x_mm"][sel], c["z_mm"][sel], s=1.0, c="#ffff33", linewidths=0,
                       rasterized=True, zorder=3)
            label = (f"{thousands(sel.sum())} of {thousands(sel.size)} contacts" if not projected
                     else f"{thousands(sel.size)} contacts")
        ax.set_xlim(-half, half)
        ax.set_ylim(DOMAIN_DEPTH_MM, 0.0)  # z down: outlets at the top, z = 0 at the top
        ax.set_aspect("equal", adjustable="box")
        ax.set_title(f"({letters(3)[DISPERSIONS.index(d)]}) {DISP_TITLE[d]}", loc="left", pad=3)
        ax.set_xlabel("x [mm]")
        ax.set_yticks([0, 5, 10, 13, 15, 20])
        if i == 0:
            ax.set_ylabel("z [mm]")
        else:
            plt.setp(ax.get_yticklabels(), visible=False)
        ax.tick_params(direction="out", length=3)
        ax.text(0.5, 0.985, label, transform=ax.transAxes, ha="center", va="top", fontsize=8,
                color="white", bbox=dict(boxstyle="round,pad=0.15", fc="black", ec="none", alpha=0.45))
    cax = figure.add_axes([(left + len(have) * pw + (len(have) - 1) * gap + cb_gap) / W, y0,
                           cb_w / W, ph / H])
    cb = figure.colorbar(mesh, cax=cax)
    cb.set_label("relative density")
    cb.ax.tick_params(labelsize=8)
    figure.text(left / W, 0.04 / H, note_text, fontsize=8, color="0.25", ha="left", va="bottom",
                linespacing=1.3)
    save(figure, outdir, "fig7")
    plt.close(figure)
    return True


def rebound_stats(run):
    """(mean, stderr, n angles, source) of a Fig. 7/8 run's rebound angles."""
    mean, se, n, source = float("nan"), float("nan"), 0, None
    c = run.get("contacts")
    if c is not None:
        a = c["angles_deg"][np.isfinite(c["angles_deg"])]
        n = int(a.size)
        if n:
            mean = float(a.mean())
            source = "contacts.csv"
            if n > 1:
                # the two angles of one contact are not independent: count contacts, not angles
                se = float(a.std(ddof=1) / math.sqrt(max(1, n // 2)))
    s = run.get("summary") or {}
    v = s.get("mean_rebound_deg")
    if v is not None:
        try:
            v = float(v)
        except (TypeError, ValueError):
            raise DataError("summary.json: mean_rebound_deg is not a number") from None
        if math.isfinite(mean) and abs(v - mean) > 1e-3 * max(1.0, abs(v)):
            note(f"mean rebound angle: summary.json {v:.4f} deg, contacts.csv {mean:.4f} deg; "
                 "the report uses summary.json")
        mean, source = v, "summary.json"
    return mean, se, n, source


def make_fig8(runs, outdir, reference=None, meta=None):
    have = [d for d in DISPERSIONS if d in runs and runs[d]["contacts"] is not None]
    if not have:
        note("fig8: no contacts.csv, skipped")
        return False
    plt = pyplot()
    grid = np.round(np.linspace(0.0, 60.0, 601), 6)
    pdfs = {}
    paper = {}
    if reference:
        paper = {r["dispersion"]: r["value"] for r in reference.get("rebound", [])}
    meta = meta or {}
    figure, axs = plt.subplots(1, 3, figsize=(7.0, 2.75), sharey=True)
    ymax = 0.0
    for d in have:
        a = runs[d]["contacts"]["angles_deg"]
        pdf = kde_1d(a, grid)
        pdfs[d] = pdf
        if pdf is not None:
            ymax = max(ymax, float(pdf.max()))
    for i, d in enumerate(DISPERSIONS):
        ax = axs[i]
        ax.set_title(f"({letters(3)[i]}) {DISP_TITLE[d]}", loc="left", pad=3)
        ax.set_xlim(0, 60)
        ax.set_xlabel("rebound angle [deg]")
        ax.tick_params(direction="in", top=True, right=True, length=3)
        ax.grid(True, linewidth=0.3, alpha=0.5)
        if i == 0:
            ax.set_ylabel("probability density [1/deg]")
        if d not in have:
            ax.text(0.5, 0.5, "not run", transform=ax.transAxes, ha="center", va="center", color="0.4")
            if d in paper:
                ax.axvline(paper[d], color="k", linestyle="--", linewidth=1.0,
                           label=f"paper mean {paper[d]:.1f}°")
                ax.legend(loc="upper right", frameon=False)
            continue
        a = runs[d]["contacts"]["angles_deg"]
        a = a[np.isfinite(a)]
        col = DISP_COLOUR[d]
        if pdfs[d] is not None:
            ax.plot(grid, pdfs[d], color=col, linewidth=1.4, label=f"dedstream ({thousands(a.size)})")
        if a.size:
            ax.axvline(a.mean(), color=col, linestyle="-", linewidth=0.9, alpha=0.8,
                       label=f"mean {a.mean():.1f}°")
        if d in paper:
            ax.axvline(paper[d], color="k", linestyle="--", linewidth=1.0,
                       label=f"paper mean {paper[d]:.1f}°")
        ax.legend(loc="upper right", frameon=False, handlelength=1.5, borderaxespad=0.3,
                  labelspacing=0.3)
    axs[0].set_ylim(0, ymax * 1.12 if ymax > 0 else 1)
    tf = meta.get("timestep_factor")
    txt = (r"$\varphi_g$ = 4 L/min, $\dot{m}$ = 50 g/min, $r_p$ = 15 µm, size-independent speeds. "
           "Rebound angles of both grains of every contact (count in brackets); Gaussian KDE "
           "(Scott's rule). Solid vertical line: dedstream mean; dashed: the paper's mean. "
           + (f"Time-step factor f = {fmt_g(float(tf))}" if tf is not None else "Time-step factor not recorded")
           + (f", {meta['engine']} engine." if meta.get("engine") else "."))
    note_text = wrap_note(txt)
    figure.tight_layout(pad=0.4, w_pad=1.4, rect=(0, 0.055 * (note_text.count("\n") + 1) + 0.02, 1, 1))
    figure.text(0.01, 0.005, note_text, fontsize=8, color="0.25", ha="left", va="bottom",
                linespacing=1.3)
    save(figure, outdir, "fig8")
    plt.close(figure)
    with open(os.path.join(outdir, "fig8.csv"), "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["angle_deg"] + [f"pdf_{d}" for d in DISPERSIONS])
        for k, g in enumerate(grid):
            w.writerow([f"{g:g}"] + ["" if pdfs.get(d) is None else f"{pdfs[d][k]:.6g}"
                                     for d in DISPERSIONS])
    return True


# --------------------------------------------------------------------------------------
# Reference values and the report
# --------------------------------------------------------------------------------------

def read_commented_csv(path, required):
    """Rows of a CSV whose header may be a '#' comment line (the reference files)."""
    header, rows = None, []
    with open(path, newline="", encoding="utf-8") as f:
        lines = f.read().splitlines()
    for line in lines:
        s = line.strip()
        if not s:
            continue
        if s.startswith("#"):
            cand = [c.strip() for c in next(csv.reader([s.lstrip("#").strip()]))]
            if header is None and all(r in cand for r in required):
                header = cand
            continue
        cells = next(csv.reader([s]))
        if header is None and all(r in [c.strip() for c in cells] for r in required):
            header = [c.strip() for c in cells]
            continue
        if header is None:
            raise DataError(f"{path}: no header with {', '.join(required)}")
        rows.append(dict(zip(header, [c.strip() for c in cells])))
    return rows


def read_reference(refdir):
    ref = {"values": [], "rebound": []}
    p = os.path.join(refdir, "paper_values.csv")
    if os.path.isfile(p):
        for i, r in enumerate(read_commented_csv(p, ["figure", "collided_fraction"])):
            where = f"{p} row {i + 1}"
            fig = r["figure"].strip()
            m = re.match(r"^(fig[456])([a-z])$", fig)
            if not m:
                raise DataError(f"{where}: unknown figure {fig!r}")
            ref["values"].append({
                "figure": fig, "fig": m.group(1), "letter": m.group(2),
                "flux": parse_float(r.get("carrier_gas_l_min"), where),
                "speed": r.get("speed_model", "").strip(),
                "dispersion": r.get("dispersion", "").strip(),
                "radius": parse_float(r.get("radius_um"), where),
                "rate": parse_float(r.get("deposition_g_min"), where),
                "standoff": parse_float(r.get("standoff_mm"), where),
                "value": parse_float(r.get("collided_fraction"), where),
                "value_text": r.get("collided_fraction", "").strip(),
                "le": r.get("note", "").strip().lower() == "le"})
    else:
        note(f"{p} not found; no collided-fraction comparison")
    p = os.path.join(refdir, "paper_rebound.csv")
    if os.path.isfile(p):
        for i, r in enumerate(read_commented_csv(p, ["dispersion", "mean_rebound_deg"])):
            ref["rebound"].append({"dispersion": r["dispersion"].strip(),
                                   "value": parse_float(r["mean_rebound_deg"], f"{p} row {i + 1}")})
    else:
        note(f"{p} not found; no rebound comparison")
    return ref


def fraction_tolerance(paper):
    return max(FRACTION_ABS_TOL, FRACTION_REL_TOL * abs(paper))


def compare_values(campaign, ref):
    """One entry per paper_values row: status 'pass' | 'fail' | 'not run', with details."""
    out = []
    for r in ref["values"]:
        case = {KEY_FLUX: r["flux"], KEY_SPEED: r["speed"], KEY_DISP: r["dispersion"],
                KEY_RADIUS: r["radius"]}
        entry = {"ref": r, "sub": []}
        if r["le"]:
            rates = sorted({float(m) for m in RATES_G_MIN if m <= r["rate"] + 1e-9})
            for m in rates:
                p = find_point(campaign, dict(case, **{KEY_RATE: m}), r["fig"])
                sub = {"rate": m, "point": p}
                if p is not None and r["standoff"] in p["fraction"]:
                    f = p["fraction"][r["standoff"]]
                    sub.update(value=f, stderr=p["stderr"][r["standoff"]], diff=f - 0.0,
                               ok=abs(f) <= fraction_tolerance(0.0), source=p["source"])
                else:
                    sub.update(value=None)
                entry["sub"].append(sub)
            ran = [s for s in entry["sub"] if s["value"] is not None]
            if not ran:
                entry["status"] = "not run"
            else:
                entry["status"] = "pass" if all(s["ok"] for s in ran) else "fail"
                worst = max(ran, key=lambda s: abs(s["value"]))
                entry.update(value=worst["value"], stderr=worst["stderr"], diff=worst["value"],
                             source=worst["source"], partial=len(ran) < len(entry["sub"]))
        else:
            p = find_point(campaign, dict(case, **{KEY_RATE: r["rate"]}), r["fig"])
            if p is None or r["standoff"] not in p["fraction"]:
                entry["status"] = "not run"
            else:
                f = p["fraction"][r["standoff"]]
                d = f - r["value"]
                entry.update(value=f, stderr=p["stderr"][r["standoff"]], diff=d, source=p["source"],
                             status="pass" if abs(d) <= fraction_tolerance(r["value"]) + 1e-12 else "fail")
        out.append(entry)
    return out


def combined_z(entry):
    r = entry["ref"]
    if r["le"]:
        return float("nan")   # a 'zero collisions' statement has no error to compare with
    se = entry.get("stderr")
    if se is None or not math.isfinite(se):
        se = 0.0
    pv = 0.0 if r["le"] else r["value"]
    se_paper = math.sqrt(2.0 * pv * (1.0 - pv) / PAPER_GRAINS) if 0 < pv < 1 else 0.0
    tot = math.hypot(se, se_paper)
    if tot == 0:
        return float("nan")
    return entry["diff"] / tot


def compare_rebound(runs, ref):
    out = []
    for r in ref["rebound"]:
        d = r["dispersion"]
        e = {"ref": r, "status": "not run"}
        if d in runs:
            mean, se, n, source = rebound_stats(runs[d])
            if math.isfinite(mean):
                diff = mean - r["value"]
                e.update(value=mean, stderr=se, n=n, source=source, diff=diff,
                         status="pass" if abs(diff) <= REBOUND_REL_TOL * abs(r["value"]) + 1e-12 else "fail")
            else:
                e["status"] = "no contacts"
        out.append(e)
    return out


def md_table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def signed(x, digits=3):
    if x is None or not math.isfinite(x):
        return "—"
    return f"{x:+.{digits}f}"


def metadata_lines(meta, campaign, runs):
    lines = []
    def get(k):
        v = meta.get(k)
        return "not recorded" if v is None or v == "" else v
    pts = [p for fig in campaign.values() for p in fig.values()]
    g = meta.get("grains")
    if isinstance(g, (int, float)):
        lines.append(f"- grains per run: {thousands(g)}")
    elif pts:
        lines.append(f"- grains per run and seed (meta.json lacks them; from the results): {run_summary(pts)}")
    else:
        lines.append("- grains per run: not recorded")
    if meta.get("seed") is not None or not pts or isinstance(g, (int, float)):
        lines.append(f"- seed: {get('seed')}")
    lines.append(f"- engine: {get('engine')}")
    lines.append(f"- insertion timing: {get('insertion')}")
    tf = meta.get("timestep_factor")
    lines.append(f"- time-step factor f (Δt = f r_min √(ρ/E)): {fmt_g(float(tf)) if tf is not None else 'not recorded'}")
    ws = meta.get("wall_seconds")
    if isinstance(ws, (int, float)):
        lines.append(f"- wall time: {ws:.1f} s ({ws / 60:.1f} min)" if ws < 3600 else
                     f"- wall time: {ws:.0f} s ({ws / 3600:.2f} h)")
    else:
        lines.append("- wall time: not recorded")
    lines.append(f"- dedstream version: {get('dedstream_version')}")
    if meta.get("overrides"):
        ov = meta["overrides"]
        ov = ", ".join(f"`{o}`" for o in ov) if isinstance(ov, list) else f"`{ov}`"
        lines.append(f"- case overrides (--set): {ov}")
    counts = []
    for fig in FIGURES:
        if fig in campaign:
            pts = list(campaign[fig].values())
            w = sum(p["wall_seconds"] for p in pts if math.isfinite(p["wall_seconds"]))
            counts.append(f"{fig} {len(pts)} points ({run_summary(pts)}; {w:.0f} s)")
        else:
            counts.append(f"{fig} not run")
    lines.append("- simulated points: " + "; ".join(counts))
    f78 = []
    for d in DISPERSIONS:
        if d in runs:
            s = runs[d].get("summary") or {}
            c = runs[d].get("contacts")
            bits = []
            if "grains" in s:
                bits.append(f"G = {thousands(s['grains'])}")
            if c is not None:
                bits.append(f"{thousands(c['x_mm'].size)} contacts, {c['ended_by_exit']} ended by exit")
            if runs[d].get("samples") is not None:
                bits.append(f"{thousands(runs[d]['samples'][0].size)} density samples")
            f78.append(f"{d}: " + (", ".join(bits) if bits else "present"))
        else:
            f78.append(f"{d}: not run")
    lines.append("- Fig. 7/8 runs: " + "; ".join(f78))
    return lines


def observations(vals, rebs):
    lines = []
    done = [e for e in vals if e["status"] in ("pass", "fail") and not e["ref"]["le"]]
    for fig in FIGURES:
        sel = [e for e in done if e["ref"]["fig"] == fig]
        if not sel:
            continue
        d = np.array([e["diff"] for e in sel])
        rel = np.array([e["diff"] / e["ref"]["value"] for e in sel if e["ref"]["value"] > 0])
        z = np.array([combined_z(e) for e in sel])
        z = z[np.isfinite(z)]
        nf = sum(e["status"] == "fail" for e in sel)
        s = (f"- {fig}: {len(sel)} stated values; mean signed difference {d.mean():+.3f} "
             f"(mean |difference| {np.abs(d).mean():.3f}")
        if rel.size:
            s += f", mean relative {100 * rel.mean():+.0f} %"
        s += f"); {nf} outside tolerance"
        if z.size:
            s += f"; mean z {z.mean():+.1f} (|z| > 3 in {int((np.abs(z) > 3).sum())})"
        lines.append(s + ".")
    for so in sorted({e["ref"]["standoff"] for e in done}):
        sel = [e for e in done if e["ref"]["standoff"] == so]
        d = np.array([e["diff"] for e in sel])
        hi, lo = int((d > 0).sum()), int((d < 0).sum())
        if hi >= 0.75 * len(sel) and hi > lo:
            verdict = "systematically higher than the paper"
        elif lo >= 0.75 * len(sel) and lo > hi:
            verdict = "systematically lower than the paper"
        else:
            verdict = "neither systematically higher nor lower"
        lines.append(f"- within {fmt_g(so)} mm: dedstream higher in {hi}, lower in {lo} of {len(sel)} "
                     f"values (mean {d.mean():+.3f}): {verdict}.")
    for r in (15.0, 75.0):
        sel = [e for e in done if e["ref"]["radius"] == r]
        if sel:
            d = np.array([e["diff"] for e in sel])
            lines.append(f"- r_p = {fmt_g(r)} µm: mean signed difference {d.mean():+.3f} over {len(sel)} values.")
    le = [e for e in vals if e["ref"]["le"] and e["status"] in ("pass", "fail")]
    if le:
        bad = [e for e in le if e["status"] == "fail"]
        lines.append(f"- 'zero collisions up to ṁ' statements: {len(le) - len(bad)} of {len(le)} hold "
                     "within 0.05." + (" Collisions where the paper has none: " + "; ".join(
                         f"{e['ref']['figure']} r_p = {fmt_g(e['ref']['radius'])} µm, {fmt_g(e['ref']['standoff'])} mm "
                         f"(up to {e['value']:.3f})" for e in bad) if bad else ""))
    # where the contacts are: the 13 mm / 20 mm ratio of the same point
    pairs = {}
    for e in done:
        r = e["ref"]
        pairs.setdefault((r["figure"], r["radius"], r["rate"]), {})[r["standoff"]] = e
    ratios = [(p[13.0]["ref"]["value"] / p[20.0]["ref"]["value"], p[13.0]["value"] / p[20.0]["value"])
              for p in pairs.values() if 13.0 in p and 20.0 in p
              and p[20.0]["ref"]["value"] > 0 and p[20.0]["value"] > 0]
    if ratios:
        a = np.array(ratios)
        lines.append(f"- fraction within 13 mm over fraction within 20 mm (where the contacts are), "
                     f"{len(a)} points: paper {a[:, 0].mean():.2f}, dedstream {a[:, 1].mean():.2f} on average.")
    z = np.array([combined_z(e) for e in done])
    z = z[np.isfinite(z)]
    if z.size:
        bound = 3.0 / math.sqrt(z.size)
        lines.append(f"- bias (spec section 9): mean z over {z.size} values {z.mean():+.2f}, bound "
                     f"±{bound:.2f}: " + ("no bias shown." if abs(z.mean()) <= bound else
                                          "the differences are biased."))
    fails = [e for e in vals if e["status"] == "fail"]
    if fails:
        lines.append(f"- outside tolerance ({len(fails)}):")
        for e in fails:
            r = e["ref"]
            lines.append(f"  - {r['figure']} r_p = {fmt_g(r['radius'])} µm, "
                         f"{'≤ ' if r['le'] else ''}{fmt_g(r['rate'])} g/min, {fmt_g(r['standoff'])} mm: "
                         f"dedstream {e['value']:.3f}, paper {0.0 if r['le'] else r['value']:.3f} "
                         f"({e['diff']:+.3f})")
    else:
        lines.append("- no collided fraction is outside tolerance.")
    rb = [e for e in rebs if e["status"] in ("pass", "fail")]
    if rb:
        lines.append("- mean rebound angle: " + "; ".join(
            f"{e['ref']['dispersion']} {e['value']:.2f}° vs {e['ref']['value']:.1f}° ({e['diff']:+.2f}°)"
            for e in rb) + ".")
    nr = sum(e["status"] == "not run" for e in vals) + sum(e["status"] != "pass" and e["status"] != "fail"
                                                           for e in rebs)
    if nr:
        lines.append(f"- {nr} stated values have no dedstream counterpart in this output (not run).")
    return lines


def read_rows(path):
    """A results.csv as a list of dicts of strings (None when the file is absent)."""
    if not os.path.isfile(path):
        return None
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def _f(row, key):
    v = row.get(key, "")
    return float(v) if v not in ("", None) else float("nan")


def sensitivity_summary(outdir):
    """Effect of the protocol choices the paper leaves open, from DIR/sensitivity/results.csv:
    {(choice, standoff): (mean change, its standard error, n)} and the table rows."""
    rows = read_rows(os.path.join(outdir, "sensitivity", "results.csv"))
    if not rows:
        return None
    by = {}
    for r in rows:
        key = (r["process.carrier_gas_l_min"], r["powder.radius_um"], r["process.deposition_rate_g_min"])
        by.setdefault(key, {})[(r["process.insertion"], float(r["run.timestep_factor"]))] = r
    effects, table = {}, []
    for so in ("13", "20"):
        for name, a, b in (("poisson - regular (f = 1)", ("regular", 1.0), ("poisson", 1.0)),
                           ("f = 0.25 - f = 1 (regular)", ("regular", 1.0), ("regular", 0.25))):
            d, e2 = [], []
            for key, v in by.items():
                if a in v and b in v:
                    d.append(_f(v[b], f"fraction_{so}mm") - _f(v[a], f"fraction_{so}mm"))
                    e2.append(_f(v[b], f"stderr_{so}mm") ** 2 + _f(v[a], f"stderr_{so}mm") ** 2)
            if d:
                n = len(d)
                effects[(name, so)] = (sum(d) / n, math.sqrt(sum(e2)) / n, n)
    for key in sorted(by, key=lambda k: (float(k[0]), float(k[1]), float(k[2]))):
        v = by[key]
        for so in ("13", "20"):
            cells = []
            for choice in (("regular", 1.0), ("poisson", 1.0), ("regular", 0.25), ("poisson", 0.25)):
                cells.append(f"{_f(v[choice], f'fraction_{so}mm'):.3f}" if choice in v else "—")
            table.append([key[0], key[1], key[2], so] + cells)
    return effects, table


def convergence_rows(outdir):
    """Mean rebound angle and collided fraction against f, from DIR/fig8_convergence/results.csv."""
    rows = read_rows(os.path.join(outdir, "fig8_convergence", "results.csv"))
    if not rows:
        return None
    out = {}
    for r in rows:
        out.setdefault(r["process.dispersion"], []).append(
            (float(r["run.timestep_factor"]), _f(r, "mean_rebound_deg"), _f(r, "fraction_13mm"),
             _f(r, "fraction_20mm"), int(float(r["contacts"]))))
    for d in out:
        out[d].sort(reverse=True)
    return out


def make_convergence_figure(conv, outdir):
    plt = pyplot()
    fig, ax = plt.subplots(1, 2, figsize=(7.0, 2.6))
    for d, colour in zip(("none", "medium", "strong"), ("C0", "C1", "C2")):
        if d not in conv:
            continue
        f = [x[0] for x in conv[d]]
        ax[0].plot(f, [x[1] for x in conv[d]], "o-", color=colour, label=f"{d} dispersion")
        ax[1].plot(f, [x[3] for x in conv[d]], "o-", color=colour, label=f"{d}, 20 mm")
        ax[1].plot(f, [x[2] for x in conv[d]], "o:", color=colour, label=f"{d}, 13 mm")
    for a in ax:
        a.set_xscale("log")
        a.set_xlabel("time-step factor f (Δt = f r √(ρ/E))")
        a.grid(alpha=0.3)
    ax[0].set_ylabel("mean rebound angle [deg]")
    ax[1].set_ylabel("collided fraction [–]")
    ax[0].legend(fontsize=7, loc="best")
    ax[1].set_ylim(0.0, 1.0)
    ax[1].legend(fontsize=6, ncol=3, loc="lower center")
    fig.tight_layout()
    save(fig, outdir, "fig8_convergence")
    with open(os.path.join(outdir, "fig8_convergence.csv"), "w", encoding="utf-8") as out:
        out.write("dispersion,timestep_factor,mean_rebound_deg,fraction_13mm,fraction_20mm,contacts\n")
        for d, xs in conv.items():
            for x in xs:
                out.write(f"{d},{x[0]:g},{x[1]:.6g},{x[2]:.6g},{x[3]:.6g},{x[4]}\n")


def _same_point(a, b):
    return (a["radius"], a["rate"], a["standoff"]) == (b["radius"], b["rate"], b["standoff"])


def explanation(vals, rebs, sens, conv, ref):
    """The discussion of where and why dedstream differs from the paper, computed from the data."""
    L = []
    fv = [e for e in vals if e["status"] in ("pass", "fail") and not e["ref"]["le"]]
    if fv:
        z = [combined_z(e) for e in fv if math.isfinite(combined_z(e))]
        big = sum(abs(x) > 3 for x in z)
        L.append(f"Statistics: of {len(fv)} stated fractions, {big} differ by more than three combined "
                 "standard errors (|z| > 3). Runs of 10 000 grains carry errors of 0.002–0.007, so most "
                 "of those differences are not noise but protocol or reading: the paper quotes two digits "
                 "read off its own figures, so ±0.005 is the floor of agreement.")
        L.append("")
    L.append("Contact law and integration are not the cause: `dedstream collide` reproduces YADE 2023.02a "
             "(the paper's solver) impact by impact to round-off (validation/yade/CROSSCHECK.md, "
             "tests/engines/yade_reference_test.cpp), and the fast engine resolves every contact on the "
             "reference step grid.")
    if sens:
        parts = [f"{name}, within {so} mm: {m:+.3f} ± {e:.3f} (mean over {n} stated points)"
                 for (name, so), (m, e, n) in sorted(sens[0].items())]
        L.append("")
        L.append("Insertion timing (the paper does not state it) and the time step: " + "; ".join(parts) +
                 ". With `regular` timing grains leave each outlet evenly spaced, so sparse streams of coarse "
                 "grains almost never meet (the paper's zero rows); `poisson` timing clusters grains and adds "
                 "collisions where they are sparse. The step factor changes single rebounds (a contact "
                 "lasts ~4.5 steps at f = 1) far more than the number of grains that touch.")
    if conv:
        parts = []
        for d in ("none", "medium", "strong"):
            if d in conv and len(conv[d]) > 1:
                hi, lo = conv[d][0], conv[d][-1]
                parts.append(f"{d}: {hi[1]:.2f}° at f = {hi[0]:g}, {lo[1]:.2f}° at f = {lo[0]:g}")
        L.append("")
        L.append("Mean rebound angle against f (the paper ran f = 1): " + "; ".join(parts) + ".")
    rv = [e for e in rebs if e["status"] in ("pass", "fail")]
    if rv:
        diffs = ", ".join(f"{e['ref']['dispersion']} {e['diff']:+.2f}°" for e in rv)
        L.append("")
        L.append(f"dedstream's mean rebound angles minus the paper's: {diffs}. The paper does not say "
                 "whether its angles include contacts cut short by a grain leaving the domain, nor at which "
                 "steps the velocities before and after were taken; either shifts a mean by tenths of a "
                 "degree.")
    fails = [e for e in vals if e["status"] == "fail"]
    refs = ref["values"] if ref else []
    for e in fails:
        r = e["ref"]
        L.append("")
        line = (f"Outside tolerance: {r['figure']}, r_p = {fmt_g(r['radius'])} µm, ṁ = {fmt_g(r['rate'])} g/min, "
                f"within {fmt_g(r['standoff'])} mm: paper {r['value_text']}, dedstream {e['value']:.3f}.")
        twins = [o["figure"] for o in refs if o is not r and not o["le"] and _same_point(o, r)
                 and o["value_text"] == r["value_text"] and o["figure"][:4] != r["figure"][:4]]
        if twins:
            line += (f" The paper's value is exactly the one it states for {', '.join(twins)} at the same "
                     "radius, rate and stand-off, a different case: possibly a copying slip in its text.")
        other = [o for o in vals if o is not e and o["status"] in ("pass", "fail") and o["ref"]["figure"] == r["figure"]
                 and (o["ref"]["radius"], o["ref"]["rate"]) == (r["radius"], r["rate"])
                 and o["ref"]["standoff"] != r["standoff"] and not o["ref"]["le"]]
        for o in other:
            pr = r["value"] / o["ref"]["value"] if o["ref"]["value"] else float("nan")
            dr = e["value"] / o["value"] if o["value"] else float("nan")
            line += (f" The ratio of the {fmt_g(r['standoff'])} mm to the {fmt_g(o['ref']['standoff'])} mm fraction "
                     f"is {pr:.2f} in the paper and {dr:.2f} here: the streams cross at 13.0 mm and most contacts "
                     "lie within a few mm of the crossing, so the 13 mm fraction is very sensitive to exactly "
                     "where the crossing and the contacts lie (e.g. on which plane the paper spawned its grains).")
        L.append(line)
    return L


def make_report(outdir, campaign, runs, ref, meta, refdir):
    vals = compare_values(campaign, ref) if ref else []
    rebs = compare_rebound(runs, ref) if ref else []
    L = []
    L.append("# dedstream against Mede & Godec (2024): values stated in the paper's text")
    L.append("")
    L.append(f"Generated {datetime.datetime.now().strftime('%Y-%m-%d %H:%M')} by "
             f"`python/dedstream_figures.py` from `{os.path.abspath(outdir)}`"
             + (f" with the reference values in `{os.path.abspath(refdir)}`." if refdir else
                " without reference values (no `--reference`)."))
    L.append("")
    L.append("## Run metadata")
    L.append("")
    L += metadata_lines(meta, campaign, runs)
    L.append("")
    L.append("## Tolerance")
    L.append("")
    L.append("- Collided fraction: passes when |dedstream − paper| ≤ max(0.05, 0.20 × paper).")
    L.append("- Rows marked ≤ (the paper states zero collisions for every deposition rate up to and "
             "including the one given): every such rate that was run must be within 0.05 of zero; "
             "each rate is listed, and the row counts once.")
    L.append(f"- Mean rebound angle: passes when |dedstream − paper| ≤ {REBOUND_REL_TOL:.2f} × paper "
             "(±3.0°, ±2.8°, ±2.7° for 15.2°, 13.8°, 13.5°).")
    L.append("- z = difference / √(σ_dedstream² + σ_paper²), with σ_paper = √(2f(1−f)/10 000) for the "
             "paper's 10 000-grain runs (spec section 9); for information only, not used for pass/fail.")
    L.append("- The figure panels are matched to cases: fig4b, fig5a and fig6b are the same case "
             "(4 L/min, medium dispersion, size-independent speeds); a value is taken from its own "
             "figure's results.csv when there, otherwise from another file with the same case "
             "(column 'source').")
    L.append("")
    L.append("## Collided fractions (paper_values.csv)")
    L.append("")
    if not vals:
        L.append("No reference values given." if not ref or not ref["values"] else "")
    else:
        rows = []
        for e in vals:
            r = e["ref"]
            rate = f"≤ {fmt_g(r['rate'])}" if r["le"] else fmt_g(r["rate"])
            paper = "0 (≤)" if r["le"] else r["value_text"]
            tol = fraction_tolerance(0.0 if r["le"] else r["value"])
            if e["status"] == "not run":
                rows.append([r["figure"], fmt_g(r["flux"]), r["speed"], r["dispersion"], fmt_g(r["radius"]),
                             rate, fmt_g(r["standoff"]), paper, "—", "—", "—", "—", f"±{tol:.3f}",
                             "not run", "—"])
                continue
            val = f"{e['value']:.3f}" + (" (max)" if r["le"] else "")
            status = e["status"] + (" (partial)" if e.get("partial") else "")
            rows.append([r["figure"], fmt_g(r["flux"]), r["speed"], r["dispersion"], fmt_g(r["radius"]),
                         rate, fmt_g(r["standoff"]), paper, val, signed(e["diff"]), fmt_num(e["stderr"]),
                         signed(combined_z(e), 1), f"±{tol:.3f}", status, e["source"]])
            if r["le"]:
                for s in e["sub"]:
                    if s["value"] is None:
                        rows.append(["", "", "", "", "", f"↳ {fmt_g(s['rate'])}", fmt_g(r["standoff"]), "0",
                                     "—", "—", "—", "—", "±0.050", "not run", "—"])
                    else:
                        rows.append(["", "", "", "", "", f"↳ {fmt_g(s['rate'])}", fmt_g(r["standoff"]), "0",
                                     f"{s['value']:.3f}", signed(s["diff"]), fmt_num(s["stderr"]), "",
                                     "±0.050", "pass" if s["ok"] else "fail", s["source"]])
        L.append(md_table(["figure", "φ_g [L/min]", "speeds", "dispersion", "r_p [µm]", "ṁ [g/min]",
                           "stand-off [mm]", "paper", "dedstream", "difference", "std. error", "z",
                           "tolerance", "result", "source"], rows))
    L.append("")
    L.append("## Mean rebound angles (paper_rebound.csv)")
    L.append("")
    L.append(f"Fig. 7/8 runs: {FIG78_CASE}; time-step factor f = "
             f"{fmt_g(float(meta['timestep_factor'])) if meta.get('timestep_factor') is not None else 'not recorded'}"
             " (rebound angles depend on f: spec section 6). Both grains of every contact count; the "
             "standard error counts contacts, not angles.")
    L.append("")
    if not rebs:
        L.append("No reference values given.")
    else:
        rows = []
        for e in rebs:
            r = e["ref"]
            tol = REBOUND_REL_TOL * r["value"]
            if e["status"] in ("pass", "fail"):
                rows.append([r["dispersion"], f"{r['value']:.1f}", f"{e['value']:.2f}", signed(e["diff"], 2),
                             fmt_num(e["stderr"], 2), thousands(e["n"]), f"±{tol:.2f}", e["status"],
                             e["source"]])
            else:
                rows.append([r["dispersion"], f"{r['value']:.1f}", "—", "—", "—", "—", f"±{tol:.2f}",
                             e["status"], "—"])
        L.append(md_table(["dispersion", "paper [deg]", "dedstream [deg]", "difference [deg]",
                           "std. error [deg]", "angles", "tolerance [deg]", "result", "source"], rows))
    L.append("")
    counted = [e for e in vals + rebs if e["status"] in ("pass", "fail")]
    npass = sum(e["status"] == "pass" for e in counted)
    fv = [e for e in vals if e["status"] in ("pass", "fail")]
    rv = [e for e in rebs if e["status"] in ("pass", "fail")]
    not_run = len(vals) + len(rebs) - len(counted)
    L.append(f"Collided fractions: {sum(e['status'] == 'pass' for e in fv)}/{len(fv)} pass; "
             f"mean rebound angles: {sum(e['status'] == 'pass' for e in rv)}/{len(rv)} pass; "
             f"stated values without a dedstream counterpart (not counted): {not_run}.")
    L.append("")
    L.append(f"{npass} of {len(counted)} values within tolerance")
    L.append("")
    sens = sensitivity_summary(outdir)
    if sens:
        L.append("## Protocol choices the paper leaves open")
        L.append("")
        L.append("Collided fractions at the stated points under both insertion timings and two step "
                 "factors (directory `sensitivity/`; seeds differ per point).")
        L.append("")
        L.append(md_table(["φ_g [L/min]", "r_p [µm]", "ṁ [g/min]", "stand-off [mm]", "regular, f = 1",
                           "poisson, f = 1", "regular, f = 0.25", "poisson, f = 0.25"], sens[1]))
        L.append("")
    conv = convergence_rows(outdir)
    if conv:
        L.append("## Rebound angles against the time-step factor")
        L.append("")
        L.append("The Fig. 8 cases at one seed for f = 1 … 0.05 (directory `fig8_convergence/`, plot "
                 "`fig8_convergence.png`).")
        L.append("")
        crow = []
        for d in ("none", "medium", "strong"):
            for x in conv.get(d, []):
                crow.append([d, f"{x[0]:g}", f"{x[1]:.2f}", f"{x[2]:.3f}", f"{x[3]:.3f}", str(x[4])])
        L.append(md_table(["dispersion", "f", "mean rebound [deg]", "fraction 13 mm", "fraction 20 mm",
                           "contacts"], crow))
        L.append("")
        try:
            make_convergence_figure(conv, outdir)
        except Exception as e:  # a plot must not lose the report
            note(f"fig8_convergence: {e}")
    L.append("## Where and why they differ")
    L.append("")
    L.append("### Automatic observations")
    L.append("")
    L += observations(vals, rebs) if (vals or rebs) else ["- no reference values to compare with."]
    L.append("")
    L.append("### Explanation")
    L.append("")
    L += explanation(vals, rebs, sens, conv, ref)
    L.append("")
    with open(os.path.join(outdir, "report.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(L))
    return npass, len(counted)


# --------------------------------------------------------------------------------------
# Command line
# --------------------------------------------------------------------------------------

def parse_figures(text):
    if text.strip().lower() in ("all", ""):
        return {4, 5, 6, 7, 8}
    out = set()
    for tok in text.split(","):
        tok = tok.strip().lower().removeprefix("fig")
        if not tok:
            continue
        if tok not in ("4", "5", "6", "7", "8"):
            raise argparse.ArgumentTypeError(f"unknown figure {tok!r} (choose from 4,5,6,7,8)")
        out.add(int(tok))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(
        description="Figures 4-8 and report.md for a `dedstream reproduce` output directory.")
    ap.add_argument("dir", help="output directory of `dedstream reproduce --out DIR`")
    ap.add_argument("--reference", metavar="REFDIR",
                    help="directory with paper_values.csv and paper_rebound.csv")
    ap.add_argument("--figures", type=parse_figures, default="all", metavar="LIST",
                    help="figures to make, e.g. 4,5,8 (default: all of 4,5,6,7,8)")
    ap.add_argument("--no-report", action="store_true", help="do not write report.md")
    ap.add_argument("--contacts", choices=("slice", "all"), default="slice",
                    help="Fig. 7 contact dots: those with |y| <= 0.4 mm (default) or all, projected")
    ap.add_argument("--dpi", type=int, default=300, help="resolution of the PNG files (default 300)")
    ap.add_argument("--no-paper-marks", action="store_true",
                    help="do not mark the paper's stated values in Figs. 4-6")
    args = ap.parse_args(argv)
    figures = args.figures if isinstance(args.figures, set) else parse_figures(args.figures)
    global PNG_DPI
    PNG_DPI = max(50, args.dpi)
    outdir = args.dir
    if not os.path.isdir(outdir):
        note(f"{outdir}: not a directory")
        return 2

    errors = []
    try:
        meta = read_meta(outdir)
    except DataError as e:
        note(str(e))
        errors.append(str(e))
        meta = {}
    ref = None
    if args.reference:
        if not os.path.isdir(args.reference):
            note(f"{args.reference}: reference directory not found; no comparison")
        else:
            try:
                ref = read_reference(args.reference)
            except DataError as e:
                note(str(e))
                errors.append(str(e))
    else:
        note("no --reference given; the report has no comparison")

    need_campaign = bool(figures & {4, 5, 6}) or not args.no_report
    campaign = {}
    if need_campaign:
        campaign, errs = load_campaign(outdir)
        errors += errs
    need_78 = bool(figures & {7, 8}) or (not args.no_report and ref is not None)
    runs = {}
    if need_78:
        runs, errs = load_fig78(outdir)
        errors += errs

    written = []
    marks = None if args.no_paper_marks else ref
    for n in (4, 5, 6):
        if n in figures and f"fig{n}" in campaign:
            if make_fraction_figure(campaign, f"fig{n}", outdir, meta, marks):
                written.append(f"fig{n}")
    if 7 in figures and runs:
        if make_fig7(runs, outdir, args.contacts):
            written.append("fig7")
    if 8 in figures and runs:
        if make_fig8(runs, outdir, ref, meta):
            written.append("fig8")
    if not args.no_report:
        try:
            npass, ncount = make_report(outdir, campaign, runs, ref, meta, args.reference)
            written.append("report.md")
            note(f"report.md: {npass} of {ncount} values within tolerance")
        except DataError as e:
            note(str(e))
            errors.append(str(e))
    note("wrote " + (", ".join(written) if written else "nothing") + f" in {outdir}")
    if errors:
        note(f"{len(errors)} malformed input(s); exit status 1")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
