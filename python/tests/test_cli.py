"""python3 -m dedstream.figures on every kind of directory, and on what it must refuse."""

import csv
import os

import numpy as np

import synthetic
from conftest import run_cli

ALL_OUTPUTS = (["fig4.png", "fig4.pdf", "fig4.csv", "fig5.png", "fig5.pdf", "fig5.csv",
                "fig6.png", "fig6.pdf", "fig6.csv", "fig7.png", "fig7.pdf", "fig8.png", "fig8.pdf", "fig8.csv",
                "fig8_convergence.png", "fig8_convergence.csv", "report.md"]
               + [f"fig7_{d}_density.csv" for d in synthetic.DISPERSIONS])


def test_a_reproduce_directory_gives_every_output(reproduced):
    root, _, proc = reproduced
    assert proc.returncode == 0, proc.stderr
    for name in ALL_OUTPUTS:
        assert os.path.getsize(os.path.join(root, name)) > 0, name
    assert "report.md: 53 of 59 values within tolerance" in proc.stderr


def test_tidy_csv_of_fig4(reproduced):
    with open(os.path.join(reproduced[0], "fig4.csv")) as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["panel", "radius_um", "deposition_rate_g_min", "standoff_mm", "fraction", "stderr"]
    assert len(rows) == 4 * 2 * 2 * 2    # panels x radii x rates x stand-offs
    got = {(r["panel"], r["radius_um"], r["deposition_rate_g_min"], r["standoff_mm"]): float(r["fraction"])
           for r in rows}
    assert got[("fig4a", "15", "50", "20")] == 0.84
    assert got[("fig4b", "75", "50", "13")] == 0.05


def test_density_grid(reproduced):
    data = np.loadtxt(os.path.join(reproduced[0], "fig7_medium_density.csv"), delimiter=",", skiprows=1)
    assert data.shape == (200 * 200, 3)
    assert data[:, 2].max() == 1.0 and data[:, 2].min() >= 0.0


def test_fig8_csv_is_a_density_over_the_possible_angles(reproduced):
    with open(os.path.join(reproduced[0], "fig8.csv")) as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["angle_deg", "pdf_none", "pdf_medium", "pdf_strong"]
    a = np.array([float(r["angle_deg"]) for r in rows])
    assert a[0] == 0.0 and a[-1] >= 60.0
    for d in synthetic.DISPERSIONS:
        p = np.array([float(r[f"pdf_{d}"]) for r in rows])
        # every synthetic angle is below the plotted end: the reflected density integrates to 1 there
        assert abs(np.sum((p[1:] + p[:-1]) * np.diff(a)) / 2 - 1.0) < 5e-3, d


def test_a_plain_sweep_is_plotted(tmp_path):
    synthetic.make_plain_sweep(str(tmp_path))
    proc = run_cli(tmp_path, "--dpi", "60")
    assert proc.returncode == 0, proc.stderr
    for name in ("sweep.png", "sweep.pdf", "sweep.csv"):
        assert os.path.getsize(tmp_path / name) > 0
    assert not os.path.exists(tmp_path / "report.md")
    assert "values within tolerance" not in proc.stderr
    with open(tmp_path / "sweep.csv") as f:
        rows = list(csv.DictReader(f))
    assert list(rows[0]) == ["panel", "carrier_gas_l_min", "radius_um", "deposition_rate_g_min", "standoff_mm",
                             "fraction", "stderr"]
    assert len(rows) == 12 * 2


def test_a_sweep_axis_that_does_not_exist_is_refused(tmp_path):
    synthetic.make_plain_sweep(str(tmp_path))
    proc = run_cli(tmp_path, "--x", "powder.diameter_um")
    assert proc.returncode == 2
    assert "powder.diameter_um is not an axis of this sweep (allowed: process.carrier_gas_l_min, " \
           "powder.radius_um, process.deposition_rate_g_min)" in proc.stderr


def test_a_run_directory_gives_fig8(tmp_path):
    synthetic.write_run(str(tmp_path), "medium", np.random.default_rng(2), 14.0, samples=False)
    proc = run_cli(tmp_path, "--dpi", "60")
    assert proc.returncode == 0, proc.stderr
    assert os.path.getsize(tmp_path / "fig8.png") > 0 and not os.path.exists(tmp_path / "fig7.png")


def test_what_is_not_a_result_directory_exits_2(tmp_path):
    proc = run_cli(tmp_path)
    assert proc.returncode == 2
    assert "not a dedstream result directory" in proc.stderr
    proc = run_cli(tmp_path / "nope")
    assert proc.returncode == 2 and "not a directory" in proc.stderr


def test_bad_options_exit_2_naming_value_and_what_is_allowed(tmp_path):
    proc = run_cli(tmp_path, "--figures", "4,9")
    assert proc.returncode == 2 and "invalid value for --figures: 4,9 (allowed:" in proc.stderr
    proc = run_cli(tmp_path, "--dpi", "7")
    assert proc.returncode == 2 and "invalid value for --dpi: 7 (allowed: an integer from 50 to 2400)" in proc.stderr
    proc = run_cli(tmp_path, "--reference", tmp_path / "nope")
    assert proc.returncode == 2 and "invalid value for --reference" in proc.stderr


def test_quiet_prints_nothing_and_loud_says_what_it_wrote(tmp_path):
    synthetic.make_plain_sweep(str(tmp_path))
    quiet = run_cli(tmp_path, "--dpi", "50", "--quiet")
    assert quiet.returncode == 0 and quiet.stderr == "" and quiet.stdout == ""
    loud = run_cli(tmp_path, "--dpi", "50")
    assert "wrote sweep" in loud.stderr


def test_quiet_still_reports_errors(tmp_path):
    proc = run_cli(tmp_path, "--quiet")
    assert proc.returncode == 2 and "not a dedstream result directory" in proc.stderr


def test_figures_none_draws_no_paper_figure_and_still_reports(tmp_path):
    """--figures none (dedstream reproduce --figures none --studies ...): the studies and report.md only."""
    root = tmp_path / "out"
    ref = synthetic.make_reproduce(str(root))
    proc = run_cli(root, "--reference", ref, "--dpi", "60", "--figures", "none", "--studies", "none")
    assert proc.returncode == 0, proc.stderr
    assert os.path.getsize(os.path.join(root, "report.md")) > 0
    drawn = [n for n in os.listdir(root) if n.startswith("fig") and n.endswith(".png")]
    assert drawn == [], drawn
