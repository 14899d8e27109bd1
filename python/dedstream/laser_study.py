"""reproduce's laser/ study: the laser in the powder stream at the default case.

Feed rates 10 ... 50 g/min, each under laser powers 0.5, 1 and 2 kW with contacts on and off
(campaign.json's variants "<P>w_contacts_on|off"); the six runs of a feed rate share one seed, so
the attenuation does not change with the power and the contacts' change is paired. Every measure
is the summary's `laser` section (docs/guide/laser.md), read from points/<id>.json; nothing of
the physics is computed here: the attenuation 1 − P(s)/P at each stand-off, the crossing grains'
temperature p50 / p90 and their melted mass fraction at the focus plane (the shallowest stand-off,
13 mm), and the energy balance (the relative residual of P = P(s) + absorbed + scattered at the
deepest plane). Summaries of results revision 9 on give each measure its delete-a-group jackknife
standard error (over 10 stretches of consecutive grains: docs/theory/laser.md); older ones read
as without errors (empty dicts), and what the report says about noise then rests on the paired
runs alone (contacts on and off see the same grains).
"""

import csv
import math
import os
from dataclasses import dataclass, field

from . import io
from .text import fmt_g, md_table, thousands

LASER = "laser"
RATE, POWER, CONTACTS = "process.deposition_rate_g_min", "laser.power_w", "contact.enabled"


@dataclass(frozen=True)
class LaserRun:
    """One point of the study: its feed rate [g/min], power [W], contacts, and the laser's measures."""
    rate: float
    power_w: float
    contacts: bool
    attenuation: dict        # stand-off [mm] -> 1 - P(s)/P
    temperature_p50: dict    # stand-off [mm] -> K
    temperature_p90: dict
    melted: dict             # stand-off [mm] -> melted mass fraction
    energy_balance: float
    grains: int
    # The standard errors, per stand-off as the measures (empty: a summary without them).
    attenuation_se: dict = field(default_factory=dict)
    temperature_p50_se: dict = field(default_factory=dict)
    temperature_p90_se: dict = field(default_factory=dict)
    melted_se: dict = field(default_factory=dict)


def _number(x):
    return float(x) if io.finite(x) else float("nan")


def _flag(x):
    if isinstance(x, bool):
        return x
    return str(x).strip().lower() in ("true", "1", "1.0")


def _per_plane(obj, where, name):
    if not isinstance(obj, dict) or not obj:
        raise io.DataError(f"{where}: the summary's laser section has no {name}")
    return {float(k): _number(v) for k, v in obj.items()}


def _errors(obj, member=None):
    """{stand-off: standard error} of a summary's error section (nan where null; {} without one)."""
    if not isinstance(obj, dict):
        return {}
    if member is None:
        return {float(k): _number(v) for k, v in obj.items()}
    return {float(k): _number((v or {}).get(member)) for k, v in obj.items()}


def laser_runs(c):
    """[LaserRun] in campaign order (feed rate, then power, contacts on before off)."""
    runs = []
    for p in c.points:
        where = f"{c.path}: point {', '.join(f'{k} = {fmt_g(v)}' for k, v in p.values.items())}"
        s = c.summary_of(p)
        la = s.get("laser")
        if not isinstance(la, dict):
            raise io.DataError(f"{where}: the summary has no laser section (a run without the laser)")
        temps = la.get("grain_temperature_k") or {}
        runs.append(LaserRun(
            rate=float(p.values.get(RATE, p.case.get(RATE))),
            power_w=float(p.values.get(POWER, p.case.get(POWER))),
            contacts=_flag(p.values.get(CONTACTS, p.case.get(CONTACTS, True))),
            attenuation=_per_plane(la.get("attenuation"), where, "attenuation"),
            temperature_p50={float(k): _number((v or {}).get("p50")) for k, v in temps.items()},
            temperature_p90={float(k): _number((v or {}).get("p90")) for k, v in temps.items()},
            melted=_per_plane(la.get("melted_mass_fraction"), where, "melted_mass_fraction"),
            energy_balance=_number(la.get("energy_balance")),
            grains=int(p.grains) if io.finite(p.grains) else 0,
            attenuation_se=_errors(la.get("attenuation_standard_error")),
            temperature_p50_se=_errors(la.get("grain_temperature_standard_error_k"), "p50"),
            temperature_p90_se=_errors(la.get("grain_temperature_standard_error_k"), "p90"),
            melted_se=_errors(la.get("melted_mass_fraction_standard_error"))))
    if not runs:
        raise io.DataError(f"{c.path}: no points")
    return runs


def standoffs(runs):
    return sorted({s for r in runs for s in r.attenuation})


def optical_depth(a):
    """tau = -ln(1 - attenuation) (Beer-Lambert); nan outside [0, 1)."""
    return -math.log(1.0 - a) if math.isfinite(a) and 0.0 <= a < 1.0 else float("nan")


# The table's measures per stand-off: (column stem, value dict, standard error dict) of a run.
_TABLE = (("attenuation", lambda r: r.attenuation, lambda r: r.attenuation_se),
          ("temperature_p50_k", lambda r: r.temperature_p50, lambda r: r.temperature_p50_se),
          ("temperature_p90_k", lambda r: r.temperature_p90, lambda r: r.temperature_p90_se),
          ("melted_mass_fraction", lambda r: r.melted, lambda r: r.melted_se))


def write_laser_table(runs, path):
    """laser/laser_table.csv: one row per run, every measure at every stand-off and its standard error
    ("attenuation_13mm", "attenuation_se_13mm"; nan for a summary without errors)."""
    so = standoffs(runs)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(["deposition_rate_g_min", "power_w", "contacts"]
                   + [f"{m}{e}_{fmt_g(s)}mm" for s in so for m, _, _ in _TABLE for e in ("", "_se")]
                   + ["energy_balance"])
        for r in runs:
            row = [fmt_g(r.rate), fmt_g(r.power_w), "on" if r.contacts else "off"]
            for s in so:
                for _, value, error in _TABLE:
                    row += [repr(value(r).get(s, math.nan)), repr(error(r).get(s, math.nan))]
            w.writerow(row + [repr(r.energy_balance)])
    return path


def _cell(on, off, digits):
    f = (lambda x: "—" if not math.isfinite(x) else f"{x:.{digits}f}")
    return f"{f(on)} / {f(off)}"


def _pair(runs):
    """{(rate, power): (on run, off run or None)}."""
    out = {}
    for r in runs:
        on, off = out.get((r.rate, r.power_w), (None, None))
        out[(r.rate, r.power_w)] = (r, off) if r.contacts else (on, r)
    return out


def _spread_percent(values):
    v = [x for x in values if math.isfinite(x)]
    if len(v) < 2 or min(v) <= 0:
        return float("nan")
    return 100.0 * (max(v) / min(v) - 1.0)


def findings(runs):
    """The sentences of what the table shows, computed from it (list of str)."""
    so = standoffs(runs)
    if not so:
        return []
    s0 = so[0]
    pairs = _pair(runs)
    rates = sorted({r.rate for r in runs})
    powers = sorted({r.power_w for r in runs})
    on = [r for r in runs if r.contacts]
    out = []
    # Beer-Lambert: tau / rate over the rates (contacts on, at every power: they coincide)
    tau_rate = {}
    for rate in rates:
        taus = [optical_depth(r.attenuation.get(s0, math.nan)) for r in on if r.rate == rate]
        taus = [t for t in taus if math.isfinite(t)]
        if taus:
            tau_rate[rate] = sum(taus) / len(taus)
    power_spread = max((max(vs) - min(vs) for vs in
                        ([r.attenuation.get(s0, math.nan) for r in on if r.rate == rate] for rate in rates)
                        if vs and all(math.isfinite(x) for x in vs)), default=float("nan"))
    if tau_rate:
        per_rate = [t / rate for rate, t in tau_rate.items() if rate > 0]
        taus = ", ".join(f"{t:.3f}" for t in tau_rate.values())
        out.append(f"the attenuation at {fmt_g(s0)} mm grows with the feed rate as Beer–Lambert's 1 − e^(−τ): "
                   f"τ = −ln(1 − attenuation) is {taus} at {', '.join(fmt_g(r) for r in tau_rate)} g/min, "
                   f"τ/ṁ spreads by {_spread_percent(per_rate):.1f} % over the rates (max/min − 1; 0 for τ "
                   f"proportional to the rate); "
                   + ("it does not depend on the power (the runs of a rate share their grains)"
                      if power_spread < 1e-9 else
                      f"it changes with the power by at most {power_spread:.3f} at one rate"))
    # collisions: the attenuation's change at the densest rate
    top = rates[-1]
    ref_power = powers[len(powers) // 2]
    pr = pairs.get((top, ref_power), (None, None))
    if pr[0] is not None and pr[1] is not None:
        a_on, a_off = pr[0].attenuation.get(s0, math.nan), pr[1].attenuation.get(s0, math.nan)
        m_on, m_off = pr[0].melted.get(s0, math.nan), pr[1].melted.get(s0, math.nan)
        rel = [100.0 * (p[0].attenuation.get(s0, math.nan) / p[1].attenuation.get(s0, math.nan) - 1.0)
               for (rate, power), p in pairs.items() if power == ref_power and p[0] and p[1]
               and p[1].attenuation.get(s0, 0) > 0]
        rel = [x for x in rel if math.isfinite(x)]
        out.append(f"collisions change the attenuation at {fmt_g(s0)} mm by "
                   f"{min(rel):+.1f} … {max(rel):+.1f} % of itself over the feed rates ({a_on:.3f} with, "
                   f"{a_off:.3f} without contacts at {fmt_g(top)} g/min), and the melted mass fraction at "
                   f"{fmt_g(ref_power / 1000)} kW by {m_on - m_off:+.3f} there ({m_on:.3f} / {m_off:.3f})")
    # the power: melted fraction at the lowest and highest power over the rates
    def melted_range(power):
        v = [r.melted.get(s0, math.nan) for r in on if r.power_w == power]
        v = [x for x in v if math.isfinite(x)]
        return (min(v), max(v)) if v else (float("nan"), float("nan"))
    lo, hi = melted_range(powers[0]), melted_range(powers[-1])
    p90 = [r.temperature_p90.get(s0, math.nan) for r in on if r.power_w == powers[-1]]
    p90 = [x for x in p90 if math.isfinite(x)]
    out.append(f"the melted mass fraction at {fmt_g(s0)} mm grows with the power: {lo[0]:.3f}–{lo[1]:.3f} at "
               f"{fmt_g(powers[0] / 1000)} kW, {hi[0]:.3f}–{hi[1]:.3f} at {fmt_g(powers[-1] / 1000)} kW over the "
               f"feed rates (contacts on)"
               + (f"; the hottest tenth (p90) arrives at {min(p90):.0f}–{max(p90):.0f} K at "
                  f"{fmt_g(powers[-1] / 1000)} kW" if p90 else ""))
    said = _error_findings(runs, s0, pairs, top, ref_power)
    if said:
        out.append(said)
    eb = [abs(r.energy_balance) for r in runs if math.isfinite(r.energy_balance)]
    if eb:
        out.append(f"the energy balance closes to |residual| ≤ {max(eb):.1e} in every run")
    return out


def _finite(values):
    return [x for x in values if math.isfinite(x)]


def _error_findings(runs, s0, pairs, top, ref_power):
    """The sentence on the runs' own standard errors at s0 (None when the summaries have none)."""
    a_se = _finite(r.attenuation_se.get(s0, math.nan) for r in runs)
    m_se = _finite(r.melted_se.get(s0, math.nan) for r in runs)
    if not a_se or not m_se:
        return None
    said = (f"the runs' own standard errors at {fmt_g(s0)} mm (delete-a-group jackknife over 10 stretches of "
            f"grains) are {min(a_se):.4f}–{max(a_se):.4f} on the attenuation and {min(m_se):.4f}–{max(m_se):.4f} on "
            f"the melted mass fraction")
    on, off = pairs.get((top, ref_power), (None, None))
    if on is not None and off is not None:
        change = on.attenuation.get(s0, math.nan) - off.attenuation.get(s0, math.nan)
        se = math.hypot(on.attenuation_se.get(s0, math.nan), off.attenuation_se.get(s0, math.nan))
        if math.isfinite(change) and math.isfinite(se) and se > 0:
            said += (f"; the collisions' change of the attenuation at {fmt_g(top)} g/min, {change:+.4f}, is "
                     f"{abs(change) / se:.1f} times the two runs' errors in quadrature (so at least that many of "
                     f"the difference's own: the paired runs share their grains' entries)")
    return said


def _case_words(c):
    """The case the study runs, from campaign.json's base (the default case unless --set changed it)."""
    def get(key, unit=""):
        v = c.fixed(key)
        return None if v is None else f"{fmt_g(v)}{unit}"
    parts = [("φ_g = ", get("process.carrier_gas_l_min", " L/min")), ("r_p = ", get("powder.radius_um", " µm")),
             ("dispersion ", get("process.dispersion")), ("nozzle ", get("nozzle.preset"))]
    beam = [("", get("laser.profile")), ("waist diameter ", get("laser.waist_diameter_mm", " mm")),
            ("focus at z = ", get("laser.focus_z_mm", " mm")), ("M² = ", get("laser.m2"))]
    words = ", ".join(f"{w}{v}" for w, v in parts if v is not None)
    beam_words = ", ".join(f"{w}{v}" for w, v in beam if v is not None)
    return words + (f"; the beam: {beam_words}" if beam_words else "")


def laser_section(c):
    """report.md's section of the laser study (lines)."""
    runs = laser_runs(c)
    so = standoffs(runs)
    s0 = so[0]
    deep = so[-1]
    grains = sorted({r.grains for r in runs})
    pairs = _pair(runs)
    L = ["## The laser in the powder stream (laser/)", "",
         f"{len(runs)} runs ({', '.join(thousands(g) for g in grains)} grains each) of the default case "
         f"({_case_words(c)}) at feed rates "
         f"{', '.join(fmt_g(r) for r in sorted({r.rate for r in runs}))} g/min, each under laser powers "
         f"{', '.join(fmt_g(p / 1000) for p in sorted({r.power_w for r in runs}))} kW with contacts on and off. "
         "The six runs of a feed rate share one seed. Measures: the summary's `laser` section; cells are "
         "contacts on / off" + ("; their standard errors are in the table and the figure's error bars"
                                 if any(r.attenuation_se for r in runs) else ". The summaries give them no "
                                 "standard errors") + ". Table: `laser/laser_table.csv`; figure: `laser.png`.", ""]
    header = ["ṁ [g/min]", "P [kW]", f"attenuation {fmt_g(s0)} mm", f"attenuation {fmt_g(deep)} mm",
              f"T p50 {fmt_g(s0)} mm [K]", f"T p90 {fmt_g(s0)} mm [K]", f"melted mass fraction {fmt_g(s0)} mm",
              "energy balance (on)"]
    rows = []
    nan = float("nan")
    for (rate, power), (on, off) in pairs.items():
        get = (lambda r, d, s: d(r).get(s, nan) if r is not None else nan)
        row = [fmt_g(rate), fmt_g(power / 1000)]
        for d, s, digits in ((lambda r: r.attenuation, s0, 3), (lambda r: r.attenuation, deep, 3),
                             (lambda r: r.temperature_p50, s0, 0), (lambda r: r.temperature_p90, s0, 0),
                             (lambda r: r.melted, s0, 3)):
            row.append(_cell(get(on, d, s), get(off, d, s), digits))
        eb = on.energy_balance if on is not None else nan
        row.append("—" if not math.isfinite(eb) else f"{eb:.1e}")
        rows.append(row)
    L += [md_table(header, rows), "", "What it shows:", ""]
    said = findings(runs)
    L += [f"- {x};" if i < len(said) - 1 else f"- {x}." for i, x in enumerate(said)]
    return L + [""]
