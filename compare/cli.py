"""The ``hertzshock`` command line: thin, it parses, calls the public API, writes files.

The one argument parser of the project: ``reproduce``, ``run``, ``converge``,
``work-precision``, ``sweep``, ``plot``, ``methods``, ``shock-time``, ``demo`` and ``bench`` (the
tools of the ``benchmarks`` package of a source checkout). Each subcommand is a small
``_add_<name>`` function (its arguments) and a ``_<name>`` function (its work). Bad input
gives one clear line on stderr and exit code 2, a failed run one line and exit code 1,
never a traceback. ``-v`` / ``-q`` set the level of the ``lattice``, ``continuum``,
``compare`` and ``benchmarks`` loggers (the library logs, it does not print).
"""

# ruff: noqa: E402 - the stop signals' handlers come before the imports (below)
from __future__ import annotations

import sys

from . import _signals

# First of all, before the imports below (tens of milliseconds): when this module is the
# program (the console script, ``python -m compare.cli``), a stop signal during them
# ends it at once in one line with its exit code, never a traceback (compare._signals).
_signals.early(__name__)

import argparse
import contextlib
import dataclasses
import errno
import importlib
import json
import logging
import os
import re
import shlex
from collections.abc import Sequence
from pathlib import Path

__all__ = ["Parser", "main", "parser", "plain"]

PROG = "hertzshock"
#: The loggers ``-v`` / ``-q`` configure: the packages' own (``logging.getLogger(__name__)``).
LOGGERS = ("lattice", "continuum", "compare", "benchmarks")
log = logging.getLogger(__name__)

DESCRIPTION = """\
Discrete generalized-Hertzian chains against their quasi-continuum: run scenes, sweeps,
convergence and work-precision studies, predict shock times, list the methods.

Exit codes: 0 done, 1 a run failed, 2 bad input, 130 interrupted (Ctrl-C), 143
stopped by SIGTERM, 129 by SIGHUP."""

_ROLE = re.compile(r":(?:func|class|mod|data|attr|meth|obj|exc|ref|math):`~?([^`]*)`")
_LITERAL = re.compile(r"``([^`]*)``")
_TICKS = re.compile(r"`([^`]*)`")


def plain(text: str | None) -> str | None:
    """``text`` without reStructuredText markup (roles, literals, ``::`` blocks markers).

    Help texts are read in a terminal: ``:func:`x``` and ````x```` become ``x``, a
    paragraph ending in ``::`` ends in ``:``, and ``.. directive::`` lines go.
    """
    if text is None:
        return None
    text = _TICKS.sub(r"\1", _LITERAL.sub(r"\1", _ROLE.sub(r"\1", text)))
    lines = [line for line in text.splitlines() if not line.lstrip().startswith(".. ")]
    return "\n".join(line[:-1] if line.endswith("::") else line for line in lines)


class _Formatter(argparse.HelpFormatter):
    """Wraps each paragraph of a description on its own; keeps indented or bulleted ones
    (examples, lists) as written."""

    def _fill_text(self, text, width, indent):
        import textwrap

        out = []
        for para in textwrap.dedent(text).strip("\n").split("\n\n"):
            if any(line.startswith((" ", "*", "-")) for line in para.splitlines()):
                out.append(textwrap.indent(para, indent))
            else:
                out.append(textwrap.fill(" ".join(para.split()), width,
                                         initial_indent=indent, subsequent_indent=indent))
        return "\n\n".join(out)


class Parser(argparse.ArgumentParser):
    """An ``ArgumentParser`` with one-line errors and plain-text help.

    Errors print ``prog: error: message (see `prog --help`)`` and exit with code 2 (no
    usage block); descriptions and epilogs are shown as plain text (:func:`plain`),
    paragraph by paragraph. Subparsers are of this class too, and the ``benchmarks`` tools
    build theirs from it, so no global patching of argparse is needed.
    """

    def __init__(self, *args, description=None, epilog=None, **kwargs):
        kwargs.setdefault("formatter_class", _Formatter)
        super().__init__(*args, description=plain(description), epilog=plain(epilog),
                         **kwargs)

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see `{self.prog} --help`)\n")


class _Stderr(logging.StreamHandler):
    """A handler writing to the current ``sys.stderr`` (captured streams included)."""

    @property
    def stream(self):
        return sys.stderr

    @stream.setter
    def stream(self, value):  # StreamHandler.__init__ sets it; the property wins
        pass


def _configure_logging(verbose: int, quiet: bool) -> list:
    """Level and handler of :data:`LOGGERS`; returns what :func:`_restore_logging` undoes."""
    if verbose and quiet:
        raise ValueError("`--verbose` and `--quiet` exclude each other; allowed: one of them")
    level = (logging.ERROR if quiet else logging.WARNING if not verbose
             else logging.INFO if verbose == 1 else logging.DEBUG)
    handler = _Stderr()
    handler.setFormatter(logging.Formatter(f"{PROG}: %(message)s"))
    saved = []
    for name in LOGGERS:
        logger = logging.getLogger(name)
        saved.append((logger, logger.level, logger.propagate))
        logger.setLevel(level)
        logger.addHandler(handler)
        logger.propagate = False
    return [handler, saved]


def _restore_logging(state: list) -> None:
    handler, saved = state
    for logger, level, propagate in saved:
        logger.removeHandler(handler)
        logger.setLevel(level)
        logger.propagate = propagate


def _version() -> str:
    import importlib.metadata as md

    try:
        return md.version("hertzshock")
    except md.PackageNotFoundError:
        return "unknown (not installed)"


class _Version(argparse.Action):
    """``--version``: the installed version, looked up only when asked (the metadata
    machinery is not loaded for every command)."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, default=argparse.SUPPRESS,
                 help=None):
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser, namespace, values, option_string=None):
        print(f"{PROG} {_version()}")
        parser.exit()


def _emit(args, data, text: str) -> None:
    """Print ``data`` as JSON with ``--json``, else ``text`` unless ``--quiet``."""
    if args.json:
        print(_dumps(data))
    elif not args.quiet:
        print(text)


def _progress(args) -> bool:
    return not (args.json or args.quiet)


def _out(path) -> Path:
    """The output folder, checked before any work: a folder, or one that can be created."""
    if not str(path).strip():
        raise ValueError(f"`--out` = {str(path)!r} is not allowed; allowed: a folder name "
                         "(an empty one would write into the current folder)")
    out = Path(path)
    probe = out
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    if not probe.is_dir() or not os.access(probe, os.W_OK | os.X_OK):
        why = "not a folder" if not probe.is_dir() else "not writable"
        raise ValueError(f"`--out` = {str(path)!r}: {str(probe)!r} is {why}; allowed: a "
                         "writable folder (created if missing)")
    return out


def _locked(args):
    """The lock of ``--out`` for this command (one writer per folder; ``--wait``)."""
    from ._io import lock_folder

    return lock_folder(_out(args.out), wait=args.wait)


def _check(out: Path, kind: str, keep=()) -> None:
    """Refuse, before any work, an ``--out`` this command may not replace: files
    hertzshock did not write, another command's output (:func:`compare._io.check_folder`;
    ``--force`` keeps the files and replaces the output), for the commands whose library
    call does not check first (``run``, the studies; ``reproduce``, ``sweep``, ``atlas``
    and ``demo`` check at their start). The writer checks again when it writes."""
    from ._io import check_folder

    check_folder(out, kind, keep)


def _bound_first(args) -> None:
    """Refuse a scene whose lattice part alone is over budget, before its continuum
    methods are checked (which imports the continuum, numba and scipy: ~2 s). Whatever
    else is wrong with the scene, the full load says, in its own words."""
    from .scene import Scene, SceneError

    try:
        part = _budget(Scene.load_lattice_part(args.scene), args)
    except SceneError:
        return
    from .plan import bound

    bound(part)


def _budget(scene, args):
    """``scene`` with the budgets of ``--max-memory`` / ``--max-steps`` put in [limits]."""
    changes = {f"limits.{k}": v for k, v in (("max_memory", args.max_memory),
                                              ("max_steps", args.max_steps)) if v is not None}
    return scene.replace(**changes) if changes else scene


def _dumps(obj, indent=2) -> str:
    """Strict JSON (NaN as null, infinities as strings, as in scores.json)."""
    from ._io import plain as json_ready

    return json.dumps(json_ready(obj), indent=indent, allow_nan=False, default=str)


def _same_scene(out: Path, scene, force: bool) -> str | None:
    """Whether ``scene``'s report may go into ``out``; what it replaces (or None).

    Called after :func:`_check`, so ``out`` is missing, empty or an earlier run's report
    as hertzshock wrote it (or anything, with ``force``). A report of this scene is
    overwritten (``"same scene"``); another scene's report is refused with a
    ``ValueError`` unless ``force`` (then what it was, followed by ``" (--force)"``).
    Files hertzshock did not write are not a report: :func:`compare._io.write_folder`
    keeps them.
    """
    from ._io import holdings
    from .scene import Scene, SceneError

    held = holdings(out)
    if "scene.toml" not in held.ours:
        return None
    written = out / "scene.toml"
    try:
        before = Scene.from_toml(written.read_text(encoding="utf-8"), source=str(written))
    except (OSError, SceneError):
        before = None
    if before is not None and before.to_toml() == scene.to_toml():
        return "same scene"
    if before is None:
        other = f"a scene.toml that is not a valid scene ({written})"
    elif before.name == scene.name:
        other = f"the report of a different scene also named {scene.name!r}"
    else:
        other = f"the report of another scene ({before.name})"
    if force:
        return f"{other} (--force)"
    raise ValueError(f"`--out` = {str(out)!r} holds {other}; allowed: an empty folder, the "
                     f"report of the same scene ({scene.name}), or --force to write over it")


# --------------------------------------------------------------------------- subcommands


def _add_common(ap: argparse.ArgumentParser, top: bool = False) -> None:
    """``-v`` / ``-q`` on the top parser and on every subcommand (either place works:
    a subcommand's copy sets them only when given, so it never undoes the top one)."""
    verbose, quiet = (0, False) if top else (argparse.SUPPRESS, argparse.SUPPRESS)
    ap.add_argument("-v", "--verbose", action="count", default=verbose,
                    help="log more to stderr: -v what is done, -vv debugging detail")
    ap.add_argument("-q", "--quiet", action="store_true", default=quiet,
                    help="only errors on stderr: no progress bars, no summary line")


def _subcommand(sub, name: str, **kwargs) -> Parser:
    """A subcommand's parser; it takes ``-v`` / ``-q`` too (after its name)."""
    common = Parser(add_help=False)
    _add_common(common)
    ap = sub.add_parser(name, parents=[common], **kwargs)
    ap.set_defaults(parser_=ap)  # the parser that reports this subcommand's leftovers
    return ap


def _add_json(ap: argparse.ArgumentParser, what: str) -> None:
    ap.add_argument("--json", action="store_true",
                    help=f"print {what} as JSON on stdout instead of text")


def _add_out(ap: argparse.ArgumentParser, **kwargs) -> None:
    kwargs.setdefault("default", "out")
    kwargs.setdefault("help", "output folder, created if missing (default: out)")
    ap.add_argument("--out", **kwargs)


def _positive_int(text):
    try:
        value = int(text)
    except ValueError:
        value = None
    if value is None or value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; allowed: an integer >= 1")
    return value


def _add_methods(sub) -> None:
    m = _subcommand(sub, "methods", help="list the registered methods, scores and detectors",
                       description="List the lattice integrators, the continuum solvers "
                                   "(with their order), the scores and the shock "
                                   "detectors, one per line.")
    _add_json(m, "a list of {family, name, order} objects")
    m.set_defaults(func=_methods)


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
    text = "\n".join(f"{r['family']:<22} {r['name']:<18} "
                     + ("" if r["order"] is None else f"order {r['order']}") for r in rows)
    _emit(args, rows, text)
    return 0


def _add_run(sub) -> None:
    s = _subcommand(
        sub, "run", help="run a scene (a TOML file or a built-in name) and write its report",
        description="Run one scene: the lattice, the continuum methods it names, the "
                    "scores and the shock times; write report.md, report.html, "
                    "scores.json, fields.nc, the figures and the resolved scene.toml "
                    "into --out.\n\nA non-empty --out is refused unless it holds the "
                    "report of the same scene, as hertzshock wrote it (then it is "
                    "overwritten, and the summary says so), or --force is given (files "
                    "hertzshock did not write are then kept, never deleted).",
        epilog="Built-in scenes: hertzshock run --list.")
    s.add_argument("scene", nargs="?", help="a scene file (TOML) or a built-in scene name")
    s.add_argument("--list", action="store_true",
                   help="list the built-in scenes, one line each, and run nothing")
    _add_out(s)
    s.add_argument("--dry-run", action="store_true",
                   help="print the plan and its cost estimate, run nothing")
    _add_json(s, "the summary (files written, shock times, seconds), or the plan or the "
                 "list,")
    _writer_options(s, budgets=True)
    s.set_defaults(func=_run)


def _list_scenes(args) -> int:
    from .scene import Scene, builtin_scenes

    rows = [{"name": name, "description": Scene.load(name).description}
            for name in builtin_scenes()]
    width = max(len(r["name"]) for r in rows)
    _emit(args, rows, "\n".join(f"{r['name']:<{width}}  {r['description']}" for r in rows))
    return 0


def _run(args) -> int:
    # imported in the order they are needed: a bad file or a plan over budget is refused
    # before any numerical library is imported (docs/robustness.md)
    from .scene import Scene

    if args.list:
        return _list_scenes(args)
    if args.scene is None:
        raise ValueError("the following arguments are required: scene (a scene file or a "
                         "built-in name: hertzshock run --list)")
    out = None if args.dry_run else _out(args.out)  # before the scene: a bad --out first
    _bound_first(args)
    scene = _budget(Scene.load(args.scene), args)
    from .cost import estimate
    from .plan import plan

    if args.dry_run:
        pl = plan(scene)  # the planner refuses here as run does
        lines = [*pl.describe(), estimate(pl).describe()]
        _emit(args, lines, "\n".join(lines))
        return 0
    with _locked(args):
        pl = plan(scene)  # refused (budget, geometry) before the run starts
        _check(out, "run")  # files of others in the way: refused before the run
        replaced = _same_scene(out, pl.scene, args.force)  # the resolved scene it writes
        from .run import execute

        log.info("running scene %s into %s", scene.name, out)
        result = execute(pl)
        paths = result.write(out)
    for stage, seconds in result.timings.items():
        log.info("%s: %.2f s", stage, seconds)
    if result.lattice is not None:
        log.debug("lattice: %s", result.lattice.stats)
    for method, field in result.continuum.items():
        log.debug("%s: %s", method, field.stats)
    summary = {"scene": scene.name, "written": [str(p) for p in paths],
               "replaced": replaced,
               "shock": None if result.shock is None else {
                   "predicted": result.shock.predicted, **result.shock.numerical},
               "seconds": result.timings.get("total")}
    note = f" (overwrote {replaced})" if replaced else ""
    _emit(args, summary, f"{scene.name}: wrote {len(paths)} files to {args.out}{note}")
    return 0


def _add_reproduce(sub) -> None:
    r = _subcommand(sub, "reproduce", help="the paper's figures 1-4 and a shock-time table",
                       description="Run every panel of the paper's figures 1-2 and the "
                                   "sweeps of figures 3-4; write one combined report.")
    r.add_argument("--quick", action="store_true", help="coarser, fewer sweep points")
    _add_out(r)
    r.add_argument("--workers", type=_positive_int, default=1,
                   help="processes for the sweeps of Figs 3-4 (default: 1, this process)")
    _add_json(r, "the list of files written")
    _writer_options(r)
    r.set_defaults(func=_reproduce)


def _add_plot(sub) -> None:
    g = _subcommand(sub, "plot", help="redraw the report and figures of a run or sweep folder "
                                      "from its stored data (computes nothing)",
                    description="Redraw the report, the figures, scores.json and scene.toml "
                                "of a folder written by hertzshock run or hertzshock sweep, "
                                "from its stored files alone.")
    g.add_argument("folder", help="a folder written by `hertzshock run` or `hertzshock sweep`")
    g.add_argument("--out", default=None,
                   help="write the redrawn files here (default: into FOLDER itself)")
    _add_json(g, "the list of files written")
    _writer_options(g)
    g.set_defaults(func=_plot)


def _plot(args) -> int:
    """``hertzshock plot DIR [--out DIR2]``: redraw a run's or a sweep's report."""
    from ._io import lock_folder
    from .loading import redraw

    out = _out(args.out) if args.out is not None else None
    target = out if out is not None else Path(args.folder)
    with lock_folder(target, wait=args.wait):  # one writer: never undoes another's output
        paths = redraw(args.folder, out)
    _emit(args, [str(p) for p in paths],
          f"{args.folder}: redrew {len(paths)} files in {args.out or args.folder}")
    return 0


def _reproduce(args) -> int:
    from .reproduce import reproduce

    with _locked(args):
        paths = reproduce(_out(args.out), quick=args.quick, progress=_progress(args),
                          workers=args.workers)
    _emit(args, [str(p) for p in paths], f"wrote {len(paths)} files to {args.out}")
    return 0


def _add_atlas(sub) -> None:
    a = _subcommand(sub, "atlas", help="the Riemann atlas: the chain's dispersive shocks "
                                       "and fans against every edge prediction",
                    description="Riemann problems on the chain over jump strength and "
                                "exponent: measured edges against KdV, Toda, DSW fitting "
                                "and the dispersionless models; atlas.md, .csv, .json and "
                                "figures in --out.")
    a.add_argument("--quick", action="store_true", help="fewer points, shorter runs")
    _add_out(a, default="out/atlas", help="output folder (default: out/atlas)")
    a.add_argument("--workers", type=_positive_int, default=1,
                   help="processes (default: 1, this process)")
    a.add_argument("--continuum", action="store_true",
                   help="also solve the long-wave model and the p-system on the dispersive "
                        "shocks from D/d0 = 0.1 up and measure their waves like the chain's")
    _add_json(a, "the list of files written")
    _writer_options(a)
    a.set_defaults(func=_atlas)


def _atlas(args) -> int:
    from .atlas import write_atlas

    with _locked(args):  # write_atlas checks the folder before it runs
        paths = write_atlas(_out(args.out), quick=args.quick, workers=args.workers,
                            continuum=args.continuum)
    _emit(args, [str(p) for p in paths], f"wrote {len(paths)} files to {args.out}")
    return 0


def _add_studies(sub) -> None:
    for name, levels, text in (("converge", 4, "convergence study of a scene's methods"),
                               ("work-precision", 5, "work-precision charts of a scene")):
        c = _subcommand(sub, name, help=f"{text} (Markdown, CSV, log-log PNG)",
                           description=f"The {text}: every method at resolutions of ratio "
                                       "2, errors against its own model's reference (the "
                                       "exact solution where one exists, else its own "
                                       "finest level), the distance between models apart, "
                                       "observed orders; Markdown, CSV and log-log PNG in "
                                       "--out.")
        c.add_argument("scene", help="a TOML file or a built-in scene name")
        c.add_argument("--methods", nargs="+", help="solver/integrator names (default: all)")
        c.add_argument("--levels", type=int, default=levels,
                       help=f"resolutions per series, ratio 2 (default: {levels})")
        _add_out(c)
        _add_json(c, "the list of files written")
        _writer_options(c)
        if name == "converge":
            c.add_argument("--continuum-limit", action="store_true",
                           help="instead of the methods: the chain's own convergence to "
                                "its continuum, the pulse widened (eps halved) --levels "
                                "times, scored at 0.5 and 1.5 T_s (continuum_limit.md, "
                                ".csv, .png)")
            c.add_argument("--window", type=int, default=9,
                           help="with --continuum-limit: the local average's width past "
                                "breaking, in beads (odd; default: 9)")
        if name == "work-precision":
            c.add_argument("--repeats", type=int, default=3,
                           help="runs per resolution, minimum time kept (default: 3)")
            c.add_argument("--no-shock-time", action="store_true",
                           help="skip the cost-of-knowing-T_s chart")
        c.set_defaults(func=_study)


def _study(args) -> int:
    out = _out(args.out)
    with _locked(args):
        _check(out, args.command)  # refused before the study runs
        return _study_locked(args, out)


def _study_locked(args, out) -> int:
    from . import study_report
    from .studies import converge, work_precision

    if args.command == "converge" and args.continuum_limit:
        from .studies import continuum_limit

        if args.methods:
            raise ValueError("`--methods` does not apply with --continuum-limit (the chain "
                             "runs with the scene's [solvers.lattice] integrator), got "
                             f"{' '.join(args.methods)}")
        limit = continuum_limit(args.scene, levels=args.levels, window=args.window)
        paths = study_report.write_continuum_limit(limit, out, meta={"scene": args.scene})
    elif args.command == "converge":
        result = converge(args.scene, methods=args.methods, levels=args.levels)
        paths = study_report.write_convergence(result, out,
                                               meta={"scene": args.scene})
    else:
        from .studies import shock_time_costs, split_methods

        result = work_precision(args.scene, methods=args.methods, levels=args.levels,
                                repeats=args.repeats)
        shock = None
        if not args.no_shock_time:  # the methods asked for, and only those
            cont, latt = split_methods(args.methods) if args.methods else (None, None)
            kw = {} if args.methods is None else {
                "methods": cont, "integrators": latt, "lattice": bool(latt)}
            shock = shock_time_costs(args.scene, **kw)
        paths = study_report.write_work_precision(result, out, shock=shock,
                                                  meta={"scene": args.scene})
    _emit(args, [str(p) for p in paths], f"{args.scene}: wrote {len(paths)} files to "
                                         f"{args.out}")
    return 0


def _size(text):
    from ._checks import parse_size

    try:
        return parse_size(text, "--max-memory")
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def _steps(text):
    try:
        value = float(text)
    except ValueError:
        value = None
    if value is None or not value >= 1 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; allowed: a number of "
                                         "steps >= 1 (e.g. 1e9)")
    return int(value)


def _seconds(text):
    try:
        value = float(text)
    except ValueError:
        value = None
    if value is None or not 0 < value < float("inf"):
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; allowed: seconds > 0 "
                                         "(e.g. 10)")
    return value


def _writer_options(ap, budgets=False):
    ap.add_argument("--wait", action="store_true",
                    help="wait for another process writing the same --out (default: refuse)")
    ap.add_argument("--force", action="store_true",
                    help="write into an --out that holds another output or files hertzshock "
                         "did not write: the output is replaced, those files are kept (moved "
                         "into hertzshock-kept-<time>/ only where a new file takes their "
                         "name), never deleted")
    if budgets:
        ap.add_argument("--max-memory", type=_size, default=None, metavar="SIZE",
                        help='memory budget, e.g. "8GiB" (default: [limits] or 4 GiB)')
        ap.add_argument("--max-steps", type=_steps, default=None, metavar="N",
                        help="lattice step budget (default: [limits] or 1e8)")


def _add_sweep(sub) -> None:
    w = _subcommand(sub, "sweep", help="a parameter sweep: one record per point, resumable",
                       description="Run a sweep: one stored record per point (run again, "
                                   "only the missing points are computed), summaries in "
                                   "--out.")
    w.add_argument("sweep", help="a sweep file, or a built-in sweep (e.g. fig3a)")
    w.add_argument("--out", required=True, help="output folder (records and summaries)")
    w.add_argument("--workers", type=_positive_int, default=None,
                   help="processes (default: the cores; 1 runs in this process)")
    w.add_argument("--scheduler", default=None, metavar="ADDRESS|local",
                   help="run on Dask distributed: a scheduler address, or 'local' to "
                        "start a LocalCluster")
    w.add_argument("--scheduler-timeout", type=_seconds, default=None, metavar="SECONDS",
                   help="how long to try reaching the --scheduler address before refusing "
                        "it (default: 10)")
    w.add_argument("--retry-failed", action="store_true",
                   help="compute again the points stored as failed")
    w.add_argument("--dry-run", action="store_true", help="list the points, run nothing")
    _add_json(w, "the manifest (or the points with --dry-run)")
    _writer_options(w, budgets=True)
    w.set_defaults(func=_sweep)


def _sweep(args) -> int:
    from .sweeps.spec import Sweep  # the file is read and checked before the engine loads

    sweep = Sweep.load(args.sweep)
    if args.max_memory is not None or args.max_steps is not None:
        sweep = dataclasses.replace(sweep, base=_budget(sweep.base, args))
    if args.dry_run:
        points = [{"point": pt.index, "key": pt.key[:16], **pt.values} for pt in sweep.points()]
        _emit(args, points,
              "\n".join(f"{pt['point']}: " + ", ".join(f"{k} = {v}" for k, v in pt.items()
                                                      if k not in ("point", "key"))
                        for pt in points))
        return 0
    from .sweeps import SweepInterrupted, run_sweep

    if args.scheduler_timeout is not None and args.scheduler is None:
        raise ValueError(f"`--scheduler-timeout` = {args.scheduler_timeout:g} is not allowed "
                         "without --scheduler; allowed: --scheduler ADDRESS with it")
    timeout = {} if args.scheduler_timeout is None else {
        "scheduler_timeout": args.scheduler_timeout}
    replaced = (Path(args.out) / "sweep.json").is_file()  # summaries written before
    try:
        with _locked(args):  # run_sweep checks the folder before any record
            result = run_sweep(sweep, _out(args.out), workers=args.workers,
                               scheduler=args.scheduler, retry_failed=args.retry_failed,
                               progress=_progress(args), **timeout)
    except SweepInterrupted as exc:  # by SIGINT, SIGTERM or SIGHUP: summaries written
        return _stopped(exc, str(exc))
    summary = {k: v for k, v in result.manifest().items() if k != "versions"}
    _emit(args, summary,
          f"{sweep.name}: {result.stored} of {result.unique} points stored in {args.out} "
          f"({result.computed} computed, {result.reused} reused, {result.failed} failed; "
          f"{result.seconds:.1f} s on {result.executor})"
          + ("; replaced the previous summaries" if replaced else ""))
    if result.failed:
        print(f"{PROG}: {result.failed} point(s) failed; their errors are in "
              f"{Path(args.out) / 'summary.csv'} (`--retry-failed` computes them again)",
              file=sys.stderr)
        return 1
    return 0


def _add_shock_time(sub) -> None:
    s = _subcommand(
        sub, "shock-time", help="the predicted shock time of the sech pulse Y0 = a sech(b X)",
        description="Predicted shock (breaking) time of the quasi-continuum from the "
                    "pulse Y0 = a sech(b X): T_s in continuum units, t_s = T_s / eps in "
                    "lattice time, the breaking characteristic's X0, the breaking "
                    "position and any degeneracy (p < 1 at delta0 = 0: tail-dominated, "
                    "use --theta).")
    s.add_argument("--p", type=float, required=True, help="contact exponent p > 0")
    s.add_argument("--delta0", type=float, required=True, help="precompression >= 0")
    s.add_argument("--a", type=float, default=0.01, help="pulse amplitude (default 0.01)")
    s.add_argument("--b", type=float, default=0.3, help="pulse inverse width (default 0.3)")
    s.add_argument("--eps", type=float, default=1.0,
                   help="long-wave scale, t = T / eps (default 1)")
    s.add_argument("--theta", type=float, default=None,
                   help="amplitude restriction 0 < theta < 1 (min over Y0 >= theta a)")
    s.add_argument("--direction", type=int, default=1,
                   help="+1 right-moving (default), -1 left-moving")
    _add_json(s, "one object (p, delta0, direction, a, b, eps, theta, T_s, t_s, x0, "
                 "position, degenerate, reason; null for an infinite time)")
    s.set_defaults(func=_shock_time)


def _finite_or_none(value: float | None) -> float | None:
    import math

    return value if value is None or math.isfinite(value) else None


def _shock_time(args) -> int:
    import math

    from .cost import log_shock_time_floor

    if not args.eps > 0 or args.eps == float("inf"):
        raise ValueError(f"`eps` must be positive and finite, got {args.eps!r}")
    # a time whose lower bound is past a float is refused before scipy is imported; the
    # prediction refuses the rest of them in its own words
    floor = log_shock_time_floor(args.p, args.delta0, args.a, args.b)
    if floor is not None and floor > math.log(sys.float_info.max):
        raise ValueError(
            f"`p` = {args.p:g}, `delta0` = {args.delta0:g}, `a` = {args.a:g}, `b` = "
            f"{args.b:g}: the predicted T_s >= 10^{floor / math.log(10):.1f} overflows a "
            "float; allowed: parameters with T_s < 1e308 (a larger `a` or `delta0` for "
            "this `p`)")
    from continuum import Flux, Sech, shock_time

    flux = Flux(p=args.p, delta0=args.delta0, direction=args.direction)
    pred = shock_time(flux, Sech(a=args.a, b=args.b), theta=args.theta)
    t_s = pred.lattice_time(args.eps)
    record = {
        "p": flux.p, "delta0": flux.delta0, "direction": flux.direction,
        "a": args.a, "b": args.b, "eps": args.eps, "theta": args.theta,
        "T_s": _finite_or_none(pred.time), "t_s": _finite_or_none(t_s), "x0": pred.x0,
        "position": pred.position, "degenerate": pred.degenerate, "reason": pred.reason,
    }
    lines = [f"T_s = {pred.time:.10g} (continuum)   "
             f"t_s = T_s / eps = {t_s:.10g} (lattice, eps = {args.eps:g})"]
    if pred.x0 is not None:
        lines.append(f"X0 = {pred.x0:.10g}   breaking position = {pred.position:.10g}")
    lines.append(f"degenerate: {'yes' if pred.degenerate else 'no'}")
    if pred.reason:
        lines.append(f"note: {pred.reason}")
    _emit(args, record, "\n".join(lines))
    return 0


def _add_demo(sub) -> None:
    d = _subcommand(sub, "demo", help="space-time strain of the paper's p = 1.5 pulse",
                       description="The paper's figure 1, right column: the chain for "
                                   "d0 = 0, 0.001, 0.01 from the right-moving sech pulse "
                                   "(a = 0.01, b = 0.3, eps = 1); writes "
                                   "spacetime_p1.5.png and spacetime_p1.5.nc.")
    _add_out(d, default="out/demo", help="output folder, created if missing (default: "
                                          "out/demo)")
    _add_json(d, "the list of files written")
    _writer_options(d)
    d.set_defaults(func=_demo)


def _demo(args) -> int:
    from .demo import run as demo

    with _locked(args):
        paths = demo(_out(args.out))
    _emit(args, [str(p) for p in paths], "\n".join(f"wrote {p}" for p in paths))
    return 0


def _tools() -> dict | None:
    """The ``benchmarks`` package's tools (name -> Tool), or None where it is absent.

    The package lives in the source repository beside the library and is not in the
    wheel: an installed ``hertzshock`` does not have it.
    """
    try:
        module = importlib.import_module("benchmarks")
    except ImportError:
        return None
    return getattr(module, "TOOLS", None)  # None: some other package named benchmarks


NO_TOOLS = ("the benchmarks package is not available: it is part of the source "
            "repository, not of the installed package; run from a checkout with it on "
            "the path (make bench, or PYTHONPATH=. hertzshock bench ...)")


def _add_bench(sub) -> None:
    tools = _tools()
    listing = ("" if tools is None else "Tools:\n" + "\n".join(
        f"  {name:<18} {tool.summary}" for name, tool in tools.items()))
    b = _subcommand(
        sub, "bench", help="benchmarks, hard-case matrices, doc generators (a checkout's)",
        description="Run one tool of the benchmarks package (a source checkout's, not "
                    "installed with the package). Each has its own options: hertzshock "
                    "bench TOOL --help.",
        epilog=listing or NO_TOOLS)
    b.add_argument("tool", metavar="TOOL", nargs=None if tools else "?",
                   choices=list(tools) if tools else None, help="the tool to run (below)")
    b.add_argument("args", nargs=argparse.REMAINDER, metavar="...",
                   help="the tool's own options")
    b.set_defaults(func=_bench)


def _bench(args) -> int:
    tools = _tools()
    if tools is None:
        print(f"{PROG} bench: error: {NO_TOOLS}", file=sys.stderr)
        return 2
    return importlib.import_module(tools[args.tool].module).main(args.args)


# --------------------------------------------------------------------------- entry point

SUBCOMMANDS = (_add_reproduce, _add_atlas, _add_run, _add_plot, _add_studies, _add_sweep,
               _add_methods, _add_shock_time, _add_demo, _add_bench)


def parser() -> Parser:
    """The ``hertzshock`` argument parser (every subcommand)."""
    ap = Parser(prog=PROG, description=DESCRIPTION,
                epilog="Each command's options: hertzshock command --help.")
    ap.add_argument("--version", action=_Version, help="show the version and exit")
    _add_common(ap, top=True)
    sub = ap.add_subparsers(dest="command", required=True, metavar="command")
    for add in SUBCOMMANDS:
        add(sub)
    return ap


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line ``argv`` (default: ``sys.argv[1:]``); its exit code.

    SIGINT, SIGTERM and SIGHUP stop any command alike (compare._signals): what finished
    is kept, one line on stderr, exit code 130, 143 or 129.
    """
    with _signals.stopping():
        try:
            from ._io import COMMAND

            argv = list(sys.argv[1:] if argv is None else argv)
            token = COMMAND.set(shlex.join([PROG, *argv]))  # the `history` of fields.nc
            try:
                return _main(argv)
            finally:
                COMMAND.reset(token)
        except KeyboardInterrupt as exc:  # a stop outside _main's own handler
            return _stopped(exc)


def _stopped(exc: BaseException, line: str | None = None) -> int:
    """Say in one line what stopped the command (``line``, else the signal's words); the
    exit code. A further signal from here on ends the process at once."""
    _signals.finish()
    print(f"{PROG}: {line or _signals.reason(exc)}", file=sys.stderr)
    return _signals.exit_code(exc)


@contextlib.contextmanager
def _forcing(args):
    """``--force`` for the writers of this command (:data:`compare._io.FORCE`)."""
    from ._io import FORCE

    token = FORCE.set(bool(getattr(args, "force", False)))
    try:
        yield
    finally:
        FORCE.reset(token)


def _main(argv: list[str]) -> int:
    logging_state = None
    try:
        ap = parser()
        args, extra = ap.parse_known_args(argv)
        if extra:  # said by the subcommand's parser: its name and its --help
            getattr(args, "parser_", ap).error(f"unrecognized arguments: {' '.join(extra)}")
        logging_state = _configure_logging(args.verbose, args.quiet)
        with _forcing(args):
            return args.func(args)
    except SystemExit as exc:  # argparse: 0 for --help / --version, 2 for bad arguments
        return int(exc.code or 0)
    except (ValueError, TypeError) as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # an output folder or file that cannot be written
        where = f": {exc.filename}" if exc.filename else ""
        if exc.errno in (errno.EFBIG, errno.ENOSPC, errno.EDQUOT):  # the disk, not the input
            print(f"{PROG}: run failed: cannot write the outputs ({exc.strerror})"
                  f"{where}", file=sys.stderr)
            return 1
        print(f"{PROG}: error: {exc.strerror or exc}{where}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:  # SIGINT, SIGTERM, SIGHUP (compare._signals)
        return _stopped(exc)
    except Exception as exc:
        # imported only here: a refused input must not wait for the numerical libraries
        from .errors import RUN_ERRORS
        from .sweeps import SweepFailed, SweepInterrupted

        if isinstance(exc, SweepInterrupted):  # a sweep inside a command (reproduce)
            return _stopped(exc, str(exc))
        if not isinstance(exc, RUN_ERRORS + (SweepFailed,)):
            raise
        print(f"{PROG}: run failed: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
    finally:
        if logging_state is not None:
            _restore_logging(logging_state)


if __name__ == "__main__":
    sys.exit(main())
