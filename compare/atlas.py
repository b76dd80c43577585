r"""The Riemann atlas: the chain's dispersive shocks and fans against every prediction.

Every point is a strain step between the compressions ``delta0`` and ``delta0 + D``
with ``delta0 + D = 1`` (the exponent's scaling makes only ``D / delta0`` and ``p``
matter, and so every run has the sound speed ``sqrt(p)`` on its more compressed side);
``ratio = D / delta0`` runs over :data:`FULL` or :data:`QUICK`, ``inf`` being the sonic
vacuum ``delta0 = 0``.  For each exponent the step is launched both ways round
(:meth:`lattice.State.riemann`: the part behind moves with a piston at the simple
wave's velocity): the ``"dsw"`` orientation (compressive for p > 1, decompressive for
p < 1) and the ``"fan"`` one.  The edges are measured (:mod:`compare.edges`) and set
beside every prediction of :data:`continuum.whitham.PREDICTIONS` with the relative
error ``measured / predicted - 1``.

p < 1 has no sonic-vacuum point: its sound speed ``sqrt(p) x^((p-1)/2)`` is infinite
at zero compression, where neither the chain's stability limit nor any long-wave
theory exists.

Run time: each point lasts long enough for the train to hold about ``OSCILLATIONS``
wavelengths and for its lead to cross ``MIN_TRAVEL`` sites (a fan: to span
``FAN_BEADS`` beads), capped so that the point's bead-steps (sites times the steps of
the integrator ``simulate`` picks) stay within its budget; the weakest jumps (long,
slowly forming trains on long chains) are the capped ones and dominate the cost.

The lead amplitude and the trailing wavenumber are still growing (shrinking) at the last
time: each row carries the asymptote fitted over the edge speeds' windows
(:func:`compare.edges.fit_asymptote`) as ``measured``, with its standard error, and the
value at the last time as ``last`` (``rel_error_last`` its error) and the fitted curve
there as ``at_last``, so that the gap of a theory splits into the sampling of one
snapshot, the part the finite run time makes and the theory's own (:func:`gap_rows`).
The bead on the step starts at ``step_bead`` times the part behind's velocity
(:class:`AtlasPoint`; default 1, as :meth:`lattice.State.riemann` sets it).
"""

from __future__ import annotations

import csv
import io
import json
import math
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace

import numpy as np

from . import figures
from ._checks import in_range
from ._io import plain, write_folder
from .edges import measure_dsw, measure_fan, measure_front

__all__ = ["CONTINUUM", "FULL", "QUICK", "STEP_STARTS", "AtlasPlan", "AtlasPoint", "atlas",
           "compact_tables", "continuum_lines", "continuum_points", "continuum_rows",
           "gap_lines", "gap_rows", "measure_rows", "point_setup", "run_continuum_point",
           "run_point", "scene_edges", "step_start_lines", "step_start_rows",
           "summary_rows", "with_lattice", "write_atlas"]

#: Wavelengths the train should span at the last time, before the budget caps it.
OSCILLATIONS = 30
#: Sites the fastest wave should cross at least (strong jumps have short wavelengths).
MIN_TRAVEL = 400
#: Beads a fan should span at the last time.
FAN_BEADS = 300
#: Snapshots per run (the fits use the last half).
SNAPSHOTS = 41
#: Relative error within which a theory "holds" in the summary.
TOLERANCE = 0.05
#: A measured speed whose standard error plus window spread exceeds this fraction of
#: the larger sound speed is flagged unreliable (the train did not hold together).
UNRELIABLE = 0.05
#: The quantities compared, measured name -> prediction attribute.
QUANTITIES = {"leading": "leading", "trailing": "trailing",
              "lead_amplitude": "lead_amplitude",
              "trailing_wavenumber": "trailing_wavenumber"}
#: The quantities given as a fitted asymptote (``measured``) and a last-time value
#: (``last``); the speeds are slopes, without a last value.
ASYMPTOTIC = ("lead_amplitude", "trailing_wavenumber")
#: The starts of the bead on the step compared (:func:`step_start_rows`): its velocity
#: as a fraction of the part behind's, ``V``, ``V/2`` and ``0``.
STEP_STARTS = (1.0, 0.5, 0.0)
#: The theories whose gap to the lattice :func:`gap_rows` splits into run time and theory.
GAP_METHODS = ("kdv", "toda")


#: The continuum methods whose numerical solutions the atlas measures like the chain's:
#: key -> (method, its options). What is measured and against which theory is the
#: method's model's (:data:`continuum.models.MODELS`): the regularized long-wave model
#: is dispersive, so it has a DSW (its edges by :func:`compare.edges.measure_dsw`); the
#: inviscid p-system has a shock, so its one "edge" is the shock's speed
#: (:func:`compare.edges.measure_front`, the half-jump crossing).
CONTINUUM = {"longwave": ("longwave_pypde", {"form": "regularized", "eps": 1.0}),
             "psystem": ("psystem_fv", {})}
#: Cell-steps (cells times steps) a continuum run may take; the duration is cut to fit.
CONTINUUM_BUDGET = 3e7
#: The weakest jump the continuum models are run at (weaker trains need longer runs on
#: finer grids than the budget allows).
CONTINUUM_MIN_RATIO = 0.1
#: Cells per predicted trailing wavelength, at most ``CONTINUUM_DX`` sites a cell.
CELLS_PER_WAVELENGTH = 10
CONTINUUM_DX = 0.5


@dataclass(frozen=True, kw_only=True)
class AtlasPlan:
    """The points of an atlas: exponents, jump ratios of the DSWs and of the fans, and
    each point's budget of bead-steps (sites times steps)."""

    name: str
    exponents: tuple[float, ...]
    ratios: tuple[float, ...]
    fan_ratios: tuple[float, ...]
    budget: float

    def points(self) -> list[AtlasPoint]:
        out = []
        for p in self.exponents:
            for wave, ratios in (("dsw", self.ratios), ("fan", self.fan_ratios)):
                out.extend(AtlasPoint(p=p, ratio=r, wave=wave, budget=self.budget)
                           for r in ratios if p > 1 or math.isfinite(r))
        return out


#: The full atlas: D / d0 from 0.01 to 10 and the sonic vacuum, p = 0.5, 1.5, 2.5.
FULL = AtlasPlan(name="full", exponents=(1.5, 2.5, 0.5),
                 ratios=(0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, math.inf),
                 fan_ratios=(0.1, 1.0, 10.0, math.inf), budget=1e9)
#: The quick atlas: three jumps and the vacuum at p = 1.5, two jumps at p = 0.5.
QUICK = AtlasPlan(name="quick", exponents=(1.5, 0.5), ratios=(0.1, 1.0, 10.0, math.inf),
                  fan_ratios=(1.0,), budget=4e7)


@dataclass(frozen=True, kw_only=True)
class AtlasPoint:
    """One Riemann problem of the atlas (module docstring)."""

    p: float
    ratio: float
    wave: str
    budget: float = FULL.budget
    #: Velocity of the bead on the step (between the last contact behind and the first
    #: ahead, ``at - 1``) as a fraction of the part behind's ``V``, ``0 <= step_bead <= 1``.
    step_bead: float = 1.0

    def data(self):
        """The :class:`continuum.whitham.RiemannData` of this point."""
        from continuum.whitham import riemann_data

        if not (self.ratio > 0):
            raise ValueError(f"`ratio` must be > 0 (or inf), got {self.ratio!r}")
        if self.wave not in ("dsw", "fan"):
            raise ValueError(f"`wave` must be 'dsw' or 'fan', got {self.wave!r}")
        d0, D = (1 / (1 + self.ratio), self.ratio / (1 + self.ratio)) if math.isfinite(
            self.ratio) else (0.0, 1.0)
        compressive = (self.wave == "dsw") == (self.p > 1)
        left, right = (D, 0.0) if compressive else (0.0, D)
        return riemann_data(self.p, d0, left, right)


def _default_dt(data) -> float:
    """The step ``simulate`` will take on this step's states (probed on a short chain)."""
    from lattice import Auto, Chain, Hertz, State, stability_bound

    chain = Chain(law=Hertz(p=data.p, delta0=data.delta0), sites=64, boundary="fixed")
    state = State.riemann(chain, data.left, data.right, at=32)
    integ = Auto().choose(chain)
    return integ.safety * stability_bound(chain, state, integ)


def _layout(point: AtlasPoint, data, preds, duration: float | None = None
            ) -> tuple[float, int, int]:
    """Duration, first contact ahead and sites of ``point``'s run (``duration`` given:
    that duration, not capped, on a chain long enough for it)."""
    fixed = None if duration is None else in_range("duration", duration, 0.0, math.inf,
                                                   lo_open=True)
    used = [e for e in preds.values() if e.valid]
    fast = [data.c_left, data.c_right] + [e.leading for e in used]
    slow = [0.0] + [e.trailing for e in used]
    s_max = 1.25 * max(s for s in fast if math.isfinite(s))
    s_min = min(s for s in slow if math.isfinite(s))
    if data.wave == "dsw":
        ref = preds["fit_longwave"]
        k = preds["fit_chain"].trailing_wavenumber
        k = k if math.isfinite(k) else 2.0
        width = max(ref.leading - ref.trailing, 0.05 * s_max)
        duration = OSCILLATIONS * 2 * math.pi / k / width
        duration = max(duration, MIN_TRAVEL / s_max)
    else:
        duration = FAN_BEADS / (data.c_right - data.c_left)
    # bead-steps = sites * duration / dt, sites ~ span * duration: cap at the budget
    span = s_max - min(s_min, 0.0) * 1.2
    if fixed is None:
        cap = math.sqrt(point.budget * _default_dt(data) / span)
        duration = min(duration, cap)
    else:
        duration = fixed
    at = int(math.ceil(max(-s_min, 0.0) * 1.2 * duration)) + 60
    sites = at + int(math.ceil(s_max * duration)) + 60
    return duration, at, sites


def point_setup(point: AtlasPoint, duration: float | None = None):
    """The run of ``point``: ``(data, preds, duration, at, chain, state)``, the Riemann
    data, every prediction, the duration (the atlas's, or ``duration`` if given: a
    longer or shorter run on a chain that fits it), the first contact ahead, the chain
    and its initial state (:meth:`lattice.State.riemann`, the bead on the step at
    ``point.step_bead`` times the part behind's velocity)."""
    from continuum.whitham import predict_all
    from lattice import Chain, Hertz, State

    step_bead = in_range("step_bead", point.step_bead, 0.0, 1.0, hi_open=False,
                         meaning=" (a fraction of the part behind's velocity)")
    data = point.data()
    preds = predict_all(data)
    duration, at, sites = _layout(point, data, preds, duration)
    chain = Chain(law=Hertz(p=data.p, delta0=data.delta0), sites=sites, boundary="fixed")
    state = State.riemann(chain, data.left, data.right, at=at)
    if step_bead != 1.0:
        v = state.v.copy()
        v[at - 1] *= step_bead
        state = replace(state, v=v)
    return data, preds, duration, at, chain, state


def run_point(point: AtlasPoint, duration: float | None = None,
              snapshots: int = SNAPSHOTS) -> list[dict]:
    """Run one point on the chain and tabulate it: one row per prediction and quantity,
    ``{"p", "ratio", "wave", "method", "quantity", "measured", "stderr", "spread",
    "last", "at_last", "predicted", "rel_error", "rel_error_last", "valid", "reliable"}``
    (:func:`measure_rows`), plus a ``"cost"`` row.  ``duration`` (default the atlas's)
    and ``snapshots`` (at least 3) change the run: :func:`point_setup`."""
    from lattice import simulate

    from ._checks import integer

    snapshots = integer("snapshots", snapshots, 3)
    data, preds, duration, at, chain, state = point_setup(point, duration)
    sites = chain.sites
    clock = time.perf_counter()
    run = simulate(chain, state, np.linspace(0.0, duration, snapshots))
    wall = time.perf_counter() - clock
    base = {"p": data.p, "ratio": point.ratio, "wave": data.wave}
    rows, extra = measure_rows(data, preds, run.t, run.n, run.strain, at - 0.5)
    rows = [{**base, **r} for r in rows]
    rows.append({**base, "method": "lattice", "quantity": "cost", "duration": duration,
                 "sites": sites, "steps": run.stats.steps, "seconds": wall, **extra})
    return rows


def _dsw_quantities(m) -> dict:
    """Quantity -> (value, stderr, spread, last, at_last) of a measured DSW
    (:class:`compare.edges.DSWEdges`): the speeds' fitted slopes (no last values), the
    lead amplitude's and trailing wavenumber's fitted asymptotes, values measured at the
    last time and fitted curves there."""
    amp, k = m.lead_amplitude_fit, m.trailing_wavenumber_fit
    none = (math.nan, math.nan)
    return {"leading": (m.leading.value, m.leading.stderr, m.leading.spread, *none),
            "trailing": (m.trailing.value, m.trailing.stderr, m.trailing.spread, *none),
            "lead_amplitude": (amp.asymptote, amp.stderr, amp.spread, amp.last,
                               amp.at_last),
            "trailing_wavenumber": (k.asymptote, k.stderr, k.spread, k.last, k.at_last)}


def measure_rows(data, preds: dict, t, n, strain, origin: float) -> tuple[list[dict], dict]:
    """Measure the wave of the Riemann problem ``data`` in the record ``(t, n, strain)``
    (the step at ``origin``) and set it beside every prediction of ``preds``: rows
    ``{"method", "quantity", "measured", "stderr", "spread", "last", "at_last",
    "predicted", "rel_error", "rel_error_last", "valid", "reliable"}`` (for a fitted
    asymptote, ``measured``; ``last`` is the value measured at the last time and
    ``at_last`` the fitted curve there; nan for a speed) and the extras (plateau, or the
    fan's last L1 distance)."""
    if data.wave == "dsw":
        m = measure_dsw(t, n, strain, data.left, data.right)
        measured = _dsw_quantities(m)
        extra = {"plateau": m.plateau, "plateau_expected": data.left}
    else:
        m = measure_fan(t, n, strain, data, origin)
        none = (math.nan, math.nan)
        measured = {"leading": (m.head.value, m.head.stderr, m.head.spread, *none),
                    "trailing": (m.tail.value, m.tail.stderr, m.tail.spread, *none)}
        preds = {"fan": _fan_levels(preds["fan"], m)}
        extra = {"l1_last": float(m.l1[-1])}
    scale = max(data.c_left, data.c_right)
    rows = []
    for q, (value, err, spread, last, at_last) in measured.items():
        reliable = _reliable(q, value, err, spread, scale)
        for name, pred in preds.items():
            target = getattr(pred, QUANTITIES[q])
            rows.append({"method": name, "quantity": q, "measured": value,
                         "stderr": err, "spread": spread, "last": last, "at_last": at_last,
                         "predicted": target, "rel_error": _rel(value, target),
                         "rel_error_last": _rel(last, target), "valid": bool(pred.valid),
                         "reliable": bool(reliable)})
    return rows, extra


#: Record rows a scene's edges are measured on at most (evenly picked).
SCENE_SNAPSHOTS = 81


def scene_edges(result) -> list[dict]:
    """The edges of a ``profile = "step"`` scene's wave measured on the chain's
    space-time record against every prediction (:func:`measure_rows`); empty unless the
    scene's ``[outputs] edges`` asks for them and the record exists."""
    from continuum.whitham import predict_all, riemann_data

    from .bridge import step_contact

    scene, run = result.scene, result.lattice
    out = getattr(scene, "outputs", None) or {}
    if (not out.get("edges") or scene.initial.get("profile") != "step" or run is None
            or run.record_t is None or run.record_t.size < 3):
        return []
    data = riemann_data(scene.p, scene.delta0, scene.initial["a"], scene.initial["right"])
    pick = np.unique(np.linspace(0, run.record_t.size - 1, SCENE_SNAPSHOTS).round()
                     .astype(int))
    at = step_contact(result.plan.center, scene.eps, len(run.n))
    rows, _ = measure_rows(data, predict_all(data), run.record_t[pick], run.n,
                           run.record_strain[pick], at - 0.5)
    return [{"wave": data.wave, **r} for r in rows if math.isfinite(r["predicted"])]


def continuum_points(plan: AtlasPlan) -> list[AtlasPoint]:
    """The plan's dispersive shocks the continuum models are run at: finite jumps from
    :data:`CONTINUUM_MIN_RATIO` up (the sonic vacuum ``d0 = 0`` has no long-wave
    dispersion ahead)."""
    return [pt for pt in plan.points() if pt.wave == "dsw" and math.isfinite(pt.ratio)
            and pt.ratio >= CONTINUUM_MIN_RATIO]


def _model_theory(method: str) -> tuple[str, str]:
    """The prediction of ``method``'s model and the wave it measures (``"dsw"`` for a
    dispersive model, ``"shock"`` for an inviscid one)."""
    from continuum.models import MODELS
    from continuum.solve import SOLVERS

    model = MODELS[SOLVERS[method].model]
    return model.theory, "dsw" if model.dispersive else "shock"


def run_continuum_point(point: AtlasPoint, model: str) -> list[dict]:
    """Solve the continuum ``model`` (a key of :data:`CONTINUUM`) on ``point``'s Riemann
    data and measure its wave as the chain's: one row per quantity, ``{"p", "ratio",
    "wave", "model", "quantity", "measured", "stderr", "spread", "last", "at_last",
    "theory", "predicted", "rel_theory", "duration", "dx", "cells", "steps",
    "seconds"}`` (as :func:`measure_rows`'s).

    Same units as the chain (``eps = 1``: ``X`` counts sites), the same step position
    and domain as :func:`run_point`; the grid resolves the predicted trailing wavelength
    by :data:`CELLS_PER_WAVELENGTH` cells, and the duration is the chain's unless the
    run's cell-steps would exceed :data:`CONTINUUM_BUDGET`."""
    from continuum import Flux
    from continuum.fv import Grid
    from continuum.profiles import Step
    from continuum.solve import get_solver
    from continuum.whitham import predict_all

    if model not in CONTINUUM:
        raise ValueError(f"`model` must be one of {tuple(CONTINUUM)}, got {model!r}")
    if point.wave != "dsw" or not math.isfinite(point.ratio):
        raise ValueError(f"the continuum models run on finite dispersive-shock points; got "
                         f"wave={point.wave!r}, ratio={point.ratio!r}")
    method, options = CONTINUUM[model]
    theory, kind = _model_theory(method)
    data = point.data()
    preds = predict_all(data)
    duration, at, sites = _layout(point, data, preds)
    k = preds["fit_chain"].trailing_wavenumber
    dx = min(CONTINUUM_DX, 2 * math.pi / k / CELLS_PER_WAVELENGTH) if math.isfinite(
        k) and k > 0 else CONTINUUM_DX
    solver = get_solver(method, **options)
    # cell-steps ~ (sites / dx) * duration / (cfl dx / c_max), c_max (an estimate of the
    # solver's speed bound) twice the larger sound speed: both grow with the duration
    c_max = 2 * max(data.c_left, data.c_right)
    span = (sites - at) / duration
    cap = math.sqrt(CONTINUUM_BUDGET * solver.cfl * dx * dx / (c_max * (span + 1e-300)))
    if cap < duration:
        duration = cap
        sites = at + int(math.ceil(span * duration)) + 60
    cells = int(round(sites / dx))
    grid = Grid(x_min=0.0, x_max=cells * dx, cells=cells)
    times = np.linspace(0.0, duration, SNAPSHOTS)
    field = solver.run(Flux(p=data.p, delta0=data.delta0),
                       Step(left=data.left, right=data.right, at=at - 0.5), grid, times)
    base = {"p": data.p, "ratio": point.ratio, "wave": data.wave, "model": model,
            "theory": theory, "duration": duration, "dx": dx, "cells": cells,
            "steps": field.stats.steps, "seconds": field.stats.wall_seconds}
    pred = preds[theory]
    if kind == "dsw":
        measured = _dsw_quantities(measure_dsw(field.t, field.x, field.strain, data.left,
                                               data.right))
    else:
        f = measure_front(field.t, field.x, field.strain, data.left, data.right)
        measured = {"leading": (f.value, f.stderr, f.spread, math.nan, math.nan)}
    rows = []
    scale = max(data.c_left, data.c_right)
    for q, (value, err, spread, last, at_last) in measured.items():
        target = getattr(pred, QUANTITIES[q])
        rel = _rel(value, target)
        rows.append({**base, "quantity": q, "measured": value, "stderr": err,
                     "spread": spread, "last": last, "at_last": at_last, "predicted": target,
                     "rel_theory": rel, "reliable": _reliable(q, value, err, spread, scale)})
    return rows


def _run_continuum(job):
    return run_continuum_point(*job)


def _reliable(quantity: str, value: float, err: float, spread: float, scale: float) -> bool:
    """False for a speed whose fit scatters (standard error plus window spread) by more
    than :data:`UNRELIABLE` of the sound speed ``scale``, or a fitted asymptote (lead
    amplitude, trailing wavenumber) by more than :data:`UNRELIABLE` of its own value:
    kept in the rows but flagged, and the summary does not count it."""
    noise = (0.0 if math.isnan(err) else err) + (0.0 if math.isnan(spread) else spread)
    if quantity in ASYMPTOTIC:
        scale = abs(value)
    return math.isfinite(value) and noise <= UNRELIABLE * scale


def _fan_levels(pred, m):
    """The fan prediction at the measured crossing levels (see :mod:`compare.edges`)."""
    from continuum.whitham import EdgePrediction

    return EdgePrediction(method=pred.method, leading=m.head_exact, trailing=m.tail_exact)


def _rows_of(func, jobs: list, workers: int) -> list[dict]:
    """``func`` on every job (on ``workers`` processes), its rows concatenated."""
    if workers > 1:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            chunks = list(pool.map(func, jobs))
    else:
        chunks = [func(job) for job in jobs]
    return [row for chunk in chunks for row in chunk]


def atlas(plan: AtlasPlan = QUICK, workers: int = 1) -> list[dict]:
    """Run every point of ``plan`` (on ``workers`` processes) and return all rows."""
    return _rows_of(run_point, plan.points(), workers)


def continuum_rows(plan: AtlasPlan = QUICK, workers: int = 1) -> list[dict]:
    """Every :data:`CONTINUUM` model on every point of :func:`continuum_points`
    (on ``workers`` processes): all their rows."""
    jobs = [(pt, model) for pt in continuum_points(plan) for model in CONTINUUM]
    return _rows_of(_run_continuum, jobs, workers)


def _rel(value: float, reference: float) -> float:
    """``value / reference - 1``, NaN where the reference is not a finite non-zero."""
    return value / reference - 1 if math.isfinite(reference) and reference != 0 else math.nan


def _point_key(r: dict) -> tuple:
    return r["p"], r["ratio"], r["wave"], r["quantity"]


def with_lattice(rows: list[dict], cont: list[dict]) -> list[dict]:
    """The continuum rows with the chain's measured value of the same point and quantity
    (``"lattice"``, ``"lattice_reliable"``) and ``"rel_lattice"`` = model / lattice - 1."""
    chain = {}
    for x in rows:  # the first row of a point and quantity, as a scan would find it
        chain.setdefault(_point_key(x), (x["measured"], x.get("reliable", True)))
    out = []
    for r in cont:
        lat, ok = chain.get(_point_key(r), (math.nan, True))
        out.append({**r, "lattice": lat, "lattice_reliable": ok,
                    "rel_lattice": _rel(r["measured"], lat)})
    return out


def continuum_lines(cont: list[dict]) -> list[str]:
    """Markdown lines: the continuum models' measured waves against their own theory and
    the chain."""
    lines = ["## Numerical waves of the continuum models", "",
             "The regularized long-wave model (`longwave_pypde`, `form = \"regularized\"`) "
             "and the inviscid p-system (`psystem_fv`) solved on the same Riemann data and "
             "measured like the chain (the p-system has a shock, not a DSW: its one edge "
             "is the shock speed, the half-jump crossing). `theory` is that model's own "
             "prediction; errors in %; `?`: unreliable fit, as for the chain.", "",
             "| p | D/d0 | model | quantity | model | ± | theory | predicted | vs theory "
             "| lattice | vs lattice | dx | duration | seconds |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]

    def pct(x):
        return "-" if not math.isfinite(x) else f"{100 * x:+.2f}"

    for r in sorted(cont, key=lambda r: (r["p"], r["ratio"], r["model"])):
        lines.append(
            f"| {r['p']:g} | {_fmt(r['ratio'])} | {r['model']} | {r['quantity']} | "
            f"{_fmt(r['measured'], 5)} | {_fmt(r['stderr'], 2)} | {r['theory']} | "
            f"{_fmt(r['predicted'], 5)} | {pct(r['rel_theory'])} | "
            f"{_fmt(r.get('lattice', math.nan), 5)}"
            f"{'' if r.get('lattice_reliable', True) else ' ?'} | "
            f"{pct(r.get('rel_lattice', math.nan))} | "
            f"{_fmt(r['dx'], 3)} | {_fmt(r['duration'])} | {_fmt(r['seconds'], 3)} |")
    return lines + [""]


def summary_rows(rows: list[dict], tolerance: float = TOLERANCE) -> list[dict]:
    """Per exponent, wave, method and quantity: the largest ratio up to which every point
    (from the weakest up) is reliably measured and within ``tolerance``, and the worst
    error there."""
    keys = sorted({(r["p"], r["wave"], r["method"], r["quantity"]) for r in rows
                   if r["quantity"] != "cost"})
    out = []
    for p, wave, method, q in keys:
        pts = sorted((r for r in rows if (r["p"], r["wave"], r["method"], r["quantity"])
                      == (p, wave, method, q)), key=lambda r: r["ratio"])
        holds, worst = None, 0.0
        for r in pts:
            e = r["rel_error"]
            if not (math.isfinite(e) and abs(e) <= tolerance and r.get("reliable", True)):
                break
            holds, worst = r["ratio"], max(worst, abs(e))
        if all(not math.isfinite(r["rel_error"]) for r in pts):
            continue
        out.append({"p": p, "wave": wave, "method": method, "quantity": q,
                    "within_to_ratio": holds, "worst_error_there": worst if holds else None})
    return out


def gap_rows(rows: list[dict], methods=GAP_METHODS, quantity: str = "lead_amplitude"
             ) -> list[dict]:
    """Each theory's gap to the lattice's ``quantity`` split into sampling, run time and
    theory: per point and method, ``{"p", "ratio", "wave", "method", "last", "at_last",
    "asymptote", "stderr", "spread", "predicted", "gap_last", "gap_at_last",
    "gap_asymptote", "sampling", "run_time", "valid"}``.

    ``gap_last`` is the relative error of the value measured at the last time (one
    snapshot), ``gap_at_last`` that of the fitted curve at that time (the sampling error
    of one snapshot taken out), ``gap_asymptote`` that of the fitted asymptote (what
    remains when the run is extrapolated to ``t = inf``: the theory's own error, within
    the fit's ``(stderr + spread) / predicted``); ``sampling = gap_last - gap_at_last``
    and ``run_time = gap_at_last - gap_asymptote``."""
    out = []
    for r in rows:
        if r["quantity"] != quantity or r["method"] not in methods:
            continue
        pred = r["predicted"]
        last, at_last, asym = r.get("last", math.nan), r.get("at_last", math.nan), r["measured"]
        gl, gt, ga = _rel(last, pred), _rel(at_last, pred), _rel(asym, pred)
        out.append({"p": r["p"], "ratio": r["ratio"], "wave": r["wave"],
                    "method": r["method"], "last": last, "at_last": at_last,
                    "asymptote": asym, "stderr": r["stderr"], "spread": r["spread"],
                    "predicted": pred, "gap_last": gl, "gap_at_last": gt,
                    "gap_asymptote": ga, "sampling": gl - gt, "run_time": gt - ga,
                    "valid": r["valid"]})
    return sorted(out, key=lambda g: (g["p"], g["wave"], g["method"], g["ratio"]))


def gap_lines(gaps: list[dict]) -> list[str]:
    """Markdown lines of :func:`gap_rows`: errors in %, a parenthesised one outside the
    theory's stated range."""
    lines = ["| p | wave | D/d0 | method | predicted | last | fitted at last | asymptote | "
             "± | spread | gap of last (%) | sampling (%) | run time (%) | theory: gap of "
             "asymptote (%) |", "|---" * 14 + "|"]

    def pct(x, valid=True):
        txt = "-" if not math.isfinite(x) else f"{100 * x:+.2f}"
        return txt if valid or txt == "-" else f"({txt})"

    for g in gaps:
        lines.append(f"| {g['p']:g} | {g['wave']} | {_fmt(g['ratio'])} | {g['method']} | "
                     f"{_fmt(g['predicted'], 5)} | {_fmt(g['last'], 5)} | "
                     f"{_fmt(g['at_last'], 5)} | {_fmt(g['asymptote'], 5)} | "
                     f"{_fmt(g['stderr'], 2)} | {_fmt(g['spread'], 2)} | "
                     f"{pct(g['gap_last'], g['valid'])} | {pct(g['sampling'])} | "
                     f"{pct(g['run_time'])} | {pct(g['gap_asymptote'], g['valid'])} |")
    return lines + [""]


def step_start_rows(points, starts=STEP_STARTS) -> list[dict]:
    """The lead amplitude and trailing wavenumber of each DSW point run with the bead on
    the step started at each fraction of ``V`` in ``starts``: rows ``{"p", "ratio",
    "step_bead", "quantity", "last", "asymptote", "stderr", "spread", "lead_speed"}``."""
    out = []
    for pt in points:
        if pt.wave != "dsw":
            raise ValueError(f"`points` must be dispersive shocks (wave='dsw'), got "
                             f"wave={pt.wave!r}")
        for f in starts:
            rows = run_point(replace(pt, step_bead=f))
            lead = next(r["measured"] for r in rows if r["quantity"] == "leading")
            for q in ASYMPTOTIC:
                r = next(r for r in rows if r["quantity"] == q)
                out.append({"p": pt.p, "ratio": pt.ratio, "step_bead": f, "quantity": q,
                            "last": r["last"], "asymptote": r["measured"],
                            "stderr": r["stderr"], "spread": r["spread"],
                            "lead_speed": lead})
    return out


def step_start_lines(rows: list[dict]) -> list[str]:
    """Markdown lines of :func:`step_start_rows`, with each value's deviation from the
    mean over the starts of the same point (in %)."""
    lines = ["| p | D/d0 | quantity | bead on the step | last | vs mean (%) | asymptote "
             "| ± | spread | vs mean (%) |", "|---" * 10 + "|"]
    for r in rows:
        same = [x for x in rows if (x["p"], x["ratio"], x["quantity"])
                == (r["p"], r["ratio"], r["quantity"])]
        mean_last = float(np.mean([x["last"] for x in same]))
        mean_asym = float(np.mean([x["asymptote"] for x in same]))
        start = {1.0: "V", 0.5: "V/2", 0.0: "0"}.get(r["step_bead"], f"{r['step_bead']:g} V")
        lines.append(f"| {r['p']:g} | {_fmt(r['ratio'])} | {r['quantity']} | {start} | "
                     f"{_fmt(r['last'], 5)} | {100 * _rel(r['last'], mean_last):+.2f} | "
                     f"{_fmt(r['asymptote'], 5)} | {_fmt(r['stderr'], 2)} | "
                     f"{_fmt(r['spread'], 2)} | "
                     f"{100 * _rel(r['asymptote'], mean_asym):+.2f} |")
    return lines + [""]


def _fmt(x, digits=4) -> str:
    if x is None:
        return "-"
    if isinstance(x, float):
        if math.isnan(x):
            return "-"
        if math.isinf(x):
            return "inf"
        return f"{x:.{digits}g}"
    return str(x)


def compact_tables(rows: list[dict], exponents) -> list[str]:
    """Markdown lines: per exponent, wave and quantity, one row per ``D/d0`` with the
    lattice's value (its fit's standard error and window spread) and every method's
    relative error (in %; parenthesised where the method is outside its range)."""
    lines: list[str] = []
    for p in exponents:
        for wave in ("dsw", "fan"):
            for q in QUANTITIES:
                sel = [r for r in rows if r["p"] == p and r["wave"] == wave
                       and r["quantity"] == q]
                methods = [m for m in dict.fromkeys(r["method"] for r in sel)
                           if any(math.isfinite(r["rel_error"]) for r in sel
                                  if r["method"] == m)]
                if not methods:
                    continue
                asym = q in ASYMPTOTIC
                head = ("| D/d0 | lattice (t -> inf) | ± | spread | last | " if asym
                        else "| D/d0 | lattice | ± | spread | ")
                lines += [f"p = {p:g}, {wave}, {q.replace('_', ' ')}: lattice value and "
                          "each method's error (%; `?`: unreliable fit"
                          + ("; the lattice's value fitted to t -> inf, `last` at the last "
                             "time" if asym else "") + ")", "",
                          head + " | ".join(methods) + " |",
                          "|---" * (4 + asym + len(methods)) + "|"]
                for ratio in sorted({r["ratio"] for r in sel}):
                    by = {r["method"]: r for r in sel if r["ratio"] == ratio}
                    first = next(iter(by.values()))
                    cells = []
                    for m in methods:
                        r = by.get(m)
                        if r is None or not math.isfinite(r["rel_error"]):
                            cells.append("-")
                            continue
                        txt = f"{100 * r['rel_error']:+.2f}"
                        cells.append(txt if r["valid"] else f"({txt})")
                    mark = "" if first.get("reliable", True) else " ?"
                    last = f"{_fmt(first.get('last', math.nan), 5)} | " if asym else ""
                    lines.append(f"| {_fmt(ratio)} | {_fmt(first['measured'], 5)}{mark} | "
                                 f"{_fmt(first['stderr'], 2)} | {_fmt(first['spread'], 2)} | "
                                 + last + " | ".join(cells) + " |")
                lines.append("")
    return lines


def _markdown(rows: list[dict], plan: AtlasPlan, seconds: float) -> str:
    lines = [f"# Riemann atlas ({plan.name})", "",
             "Lattice edges against every prediction; `rel` is measured / predicted - 1; "
             "`±` is the fit's standard error, `spread` the range over the fit windows. "
             "`valid` = no marks a theory used outside its stated range. Strains: the "
             "step between compressions d0 and d0 + D = 1. The lead amplitude and the "
             "trailing wavenumber are fitted to t -> inf by a + c/t over the edge speeds' "
             "window (`last`: the value at the last time).", ""]
    lines += ["## Summary tables", "", *compact_tables(rows, plan.exponents),
              "## Every row", ""]
    for p in plan.exponents:
        for wave in ("dsw", "fan"):
            sel = [r for r in rows if r["p"] == p and r["wave"] == wave
                   and r["quantity"] != "cost"]
            if not sel:
                continue
            lines += [f"## p = {p}, {wave}", "",
                      "| D/d0 | quantity | lattice | ± | spread | last | method | predicted "
                      "| rel | rel of last | valid |", "|---" * 11 + "|"]
            for r in sorted(sel, key=lambda r: (r["ratio"], r["quantity"], r["method"])):
                lines.append(
                    f"| {_fmt(r['ratio'])} | {r['quantity']} | {_fmt(r['measured'], 5)} | "
                    f"{_fmt(r['stderr'], 2)} | {_fmt(r['spread'], 2)} | "
                    f"{_fmt(r.get('last', math.nan), 5)} | {r['method']} | "
                    f"{_fmt(r['predicted'], 5)} | {_fmt(r['rel_error'], 3)} | "
                    f"{_fmt(r.get('rel_error_last', math.nan), 3)} | "
                    f"{'yes' if r['valid'] else 'no'} |")
            lines.append("")
    lines += [f"## Where each theory stays within {TOLERANCE:.0%}", "",
              "| p | wave | method | quantity | holds up to D/d0 | worst there |",
              "|---|---|---|---|---|---|"]
    for s in summary_rows(rows):
        lines.append(f"| {s['p']} | {s['wave']} | {s['method']} | {s['quantity']} | "
                     f"{_fmt(s['within_to_ratio'])} | {_fmt(s['worst_error_there'], 3)} |")
    gaps = gap_rows(rows)
    if gaps:
        lines += ["", "## The lead amplitude's gap to KdV and Toda: run time and theory", "",
                  "`gap of last`: the value measured at the last time (one snapshot) "
                  "against the theory; `sampling`: its part from reading the peak off "
                  "samples at that snapshot (the measured value less the fitted curve "
                  "there); `run time`: the part the finite run makes (the fitted curve "
                  "at the last time less the asymptote); what remains, the asymptote's "
                  "gap, is the theory's own error (within (`±` + `spread`) / predicted)."
                  "", "", *gap_lines(gaps)]
    cost = [r for r in rows if r["quantity"] == "cost"]
    lines += ["", "## Cost", "", "| p | wave | D/d0 | duration | sites | steps | seconds |",
              "|---|---|---|---|---|---|---|"]
    for r in cost:
        lines.append(f"| {r['p']} | {r['wave']} | {_fmt(r['ratio'])} | "
                     f"{_fmt(r['duration'])} | {r['sites']} | {r['steps']} | "
                     f"{_fmt(r['seconds'], 3)} |")
    lines += ["", f"Total wall time {seconds:.1f} s.", ""]
    return "\n".join(lines)


def _csv(rows: list[dict]) -> str:
    fields = ["p", "wave", "ratio", "quantity", "method", "measured", "stderr", "spread",
              "last", "at_last", "predicted", "rel_error", "rel_error_last", "valid",
              "reliable"]
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=fields, extrasaction="ignore")
    w.writeheader()
    for r in rows:
        if r["quantity"] != "cost":
            w.writerow(r)
    return buf.getvalue()


def write_atlas(out, quick: bool = True, workers: int = 1, continuum: bool = False) -> list:
    """Run the quick (or full) atlas and write ``atlas.md``, ``atlas.csv``,
    ``atlas.json`` and ``figures/atlas_p<p>_<wave>.png`` into ``out`` (atomically);
    with ``continuum``, also the continuum models' numerical waves
    (:func:`continuum_rows`: a section of ``atlas.md`` and ``"continuum"`` in
    ``atlas.json``)."""
    from ._io import check_folder

    check_folder(out, "atlas")  # refused before anything is run
    plan = QUICK if quick else FULL
    clock = time.perf_counter()
    rows = atlas(plan, workers=workers)
    cont = with_lattice(rows, continuum_rows(plan, workers=workers)) if continuum else []
    seconds = time.perf_counter() - clock
    md = _markdown(rows, plan, seconds)
    if cont:
        md = md.replace("## Cost\n", "\n".join(continuum_lines(cont)) + "\n## Cost\n", 1)
    record = {"plan": plan.name, "seconds": seconds, "rows": plain(rows),
              "summary": plain(summary_rows(rows)), "gaps": plain(gap_rows(rows))}
    if cont:
        record["continuum"] = plain(cont)
    files = {"atlas.md": md, "atlas.csv": _csv(rows),
             "atlas.json": json.dumps(record, indent=1)}
    for p in plan.exponents:
        for wave in ("dsw", "fan"):
            if any(r["p"] == p and r["wave"] == wave for r in rows):
                fig = figures.atlas_figure(rows, p, wave)
                files[f"figures/atlas_p{p:g}_{wave}.png"] = figures.png_bytes(fig, dpi=90)
    return write_folder(out, files, last=["atlas.json"], kind="atlas")
