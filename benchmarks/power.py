"""Benchmarks of the power kernel's targets, as JSON lines (``hertzshock bench all`` reduces
them to ratios; ``hertzshock bench power [--quick]`` prints them).

Every ratio divides two throughputs measured side by side in this process, in
interleaved rounds (each round times every configuration once; the medians over the
rounds are compared), so that load drift moves both sides alike.  Times are this
process's CPU seconds (``time.process_time``), not wall seconds: on a shared machine a
descheduled process would otherwise count its neighbours' work.

* ``power.kernel``: the kernel alone (``power_into``, 65536 values uniform in
  [0.01, 2], p = 1.37) against ``np.power`` and a compiled ``x * sqrt(x)`` loop (the
  p = 1.5 path), evaluations per second;
* ``power.verlet``: Verlet particle-steps per second at N = 4096 for p = 1.5 (the
  ``x * sqrt(x)`` path), 1.37 and 0.7 (the kernel), and ``np.power`` evaluations per
  second of p = 1.37 on an array of the same size;
* ``power.integrators``: every fixed-step integrator, p = 1.37 against p = 1.5, at
  N = 1e3 ... 1e6;
* ``power.fv``: cell updates per second of ``godunov`` and ``wave_propagation`` on 2e4
  cells (the paper's pulse, d0 = 0.01) at p = 1.5, 0.7 against p = 3 (``c = 2``, a
  product).

The machine's SIMD level decides what ``np.power`` costs (numpy's AVX-512 power is a
vectorized routine, without it a scalar libm call per element): the record carries
``avx512`` so that the ``>= 3x np.power`` target is applied only where it is defined.
On an AVX-512 machine, :func:`bench_avx2` also runs the kernel and Verlet records in a
child process that sees an AVX2 machine without SVML: numba compiles for Haswell
(``NUMBA_CPU_NAME``, ``NUMBA_CPU_FEATURES``) and numpy dispatches none of its AVX-512
loops (``NPY_DISABLE_CPU_FEATURES``); those records carry ``emulated``.  The same
core's scalar ``pow`` and 4-wide vectors stand in for an AVX2 CPU: a real one (an
AMD EPYC, say) has other latencies, so these records are indicative.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path

import numba as nb
import numpy as np

from benchmarks import parser
from continuum import Flux, Sech, solve
from continuum.fv.grid import Grid
from lattice import Chain, Hertz, State
from lattice._power import power_into
from lattice.integrators import INTEGRATORS, Composition, get_integrator
from lattice.simulate import _System

FIXED = [n for n, cls in INTEGRATORS.items() if issubclass(cls, Composition)]
VERLET_N = 4096
GENERAL = (1.37, 0.7)
SPECIAL = 1.5
FV_CELLS = 20_000
FV_GENERAL = (1.5, 0.7)
FV_REFERENCE = 3.0
KERNEL_N = 65_536


def _numpy_features() -> dict:
    try:
        from numpy._core._multiarray_umath import __cpu_features__ as feats
    except ImportError:  # numpy < 2
        from numpy.core._multiarray_umath import __cpu_features__ as feats
    return feats


#: What the emulated AVX2 child sees: numba compiles for Haswell (AVX2, FMA; an empty
#: feature string is not accepted, so Haswell's own), numpy skips its AVX-512 loops
#: (numpy >= 2.4 groups them as X86_V4, older releases name them one by one).
AVX2_ENV = {
    "NUMBA_CPU_NAME": "haswell",
    "NUMBA_CPU_FEATURES": "+64bit,+avx,+avx2,+fma,+sse,+sse2,+sse3,+ssse3,+sse4.1,+sse4.2,"
                          "+popcnt,+bmi,+bmi2,+f16c,+lzcnt,+movbe,+cx16,+xsave,+fxsr",
    "NPY_DISABLE_CPU_FEATURES": "X86_V4" if "X86_V4" in _numpy_features() else
        "AVX512F AVX512CD AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL AVX512_SPR",
}


def avx512() -> bool:
    """Whether numpy dispatches its AVX-512 loops (vectorized ``np.power``) here: the
    X86_V4 group of numpy >= 2.4, AVX512_SKX before."""
    feats = _numpy_features()
    return bool(feats.get("X86_V4", feats.get("AVX512_SKX", False)))


def _rounds(work: dict, rounds: int) -> dict:
    """Median of each work item's rate over interleaved rounds (an item returns the
    units it did)."""
    rates: dict = {k: [] for k in work}
    for fn in work.values():  # warm-up: compile and fault in the pages
        fn()
    for _ in range(rounds):
        for key, fn in work.items():
            t0 = time.process_time()
            units = fn()
            rates[key].append(units / (time.process_time() - t0))
    return {k: float(np.median(v)) for k, v in rates.items()}


def _sech_state(chain: Chain, a=0.01, b=0.3) -> State:
    law = chain.law
    n = chain.contacts.astype(float)
    z = np.clip(b * (n - chain.sites / 4), -700, 700)
    y0 = a / np.cosh(z)
    phi = np.sqrt(law.p) * (law.delta0 + y0) ** ((law.p - 1) / 2)
    return State.from_strain(chain, y0, phi * b * np.tanh(z) * y0)


def _stepper(name: str, n: int, p: float, work: int = 400_000) -> Callable[[], float]:
    chain = Chain(law=Hertz(p=p, delta0=0.01), sites=n, boundary="fixed")
    sys = _System(chain, _sech_state(chain))
    integ = get_integrator(name, dt=1e-3)
    reps = max(1, work // (n * integ.stages))

    def run() -> float:
        integ.steps(sys, 0.0, 1e-3, reps)
        return n * reps

    return run


def _np_power(n: int, p: float, work: int = 400_000) -> Callable[[], float]:
    x = np.random.default_rng(0).uniform(1e-3, 2e-2, n)
    out = np.empty(n)
    reps = max(1, work // n)

    def run() -> float:
        for _ in range(reps):
            np.power(x, p, out=out)
        return n * reps

    return run


@nb.njit(cache=True, fastmath=False, error_model="numpy")
def _x_sqrt_x(x, out):
    for i in range(x.size):
        out[i] = x[i] * np.sqrt(x[i])


def bench_kernel(rounds: int, work: int = 2_000_000) -> list[dict]:
    x = np.random.default_rng(0).uniform(0.01, 2.0, KERNEL_N)
    out = np.empty_like(x)
    p = GENERAL[0]
    reps = max(1, work // KERNEL_N)

    def loop(fn):
        def run() -> float:
            for _ in range(reps):
                fn()
            return KERNEL_N * reps
        return run

    rates = _rounds({"kernel": loop(lambda: power_into(x, p, out)),
                     "np_power": loop(lambda: np.power(x, p, out=out)),
                     "x_sqrt_x": loop(lambda: _x_sqrt_x(x, out))}, 3 * rounds)
    return [{"bench": "power.kernel", "n": KERNEL_N, "p": p, "kernel_per_s": rates["kernel"],
             "np_power_per_s": rates["np_power"], "x_sqrt_x_per_s": rates["x_sqrt_x"],
             "avx512": avx512()}]


def bench_verlet(rounds: int) -> list[dict]:
    work = {f"p{p:g}": _stepper("verlet", VERLET_N, p) for p in (SPECIAL, *GENERAL)}
    work["np_power"] = _np_power(VERLET_N, GENERAL[0])
    rates = _rounds(work, rounds)
    return [{"bench": "power.verlet", "N": VERLET_N, "p": p,
             "particle_steps_per_s": rates[f"p{p:g}"],
             "special_p": SPECIAL, "special_per_s": rates[f"p{SPECIAL:g}"],
             "np_power_per_s": rates["np_power"], "avx512": avx512()} for p in GENERAL]


def bench_integrators(sizes: Sequence[int], rounds: int) -> list[dict]:
    out = []
    for n in sizes:
        work = {}
        for name in FIXED:
            work[(name, SPECIAL)] = _stepper(name, n, SPECIAL)
            work[(name, GENERAL[0])] = _stepper(name, n, GENERAL[0])
        rates = _rounds(work, rounds)
        for name in FIXED:
            out.append({"bench": "power.integrators", "integrator": name, "N": n,
                        "p": GENERAL[0], "per_s": rates[(name, GENERAL[0])],
                        "special_per_s": rates[(name, SPECIAL)]})
    return out


def _fv(method: str, p: float, steps: int) -> Callable[[], float]:
    flux = Flux(p=p, delta0=0.01)
    grid = Grid(cells=FV_CELLS, x_min=-100.0, x_max=140.0)
    pulse = Sech(a=0.01, b=0.3)
    probe = solve(flux, pulse, grid, [1.0], method=method)
    t_end = steps / probe.stats.steps  # about `steps` steps

    def run() -> float:
        return solve(flux, pulse, grid, [t_end], method=method).stats.steps * FV_CELLS

    return run


def bench_fv(rounds: int, steps: int) -> list[dict]:
    out = []
    for method in ("godunov", "wave_propagation"):
        work = {p: _fv(method, p, steps) for p in (FV_REFERENCE, *FV_GENERAL)}
        rates = _rounds(work, rounds)
        out += [{"bench": "power.fv", "method": method, "cells": FV_CELLS, "p": p,
                 "cell_updates_per_s": rates[p], "reference_p": FV_REFERENCE,
                 "reference_per_s": rates[FV_REFERENCE]} for p in FV_GENERAL]
    return out


def bench_avx2(quick: bool) -> list[dict]:
    """The kernel and Verlet records from a child process that sees an AVX2 machine
    without SVML (:data:`AVX2_ENV`; its own numba cache), each marked ``emulated``.
    Nothing on a machine whose numpy has no AVX-512 loops: there the records above
    already are the real thing."""
    if not avx512():
        return []
    root = Path(__file__).resolve().parent.parent
    argv = [sys.executable, "-m", "benchmarks.power", "--only", "kernel,verlet"]
    with tempfile.TemporaryDirectory() as cache:
        path = os.pathsep.join(filter(None, [str(root), os.environ.get("PYTHONPATH")]))
        env = {**os.environ, **AVX2_ENV, "NUMBA_CACHE_DIR": cache, "PYTHONPATH": path}
        done = subprocess.run(argv + (["--quick"] if quick else []), env=env, cwd=root,
                              capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"the emulated AVX2 benchmark failed (exit {done.returncode}): "
                           + (done.stderr.strip().splitlines() or ["no message"])[-1])
    records = [json.loads(line) for line in done.stdout.splitlines() if line.strip()]
    tag = (f"AVX2 without SVML, emulated on this CPU (NUMBA_CPU_NAME="
           f"{AVX2_ENV['NUMBA_CPU_NAME']}, NPY_DISABLE_CPU_FEATURES="
           f"{AVX2_ENV['NPY_DISABLE_CPU_FEATURES']})")
    return [{**r, "emulated": tag} for r in records]


#: The groups of records ``run`` and ``--only`` know, in the order they run.
GROUPS = ("kernel", "verlet", "integrators", "fv", "avx2")


def _known(names: Sequence[str]) -> list[str]:
    """``names`` if each is one of :data:`GROUPS` (and there is one), else ValueError."""
    unknown = [g for g in names if g not in GROUPS]
    if unknown or not names:
        raise ValueError(f"unknown benchmark group(s) {', '.join(unknown) or '(none given)'}; "
                         f"choose from {', '.join(GROUPS)}")
    return list(names)


def run(quick: bool = False, only: Sequence[str] | None = None) -> list[dict]:
    """Every record (``quick``: fewer rounds and sizes; ``only``: these of
    :data:`GROUPS`)."""
    rounds = 3 if quick else 7
    sizes = (1_000, 10_000) if quick else (1_000, 10_000, 100_000, 1_000_000)
    groups = {"kernel": lambda: bench_kernel(rounds), "verlet": lambda: bench_verlet(rounds),
              "integrators": lambda: bench_integrators(sizes, rounds),
              "fv": lambda: bench_fv(rounds, 20 if quick else 60),
              "avx2": lambda: bench_avx2(quick)}
    out = []
    for name in (GROUPS if only is None else _known(only)):
        out += groups[name]()
    return out


def _groups(value: str) -> list[str]:
    """``--only``'s comma-separated groups (:func:`_known`), as argparse wants it."""
    try:
        return _known([v.strip() for v in value.split(",") if v.strip()])
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None


def main(argv: Sequence[str] | None = None) -> int:
    """Print the records as JSON lines; returns 0."""
    ap = parser("power", __doc__)
    ap.add_argument("--quick", action="store_true", help="fewer rounds and sizes")
    ap.add_argument("--only", type=_groups, default=None,
                    help=f"comma-separated groups of {', '.join(GROUPS)} (default: all)")
    args = ap.parse_args(argv)
    for record in run(quick=args.quick, only=args.only):
        print(json.dumps(record), flush=True)
    return 0


if __name__ == "__main__":  # the emulated AVX2 child: python -m benchmarks.power
    raise SystemExit(main())
