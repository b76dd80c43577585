r"""Measure ``auto``'s rule over the lattice hard matrix's grid (p x d0 x amplitude).

For each case of ``hard_lattice_matrix`` (fixed chain, sech pulse, to ``min(10 t_s,
40 tau)``) every fixed-step integrator runs at its default step; its error is the largest
strain difference over the snapshots against a reference (Blanes-Moan 4 at 1/8 of its
default step where the run stayed smooth, Verlet at 1/8 where a contact opened or came
within half of ``d0`` of opening), divided by the amplitude.  The cost of integrator
``j`` at auto's error ``e`` is estimated from its own run,

.. math::

    t_j(e) = t_j \max\big((e_j / e)^{1/k_j},\ s_j\big),

with ``k_j`` its order where the run stayed smooth and 2 where it did not (every
composition falls back to second order at an opening), and ``s_j`` its safety fraction
(no step beyond the stability limit), and ``t_j`` the run's force evaluations (the
cost of a step is its stages' force passes; the evaluation count is free of the
machine's timing noise, which on millisecond runs of a shared machine exceeds 10x).
The figure of merit is auto's cost over the fastest ``t_j(e_auto)``; the target is at
most 1.5 on every case.

Run from the repository root (prints a markdown table and the summary)::

    hertzshock bench auto-rule [--quick] [--json FILE]

``--smoothness`` measures the other half of the rule, where contacts open all along
the run (the sonic vacuum ``d0 = 0``, or a small ``d0`` under a larger pulse): on the
hard matrix's chain (100 fixed beads, sech pulse ``a = 0.01``, ``b = 0.3``) each of
Verlet, Yoshida 4 and Blanes-Moan 4 runs for ``--steps`` Verlet steps of
``h omega_max = 0.1`` (Verlet's default) at *equal cost*: every method takes the
same force evaluations, a step of ``stages x h``.  Over the run (2001 samples) it
reports the relative energy error's maximum, its least-squares drift per unit time
times the run's length, and its maxima over the first and second halves; and the
observed order of the strain at ``t = 5000 h`` (after the pulse has met the walls),
``log2(e(H/2) / e(H/4))`` with ``e`` the largest strain difference from the same
method at ``H/32`` and ``H`` the method's equal-cost step; and, at the same time, the
strain error of the equal-cost run itself against one common reference (Verlet at
``h/64``), over the amplitude: what the scores see::

    hertzshock bench auto-rule --smoothness [--steps 100000] [--json FILE]
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np

from benchmarks import hard_lattice_matrix as H
from benchmarks import parser
from lattice import INTEGRATORS, Chain, Hertz, State, simulate
from lattice.integrators import Auto, Composition, stays_smooth
from lattice.stability import omega_max

FIXED = [n for n, cls in INTEGRATORS.items() if issubclass(cls, Composition)]
#: Auto's time over the fastest integrator's at the same error: the target.
TARGET = 1.5


def measure(p: float, d0: float, a: float) -> dict:
    """One case: errors, times, auto's pick and its time ratio (see the module text)."""
    chain, state = H.chain_and_state(p, d0, a)
    t_end, _ = H.end_time(p, d0, a)
    times = np.linspace(t_end / H.SNAPSHOTS, t_end, H.SNAPSHOTS)
    row = {"p": p, "d0": d0, "a": a, "t_end": t_end}
    try:
        w = omega_max(chain, state)
        probe = simulate(chain, state, times, integrator="verlet", record=t_end / 200)
    except ValueError as exc:
        return row | {"status": f"refused: {exc}"[:80]}
    y0 = state.strain(chain)
    dip = float(min(np.min(probe.record_strain), np.min(y0)) - np.min(y0))
    gap = d0 + float(min(np.min(probe.record_strain), np.min(y0)))
    smooth_run = d0 > 0 and gap >= 0.5 * d0
    wave = float(np.ptp(y0))
    row |= {"smooth_run": smooth_run, "dip_over_wave": -dip / wave if wave > 0 else 0.0,
            "rule_smooth": stays_smooth(chain, state)}
    ref_name, frac = ("blanes_moan4", 1 / 8) if smooth_run else ("verlet", 1 / 8)
    ref_cls = INTEGRATORS[ref_name]
    ref = simulate(chain, state, times, integrator=ref_cls(dt=ref_cls().default_dt(w) * frac))
    scale = max(a, float(np.max(np.abs(ref.strain))))
    res = {}
    for name in FIXED:
        run = simulate(chain, state, times, integrator=name)
        cost = float(run.stats.force_evaluations)
        err = float(np.max(np.abs(run.strain - ref.strain))) / scale
        res[name] = (err, cost)
    pick = Auto().choose(chain, state).name
    e_auto, t_auto = res[pick]
    costs = {}
    for name, (err, cost) in res.items():
        cls = INTEGRATORS[name]
        k = cls.order if smooth_run else 2
        if e_auto <= 0.0 or err <= 0.0:
            costs[name] = cost * cls.safety if err <= e_auto else math.inf
        else:
            costs[name] = cost * max((err / e_auto) ** (1.0 / k), cls.safety)
    fastest = min(costs, key=costs.get)
    row |= {"status": "finished", "auto": pick, "auto_error": e_auto, "auto_cost": t_auto,
            "fastest": fastest, "ratio": t_auto / costs[fastest],
            "errors": {n: r[0] for n, r in res.items()},
            "force_evaluations": {n: r[1] for n, r in res.items()}}
    return row


#: --smoothness: the methods compared at equal cost, the grid and the sampling.
SMOOTH_METHODS = ("verlet", "yoshida4", "blanes_moan4")
SMOOTH_P = (1.2, 1.5, 2.0, 2.5, 3.0, 5.0)
SMOOTH_D0_OVER_A = (0.0, 0.1, 0.3, 1.0)
SMOOTH_A = 0.01
SMOOTH_SAMPLES = 2001
#: Verlet's default step, h omega_max; the others take stages x h (equal evaluations).
SMOOTH_H_OMEGA = 0.1
#: The observed order is measured at this many Verlet steps h.
ORDER_STEPS = 5000


def _smooth_case(p: float, d0: float):
    """The hard matrix's chain and sech pulse at ``a = SMOOTH_A``."""
    chain = Chain(law=Hertz(p=p, delta0=d0), sites=H.SITES)
    n = chain.contacts.astype(float)
    z = H.B * (n - H.CENTER)
    y0 = SMOOTH_A / np.cosh(z)
    return chain, State.simple_wave(chain, y0, -H.B * np.tanh(z) * y0, eps=1.0)


def energy_record(chain, state, name: str, dt: float, t_end: float,
                  samples: int = SMOOTH_SAMPLES) -> dict:
    """One run's relative energy error: its maximum, drift over the run (the run's
    own ``stats.energy_drift`` times ``t_end``) and the maxima over both halves."""
    cls = INTEGRATORS[name]
    times = np.linspace(0.0, t_end, samples)
    run = simulate(chain, state, times, integrator=cls(dt=dt), max_steps=2**40)
    e = np.abs(run.energy - run.energy[0]) / abs(run.energy[0])
    half = samples // 2
    return {"max": run.stats.energy_error, "drift_over_run": run.stats.energy_drift * t_end,
            "drift_stderr_over_run": run.stats.energy_drift_stderr * t_end,
            "first_half": float(np.max(e[:half])), "second_half": float(np.max(e[half:])),
            "force_evaluations": run.stats.force_evaluations}


def observed_order(chain, state, name: str, dt: float, t: float) -> float:
    """``log2(e(dt/2) / e(dt/4))``, ``e`` the largest strain difference at ``t`` from
    the same method at ``dt/32``."""
    cls = INTEGRATORS[name]
    ref = simulate(chain, state, [t], integrator=cls(dt=dt / 32)).strain[-1]
    e = [float(np.max(np.abs(simulate(chain, state, [t], integrator=cls(dt=dt / k)
                                      ).strain[-1] - ref))) for k in (2, 4)]
    return math.log2(e[0] / e[1]) if e[1] > 0 else math.nan


def smoothness(p: float, d0: float, steps: int) -> dict:
    """One case of ``--smoothness``: per method its energy record and observed order
    at equal cost, and auto's pick."""
    chain, state = _smooth_case(p, d0)
    h = SMOOTH_H_OMEGA / omega_max(chain, state)
    row = {"p": p, "d0": d0, "a": SMOOTH_A, "steps": steps, "t_end": steps * h,
           "auto": Auto().choose(chain, state).name, "methods": {}}
    t_o = ORDER_STEPS * h
    ref = simulate(chain, state, [t_o], integrator=INTEGRATORS["verlet"](dt=h / 64))
    for name in SMOOTH_METHODS:
        cls = INTEGRATORS[name]
        dt = h * len(cls.a)
        strain = simulate(chain, state, [t_o], integrator=cls(dt=dt)).strain[-1]
        row["methods"][name] = energy_record(chain, state, name, dt, steps * h) | {
            "order": observed_order(chain, state, name, dt, t_o),
            "strain_error": float(np.max(np.abs(strain - ref.strain[-1]))) / SMOOTH_A,
            "declared_order": cls.order}
    return row


def smoothness_table(rows: list[dict]) -> str:
    short = {"verlet": "V", "yoshida4": "Y4", "blanes_moan4": "BM4"}
    head = ["p", "d0 / a", "auto"]
    for key in ("energy max", "drift over run", "order", "strain error"):
        head += [f"{key} {short[m]}" for m in SMOOTH_METHODS]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for r in rows:
        ms = r["methods"]
        cells = [f"{r['p']:g}", f"{r['d0'] / r['a']:g}", r["auto"]]
        cells += [f"{ms[m]['max']:.1e}" for m in SMOOTH_METHODS]
        cells += [f"{ms[m]['drift_over_run']:+.1e}" for m in SMOOTH_METHODS]
        cells += [f"{ms[m]['order']:.2f}" for m in SMOOTH_METHODS]
        cells += [f"{ms[m]['strain_error']:.1e}" for m in SMOOTH_METHODS]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def table(rows: list[dict]) -> str:
    lines = ["| p | d0 | a | smooth run | rule | auto | error | fastest at that error | "
             "auto / fastest |", "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        if r.get("status") != "finished":
            lines.append(f"| {r['p']:g} | {r['d0']:g} | {r['a']:g} | - | - | - | - | "
                         f"{r['status']} | - |")
            continue
        lines.append(
            f"| {r['p']:g} | {r['d0']:g} | {r['a']:g} | {'yes' if r['smooth_run'] else 'no'}"
            f" | {'smooth' if r['rule_smooth'] else 'may open'} | {r['auto']} | "
            f"{r['auto_error']:.2g} | {r['fastest']} | {r['ratio']:.2f} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = parser("auto-rule", __doc__)
    ap.add_argument("--quick", action="store_true", help="a 3 x 3 x 2 subset")
    ap.add_argument("--json", type=Path, help="write the rows as JSON lines")
    ap.add_argument("--d0", type=float, nargs="+", help="only these precompressions")
    ap.add_argument("--p", type=float, nargs="+", help="only these exponents")
    ap.add_argument("--smoothness", action="store_true",
                    help="energy error and observed order where contacts open all along "
                         "the run, at equal cost (see above)")
    ap.add_argument("--steps", type=int, default=100_000,
                    help="--smoothness: run length in Verlet steps (default 1e5)")
    args = ap.parse_args(argv)
    if args.smoothness:
        return _main_smoothness(args)
    ps = (0.5, 1.5, 3.0) if args.quick else H.P_VALUES
    d0s = (1e-3, 1e-2, 1.0) if args.quick else H.D0_VALUES
    d0s = tuple(args.d0) if args.d0 else d0s
    ps = tuple(args.p) if args.p else ps
    amps = (1e-3, 1.0) if args.quick else H.AMPLITUDES
    rows = []
    for p in ps:
        for d0 in d0s:
            for a in amps:
                rows.append(measure(p, d0, a))
                print(json.dumps(rows[-1]), file=sys.stderr, flush=True)
    print(table(rows))
    done = [r for r in rows if r.get("status") == "finished"]
    worst = max(done, key=lambda r: r["ratio"])
    over = [r for r in done if r["ratio"] > TARGET]
    dips = max(r["dip_over_wave"] for r in done)
    print(f"\n{len(done)} cases measured; worst auto / fastest = {worst['ratio']:.2f} "
          f"(p = {worst['p']:g}, d0 = {worst['d0']:g}, a = {worst['a']:g}); "
          f"{len(over)} above {TARGET}; largest dip below the initial minimum "
          f"{dips:.2f} of the wave")
    if args.json:
        tmp = args.json.with_name(args.json.name + ".tmp")
        tmp.write_text("".join(json.dumps(r) + "\n" for r in rows))
        tmp.replace(args.json)
    return 0


def _main_smoothness(args) -> int:
    ps = tuple(args.p) if args.p else ((1.5, 3.0) if args.quick else SMOOTH_P)
    d0s = (tuple(args.d0) if args.d0 else
           tuple(f * SMOOTH_A for f in ((0.0, 1.0) if args.quick else SMOOTH_D0_OVER_A)))
    steps = 10_000 if args.quick else args.steps
    rows = []
    for p in ps:
        for d0 in d0s:
            rows.append(smoothness(p, d0, steps))
            print(json.dumps(rows[-1]), file=sys.stderr, flush=True)
    print(smoothness_table(rows))
    if args.json:
        tmp = args.json.with_name(args.json.name + ".tmp")
        tmp.write_text("".join(json.dumps(r) + "\n" for r in rows))
        tmp.replace(args.json)
    return 0
