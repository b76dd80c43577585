"""What a scene's run produced: :class:`SceneResult`, the input of every report.

A result holds only what the plan computed: fields that were not asked for are
``None`` or empty, and the report leaves their sections out.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from .detect import ShockTimes

__all__ = ["SceneResult"]


@dataclass(frozen=True, kw_only=True, eq=False)
class SceneResult:
    """Everything a scene's run produced.

    Attributes
    ----------
    scene : compare.scene.Scene
        The resolved scene, the plan's (``scene.to_toml()`` is written beside every
        output; running it again reproduces the scores bit for bit).
    plan : compare.plan.Plan
        What was run and why, every value resolved.
    lattice : lattice.LatticeRun or None
        The chain's snapshots at the profile times (and its space-time record).
    continuum : dict
        Method name -> ``continuum.ContinuumField`` at ``T = eps t`` of the snapshots.
    aligned : dict
        Method name -> ``compare.align.Aligned`` (lattice against that method).
    shock : ShockTimes or None
    scores : list of dict
        Tidy score records (``score``, ``method``, ``t``, ``value``, parameters); a
        lattice-continuum score's ``value`` is the median over the sub-bead phases,
        ``min`` and ``max`` their range, ``phases`` their number.
    timings : dict
        Stage -> wall seconds.
    versions : dict
        Python and dependency versions.
    caveats : list of str
        Physics the continuum does not model, phase dependence (the plan's caveats),
        and a smearing method ranked first by a pointwise norm past breaking
        (:func:`compare.scores.smearing_caveats`), stated in the report's first lines
        and in ``scores.json``.
    """

    scene: Any
    plan: Any
    lattice: Any = None
    continuum: dict = field(default_factory=dict)
    aligned: dict = field(default_factory=dict)
    shock: ShockTimes | None = None
    scores: list = field(default_factory=list)
    timings: dict = field(default_factory=dict)
    versions: dict = field(default_factory=dict)
    caveats: list = field(default_factory=list)

    def __repr__(self) -> str:
        parts = []
        if self.lattice is not None:
            parts.append(f"lattice {self.lattice.t.size} snapshots x "
                         f"{self.lattice.n.size} contacts")
        if self.continuum:
            parts.append("continuum " + ", ".join(self.continuum))
        if self.scores:
            parts.append(f"{len(self.scores)} score records")
        if self.shock is not None and self.shock.predicted is not None:
            parts.append(f"t_s predicted {self.shock.predicted:.4g}")
        total = self.timings.get("total")
        cost = "" if total is None else f", {total:.3g} s"
        return f"<SceneResult {self.scene.name}: {'; '.join(parts) or 'nothing run'}{cost}>"

    def _repr_html_(self) -> str:
        from ._repr import cell, latest_scores, table

        s = self.scene
        rows = [("scene", f"{s.name} (p = {s.p:g}, delta0 = {s.delta0:g}, eps = {s.eps:g})"),
                ("lattice", repr(self.lattice) if self.lattice is not None else "not run"),
                ("continuum", ", ".join(self.continuum) or "none")]
        if self.shock is not None:
            rows.append(("shock time", f"predicted {cell(self.shock.predicted)}; " + ", ".join(
                f"{k} {cell(v)}" for k, v in self.shock.numerical.items())))
        rows.append(("seconds", cell(self.timings.get("total"))))
        out = table(f"SceneResult {s.name}", rows)
        latest = latest_scores(self.scores)
        if latest:
            out += table("headline scores (latest time)", [
                (score, method, cell(r.get("t")), cell(r.get("value")))
                for (score, method), r in latest.items()], ("score", "method", "t", "value"))
        return out

    def lattice_stats(self) -> dict | None:
        """The lattice run's cost and energy bookkeeping (``scores.json``'s
        ``"lattice"`` and the report's lattice table): integrator, step, steps, force
        evaluations and the ``energy_*`` fields of :class:`lattice.RunStats` (the
        relative energy error's maximum and drift per unit time, or why the check does
        not apply); ``None`` without a lattice run.  Wall seconds are left out (they
        are the report's timings): a rerun reproduces these bit for bit."""
        if self.lattice is None:
            return None
        from dataclasses import asdict

        return {k: v for k, v in asdict(self.lattice.stats).items()
                if k not in ("wall_seconds", "stopped_early", "stop_time")}

    def write(self, out):
        """Write ``report.md``, ``report.html``, ``scores.json``, ``fields.nc``,
        ``figures/*.png`` and ``scene.toml`` into the folder ``out``; returns the paths."""
        from .report import write_report

        return write_report(self, out)
