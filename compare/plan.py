"""From a scene to the minimal set of runs its outputs need.

* the predicted shock time (microseconds) when any output or time needs it;
* the lattice only for profiles, the space-time record, the numerical shock time or
  scores, integrated only to the last time needed; when the numerical shock time is all
  that is asked, the run stops once every detector has tripped;
* each named continuum method only at the profile times it can reach (characteristics
  stop at the predicted shock time);
* scores only for the pairs (lattice, method) at their common times.

``hertzshock run SCENE --dry-run`` prints :meth:`Plan.describe`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .scene import Scene, SceneError

__all__ = ["Plan", "plan"]

#: How far past the predicted shock time a shock-time-only run may go before giving up.
SHOCK_SEARCH_FACTOR = 3.0
#: Pulse half-width, in units of 1/b, kept clear of a wall at t = 0.
TAIL_WIDTHS = 25.0


@dataclass(frozen=True, kw_only=True)
class Plan:
    """The runs of a scene.

    Attributes
    ----------
    scene : Scene
    prediction : bool
        Compute the predicted shock time.
    t_s : float or None
        The predicted shock time in lattice units (filled by :func:`plan`).
    lattice : bool
        Run the chain.
    lattice_end : float
        Last lattice time integrated to (an upper bound when ``stop_at_shock``).
    snapshot_times : tuple of float
        Lattice times of the stored profiles.
    record : float or None
        Interval of the space-time record.
    stop_at_shock : bool
        End the lattice run once every detector has tripped.
    continuum : dict
        Method -> continuum times ``T = eps t`` it is run at.
    skipped : dict
        Method -> lattice times left out, with the reason.
    scores : tuple of str
    sites : int
        Beads of the chain (resolved from ``"auto"``).
    center : float
        Pulse centre ``X``.
    """

    scene: Scene
    prediction: bool = False
    t_s: float | None = None
    degenerate: bool = False
    reason: str | None = None
    lattice: bool = False
    lattice_end: float = 0.0
    snapshot_times: tuple = ()
    record: float | None = None
    stop_at_shock: bool = False
    continuum: dict = field(default_factory=dict)
    skipped: dict = field(default_factory=dict)
    scores: tuple = ()
    sites: int = 0
    center: float = 0.0

    @property
    def runs(self) -> list[str]:
        """The kinds of solver this plan runs (``"prediction"``, ``"lattice"``, methods)."""
        out = ["prediction"] if self.prediction else []
        out += ["lattice"] if self.lattice else []
        return out + list(self.continuum)

    def __repr__(self) -> str:
        runs = []
        if self.prediction:
            runs.append("prediction")
        if self.lattice:
            runs.append(f"lattice ({self.sites} beads, t <= {self.lattice_end:.4g})")
        runs += list(self.continuum)
        scores = f"; scores {', '.join(self.scores)}" if self.scores else ""
        return f"<Plan {self.scene.name}: {', '.join(runs) or 'nothing to run'}{scores}>"

    def _repr_html_(self) -> str:
        from ._repr import table

        return table(f"Plan {self.scene.name}", [(i + 1, line)
                                                 for i, line in enumerate(self.describe())])

    def describe(self) -> list[str]:
        """One line per planned run."""
        s = self.scene
        lines = [f"scene {s.name!r} ({s.source}): p = {s.p:g}, d0 = {s.delta0:g}, "
                 f"eps = {s.eps:g}"]
        if self.prediction:
            deg = f" (degenerate: {self.reason})" if self.degenerate else ""
            lines.append(f"predicted shock time: t_s = {self.t_s:.6g}{deg}")
        if self.lattice:
            what = [f"{len(self.snapshot_times)} snapshots"] if self.snapshot_times else []
            what += [f"space-time record every {self.record:g}"] if self.record else []
            stop = (" stopping once every detector tripped" if self.stop_at_shock else "")
            lines.append(f"lattice: {self.sites} beads, {s.chain['boundary']} ends, "
                         f"integrator {s.solvers.get('lattice', {}).get('integrator', 'auto')}"
                         f", t up to {self.lattice_end:.6g}{stop}; " + ", ".join(what))
        else:
            lines.append("lattice: not run (no output needs it)")
        for method, times in self.continuum.items():
            lines.append(f"continuum {method}: T = {', '.join(f'{x:.4g}' for x in times)}")
        for method, (times, why) in self.skipped.items():
            at = f"skips t = {', '.join(f'{x:.4g}' for x in times)}" if times else "not run"
            lines.append(f"continuum {method}: {at} ({why})")
        if self.scores:
            lines.append(f"scores: {', '.join(self.scores)} for every method at common times")
        if "onset" in self.scores and self.record:
            lines.append(f"onset: on the space-time record every {self.record:g}, each "
                         "method solved at the record's times")
        return lines


def _predict(scene: Scene):
    from continuum import Flux, shock_time

    from .bridge import initial_profile

    ini = scene.initial
    pred = shock_time(Flux(p=scene.p, delta0=scene.delta0, direction=ini["direction"]),
                      initial_profile(scene), theta=scene.outputs["theta"])
    return pred.time / scene.eps, pred.degenerate, pred.reason


def _max_speed(scene: Scene) -> float:
    """The largest characteristic speed over the pulse's states (``theta a`` floor)."""
    p, d0, a = scene.p, scene.delta0, scene.initial["a"]
    floor = (scene.outputs["theta"] or 1e-3) * a
    states = np.array([max(floor, 0.0) if d0 == 0 else 0.0, a,
                       scene.initial.get("right", 0.0)])
    with np.errstate(divide="ignore"):
        speeds = math.sqrt(p) * (d0 + states) ** ((p - 1) / 2)
    return float(np.max(speeds[np.isfinite(speeds)]))


def plan(scene: Scene) -> Plan:
    """The minimal runs that ``scene``'s outputs need (see the module docstring)."""
    if scene.is_sweep:
        raise SceneError(f"{scene.source}: a sweep scene is planned point by point: "
                         "use scene.points()")
    out = scene.outputs
    times = out["profile_times"] or ()
    numerical = out["shock_time"] is True
    needs_ts = bool(out["shock_time"]) or any(t.in_ts for t in times)
    t_s, degenerate, reason = _predict(scene) if needs_ts else (None, False, None)
    snapshots = tuple(sorted({t.resolve(t_s) for t in times}))
    lattice = bool(snapshots or out["spacetime"] or numerical)
    stop_at_shock = numerical and not snapshots and not out["spacetime"]
    end = max(snapshots, default=0.0)
    if numerical and (stop_at_shock or end == 0.0):
        if t_s is None or not math.isfinite(t_s):
            raise SceneError(f"{scene.source}: the numerical shock time needs a finite "
                             f"predicted t_s to bound the search (got {t_s!r}); give "
                             "profile_times to set the run's length")
        end = max(end, SHOCK_SEARCH_FACTOR * t_s)
    if lattice and end <= 0.0:
        raise SceneError(f"{scene.source}: [outputs] asks for the lattice but every time is "
                         "0; give a later profile time")
    onset = "onset" in out["scores"]  # found on the space-time record, at `resolution`
    record = (out["resolution"] if (out["spacetime"] or numerical or onset) and lattice
              else None)
    if out["spacetime"] and record is not None and end / record > 4000:
        record = end / 4000

    eps, b = scene.eps, scene.initial["b"]
    width = TAIL_WIDTHS / b
    travel = _max_speed(scene) * end * eps * 1.2
    center = scene.initial["center"]
    sites = scene.chain["sites"]
    if sites == "auto":
        span = 2 * width + travel
        sites = int(math.ceil(span / eps)) + 20
    length = sites * eps
    if center is None:
        center = width if scene.initial["direction"] > 0 else length - width

    continuum, skipped = {}, {}
    for method in scene.continuum_methods:
        usable = [t for t in snapshots if method != "characteristics" or t_s is None
                  or t <= t_s * (1 + 1e-12)]
        left = [t for t in snapshots if t not in usable]
        if usable:
            continuum[method] = tuple(eps * t for t in usable)
        if left:
            skipped[method] = (tuple(left), "past the predicted shock time; use lax_oleinik "
                               "or a finite-volume method there")
        if not snapshots:
            skipped[method] = ((), "no [outputs] profile_times: nothing to compare")
    pl = Plan(scene=scene, prediction=needs_ts, t_s=t_s, degenerate=degenerate,
                reason=reason, lattice=lattice, lattice_end=end, snapshot_times=snapshots,
                record=record, stop_at_shock=stop_at_shock, continuum=continuum,
                skipped=skipped, scores=tuple(out["scores"]) if continuum else (),
                sites=sites, center=center)
    from .cost import check  # over its budget (or off the chain): refused before any run

    check(pl)
    return pl
