"""Tests of python/dedstream_figures.py (unittest only).

Run from the repository root:
    /usr/bin/python3 -m unittest discover -s python -p 'test_*.py'
"""

import csv
import io
import json
import math
import os
import re
import subprocess
import sys
import tempfile
import unittest
from contextlib import redirect_stderr

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import dedstream_figures as dfig  # noqa: E402

SCRIPT = os.path.join(HERE, "dedstream_figures.py")

# The reference files as shipped (shared/reference/*.csv), verbatim.
PAPER_VALUES = """\
# Values stated in the text of Mede & Godec (2024), Powder Technology 119393 (shared/seeds/000_66d6e55116f951fa.txt).
# figure,carrier_gas_l_min,speed_model,dispersion,radius_um,deposition_g_min,standoff_mm,collided_fraction,note
# 'le' in note: the text states zero collisions for every rate up to and including deposition_g_min.
fig4a,2,size-independent,medium,15,10,20,0.35,
fig4a,2,size-independent,medium,15,50,20,0.84,
fig4a,2,size-independent,medium,75,10,20,0.02,
fig4a,2,size-independent,medium,75,50,20,0.28,
fig4a,2,size-independent,medium,15,10,13,0.17,
fig4a,2,size-independent,medium,15,50,13,0.62,
fig4a,2,size-independent,medium,75,10,13,0.01,
fig4a,2,size-independent,medium,75,50,13,0.14,
fig4b,4,size-independent,medium,15,10,20,0.17,
fig4b,4,size-independent,medium,15,50,20,0.66,
fig4b,4,size-independent,medium,75,10,20,0.00,
fig4b,4,size-independent,medium,75,50,20,0.11,
fig4b,4,size-independent,medium,15,10,13,0.08,
fig4b,4,size-independent,medium,15,50,13,0.39,
fig4b,4,size-independent,medium,75,10,13,0.00,
fig4b,4,size-independent,medium,75,50,13,0.05,
fig4c,6,size-independent,medium,15,10,20,0.12,
fig4c,6,size-independent,medium,15,50,20,0.50,
fig4c,6,size-independent,medium,75,25,20,0.00,le
fig4c,6,size-independent,medium,75,50,20,0.06,
fig4c,6,size-independent,medium,15,10,13,0.05,
fig4c,6,size-independent,medium,15,50,13,0.25,
fig4c,6,size-independent,medium,75,10,13,0.00,
fig4c,6,size-independent,medium,75,50,13,0.03,
fig4d,8,size-independent,medium,15,10,20,0.10,
fig4d,8,size-independent,medium,15,50,20,0.41,
fig4d,8,size-independent,medium,75,20,20,0.00,le
fig4d,8,size-independent,medium,75,50,20,0.04,
fig4d,8,size-independent,medium,15,10,13,0.04,
fig4d,8,size-independent,medium,15,50,13,0.20,
fig4d,8,size-independent,medium,75,15,13,0.00,le
fig4d,8,size-independent,medium,75,50,13,0.02,
fig5b,4,size-dependent,medium,15,10,20,0.18,
fig5b,4,size-dependent,medium,15,50,20,0.64,
fig5b,4,size-dependent,medium,75,10,20,0.02,
fig5b,4,size-dependent,medium,75,50,20,0.29,
fig5b,4,size-dependent,medium,15,10,13,0.08,
fig5b,4,size-dependent,medium,15,50,13,0.37,
fig5b,4,size-dependent,medium,75,10,13,0.01,
fig5b,4,size-dependent,medium,75,50,13,0.13,
fig6a,4,size-independent,none,15,10,20,0.28,
fig6a,4,size-independent,none,15,50,20,0.82,
fig6a,4,size-independent,none,75,15,20,0.00,le
fig6a,4,size-independent,none,75,50,20,0.18,
fig6a,4,size-independent,none,15,10,13,0.17,
fig6a,4,size-independent,none,15,50,13,0.65,
fig6a,4,size-independent,none,75,15,13,0.00,le
fig6a,4,size-independent,none,75,50,13,0.09,
fig6c,4,size-independent,strong,15,10,20,0.13,
fig6c,4,size-independent,strong,15,50,20,0.50,
fig6c,4,size-independent,strong,75,10,20,0.01,
fig6c,4,size-independent,strong,75,50,20,0.08,
fig6c,4,size-independent,strong,15,10,13,0.04,
fig6c,4,size-independent,strong,15,50,13,0.20,
fig6c,4,size-independent,strong,75,10,13,0.002,
fig6c,4,size-independent,strong,75,50,13,0.03,
"""

PAPER_REBOUND = """\
# Mean rebound angles stated in the text (Fig. 8): carrier gas 4 L/min, 50 g/min, radius 15 um, size-independent speeds.
# dispersion,mean_rebound_deg,pdf_shape_in_text
none,15.2,"sharp rise 0-9 deg; slow quasi-linear decay 9-25; faster decay 25-50"
medium,13.8,"narrow peak at 3 deg; plateau 10-25; gradual decay 25-50"
strong,13.5,"wider peak at 5 deg; plateau 15-27; gradual decay 27-50"
"""

GRID_COLUMNS = {
    "fig4": ["process.carrier_gas_l_min", "powder.radius_um", "process.deposition_rate_g_min"],
    "fig5": ["process.speed_model", "powder.radius_um", "process.deposition_rate_g_min"],
    "fig6": ["process.dispersion", "powder.radius_um", "process.deposition_rate_g_min"],
}
TAIL = ["grains", "seed", "contacts", "mean_rebound_deg", "fraction_13mm", "fraction_20mm",
        "stderr_13mm", "stderr_20mm", "wall_seconds"]


import functools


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
    """The constructed case: the paper's values, with known deviations (see ConstructedCase)."""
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


REBOUND_MEANS = {"none": 15.2 + 2.9, "medium": 13.8, "strong": 20.0}   # strong fails


def write_results(path, fig, panels, radii, rates, fractions, grains=10000, bad=False):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(GRID_COLUMNS[fig] + TAIL)
        k = 0
        for p in panels:
            for r in radii:
                for m in rates:
                    f13 = fractions(fig, p, float(r), float(m), 13.0)
                    f20 = fractions(fig, p, float(r), float(m), 20.0)
                    se = [math.sqrt(2 * x * (1 - x) / grains) for x in (f13, f20)]
                    contacts = int(round(f20 * grains / 2))
                    row = [dfig.fmt_g(p) if isinstance(p, float) else p, r, m, grains, 1, contacts,
                           "" if contacts == 0 else 14.0, repr(f13), repr(f20), repr(se[0]), repr(se[1]),
                           1.5]
                    if bad and k == 1:
                        row[7] = "abc"
                    w.writerow(row)
                    k += 1


def stream_samples(rng, disp_deg, n):
    """Grain centres of four straight streams from the outlets, slice |y| <= 0.4 mm."""
    R, theta = 4.54, math.radians(19.25)
    xs, zs = [], []
    while len(xs) < n:
        k = rng.integers(4)
        phi = math.pi / 2 * k
        a = np.array([-math.sin(theta) * math.cos(phi), -math.sin(theta) * math.sin(phi), math.cos(theta)])
        p0 = np.array([R * math.cos(phi), R * math.sin(phi), 0.0])
        # a random point on the disc and a direction in the dispersion cone
        u = np.cross(a, [0, 0, 1.0]) if abs(a[2]) < 0.999 else np.array([1.0, 0, 0])
        u /= np.linalg.norm(u)
        v = np.cross(a, u)
        rr, tt = 0.735 * math.sqrt(rng.random()), 2 * math.pi * rng.random()
        p = p0 + rr * (math.cos(tt) * u + math.sin(tt) * v)
        psi, az = math.radians(disp_deg) * rng.random(), 2 * math.pi * rng.random()
        d = math.cos(psi) * a + math.sin(psi) * (math.cos(az) * u + math.sin(az) * v)
        t = rng.random() * 25.0
        q = p + t * d
        if abs(q[1]) <= 0.4 and 0 <= q[2] <= 20 and abs(q[0]) <= 10:
            xs.append(q[0])
            zs.append(q[2])
    return np.array(xs), np.array(zs)


def write_fig78(base, disp, nsamples, rng, mean, ncontacts=150):
    d = os.path.join(base, "fig7_8", disp)
    os.makedirs(d, exist_ok=True)
    x, z = stream_samples(rng, dfig.DISPERSION_DEG[disp], nsamples)
    with open(os.path.join(d, "samples.csv"), "w") as f:
        f.write("x_m,z_m\n")
        for a, b in zip(x, z):
            f.write(f"{a * 1e-3!r},{b * 1e-3!r}\n")
    ang = rng.gamma(2.0, 6.0, size=2 * ncontacts)
    ang = np.abs(ang - ang.mean() + mean)
    ang += mean - ang.mean()
    with open(os.path.join(d, "contacts.csv"), "w") as f:
        f.write("grain_i,grain_j,onset_time_s,x_m,y_m,z_m,end_time_s,duration_s,rebound_i_deg,"
                "rebound_j_deg,steps,sliding,ended_by_exit\n")
        for i in range(ncontacts):
            cx, cy, cz = rng.normal(0, 0.6), rng.normal(0, 0.6), rng.normal(13, 1.2)
            f.write(f"{2 * i},{2 * i + 1},{1e-3 * i},{cx * 1e-3},{cy * 1e-3},{cz * 1e-3},"
                    f"{1e-3 * i + 1e-8},1e-8,{ang[2 * i]!r},{ang[2 * i + 1]!r},5,0,{int(i == 0)}\n")
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"grains": 10000, "seed": 1, "mean_rebound_deg": float(ang.mean()),
                   "collided_fraction": {"13": 0.4, "20": 0.66}, "contacts": ncontacts}, f)


def make_synthetic(root, fractions=default_fractions, radii=(15, 75), rates=(10, 50), with_fig5=True,
                   dispersions=dfig.DISPERSIONS, nsamples=400, bad_fig6=False):
    os.makedirs(root, exist_ok=True)
    with open(os.path.join(root, "meta.json"), "w") as f:
        json.dump({"grains": 10000, "seed": 1, "engine": "fast", "insertion": "regular",
                   "timestep_factor": 1.0, "wall_seconds": 123.4, "dedstream_version": "0.0-test"}, f)
    write_results(os.path.join(root, "fig4", "results.csv"), "fig4", [2.0, 4.0, 6.0, 8.0], radii, rates,
                  fractions)
    if with_fig5:
        write_results(os.path.join(root, "fig5", "results.csv"), "fig5",
                      ["size-independent", "size-dependent"], radii, rates, fractions)
    write_results(os.path.join(root, "fig6", "results.csv"), "fig6", ["none", "medium", "strong"], radii,
                  rates, fractions, bad=bad_fig6)
    rng = np.random.default_rng(7)
    for disp in dispersions:
        write_fig78(root, disp, nsamples, rng, REBOUND_MEANS[disp])
    ref = os.path.join(root, "_reference")
    os.makedirs(ref, exist_ok=True)
    with open(os.path.join(ref, "paper_values.csv"), "w") as f:
        f.write(PAPER_VALUES)
    with open(os.path.join(ref, "paper_rebound.csv"), "w") as f:
        f.write(PAPER_REBOUND)
    return ref


def run_main(argv):
    err = io.StringIO()
    with redirect_stderr(err):
        rc = dfig.main(argv)
    return rc, err.getvalue()


def summary_line(report_text):
    m = re.findall(r"^(\d+) of (\d+) values within tolerance$", report_text, flags=re.M)
    return [(int(a), int(b)) for a, b in m]


ALL_OUTPUTS = (["fig4.png", "fig4.pdf", "fig4.csv", "fig5.png", "fig5.pdf", "fig5.csv",
                "fig6.png", "fig6.pdf", "fig6.csv", "fig7.png", "fig7.pdf",
                "fig8.png", "fig8.pdf", "fig8.csv", "report.md"]
               + [f"fig7_{d}_density.csv" for d in dfig.DISPERSIONS])


class WholeScript(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = os.path.join(cls.tmp.name, "out")
        cls.ref = make_synthetic(cls.dir)
        cls.proc = subprocess.run([sys.executable, SCRIPT, cls.dir, "--reference", cls.ref, "--dpi", "120"],
                                  capture_output=True, text=True, timeout=120)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_exit_status(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)

    def test_every_output_exists_and_is_non_empty(self):
        for name in ALL_OUTPUTS:
            path = os.path.join(self.dir, name)
            self.assertTrue(os.path.isfile(path), name)
            self.assertGreater(os.path.getsize(path), 0, name)

    def test_report_counts(self):
        # 56 fraction rows + 3 rebound means, all run.  Failures constructed in
        # default_fractions / REBOUND_MEANS: 4 (fig4a at 13 mm) + 1 (fig4d 'le' at 13 mm)
        # + 1 (strong rebound mean) = 6.
        with open(os.path.join(self.dir, "report.md")) as f:
            text = f.read()
        self.assertEqual(summary_line(text), [(53, 59)])
        self.assertIn("## Where and why they differ", text)
        self.assertIn("### Explanation", text)
        self.assertNotIn("Placeholder", text)
        self.assertIn("insertion timing: regular", text)
        self.assertIn("0.0-test", text)

    def test_tidy_csv(self):
        with open(os.path.join(self.dir, "fig4.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(list(rows[0].keys()),
                         ["panel", "radius_um", "deposition_rate_g_min", "standoff_mm", "fraction", "stderr"])
        # 4 panels x 2 radii x 2 rates x 2 stand-offs
        self.assertEqual(len(rows), 32)
        got = {(r["panel"], r["radius_um"], r["deposition_rate_g_min"], r["standoff_mm"]): float(r["fraction"])
               for r in rows}
        self.assertAlmostEqual(got[("fig4a", "15", "50", "20")], 0.84)
        self.assertAlmostEqual(got[("fig4b", "75", "50", "13")], 0.05)

    def test_density_grid(self):
        with open(os.path.join(self.dir, "fig7_medium_density.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 200 * 200)
        dens = np.array([float(r["density"]) for r in rows])
        self.assertAlmostEqual(dens.max(), 1.0)
        self.assertGreaterEqual(dens.min(), 0.0)

    def test_fig8_csv(self):
        with open(os.path.join(self.dir, "fig8.csv")) as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(list(rows[0].keys()), ["angle_deg", "pdf_none", "pdf_medium", "pdf_strong"])
        self.assertEqual(float(rows[0]["angle_deg"]), 0.0)
        self.assertEqual(float(rows[-1]["angle_deg"]), 60.0)


class ReducedCampaign(unittest.TestCase):
    def test_missing_points_are_not_run_and_not_counted(self):
        with tempfile.TemporaryDirectory() as tmp:
            d = os.path.join(tmp, "out")
            ref = make_synthetic(d, with_fig5=False, dispersions=("none", "medium"), nsamples=200)
            rc, err = run_main([d, "--reference", ref, "--figures", "4,8", "--dpi", "60"])
            self.assertEqual(rc, 0, err)
            self.assertIn("fig5", err)              # the missing directory is reported
            self.assertTrue(os.path.isfile(os.path.join(d, "fig4.png")))
            self.assertTrue(os.path.isfile(os.path.join(d, "fig8.png")))
            for absent in ("fig5.png", "fig6.png", "fig7.png"):
                self.assertFalse(os.path.exists(os.path.join(d, absent)), absent)
            with open(os.path.join(d, "report.md")) as f:
                text = f.read()
            # fig5b (8 rows) and the strong rebound mean are not run: M = 59 - 9 = 50;
            # failures: 5 collided fractions -> 45 pass.
            self.assertEqual(summary_line(text), [(45, 50)])
            self.assertIn("not run", text)

    def test_malformed_data_gives_non_zero_exit(self):
        with tempfile.TemporaryDirectory() as tmp:
            d = os.path.join(tmp, "out")
            ref = make_synthetic(d, bad_fig6=True, dispersions=("none",), nsamples=100)
            rc, err = run_main([d, "--reference", ref, "--figures", "4", "--dpi", "60"])
            self.assertEqual(rc, 1)
            self.assertIn("abc", err)
            self.assertTrue(os.path.isfile(os.path.join(d, "fig4.png")))   # the rest is still made

    def test_missing_fig78_directory_is_skipped(self):
        with tempfile.TemporaryDirectory() as tmp:
            d = os.path.join(tmp, "out")
            ref = make_synthetic(d, dispersions=(), nsamples=10)
            rc, err = run_main([d, "--reference", ref, "--figures", "7,8", "--dpi", "60"])
            self.assertEqual(rc, 0, err)
            self.assertIn("fig7_8", err)
            with open(os.path.join(d, "report.md")) as f:
                # 56 fractions all run; 3 rebound means not run; 5 failures
                self.assertEqual(summary_line(f.read()), [(51, 56)])


class Tolerance(unittest.TestCase):
    def test_fraction_tolerance(self):
        self.assertAlmostEqual(dfig.fraction_tolerance(0.0), 0.05)
        self.assertAlmostEqual(dfig.fraction_tolerance(0.10), 0.05)
        self.assertAlmostEqual(dfig.fraction_tolerance(0.84), 0.168)

    def test_reference_parsing(self):
        with tempfile.TemporaryDirectory() as tmp:
            for name, text in (("paper_values.csv", PAPER_VALUES), ("paper_rebound.csv", PAPER_REBOUND)):
                with open(os.path.join(tmp, name), "w") as f:
                    f.write(text)
            ref = dfig.read_reference(tmp)
        self.assertEqual(len(ref["values"]), 56)
        self.assertEqual(sum(r["le"] for r in ref["values"]), 5)
        self.assertEqual([r["value"] for r in ref["rebound"]], [15.2, 13.8, 13.5])

    def test_gas_speeds(self):
        self.assertEqual([round(dfig.gas_speed_m_s(q), 2) for q in (2, 4, 6, 8)], [4.72, 9.43, 14.15, 18.86])


class KernelDensity(unittest.TestCase):
    """The fast estimator is scipy.stats.gaussian_kde with its default (Scott's rule)."""

    def compare(self, data, axes):
        from scipy.stats import gaussian_kde
        fast = dfig.fast_gaussian_kde(data, axes)
        mesh = np.meshgrid(*axes, indexing="ij")
        exact = gaussian_kde(data)(np.vstack([m.ravel() for m in mesh])).reshape(fast.shape)
        # unnormalised agreement relative to the peak, and after normalisation to the maximum
        self.assertLess(np.abs(fast - exact).max() / exact.max(), 1e-2)
        self.assertLess(np.abs(fast / fast.max() - exact / exact.max()).max(), 1e-2)
        return fast, exact

    def test_two_streams(self):
        rng = np.random.default_rng(3)
        x, z = stream_samples(rng, 5.0, 300)
        fast, exact = self.compare(np.vstack([x, z]), [np.linspace(-6, 6, 200), np.linspace(0, 20, 200)])
        self.assertLess(np.abs(fast - exact).max() / exact.max(), 2e-3)

    def test_correlated_gaussian_and_points_outside_the_grid(self):
        rng = np.random.default_rng(5)
        data = rng.multivariate_normal([0.5, 9.0], [[4.0, 2.5], [2.5, 9.0]], size=250).T
        self.compare(data, [np.linspace(-3, 3, 120), np.linspace(4, 14, 150)])

    def test_one_dimension(self):
        rng = np.random.default_rng(11)
        a = rng.gamma(2.0, 7.0, size=400)
        self.compare(a[None, :], [np.linspace(0, 60, 601)])

    def test_scott_covariance(self):
        rng = np.random.default_rng(1)
        data = rng.normal(size=(2, 500))
        from scipy.stats import gaussian_kde
        np.testing.assert_allclose(dfig.scott_covariance(data), gaussian_kde(data).covariance, rtol=1e-12)


if __name__ == "__main__":
    unittest.main()
