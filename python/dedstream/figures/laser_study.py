"""laser.png: the laser study (reproduce's laser/), the default case with the laser.

(a) the attenuation 1 − P(s)/P against the feed rate at each stand-off (colour), at the middle
power (the attenuation does not depend on the power: the runs of a rate share their grains);
(b) the melted mass fraction, (c) the median and (d) the 90th-percentile arrival temperature at
the focus plane (13 mm) against the laser power, one colour per feed rate. Contacts on: solid
lines and filled markers; off: dashed lines and open markers. Error bars: ± each run's
delete-a-group jackknife standard error (summaries of results revision 9 on; older ones draw
without).
"""

import math
import os

from .. import io
from .. import laser_study as ls
from . import style

MARKER_PT = 4.0


def _campaign(source):
    if isinstance(source, io.Campaign):
        return source
    k = io.kind(source)
    return io.read_sweep(source, ls.LASER if k == "reproduce" else None)


def laser(source, out=None, dpi=style.PNG_DPI, formats=style.FORMATS, log=style.QUIET):
    """laser.png/.pdf and laser/laser_table.csv (in the campaign directory when drawn into the reproduce
    directory); returns the paths."""
    c = _campaign(source)
    out = out or (os.path.dirname(os.path.normpath(c.path)) if c.described else c.path)
    runs = ls.laser_runs(c)
    figure = draw(runs)
    paths = style.save(figure, out, "laser", dpi, formats)
    style.pyplot().close(figure)
    paths.append(ls.write_laser_table(runs, os.path.join(out, ls.LASER, "laser_table.csv")))
    log.info(f"laser: {len(runs)} runs")
    return paths


def _line(ax, xs, ys, colour, contacts, label, errors=None):
    """The line of (x, y) where y is finite, with ± errors (one per point, nan: none) as bars without caps."""
    errors = errors if errors is not None else [math.nan] * len(ys)
    pts = [(x, y, e) for x, y, e in zip(xs, ys, errors) if math.isfinite(y)]
    if not pts:
        return
    ax.plot([p[0] for p in pts], [p[1] for p in pts], color=colour, linestyle="-" if contacts else "--",
            marker="o" if contacts else "s", markersize=MARKER_PT, markerfacecolor=colour if contacts else "white",
            label=label)
    bars = [p for p in pts if math.isfinite(p[2])]
    if bars:
        ax.errorbar([p[0] for p in bars], [p[1] for p in bars], yerr=[p[2] for p in bars], fmt="none",
                    ecolor=colour, elinewidth=0.8, capsize=0)


def draw(runs):
    """The figure (matplotlib Figure) of the study's runs."""
    plt = style.pyplot()
    from matplotlib.lines import Line2D
    so = ls.standoffs(runs)
    s0 = so[0]
    rates = sorted({r.rate for r in runs})
    powers = sorted({r.power_w for r in runs})
    ref_power = powers[len(powers) // 2]
    figure, axes = plt.subplots(2, 2, figsize=(7.0, 5.6), layout="constrained")
    (a, b), (cc, d) = axes
    for i, s in enumerate(so):
        colour = style.SERIES_COLOURS[i % style.MAX_SERIES]
        for contacts in (True, False):
            sel = sorted((r for r in runs if r.power_w == ref_power and r.contacts == contacts), key=lambda r: r.rate)
            _line(a, [r.rate for r in sel], [r.attenuation.get(s, math.nan) for r in sel], colour, contacts,
                  f"{style.fmt_g(s)} mm" if contacts else None, [r.attenuation_se.get(s, math.nan) for r in sel])
    a.set_xlabel("feed rate ṁ [g/min]")
    a.set_ylabel("attenuation 1 − P(s)/P [–]")
    a.set_title(f"(a) attenuation, P = {style.fmt_g(ref_power / 1000)} kW")
    a.legend(title="stand-off", loc="upper left", frameon=False)
    for ax, what, error, label, title in ((b, lambda r: r.melted, lambda r: r.melted_se, "melted mass fraction [–]",
                                           "melted mass fraction"),
                                          (cc, lambda r: r.temperature_p50, lambda r: r.temperature_p50_se,
                                           "arrival temperature p50 [K]", "median arrival temperature"),
                                          (d, lambda r: r.temperature_p90, lambda r: r.temperature_p90_se,
                                           "arrival temperature p90 [K]", "90th-percentile arrival temperature")):
        for i, rate in enumerate(rates):
            colour = style.SERIES_COLOURS[i % style.MAX_SERIES]
            for contacts in (True, False):
                sel = sorted((r for r in runs if r.rate == rate and r.contacts == contacts), key=lambda r: r.power_w)
                _line(ax, [r.power_w / 1000 for r in sel], [what(r).get(s0, math.nan) for r in sel], colour,
                      contacts, f"{style.fmt_g(rate)} g/min" if contacts else None,
                      [error(r).get(s0, math.nan) for r in sel])
        ax.set_xlabel("laser power P [kW]")
        ax.set_ylabel(label)
        ax.set_title(f"({'bcd'[[b, cc, d].index(ax)]}) {title}, {style.fmt_g(s0)} mm")
        ax.set_xticks([p / 1000 for p in powers])
    b.legend(title="feed rate", loc="upper left", frameon=False, fontsize=7)
    style_handles = [Line2D([], [], color="0.3", linestyle="-", marker="o", markersize=MARKER_PT, label="contacts on"),
                     Line2D([], [], color="0.3", linestyle="--", marker="s", markersize=MARKER_PT,
                            markerfacecolor="white", label="contacts off")]
    cc.legend(handles=style_handles, loc="upper left", frameon=False, fontsize=7)
    grains = sorted({r.grains for r in runs})
    style.add_caption(figure, f"The default case with the laser: {len(runs)} runs of "
                      f"{', '.join(style.fmt_g(g) for g in grains)} grains; the runs of one feed rate share their "
                      "grains. " + ("Error bars: ± each run's delete-a-group jackknife standard error (10 "
                                    "stretches of consecutive grains)." if any(r.attenuation_se for r in runs) else
                                    "No error bars: the summaries give the laser's measures no standard errors."))
    return figure
