"""reproduce's laser/ study: the runs read from the summaries' laser section, the table, the report
section (its sentences computed from the data), the figure and the command line."""

import csv
import math
import os

import pytest

import synthetic
from conftest import run_cli
from dedstream import io, laser_study as ls
from dedstream import report
from dedstream.figures import laser_study as laser_figure


@pytest.fixture(scope="module")
def root(tmp_path_factory):
    r = tmp_path_factory.mktemp("laser")
    synthetic.write_laser_study(str(r))
    return r


@pytest.fixture(scope="module")
def campaign(root):
    return io.read_reproduce(str(root)).campaigns["laser"]


def test_every_point_is_read_with_its_rate_power_contacts_and_laser_measures(campaign):
    runs = ls.laser_runs(campaign)
    assert len(runs) == 3 * 3 * 2
    r = next(r for r in runs if r.rate == 50 and r.power_w == 1000 and not r.contacts)
    assert r.attenuation[13.0] == pytest.approx(1 - math.exp(-0.0098 * 50))
    assert r.attenuation[20.0] == pytest.approx(1 - math.exp(-0.022 * 50))
    assert r.melted[13.0] == pytest.approx(0.1 - 0.025)
    assert r.temperature_p50[13.0] == pytest.approx(300 + 50 - 5)
    assert r.temperature_p90[13.0] == pytest.approx(600 + 1200 - 250)
    assert r.energy_balance == pytest.approx(-5e-5)
    assert r.grains == 2000
    assert ls.standoffs(runs) == [13.0, 20.0]
    assert {x.contacts for x in runs} == {True, False}


def test_a_run_without_the_laser_section_is_malformed(tmp_path):
    def no_laser(values):
        s = synthetic.laser_summary(values)
        del s["laser"]
        return s
    synthetic.write_study(str(tmp_path), "laser", synthetic.LASER_AXES, no_laser)
    c = io.read_reproduce(str(tmp_path)).campaigns["laser"]
    with pytest.raises(io.DataError, match="no laser section"):
        ls.laser_runs(c)


def test_the_section_tabulates_contacts_on_and_off_and_says_what_the_data_shows(campaign):
    text = "\n".join(ls.laser_section(campaign))
    assert "## The laser in the powder stream (laser/)" in text
    assert "18 runs (2 000 grains each)" in text.replace("\u2009", " ")
    on = 1 - math.exp(-0.0098 * 1.03 * 50)
    off = 1 - math.exp(-0.0098 * 50)
    # the 50 g/min, 1 kW row: attenuation at 13 and 20 mm, p50, p90, melted, energy balance
    a20 = 1 - math.exp(-0.022 * 50)
    row = (f"| 50 | 1 | {on:.3f} / {off:.3f} | {a20:.3f} / {a20:.3f} | 345 / 345 | 1553 / 1550 | "
           f"{0.1 - 0.025 + 0.004:.3f} / {0.1 - 0.025:.3f} | -5.0e-05 |")
    assert row in text
    # Beer-Lambert: tau = 0.0098 * 1.03 * rate exactly, proportional within 0.0 %
    taus = ", ".join(f"{0.0098 * 1.03 * r:.3f}" for r in (10, 30, 50))
    assert f"τ = −ln(1 − attenuation) is {taus} at 10, 30, 50 g/min" in text
    assert "τ/ṁ spreads by 0.0 % over the rates" in text
    assert "it does not depend on the power (the runs of a rate share their grains)" in text
    # collisions: the relative change of the attenuation over the rates, and the melted fraction's at 1 kW
    rel = [100 * ((1 - math.exp(-0.0098 * 1.03 * r)) / (1 - math.exp(-0.0098 * r)) - 1) for r in (10, 30, 50)]
    assert f"by {min(rel):+.1f} … {max(rel):+.1f} % of itself" in text
    assert f"({on:.3f} with, {off:.3f} without contacts at 50 g/min)" in text
    assert "melted mass fraction at 1 kW by +0.004" in text
    # the power: melted fraction ranges at 0.5 and 2 kW (contacts on), p90 at 2 kW
    lo = (0.001 - 0.025 + 0.004, 0.001 - 0.005 + 0.004)
    hi = (0.22 - 0.025 + 0.004, 0.22 - 0.005 + 0.004)
    assert f"{lo[0]:.3f}–{lo[1]:.3f} at 0.5 kW, {hi[0]:.3f}–{hi[1]:.3f} at 2 kW" in text
    assert f"arrives at {600 + 2400 - 250 + 3:.0f}–{600 + 2400 - 50 + 3:.0f} K at 2 kW" in text
    assert "|residual| ≤ 5.0e-05 in every run" in text


def test_the_report_writes_the_section_only_when_asked(root):
    rep = io.read_reproduce(str(root))
    lines, _, _ = report.build(rep, studies=["laser"])
    assert "## The laser in the powder stream (laser/)" in lines
    lines, _, _ = report.build(rep)
    assert "## The laser in the powder stream (laser/)" not in lines


def test_the_figure_draws_attenuation_against_rate_and_the_heating_against_power(campaign):
    runs = ls.laser_runs(campaign)
    figure = laser_figure.draw(runs)
    axes = figure.axes
    assert len(axes) == 4
    a, b, c, d = axes
    assert "feed rate" in a.get_xlabel() and "[g/min]" in a.get_xlabel()
    assert "[–]" in a.get_ylabel()
    assert all("[kW]" in ax.get_xlabel() for ax in (b, c, d))
    assert "[K]" in c.get_ylabel() and "[K]" in d.get_ylabel()
    # (a): two stand-offs x contacts on / off, at 1 kW; off dashed
    assert len(a.lines) == 4
    assert sorted(line.get_linestyle() for line in a.lines) == ["-", "-", "--", "--"]
    solid = [line for line in a.lines if line.get_linestyle() == "-"]
    assert list(solid[0].get_xdata()) == [10, 30, 50]
    assert solid[0].get_ydata()[-1] == pytest.approx(1 - math.exp(-0.0098 * 1.03 * 50))
    # (b): one line per rate and contact setting, the melted fraction against the power in kW
    assert len(b.lines) == 6
    assert list(b.lines[0].get_xdata()) == [0.5, 1.0, 2.0]
    assert b.lines[0].get_ydata()[1] == pytest.approx(0.1 - 0.005 + 0.004)
    # (d): p90 at 2 kW, 50 g/min, contacts off
    assert d.lines[-1].get_ydata()[-1] == pytest.approx(600 + 2400 - 250)
    laser_figure.style.pyplot().close(figure)


def test_the_command_line_draws_the_study_and_writes_its_table(root, tmp_path):
    out = tmp_path / "laser_out"
    proc = run_cli(root, "--studies", "laser", "--out", out, "--dpi", "50", "--figures", "4")
    assert proc.returncode == 0, proc.stderr
    assert os.path.getsize(out / "laser.png") > 0
    with open(out / "laser" / "laser_table.csv", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 18
    assert {r["contacts"] for r in rows} == {"on", "off"}
    assert "## The laser in the powder stream (laser/)" in (out / "report.md").read_text()
    default = run_cli(root, "--out", tmp_path / "default", "--dpi", "50", "--figures", "4")
    assert default.returncode == 0, default.stderr
    assert not (tmp_path / "default" / "laser.png").exists()


def test_the_standard_errors_are_read_tabulated_and_told(campaign, tmp_path):
    runs = ls.laser_runs(campaign)
    r = next(r for r in runs if r.rate == 50 and r.power_w == 1000 and r.contacts)
    assert r.attenuation_se[13.0] == pytest.approx(0.007)
    assert math.isnan(r.attenuation_se[20.0])                  # null in the summary
    assert r.melted_se == {13.0: 0.003, 20.0: 0.004}
    assert r.temperature_p50_se[13.0] == pytest.approx(4.0) and r.temperature_p90_se[20.0] == 9.0
    path = ls.write_laser_table(runs, str(tmp_path / "laser_table.csv"))
    with open(path, encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    assert float(rows[0]["attenuation_se_13mm"]) == pytest.approx(0.003)   # 10 g/min
    assert float(rows[0]["melted_mass_fraction_se_20mm"]) == 0.004
    assert math.isnan(float(rows[0]["attenuation_se_20mm"]))
    text = "\n".join(ls.laser_section(campaign))
    assert "their standard errors are in the table and the figure's error bars" in text
    assert "are 0.0030–0.0070 on the attenuation and 0.0030–0.0030 on the melted mass fraction" in text
    change = math.exp(-0.0098 * 50) - math.exp(-0.0098 * 1.03 * 50)
    assert f"at 50 g/min, {change:+.4f}, is {change / math.hypot(0.007, 0.007):.1f} times" in text


def test_the_figure_draws_the_errors_as_bars_and_older_summaries_without(campaign, tmp_path):
    runs = ls.laser_runs(campaign)
    figure = laser_figure.draw(runs)
    a, b = figure.axes[0], figure.axes[1]
    bars = [c for c in a.collections if type(c).__name__ == "LineCollection"]
    assert len(bars) == 2          # 13 mm, contacts on and off (20 mm has none)
    segment = bars[0].get_segments()[-1]   # 50 g/min: attenuation ± 0.007
    assert segment[1][1] - segment[0][1] == pytest.approx(2 * 0.007)
    assert len(a.lines) == 4       # the lines as without errors
    assert len([c for c in b.collections if type(c).__name__ == "LineCollection"]) == 6
    assert "Error bars: ± each run's delete-a-group jackknife standard error" in figure.texts[-1].get_text()
    laser_figure.style.pyplot().close(figure)
    synthetic.write_study(str(tmp_path), "laser", synthetic.LASER_AXES,
                          lambda values: synthetic.laser_summary(values, errors=False))
    old = ls.laser_runs(io.read_reproduce(str(tmp_path)).campaigns["laser"])
    assert all(not r.attenuation_se and not r.melted_se for r in old)
    figure = laser_figure.draw(old)
    assert not [c for c in figure.axes[0].collections if type(c).__name__ == "LineCollection"]
    assert "No error bars" in figure.texts[-1].get_text()
    laser_figure.style.pyplot().close(figure)
    assert "The summaries give them no standard errors" in "\n".join(
        ls.laser_section(io.read_reproduce(str(tmp_path)).campaigns["laser"]))
