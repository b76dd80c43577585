"""Finite-volume benchmarks, as JSON lines: throughput of every method and time to equal error.

``hertzshock bench fv [--quick]`` prints

* ``fv.throughput``: cell updates per second (``steps * cells / seconds``, compile time
  excluded, best of the repeats) of every finite-volume method of
  :data:`~continuum.solve.SOLVERS` on the paper's pulse (p = 1.5, d0 = 0.01) at 1e3,
  1e4 and 1e5 cells, and of PyClaw's Fortran ``burgers_1D`` on the p = 3 map;
* ``fv.equal_error``: for each method, the seconds needed to reach a relative L1 error
  of 1e-3 against the exact cell averages at ``T = T_s / 2`` (interpolated in log-log
  along a refinement series, NaN = not reached within 3200 cells), and the ratios the
  targets name: our second-order schemes against PyClaw's Fortran classic on p = 3,
  and our schemes against PyClaw with the Python Riemann solver on p = 1.5.

All lines of one run are measured side by side in one process.
"""

from __future__ import annotations

import json
from collections.abc import Sequence

import numpy as np

from benchmarks import parser
from continuum.flux import Flux
from continuum.fv.grid import Grid
from continuum.profiles import Sech
from continuum.shock_time import shock_time
from continuum.solve import solve

__all__ = ["main", "run"]

CELLS = (1_000, 10_000, 100_000)
#: method -> options; ("clawpack", riemann="burgers") is PyClaw's Fortran solver (p = 3).
METHODS = {
    "godunov": {},
    "muscl": {},
    "wave_propagation": {},
    "clawpack": {},
    "sharpclaw": {},
    "pypde": {},
}
PULSE = Sech(a=0.01, b=0.3)
DOMAIN = dict(x_min=-100.0, x_max=140.0)
TARGET_ERROR = 1e-3


def _best(flux, grid, times, method, repeats, **options):
    best = None
    for _ in range(repeats):
        field = solve(flux, PULSE, grid, times, method=method, **options)
        if best is None or field.stats.wall_seconds < best.stats.wall_seconds:
            best = field
    return best


def throughput(quick: bool) -> list[dict]:
    records = []
    cases = [(name, Flux(p=1.5, delta0=0.01), opts) for name, opts in METHODS.items()]
    cases.append(("clawpack_fortran_burgers", Flux(p=3.0, delta0=0.01),
                  {"riemann": "burgers"}))
    for label, flux, opts in cases:
        method = "clawpack" if label.startswith("clawpack") else label
        speed = float(flux.df(PULSE.a))
        for cells in CELLS[:2] if quick else CELLS:
            grid = Grid(cells=cells, **DOMAIN)
            steps = max(10, min(400, 4 * 10**6 // cells)) // (4 if quick else 1)
            t = steps * 0.45 * grid.dx / speed
            field = _best(flux, grid, [t], method, 1 if quick else 3, **opts)
            records.append({"bench": "fv.throughput", "method": label, "p": flux.p,
                            "cells": cells, "steps": field.stats.steps,
                            "seconds": field.stats.wall_seconds,
                            "cell_updates_per_s": field.stats.cell_updates_per_second})
    return records


def _time_to_error(flux, method, opts, levels, repeats):
    t = 0.5 * shock_time(flux, PULSE).time
    errs, secs = [], []
    for cells in levels:
        grid = Grid(cells=cells, **DOMAIN)
        exact = solve(flux, PULSE, grid, [t], method="characteristics").strain[-1]
        field = _best(flux, grid, [t], method, repeats, **opts)
        errs.append(np.sum(np.abs(field.strain[-1] - exact)) * grid.dx / PULSE.mass())
        secs.append(field.stats.wall_seconds)
    errs, secs = np.array(errs), np.array(secs)
    order = np.argsort(errs)
    if not errs.min() <= TARGET_ERROR <= errs.max():
        return errs, secs, float("nan")
    log_t = np.interp(np.log(TARGET_ERROR), np.log(errs[order]), np.log(secs[order]))
    return errs, secs, float(np.exp(log_t))


def equal_error(quick: bool) -> list[dict]:
    levels = (200, 400, 800, 1600) if quick else (200, 400, 800, 1600, 3200)
    repeats = 1 if quick else 3
    records, times = [], {}
    cases = [
        ("muscl", 3.0, "muscl", {}),
        ("wave_propagation", 3.0, "wave_propagation", {}),
        ("clawpack_fortran_burgers", 3.0, "clawpack", {"riemann": "burgers"}),
        ("godunov", 1.5, "godunov", {}),
        ("muscl", 1.5, "muscl", {}),
        ("wave_propagation", 1.5, "wave_propagation", {}),
        ("clawpack", 1.5, "clawpack", {}),
    ]
    for label, p, method, opts in cases:
        flux = Flux(p=p, delta0=0.01)
        errs, secs, t_target = _time_to_error(flux, method, opts, levels, repeats)
        times[(label, p)] = t_target
        records.append({"bench": "fv.equal_error", "method": label, "p": p,
                        "cells": list(levels), "l1_errors": errs.tolist(),
                        "seconds": secs.tolist(), "target_error": TARGET_ERROR,
                        "seconds_to_target": t_target})
    targets = {}
    for ours in ("muscl", "wave_propagation"):
        targets[(ours, "clawpack_fortran_burgers", 3.0)] = 1.0
    for ours in ("godunov", "muscl", "wave_propagation"):
        targets[(ours, "clawpack", 1.5)] = 3.0
    for (ours, theirs, p), target in targets.items():
        name = f"{ours}_vs_{theirs}_p{p:g}"
        ratio = times[(theirs, p)] / times[(ours, p)]
        records.append({"bench": "fv.equal_error_ratio", "ratio": name, "speedup": ratio,
                        "target": target, "ok": bool(ratio >= target),
                        "note": "not reached" if np.isnan(ratio) else ""})
    return records


def run(quick: bool = False) -> list[dict]:
    """Run the benchmarks; returns the records that :func:`main` prints."""
    return throughput(quick) + equal_error(quick)


def main(argv: Sequence[str] | None = None) -> int:
    """Print the benchmark records as JSON lines; returns 0."""
    ap = parser("fv", __doc__)
    ap.add_argument("--quick", action="store_true", help="one repeat, fewer sizes")
    args = ap.parse_args(argv)
    for record in run(quick=args.quick):
        print(json.dumps(record), flush=True)
    return 0

