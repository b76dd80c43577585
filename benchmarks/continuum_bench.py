"""Benchmarks of the continuum kernels against their targets, as JSON lines.

``hertzshock bench continuum [--quick]`` prints one JSON object per line:
``shock_time`` (median time per call, target < 10 ms), ``characteristic_profile``
(points per second on 1e6 points, target >= 1e6) and ``lax_oleinik`` (seconds for 4096
points after breaking, target < 0.2 s), each with ``ok`` saying whether the target is
met. Medians over repeats, wall-clock ``time.perf_counter``.
"""

from __future__ import annotations

import json
import statistics
import time
from collections.abc import Callable, Sequence

import numpy as np

from benchmarks import parser
from continuum.characteristics import characteristic_profile
from continuum.flux import Flux
from continuum.lax_oleinik import lax_oleinik
from continuum.profiles import Sech
from continuum.shock_time import shock_time

__all__ = ["main"]


def _median_seconds(fn: Callable[[], object], repeats: int, number: int = 1) -> float:
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        samples.append((time.perf_counter() - t0) / number)
    return statistics.median(samples)


def run(quick: bool = False) -> list[dict]:
    """Run the benchmarks; returns the records that :func:`main` prints."""
    repeats = 3 if quick else 7
    flux, prof = Flux(p=1.5, delta0=0.001), Sech()
    ts = shock_time(flux, prof).time
    records = []

    sec = _median_seconds(lambda: shock_time(flux, prof), repeats, number=20)
    records.append({"bench": "shock_time", "case": "p=1.5 delta0=0.001 sech",
                    "ms_per_call": 1e3 * sec, "calls_per_s": 1.0 / sec,
                    "target_ms": 10.0, "ok": sec < 10e-3})

    n = 10**5 if quick else 10**6
    x = np.linspace(-60.0, 150.0, n)
    sec = _median_seconds(lambda: characteristic_profile(flux, prof, x, 0.9 * ts), repeats)
    records.append({"bench": "characteristic_profile", "points": n, "t_over_ts": 0.9,
                    "seconds": sec, "points_per_s": n / sec, "target_points_per_s": 1e6,
                    "ok": n / sec >= 1e6})

    x = np.linspace(-100.0, 300.0, 4096)
    sec = _median_seconds(lambda: lax_oleinik(flux, prof, x, 2.0 * ts), repeats)
    records.append({"bench": "lax_oleinik", "points": 4096, "t_over_ts": 2.0,
                    "seconds": sec, "target_seconds": 0.2, "ok": sec < 0.2})
    return records


def main(argv: Sequence[str] | None = None) -> int:
    """Print the benchmark records as JSON lines; returns 0."""
    ap = parser("continuum", __doc__)
    ap.add_argument("--quick", action="store_true", help="fewer repeats, 1e5 points")
    args = ap.parse_args(argv)
    for record in run(quick=args.quick):
        print(json.dumps(record))
    return 0

