"""From a scene to the complete, resolved work: :func:`plan` reads the scene once.

The plan is the minimal set of runs the scene's outputs need, every value resolved:

* the predicted shock time (microseconds) when any output or time needs it;
* the lattice only for profiles, the space-time record, the numerical shock time or
  scores, integrated only to the last time needed; when the numerical shock time is all
  that is asked, the run stops once every detector has tripped.  The plan holds the
  chain, the initial state of every sub-bead phase, the times, the integrator actually
  used (``"auto"`` resolved) and its step;
* each named continuum method only at the profile times it can reach (a method valid
  only before breaking stops at the predicted shock time), with its flux, its profile
  (one per phase), its grid and every option resolved (``theta``, ``eps``, the
  defaults of the method);
* scores only for the pairs (lattice, method) at their common times, over ``phases``
  sub-bead shifts of the initial pulse (``[outputs] phases``, docs/scores.md).

Execution (:func:`compare.run.execute`) reads only the plan; :meth:`Plan.to_toml` is the
resolved scene written beside every report, and running it again gives the same plan.
Whatever the planner refuses, ``hertzshock run SCENE --dry-run`` (which prints
:meth:`Plan.describe`) refuses with the same message.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .bridge import build_chain, contact_grid, continuum_flux, initial_profile, initial_state
from .scene import MAX_DT, MAX_PHASES, Scene, SceneError, shown

__all__ = ["ContinuumJob", "LatticeJob", "Plan", "bound", "bound_plan", "plan"]

#: How far past the predicted shock time a shock-time-only run may go before giving up.
SHOCK_SEARCH_FACTOR = 3.0
#: Pulse half-width, in units of 1/b, kept clear of a wall at t = 0.
TAIL_WIDTHS = 25.0
#: Most samples of a space-time record (the interval is widened beyond).
MAX_RECORD = 4000


@dataclass(frozen=True, kw_only=True, eq=False)
class LatticeJob:
    """The lattice runs of a plan, resolved.

    Attributes
    ----------
    chain : lattice.Chain
    states : tuple of lattice.State
        One initial state per sub-bead phase; ``states[0]`` is the stated centre's.
    times : tuple of float
        Snapshot times of the phase-0 run (its last is ``end``).
    phase_times : tuple of float
        Snapshot times of the other phases (the scored times).
    end : float
        Last time integrated to (an upper bound when ``stop_at_shock``).
    integrator : str
        The method actually used (never ``"auto"``).
    dt : float or None
        Its step (None for an adaptive method).
    record : float or None
        Interval of the space-time record (phase 0 only).
    stop_at_shock : bool
        End the phase-0 run once every detector has tripped.
    detectors : tuple of str
        The shock detectors watched (phase 0).
    max_steps : int
        The step budget of each run (``[limits] max_steps``): beyond it a run stops
        with ``IncompleteRunError``.
    max_memory : int
        The memory budget (``[limits] max_memory``), passed to each run as its cap
        (``lattice.simulate(max_memory=...)``).
    """

    chain: Any
    states: tuple
    times: tuple
    phase_times: tuple = ()
    end: float
    integrator: str
    dt: float | None
    record: float | None = None
    stop_at_shock: bool = False
    detectors: tuple = ()
    max_steps: int = 100_000_000
    max_memory: int = 4 * 2**30


@dataclass(frozen=True, kw_only=True, eq=False)
class ContinuumJob:
    """One continuum method of a plan, resolved.

    Attributes
    ----------
    method : str
    flux : continuum.Flux
    profiles : tuple of continuum.Profile
        The initial profile of each sub-bead phase (``profiles[0]``: the stated centre).
    grid : continuum.fv.Grid
    times : tuple of float
        Continuum times ``T = eps t``.
    options : dict
        Every option of the method, defaults included (``theta``, ``eps``, ...).
    cells_per_site : int
    """

    method: str
    flux: Any
    profiles: tuple
    grid: Any
    times: tuple
    options: dict
    cells_per_site: int

    def solver(self):
        """The configured solver."""
        from continuum.solve import get_solver

        return get_solver(self.method, **self.options)


@dataclass(frozen=True, kw_only=True, eq=False)
class Plan:
    """The resolved runs of a scene (see the module docstring).

    Attributes
    ----------
    scene : Scene
        The resolved scene: every value that determines the result explicit (sites,
        centre, integrator and dt actually used, cells, every method option, phases).
    prediction : bool
        Compute the predicted shock time.
    t_s : float or None
        The predicted shock time in lattice units.
    degenerate, reason
        Whether the prediction is degenerate, and why.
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
        Method -> (lattice times left out, the reason).
    scores : tuple of str
    sites : int
        Beads of the chain (resolved from ``"auto"``).
    center : float
        Pulse centre ``X`` (resolved when automatic).
    phases : int
        Sub-bead phases scored (1 when no score is asked).
    shifts : tuple of float
        The phases' shifts of the centre, in beads (``shifts[0] = 0``).
    lattice_job : LatticeJob or None
    jobs : dict
        Method -> :class:`ContinuumJob`.
    caveats : tuple of str
        Physics the continuum does not model, and phase dependence, stated in the
        report's first lines and in ``scores.json``.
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
    phases: int = 1
    shifts: tuple = (0.0,)
    lattice_job: LatticeJob | None = None
    jobs: dict = field(default_factory=dict)
    caveats: tuple = ()
    score_params: dict = field(default_factory=dict)

    @property
    def eps(self) -> float:
        return self.scene.eps

    @property
    def amplitude(self) -> float:
        """The pulse amplitude ``a`` (the scores' scale)."""
        return self.scene.initial["a"]

    @property
    def chain(self):
        """The chain (None when the lattice is not run)."""
        return None if self.lattice_job is None else self.lattice_job.chain

    @property
    def state(self):
        """The initial state at the stated centre (None when the lattice is not run)."""
        return None if self.lattice_job is None else self.lattice_job.states[0]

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

    def to_toml(self) -> str:
        """The resolved scene as TOML: running it again gives this plan."""
        return self.scene.to_toml()

    def computed(self) -> list[tuple[str, str]]:
        """The values that determine the result, as (what, value) rows: the report's
        "how this was computed" table."""
        rows = []
        job = self.lattice_job
        if job is not None:
            dt = "adaptive" if job.dt is None else f"{job.dt:.6g}"
            rows += [("lattice", f"{self.sites} beads, {job.chain.boundary} ends"),
                     ("centre X", f"{self.center:.6g}"),
                     ("integrator", f"{job.integrator}, dt = {dt}")]
            if job.record is not None:
                rows.append(("space-time record", f"every {job.record:g}"))
        if self.jobs:
            rows.append(("phases", f"{self.phases} (shifts of the centre: "
                         + ", ".join(f"{s:g}" for s in self.shifts) + " bead)"))
        for method, cj in self.jobs.items():
            opts = {k: v for k, v in cj.options.items() if v is not None
                    and k in ("cfl", "limiter", "time_stepping", "scheme", "scheme_order",
                              "theta", "eps", "sample", "form", "riemann", "boundary")}
            rows.append((method, f"{cj.grid.cells} cells ({cj.cells_per_site} per site), "
                         + ", ".join(f"{k} = {v}" for k, v in opts.items())))
        return rows

    def describe(self) -> list[str]:
        """One line per planned run."""
        s = self.scene
        lines = [f"scene {s.name!r} ({s.source}): p = {s.p:g}, d0 = {s.delta0:g}, "
                 f"eps = {s.eps:g}"]
        lines += [f"caveat: {c}" for c in self.caveats]
        if self.prediction:
            deg = f" (degenerate: {self.reason})" if self.degenerate else ""
            lines.append(f"predicted shock time: t_s = {self.t_s:.6g}{deg}")
        job = self.lattice_job
        if job is not None:
            what = [f"{len(self.snapshot_times)} snapshots"] if self.snapshot_times else []
            what += [f"space-time record every {self.record:g}"] if self.record else []
            stop = " stopping once every detector tripped" if self.stop_at_shock else ""
            dt = "adaptive step" if job.dt is None else f"dt = {job.dt:.6g}"
            lines.append(f"lattice: {self.sites} beads, {job.chain.boundary} ends, centre "
                         f"X = {self.center:.6g}, integrator {job.integrator} ({dt}), t up "
                         f"to {self.lattice_end:.6g}{stop}; " + ", ".join(what))
            if self.phases > 1:
                lines.append(f"lattice: {self.phases - 1} more runs at sub-bead shifts "
                             + ", ".join(f"{x:g}" for x in self.shifts[1:])
                             + " of the centre, for the scores' spread")
        else:
            lines.append("lattice: not run (no output needs it)")
        for method, times in self.continuum.items():
            cj = self.jobs[method]
            lines.append(f"continuum {method}: {cj.grid.cells} cells, T = "
                         f"{', '.join(f'{x:.4g}' for x in times)}")
        for method, (times, why) in self.skipped.items():
            at = f"skips t = {', '.join(f'{x:.4g}' for x in times)}" if times else "not run"
            lines.append(f"continuum {method}: {at} ({why})")
        if self.scores:
            spread = (f"median and [min, max] over {self.phases} phases" if self.phases > 1
                      else "one phase")
            lines.append(f"scores: {', '.join(self.scores)} for every method at common "
                         f"times ({spread})")
        if "onset" in self.scores and self.record:
            lines.append(f"onset: on the space-time record every {self.record:g}, each "
                         "method solved at the record's times")
        return lines


def _predict(scene: Scene):
    from continuum import shock_time

    pred = shock_time(continuum_flux(scene), initial_profile(scene),
                      theta=scene.outputs["theta"])
    return pred.time / scene.eps, pred.degenerate, pred.reason


def _max_speed(scene: Scene) -> float:
    """The largest characteristic speed over the pulse's states (``theta a`` floor)."""
    d0, a = scene.delta0, scene.initial["a"]
    floor = (scene.outputs["theta"] or 1e-3) * a
    states = np.array([max(floor, 0.0) if d0 == 0 else 0.0, a,
                       scene.initial.get("right", 0.0)])
    with np.errstate(divide="ignore"):
        speeds = continuum_flux(scene).phi(states)
    return float(np.max(speeds[np.isfinite(speeds)]))


def _refusals(scene: Scene) -> None:
    """What no run of ``scene`` can do: refused here, before any work, for run and
    dry run alike."""
    fx = scene.effects
    if scene.continuum_methods and (fx["striker"] is not None or fx["piston"] is not None):
        raise SceneError(f"{scene.source}: continuum methods start from the [initial] "
                         "profile; a striker or piston scene compares no continuum")


def _caveats(scene: Scene, compared: bool, scored: bool, phases: int) -> tuple:
    """Physics of the chain that the continuum does not model (when a continuum result,
    the prediction included, is set beside the chain), and phase dependence."""
    out, fx = [], scene.effects
    if compared:
        if fx["damping"]:
            out.append(f"the chain is damped (damping = {fx['damping']:g}); the continuum "
                       "models no damping, so the comparison measures the damping too")
        if fx["masses"] is not None and len(set(fx["masses"])) > 1:
            pattern = ", ".join(f"{m:g}" for m in fx["masses"])
            out.append(f"the chain's masses alternate ({pattern}); the continuum models a "
                       "monatomic chain of unit mass")
        elif fx["masses"] is not None and fx["masses"][0] != 1.0:
            out.append(f"the chain's beads have mass {fx['masses'][0]:g}; the continuum "
                       "models unit masses (its time scale differs)")
        if not fx["contact_loss"]:
            out.append("the chain's contacts are bonded (contact_loss = false); the "
                       "continuum's law is the Hertzian one, which differs where "
                       "delta0 + y < 0")
    if scene.p == 1 and scene.outputs["shock_time"] is True:
        out.append("p = 1: the flux is linear, so the pulse never breaks and the predicted "
                   "shock time is infinite; a detector's time on the chain (hump, paper) "
                   "marks where its test first passed, not a shock")
    if scored and phases == 1:
        out.append("phases = 1: every lattice-continuum score depends on the sub-bead "
                   "phase of the initial pulse (set [outputs] phases > 1 for its spread)")
    return tuple(out)


def _lattice_job(scene: Scene, sites: int, center: float, shifts: tuple, times: tuple,
                 phase_times: tuple, end: float, record, stop_at_shock: bool) -> LatticeJob:
    from lattice import resolve_step

    chain = build_chain(scene, sites)
    states = tuple(initial_state(scene, chain, center + scene.eps * s) for s in shifts)
    opts = scene.solvers.get("lattice", {"integrator": "auto", "dt": None})
    try:
        integ, dt = resolve_step(chain, states[0], opts["integrator"], opts["dt"])
        for state in states[1:] if dt is not None else ():  # the phases share the step
            resolve_step(chain, state, integ.name, dt)
    except ValueError as exc:
        raise SceneError(f"{scene.source}: [solvers.lattice] {exc}") from None
    if dt is not None and dt > MAX_DT:
        raise SceneError(_step_too_large(scene, integ.name, dt))
    detectors = tuple(scene.outputs["detectors"]) if scene.outputs["shock_time"] is True else ()
    run_times = list(times) or [end]
    if run_times[-1] < end:
        run_times.append(end)
    from .cost import limits_of

    return LatticeJob(chain=chain, states=states, times=tuple(run_times),
                      phase_times=phase_times, end=end, integrator=integ.name, dt=dt,
                      record=record, stop_at_shock=stop_at_shock, detectors=detectors,
                      max_steps=limits_of(scene).max_steps,
                      max_memory=limits_of(scene).max_memory)


def _step_too_large(scene: Scene, integrator: str, dt: float) -> str:
    """The refusal of a resolved lattice step over :data:`~compare.scene.MAX_DT`,
    naming the key that made the chain so soft or so heavy (the step is ``h / omega``,
    and ``omega`` falls as the square root of the mass)."""
    fx, ini = scene.effects, scene.initial
    where = (f"{scene.source}: the lattice step {integrator} takes, dt = {dt:.3g}, is over "
             f"the largest allowed ({MAX_DT:g}, [solvers.lattice] dt)")
    if fx["masses"] is not None and max(fx["masses"]) > 1.0:
        heaviest = max(fx["masses"]) * (MAX_DT / dt) ** 2
        return (f"{where}: set by [effects] masses = {shown(list(fx['masses']))}; allowed: "
                f"masses up to about {heaviest:.3g} here (the step grows as the square root "
                "of the mass)")
    if fx["striker"] is not None:
        return (f"{where}: set by [effects] striker = {shown(fx['striker'])} (the chain is "
                f"at rest around the striker); allowed: a larger velocity or [material] "
                "delta0 > 0")
    return (f"{where}: set by [material] p = {scene.p:g} with [initial] a = {ini['a']:g}, "
            f"delta0 = {scene.delta0:g} (stiffness p (delta0 + y)^(p-1)); allowed: a stiffer "
            "chain (a larger a or delta0)")


def _phase_memory(scene: Scene, phases: int, sites: int, scored: int,
                  continuum: dict) -> float:
    """Bytes the sub-bead phases after the first hold, all at once, beyond the phase-0
    run the cost estimate counts: each its initial state (displacements and velocities,
    and the run's copy of them with the strain), its snapshots at the ``scored`` times
    (strain and velocity) and every method's field at its times."""
    from continuum.solve import SOLVERS  # a plan with scores has loaded it

    contacts = sites + 1
    per_phase = (2.0 * sites + 3.0 * contacts + scored * 2.0 * contacts) * 8.0
    for method, times in continuum.items():
        per_site = (scene.solvers[method].get("cells_per_site")
                    or SOLVERS[method].default_cells_per_site)
        per_phase += 8.0 * per_site * contacts * len(times)
    return (phases - 1) * per_phase


def _check_phases(scene: Scene, phases: int, base_bytes: float, extra: float) -> None:
    """Refuse ``[outputs] phases`` when its runs, held at once, are over the memory
    budget: before any of their initial states is built."""
    from .cost import BudgetError, _size, limits_of

    budget = limits_of(scene).max_memory
    if base_bytes + extra > budget:
        raise BudgetError(f"{scene.source}: needs about {_size(base_bytes + extra)} of "
                          f"memory, over the budget {_size(budget)}: driven by [outputs] "
                          f"phases = {phases} ({_size(extra)} for the {phases - 1} runs at "
                          "sub-bead shifts, held at once); allowed: fewer phases, raise "
                          "[limits] max_memory (or --max-memory), or ask for less")


def _continuum_job(scene: Scene, method: str, times: tuple, centers: tuple,
                   contacts) -> ContinuumJob:
    from continuum.solve import SOLVERS, get_solver
    from continuum.solver import floored_flux

    from .cost import limits_of

    cls = SOLVERS[method]
    opts = dict(scene.solvers[method])
    per_site = opts.pop("cells_per_site") or cls.default_cells_per_site
    if cls.exact:  # point values at the cell centres, which sit on the contacts
        opts.setdefault("sample", "centers")
    # the infinite speed at Y = 0 (p < 1, d0 = 0): every method that takes the floor
    # gets the scene's theta (without it they refuse, UnboundedSpeedError)
    if (scene.outputs["theta"] and scene.delta0 == 0 and scene.p < 1
            and "theta" in cls.takes):
        opts.setdefault("theta", scene.outputs["theta"])
    if "eps" in cls.takes:  # a dispersive model's length scale is the scene's eps
        opts.setdefault("eps", scene.eps)
    solver = get_solver(method, **opts)
    flux = continuum_flux(scene)
    profiles = tuple(initial_profile(scene, c) for c in centers)
    try:  # the floor rule every method applies, checked before any run
        floored_flux(flux, profiles[0], solver.options().get("theta"), method)
    except ValueError as exc:
        raise SceneError(f"{scene.source}: [solvers.{method}] {exc}") from None
    return ContinuumJob(method=method, flux=flux, profiles=profiles,
                        grid=contact_grid(contacts, scene.eps, per_site,
                                          limits_of(scene).max_memory), times=times,
                        options=solver.options(), cells_per_site=per_site)


def _resolved(scene: Scene, sites, center, lattice_job, jobs) -> Scene:
    """``scene`` with every value that determines the result made explicit."""
    changes = {"outputs.phases": scene.outputs["phases"]}
    if lattice_job is not None:
        changes.update({"chain.sites": sites, "solvers.lattice.integrator":
                        lattice_job.integrator, "solvers.lattice.dt": lattice_job.dt})
        if scene.effects["striker"] is None and scene.effects["piston"] is None:
            changes["initial.center"] = center
    for method, cj in jobs.items():
        changes[f"solvers.{method}.cells_per_site"] = cj.cells_per_site
        changes.update({f"solvers.{method}.{k}": v for k, v in cj.options.items()
                        if v is not None})
    resolved = scene.replace(**changes)
    return dataclasses.replace(resolved, source=scene.source)


class _Unbounded(SceneError):
    """A size of the plan past a float: refused by :func:`bound` as by :func:`plan`
    (the bound's sizes are below the plan's, so what overflows there overflows here)."""


def _lattice_time(scene: Scene, t, t_s: float | None, reason: str | None) -> float:
    """The lattice time of the profile time ``t`` (a :class:`~compare.scene.TimeSpec`),
    or a refusal naming ``[outputs] profile_times`` and the value written."""
    written = f'"{t}"' if t.in_ts else f"{t}"
    if t.in_ts and not (t_s is not None and math.isfinite(t_s) and t_s > 0):
        why = (f"at p = {scene.p:g} the flux is linear and the pulse never breaks, so there "
               "is no shock time" if scene.p == 1 else
               f"the predicted shock time is {shown(t_s)}" + (f" ({reason})" if reason else ""))
        raise SceneError(f"{scene.source}: [outputs] profile_times holds {written}, a time "
                         f"in units of the predicted shock time Ts, but {why}; allowed: "
                         "absolute lattice times" + ("" if scene.p == 1 else
                                                     " (or [outputs] theta for a degenerate "
                                                     "prediction)"))
    value = t.resolve(t_s)
    if not math.isfinite(value):
        raise _Unbounded(f"{scene.source}: [outputs] profile_times holds {written}, which "
                         f"overflows a float in lattice time (t = {shown(value)}); allowed: times "
                         "whose lattice time is a finite number")
    return value


def _frame(scene: Scene, t_s: float | None, speed: float, reason: str | None = None) -> dict:
    """The lattice's part of the plan (``lattice``, ``lattice_end``, ``snapshot_times``,
    ``record``, ``stop_at_shock``, ``sites``, ``center``) for the predicted shock time
    ``t_s`` (lattice units) and the pulse's largest characteristic speed ``speed``.

    The end time, the record's rows and the sites never decrease when ``t_s`` or
    ``speed`` grow: lower bounds of the two give lower bounds of the sizes, which is
    how :func:`bound` refuses before the continuum is imported.
    """
    out = scene.outputs
    times = out["profile_times"] or ()
    numerical = out["shock_time"] is True
    snapshots = tuple(sorted({_lattice_time(scene, t, t_s, reason) for t in times}))
    edges = out.get("edges", False)  # measured on the space-time record
    lattice = bool(snapshots or out["spacetime"] or numerical or edges)
    stop_at_shock = numerical and not snapshots and not out["spacetime"]
    end = max(snapshots, default=0.0)
    if numerical and (stop_at_shock or end == 0.0):
        if t_s is None or not math.isfinite(t_s):
            raise SceneError(f"{scene.source}: the numerical shock time needs a finite "
                             f"predicted t_s to bound the search (got {shown(t_s)}); give "
                             "profile_times to set the run's length")
        end = max(end, SHOCK_SEARCH_FACTOR * t_s)
    if lattice and end <= 0.0:
        raise SceneError(f"{scene.source}: [outputs] asks for the lattice but every time is "
                         "0; give a later profile time")
    onset = "onset" in out["scores"]  # found on the space-time record, at `resolution`
    record = (out["resolution"] if (out["spacetime"] or numerical or onset or edges)
              and lattice else None)
    if (out["spacetime"] or edges) and record is not None and end / record > MAX_RECORD:
        record = end / MAX_RECORD

    eps, b = scene.eps, scene.initial["b"]
    width = TAIL_WIDTHS / b
    travel = speed * end * eps * 1.2
    center = scene.initial["center"]
    sites = scene.chain["sites"]
    if sites == "auto":
        span = 2 * width + travel
        if not span / eps < 2.0**63:  # more beads than [chain] sites can say (or inf)
            raise _Unbounded(f"{scene.source}: [chain] sites = \"auto\" needs a chain of "
                             f"{span / eps:.3g} beads for the pulse to travel to t = "
                             f"{end:.6g}, set by {_end_key(scene)}; allowed: an earlier "
                             "time (a chain of fewer than 2^63 beads), or [chain] sites")
        sites = int(math.ceil(span / eps)) + 20
    length = sites * eps
    if center is None:
        center = width if scene.initial["direction"] > 0 else length - width
    return dict(lattice=lattice, lattice_end=end, snapshot_times=snapshots, record=record,
                stop_at_shock=stop_at_shock, sites=sites, center=center)


def _end_key(scene: Scene) -> str:
    times = scene.outputs["profile_times"]
    if times:
        return f"[outputs] profile_times = {_times_written(times)}"
    return f"[outputs] shock_time = true (a search to {SHOCK_SEARCH_FACTOR:g} Ts)"


def _times_written(times) -> str:
    shown_times = [f'"{t}"' if t.in_ts else f"{t}" for t in times[:4]]
    return "[" + ", ".join(shown_times) + (", ...]" if len(times) > 4 else "]")


def bound(scene: Scene, limits=None) -> None:
    """Refuse ``scene`` when lower bounds of its cost, from its numbers alone, are over
    ``limits`` (default: its ``[limits]``): :func:`plan` calls this first,
    so that such a scene is refused before the continuum, scipy or the compiled kernels
    are imported (in well under a second from the command line).

    The bounds: the predicted shock time of a sech pulse (``a > 0``, ``p > 1``) is at
    least ``2 / (sqrt(p) (p - 1) b (delta0 + a)^((p-1)/2))`` (its slope
    ``phi'(Y0) |Y0'|`` is at most ``sqrt(p) (p-1)/2 b (delta0 + a)^((p-1)/2)``, since
    ``|Y0'| <= b Y0``), the largest speed at least ``phi(a)``; the plan's end time,
    record and sites grow with both (:func:`_frame`), and its snapshots
    are at least its distinct absolute times; the continuum grids count nothing; the
    lattice step is at most the one of a short chain holding the strain the real state
    reaches at least (:func:`compare.cost._peak_floor`) with the same masses (a prefix of their
    pattern) and effects, over the methods ``auto`` may choose. Where no bound is known
    (a degenerate shock time, ``p < 1``) that part is left to :func:`compare.cost.check`.
    """
    from .cost import check

    floor = bound_plan(scene)
    if floor is not None:
        check(floor, limits, bound=True)


def bound_plan(scene: Scene) -> Plan | None:
    """The plan of lower bounds :func:`bound` checks (a :class:`~compare.plan.Plan` with
    only its lattice part), or None where no bound is known or no lattice runs."""
    from .cost import shock_time_floor, speed_floor

    out = scene.outputs
    times = out["profile_times"] or ()
    t_s = None
    if scene.p == 1:  # a linear flux never breaks: no time in units of Ts resolves
        for t in times:
            _lattice_time(scene, t, math.inf, None)
    if out["shock_time"] or any(t.in_ts for t in times):
        t_s = shock_time_floor(scene)
        if t_s is None:
            return None
    try:
        frame = _frame(scene, t_s, speed_floor(scene))
    except _Unbounded:  # past a float already with the lower bounds: past it in the plan
        raise
    except SceneError:  # what plan() refuses with its own message, once t_s is known
        return None
    if not frame["lattice"]:
        return None
    frame["snapshot_times"] = tuple(sorted({t.value for t in times if not t.in_ts}))
    return Plan(scene=scene, **frame)


def plan(scene: Scene) -> Plan:
    """The complete, resolved runs that ``scene``'s outputs need (module docstring).

    Raises
    ------
    SceneError
        What no run of the scene can do (the same for ``run`` and ``--dry-run``).
    """
    if not isinstance(scene, Scene):
        raise TypeError(f"`scene` must be a compare.Scene, got {type(scene).__name__}")
    _refusals(scene)
    bound(scene)  # what the scene's numbers alone show to be over budget, refused at once
    out = scene.outputs
    times = out["profile_times"] or ()
    needs_ts = bool(out["shock_time"]) or any(t.in_ts for t in times)
    t_s, degenerate, reason = _predict(scene) if needs_ts else (None, False, None)
    frame = _frame(scene, t_s, _max_speed(scene), reason)
    snapshots, lattice, end = frame["snapshot_times"], frame["lattice"], frame["lattice_end"]
    sites, center, eps = frame["sites"], frame["center"], scene.eps

    from continuum.solve import SOLVERS

    continuum, skipped = {}, {}
    for method in scene.continuum_methods:
        cls = SOLVERS[method]
        usable = [t for t in snapshots if not cls.before_breaking or t_s is None
                  or t <= t_s * (1 + 1e-12)]
        left = [t for t in snapshots if t not in usable]
        if usable:
            continuum[method] = tuple(eps * t for t in usable)
        if left:
            skipped[method] = (tuple(left), "past the predicted shock time; use lax_oleinik "
                               "or a finite-volume method there")
        if not snapshots:
            skipped[method] = ((), "no [outputs] profile_times: nothing to compare")
    scores = tuple(out["scores"]) if continuum else ()
    phases = out["phases"] if scores and lattice else 1
    if not (isinstance(phases, int) and 1 <= phases <= MAX_PHASES):  # a Scene built unchecked
        raise SceneError(f"{scene.source}: [outputs] phases = {shown(phases)} is not allowed; "
                         f"allowed: an integer in [1, {MAX_PHASES}]")
    shifts = tuple(k / phases for k in range(phases))
    fields = dict(prediction=needs_ts, t_s=t_s, degenerate=degenerate, reason=reason,
                  **frame, continuum=continuum, skipped=skipped, scores=scores,
                  phases=phases, shifts=shifts,
                  score_params={n: dict(v) for n, v in (out["score_params"] or {}).items()})
    from .cost import check

    # over its budget (or off the chain): refused before the chain of a huge request is built
    cost = check(Plan(scene=scene, **fields))
    scored = tuple(sorted({T / eps for ts in continuum.values() for T in ts}))
    if phases > 1:  # the other phases' runs, held at once: refused before their states
        _check_phases(scene, phases, cost.memory_bytes,
                      _phase_memory(scene, phases, sites, len(scored), continuum))
    lattice_job = (_lattice_job(scene, sites, center, shifts, snapshots,
                                scored if phases > 1 else (), end, frame["record"],
                                frame["stop_at_shock"])
                   if lattice else None)
    contacts = lattice_job.chain.contacts if lattice_job is not None else None
    jobs = {m: _continuum_job(scene, m, ts, tuple(center + eps * s for s in shifts), contacts)
            for m, ts in continuum.items()} if lattice else {}
    caveats = _caveats(scene, bool(needs_ts or continuum), bool(scores), phases)
    return Plan(scene=_resolved(scene, sites, center, lattice_job, jobs), **fields,
                lattice_job=lattice_job, jobs=jobs, caveats=caveats)
