"""The figures a reviewer looks at: every curve visible, every axis scaled to its data, every label honest."""

import itertools
import os
import re

import numpy as np
import pytest
from matplotlib.colors import to_rgb

import synthetic
from dedstream import io, kde, paper
from dedstream.figures import convergence, density, fractions, rebound, style

RADII = (15, 25, 35, 45, 55, 65, 75)
RATES = (10, 15, 20, 25, 30, 35, 40, 45, 50)


def lab(colour):
    """CIE L*a*b* (D65) of an sRGB colour."""
    rgb = np.array(to_rgb(colour))
    lin = np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)
    xyz = np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722], [0.0193, 0.1192, 0.9505]]) @ lin
    xyz /= np.array([0.95047, 1.0, 1.08883])
    f = np.where(xyz > (6 / 29) ** 3, np.cbrt(xyz), xyz / (3 * (6 / 29) ** 2) + 4 / 29)
    return np.array([116 * f[1] - 16, 500 * (f[0] - f[1]), 200 * (f[1] - f[2])])


def delta_e(a, b):
    return float(np.linalg.norm(lab(a) - lab(b)))


def delta_e94(ground, colour):
    """CIE94 colour difference of `colour` against `ground` (chroma differences count less than in CIE76)."""
    l1, a1, b1 = lab(ground)
    l2, a2, b2 = lab(colour)
    c1, c2 = np.hypot(a1, b1), np.hypot(a2, b2)
    dh2 = max((a1 - a2) ** 2 + (b1 - b2) ** 2 - (c1 - c2) ** 2, 0.0)
    return float(np.sqrt((l1 - l2) ** 2 + ((c1 - c2) / (1 + 0.045 * c1)) ** 2 + dh2 / (1 + 0.015 * c1) ** 2))


def panel_axes(figure):
    return [ax for sub in figure.subfigs for ax in sub.axes]


@pytest.fixture(scope="module")
def fig4(tmp_path_factory):
    root = tmp_path_factory.mktemp("fig4")
    synthetic.figure_campaign(str(root), "fig4", RADII, RATES)
    ref = paper.read_reference(synthetic.write_reference(str(root / "ref")))
    c = io.read_campaign(str(root / "fig4"))
    figure, header, tidy = fractions.draw(c, ref)
    yield c, figure
    style.pyplot().close(figure)


def test_seven_series_colours_stay_apart_and_none_is_pale_on_white():
    colours = style.SERIES_COLOURS[:7]
    for c in colours:
        assert lab(c)[0] < 70, c            # viridis' 75 um yellow has L* = 91
    for a, b in itertools.combinations(colours, 2):
        assert delta_e(a, b) > 20, (a, b)   # viridis' neighbouring shades differ by ~13
    assert len(set(style.SERIES_MARKERS[:7])) == 7


def test_each_panel_holds_one_standoff_and_one_distinct_curve_per_radius(fig4):
    c, figure = fig4
    axes = panel_axes(figure)
    assert len(axes) == 4 * 2
    for k, ax in enumerate(axes):
        standoff = (13.0, 20.0)[k % 2]
        assert ax.get_title(loc="right") == f"within {standoff:g} mm"
        curves = ax.containers
        assert len(curves) == len(RADII)
        looks = {(to_rgb(cu.lines[0].get_color()), cu.lines[0].get_marker()) for cu in curves}
        assert len(looks) == len(RADII)
        flux = (2, 4, 6, 8)[k // 2]
        for r, cu in zip(RADII, curves):      # curve i is radius i's data at this panel's stand-off
            want = [c.find({synthetic.FLUX: flux, synthetic.RADIUS: r, synthetic.RATE: m}).fraction[standoff]
                    for m in RATES]
            np.testing.assert_array_equal(cu.lines[0].get_ydata(), want)


def test_each_panel_is_scaled_to_its_own_data(fig4):
    _, figure = fig4
    tops = []
    for ax in panel_axes(figure):
        ys = [np.max(cu.lines[0].get_ydata()) for cu in ax.containers]
        ys += [float(np.max(line.get_ydata())) for line in ax.lines if line.get_marker() == "x"]
        high, top = max(ys), ax.get_ylim()[1]
        assert high <= top <= 1.25 * high + 0.011, (high, top)
        tops.append(top)
    assert len(set(tops)) > 2


def test_panel_titles_take_grain_speeds_from_campaign_json(fig4):
    _, figure = fig4
    titles = [sub._suptitle.get_text() for sub in figure.subfigs if sub._suptitle is not None]
    assert titles[0].startswith("(a)") and f"{2 * synthetic.SPEED_PER_FLUX:.2f} m/s" in titles[0]
    assert f"{8 * synthetic.SPEED_PER_FLUX:.2f} m/s" in titles[3]


def test_paper_marks_sit_in_their_standoff_panel(fig4):
    _, figure = fig4
    axes = panel_axes(figure)
    marks = [[(float(m.get_xdata()[0]), float(m.get_ydata()[0])) for m in ax.lines if m.get_marker() == "x"]
             for ax in axes]
    assert (50.0, 0.62) in marks[0]               # fig4a, 15 um, 50 g/min: the paper's value within 13 mm
    assert (50.0, 0.84) in marks[1] and (50.0, 0.84) not in marks[0]      # ... and within 20 mm
    assert (10.0, 0.0) in marks[2 * 3 + 1]        # fig4d, 75 um: 'zero up to 20 g/min' within 20 mm


def caption(figure):
    return figure.texts[-1].get_text().replace("\n", " ")


def test_caption_says_how_many_error_bars_the_markers_hide(fig4):
    text = caption(fig4[1])
    assert "at most 0.007" in text
    m = re.search(r"(\d+) of (\d+) are shorter than the markers", text)
    assert m and int(m.group(2)) == 4 * 2 * 7 * 9 and int(m.group(1)) > 0.9 * int(m.group(2))


def test_caption_counts_the_visible_error_bars_of_small_runs(tmp_path):
    def row(values):
        return 0.2, 0.4, 10, 14.0
    synthetic.write_campaign(str(tmp_path), "small", {synthetic.RADIUS: [15, 75], synthetic.RATE: [10, 50]},
                             synthetic.base_case(), row, grains=40)
    figure, _, _ = fractions.draw(io.read_campaign(str(tmp_path / "small")))
    text = caption(figure)
    m = re.search(r"at most 0.110; (\d+) of 8 are shorter than the markers", text)
    assert m and int(m.group(1)) < 8


# ---- Fig. 7 ------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def run_set(tmp_path_factory):
    root = tmp_path_factory.mktemp("runs")
    synthetic.write_run_set(str(root), synthetic.DISPERSIONS, np.random.default_rng(3), nsamples=300)
    return io.read_campaign(str(root / "fig7_8")), str(root)


def test_fig7_keeps_labels_off_the_map_and_dots_stand_out_of_the_density(run_set):
    rs, root = run_set
    figure, runs = density.draw(rs, root)
    maps = [ax for ax in figure.axes if ax.collections and ax.get_xlabel() == "x [mm]"]
    assert len(maps) == 3
    for ax in maps:
        assert len(ax.texts) == 0                          # nothing drawn over the outlets or the streams
        assert "of 150 contacts" in ax.get_title(loc="left")
        mesh, dots = ax.collections[0], ax.collections[1]
        cmap = mesh.get_cmap()
        dot = dots.get_facecolor()[0][:3]
        # apart from every shade of the map (yellow on viridis' yellow: 8), and dark enough for its white
        assert min(delta_e94(cmap(t)[:3], dot) for t in np.linspace(0, 1, 64)) > 30
        assert lab(dot)[0] < 70
    style.pyplot().close(figure)
    assert os.path.isfile(os.path.join(root, "fig7_medium_density.csv"))


def test_fig7_slice_width_comes_from_campaign_json(run_set):
    rs, root = run_set
    rs.extras["density_slice_half_width_mm"] = 0.25
    try:
        figure, _ = density.draw(rs, root)
        assert "|y| ≤ 0.25 mm" in caption(figure)
    finally:
        rs.extras["density_slice_half_width_mm"] = 0.4
    style.pyplot().close(figure)


# ---- Fig. 8 ------------------------------------------------------------------------------

def test_fig8_density_lies_within_the_possible_angles(run_set):
    rs, _ = run_set
    figure, runs, grid, pdfs = rebound.draw(rs)
    assert grid[0] == 0.0
    for r, p in zip(runs, pdfs):
        a = r.rebound_angles()
        inside = np.sum((p[1:] + p[:-1]) * np.diff(grid)) / 2
        assert inside == pytest.approx(np.mean(a <= grid[-1]), abs=5e-3)
        np.testing.assert_allclose(p, kde.reflected_kde_1d(a, grid, 0.0, 180.0))    # reflected at 0 and 180
    assert all(ax.get_legend() is None for ax in figure.axes)   # the legend is below the panels
    style.pyplot().close(figure)


def test_fig8_of_one_run_directory(tmp_path):
    synthetic.write_run(str(tmp_path), "strong", np.random.default_rng(4), 13.0, samples=False)
    paths = rebound.fig8(str(tmp_path), str(tmp_path / "out"))
    assert [os.path.basename(p) for p in paths] == ["fig8.png", "fig8.pdf", "fig8.csv"]


def test_fig7_refuses_runs_without_samples(tmp_path):
    synthetic.write_run(str(tmp_path), "strong", np.random.default_rng(4), 13.0, samples=False)
    with pytest.raises(io.UsageError, match="no run with samples.csv"):
        density.fig7(str(tmp_path))


# ---- the time-step campaign -----------------------------------------------------------------

def test_convergence_has_error_bars_and_names_the_dispersions(tmp_path, run_set):
    synthetic.convergence_campaign(str(tmp_path))
    c = io.read_campaign(str(tmp_path / "fig8_convergence"))
    figure, series, _ = convergence.draw(c, run_set[0])
    angles = panel_axes(figure)[0]
    for cu in angles.containers:
        bars = cu.lines[2][0].get_segments()
        assert all(seg[1][1] - seg[0][1] > 0.01 for seg in bars)     # ±1 SE of a mean angle: ~0.1 deg
    legend = [t.get_text() for sub in figure.subfigs if sub.legends for t in sub.legends[0].get_texts()]
    assert "no dispersion" in legend and not any("none dispersion" in t for t in legend)
    assert "spread of the angles" in caption(figure)
    style.pyplot().close(figure)
    figure, _, _ = convergence.draw(c, None)
    assert "not available" in caption(figure)
    style.pyplot().close(figure)


def test_the_same_figure_is_the_same_bytes_in_every_format(tmp_path):
    """Two saves of one figure's data give identical files: no dates, no random SVG ids (camera_side.svg
    differed between runs of the same case)."""
    plt = style.pyplot()
    digests = []
    for attempt in ("a", "b"):
        fig, ax = plt.subplots()
        ax.plot([0, 1, 2], [1, 3, 2], label="grains")
        ax.imshow(np.arange(12.0).reshape(3, 4), extent=(0, 2, 0, 3))   # a clip path and an image
        ax.legend()
        out = tmp_path / attempt
        paths = style.save(fig, str(out), "same", dpi=50, formats=("svg", "pdf", "png"))
        plt.close(fig)
        digests.append([open(p, "rb").read() for p in paths])
    for first, second, ext in zip(digests[0], digests[1], ("svg", "pdf", "png")):
        assert first == second, f"the two {ext} files differ"
