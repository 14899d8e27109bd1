"""reproduce's gas/ study: the collided / never-collided split from the per-grain files, the pairing of
runs with and without gas, the table, the report section, the figure and the command line."""

import csv
import math
import os

import numpy as np
import pytest

import synthetic
from conftest import run_cli
from dedstream import gas_study as gs
from dedstream import io, studies
from dedstream.figures import cli
from dedstream.figures import gas_study as gas_figure
from dedstream.figures import style


@pytest.fixture(scope="module")
def root(tmp_path_factory):
    r = tmp_path_factory.mktemp("gas")
    synthetic.write_gas_study(str(r))
    return r


@pytest.fixture(scope="module")
def campaign(root):
    return io.read_reproduce(str(root)).campaigns["gas"]


def _run(c, name):
    return next(r for r in c.runs if r.name == name)


def test_a_grain_has_collided_at_a_plane_when_one_of_its_contacts_lies_above_it(campaign):
    none = _run(campaign, "fig78_medium.gas_none.open")
    jets = _run(campaign, "fig78_medium.gas_jets.open")
    assert set(np.flatnonzero(gs.collided_before(none, 13))) == {0, 1}
    assert set(np.flatnonzero(gs.collided_before(none, 20))) == {0, 1, 2, 3}     # the contact at 15 mm
    assert set(np.flatnonzero(gs.collided_before(jets, 13))) == {0, 1, 4, 5}
    # the count is the collided fraction's
    assert gs.collided_before(none, 20).mean() == none.summary["collided_fraction"]["20"]


def _d86_by_hand(radii_mm):
    """The library's d86 of equal masses on a line: 2 × the radius about the centroid holding 86.5 %."""
    x = np.asarray(radii_mm)
    r = np.sort(np.abs(x - x.mean()))
    k = math.ceil(0.865 * len(r) * (1 - 1e-9)) - 1
    return 2 * r[k]


def test_the_split_measures_are_the_work_planes_definitions_over_each_group(campaign):
    run = _run(campaign, "fig78_medium.gas_none.open")
    v = gs.split_measures(run, [13.0, 20.0])
    x_mm = np.array([synthetic.gas_radius_m(g, "none") * 1e3 for g in range(synthetic.GAS_GRAINS)])
    never = np.ones(synthetic.GAS_GRAINS, dtype=bool)
    never[[0, 1]] = False
    assert v[gs.GasMeasure("d86", 13.0, "all")][0] == pytest.approx(_d86_by_hand(x_mm), rel=1e-12)
    assert v[gs.GasMeasure("d86", 13.0, "never")][0] == pytest.approx(_d86_by_hand(x_mm[never]), rel=1e-12)
    # η(1 mm): the group's mass inside 0.5 mm of the axis over the group's inserted mass
    assert v[gs.GasMeasure("eta", 13.0, "never")][0] == pytest.approx(np.sum(x_mm[never] <= 0.5) / never.sum())
    assert v[gs.GasMeasure("eta", 13.0, "collided")][0] == 1.0
    assert v[gs.GasMeasure("centroid", 20.0, "collided")][0] == pytest.approx(x_mm[[0, 1, 2, 3]].mean())
    # bootstrap SEs: finite, and of the size of the binomial one for η
    se = v[gs.GasMeasure("eta", 13.0, "all")][1]
    p = np.mean(x_mm <= 0.5)
    binomial = math.sqrt(p * (1 - p) / synthetic.GAS_GRAINS)
    assert 0.6 * binomial < se < 1.4 * binomial


def test_the_wall_runs_split_the_rebound_angles_by_the_wall_rebounded_grains(campaign):
    run = _run(campaign, "fig78_medium.gas_none.wall13")
    v = gs.rebound_split(run)
    assert v[gs.GasMeasure("rebound_stream")][0] == pytest.approx(np.mean([10, 20, 30, 40]))
    assert v[gs.GasMeasure("rebound_wall")][0] == pytest.approx(np.mean([50, 70, 60, 80]))
    assert v[gs.GasMeasure("rebound_wall")][1] == pytest.approx(np.std([50, 70, 60, 80], ddof=1) / math.sqrt(2))
    assert v[gs.GasMeasure("wall_contact_z")][0] == pytest.approx(12.0)


def test_runs_with_and_without_gas_are_compared_only_when_they_share_seed_and_grains(tmp_path):
    synthetic.write_gas_study(str(tmp_path), seeds={"fig78_medium": 99, "fig4_2lmin_75um": 12})
    c = io.read_reproduce(str(tmp_path)).campaigns["gas"]
    with pytest.raises(io.DataError, match="fig78_medium .*differ in seed or grains"):
        gs.gas_changes(gs.gas_runs(c))


def test_the_pairs_bootstrap_shares_its_resamples(campaign):
    changes = gs.gas_changes(gs.gas_runs(campaign))
    ch = next(ch for ch in changes if ch.measure == gs.GasMeasure("d86", 20.0, "all") and ch.substrate == gs.OPEN)
    # every grain moves to half its radius with jets: the paired replicates' differences are the
    # replicates' d86 halved, so the paired SE is half the one run's SE, less than the combined one
    assert ch.paired_se == pytest.approx(ch.none_se / 2, rel=1e-9)
    assert ch.paired_se < ch.se


def test_the_table_holds_both_values_the_difference_and_the_combined_error(campaign, tmp_path):
    changes = gs.gas_changes(gs.gas_runs(campaign))
    path = gs.write_gas_table(changes, str(tmp_path / "gas" / "gas_table.csv"))
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(changes) == 2 * (2 + 1 + 3 * 2 * 3) + 2 * 8
    caught = next(r for r in rows if r["point"] == "fig78_medium" and r["measure"] == "caught_mass_fraction")
    se0, se1 = math.sqrt(0.3 * 0.7 / 40), math.sqrt(0.45 * 0.55 / 40)
    assert float(caught["value_none"]) == 0.3 and float(caught["value_jets"]) == 0.45
    assert float(caught["delta"]) == pytest.approx(0.15)
    assert float(caught["delta_standard_error"]) == pytest.approx(math.hypot(se0, se1))
    assert float(caught["delta_over_se"]) == pytest.approx(0.15 / math.hypot(se0, se1))
    assert caught["beyond_3_se"] == "no" and caught["paired_delta_standard_error"] == ""
    d86 = next(r for r in rows if r["substrate"] == "open" and r["measure"] == "d86_mm_20mm_never")
    assert d86["group"] == "never" and d86["beyond_3_se"] == "yes"


def test_the_section_counts_what_gas_changes_beyond_three_standard_errors(campaign):
    changes = gs.gas_changes(gs.gas_runs(campaign))
    text = "\n".join(gs.gas_section(campaign))
    n_sig = sum(ch.beyond for ch in changes)
    assert f"{n_sig} of {len(changes)} differences exceed 3 SE." in text
    counts = gs.group_counts(changes)
    assert counts["collided"][0] == 0 and counts["never"][0] > 0
    assert (f"all grains {counts['all'][0]} of 12, collided grains 0 of 12, never-collided grains "
            f"{counts['never'][0]} of 12") in text
    assert "- caught mass fraction (melt pool) (with the wall): beyond 3 SE at none of 2 points." in text
    assert ("- d86 at 20 mm [mm], never-collided grains (open): beyond 3 SE at 2 of 2 points (all Δ < 0; "
            "-0.825 to -0.825; at Fig. 7/8, medium, 2 L/min, 75 µm).") in text
    assert "| collided fraction within 13 mm | 0.0500 ± 0.0487 |" in text     # the values without gas
    assert "8 runs (40 grains per open run, 40 per run with the wall)" in text


def test_the_figure_fills_what_exceeds_three_standard_errors_and_its_legends_cover_no_data(campaign):
    runs = gs.gas_runs(campaign)
    changes = gs.gas_changes(runs)
    figure = gas_figure.draw(campaign, runs, changes)
    style.freeze_layout(figure)
    axes = [ax for ax in figure.axes if ax.get_visible()]
    assert len(axes) == 6
    spec = gas_figure.panels(changes)
    by = {(ch.point, ch.substrate, ch.measure): ch for ch in changes}
    for ax, (_, _, series) in zip(axes, spec):
        want = [by[(p, s, m)] for _, s, m in series for p in synthetic.GAS_POINTS if (p, s, m) in by]
        filled = sum(len(line.get_xdata()) for line in ax.lines if line.get_gid() == "beyond")
        hollow = sum(len(line.get_xdata()) for line in ax.lines if line.get_gid() == "within")
        assert filled == sum(ch.beyond for ch in want) and filled + hollow == len(want)
        legend = ax.get_legend().get_window_extent()
        assert legend.y1 <= ax.get_window_extent().y0     # below the axes: it hides no point
    style.pyplot().close(figure)


def test_gas_is_a_study_of_the_command_line_but_not_in_its_default(root, tmp_path):
    assert cli.parse_studies("gas") == ["gas"] and "gas" in cli.parse_studies("all")
    assert "gas" not in studies.DEFAULT_STUDIES
    out = tmp_path / "out"
    proc = run_cli(root, "--studies", "gas", "--out", out, "--dpi", "50", "--figures", "4")
    assert proc.returncode == 0, proc.stderr
    assert os.path.getsize(out / "gas.png") > 0 and os.path.getsize(out / "gas" / "gas_table.csv") > 0
    assert "## The carrier gas the paper leaves out (gas/)" in (out / "report.md").read_text()
    default = run_cli(root, "--out", tmp_path / "default", "--dpi", "50", "--figures", "4")
    assert default.returncode == 0, default.stderr
    assert not (tmp_path / "default" / "gas.png").exists()
    assert "(gas/)" not in (tmp_path / "default" / "report.md").read_text()


def test_the_gas_runs_are_never_taken_for_the_fig7_8_runs(root):
    assert io.read_reproduce(str(root)).run_set() is None
