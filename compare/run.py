"""Run a scene: exactly the runs of its plan, then alignment, scores and shock times.

``run(scene) -> SceneResult``; ``SceneResult.write(dir)`` writes the report.
"""

from __future__ import annotations

import dataclasses
import math
import os
import time as _time
from types import SimpleNamespace

import numpy as np

from ._io import versions
from .bridge import continuum_setup, lattice_setup
from .plan import Plan, plan
from .result import SceneResult, ShockTimes
from .scene import Scene, SceneError

__all__ = ["ShockWatch", "run"]

#: Methods whose values are exact: sampled at cell centres placed on the contacts.
EXACT = ("characteristics", "lax_oleinik")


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


def _detectors(scene: Scene, resolution: float) -> dict:
    from .detect import get_detector

    theta = {"theta": 0.1}
    return {name: get_detector(name, interval=resolution, **(theta if name == "hump" else {}))
            for name in scene.outputs["detectors"]}


def _lattice(scene: Scene, pl: Plan, timings: dict):
    from lattice import simulate

    chain, state = lattice_setup(scene, pl)
    opts = scene.solvers.get("lattice", {"integrator": "auto", "dt": None})
    detectors = _detectors(scene, pl.record) if scene.outputs["shock_time"] is True else {}
    stop = ShockWatch(detectors, pl.record) if pl.stop_at_shock else None
    times = list(pl.snapshot_times) or [pl.lattice_end]
    if times[-1] < pl.lattice_end:
        times.append(pl.lattice_end)
    start = _time.perf_counter()
    result = simulate(chain, state, times, integrator=opts["integrator"], dt=opts["dt"],
                      record=pl.record, stop=stop, progress=pl.lattice_end > 2000)
    timings["lattice"] = _time.perf_counter() - start
    keep = np.isin(result.t, pl.snapshot_times)
    run = dataclasses.replace(result, t=result.t[keep], strain=result.strain[keep],
                              velocity=result.velocity[keep], energy=result.energy[keep])
    return run, detectors


def _shock_times(scene, pl, run, detectors) -> ShockTimes:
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


def _continuum(scene, pl, run, timings) -> dict:
    from continuum import SOLVERS, solve

    if not pl.continuum:
        return {}
    flux, profile, grid_for = continuum_setup(scene, pl, run.n.size, int(run.n[0]))
    fields = {}
    for method, times in pl.continuum.items():
        opts = dict(scene.solvers[method])
        per_site = opts.pop("cells_per_site")
        if method in EXACT:
            opts.setdefault("sample", "centers")
        # the infinite speed at Y = 0 (p < 1, d0 = 0): every method that takes the
        # floor gets the scene's theta (without it they refuse, UnboundedSpeedError)
        takes = {f.name for f in dataclasses.fields(SOLVERS[method])}
        if (scene.outputs["theta"] and scene.delta0 == 0 and scene.p < 1
                and "theta" in takes):
            opts.setdefault("theta", scene.outputs["theta"])
        if "eps" in takes:  # a dispersive model's length scale is the scene's eps
            opts.setdefault("eps", scene.eps)
        grid = grid_for(per_site or (1 if method in EXACT else 4))
        start = _time.perf_counter()
        fields[method] = solve(flux, profile, grid, list(times), method=method, **opts)
        timings[f"continuum.{method}"] = _time.perf_counter() - start
    return fields


def _score_set(scene, names) -> dict:
    """Score name -> its parameters from ``[outputs] score_params`` (default: none)."""
    given = scene.outputs.get("score_params") or {}
    return {name: dict(given.get(name, {})) for name in names}


#: An exact method's cost is per output time: its onset is searched on every
#: ONSET_STRIDE-th record row first, then row by row inside the bracket found.
ONSET_STRIDE = 8


def _onset_on_record(scene, pl, run, timings) -> list:
    """The ``onset`` records, found on the lattice's space-time record (every
    ``pl.record`` in lattice time) against each method solved at the record's times:
    the bracket is one record interval. Characteristics stop at the predicted shock
    time; ``until`` is the last time searched. A finite-volume method is solved at every
    record time at once; an exact one (whose cost is per time) at every
    :data:`ONSET_STRIDE`-th row first, then at every row of the bracket that pass finds
    (a departure that comes and goes within one stride before the first one seen is
    not resolved)."""
    from .align import align
    from .scores import get_score, records_to_table

    if "onset" not in pl.scores or run.record_t is None or not pl.continuum:
        return []
    onset = get_score("onset", **_score_set(scene, ["onset"])["onset"])
    record_t = np.asarray(run.record_t, dtype=float)
    own: dict = {}

    def search(rows: dict):
        """Method -> (onset record, last row searched) on the given record rows."""
        times = {m: tuple(scene.eps * record_t[k] for k in ks) for m, ks in rows.items()}
        fields = _continuum(scene, dataclasses.replace(pl, continuum=times), run, own)
        for m, field in fields.items():
            ks = np.asarray(rows[m][:field.t.size])
            on = SimpleNamespace(t=record_t[ks], n=run.n, strain=run.record_strain[ks])
            al = align(on, field, scene.eps, amplitude=scene.initial["a"])
            yield m, onset(al)[0], int(ks[-1])

    reach = {m: [k for k, t in enumerate(record_t)
                 if m != "characteristics" or pl.t_s is None or t <= pl.t_s]
             for m in pl.continuum}
    reach = {m: ks for m, ks in reach.items() if ks}
    coarse = {m: ks if m not in EXACT else sorted({*ks[::ONSET_STRIDE], ks[-1]})
              for m, ks in reach.items()}
    found = {m: (rec, last) for m, rec, last in search(coarse)}
    fine = {}
    for m, (rec, _) in found.items():
        if m in EXACT and math.isfinite(rec.t) and math.isfinite(rec.extra["t_before"]):
            fine[m] = [k for k in reach[m] if rec.extra["t_before"] <= record_t[k] <= rec.t]
    for m, rec, _ in search(fine):
        found[m] = (rec, found[m][1])
    records = []
    for m in reach:
        rec, last = found[m]
        records.append({"method": m, **records_to_table([rec], nan=math.nan)[0],
                        "on": "record", "resolution": pl.record,
                        "until": float(record_t[last])})
    timings["onset"] = sum(own.values())
    return records


def _scores(scene, pl, run, fields) -> tuple[dict, list]:
    from .align import align
    from .scores import evaluate, records_to_table

    on_record = pl.record is not None and run.record_t is not None
    names = [n for n in pl.scores if not (n == "onset" and on_record)]
    aligned, records = {}, []
    for method, field in fields.items():
        keep = np.isclose(run.t[:, None] * scene.eps, field.t[None, :], rtol=1e-12,
                          atol=1e-300).any(axis=1)
        sub = dataclasses.replace(run, t=run.t[keep], strain=run.strain[keep],
                                  velocity=run.velocity[keep], energy=run.energy[keep])
        aligned[method] = align(sub, field, scene.eps, amplitude=scene.initial["a"])
        rows = records_to_table(evaluate(aligned[method], _score_set(scene, names)),
                                nan=math.nan)
        records += [{"method": method, **row} for row in rows]
    return aligned, records


def run(scene: Scene | str) -> SceneResult:
    """Run ``scene`` (a :class:`Scene`, a path or a built-in name) as planned."""
    if not isinstance(scene, Scene | str | os.PathLike):
        raise TypeError("`scene` must be a Scene, a scene file or a built-in scene name, got "
                        f"{scene!r}")
    if not isinstance(scene, Scene):
        scene = Scene.load(scene)
    if scene.is_sweep:
        raise SceneError(f"{scene.source}: a sweep scene runs point by point "
                         "(hertzshock reproduce, or compare.run on scene.points())")
    timings = {}
    start = _time.perf_counter()
    pl = plan(scene)
    timings["plan"] = _time.perf_counter() - start
    lattice_run, detectors = (None, {})
    if pl.lattice:
        lattice_run, detectors = _lattice(scene, pl, timings)
    shock = _shock_times(scene, pl, lattice_run, detectors) if pl.prediction else None
    fields = _continuum(scene, pl, lattice_run, timings) if lattice_run is not None else {}
    aligned, records = _scores(scene, pl, lattice_run, fields) if pl.scores else ({}, [])
    if pl.scores and lattice_run is not None:
        records += _onset_on_record(scene, pl, lattice_run, timings)
    timings["total"] = _time.perf_counter() - start
    return SceneResult(scene=scene, plan=pl, lattice=lattice_run, continuum=fields,
                       aligned=aligned, shock=shock, scores=records, timings=timings,
                       versions=versions())
