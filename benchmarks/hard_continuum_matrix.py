"""The hard-case matrix of the continuum methods: finished with invariants, or refused.

Every method of :data:`continuum.solve.SOLVERS` over ``p``, ``delta0``, the amplitude
(``Sech`` pulses up to ``10 T_s``, ``Step`` Riemann data) and the ``theta`` floor of the
tail-dominated case. A case either finishes, and its invariants are measured against
bounds derived from the method (:func:`violations`), or it raises a typed error of
:mod:`continuum.errors` (or a ``ValueError``) whose message names the cause and the
remedy. The tests (``tests/hard/test_continuum_matrix.py``) assert both; the table of
``docs/hard-continuum.md`` is written by

    hertzshock bench hard-continuum --out docs/hard-continuum.md

Set-up of a case (all states are ``Y``, the strain above the precompression):

* finite volumes (``godunov``, ``muscl``, ``wave_propagation``, ``clawpack``,
  ``sharpclaw``, ``pypde``): ``CELLS`` cells, **periodic** ends (mass is then a sum of
  telescoping flux differences, conserved to rounding), a domain of the pulse plus
  ``W`` on either side plus its spread ``T (s_max - s_min)``;
* exact methods (``characteristics``, ``lax_oleinik``): the whole-line solution on a
  window that holds the pulse at every time (``W = 40 / b`` on either side of its
  path: the sech tails outside carry ``< 1e-17`` of the mass), exact cell averages.
"""

from __future__ import annotations

import math
import os
import sys
import time as _time
from dataclasses import dataclass, field

import numpy as np

from benchmarks import parser
from continuum import errors
from continuum.exact import _excess
from continuum.flux import CappedFlux, Flux
from continuum.fv.grid import Grid
from continuum.profiles import Sech, Step
from continuum.shock_time import shock_time
from continuum.solve import SOLVERS, get_solver
from continuum.solver import Solver

__all__ = [
    "AMPLITUDES", "DELTA0", "FAST", "P", "Case", "Record", "cases", "run_case", "table",
    "violations",
]

P = (0.2, 0.5, 0.9, 0.99, 1.01, 1.1, 1.5, 3.0, 5.0)
DELTA0 = (0.0, 1e-6, 1e-3, 1e-2, 1.0)
#: Pulse amplitudes (``Sech``) and jump sizes (``Step``).
AMPLITUDES = {"sech": (1e-8, 1e-3, 1.0), "shock": (1e-8, 1.0), "rarefaction": (1e-8, 1.0)}
#: The floor of the tail-dominated cases (``p < 1``, ``delta0 = 0``).
THETA = 0.1
B = 0.3
CELLS = 128
#: Step budgets of the matrix, each method's ``step_budget``: a case needing more is
#: refused with IncompleteRunError (PyClaw's Python Riemann solver costs ~0.3 ms a step,
#: ours ~5 us). The lists below are read from the methods' capabilities.
BUDGET = {name: cls.step_budget for name, cls in SOLVERS.items() if cls.cost == "steps"}
BUDGET_OWN = Solver.step_budget
EPS = np.finfo(float).eps
FV = tuple(name for name, cls in SOLVERS.items() if not cls.exact)
EXACT = tuple(name for name, cls in SOLVERS.items() if cls.exact)
#: Methods that promise total variation non-increasing and the range of the data kept
#: (monotone / TVD at their CFL bound; the exact entropy solution).
TVD = tuple(name for name, cls in SOLVERS.items() if cls.tvd)
#: Methods that are not TVD but promise ``delta0 + Y >= 0`` or a ContactLossError.
CONTACT_OR_ERROR = tuple(name for name, cls in SOLVERS.items() if cls.contact == "checked")
#: Methods whose results have ``delta0 + Y >= 0`` (rounding aside).
CONTACT = TVD + CONTACT_OR_ERROR
#: Typed refusals: the error classes a case may end with.
REFUSALS = (errors.ContinuumError, ValueError)


@dataclass(frozen=True)
class Case:
    """One cell of the matrix.

    ``profile`` is ``"sech"`` (amplitude ``a``, ``b = 0.3``), ``"shock"`` or
    ``"rarefaction"`` (a ``Step`` between ``0`` and ``amplitude``, oriented so that the
    jump at ``X = 0`` is that wave). ``horizon``: ``"10Ts"`` (20 frames ``k T_s / 2``),
    ``"Ts"`` (4 frames up to ``T_s``; characteristics) or ``"riemann"`` (4 frames up to
    the time the fastest wave crosses a quarter of the domain).
    """

    p: float
    delta0: float
    amplitude: float
    profile: str
    method: str
    theta: float | None = None
    horizon: str = "10Ts"

    @property
    def id(self) -> str:
        th = "" if self.theta is None else f"-theta{self.theta:g}"
        return (f"{self.method}-{self.profile}-p{self.p:g}-d{self.delta0:g}"
                f"-a{self.amplitude:g}{th}-{self.horizon}")


@dataclass
class Record:
    """What one case did: its outcome and, if it finished, its measured invariants."""

    case: Case
    outcome: str = "finished"
    message: str = ""
    t_end: float = math.nan
    t_s: float = math.nan
    steps: int = 0
    seconds: float = 0.0
    mass_error: float = math.nan
    mass_tol: float = math.nan
    tv_increase: float = math.nan
    tv_tol: float = math.nan
    min_base: float = math.nan
    range_excess: float = math.nan
    range_tol: float = math.nan
    refused_as: tuple = ()
    finite: bool = True
    complete: bool = True
    must_refuse: bool = False
    expected: tuple = field(default_factory=tuple)


def _flux_profile(case: Case):
    flux = Flux(p=case.p, delta0=case.delta0)
    a = case.amplitude
    if case.profile == "sech":
        return flux, Sech(a=a, b=B)
    shock_left = flux.convexity == "convex"  # convex: the larger state upstream shocks
    high_left = shock_left == (case.profile == "shock")
    return flux, Step(left=a if high_left else 0.0, right=0.0 if high_left else a)


def expected_outcome(case: Case) -> tuple[bool, tuple[type[BaseException], ...]]:
    """``(must_refuse, allowed error classes)`` of a case (``()``: must finish)."""
    if case.p < 1.0 and case.delta0 == 0.0 and case.theta is None:
        return True, (errors.UnboundedSpeedError,)
    if case.method == "characteristics" and case.profile != "sech":
        return True, (ValueError,)  # no classical characteristic solution of a step
    if case.method == "characteristics" and case.horizon == "10Ts":
        return True, (errors.BreakingError,)
    if case.method == "longwave_pypde" and case.profile != "sech":
        # the Riemann grid (dx = 40/128) is finer than eps/sqrt(3): ill-posed, refused
        return True, (ValueError,)
    if case.method in CONTACT_OR_ERROR:  # not TVD: an undershoot below -delta0 is typed
        return False, (errors.IncompleteRunError, errors.ContactLossError)
    if case.method in FV:  # a step budget can run out on near-linear, long-lived pulses
        return False, (errors.IncompleteRunError,)
    return False, ()


#: A refusal's message must name a value or parameter (cause) and one of these (remedy).
REMEDIES = ("use ", "pass ", "raise ", "reduce ", "refine", "lower ", "give ", "coarsen")


def _speeds(flux, lo: float, hi: float) -> tuple[float, float]:
    with np.errstate(divide="ignore"):
        s = np.abs(flux.df(np.array([lo, hi])))
    return float(s.min()), float(s.max())


def _setup(case: Case):
    """Flux, profile, grid, times, T_s and the solver of a case."""
    flux, prof = _flux_profile(case)
    # a refused tail case still needs valid times: those of the theta-floored law
    ref_theta = case.theta if case.theta is not None else (
        THETA if case.p < 1.0 and case.delta0 == 0.0 else None)
    ref = flux if ref_theta is None else CappedFlux(flux=flux, level=ref_theta * prof.amplitude)
    s_min, s_max = _speeds(ref, 0.0, case.amplitude)
    exact = case.method in EXACT
    if case.profile == "sech":
        t_s = shock_time(flux, prof, theta=ref_theta).time  # finite: p != 1
        k = np.arange(1, 21) / 2.0 if case.horizon == "10Ts" else np.arange(1, 5) / 4.0
        times = t_s * k
        t_end = float(times[-1])
        w = (40.0 if exact else 20.0) / B
        if exact:
            x_min, x_max = -w + min(0.0, t_end * s_min), w + t_end * s_max
        else:
            x_min, x_max = -w, w + t_end * (s_max - s_min)
    else:
        t_s = shock_time(flux, prof).time
        w = 20.0
        t_end = 0.25 * 2.0 * w / s_max
        times = t_end * np.arange(1, 5) / 4.0
        x_min, x_max = -w, w
    grid = Grid(x_min=x_min, x_max=x_max, cells=CELLS)
    opts = {"theta": case.theta}
    if not exact:
        opts["boundary"] = "periodic"
        opts["max_steps"] = BUDGET.get(case.method, BUDGET_OWN)
    solver = get_solver(case.method, **opts)
    return flux, prof, grid, times, t_s, solver


def _tv(u: np.ndarray, periodic: bool) -> np.ndarray:
    tv = np.abs(np.diff(u, axis=-1)).sum(axis=-1)
    if periodic:
        tv = tv + np.abs(u[..., 0] - u[..., -1])
    return tv


def run_case(case: Case) -> Record:
    """Run one case; a refusal is recorded (its class and message), never re-raised."""
    must, allowed = expected_outcome(case)
    rec = Record(case=case, must_refuse=must, expected=tuple(c.__name__ for c in allowed))
    start = _time.perf_counter()
    try:
        flux, prof, grid, times, t_s, solver = _setup(case)
        rec.t_end, rec.t_s = float(times[-1]), float(t_s)
        fld = solver.run(flux, prof, grid, times)
    except REFUSALS as exc:
        rec.outcome, rec.message = type(exc).__name__, str(exc)
        rec.refused_as = tuple(k.__name__ for k in type(exc).__mro__)
        rec.seconds = _time.perf_counter() - start
        return rec
    rec.seconds = _time.perf_counter() - start
    u = np.asarray(fld.strain)
    rec.steps = fld.stats.steps
    rec.finite = bool(np.all(np.isfinite(u)))
    rec.complete = bool(np.array_equal(fld.t, times) and u.shape == (times.size, grid.cells))
    if not rec.finite:
        return rec
    u0 = grid.averages(prof)
    dx, n = grid.dx, grid.cells
    exact = case.method in EXACT
    cap = flux if case.theta is None else CappedFlux(flux=flux, level=case.theta * prof.amplitude)
    # mass: periodic finite volumes conserve it; the whole-line window gains the flux
    # through its ends (constant states for a step, sech tails < 1e-17 a for a pulse)
    mass = u.sum(axis=1) * dx
    mass0 = u0.sum() * dx
    if exact and case.profile != "sech":  # f(l) - f(r) free of the d0^c cancellation
        ends = _excess(cap, np.array([float(prof(grid.x_min)), float(prof(grid.x_max))]))
        inflow = times * float(ends[0] - ends[1])
    else:
        inflow = np.zeros_like(times)
    scale = max(np.abs(u0).sum() * dx, np.abs(u).sum(axis=1).max() * dx)
    rec.mass_error = float(np.max(np.abs(mass - mass0 - inflow)) / scale)
    s_min, s_max = _speeds(cap, float(u0.min()), float(u0.max()))
    f_scale = float(np.abs(cap.f(np.array([u0.min(), u0.max()]))).max())
    # rounding per cell and right-hand side: 3 ulps of |u| + lambda |F| (lambda <= 1/s_max)
    ulp = np.abs(u0).max() + (f_scale / s_max if s_max > 0 else 0.0)
    evals = fld.stats.rhs_evaluations
    if exact:
        # exact averages are differences of an exact potential: the window's mass is the
        # potential at its two end edges (foot tolerance 1e-13 relative) plus summation
        rec.mass_tol = 1e-12 + 4.0 * EPS * n
    else:
        # per evaluation eps (|u_i| + lambda |F_i+1 - F_i|) dx summed, lambda |dF| <= |du|
        rec.mass_tol = 4.0 * EPS * (evals + n) * (1.0 + dx * float(_tv(u0, True)) / scale)
    # a state is only resolved to eps (delta0 + a) through its speed, amplified by the
    # condition number 2 / |p - 1| of inverting it (fans, feet): the exact methods' floor
    floor = 16.0 * EPS * (flux.delta0 + prof.amplitude) * max(1.0, 2.0 / abs(case.p - 1.0))
    exact_tol = 1e-12 + 4.0 * EPS * n + floor / prof.amplitude
    periodic = not exact
    # TV(Y0): 2a for a pulse, a for a step; the discrete one for the periodic schemes
    tv0 = ((2.0 if case.profile == "sech" else 1.0) * prof.amplitude if exact
           else float(_tv(u0, periodic)))
    tv = _tv(u, periodic)
    if exact:  # averages of an exact solution: TV <= TV(Y0), not monotone frame to frame
        rec.tv_increase = float(np.max(tv) / tv0 - 1.0)
    else:
        prev = np.concatenate([[tv0], tv[:-1]])
        rec.tv_increase = float(np.max(tv - prev) / tv0)
    per_eval = 6.0 * EPS * n * ulp / tv0
    rec.tv_tol = 2.0 * n * exact_tol if exact else per_eval * max(evals, 1)
    rec.min_base = float(flux.delta0 + u.min())
    lo, hi = (0.0, prof.amplitude)
    rng = max(lo - float(u.min()), float(u.max()) - hi)
    rec.range_excess = rng / prof.amplitude
    rec.range_tol = exact_tol if exact else 3.0 * EPS * ulp / prof.amplitude * max(evals, 1)
    return rec


def violations(rec: Record) -> list[str]:
    """Every broken promise of one record (empty: the case is fine)."""
    case, out = rec.case, []
    allowed = rec.expected
    if rec.outcome != "finished":
        if not set(allowed) & set(rec.refused_as):
            out.append(f"refused with {rec.outcome} (allowed: {allowed or 'none'}): "
                       f"{rec.message}")
        msg = rec.message
        if not (("`" in msg or "=" in msg) and any(w in msg for w in REMEDIES)):
            out.append(f"{rec.outcome} message names no cause or remedy: {msg!r}")
        return out
    if rec.must_refuse:
        out.append(f"finished, but must refuse with {allowed}")
    if not rec.finite:
        out.append("non-finite values returned as a success")
        return out
    if not rec.complete:
        out.append("a run reported complete without every requested time")
    if not rec.mass_error <= rec.mass_tol:
        out.append(f"mass error {rec.mass_error:.3g} > {rec.mass_tol:.3g}")
    if case.method in TVD:
        if not rec.tv_increase <= rec.tv_tol:
            out.append(f"TV increase {rec.tv_increase:.3g} > {rec.tv_tol:.3g}")
        if not rec.range_excess <= rec.range_tol:
            out.append(f"range of the data left by {rec.range_excess:.3g} > {rec.range_tol:.3g}")
    if case.method in CONTACT and not rec.min_base >= -1e-12 * max(case.amplitude,
                                                                    case.delta0):
        out.append(f"delta0 + Y = {rec.min_base:.3g} < 0")
    return out


def _subset(case: Case) -> bool:
    """Which cases the slow methods run.

    py-pde compiles its stepper with numba on every run (~5-10 s here): it covers every
    (p, delta0) on one amplitude, enough for a scheme that is ``godunov``'s exactly
    (forward Euler on upwind flux differences). PyClaw (0.3-4 ms a step in Python)
    skips the 1e-8 pulses over a precompression, which need ~N d0 / (a |p - 1|) steps
    and are refused by every budget (the finite volumes of ``continuum.fv`` show it).
    """
    if case.method == "longwave_pypde":  # compiles as pypde; its Riemann cases refuse at once
        return case.profile != "sech" or case.amplitude == 1e-3
    if case.method in ("clawpack", "sharpclaw", "psystem_clawpack"):  # Python Riemann solver
        return not (case.profile == "sech" and case.amplitude == 1e-8 and case.delta0 > 0)
    if case.method != "pypde":
        return True
    if case.profile == "sech":
        return case.amplitude == 1e-3
    return case.profile == "shock" and case.amplitude == 1.0 and case.delta0 in (0.0, 1e-2)


def cases(methods=None) -> list[Case]:
    """The full matrix (every method unless ``methods`` restricts it)."""
    methods = list(SOLVERS) if methods is None else list(methods)
    out = []
    for profile, amps in AMPLITUDES.items():
        for p in P:
            for d0 in DELTA0:
                thetas = (None, THETA) if (p < 1.0 and d0 == 0.0) else (None,)
                for a in amps:
                    for theta in thetas:
                        for m in methods:
                            if profile == "sech":
                                hs = ("Ts", "10Ts") if m == "characteristics" else ("10Ts",)
                            else:
                                hs = ("riemann",)
                            out.extend(Case(p=p, delta0=d0, amplitude=a, profile=profile,
                                            method=m, theta=theta, horizon=h) for h in hs)
    return [c for c in out if _subset(c)]


#: The representative slice of the fast suite: every method, every kind of outcome.
FAST = [
    # p < 1 at delta0 = 0 without a floor: every method refuses (no work done)
    *(Case(p=0.5, delta0=0.0, amplitude=1e-3, profile="sech", method=m) for m in SOLVERS),
    Case(p=0.2, delta0=0.0, amplitude=1.0, profile="shock", method="muscl", horizon="riemann"),
    # ... and with theta, the capped law
    *(Case(p=0.5, delta0=0.0, amplitude=1e-3, profile="sech", method=m, theta=THETA)
      for m in ("godunov", "muscl", "wave_propagation", "lax_oleinik", "clawpack")),
    Case(p=0.5, delta0=0.0, amplitude=1e-3, profile="sech", method="characteristics",
         theta=THETA, horizon="Ts"),
    Case(p=0.2, delta0=0.0, amplitude=1.0, profile="rarefaction", method="godunov",
         theta=THETA, horizon="riemann"),
    # the extreme speed ratio: p = 0.2 over a tiny precompression, order-one pulse
    *(Case(p=0.2, delta0=1e-6, amplitude=1.0, profile="sech", method=m)
      for m in ("godunov", "muscl", "lax_oleinik")),
    Case(p=0.2, delta0=1e-6, amplitude=1.0, profile="sech", method="characteristics",
         horizon="Ts"),
    Case(p=0.2, delta0=1e-6, amplitude=1.0, profile="sech", method="characteristics"),
    # sonic vacuum, strongly hardening, tiny pulse (T_s ~ 1e16)
    *(Case(p=5.0, delta0=0.0, amplitude=1e-8, profile="sech", method=m)
      for m in ("godunov", "wave_propagation", "lax_oleinik", "sharpclaw")),
    # near-linear, long-lived: the budget runs out, typed (pypde refuses before a step)
    Case(p=1.01, delta0=1.0, amplitude=1e-8, profile="sech", method="godunov"),
    Case(p=1.01, delta0=1.0, amplitude=1e-8, profile="sech", method="pypde"),
    Case(p=0.99, delta0=1e-3, amplitude=1.0, profile="sech", method="muscl"),
    # Riemann data: shock and fan, large and tiny jumps
    *(Case(p=1.5, delta0=0.0, amplitude=1.0, profile="shock", method=m, horizon="riemann")
      for m in ("godunov", "muscl", "wave_propagation", "lax_oleinik", "characteristics")),
    Case(p=3.0, delta0=1e-2, amplitude=1e-8, profile="rarefaction", method="muscl",
         horizon="riemann"),
    Case(p=0.9, delta0=1e-6, amplitude=1.0, profile="shock", method="clawpack",
         horizon="riemann"),
]


def _fmt(v: float, digits: int = 2) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    return f"{v:.{digits}e}"


def _time_text(rec: Record) -> str:
    h = rec.case.horizon
    if h == "riemann":
        return f"{rec.t_end:.3g}" if math.isfinite(rec.t_end) else ""
    label = "10 T_s" if h == "10Ts" else "T_s"
    return f"{label} = {rec.t_end:.3g}" if math.isfinite(rec.t_end) else label


def table(records: list[Record]) -> str:
    """Markdown: counts per method, then one row per case."""
    lines = []
    methods = list(dict.fromkeys(r.case.method for r in records))
    kinds = sorted({r.outcome for r in records} - {"finished"})
    lines += ["## Outcomes per method", "",
              "| method | cases | finished | " + " | ".join(kinds) + " | broken promises |",
              "| --- | --- | --- | " + " | ".join("---" for _ in kinds) + " | --- |"]
    for m in methods:
        rs = [r for r in records if r.case.method == m]
        counts = [sum(r.outcome == k for r in rs) for k in kinds]
        bad = sum(bool(violations(r)) for r in rs)
        lines.append(f"| {m} | {len(rs)} | {sum(r.outcome == 'finished' for r in rs)} | "
                     + " | ".join(str(c) for c in counts) + f" | {bad} |")
    fin = [r for r in records if r.outcome == "finished"]
    if fin:
        lines += ["", "## Largest invariant errors (finished cases)", "",
                  "| invariant | largest | its bound | case |", "| --- | --- | --- | --- |"]
        tvd = [r for r in fin if r.case.method in TVD]
        other = [r for r in fin if r.case.method not in TVD]
        for rs, key, tol, label in (
                (fin, "mass_error", "mass_tol", "relative mass error"),
                (tvd, "tv_increase", "tv_tol", "relative TV increase, TVD methods"),
                (other, "tv_increase", None, "relative TV increase, not TVD (no bound)")):
            if not rs:
                continue
            r = max(rs, key=lambda r: getattr(r, key))
            bound = _fmt(getattr(r, tol)) if tol else "none promised"
            lines.append(f"| {label} | {_fmt(getattr(r, key))} | {bound} | `{r.case.id}` |")
        r = min(fin, key=lambda r: r.min_base / max(r.case.amplitude, r.case.delta0))
        lines.append(f"| min(d0 + Y) / max(a, d0) | "
                     f"{_fmt(r.min_base / max(r.case.amplitude, r.case.delta0))} | "
                     f"promised >= 0 for {', '.join(CONTACT)} | `{r.case.id}` |")
    for profile in AMPLITUDES:
        rs = [r for r in records if r.case.profile == profile]
        if not rs:
            continue
        lines += ["", f"## {profile}", "",
                  "| p | d0 | amplitude | theta | method | time | outcome | steps | mass err "
                  "| TV incr. | min(d0+Y) | s |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
        for r in rs:
            c = r.case
            bad = violations(r)
            out = r.outcome if r.outcome == "finished" else f"refused: {r.outcome}"
            if bad:
                out += " **(broken: " + "; ".join(bad).replace("|", "/") + ")**"
            tv = _fmt(r.tv_increase) if r.outcome == "finished" else ""
            lines.append(
                f"| {c.p:g} | {c.delta0:g} | {c.amplitude:g} | "
                f"{'' if c.theta is None else f'{c.theta:g}'} | {c.method} | {_time_text(r)} | "
                f"{out} | {r.steps or ''} | {_fmt(r.mass_error)} | {tv} | "
                f"{_fmt(r.min_base) if r.outcome == 'finished' else ''} | {r.seconds:.2f} |")
    return "\n".join(lines) + "\n"


def _write(path: str, text: str) -> None:
    """Write ``text`` to ``path`` all or nothing (a temporary file renamed into place)."""
    tmp = f"{path}.tmp"
    with open(tmp, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)


def main(argv=None) -> int:
    """``hertzshock bench hard-continuum [--fast] [--methods ...] [--out FILE]``."""
    ap = parser("hard-continuum", __doc__)
    ap.add_argument("--fast", action="store_true", help="only the fast slice")
    ap.add_argument("--methods", nargs="*", choices=list(SOLVERS))
    ap.add_argument("--out", help="write the Markdown table here (default: stdout)")
    ap.add_argument("--progress", action="store_true", help="report every 100 cases")
    ap.add_argument("--records", help="also write every record as JSON lines here")
    args = ap.parse_args(argv)
    todo = FAST if args.fast else cases(args.methods)
    if args.fast and args.methods:
        todo = [c for c in todo if c.method in args.methods]
    start = _time.perf_counter()
    records = []
    for i, c in enumerate(todo):
        records.append(run_case(c))
        if args.progress and (i + 1) % 100 == 0:
            print(f"{i + 1}/{len(todo)} cases, {_time.perf_counter() - start:.0f} s",
                  file=sys.stderr, flush=True)
    wall = _time.perf_counter() - start
    head = HEADER.format(
        n=len(records), wall=wall, fast=len(FAST), theta=THETA, cells=CELLS,
        own=BUDGET_OWN, claw=BUDGET["clawpack"], sharp=BUDGET["sharpclaw"],
        pypde=BUDGET["pypde"],
        bounds="\n".join(["| invariant | methods | bound |", "| --- | --- | --- |"]
                         + [f"| {a} | {b} | {c} |" for a, b, c in BOUNDS]),
        cmd="hertzshock bench hard-continuum" + (" --fast" if args.fast else "")
        + " --out docs/hard-continuum.md")
    text = head + table(records)
    if args.records:
        import json

        _write(args.records, "".join(
            json.dumps({"case": vars(r.case), **{k: v for k, v in vars(r).items()
                                                 if k != "case"}}, default=str) + "\n"
            for r in records))
    if args.out:
        _write(args.out, text)
    else:
        print(text)
    return 1 if any(violations(r) for r in records) else 0


#: The bounds of :func:`violations`, as the doc states them.
BOUNDS = [
    ("mass, relative", "periodic finite volumes",
     "`4 eps (E + n) (1 + dx TV(u0) / M)`: 1 ulp per cell and evaluation (the flux "
     "differences telescope)"),
    ("mass, relative", "characteristics, lax_oleinik",
     "`1e-12 + 4 eps n`: averages are differences of an exact potential (foot tolerance "
     "1e-13); a step's inflow `T (f(l) - f(r))` is added"),
    ("TV increase / TV(u0)", "godunov, muscl, pypde (TVD)",
     "`6 eps n E (max abs(u) + max abs(f) / s_max) / TV(u0)`: 3 ulps per cell and "
     "evaluation, of the state and of `lambda F`"),
    ("TV(u) / TV(Y0) - 1", "characteristics, lax_oleinik",
     "`2 n r`, `r = 1e-12 + 4 eps n + 16 eps (d0 + a) max(1, 2 / abs(p - 1)) / a`: a state "
     "is resolved to eps (d0 + a) through its speed, times the condition number of "
     "inverting the speed"),
    ("range `[0, a]` kept", "the same five",
     "`r` (exact); the TV bound's rounding per evaluation (finite volumes)"),
    ("`d0 + Y >= 0`", "all (the three non-TVD schemes by a ContactLossError)",
     "`-1e-12 max(a, d0)`"),
]

HEADER = """# Hard cases of the continuum methods

Generated by `{cmd}` ({n} cases, {wall:.0f} s here, one process); do not edit by hand.
`tests/hard/test_continuum_matrix.py` asserts every row (`pytest -m slow tests/hard` for
the whole matrix, a slice of {fast} cases in the fast suite).

**Matrix.** p in {{0.2, 0.5, 0.9, 0.99, 1.01, 1.1, 1.5, 3, 5}}, d0 in {{0, 1e-6, 1e-3,
1e-2, 1}}, right-moving. `sech`: `Sech(a, b=0.3)`, a in {{1e-8, 1e-3, 1}}, 20 frames
`k T_s / 2` up to `10 T_s` (characteristics also up to `T_s`). `shock` / `rarefaction`:
a `Step` between 0 and the amplitude (1e-8 or 1) oriented so the jump at X = 0 is that
wave, 4 frames until the fastest wave has crossed a quarter of the domain. For p < 1 at
d0 = 0 each case runs twice: without a floor and with `theta = {theta}`. Every method of
`SOLVERS` with its default options; finite volumes on {cells} periodic cells (mass is
then conserved to rounding), step budgets ours {own}, clawpack {claw}, sharpclaw
{sharp}, pypde {pypde}. pypde compiles with numba on every run (~10 s), so it covers
every (p, d0) on a = 1e-3 pulses, and unit shocks at d0 in {{0, 1e-2}} (its scheme is
godunov's); PyClaw skips the 1e-8 pulses over d0 > 0 (refused by any budget).

**Rules.** A case either finishes or raises a typed error (a `ContinuumError` subclass or
a `ValueError`) whose message names a value or parameter and a remedy. p < 1 at d0 = 0
without `theta` must raise `UnboundedSpeedError` (every method); characteristics must
raise `BreakingError` past `T_s` and `ValueError` for a step. Allowed otherwise: the
finite volumes' `IncompleteRunError` (the budget; near-linear pulses need ~N d0 / (a
|p - 1|) steps to reach 10 T_s), and `ContactLossError` for the schemes that are not TVD
(wave_propagation, clawpack, sharpclaw). A finished case must be finite, have every
requested time, and keep its invariants within these bounds (eps = 2.2e-16, E the
right-hand-side evaluations, n the cells):

{bounds}

"""


