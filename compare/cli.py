"""The ``hertzshock`` command line: thin, it parses, calls the public API, writes files.

``reproduce``, ``run``, ``sweep``, ``shock-time``, ``converge``, ``work-precision``,
``methods``, ``bench lattice|continuum|fv`` and ``demo``.  Bad input gives one clear line on stderr
and exit code 2, a failed run one line and exit code 1, never a traceback.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import json
import os
import sys
from collections.abc import Sequence
from pathlib import Path

BENCHES = {"lattice": "lattice.bench", "continuum": "continuum.bench",
           "fv": "continuum.fv.bench"}
#: Commands that own their argument parsing (module entry points).
PASSTHROUGH = {"shock-time": "continuum.shock_time.cli", "demo": "compare.demo"}


class _Parser(argparse.ArgumentParser):
    """argparse with its errors on one line (no usage block): ``prog: error: ...``."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see `{self.prog} --help`)\n")


@contextlib.contextmanager
def _one_line_errors():
    """The delegated modules (bench, demo) build plain argparse parsers: while one runs,
    their usage errors are one line too (``ArgumentParser.error``, restored on exit)."""
    original = argparse.ArgumentParser.error
    argparse.ArgumentParser.error = _Parser.error
    try:
        yield
    finally:
        argparse.ArgumentParser.error = original


def _out(path) -> Path:
    """The output folder, checked before any work: a folder, or one that can be created."""
    out = Path(path)
    probe = out
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    if not probe.is_dir() or not os.access(probe, os.W_OK | os.X_OK):
        why = "not a folder" if not probe.is_dir() else "not writable"
        raise ValueError(f"`--out` = {str(path)!r}: {str(probe)!r} is {why}; allowed: a "
                         "writable folder (created if missing)")
    return out


def _methods(args) -> int:
    from continuum.solve import SOLVERS
    from lattice import INTEGRATORS

    from .scene import names

    rows = [{"family": "lattice integrator", "name": name,
             "order": getattr(cls, "order", None)} for name, cls in INTEGRATORS.items()]
    rows += [{"family": "continuum solver", "name": name, "order": cls.order}
             for name, cls in SOLVERS.items()]
    rows += [{"family": family, "name": name, "order": None}
             for family, kind in (("score", "scores"), ("shock detector", "detectors"))
             for name in names(kind)]
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        for r in rows:
            order = "" if r["order"] is None else f"order {r['order']}"
            print(f"{r['family']:<22} {r['name']:<18} {order}")
    return 0


def _run(args) -> int:
    from .plan import plan
    from .run import run
    from .scene import Scene

    scene = Scene.load(args.scene)
    if args.dry_run:
        lines = plan(scene).describe()  # the planner refuses here as run does
        print(json.dumps(lines, indent=2) if args.json else "\n".join(lines))
        return 0
    out = _out(args.out)
    result = run(scene)
    paths = result.write(out)
    summary = {"scene": scene.name, "written": [str(p) for p in paths],
               "shock": None if result.shock is None else {
                   "predicted": result.shock.predicted, **result.shock.numerical},
               "seconds": result.timings.get("total")}
    print(json.dumps(summary, indent=2) if args.json else
          f"{scene.name}: wrote {len(paths)} files to {args.out}")
    return 0


def _reproduce(args) -> int:
    from .reproduce import reproduce

    paths = reproduce(_out(args.out), quick=args.quick, progress=not args.json,
                      workers=args.workers)
    print(json.dumps([str(p) for p in paths]) if args.json else
          f"wrote {len(paths)} files to {args.out}")
    return 0


def _study(args) -> int:
    from . import study_report
    from .studies import converge, work_precision

    out = _out(args.out)
    if args.command == "converge":
        result = converge(args.scene, methods=args.methods, levels=args.levels)
        paths = study_report.write_convergence(result, out,
                                               meta={"scene": args.scene})
    else:
        from .studies import shock_time_costs

        result = work_precision(args.scene, methods=args.methods, levels=args.levels,
                                repeats=args.repeats)
        shock = None if args.no_shock_time else shock_time_costs(args.scene)
        paths = study_report.write_work_precision(result, out, shock=shock,
                                                  meta={"scene": args.scene})
    print(json.dumps([str(p) for p in paths]) if args.json else
          f"{args.scene}: wrote {len(paths)} files to {args.out}")
    return 0


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        value = None
    if value is None or value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; allowed: an integer >= 1")
    return value


def _sweep(args) -> int:
    from .sweeps import Sweep, SweepInterrupted, run_sweep

    sweep = Sweep.load(args.sweep)
    if args.dry_run:
        points = [{"point": pt.index, "key": pt.key[:16], **pt.values} for pt in sweep.points()]
        print(json.dumps(points, indent=2) if args.json else
              "\n".join(f"{pt['point']}: " + ", ".join(f"{k} = {v}" for k, v in pt.items()
                                                      if k not in ("point", "key"))
                        for pt in points))
        return 0
    try:
        result = run_sweep(sweep, _out(args.out), workers=args.workers,
                           scheduler=args.scheduler, retry_failed=args.retry_failed,
                           progress=not args.json)
    except SweepInterrupted as exc:
        print(f"hertzshock: {exc}", file=sys.stderr)
        return 130
    summary = {k: v for k, v in result.manifest().items() if k != "versions"}
    print(json.dumps(summary, indent=2) if args.json else
          f"{sweep.name}: {result.stored} of {result.unique} points stored in {args.out} "
          f"({result.computed} computed, {result.reused} reused, {result.failed} failed; "
          f"{result.seconds:.1f} s on {result.executor})")
    if result.failed:
        print(f"hertzshock: {result.failed} point(s) failed; their errors are in "
              f"{Path(args.out) / 'summary.csv'} (`--retry-failed` computes them again)",
              file=sys.stderr)
        return 1
    return 0


def parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="hertzshock", description=__doc__)
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("reproduce", help="the paper's figures 1-4 and a shock-time table")
    r.add_argument("--quick", action="store_true", help="coarser, fewer sweep points")
    r.add_argument("--out", default="out", help="output folder (default: out)")
    r.add_argument("--workers", type=_positive_int, default=1,
                   help="processes for the sweeps of Figs 3-4 (default: 1, this process)")
    r.add_argument("--json", action="store_true")
    r.set_defaults(func=_reproduce)
    s = sub.add_parser("run", help="run a scene (a TOML file or a built-in name)")
    s.add_argument("scene")
    s.add_argument("--out", default="out", help="output folder (default: out)")
    s.add_argument("--dry-run", action="store_true", help="print the plan, run nothing")
    s.add_argument("--json", action="store_true")
    s.set_defaults(func=_run)
    for name, levels, text in (("converge", 4, "convergence study of a scene's methods"),
                               ("work-precision", 5, "work-precision charts of a scene")):
        c = sub.add_parser(name, help=f"{text} (Markdown, CSV, log-log PNG)")
        c.add_argument("scene", help="a TOML file or a built-in scene name")
        c.add_argument("--methods", nargs="+", help="solver/integrator names (default: all)")
        c.add_argument("--levels", type=int, default=levels,
                       help=f"resolutions per series, ratio 2 (default: {levels})")
        c.add_argument("--out", default="out", help="output folder (default: out)")
        c.add_argument("--json", action="store_true")
        if name == "work-precision":
            c.add_argument("--repeats", type=int, default=3,
                           help="runs per resolution, minimum time kept (default: 3)")
            c.add_argument("--no-shock-time", action="store_true",
                           help="skip the cost-of-knowing-T_s chart")
        c.set_defaults(func=_study)
    w = sub.add_parser("sweep", help="a parameter sweep: one record per point, resumable")
    w.add_argument("sweep", help="a sweep file, or a built-in sweep (e.g. fig3a)")
    w.add_argument("--out", required=True, help="output folder (records and summaries)")
    w.add_argument("--workers", type=_positive_int, default=None,
                   help="processes (default: the cores; 1 runs in this process)")
    w.add_argument("--scheduler", default=None, metavar="ADDRESS|local",
                   help="run on Dask distributed: a scheduler address, or 'local' to "
                        "start a LocalCluster")
    w.add_argument("--retry-failed", action="store_true",
                   help="compute again the points stored as failed")
    w.add_argument("--dry-run", action="store_true", help="list the points, run nothing")
    w.add_argument("--json", action="store_true")
    w.set_defaults(func=_sweep)
    m = sub.add_parser("methods", help="list the registered methods")
    m.add_argument("--json", action="store_true")
    m.set_defaults(func=_methods)
    for name in PASSTHROUGH:
        sub.add_parser(name, add_help=False, help=f"see `hertzshock {name} --help`")
    b = sub.add_parser("bench", add_help=False,
                       help=f"benchmarks: bench {'|'.join(BENCHES)} (JSON lines)")
    b.add_argument("target", choices=list(BENCHES))
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    from continuum.errors import ContinuumError
    from lattice.errors import LatticeError

    from .sweeps import SweepFailed

    argv = list(sys.argv[1:] if argv is None else argv)
    ap = parser()
    command, rest = (argv[0], argv[1:]) if argv else ("", [])  # none: argparse says so
    try:
        if command in PASSTHROUGH:
            with _one_line_errors():
                return importlib.import_module(PASSTHROUGH[command]).main(rest)
        if command == "bench" and rest and rest[0] in BENCHES:
            with _one_line_errors():
                return importlib.import_module(BENCHES[rest[0]]).main(rest[1:])
        args = ap.parse_args(argv)
        return args.func(args)
    except SystemExit as exc:  # argparse: 0 for --help, 2 for bad arguments
        return int(exc.code or 0)
    except (ValueError, TypeError) as exc:
        print(f"hertzshock: error: {exc}", file=sys.stderr)
        return 2
    except (LatticeError, ContinuumError, SweepFailed) as exc:
        print(f"hertzshock: run failed: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
    except OSError as exc:  # an output folder or file that cannot be written
        where = f": {exc.filename}" if exc.filename else ""
        print(f"hertzshock: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("hertzshock: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
