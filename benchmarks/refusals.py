"""Benchmark: every refused input of docs/robustness.md, from the command line, one fresh
process each: its exit code, its message, its wall time and its peak RSS.

``hertzshock bench refusals [--repeats R] [--markdown]`` runs ``python -m compare.cli``
on each input (written into a temporary folder), ``R`` interleaved rounds, and prints
one JSON line per input (``refusals.case``: the median wall seconds, the largest peak
RSS in MiB, the exit code, the number of stderr lines and the message) and one summary
(``refusals.summary``: the wall and RSS of the bare interpreter, ``python -c pass``, and
of numpy's import alone, measured the same way, the largest of the inputs', the load
and the CPU). ``--markdown`` prints the table of docs/robustness.md instead.
The wall time and the peak RSS are GNU ``/usr/bin/time``'s (``%e``, ``%M``: what
``/usr/bin/time -v`` prints as "Maximum resident set size"); ``%e`` has 10 ms steps.

The goal: each input refused (exit 2, one line naming its key or file) in under 1 s,
with a peak RSS a few MB above the bare interpreter's (numpy's import alone is about
15 MB; the numerical libraries, numba, scipy, xarray, matplotlib, clawpack and dask,
are never imported on the way to a refusal).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path

from benchmarks import parser
from benchmarks.run import machine
from compare._io import atomic_path

ROOT = Path(__file__).resolve().parent.parent
TIME = "/usr/bin/time"  # GNU time: -o FILE -f "%e %M" (wall seconds, peak RSS in KiB)

#: name -> (what the input is, the command's arguments, the files it needs: name -> text,
#: bytes or a function making the text; "fifo" makes a named pipe). Paths are relative to
#: the temporary folder.
CASES = {
    "p50": ("`p = 50, delta0 = 0, a = 10, sites = 200`", ["run", "p50.toml", "--dry-run"],
            {"p50.toml": "[material]\np = 50\ndelta0 = 0\n[initial]\na = 10\n[chain]\n"
                         "sites = 200\n[outputs]\nprofile_times = [100]\n"}),
    "tiny_mass": ("`masses = [1e-300]`", ["run", "mass.toml", "--dry-run"],
                  {"mass.toml": "[effects]\nmasses = [1e-300]\n[outputs]\n"
                                "profile_times = [100]\n"}),
    "tiny_dt": ("`[solvers.lattice] dt = 1e-9`", ["run", "dt.toml", "--dry-run"],
                {"dt.toml": "[solvers.lattice]\ndt = 1e-9\n[outputs]\nprofile_times = [100]\n"}),
    "long_shock_search": ("`p = 1.0001, delta0 = 0.01, shock_time = true`",
                          ["run", "search.toml", "--dry-run"],
                          {"search.toml": "[material]\np = 1.0001\ndelta0 = 0.01\n"
                                          "[outputs]\nshock_time = true\n"}),
    "billion_sites": ("`[chain] sites = 1000000000`", ["run", "big.toml", "--dry-run"],
                      {"big.toml": "[chain]\nsites = 1000000000\n[outputs]\n"
                                   "profile_times = [10]\n"}),
    "methods_sites": ("`[chain] sites = 1000000000` in a scene with a continuum method and "
                      "scores", ["run", "big1b.toml", "--dry-run"],
                      {"big1b.toml": "[chain]\nsites = 1000000000\n[solvers.characteristics]\n"
                                     "[outputs]\nprofile_times = [0.0, \"1 Ts\"]\n"
                                     "scores = [\"l1\"]\n"}),
    "late_profile": ("`profile_times = [1e9]`", ["run", "late.toml", "--dry-run"],
                     {"late.toml": "[outputs]\nprofile_times = [1e9]\n"}),
    "fine_record": ("`resolution = 1e-9` (with `shock_time = true`)",
                    ["run", "fine.toml", "--dry-run"],
                    {"fine.toml": "[outputs]\nresolution = 1e-9\nshock_time = true\n"}),
    "million_times": ("10**6 profile times", ["run", "times.toml", "--dry-run"],
                      {"times.toml": lambda: "[outputs]\nprofile_times = [" + ", ".join(
                          str(i) for i in range(1, 10**6 + 1)) + "]\n"}),
    "fast_striker": ("`striker = { velocity = 1e300 }`",
                     ["run", "striker.toml", "--dry-run"],
                     {"striker.toml": "[effects]\nstriker = { velocity = 1e300 }\n"
                                      "[outputs]\nprofile_times = [10]\n"}),
    "dev_zero": ("`/dev/zero` as scene", ["run", "/dev/zero", "--dry-run"], {}),
    "dev_urandom": ("`/dev/urandom` as scene", ["run", "/dev/urandom", "--dry-run"], {}),
    "fifo": ("a named pipe as scene", ["run", "pipe", "--dry-run"], {"pipe": "fifo"}),
    "base_zero": ("`/dev/zero` as sweep base", ["sweep", "zero.toml", "--out", "o",
                                                 "--dry-run"],
                  {"zero.toml": 'base = "/dev/zero"\n[axes]\n"material.p" = [1.5]\n'}),
    "base_urandom": ("`/dev/urandom` as sweep base",
                     ["sweep", "urandom.toml", "--out", "o", "--dry-run"],
                     {"urandom.toml": 'base = "/dev/urandom"\n[axes]\n"material.p" = [1.5]\n'}),
    "base_fifo": ("a named pipe as sweep base", ["sweep", "fifo.toml", "--out", "o",
                                                  "--dry-run"],
                  {"pipe2": "fifo",
                   "fifo.toml": 'base = "pipe2"\n[axes]\n"material.p" = [1.5]\n'}),
    "nesting": ("500 levels of TOML nesting", ["run", "deep.toml", "--dry-run"],
                {"deep.toml": "a = " + "[" * 500 + "]" * 500 + "\n"}),
    "center": ("`center = -1e6`", ["run", "center.toml", "--dry-run"],
               {"center.toml": "[initial]\ncenter = -1e6\n[outputs]\nprofile_times = [10]\n"}),
    "sites50": ("`sites = 50` (automatic centre at 83)", ["run", "s50.toml", "--dry-run"],
                {"s50.toml": "[chain]\nsites = 50\n[outputs]\nprofile_times = [10]\n"}),
    "out_empty": ('`--out ""`', ["run", "fig1b", "--out", ""], {}),
    "not_utf8": ("a non-UTF-8 sweep file", ["sweep", "bad.toml", "--out", "o", "--dry-run"],
                 {"bad.toml": b"name = '\xff'\n"}),
    "too_large": ("a file over 1 MiB", ["run", "large.toml", "--dry-run"],
                  {"large.toml": "#" * (2**20 + 1)}),
    "shock_p400": ("`shock-time --p 400 --delta0 0.01`",
                   ["shock-time", "--p", "400", "--delta0", "0.01"], {}),
    # sizes a user names, bounded before anything of theirs is built
    "phases": ("`phases = 1000000` (a scene with scores)", ["run", "phases.toml", "--dry-run"],
               {"phases.toml": "[outputs]\nprofile_times = [10]\nscores = [\"l2\"]\n"
                               "phases = 1000000\n[solvers.characteristics]\n"}),
    "phases_2_70": ("`phases = 2**70`", ["run", "phases70.toml", "--dry-run"],
                    {"phases70.toml": "[outputs]\nprofile_times = [10]\nscores = [\"l2\"]\n"
                                      f"phases = {2**70}\n[solvers.characteristics]\n"}),
    "late_ts": ('`profile_times = ["1e308 Ts"]`', ["run", "late_ts.toml", "--dry-run"],
                {"late_ts.toml": "[outputs]\nprofile_times = [\"1e308 Ts\"]\n"}),
    "late_float": ("`profile_times = [1e308]`", ["run", "late_float.toml", "--dry-run"],
                   {"late_float.toml": "[outputs]\nprofile_times = [1e308]\n"}),
    "sweep_phases": ('a sweep axis `"outputs.phases" = [1, 100000000]`',
                     ["sweep", "sw_phases.toml", "--out", "o", "--dry-run"],
                     {"sw_phases.toml": 'base = "fig3a"\n[axes]\n'
                                        '"outputs.phases" = [1, 100000000]\n'}),
    "sweep_range": ("a sweep axis `range = [0.0, 1e308], step = 1e-308`",
                    ["sweep", "sw_range.toml", "--out", "o", "--dry-run"],
                    {"sw_range.toml": 'base = "fig3a"\n[axes]\n"material.delta0" = '
                                      '{ range = [0.0, 1e308], step = 1e-308 }\n'}),
    "sweep_log": ("a log sweep axis `log = [1e-308, 1e308], num = 5`",
                  ["sweep", "sw_log.toml", "--out", "o", "--dry-run"],
                  {"sw_log.toml": 'base = "fig3a"\n[axes]\n"material.delta0" = '
                                  '{ log = [1e-308, 1e308], num = 5 }\n'}),
    "shock_tiny_a": ("`shock-time --p 1.5 --delta0 0.01 --a 1e-200` (an answer: a large, "
                     "finite time)", ["shock-time", "--p", "1.5", "--delta0", "0.01", "--a",
                                      "1e-200"], {}),
}


#: The inputs whose answer is computed by the numerical libraries: the predicted shock
#: time (scipy's bounded minimisation) is the answer for ``--a 1e-200``.
NUMERICAL = frozenset({"shock_tiny_a"})


def prepare(folder: Path, files: dict) -> None:
    """Write the files of a case into ``folder`` (``"fifo"``: a named pipe)."""
    for name, text in files.items():
        path = folder / name
        text = text() if callable(text) else text  # a large file is made when needed
        if text == "fifo":
            os.mkfifo(path)
            continue
        with atomic_path(path) as tmp:
            tmp.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8"))


def measure(argv: list[str], cwd: Path) -> dict:
    """One fresh process: exit code, stderr, wall seconds and peak RSS (MiB), measured
    by ``/usr/bin/time`` (a small parent: the child's RSS is its own, not a copy of
    this process's)."""
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(ROOT), *filter(None, [os.environ.get("PYTHONPATH")])])}
    with tempfile.TemporaryDirectory(prefix="time-") as tmp:
        report = Path(tmp) / "time"
        child = subprocess.run([TIME, "-o", str(report), "-f", "%e %M", *argv], cwd=cwd,
                               env=env, capture_output=True, stdin=subprocess.DEVNULL,
                               timeout=120, check=False)
        seconds, kib = report.read_text().split()[-2:]
    return {"exit": child.returncode, "seconds": float(seconds), "rss_mib": int(kib) / 1024,
            "stderr": child.stderr.decode("utf-8", "replace").strip(),
            "stdout": child.stdout.decode("utf-8", "replace").strip()}


def _row(name: str, runs: list[dict]) -> dict:
    what, args, _ = CASES[name]
    last = runs[-1]
    message = last["stderr"] if last["exit"] else last["stdout"].splitlines()[0]
    return {"bench": "refusals.case", "case": name, "input": what,
            "command": "hertzshock " + " ".join(a if a else '""' for a in args),
            "exit": last["exit"], "lines": len(last["stderr"].splitlines()),
            "message": message, "seconds": statistics.median(r["seconds"] for r in runs),
            "rss_mib": max(r["rss_mib"] for r in runs), "repeats": len(runs)}


def _summary(runs: list[dict]) -> dict:
    return {"seconds": statistics.median(r["seconds"] for r in runs),
            "rss_mib": max(r["rss_mib"] for r in runs)}


def run_all(names: Sequence[str], folder: Path, repeats: int) -> tuple[list, dict, dict]:
    """Every input and the two references (``python -c pass``, ``-c 'import numpy'``),
    in ``repeats`` interleaved rounds, so that a drifting load favours none:
    (rows, bare, numpy)."""
    commands = {"bare": [sys.executable, "-c", "pass"],
                "numpy": [sys.executable, "-c", "import numpy"]}
    for name in names:
        (folder / name).mkdir()
        prepare(folder / name, CASES[name][2])
        commands[name] = [sys.executable, "-m", "compare.cli", *CASES[name][1]]
    runs = {key: [] for key in commands}
    for _ in range(repeats):
        for key, argv in commands.items():
            where = folder / key if key in CASES else folder
            runs[key].append(measure(argv, where))
    return ([_row(name, runs[name]) for name in names], _summary(runs["bare"]),
            _summary(runs["numpy"]))


def _markdown(rows: list[dict], bare: dict, numpy: dict) -> str:
    out = ["| input | exit | message (stderr; stdout for an answer) | wall s | peak RSS MiB |",
           "| --- | --- | --- | --- | --- |"]
    for r in rows:
        msg = r["message"].replace("|", "\\|")
        if len(msg) > 160:
            msg = msg[:157] + "..."
        out.append(f"| {r['input']} | {r['exit']} | {msg} | {r['seconds']:.2f} | "
                   f"{r['rss_mib']:.1f} |")
    for what, ref in (("bare interpreter, `python -c pass`", bare),
                      ("numpy alone, `python -c 'import numpy'`", numpy)):
        out.append(f"| {what} | 0 | | {ref['seconds']:.2f} | {ref['rss_mib']:.1f} |")
    return "\n".join(out)


def main(argv: Sequence[str] | None = None) -> int:
    ap = parser("refusals", __doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=3, help="runs per input (default 3)")
    ap.add_argument("--markdown", action="store_true", help="print the table of "
                    "docs/robustness.md instead of JSON lines")
    ap.add_argument("--only", nargs="+", choices=list(CASES), help="these inputs only")
    args: argparse.Namespace = ap.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="hertzshock-refusals-") as tmp:
        folder = Path(tmp)
        rows, bare, numpy = run_all(args.only or list(CASES), folder, args.repeats)
    if args.markdown:
        print(_markdown(rows, bare, numpy))
        return 0
    for row in rows:
        print(json.dumps(row))
    print(json.dumps({"bench": "refusals.summary", "bare_seconds": bare["seconds"],
                      "bare_rss_mib": bare["rss_mib"], "numpy_seconds": numpy["seconds"],
                      "numpy_rss_mib": numpy["rss_mib"],
                      "max_seconds": max(r["seconds"] for r in rows),
                      "max_rss_mib": max(r["rss_mib"] for r in rows),
                      "load": os.getloadavg()[0], "cpu": machine()["cpu_model"]}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
