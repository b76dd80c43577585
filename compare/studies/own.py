r"""Each method converged against its own model, the distance between models apart.

A continuum method solves a model (:data:`continuum.models.MODELS`): the Burgers
reduction, the p-system or the dispersive long-wave model. A refinement series measures
the *method's* error, so it is measured against the reference of the method's own model:

* **exact**: the Burgers methods against the exact Burgers solution of the case
  (characteristics before ``T_s``, Lax-Oleinik after); a model whose solution from
  simple-wave data is the Burgers one before breaking (``simple_wave_exact``: the
  p-system) against the same exact solution up to ``T_s``;
* **own finest level** otherwise (the p-system past the shock, the long-wave model at
  every time): the method itself on a grid :data:`REFINEMENTS` refinements beyond the
  series' finest (4 times finer), averaged onto each coarser grid (the grids nest:
  ratios of 2 on one domain), so that the reference's own error is about ``4^-q`` of
  the finest level's (``q`` the order). Where that run fails, the finest level of the
  series that ran is the reference, and the levels below it are scored.

The **model discrepancy** is the distance, in the study's norms, between the method's
own reference and the exact Burgers solution on the same grid: ``0`` where they are the
same solution, the gap between two models otherwise (it includes the reference level's
own discretization error, far smaller). It is a column of its own, never an error of the
method.

A method that says it is ill-posed on a grid (a ``ValueError`` naming ill-posedness, as
``longwave_pypde``'s Boussinesq forms do below ``dx = eps / sqrt(3)``) ends its ladder
there: the finer levels are not run and their records say why in words. By default a
study runs such a model in a form that is well-posed on every grid
(:data:`WELL_POSED`); a form given in ``options`` is honoured.

**Expected orders**: before the shock, the declared order within
:data:`ORDER_TOLERANCE`; past it, a model with a shock (not dispersive) converges at
most at first order (the captured jump), checked as ``fitted <= 1 + noise`` with the
noise twice the fit's standard error (at least :data:`NOISE_FLOOR`); a dispersive model
has no shock (its solution stays smooth), so its declared order is expected at every
time.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from . import _run
from ._run import METRICS, relative_errors

__all__ = ["NOISE_FLOOR", "ORDER_TOLERANCE", "REFINEMENTS", "WELL_POSED", "expectation",
           "judge", "model_series", "reference_kind", "study_options"]

#: How far from its declared order a fitted order may be where the solution is smooth.
ORDER_TOLERANCE = 0.3
#: Refinements (ratio 2) from a series' finest level to its own-finest-level reference.
REFINEMENTS = 2
#: The least noise allowed above first order past a shock (the fit's 2 sigma otherwise).
NOISE_FLOOR = 0.1
#: Model -> options that select, for its methods, a form well-posed on every grid (a
#: refinement study uses them unless its ``options`` say otherwise): the long-wave
#: model's regularized (Pade) stress, whose dispersion relation is bounded.
WELL_POSED = {"long_wave": {"form": "regularized"}}


def study_options(cls, case, given: dict) -> dict:
    """The options a study runs ``cls`` with on ``case``: the well-posed form of its
    model (:data:`WELL_POSED`, where ``cls`` has that option), the case's ``eps`` where
    the method takes it, then ``given`` on top."""
    fields = {f.name for f in dataclasses.fields(cls)}
    opts = {k: v for k, v in WELL_POSED.get(cls.model, {}).items() if k in fields}
    if "eps" in cls.takes and "eps" in fields:
        opts["eps"] = case.eps
    return opts | dict(given)


def _before(case) -> bool:
    from .cases import exact_references

    return case.reference == exact_references()["before"]


def reference_kind(case, cls, opts: dict) -> str:
    """``"exact"`` or ``"own finest level"`` (module docstring)."""
    from continuum.models import MODELS

    model = MODELS[cls.model]
    if cls.model == "burgers":
        return "exact"
    simple = opts.get("initial_velocity", "simple_wave") == "simple_wave"
    if _before(case) and model.simple_wave_exact and simple:
        return "exact"
    return "own finest level"


def expectation(case, cls) -> dict:
    """What the fitted order of ``cls`` on ``case`` should be: ``{"kind", "text"}`` with
    ``kind`` ``"declared"`` (within :data:`ORDER_TOLERANCE`) or ``"first order at most"``."""
    from continuum.models import MODELS

    if _before(case) or MODELS[cls.model].dispersive:
        why = ("before the shock" if _before(case)
               else "its dispersive model has no shock")
        return {"kind": "declared",
                "text": f"{cls.order:g} +- {ORDER_TOLERANCE:g} ({why})"}
    return {"kind": "first order at most",
            "text": "<= 1 + noise (the captured shock of its model)"}


def judge(order, expected: dict) -> dict:
    """``{"ok": bool or None, "words": str}``: the fitted order against ``expected``
    (``None`` when no order could be fitted)."""
    q = order.fitted
    if not math.isfinite(q):
        return {"ok": None, "words": "no order: fewer than two errors above the floor"}
    if expected["kind"] == "declared":
        if not math.isfinite(order.declared):
            return {"ok": None, "words": "exact method: no order to meet"}
        ok = abs(q - order.declared) <= ORDER_TOLERANCE
        return {"ok": ok, "words": (f"{q:.2f} is within {ORDER_TOLERANCE:g} of "
                                    f"{order.declared:g}") if ok else
                (f"{q:.2f} is {abs(q - order.declared):.2f} from {order.declared:g}, "
                 f"beyond {ORDER_TOLERANCE:g}")}
    noise = max(2.0 * order.stderr, NOISE_FLOOR) if math.isfinite(order.stderr) \
        else NOISE_FLOOR
    ok = q <= 1.0 + noise
    return {"ok": ok, "words": (f"{q:.2f} <= 1 + {noise:.2f} (noise: 2 standard errors "
                                f"of the fit, at least {NOISE_FLOOR:g})" if ok else
                                f"{q:.2f} > 1 + {noise:.2f}: faster than a shock allows")}


def _ill_posed(exc) -> bool:
    return isinstance(exc, ValueError) and "ill-posed" in str(exc)


def _reason(exc) -> str:
    return f"{type(exc).__name__}: {str(exc).splitlines()[0][:200]}"


def _restrict(fine: np.ndarray, cells: int) -> np.ndarray:
    """Cell averages of ``fine`` on the nested grid of ``cells`` cells."""
    return fine.reshape(cells, fine.size // cells).mean(axis=1)


def _ladder(run, ladder: list[int], repeats: int, method: str) -> dict:
    """Run ``ladder`` (cells, coarsest first) until a level is refused as ill-posed:
    ``{"sols", "status", "seconds", "steps", "stop"}``, one entry per level."""
    failures = _run.failures()
    out = {"sols": [], "status": [], "seconds": [], "steps": [], "stop": None}
    for c in ladder:
        y, status, best, steps = None, f"not run: {out['stop']}", math.nan, 0
        if out["stop"] is None:
            try:
                best = math.inf
                for _ in range(repeats):
                    y, sec, steps = run(c)
                    best = min(best, sec)
                y, status = np.asarray(y, dtype=float), "ok"
            except failures as exc:
                y, status, best, steps = None, _reason(exc), math.nan, 0
                if _ill_posed(exc):
                    out["stop"] = (f"the ladder stops at {c} cells, where {method} is "
                                   f"ill-posed ({str(exc).splitlines()[0]})")
        out["sols"].append(y)
        out["status"].append(status)
        out["seconds"].append(best)
        out["steps"].append(int(steps))
    return out


def _own_reference(case, method: str, sols: list, ladder: list[int], levels: int):
    """The own-finest-level references of the ``levels`` series grids (None where a
    level is the reference or finer), the reference's index and the series' info."""
    from continuum import solve

    ok = [k for k, y in enumerate(sols) if y is not None]
    note = f"its own reference against {case.reference} (the exact Burgers solution)"
    if not ok:
        return [None] * levels, None, {
            "reference": f"{method}: no level ran", "discrepancy_note": note,
            "discrepancy": dict.fromkeys(METRICS, math.nan)}
    last = ok[-1]
    fine = sols[last]
    exact = solve(case.flux, case.profile, case.grid(ladder[last]), [case.time],
                  method=case.reference).strain[-1]
    refs = [_restrict(fine, ladder[k]) if k < last else None for k in range(levels)]
    return refs, last, {
        "reference": f"{method} at {ladder[last]} cells (its own finest level)",
        "discrepancy": relative_errors(fine, exact), "discrepancy_note": note}


def model_series(case, method: str, *, levels: int, repeats: int, warmup: bool, c0: int,
                 options: dict, burgers: list, metric: str) -> tuple[list[dict], dict]:
    """The records of one continuum method on ``case`` against its own model's
    reference, and the series' information (model, reference, discrepancy, stop).

    ``burgers`` holds the exact Burgers solution on each level's grid (coarsest first).
    """
    from continuum.solve import SOLVERS

    cls = SOLVERS[method]
    opts = study_options(cls, case, options.get(method, {}))
    kind = reference_kind(case, cls, opts)
    cells = [c0 * 2**k for k in range(levels)]
    ladder = cells + ([c0 * 2**(levels - 1 + REFINEMENTS)] if kind != "exact" else [])
    run = _run.continuum_runner(case, method, opts)
    if warmup:  # compile and fill caches off the record
        try:
            run(cells[0])
        except _run.failures():
            pass
    done = _ladder(run, ladder, repeats, method)
    info = {"model": cls.model, "reference_kind": kind, "stopped": done["stop"],
            "options": opts}
    if kind == "exact":
        refs, last = list(burgers), None
        info |= {"reference": case.reference,
                 "discrepancy": dict.fromkeys(METRICS, 0.0),
                 "discrepancy_note": "same model" if cls.model == "burgers" else
                 f"its exact solution up to T_s is the Burgers one ({case.reference})"}
    else:
        refs, last, about = _own_reference(case, method, done["sols"], ladder, levels)
        info |= about
    records = []
    for k, c in enumerate(cells):
        y = done["sols"][k]
        rec = {"case": case.name, "family": "continuum", "method": method,
               "resolution_kind": "cells", "resolution": c,
               "h": (case.x_max - case.x_min) / c, "time": case.time,
               "reference": info["reference"], "reference_kind": kind,
               "model": cls.model, "declared_order": cls.order,
               "model_discrepancy": info["discrepancy"][metric],
               "seconds": done["seconds"][k], "steps": done["steps"][k],
               "status": done["status"][k]}
        if y is not None and refs[k] is not None:
            rec |= relative_errors(y, refs[k])
        else:
            rec |= dict.fromkeys(METRICS, math.nan)
            if y is not None and k == last:
                rec["status"] = "ok (the reference level: no error of its own)"
        records.append(rec)
    return records, info
