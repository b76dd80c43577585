"""Benchmark: one 20-point sweep on one pool worker, two pool workers and a Dask
LocalCluster of two workers, side by side in one run.

``hertzshock bench sweep [--repeats R] [--quick]`` prints JSON lines: one per
timed run (``sweep.run``) and one summary (``sweep.executors``) with the medians and the
two ratios with targets: ``pool2_vs_pool1`` (>= 1.7) and ``dask_over_pool``
(<= 1.15).  It also measures the machine's ``capacity``: how many processes' worth of
CPU work two processes get done together (2 on two free cores), so that the speed-up can
be read against what the machine can give (``pool2_vs_pool1_over_capacity``, the parallel
efficiency; 1.7 of 2 is 0.85).  Every run starts from an empty folder, so every point
is computed; the order of the executors rotates between repeats so that drifting
machine load favours none, and each sweep runs in a fresh process, so that every executor
starts cold (the pool its fork server, Dask its cluster) as ``hertzshock sweep`` does.
The points are shock-time runs (the paper's Fig. 3-4 kind), 0.1-2 s each.
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

from benchmarks import parser
from compare.sweeps.engine import run_sweep
from compare.sweeps.executors import Dask, Pool
from compare.sweeps.spec import Sweep

BENCH_SWEEP = """
name = "bench20"
base = "fig3a"
[axes]
"material.p" = [1.5, 2.0, 2.5, 3.0, 3.5]
"material.delta0" = [1e-3, 1e-2]
"initial.a" = [0.003, 0.006]
"""
QUICK_SWEEP = BENCH_SWEEP.replace("[1.5, 2.0, 2.5, 3.0, 3.5]", "[2.0, 3.0]")
EXECUTORS = {"pool1": lambda: Pool(1), "pool2": lambda: Pool(2),
             "dask2": lambda: Dask("local", 2)}


def _burn(n: int) -> float:
    """A fixed CPU-bound loop (the machine's own speed); its wall seconds."""
    start = time.perf_counter()
    x = 0
    for i in range(n):
        x += i * i % 7
    return time.perf_counter() - start


def capacity(n: int = 20_000_000) -> float:
    """How many processes' worth of work this machine does at once with two: ``2 t1 /
    t2``, ``t1`` the loop alone, ``t2`` the slower of two copies run together (2 on two
    free cores; about 1.1 measured on these 2-vCPU machines)."""
    import multiprocessing as mp

    ctx = mp.get_context("forkserver")
    with ctx.Pool(2) as pool:
        pool.map(_burn, [1000, 1000])  # start both processes first
        t1 = pool.apply(_burn, (n,))
        t2 = max(pool.map(_burn, [n, n], chunksize=1))
    return 2 * t1 / t2


def _time_here(text: str, name: str) -> float:
    sweep = Sweep.from_toml(text, source="bench")
    with tempfile.TemporaryDirectory(prefix="hertzshock-bench-") as tmp:
        start = time.perf_counter()
        res = run_sweep(sweep, Path(tmp), executor=EXECUTORS[name]())
        seconds = time.perf_counter() - start
    if res.failed or res.computed != res.unique:
        raise RuntimeError(f"bench sweep on {name}: {res.failed} failed, "
                           f"{res.computed} of {res.unique} computed")
    return seconds


def _time(quick: bool, name: str) -> float:
    """One sweep on executor ``name`` in a fresh process: every executor starts cold
    (the pool its fork server, Dask its cluster), as ``hertzshock sweep`` does."""
    import os
    import subprocess
    import sys

    root = str(Path(__file__).resolve().parents[1])
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        filter(None, [root, os.environ.get("PYTHONPATH")]))}
    argv = [sys.executable, "-m", "compare.cli", "bench", "sweep", "--one", name,
            *(["--quick"] if quick else [])]
    done = subprocess.run(argv, capture_output=True, text=True, check=False, env=env)
    if done.returncode != 0:
        raise RuntimeError(f"bench sweep on {name} failed: {done.stderr.strip()[-500:]}")
    return float(done.stdout.strip().splitlines()[-1])


def main(argv: Sequence[str] | None = None) -> int:
    ap = parser("sweep", __doc__)
    ap.add_argument("--repeats", type=int, default=2, help="runs of each executor")
    ap.add_argument("--quick", action="store_true", help="8 points, one repeat")
    ap.add_argument("--one", choices=list(EXECUTORS), help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    text = QUICK_SWEEP if args.quick else BENCH_SWEEP
    if args.one:  # the child of _time: one timed sweep, its seconds on stdout
        print(_time_here(text, args.one))
        return 0
    sweep = Sweep.from_toml(text, source="bench")
    repeats = 1 if args.quick else max(1, args.repeats)
    names = list(EXECUTORS)
    times: dict[str, list[float]] = {n: [] for n in names}
    for i in range(repeats):
        for name in names[i % len(names):] + names[:i % len(names)]:
            seconds = _time(args.quick, name)
            times[name].append(seconds)
            print(json.dumps({"bench": "sweep.run", "executor": name, "repeat": i,
                              "points": len(sweep.points()), "seconds": seconds}),
                  flush=True)
    med = {n: statistics.median(t) for n, t in times.items()}
    cap = statistics.median(capacity() for _ in range(3))
    speedup = med["pool1"] / med["pool2"]
    print(json.dumps({"bench": "sweep.executors", "points": len(sweep.points()),
                      "repeats": repeats, "median_seconds": med,
                      "pool2_vs_pool1": speedup, "capacity": cap,
                      "pool2_vs_pool1_over_capacity": speedup / cap,
                      "dask_over_pool": med["dask2"] / med["pool2"],
                      "targets": {"pool2_vs_pool1": ">= 1.7",
                                  "pool2_vs_pool1_over_capacity": ">= 0.85",
                                  "dask_over_pool": "<= 1.15"}}),
          flush=True)
    return 0

