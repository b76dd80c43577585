"""Benchmark: the cost estimate against the measured peak RSS and wall time of every
built-in scene, sweep and the README's ``reproduce --quick``, one fresh process each.

``hertzshock bench cost-bound [--repeats R] [--only NAME ...] [--markdown]`` plans each
case in this process (:func:`compare.cost.estimate`, or :func:`compare.cost.total` for
a command that runs several plans), then runs its command (``python -m compare.cli``,
into a new temporary folder) ``R`` times in interleaved rounds and prints one JSON line
per case (``cost-bound.case``: the estimate, the median wall seconds, the median CPU
seconds, the largest peak RSS, their ratios to the estimate and whether each lies in
``[estimate / 3, estimate]``) and a summary (``cost-bound.summary``: the load before
and after, the CPU). ``--markdown`` prints the table of docs/robustness.md instead.
Each run is also printed on stderr as it ends (``cost-bound.run``, with the load).

The child is waited for with :func:`os.wait4`, whose resource usage is the child's own:
``ru_maxrss`` (what GNU ``/usr/bin/time -v`` prints as "Maximum resident set size", in
KiB) and ``ru_utime + ru_stime``; the wall time is this process's clock around the
child's life.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

from benchmarks import parser
from benchmarks.run import machine

ROOT = Path(__file__).resolve().parent.parent
#: The band the estimate promises: measured / estimate within [1 / BAND, 1].
BAND = 3.0
#: Cases that take minutes (the heavy ones: the slow test's, not the fast suite's).
HEAVY = ("dsw", "sweep:fig3a", "sweep:fig3b", "sweep:fig4a", "sweep:fig4b",
         "reproduce --quick")


def _scene_cost(name: str):
    from compare.cost import estimate
    from compare.plan import plan
    from compare.scene import Scene

    return estimate(plan(Scene.load(name)))


def _sweep_costs(sweep) -> list:
    from compare.cost import estimate
    from compare.plan import plan

    return [estimate(plan(point.scene)) for point in sweep.points()]


def _quick(scene):
    """``reproduce --quick``'s panel: a coarser shock-time resolution (compare.reproduce)."""
    return scene.replace(**{"outputs.resolution": max(scene.outputs["resolution"], 1.0)})


def reproduce_cost(quick: bool = True):
    """The estimate of ``hertzshock reproduce [--quick]``: its panels (reports drawn,
    results kept) and its sweeps' points, one after another in one process."""
    from compare.cost import estimate, total
    from compare.plan import plan
    from compare.reproduce import PANELS, SWEEPS
    from compare.scene import Scene
    from compare.sweeps import Sweep

    panels = [estimate(plan(_quick(Scene.load(n)) if quick else Scene.load(n)))
              for n in PANELS]
    points = []
    for name in SWEEPS:
        sweep = Sweep.load(name)
        if quick:
            sweep = sweep.thinned(2, **{"outputs.resolution": max(
                sweep.base.outputs["resolution"], 1.0)})
        points += _sweep_costs(sweep)
    # its figures: the two of Figs 3-4, and each sweep's own summary figure
    return total(panels + points, keep=True,
                 report=[True] * len(panels) + [False] * len(points),
                 figures=2 + len(SWEEPS))


def cases(names: Sequence[str] | None = None) -> dict:
    """Case name -> (the command's arguments after ``hertzshock``, its estimate): every
    built-in scene (``run NAME``), every built-in sweep (``sweep:NAME``: ``sweep NAME
    --workers 1``) and ``reproduce --quick``. The output folder is appended when run."""
    import compare
    from compare.cost import total
    from compare.sweeps import Sweep, builtin_sweeps

    wanted = None if names is None else set(names)
    out = {}
    for name in compare.builtin_scenes():
        if wanted is None or name in wanted:
            out[name] = (["run", name, "-q", "--out"], _scene_cost(name))
    for name in builtin_sweeps():
        key = f"sweep:{name}"
        if wanted is None or key in wanted:
            out[key] = (["sweep", name, "--workers", "1", "-q", "--out"],
                        total(_sweep_costs(Sweep.load(name))))
    if wanted is None or "reproduce --quick" in wanted:
        out["reproduce --quick"] = (["reproduce", "--quick", "-q", "--out"],
                                    reproduce_cost(quick=True))
    return out


def measure(argv: list[str], cwd: Path, timeout: float = 3600.0) -> dict:
    """One fresh process of ``argv``: its exit code, wall and CPU seconds and peak RSS
    (MiB), from :func:`os.wait4` (the child's own usage, not this process's)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])])}
    with tempfile.TemporaryFile() as err:  # a file, not a pipe: a child never blocks on it
        start = time.perf_counter()
        child = subprocess.Popen(argv, cwd=cwd, env=env, stdin=subprocess.DEVNULL,
                                 stdout=subprocess.DEVNULL, stderr=err)
        deadline = start + timeout
        while True:
            pid, status, usage = os.wait4(child.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() > deadline:
                child.kill()
                pid, status, usage = os.wait4(child.pid, 0)
                break
            time.sleep(0.02)
        wall = time.perf_counter() - start
        err.seek(0)
        text = err.read().decode(errors="replace").strip()
    child.returncode = os.waitstatus_to_exitcode(status)  # reaped here, not by Popen
    return {"exit": child.returncode, "seconds": wall,
            "cpu": usage.ru_utime + usage.ru_stime, "rss_mib": usage.ru_maxrss / 1024,
            "stderr": text}


def run_case(args: list[str], folder: Path, timeout: float = 3600.0) -> dict:
    """``hertzshock ARGS FOLDER/out`` measured in a fresh process (``folder`` new)."""
    folder.mkdir(parents=True)
    return measure([sys.executable, "-m", "compare.cli", *args, str(folder / "out")],
                   folder, timeout)


def row(name: str, cost, runs: list[dict]) -> dict:
    """The case's record: the estimate, the measured medians and their ratios."""
    wall = statistics.median(r["seconds"] for r in runs)
    cpu = statistics.median(r["cpu"] for r in runs)
    rss = max(r["rss_mib"] for r in runs)
    est_mib = cost.memory_bytes / 2**20
    ratio_mem, ratio_wall = rss / est_mib, wall / cost.seconds
    mem_part, _ = cost.dominant(0)
    wall_part, _ = cost.dominant(1)
    return {"bench": "cost-bound.case", "case": name,
            "exit": max(r["exit"] for r in runs), "repeats": len(runs),
            "estimate_mib": est_mib, "rss_mib": rss, "memory_ratio": ratio_mem,
            "estimate_seconds": cost.seconds, "seconds": wall, "cpu_seconds": cpu,
            "wall_ratio": ratio_wall, "cpu_ratio": cpu / cost.seconds,
            "memory_in_band": 1 / BAND <= ratio_mem <= 1.0,
            "wall_in_band": 1 / BAND <= ratio_wall <= 1.0,
            "memory_part": mem_part, "wall_part": wall_part,
            "stderr": runs[-1]["stderr"][-300:]}


def command_of(case: str) -> str:
    """The command line of a case, as a user types it."""
    if case.startswith("sweep:"):
        return f"hertzshock sweep {case[6:]} --workers 1"
    if case.startswith("reproduce"):
        return f"hertzshock {case}"
    return f"hertzshock run {case}"


def markdown(rows: list[dict]) -> str:
    """The table of docs/robustness.md (each command with ``--out DIR``)."""
    out = ["| command | memory estimate MiB | peak RSS MiB | RSS / estimate | wall estimate s "
           "| wall s | wall / estimate | CPU s | CPU / estimate | dominant part: memory; "
           "wall |", "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        parts = (r["memory_part"] if r["memory_part"] == r["wall_part"]
                 else f"{r['memory_part']}; {r['wall_part']}")
        out.append(f"| `{command_of(r['case'])}` | {r['estimate_mib']:.0f} | "
                   f"{r['rss_mib']:.0f} | {r['memory_ratio']:.2f} | "
                   f"{r['estimate_seconds']:.1f} | {r['seconds']:.1f} | "
                   f"{r['wall_ratio']:.2f} | {r['cpu_seconds']:.1f} | {r['cpu_ratio']:.2f} | "
                   f"{parts} |")
    return "\n".join(out)


def main(argv: Sequence[str] | None = None) -> int:
    ap = parser("cost-bound", __doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=3, help="runs per case (default 3)")
    ap.add_argument("--markdown", action="store_true", help="print the table of "
                    "docs/robustness.md instead of JSON lines")
    ap.add_argument("--only", nargs="+", metavar="NAME",
                    help="these cases only (a scene's name, sweep:NAME, 'reproduce --quick')")
    ap.add_argument("--light", action="store_true",
                    help="leave out the heavy cases (" + ", ".join(HEAVY) + ")")
    args: argparse.Namespace = ap.parse_args(argv)
    if args.repeats < 1:
        raise ValueError(f"`--repeats` = {args.repeats} is not allowed; allowed: 1 or more")
    todo = cases(args.only)
    if args.only and (missing := sorted(set(args.only) - set(todo))):
        raise ValueError(f"`--only` = {missing[0]!r} is not a case; allowed: a built-in "
                         "scene's name, sweep:NAME of a built-in sweep, 'reproduce --quick'")
    if args.light:
        todo = {k: v for k, v in todo.items() if k not in HEAVY}
    load_before = os.getloadavg()
    runs = {name: [] for name in todo}
    with tempfile.TemporaryDirectory(prefix="hertzshock-cost-") as tmp:
        for k in range(args.repeats):
            for name, (command, _) in todo.items():
                runs[name].append(run_case(command, Path(tmp) / f"{k}-{len(runs[name])}-"
                                           f"{name.replace(':', '-').replace(' ', '')}"))
                # each run as it ends, on stderr: a long session keeps what it measured
                print(json.dumps({"bench": "cost-bound.run", "case": name, "round": k,
                                  "load": os.getloadavg()[0], **runs[name][-1]}),
                      file=sys.stderr, flush=True)
    rows = [row(name, cost, runs[name]) for name, (_, cost) in todo.items()]
    summary = {"bench": "cost-bound.summary", "load_before": list(load_before),
               "load_after": list(os.getloadavg()), "cpu": machine()["cpu_model"],
               "repeats": args.repeats,
               "memory_in_band": sum(r["memory_in_band"] for r in rows),
               "wall_in_band": sum(r["wall_in_band"] for r in rows), "cases": len(rows)}
    if args.markdown:
        print(markdown(rows))
        print(f"\nload average {load_before[0]:.1f} before, {os.getloadavg()[0]:.1f} after; "
              f"{summary['cpu']}; medians of {args.repeats} interleaved rounds")
        return 0
    for r in rows:
        print(json.dumps(r))
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
