r"""Refinement series: :func:`converge`, :func:`work_precision`, observed orders and the
cost of accuracy.

A series runs one method on one case at resolutions refined by a ratio of 2 (cells for
a continuum method, ``dt`` for a fixed-step integrator; ``rtol`` divided by 10 for
``dop853``), measures the relative errors against the case's reference

.. math::

    e_1 = \frac{\sum |y - y_{ref}|}{\sum |y_{ref}|},\quad
    e_2 = \frac{\lVert y - y_{ref}\rVert_2}{\lVert y_{ref}\rVert_2},\quad
    e_\infty = \frac{\max |y - y_{ref}|}{\max |y_{ref}|}

and the solver-only time (``stats.wall_seconds``: numba and py-pde compilation are off
the clock; one warm-up run per method is discarded first, the minimum over ``repeats``
is kept). A resolution the method cannot take (a typed ``ContinuumError`` /
``LatticeError``, or a ``ValueError`` such as a ``dt`` beyond the stability limit) is
a record with NaN errors and time and its reason in ``status``, never a crash.

Observed orders: pairwise :math:`\log(e_k/e_{k+1}) / \log(h_k/h_{k+1})` and the
least-squares slope of :math:`\log e` against :math:`\log h` over the finite errors
above :data:`~compare.studies.cases.REFERENCE_FLOOR` (dop853 reference) or
:data:`~compare.studies.cases.EXACT_FLOOR` (exact references).
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from .._checks import integer
from ._run import METRICS, relative_errors
from ._run import failures as _failures
from .cases import EXACT_FLOOR, REFERENCE_FLOOR, ContinuumCase, LatticeCase
from .own import ORDER_TOLERANCE, expectation, judge, model_series

__all__ = ["METRICS", "TARGETS", "Order", "StudyResult", "continuum_methods",
           "converge", "cost_of_accuracy", "lattice_methods", "observed_order",
           "relative_errors", "scene_label", "split_methods", "work_precision"]

#: Error targets of the cost-of-accuracy table.
TARGETS = (1e-2, 1e-3, 1e-4)
#: The adaptive integrator's first tolerance and its factor per level.
RTOL0, RTOL_FACTOR = 1e-4, 10.0


def continuum_methods() -> tuple[str, ...]:
    """Every finite-order continuum solver whose optional imports are installed."""
    import importlib.util

    from continuum.solve import SOLVERS

    return tuple(name for name, cls in SOLVERS.items() if math.isfinite(cls.order)
                 and all(importlib.util.find_spec(m) is not None for m in cls.requires))


def lattice_methods() -> tuple[str, ...]:
    """Every lattice integrator but ``auto`` (an alias of two of them)."""
    from lattice import INTEGRATORS

    return tuple(name for name in INTEGRATORS if name != "auto")


@dataclass(frozen=True, kw_only=True)
class Order:
    """Observed order of one series.

    Attributes
    ----------
    pairwise : tuple of float
        :math:`\\log(e_k/e_{k+1})/\\log(h_k/h_{k+1})` for consecutive finite errors.
    fitted : float
        Least-squares slope of ``log e`` against ``log h`` (NaN with < 2 points).
    declared : float
        The method's declared order (``inf`` for exact methods).
    points : int
        Errors used by the fit.
    stderr : float
        Standard error of the fitted slope (NaN with < 3 points): the scatter of the
        points about the line, the noise of the fit.
    """

    pairwise: tuple[float, ...]
    fitted: float
    declared: float
    points: int
    stderr: float = math.nan


def observed_order(h: Sequence[float], errors: Sequence[float], declared: float = math.nan,
                   floor: float = REFERENCE_FLOOR) -> Order:
    """Observed order of a series of errors at resolutions ``h`` (dx, dt or rtol).

    Errors that are NaN or below ``floor`` (the reference's own accuracy) are left out.

    Examples
    --------
    >>> h = [0.1, 0.05, 0.025]
    >>> round(observed_order(h, [3 * x**2 for x in h]).fitted, 6)
    2.0
    """
    h = np.asarray(h, dtype=float)
    e = np.asarray(errors, dtype=float)
    ok = np.isfinite(e) & (e > floor) & np.isfinite(h) & (h > 0)
    pairs = tuple(float(math.log(e[k] / e[k + 1]) / math.log(h[k] / h[k + 1]))
                  for k in range(e.size - 1) if ok[k] and ok[k + 1])
    fitted, stderr = math.nan, math.nan
    if ok.sum() >= 2:
        x, y = np.log(h[ok]), np.log(e[ok])
        fitted, icept = (float(c) for c in np.polyfit(x, y, 1))
        if ok.sum() >= 3:
            resid = y - (fitted * x + icept)
            sxx = float(np.sum((x - x.mean()) ** 2))
            stderr = math.sqrt(float(np.sum(resid**2)) / (x.size - 2) / sxx)
    return Order(pairwise=pairs, fitted=fitted, declared=float(declared),
                 points=int(ok.sum()), stderr=stderr)


@dataclass(frozen=True, kw_only=True)
class StudyResult:
    """Tidy records of a study and the observed orders.

    Attributes
    ----------
    kind : {"convergence", "work_precision"}
    records : list of dict
        One per (case, method, resolution): ``case``, ``family`` (``continuum`` or
        ``lattice``), ``method``, ``resolution_kind`` (``cells``, ``dt``, ``rtol``),
        ``resolution``, ``h`` (dx, dt or rtol), ``l1``, ``l2``, ``linf``,
        ``seconds`` (solver-only, minimum over repeats), ``steps``, ``status``
        (``"ok"`` or the failure), ``reference``, ``time``.
    orders : dict
        ``{case: {method: Order}}`` from the records' ``metric``.
    metric : str
        The error metric of the orders (``"l1"`` by default).
    repeats : int
    label : str
        What was studied, for charts and tables: the scene and its parameters
        (``"fig1c: p = 1.5, delta0 = 0.01, a = 0.01, b = 0.3, eps = 1"``) when the study
        ran on a scene; empty for explicit cases.
    info : dict
        ``{case: {method: dict}}``: the series' ``model``, ``reference`` (what its errors
        are measured against, in words) and ``reference_kind`` (``"exact"``, ``"own
        finest level"``, ``"dop853"``), ``discrepancy`` (``{metric: value}``: its own
        reference against the exact Burgers solution, the model discrepancy, continuum
        only), ``stopped`` (why its ladder ended early, or None), ``expected`` (the
        order it should show, :func:`compare.studies.own.expectation`) and ``verdict``
        (``{"ok", "words"}``, :func:`compare.studies.own.judge`).
    """

    kind: str
    records: list = field(default_factory=list)
    orders: dict = field(default_factory=dict)
    metric: str = "l1"
    repeats: int = 1
    label: str = ""
    info: dict = field(default_factory=dict)

    def series(self, case: str, method: str) -> list[dict]:
        """The records of one series, coarsest first."""
        return [r for r in self.records if r["case"] == case and r["method"] == method]

    def cost_of_accuracy(self, targets: Sequence[float] = TARGETS) -> list[dict]:
        """:func:`cost_of_accuracy` of these records in this study's metric."""
        return cost_of_accuracy(self.records, targets, metric=self.metric)


def scene_label(scene) -> str:
    """``"<name>: p = .., delta0 = .., a = .., b = .., eps = .."``: a study's subject."""
    ini = scene.initial
    return (f"{scene.name}: p = {scene.p:g}, delta0 = {scene.delta0:g}, a = {ini['a']:g}, "
            f"b = {ini['b']:g}, eps = {scene.eps:g}")


def _label(target) -> str:
    from ..scene import Scene

    if isinstance(target, str):
        target = Scene.load(target)
    return scene_label(target) if isinstance(target, Scene) else ""


def _cases(target) -> list:
    """A scene (object or built-in name/path) -> its cases; a case or list passes."""
    from ..scene import Scene
    from .cases import continuum_cases, lattice_case

    if isinstance(target, str):
        target = Scene.load(target)
    if isinstance(target, Scene):
        return [*continuum_cases(target), lattice_case(target)]
    if isinstance(target, ContinuumCase | LatticeCase):
        return [target]
    cases = list(target)
    bad = [c for c in cases if not isinstance(c, ContinuumCase | LatticeCase)]
    if not cases or bad:
        raise TypeError("`cases` must be a Scene, a scene name, a ContinuumCase / "
                        f"LatticeCase or a non-empty list of them, got {target!r}")
    return cases


def split_methods(methods) -> tuple[tuple, tuple]:
    """``methods`` as ``(continuum solvers, lattice integrators)``, each name checked
    (``None``: every installed finite-order solver and every integrator but ``auto``)."""
    from continuum.solve import SOLVERS
    from lattice import INTEGRATORS

    if methods is None:
        return continuum_methods(), lattice_methods()
    methods = (methods,) if isinstance(methods, str) else tuple(methods)
    known = [*SOLVERS, *INTEGRATORS]
    for m in methods:
        if m == "auto":
            raise ValueError("`methods` entry 'auto' is an alias of two integrators; name "
                             f"them instead, allowed: {tuple(lattice_methods())}")
        if m not in known:
            near = difflib.get_close_matches(str(m), known, n=1, cutoff=0.4)
            hint = f"; did you mean {near[0]!r}?" if near else ""
            raise ValueError(f"`methods` entry {m!r} is not a continuum solver or lattice "
                             f"integrator; allowed: {tuple(known)}{hint}")
    return (tuple(m for m in methods if m in SOLVERS),
            tuple(m for m in methods if m in INTEGRATORS and m != "auto"))


def default_cells(case: ContinuumCase) -> int:
    """Coarsest cells of a continuum series: ``dx ~ 0.25 / b`` (four cells per 1/b)."""
    b = getattr(case.profile, "b", 1.0)
    return max(16, round((case.x_max - case.x_min) * b / 0.25))


def default_dt(case: LatticeCase, method: str) -> float:
    """Coarsest step of a fixed-step series: the largest ``2**-m`` below half the
    method's stability bound for the case's initial state."""
    bound = case.stability_bound(method)
    return 2.0 ** math.floor(math.log2(0.5 * bound)) if math.isfinite(bound) else 0.1


def _lattice_runner(case: LatticeCase, method: str):
    from lattice import DOP853, simulate

    def run(resolution):
        if method == "dop853":
            integ = DOP853(rtol=resolution, atol=resolution * 1e-3)
            out = simulate(case.chain, case.state, [case.time], integrator=integ)
        else:
            out = simulate(case.chain, case.state, [case.time], integrator=method,
                           dt=resolution)
        return out.strain[-1], out.stats.wall_seconds, out.stats.steps
    return run


def _series(case, method: str, levels: int, repeats: int, warmup: bool, first, options,
            reference) -> list[dict]:
    """The records of one lattice integrator on one chain case (see the module
    docstring; a continuum method's series is :func:`compare.studies.own.model_series`,
    against its own model)."""
    from lattice import INTEGRATORS

    failures = _failures()
    runner = _lattice_runner(case, method)
    declared = INTEGRATORS[method].order
    family = "lattice"
    if method == "dop853":  # error against rtol: ideally proportional (slope 1)
        kind, declared = "rtol", 1.0
        resolutions = [RTOL0 / RTOL_FACTOR**k for k in range(levels)]
    else:
        kind = "dt"
        d0 = first if first is not None else default_dt(case, method)
        resolutions = [float(d0) / 2**k for k in range(levels)]
    h = list(resolutions)
    ref, dx = reference
    if warmup:  # compile and fill caches off the record
        try:
            runner(resolutions[0])
        except failures:
            pass
    records = []
    for res, hk in zip(resolutions, h, strict=True):
        rec = {"case": case.name, "family": family, "method": method,
               "resolution_kind": kind, "resolution": res, "h": hk, "time": case.time,
               "reference": case.reference, "declared_order": declared}
        try:
            best, steps, y = math.inf, 0, None
            for _ in range(repeats):
                y, seconds, steps = runner(res)
                best = min(best, seconds)
            rec |= relative_errors(y, ref) | {"seconds": best, "steps": int(steps),
                                              "status": "ok"}
        except failures as exc:
            rec |= dict.fromkeys(METRICS, math.nan) | {
                "seconds": math.nan, "steps": 0,
                "status": f"{type(exc).__name__}: {str(exc).splitlines()[0][:160]}"}
        records.append(rec)
    return records


def _solver(method: str):
    from continuum.solve import SOLVERS

    return SOLVERS[method]


def _check_options(options) -> dict:
    """``{solver name: {option: value}}``, each set checked by building the solver: a bad
    option is an error here, not a study of failed runs."""
    from continuum.solve import SOLVERS, get_solver

    if options is None:
        return {}
    if not isinstance(options, dict):
        raise TypeError(f"`options` must be a dict {{solver name: {{option: value}}}}, got "
                        f"{options!r}")
    for method, opts in options.items():
        if method not in SOLVERS:
            raise ValueError(f"`options` key {method!r} is not a continuum solver; allowed: "
                             f"{tuple(SOLVERS)}")
        if not isinstance(opts, dict):
            raise TypeError(f"`options`[{method!r}] must be a dict of {method}'s options, got "
                            f"{opts!r}")
        try:
            get_solver(method, **opts)
        except (TypeError, ValueError) as exc:
            raise type(exc)(f"`options`[{method!r}]: {exc}") from None
    return {method: dict(opts) for method, opts in options.items()}


def _study(kind, cases, *, methods, levels, repeats, warmup, cells, dt, metric, options):
    from continuum import solve

    levels = integer("levels", levels, 2, 12)
    repeats = integer("repeats", repeats, 1, 100)
    if metric not in METRICS:
        raise ValueError(f"`metric` must be one of {METRICS}, got {metric!r}")
    if cells is not None:
        cells = integer("cells", cells, 1, 10**8)
    if dt is not None and not (isinstance(dt, int | float) and math.isfinite(dt) and dt > 0):
        raise ValueError(f"`dt` must be a finite number with 0 < dt, got {dt!r}")
    options = _check_options(options)
    cont, latt = split_methods(methods)
    records, orders, info = [], {}, {}
    for case in _cases(cases):
        if isinstance(case, ContinuumCase):
            c0 = int(cells) if cells is not None else default_cells(case)
            # each grid has its own exact reference: the exact cell averages on it
            refs = ([solve(case.flux, case.profile, case.grid(c0 * 2**k), [case.time],
                           method=case.reference).strain[-1] for k in range(levels)]
                    if cont else [])
            runs = [(m, *model_series(case, m, levels=levels, repeats=repeats,
                                      warmup=warmup, c0=c0, options=options,
                                      burgers=refs, metric=metric)) for m in cont]
        else:
            ref = case.reference_strain() if latt else None
            runs = [(m, _series(case, m, levels, repeats, warmup, dt, options, (ref, None)),
                     {"model": "chain", "reference": case.reference,
                      "reference_kind": "exact" if case.exact is not None else "dop853",
                      "stopped": None}) for m in latt]
        for method, recs, about in runs:
            records += recs
            exact = about["reference_kind"] == "exact"
            floor = EXACT_FLOOR if exact else REFERENCE_FLOOR
            order = observed_order([r["h"] for r in recs], [r[metric] for r in recs],
                                   declared=recs[0]["declared_order"], floor=floor)
            orders.setdefault(case.name, {})[method] = order
            expected = (expectation(case, _solver(method)) if isinstance(case, ContinuumCase)
                        else {"kind": "declared", "text": f"{order.declared:g} +- "
                              f"{ORDER_TOLERANCE:g}"})
            info.setdefault(case.name, {})[method] = about | {
                "expected": expected, "verdict": judge(order, expected)}
    return StudyResult(kind=kind, records=records, orders=orders, metric=metric,
                       repeats=repeats, label=_label(cases), info=info)


_COMMON = """
    Parameters
    ----------
    cases : Scene, str, ContinuumCase, LatticeCase or list of cases
        A scene (or a built-in scene name / TOML path): its continuum at ``T_s/2``
        (against characteristics) and ``2 T_s`` (against Lax-Oleinik), and its chain at
        the predicted lattice ``t_s`` against dop853 (rtol 1e-12). Or explicit cases, e.g.
        :func:`~compare.studies.cases.toda_case`.
    methods : sequence of str, optional
        Continuum solver and lattice integrator names (default: every installed
        finite-order solver and every integrator but ``auto``).
    levels : int
        Resolutions per series, ``2 <= levels <= 12``; ratio 2 (dop853: rtol / 10).
    cells : int, optional
        Coarsest cells of the continuum series (default: ``dx ~ 0.25 / b``).
    dt : float, optional
        Coarsest step of the fixed-step series (default: the largest ``2**-m`` below
        half the stability bound).
    repeats : int
        Runs per resolution; the minimum time is kept.
    warmup : bool
        Run each method once at its coarsest resolution first, untimed.
    metric : {"l1", "l2", "linf"}
        The error of the observed orders (every metric is recorded).
    options : dict, optional
        ``{method: {option: value}}`` for the continuum solvers.

    Returns
    -------
    StudyResult
"""


def converge(cases, *, methods=None, levels: int = 4, cells: int | None = None,
             dt: float | None = None, repeats: int = 1, warmup: bool = True,
             metric: str = "l1", options: dict | None = None) -> StudyResult:
    return _study("convergence", cases, methods=methods, levels=levels, repeats=repeats,
                  warmup=warmup, cells=cells, dt=dt, metric=metric, options=options)


def work_precision(cases, *, methods=None, levels: int = 5, cells: int | None = None,
                   dt: float | None = None, repeats: int = 3, warmup: bool = True,
                   metric: str = "l1", options: dict | None = None) -> StudyResult:
    return _study("work_precision", cases, methods=methods, levels=levels,
                  repeats=repeats, warmup=warmup, cells=cells, dt=dt, metric=metric,
                  options=options)


converge.__doc__ = """Refinement series of every method on every case: errors, time, orders.
""" + _COMMON + """
    Examples
    --------
    >>> from compare.studies import converge, toda_case
    >>> res = converge(toda_case(), methods=["verlet"], levels=3, dt=0.1)
    >>> round(res.orders["toda"]["verlet"].fitted, 1)
    2.0
"""
work_precision.__doc__ = """Work-precision data: :func:`converge` with a warm-up run
excluded and the minimum time over ``repeats`` (default 3) runs, over 5 levels.
""" + _COMMON


def cost_of_accuracy(records: Sequence[dict], targets: Sequence[float] = TARGETS,
                     metric: str = "l1") -> list[dict]:
    """Seconds each series needs to reach each error target.

    Along a series (coarsest first) the first bracket ``e_k > target >= e_{k+1}`` is
    interpolated linearly in ``log e``-``log seconds``; a target met at the coarsest
    level costs that level's time (``"<="`` in ``note``).  A target the finest level
    misses is *extrapolated* from the series' fitted order ``q`` (least squares of
    ``log e`` on ``log h``, the errors above the reference's floor) and its fitted cost
    exponent ``w`` (``log seconds`` on ``log h``):
    ``h* = h_f (target / e_f)^(1/q)``, ``seconds* = s_f (h* / h_f)^w`` from the finest
    measured level ``f`` (for cells: ``cells* = cells_f h_f / h*``); ``seconds`` stays
    ``None`` and the estimate goes into ``extrapolated``.  No extrapolation without two
    measured levels, a positive order and a negative cost exponent.

    Parameters
    ----------
    records : sequence of dict
        :attr:`StudyResult.records` (any order; grouped by case and method).
    targets : sequence of float
        Relative errors, each ``0 < target < 1``.
    metric : {"l1", "l2", "linf"}

    Returns
    -------
    list of dict
        One row per (case, method): ``case``, ``method``, ``metric``, ``seconds``
        (``{target: float or None}``), ``note``, ``extrapolated`` (``{target:
        {"h", "resolution", "resolution_kind", "seconds", "order"}}`` for each target
        not reached that the fit can place).
    """
    if metric not in METRICS:
        raise ValueError(f"`metric` must be one of {METRICS}, got {metric!r}")
    for t in targets:
        if not 0 < t < 1:
            raise ValueError(f"`targets` entry {t!r} is out of range; allowed: 0 < t < 1")
    groups: dict = {}
    for r in records:
        groups.setdefault((r["case"], r["method"]), []).append(r)
    rows = []
    for (case, method), recs in groups.items():
        pts = [(r[metric], r["seconds"]) for r in recs
               if math.isfinite(r[metric]) and math.isfinite(r["seconds"])
               and r[metric] > 0 and r["seconds"] > 0]
        seconds, notes = {}, []
        for t in targets:
            seconds[t] = None
            if pts and pts[0][0] <= t:
                seconds[t] = pts[0][1]
                notes.append(f"{t:g} met at the coarsest level (<=)")
                continue
            for (e0, s0), (e1, s1) in zip(pts, pts[1:], strict=False):
                if e0 > t >= e1:
                    w = math.log(t / e0) / math.log(e1 / e0)
                    seconds[t] = math.exp(math.log(s0) + w * math.log(s1 / s0))
                    break
        missed = [t for t in targets if seconds[t] is None]
        extra = _extrapolate(recs, metric, missed) if missed else {}
        rows.append({"case": case, "method": method, "metric": metric, "seconds": seconds,
                     "note": "; ".join(notes), "extrapolated": extra})
    return rows


def _extrapolate(recs: Sequence[dict], metric: str, targets: Sequence[float]) -> dict:
    """The resolution and seconds of each missed target from the fitted order and cost
    exponent of one series (see :func:`cost_of_accuracy`)."""
    floor = REFERENCE_FLOOR if recs[0].get("reference") == "dop853" else EXACT_FLOOR
    pts = [(r["h"], r[metric], r["seconds"], r["resolution"]) for r in recs
           if all(isinstance(r.get(k), int | float) and math.isfinite(r[k]) and r[k] > 0
                  for k in ("h", metric, "seconds")) and r[metric] > floor]
    if len(pts) < 2:
        return {}
    h, e, sec = (np.log([p[i] for p in pts]) for i in range(3))
    order = float(np.polyfit(h, e, 1)[0])
    cost = float(np.polyfit(h, sec, 1)[0])
    if not (math.isfinite(order) and order > 0 and math.isfinite(cost) and cost < 0):
        return {}
    hf, ef, sf, rf = pts[-1]
    kind = recs[0].get("resolution_kind")
    out = {}
    for t in targets:
        if t >= ef:
            continue
        hx = hf * (t / ef) ** (1.0 / order)
        res = rf * hf / hx if kind == "cells" else hx
        out[t] = {"h": hx, "resolution": int(math.ceil(res)) if kind == "cells" else res,
                  "resolution_kind": kind, "seconds": sf * (hx / hf) ** cost,
                  "order": order}
    return out
