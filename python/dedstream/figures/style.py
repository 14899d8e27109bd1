"""What every figure shares: matplotlib set-up, colours, labels with units, captions, files, messages."""

import os
import re

# The numbers, words and messages the report and the studies share with the figures live in
# dedstream.text (which imports nothing of the figures); the figures reach them through here.
from ..text import (ASPECTS, CASE_KEYS, DRAG_WORDS, KEY_SYMBOLS, KEY_WORDS, QUIET, UNIT_SUFFIXES, Log,  # noqa: F401
                    aspects_of, case_parts, case_phrase, common_phrase, dispersion_words, fmt_g, fmt_num,
                    is_fraction, key_unit, letters, md_table, measure_label, measure_unit, measure_words, pm,
                    run_phrase, runs_compared, settings_phrase, signed, speed_phrase, table_header, thousands,
                    value_words)

# Seven radii (or any ordered series) in hues that stay apart and dark enough on white:
# purple, blue, cyan, green, ochre, orange, crimson (no pale yellow), then brown.
SERIES_COLOURS = ("#3b0f70", "#1f5fbf", "#1a9ec9", "#1b9e3a", "#a67c00", "#e0601b", "#c0143c", "#6b3e26")
# A second cue for each series, so neighbours differ in shape too (and in grey print).
SERIES_MARKERS = ("o", "s", "^", "D", "v", "P", "X", "*")
MAX_SERIES = len(SERIES_COLOURS)
PNG_DPI = 300
FORMATS = ("png", "pdf")   # what save() writes by default; `dedstream plot` asks for PNG and SVG


# The dates matplotlib would write into a file (so that two runs' figures of the same data are the same bytes).
REPRODUCIBLE_METADATA = {"svg": {"Date": None}, "pdf": {"CreationDate": None}}


def pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({
        "font.size": 8.5, "axes.titlesize": 9, "axes.labelsize": 9,
        "xtick.labelsize": 8, "ytick.labelsize": 8, "legend.fontsize": 8,
        "figure.dpi": 100, "savefig.dpi": PNG_DPI, "axes.linewidth": 0.7,
        "lines.linewidth": 1.3, "pdf.fonttype": 42, "font.family": "DejaVu Sans",
        "mathtext.fontset": "dejavusans",
        # The same data, the same files: SVG ids from a fixed salt, and no creation dates (save()).
        "svg.hashsalt": "dedstream",
    })
    return plt


def freeze_layout(figure):
    """Lays the figure out once and keeps that layout, so that measuring it (error bars) and
    saving it as PNG and PDF do not each run the constrained layout again (most of the time)."""
    if getattr(figure, "_dedstream_frozen", False):
        return
    figure.canvas.draw()
    if figure.get_layout_engine() is not None:
        figure.set_layout_engine("none")
    figure._dedstream_frozen = True


def save(figure, outdir, name, dpi=PNG_DPI, formats=FORMATS):
    """name.png and name.pdf (or the `formats` given) in outdir, cropped to what is drawn (captions
    included); returns their paths."""
    from matplotlib.transforms import Bbox
    freeze_layout(figure)
    os.makedirs(outdir, exist_ok=True)
    # Text is measured at the dpi it is written at (hinted glyphs differ in size between
    # resolutions), once for every file; a long caption keeps a margin below it that grows
    # with its height.
    screen_dpi = figure.dpi
    figure.set_dpi(dpi)
    box = figure.get_tightbbox(figure.canvas.get_renderer())   # in inches
    figure.set_dpi(screen_dpi)
    below = 0.03 + 0.04 * max(0.0, -box.y0)
    box = Bbox.from_extents(box.x0 - 0.03, box.y0 - below, box.x1 + 0.03, box.y1 + 0.03)
    paths = []
    for ext in formats:
        p = os.path.join(outdir, f"{name}.{ext}")
        figure.savefig(p, bbox_inches=box, dpi=dpi, metadata=REPRODUCIBLE_METADATA.get(ext))
        paths.append(p)
    return paths


# --------------------------------------------------------------------------------------
# Captions and error bars
# --------------------------------------------------------------------------------------

class Panel:
    """What one panel drew: its axes and the standard errors of its points."""

    def __init__(self, ax, stderr):
        self.ax, self.stderr = ax, stderr


STDERR_FORMULA = "√(2F(1−F)/G) for a fraction F of G grains"


def error_bar_sentence(figure, panels, marker_pt=3.4, formula=STDERR_FORMULA, over_markers=False):
    """What the ±1 standard error bars look like, measured on the drawn panels.

    over_markers: the bars and caps are drawn over open markers (a short bar shows inside its marker)."""
    freeze_layout(figure)
    hidden, total, largest = 0, 0, 0.0
    for p in panels:
        lo, hi = p.ax.get_ylim()
        height_pt = p.ax.get_window_extent().height * 72.0 / figure.dpi
        for e in p.stderr:
            total += 1
            hidden += e * height_pt / (hi - lo) < marker_pt / 2
            largest = max(largest, e)
    if total == 0:
        return "Standard errors not recorded."
    what = f"Error bars: ±1 standard error {formula}, at most {largest:.3f}"
    if over_markers:
        return what + (f"; {hidden} of {total} are shorter than the markers" +
                       (", drawn over them (open markers, caps wider than the markers)." if hidden else "."))
    if hidden == total:
        return what + ": smaller than the markers in every panel."
    return what + f"; {hidden} of {total} are shorter than the markers and hidden by them."


def add_caption(figure, text, width_in=None):
    """The caption under the figure (outside the layout; the saved file's bounding box takes it in)."""
    width_in = width_in or figure.get_figwidth()
    figure.text(0.5, 0.0, wrap_note(text, int(100 * width_in / 7.0)), ha="center", va="top", fontsize=8,
                color="0.25", linespacing=1.3)


def run_panel_title(run, i):
    """'(a) no dispersion' for the paper's runs (named by their dispersion), '(a) <directory>' for others."""
    v = run.case.get("process.dispersion")
    words = dispersion_words(v) if isinstance(v, str) and v == run.name else run.name
    return f"({letters(i + 1)[i]}) {words}"


# --------------------------------------------------------------------------------------
# Axes and colours
# --------------------------------------------------------------------------------------

def axis_label(key):
    """'deposition rate $\\dot{m}$ [g/min]' for an axis."""
    words = KEY_WORDS.get(key, key.split(".")[-1])
    for suffix, _ in UNIT_SUFFIXES:
        if key not in KEY_WORDS and words.endswith(suffix):
            words = words[: -len(suffix)].replace("_", " ")
            break
    sym = KEY_SYMBOLS.get(key, ("", ""))[0]
    unit = key_unit(key)
    return f"{words}{' ' + sym if sym else ''} [{unit if unit else '–'}]"


def runs_caption(runs):
    """What the runs of a figure were (its caption's first sentence): what they share once, then what tells
    them apart, run by run."""
    return runs_compared(runs)[0]


def run_labels(runs):
    """{run name: legend label}: what tells each run apart (its directory name when nothing does)."""
    return runs_compared(runs)[1]


def run_colour(i):
    """The colour of the i-th run (or series) where runs are told apart by colour only."""
    return SERIES_COLOURS[(2 * i + 1) % MAX_SERIES]


# --------------------------------------------------------------------------------------
# Captions
# --------------------------------------------------------------------------------------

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
