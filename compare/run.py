"""Run a scene: plan it (the only reading of the scene), then execute the plan.

``run(scene) -> SceneResult``; ``SceneResult.write(dir)`` writes the report.
:func:`execute` reads only the :class:`~compare.plan.Plan`: the lattice runs (one per
sub-bead phase), the continuum methods (one field per phase), alignment, scores (median
and [min, max] over the phases) and shock times.
"""

from __future__ import annotations

import dataclasses
import math
import os
import time as _time
from types import SimpleNamespace

import numpy as np

from ._io import versions
from .detect import ShockTimes
from .plan import Plan, plan
from .result import SceneResult
from .scene import Scene

__all__ = ["ENERGY_TOLERANCE", "ShockWatch", "energy_caveats", "execute", "robust_records",
           "run"]

#: Keys a robust score record adds to a pointwise one (docs/scores.md).
SPREAD_KEYS = ("min", "max", "phases")
#: A lattice run whose relative energy error (``stats.energy_error``) exceeds this is a
#: caveat of the report: an energy error e moves an amplitude by about e / (p + 1)
#: (H ~ a^(p+1) for a Hertz pulse), so 1e-3 keeps the chain's own error below 1e-3 of
#: the amplitude, under the 1e-2 level at which the scores are read (docs/lattice.md).
ENERGY_TOLERANCE = 1e-3


def _one_phase(record: dict) -> dict:
    """``record`` as a robust record of one phase: its value is its own range."""
    return {**record, **dict(zip(SPREAD_KEYS, (record["value"], record["value"], 1),
                                 strict=True))}


class ShockWatch:
    """A ``stop`` event for :func:`lattice.simulate`: true once every detector tripped."""

    def __init__(self, detectors: dict, interval: float):
        self.detectors, self.interval = detectors, interval
        self.first = {name: math.nan for name in detectors}

    def __call__(self, t, strain) -> bool:
        for name, det in self.detectors.items():
            if math.isnan(self.first[name]) and det(t, strain):
                self.first[name] = t
        return not any(math.isnan(v) for v in self.first.values())


def _detectors(names: tuple, resolution: float) -> dict:
    from .detect import get_detector

    theta = {"theta": 0.1}
    return {name: get_detector(name, interval=resolution, **(theta if name == "hump" else {}))
            for name in names}


def _snapshots(result, times) -> object:
    keep = np.isin(result.t, times)
    return dataclasses.replace(result, t=result.t[keep], strain=result.strain[keep],
                               velocity=result.velocity[keep], energy=result.energy[keep])


def _lattice(pl: Plan, timings: dict):
    """The phase-0 run (snapshots, record, detectors) and the other phases' runs."""
    from lattice import simulate

    job = pl.lattice_job
    detectors = _detectors(job.detectors, job.record) if job.detectors else {}
    stop = ShockWatch(detectors, job.record) if job.stop_at_shock else None
    start = _time.perf_counter()
    result = simulate(job.chain, job.states[0], list(job.times), integrator=job.integrator,
                      dt=job.dt, record=job.record, stop=stop, progress=job.end > 2000,
                      max_steps=job.max_steps, max_memory=job.max_memory)
    timings["lattice"] = _time.perf_counter() - start
    runs = [_snapshots(result, pl.snapshot_times)]
    if len(job.states) > 1:
        start = _time.perf_counter()
        runs += [simulate(job.chain, state, list(job.phase_times), integrator=job.integrator,
                          dt=job.dt, max_steps=job.max_steps, max_memory=job.max_memory)
                 for state in job.states[1:]]
        timings["lattice.phases"] = _time.perf_counter() - start
    return runs, detectors


def energy_caveats(runs: list, tolerance: float = ENERGY_TOLERANCE) -> list[str]:
    """A caveat when a lattice run's relative energy error exceeds ``tolerance``: the
    largest over the runs (one per sub-bead phase) whose energy is conserved; runs
    with a dashpot or a piston are not checked (``stats.energy_check``)."""
    checked = [r for r in runs if r is not None
               and getattr(r.stats, "energy_check", "") == "conservative"
               and r.stats.energy_error is not None]
    if not checked:
        return []
    worst = max(checked, key=lambda r: r.stats.energy_error)
    s = worst.stats
    if not s.energy_error > tolerance:
        return []
    where = "" if len(runs) == 1 else f" (the largest over the {len(runs)} phases)"
    dt = "adaptive" if s.dt is None else f"dt = {s.dt:.4g}"
    return [f"the lattice run's relative energy error reached {s.energy_error:.2g}{where}, "
            f"beyond the stated level {tolerance:g}, drift {s.energy_drift:+.2g} per unit "
            f"time; {s.integrator} ({dt}) does not keep the chain's energy here: the "
            "lattice side of every score carries that error (a smaller `dt`, or "
            "`integrator = \"verlet\"` where contacts open)"]


def _shock_times(pl: Plan, run, detectors) -> ShockTimes:
    from .detect import sensitivity, shock_time_from_record

    numerical, rows = {}, []
    if detectors and run is not None and run.record_t is not None:
        numerical = {name: shock_time_from_record(run.record_t, run.record_strain, det)
                     for name, det in detectors.items()}
        rows = sensitivity(run.record_t, run.record_strain)
    return ShockTimes(predicted=pl.t_s, degenerate=pl.degenerate, reason=pl.reason,
                      numerical=numerical,
                      detectors={n: d.describe() for n, d in detectors.items()},
                      resolution=pl.record if detectors else None, sensitivity=rows)


def _continuum(pl: Plan, timings: dict) -> list[dict]:
    """One dict method -> field per phase (the same method on the shifted profile)."""
    fields = [{} for _ in pl.shifts]
    for method, job in pl.jobs.items():
        solver = job.solver()
        start = _time.perf_counter()
        for k, profile in enumerate(job.profiles):
            fields[k][method] = solver.run(job.flux, profile, job.grid, np.array(job.times))
        timings[f"continuum.{method}"] = _time.perf_counter() - start
    return fields


#: An exact method's cost is per output time: its onset is searched on every
#: ONSET_STRIDE-th record row first, then row by row inside the bracket found.
ONSET_STRIDE = 8


def _onset_on_record(pl: Plan, run, timings: dict) -> list:
    """The ``onset`` records, found on the lattice's space-time record (every
    ``pl.record`` in lattice time) against each method solved at the record's times:
    the bracket is one record interval. A method valid only before breaking stops at
    the predicted shock time; ``until`` is the last time searched. A finite-volume method
    is solved at every record time at once; an exact one (whose cost is per time) at
    every :data:`ONSET_STRIDE`-th row first, then at every row of the bracket that pass
    finds (a departure that comes and goes within one stride before the first one seen
    is not resolved)."""
    from continuum.solve import SOLVERS

    from .align import align
    from .scores import get_score, records_to_table

    if "onset" not in pl.scores or run.record_t is None or not pl.jobs:
        return []
    onset = get_score("onset", **pl.score_params.get("onset", {}))
    record_t = np.asarray(run.record_t, dtype=float)
    spent = 0.0

    def search(rows: dict):
        """Method -> (onset record, last row searched) on the given record rows."""
        nonlocal spent
        for m, ks in rows.items():
            job = pl.jobs[m]
            start = _time.perf_counter()
            field = job.solver().run(job.flux, job.profiles[0], job.grid,
                                     pl.eps * record_t[np.asarray(ks)])
            spent += _time.perf_counter() - start
            ks = np.asarray(ks[:field.t.size])
            on = SimpleNamespace(t=record_t[ks], n=run.n, strain=run.record_strain[ks])
            al = align(on, field, pl.eps, amplitude=pl.amplitude)
            yield m, onset(al)[0], int(ks[-1])

    reach = {m: [k for k, t in enumerate(record_t)
                 if not SOLVERS[m].before_breaking or pl.t_s is None or t <= pl.t_s]
             for m in pl.jobs}
    reach = {m: ks for m, ks in reach.items() if ks}
    exact = {m for m in reach if SOLVERS[m].exact}
    coarse = {m: ks if m not in exact else sorted({*ks[::ONSET_STRIDE], ks[-1]})
              for m, ks in reach.items()}
    found = {m: (rec, last) for m, rec, last in search(coarse)}
    fine = {}
    for m, (rec, _) in found.items():
        if m in exact and math.isfinite(rec.t) and math.isfinite(rec.extra["t_before"]):
            fine[m] = [k for k in reach[m] if rec.extra["t_before"] <= record_t[k] <= rec.t]
    for m, rec, _ in search(fine):
        found[m] = (rec, found[m][1])
    records = []
    for m in reach:
        rec, last = found[m]
        row = {"method": m, **records_to_table([rec], nan=math.nan)[0],
               "on": "record", "resolution": pl.record, "until": float(record_t[last])}
        records.append(_one_phase(row))
    timings["onset"] = spent
    return records


def _phase_scores(pl: Plan, run, fields: dict) -> tuple[dict, list]:
    from .align import align
    from .scores import evaluate, records_to_table

    # the onset is found on the space-time record when there is one (_onset_on_record)
    names = [n for n in pl.scores if not (n == "onset" and pl.record is not None)]
    aligned, records = {}, []
    for method, fld in fields.items():
        keep = np.isclose(run.t[:, None] * pl.eps, fld.t[None, :], rtol=1e-12,
                          atol=1e-300).any(axis=1)
        sub = dataclasses.replace(run, t=run.t[keep], strain=run.strain[keep],
                                  velocity=run.velocity[keep], energy=run.energy[keep])
        aligned[method] = align(sub, fld, pl.eps, amplitude=pl.amplitude)
        rows = records_to_table(evaluate(aligned[method], {n: pl.score_params.get(n, {})
                                                           for n in names}), nan=math.nan)
        records += [{"method": method, **row} for row in rows]
    return aligned, records


def robust_records(per_phase: list[list[dict]]) -> list[dict]:
    """The score records over the sub-bead phases: ``value`` the median, ``min`` and
    ``max`` the range, ``phases`` their number (``nan`` where any phase is not finite).

    Each phase's records come in the same order (same methods, scores and times); the
    other keys (parameters, side results) are those of phase 0, the stated centre.
    """
    first = per_phase[0]
    if any(len(rows) != len(first) for rows in per_phase):
        raise ValueError("`per_phase` records differ in number between phases")
    out = []
    for i, row in enumerate(first):
        values = np.array([rows[i]["value"] for rows in per_phase], dtype=float)
        if np.all(np.isfinite(values)):
            med, lo, hi = (float(np.median(values)), float(values.min()),
                           float(values.max()))
        else:
            med = lo = hi = math.nan
        out.append({**row, "value": med, "min": lo, "max": hi, "phases": len(per_phase)})
    return out


def _scores(pl: Plan, runs: list, fields: list) -> tuple[dict, list]:
    aligned, records = _phase_scores(pl, runs[0], fields[0])
    if len(runs) == 1:
        return aligned, [_one_phase(r) for r in records]
    per_phase = [records] + [_phase_scores(pl, r, f)[1] for r, f in zip(runs[1:], fields[1:],
                                                                       strict=True)]
    return aligned, robust_records(per_phase)


def execute(pl: Plan, timings: dict | None = None) -> SceneResult:
    """Run exactly what ``pl`` resolved (it never reads the scene again)."""
    if not isinstance(pl, Plan):
        raise TypeError(f"`pl` must be a compare.plan.Plan, got {type(pl).__name__}")
    timings = {} if timings is None else timings
    start = _time.perf_counter()
    runs, detectors = ([None], {})
    if pl.lattice_job is not None:
        runs, detectors = _lattice(pl, timings)
    shock = _shock_times(pl, runs[0], detectors) if pl.prediction else None
    fields = _continuum(pl, timings) if pl.jobs else [{}]
    aligned, records = _scores(pl, runs, fields) if pl.scores else ({}, [])
    if pl.scores and runs[0] is not None:  # the onset on the space-time record
        records += _onset_on_record(pl, runs[0], timings)
    timings["total"] = timings.get("plan", 0.0) + _time.perf_counter() - start
    from .scores import smearing_caveats

    # the plan's caveats, the lattice run's energy, and the one read off the scores: a
    # smearing method ranked first by a pointwise norm past breaking (docs/scores.md)
    caveats = (list(pl.caveats) + energy_caveats(runs, ENERGY_TOLERANCE)
               + smearing_caveats(records, pl.t_s))
    return SceneResult(scene=pl.scene, plan=pl, lattice=runs[0], continuum=fields[0],
                       aligned=aligned, shock=shock, scores=records, timings=timings,
                       versions=versions(), caveats=caveats)


def run(scene: Scene | str) -> SceneResult:
    """Run ``scene`` (a :class:`Scene`, a path or a built-in name) as planned."""
    if not isinstance(scene, Scene | str | os.PathLike):
        raise TypeError("`scene` must be a Scene, a scene file or a built-in scene name, got "
                        f"{scene!r}")
    if not isinstance(scene, Scene):
        scene = Scene.load(scene)
    start = _time.perf_counter()
    pl = plan(scene)
    return execute(pl, {"plan": _time.perf_counter() - start})
