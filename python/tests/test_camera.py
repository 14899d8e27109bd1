"""The camera's picture (output "camera"): camera_side.png drawn from camera_side.csv, the backlit light
e^(-tau) with a mm scale bar and the summary's widths at 14 % of the row's peak; refusals of files it cannot
use; `dedstream run --output camera` writing both files."""

import glob
import json
import math
import os
import subprocess

import numpy as np
import pytest

import synthetic
from conftest import PYTHON_DIR, run_module
from dedstream import io
from dedstream.figures import camera, style

REPO = os.path.dirname(PYTHON_DIR)
PIXEL_MM = 0.05


def write_camera_run(d, sigma_mm=lambda z: 0.3 + 0.1 * abs(z - 13.0)):
    """A run directory with camera_side.csv: a Gaussian stream tau = 0.2 exp(-x^2 / (2 sigma(z)^2)), and the
    summary's widths at 14 % of each stand-off row's peak computed here from the same pixels."""
    synthetic.write_workplane_run(d, np.random.default_rng(5))
    x = np.round(np.arange(-100, 101) * PIXEL_MM, 10)
    z = np.round(np.arange(-7, 401) * PIXEL_MM, 10)
    tau = np.array([0.2 * np.exp(-x ** 2 / (2 * sigma_mm(zz) ** 2)) for zz in z])
    with open(os.path.join(d, "camera_side.csv"), "w", encoding="utf-8") as f:
        f.write("x_mm,z_mm,optical_depth\n")
        for k, zz in enumerate(z):
            for i, xx in enumerate(x):
                f.write(f"{xx:.6g},{zz:.6g},{tau[k, i]:.6g}\n")
    widths = {}
    for s in (13.0, 20.0):
        row = tau[int(np.argmin(np.abs(z - s)))]
        above = np.nonzero(row >= 0.14 * row.max())[0]
        widths[f"{s:g}"] = round((above[-1] - above[0] + 1) * PIXEL_MM, 9)
    with open(os.path.join(d, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    summary["camera"] = {"pixel_mm": PIXEL_MM, "extinction": 1.0, "grains": 600, "insertion_time_s": 1e-3,
                         "max_optical_depth": 0.2, "width14_mm": widths}
    summary["case"]["observe"]["outputs"].append("camera")
    with open(os.path.join(d, "summary.json"), "w", encoding="utf-8") as f:
        json.dump(summary, f)
    return x, z, tau, widths


def test_the_picture_is_the_transmitted_light_with_a_scale_bar_and_the_widths(tmp_path):
    x, z, tau, widths = write_camera_run(str(tmp_path / "run"))
    run = io.read_run(str(tmp_path / "run"))
    rx, rz, rtau = camera.read_image(run)
    np.testing.assert_allclose(rx, x)
    np.testing.assert_allclose(rz, z)
    np.testing.assert_allclose(rtau, tau, rtol=1e-5, atol=1e-12)
    paths = camera.camera([run], str(tmp_path / "fig"), dpi=50, formats=("png",))
    assert paths and all(os.path.getsize(p) > 0 for p in paths)
    # The figure's own content: the image is e^(-tau), the width labels the summary's, the scale bar in mm.
    figure = camera.draw([run])
    ax = figure.axes[0]
    np.testing.assert_allclose(ax.images[0].get_array(), np.exp(-tau), rtol=1e-5)
    texts = [t.get_text() for t in ax.texts]
    for s, w in widths.items():
        assert f"{w:.2f} mm" in texts, (s, w, texts)
    assert any(t.endswith(" mm") and t[:-3] in ("0.5", "1", "2", "5") for t in texts)   # the scale bar's label
    caption = figure.texts[-1].get_text().replace("\n", " ")
    assert "14 %" in caption and "e^(−τ)" in caption and "The largest optical depth τ 0.2" in caption
    style.pyplot().close(figure)


def test_the_widths_standard_errors_are_error_bars_and_in_the_labels(tmp_path):
    _, _, _, widths = write_camera_run(str(tmp_path / "run"))
    path = str(tmp_path / "run" / "summary.json")
    with open(path, encoding="utf-8") as f:
        summary = json.load(f)
    summary["camera"]["width14_standard_error_mm"] = {"13": 0.12, "20": None}   # no error at 20 mm
    with open(path, "w", encoding="utf-8") as f:
        json.dump(summary, f)
    figure = camera.draw([io.read_run(str(tmp_path / "run"))])
    ax = figure.axes[0]
    texts = [t.get_text() for t in ax.texts]
    assert f"{widths['13']:.2f} ± 0.12 mm" in texts and f"{widths['20']:.2f} mm" in texts, texts
    bars = [c for c in ax.containers if type(c).__name__ == "ErrorbarContainer"]
    assert len(bars) == 1   # at 13 mm only
    segments = bars[0].lines[2][0].get_segments()
    assert [round(float(seg[1][0] - seg[0][0]), 9) for seg in segments] == [0.12, 0.12]   # ± 0.06 at each edge
    style.pyplot().close(figure)


def test_a_widths_bar_at_the_edge_of_the_field_keeps_its_label_inside(tmp_path):
    write_camera_run(str(tmp_path / "run"), sigma_mm=lambda z: 2.5)   # wide: the 14 % span reaches the field's edge
    figure = camera.draw([io.read_run(str(tmp_path / "run"))])
    ax = figure.axes[0]
    lo, hi = ax.get_xlim()
    for t in ax.texts:
        tx, _ = t.get_position()
        assert lo <= tx <= hi, t.get_text()
    style.pyplot().close(figure)


def test_files_the_picture_cannot_use_are_refused(tmp_path):
    write_camera_run(str(tmp_path / "run"))
    run = io.read_run(str(tmp_path / "run"))
    path = os.path.join(run.path, "camera_side.csv")
    with open(path, encoding="utf-8") as f:
        lines = f.readlines()
    with open(path, "w", encoding="utf-8") as f:
        f.writelines(lines[:-1])                                   # a pixel short of the grid
    with pytest.raises(io.DataError, match="not a full grid"):
        camera.read_image(run)
    with open(path, "w", encoding="utf-8") as f:
        f.write("x_m,z_m,tau\n0,0,0\n")
    with pytest.raises(io.DataError, match="header"):
        camera.read_image(run)
    os.remove(path)
    with pytest.raises(io.UsageError, match="--output camera"):
        camera.read_image(run)


def test_plot_draws_the_camera_of_a_run_with_it_and_refuses_it_by_name_otherwise(tmp_path):
    write_camera_run(str(tmp_path / "cam"))
    proc = run_module("dedstream.figures.run", tmp_path / "cam", "--out", tmp_path / "a", "--dpi", "50")
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "a" / "camera_side.png").is_file()
    synthetic.write_workplane_run(str(tmp_path / "open"), np.random.default_rng(3))
    asked = run_module("dedstream.figures.run", tmp_path / "open", "--figures", "camera", "--dpi", "50")
    assert asked.returncode == 2 and "--output camera" in asked.stderr


def test_the_cli_run_writes_the_image_its_picture_and_a_width_per_caustic_plane(tmp_path):
    """On the run the CLI makes (when a built dedstream is found: $DEDSTREAM_BIN or build*/)."""
    found = [os.environ.get("DEDSTREAM_BIN")] + sorted(glob.glob(os.path.join(REPO, "build*", "dedstream")),
                                                       key=os.path.getmtime, reverse=True)
    binary = next((b for b in found if b and os.access(b, os.X_OK)), None)
    if binary is None:
        pytest.skip("no built dedstream (set DEDSTREAM_BIN)")
    out = tmp_path / "run"
    proc = subprocess.run([binary, "run", "--set", "powder.grains=400", "--output", "camera", "--quiet", "--out",
                           str(out)], capture_output=True, text=True, timeout=300,
                          env=dict(os.environ, PYTHONPATH=PYTHON_DIR, MPLBACKEND="Agg"))
    assert proc.returncode == 0, proc.stderr
    assert "camera_side.png" in proc.stdout
    assert os.path.getsize(out / "camera_side.png") > 0
    run = io.read_run(str(out))
    x, z, tau = camera.read_image(run)
    cam = run.summary["camera"]
    assert list(map(float, cam["width14_mm"])) == pytest.approx(run.summary["caustic"]["z_mm"])
    assert tau.max() == pytest.approx(cam["max_optical_depth"], rel=1e-5)
    assert float(tau.sum()) * PIXEL_MM ** 2 == pytest.approx(cam["integral_mm2"], rel=1e-4)
    row = tau[int(np.argmin(np.abs(z - 13.0)))]
    above = np.nonzero(row >= 0.14 * row.max())[0]
    assert cam["width14_mm"]["13"] == pytest.approx((above[-1] - above[0] + 1) * PIXEL_MM, abs=1e-9)
    assert math.isfinite(cam["width14_mm"]["13"]) and 0.5 < cam["width14_mm"]["13"] < 5
    assert list(cam["width14_standard_error_mm"]) == list(cam["width14_mm"])
    assert 0 <= cam["width14_standard_error_mm"]["13"] < 1
