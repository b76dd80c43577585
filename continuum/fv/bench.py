"""Throughput of our finite-volume schemes, as JSON lines.

``python -m continuum.fv.bench [--quick]`` prints one JSON object per (scheme, cells):
cell updates per second (``steps * cells / wall seconds``, a MUSCL step being two
SSP-RK2 stages) on the paper's pulse (``p = 1.5, delta0 = 0.01``, ``Sech(0.01, 0.3)``)
at 1e3, 1e4 and 1e5 cells, best of the repeats, after a warm-up run that compiles the
kernels. Wall-clock ``time.perf_counter``; on a loaded machine the numbers drop.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence

from ..flux import Flux
from ..profiles import Sech
from ..solve import solve
from .grid import Grid

__all__ = ["main", "run"]

CELLS = (1_000, 10_000, 100_000)


def run(quick: bool = False) -> list[dict]:
    """Run the benchmarks; returns the records that :func:`main` prints."""
    flux, prof = Flux(p=1.5, delta0=0.01), Sech(a=0.01, b=0.3)
    speed = float(flux.df(prof.a))
    repeats = 1 if quick else 3
    cells_list = CELLS[:2] if quick else CELLS
    records = []
    for method, cfl in (("godunov", 0.9), ("muscl", 0.45)):
        solve(flux, prof, Grid(x_min=-80.0, x_max=70.0, cells=64), [1.0], method=method)
        for cells in cells_list:
            grid = Grid(x_min=-80.0, x_max=70.0, cells=cells)
            steps = max(20, min(2000, 2 * 10**7 // cells)) // (10 if quick else 1)
            t = steps * cfl * grid.dx / speed
            best = None
            for _ in range(repeats):
                field = solve(flux, prof, grid, [t], method=method, cfl=cfl)
                if best is None or field.stats.wall_seconds < best.stats.wall_seconds:
                    best = field
            records.append({"bench": "fv", "method": method, "cells": cells,
                            "steps": best.stats.steps, "seconds": best.stats.wall_seconds,
                            "cell_updates_per_s": best.stats.cell_updates_per_second})
    return records


def main(argv: Sequence[str] | None = None) -> int:
    """Print the benchmark records as JSON lines; returns 0."""
    ap = argparse.ArgumentParser(prog="python -m continuum.fv.bench", description=__doc__)
    ap.add_argument("--quick", action="store_true", help="one repeat, 1e3 and 1e4 cells")
    args = ap.parse_args(argv)
    for record in run(quick=args.quick):
        print(json.dumps(record))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
