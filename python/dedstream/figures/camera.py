"""The camera's view of a run (output "camera"): camera_side.png, the transmitted light e^(−τ) of a
backlit camera looking along +y, from camera_side.csv (x_mm, z_mm, optical_depth), with a mm scale bar
and the summary's widths at 14 % of each stand-off row's peak optical depth (with their jackknife standard
errors as error bars)."""

import math
import os

import numpy as np

from .. import io
from . import style, workplane

HEADER = ["x_mm", "z_mm", "optical_depth"]
FIELD_MARGIN_MM = 1.0     # the field of view: the shadow's extent (1 % of its peak) plus this either side


def read_image(run):
    """(x_mm centres, z_mm centres, tau[row, column]) of a run's camera_side.csv."""
    path = os.path.join(run.path, "camera_side.csv")
    if not os.path.isfile(path):
        raise io.UsageError(f"{run.path}: no camera_side.csv (add `--output camera`)")
    with open(path, encoding="utf-8") as f:
        header = [h.strip() for h in f.readline().strip().split(",")]
    if header != HEADER:
        raise io.DataError(f"{path}: header {','.join(header)} (expected {','.join(HEADER)})")
    try:
        a = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2, dtype=float)
    except ValueError as e:
        raise io.DataError(f"{path}: malformed ({e})") from None
    if a.shape[0] == 0 or a.shape[1] != 3:
        raise io.DataError(f"{path}: no pixels")
    x, z = np.unique(a[:, 0]), np.unique(a[:, 1])
    if x.size * z.size != a.shape[0]:
        raise io.DataError(f"{path}: {a.shape[0]} rows, not a full grid of {x.size} x {z.size} pixels")
    tau = a[:, 2].reshape(z.size, x.size)   # written row by row from the top
    if not np.all(np.isfinite(tau)) or np.any(tau < 0):
        raise io.DataError(f"{path}: an optical depth that is negative or not a number")
    return x, z, tau


def nice_bar_mm(field_mm):
    """A round scale-bar length near a fifth of the field."""
    for b in (5.0, 2.0, 1.0, 0.5, 0.2, 0.1):
        if b <= 0.25 * field_mm:
            return b
    return 0.05


def camera(runs, out, dpi=style.PNG_DPI, formats=style.FORMATS, log=style.QUIET, name="camera_side"):
    """The side view of each run (one panel each) saved as `name` in `out`; returns the paths written."""
    figure = draw(runs)
    paths = style.save(figure, out, name, dpi, formats)
    style.pyplot().close(figure)
    log.info(f"{name}: {len(runs)} run(s)")
    return paths


def draw(runs):
    """The figure of the side views: a panel per run, the caption last."""
    images = [read_image(r) for r in runs]
    plt = style.pyplot()
    n = len(runs)
    figure, axes = plt.subplots(1, n, figsize=(3.4 * n + 0.6, 4.6), squeeze=False, constrained_layout=True)
    notes = []
    for i, (r, (x, z, tau)) in enumerate(zip(runs, images)):
        ax = axes[0][i]
        pixel = float(x[1] - x[0]) if x.size > 1 else float(r.summary.get("camera", {}).get("pixel_mm", 0.05))
        peak = float(tau.max())
        seen = np.nonzero(tau.max(axis=0) >= 0.01 * peak)[0] if peak > 0 else np.array([], dtype=int)
        half = max(abs(x[seen[0]]), abs(x[seen[-1]])) + FIELD_MARGIN_MM if seen.size else x.max()
        half = min(half, float(np.abs(x).max()) + 0.5 * pixel)
        depth = workplane.shown_depth_mm([r])
        light = np.exp(-tau)
        darkest = float(light.min())
        # The grey scale spans the image's own range (the camera's exposure), said on the colour bar.
        lo = min(darkest, 0.98)
        shown = ax.imshow(light, cmap="gray", vmin=lo, vmax=1.0, interpolation="nearest", origin="upper",
                          extent=(x[0] - 0.5 * pixel, x[-1] + 0.5 * pixel, z[-1] + 0.5 * pixel, z[0] - 0.5 * pixel),
                          aspect="equal")
        ax.set_xlim(-half, half)
        ax.set_ylim(min(depth, z[-1] + 0.5 * pixel), z[0] - 0.5 * pixel)
        ax.set_xlabel("x [mm]")
        if i == 0:
            ax.set_ylabel("z [mm], down from the outlets")
        ax.set_title(f"({style.letters(n)[i]}) {workplane.run_label(r, runs)}" if n > 1 else "side view, backlit")
        bar = nice_bar_mm(2 * half)
        x0, y0 = -half + 0.08 * half, min(depth, z[-1]) - 0.05 * (min(depth, z[-1]) - z[0])
        ax.plot([x0, x0 + bar], [y0, y0], color="#c0143c", linewidth=2.5, solid_capstyle="butt")
        ax.text(x0 + 0.5 * bar, y0 - 0.015 * depth, f"{style.fmt_g(bar)} mm", ha="center", va="bottom",
                color="#c0143c", fontsize=8)
        widths = {float(k): v for k, v in r.summary.get("camera", {}).get("width14_mm", {}).items()}
        errors = {float(k): v for k, v in r.summary.get("camera", {}).get("width14_standard_error_mm", {}).items()}
        marked = []
        for s in workplane.standoffs_mm(r):
            w = next((v for k, v in widths.items() if abs(k - s) < 1e-9), None)
            if w is None or not math.isfinite(w) or s > depth:
                continue
            se = next((v for k, v in errors.items() if abs(k - s) < 1e-9), None)
            se = se if se is not None and math.isfinite(se) else None   # older summaries have none
            row = tau[int(np.argmin(np.abs(z - s)))]
            above = np.nonzero(row >= 0.14 * row.max())[0]
            left, right = x[above[0]] - 0.5 * pixel, x[above[-1]] + 0.5 * pixel
            ax.annotate("", xy=(left, s), xytext=(right, s), annotation_clip=False,
                        arrowprops=dict(arrowstyle="|-|", color="#1f5fbf", linewidth=1.0, mutation_scale=3))
            if se is not None:   # the width's standard error shared by its two edges: ± se / 2 at each
                ax.errorbar([left, right], [s, s], xerr=0.5 * se, fmt="none", ecolor="#1f5fbf", elinewidth=0.8,
                            capsize=2)
            label = f"{w:.2f} ± {se:.2f} mm" if se is not None else f"{w:.2f} mm"
            if right + 0.45 * half < half:     # room on the right of the bar
                ax.text(right + 0.03 * half, s, label, va="center", ha="left", color="#1f5fbf", fontsize=7.5)
            else:                              # a wide bar: the label above its middle, inside the panel
                ax.text(0.5 * (left + right), s - 0.01 * depth, label, va="bottom", ha="center", color="#1f5fbf",
                        fontsize=7.5)
            marked.append(f"{style.fmt_g(s)} mm: {label}")
        bar_ = figure.colorbar(shown, ax=ax, shrink=0.8, pad=0.02)
        bar_.set_label("transmitted light $e^{-\\tau}$")
        notes.append(f"{workplane.run_label(r, runs) + ': ' if n > 1 else 'The '}largest optical depth τ {peak:.3g}, "
                     f"{style.fmt_g(pixel)} mm pixels" + (f"; width at 14 % of the row's peak τ at {'; '.join(marked)}"
                                                          if marked else ""))
    style.add_caption(figure, f"{style.runs_caption(runs)}. What a camera beside the stream sees against a back "
                              "light, averaged over time: the light e^(−τ) that passes the grains' shadows, τ(x, z) = "
                              "Q Σ πr² t(x, z) / (T Δx Δz) (t the time a grain's centre is over the pixel, T the time "
                              "the imaged grains stand for). The grey scale spans the image's darkest pixel to full "
                              "light; the field of view is the shadow's extent plus 1 mm. Blue bars: the stream's "
                              "width between the outermost pixels at ≥ 14 % of the row's largest τ (± its delete-a-group "
                              "jackknife standard error, half at each edge, when the run has one). "
                              + ". ".join(notes) + ".")
    return figure
