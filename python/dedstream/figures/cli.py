"""python3 -m dedstream.figures DIR [DIR ...]: draw what each result directory holds.

- a reproduce directory: Figs. 4-8, fig8_convergence, the studies' figures
  (workplane_d86, workplane_catchment, batch_size, models, gas, laser; --studies) and report.md (with
  --reference, against the paper's stated values);
- a sweep directory: the collided fraction against its axes (sweep.png, or the
  campaign's own name inside a reproduce directory);
- a run directory (or reproduce's fig7_8/): Fig. 8 (rebound angles) and, with
  samples.csv, Fig. 7 (density map).

Exit status: 0 done; 1 some data present is malformed (everything else is still
drawn); 2 a directory or option that cannot be used (nothing is drawn for it).
"""

import argparse
import os
import sys
import time

from .. import io, paper, report, studies
from . import convergence, density, fractions, rebound, style
from . import gas_study as gas_figure
from . import laser_study as laser_figure
from . import studies as study_figures

ALL_FIGURES = (4, 5, 6, 7, 8)


def process_start_time():
    """When this process started (Unix time), so the report's plotting time includes the imports."""
    try:
        with open("/proc/self/stat", encoding="ascii") as f:
            fields = f.read().rsplit(")", 1)[1].split()
        with open("/proc/uptime", encoding="ascii") as f:
            uptime = float(f.read().split()[0])
        return time.time() - (uptime - int(fields[19]) / os.sysconf("SC_CLK_TCK"))
    except (OSError, ValueError, IndexError):
        return time.time()


def parse_figures(text):
    if text.strip().lower() in ("all", ""):
        return set(ALL_FIGURES)
    if text.strip().lower() == "none":   # only the studies (dedstream reproduce --figures none)
        return set()
    out = set()
    for tok in text.split(","):
        tok = tok.strip().lower().removeprefix("fig")
        if tok and tok not in {str(n) for n in ALL_FIGURES}:
            raise argparse.ArgumentTypeError(f"invalid value for --figures: {text} (allowed: a comma-separated "
                                             "list of 4, 5, 6, 7, 8, all, or none)")
        if tok:
            out.add(int(tok))
    return out


def parse_studies(text):
    """--studies: the studies beyond the paper, as `dedstream reproduce --studies` names them."""
    t = text.strip().lower()
    if t == "none":
        return []
    if t in ("all", ""):
        return list(studies.STUDIES)
    out = [x.strip() for x in t.split(",") if x.strip()]
    if any(x not in studies.STUDIES for x in out):
        raise argparse.ArgumentTypeError(f"invalid value for --studies: {text} (allowed: a comma-separated list "
                                         f"of {', '.join(studies.STUDIES)}, all, or none)")
    return out


def parse_dpi(text):
    try:
        v = int(text)
    except ValueError:
        v = 0
    if v < 50 or v > 2400:
        raise argparse.ArgumentTypeError(f"invalid value for --dpi: {text} (allowed: an integer from 50 to 2400)")
    return v


def parser():
    ap = argparse.ArgumentParser(
        prog="python3 -m dedstream.figures",
        description="Figures (and report.md) from dedstream result directories: a reproduce, sweep or run "
                    "directory.")
    ap.add_argument("dirs", nargs="+", metavar="DIR", help="a --out directory of dedstream run, sweep or reproduce")
    ap.add_argument("--out", metavar="OUT", help="write the files here (default: into each DIR)")
    ap.add_argument("--reference", metavar="REFDIR",
                    help="directory with paper_values.csv and paper_rebound.csv (the paper's stated values)")
    ap.add_argument("--figures", type=parse_figures, default=set(ALL_FIGURES), metavar="LIST",
                    help="figures to make, e.g. 4,5,8 (default: all of 4,5,6,7,8)")
    ap.add_argument("--studies", type=parse_studies, default=list(studies.DEFAULT_STUDIES), metavar="LIST",
                    help="reproduce directories: the studies beyond the paper to draw and report, e.g. "
                         "workplane,batch_size,models (default), or none")
    ap.add_argument("--no-report", action="store_true", help="do not write report.md")
    ap.add_argument("--contacts", choices=("slice", "all"), default="slice",
                    help="Fig. 7 contact dots: those in the density slice (default) or all, projected")
    ap.add_argument("--dpi", type=parse_dpi, default=style.PNG_DPI, help="resolution of the PNG files (default 300)")
    ap.add_argument("--no-paper-marks", action="store_true", help="do not mark the paper's values in Figs. 4-6")
    ap.add_argument("--x", metavar="KEY", help="sweeps: the key on the x axis (default: the last numeric axis)")
    ap.add_argument("--y", metavar="MEASURE", help="sweeps: the results.csv measure to draw by name (d86_mm@13, "
                                                  "eta_1mm@20, d86_mm at every stand-off; default the collided "
                                                  "fractions); the other keys one curve each")
    ap.add_argument("--colour", metavar="KEY", help="sweeps: the key told apart by colour")
    ap.add_argument("--panels", metavar="KEYS", help="sweeps: comma-separated keys with one row of panels per value")
    ap.add_argument("--quiet", action="store_true", help="print errors only")
    return ap


class Outcome:
    """What one directory gave: files written and malformed inputs met."""

    def __init__(self):
        self.written, self.errors = [], []

    def attempt(self, what, fn, log):
        try:
            paths = fn()
            self.written.append(what)
            return paths
        except io.DataError as e:
            self.errors.append(str(e))
            log.error(str(e))
            return None


def _reproduce(d, out, args, ref, log, started):
    rep = io.read_reproduce(d, log)
    res = Outcome()
    res.errors += rep.errors
    marks = None if args.no_paper_marks else ref
    for n in (4, 5, 6):
        name = f"fig{n}"
        if name not in rep.campaigns:
            if n in args.figures or not args.no_report:
                log.info(f"{name}/ not found: no Fig. {n}, and its stated values are 'not run' in report.md")
            continue
        if n not in args.figures:
            continue
        res.attempt(name, lambda c=rep.campaigns[name], name=name: fractions.fraction_figure(
            c, out, name, marks, dpi=args.dpi, panel_columns=False, log=log), log)
    run_set = rep.run_set()
    if run_set is None and args.figures & {7, 8}:
        log.info("fig7_8/ not found; Figs. 7 and 8 and the rebound comparison skipped")
    if run_set is not None and 7 in args.figures:
        res.attempt("fig7", lambda: density.fig7(run_set, out, args.contacts, dpi=args.dpi, log=log), log)
    if run_set is not None and 8 in args.figures:
        res.attempt("fig8", lambda: rebound.fig8(run_set, out, ref, dpi=args.dpi, log=log), log)
    if 8 in args.figures and convergence.NAME in rep.campaigns:
        res.attempt(convergence.NAME, lambda: convergence.fig8_convergence(
            rep.campaigns[convergence.NAME], out, run_set, dpi=args.dpi, log=log), log)
    makers = {studies.WORKPLANE: study_figures.workplane, studies.BATCH: study_figures.batch_size,
              studies.MODELS: study_figures.models, studies.GAS: gas_figure.gas,
              studies.LASER: laser_figure.laser}
    for name in args.studies:
        if name not in rep.campaigns:
            log.info(f"{name}/ not found: no {name} figures (run reproduce with --studies {name})")
            continue
        res.attempt(name, lambda name=name: makers[name](rep.campaigns[name], out, dpi=args.dpi, log=log), log)
    if not args.no_report:
        def write_report():
            path, npass, ncount = report.write(rep, ref, out, time.time() - started, log, args.reference,
                                               studies=args.studies)
            log.info(f"report.md: {npass} of {ncount} values within tolerance")
        res.attempt("report.md", write_report, log)
    return res


def _sweep(d, out, args, ref, log):
    res = Outcome()
    panels = [k.strip() for k in args.panels.split(",") if k.strip()] if args.panels else None
    c = io.read_sweep(d)
    name = fractions.figure_name(c, args.y)
    res.attempt(name, lambda: fractions.fraction_figure(c, out, name, None if args.no_paper_marks else ref,
                                                        args.x, args.colour, panels, dpi=args.dpi, log=log,
                                                        y=args.y), log)
    return res


def _runs(d, out, args, ref, log):
    res = Outcome()
    rs = io.read_runs(d)
    if 7 in args.figures and any(r.has_samples for r in rs.runs):
        res.attempt("fig7", lambda: density.fig7(rs, out, args.contacts, dpi=args.dpi, log=log), log)
    if 8 in args.figures:
        res.attempt("fig8", lambda: rebound.fig8(rs, out, ref, dpi=args.dpi, log=log), log)
    if not res.written and not res.errors:
        raise io.UsageError(f"{d}: nothing to draw for --figures {','.join(map(str, sorted(args.figures)))} "
                            "(a run directory has Fig. 8, and Fig. 7 with samples.csv)")
    return res


def draw_directory(d, args, ref, log, started):
    """Draws what d holds; returns its Outcome."""
    k = io.kind(d)
    out = args.out or d
    if k == "reproduce":
        res = _reproduce(d, out, args, ref, log, started)
    elif k == "sweep":
        res = _sweep(d, out, args, ref, log)
    else:
        res = _runs(d, out, args, ref, log)
    log.info(f"wrote {', '.join(res.written) if res.written else 'nothing'} in {out}")
    return res


def main(argv=None, started=None):
    started = started or process_start_time()
    args = parser().parse_args(argv)
    log = style.Log(args.quiet)
    ref = None
    try:
        if args.reference:
            if not os.path.isdir(args.reference):
                raise io.UsageError(f"invalid value for --reference: {args.reference} (allowed: a directory with "
                                    "paper_values.csv and paper_rebound.csv)")
            ref = paper.read_reference(args.reference, log)
    except (io.UsageError, io.DataError) as e:
        log.error(str(e))
        return 2 if isinstance(e, io.UsageError) else 1
    status = 0
    for d in args.dirs:
        try:
            res = draw_directory(d, args, ref, log, started)
        except io.UsageError as e:   # this directory cannot be used: nothing drawn for it
            log.error(str(e))
            status = 2
            continue
        except io.DataError as e:
            log.error(str(e))
            status = max(status, 1)
            continue
        if res.errors:
            log.error(f"{d}: {len(res.errors)} malformed input(s); exit status 1")
            status = max(status, 1)
    return status


if __name__ == "__main__":
    sys.exit(main())
