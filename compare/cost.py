"""What a plan will cost, estimated before anything runs, and the budgets it must fit.

:func:`estimate` turns a :class:`~compare.plan.Plan` into lattice steps, force
evaluations, continuum cells, the size of the space-time record, and upper bounds of
the peak memory and the wall time of ``hertzshock run SCENE --out DIR`` (a fresh
process: the imports, the plan, every lattice and continuum run over every sub-bead
phase, the report's figures and files); :func:`check` refuses a plan over its
:class:`Limits` with a :class:`BudgetError`, one line naming the key that drives the
cost. :func:`compare.plan.plan` calls :func:`check` on every plan, so a scene that
cannot finish is refused in milliseconds, before any array of its size exists.

The estimate is a sum of parts (:attr:`Cost.parts`), each modelled from the numbers
the plan resolved, nothing run: the libraries a run loads (:data:`BASE`), the chain's
arrays and its snapshots, the space-time record and the report's copies of it, the
space-time figure (:data:`FIGURE`), each continuum method's grids, time steps and
compiled steppers (:data:`METHODS`). The lattice step is the one
:func:`lattice.simulate` takes (:func:`lattice.resolve_step`: the integrator's safety
fraction of its stability limit ``h omega_max``, or the scene's ``dt``), computed on
the real initial state when the chain has at most :data:`EXACT_SITES` beads and from
the pulse's peak strain otherwise. The memory parts are bytes any machine needs (the
budget refuses against their sum); the seconds were calibrated on one machine
(:data:`CALIBRATION`, ``docs/robustness.md``): an upper bound on an otherwise idle
machine like it, printed by ``--dry-run``, never used to refuse.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

from .scene import SceneError

__all__ = ["BASE", "CALIBRATION", "DEFAULT_LIMITS", "FIGURE", "METHODS", "BudgetError", "Cost",
           "Limits", "check", "estimate", "limits_of", "log_shock_time_floor",
           "shock_time_floor", "speed_floor", "total"]

#: Chains up to this many beads get their step from the real initial state (about 10 MB).
EXACT_SITES = 100_000
#: Seconds per (force evaluation x contact) and per force evaluation of the lattice:
#: the compiled kernel (integer and half-integer p up to 16) and numpy's power (any
#: other p), measured with Verlet on 200-20000 beads (Intel Xeon @ 2.00GHz), upper
#: bounds on the AMD EPYC of docs/robustness.md (``dsw``'s lattice: 8.3 s estimated,
#: 1.5 s measured); and per continuum cell and step of a method without its own entry
#: in :data:`METHODS` (the largest of theirs).
CALIBRATION = {"compiled": (35e-9, 0.5e-6), "general": (55e-9, 40e-6),
               "continuum_cell_step": 250e-9}
#: What every ``hertzshock run`` holds and spends whatever its size: numpy, numba,
#: scipy, the continuum's registry, matplotlib and xarray loaded, the kernels read from
#: numba's cache, the plan, the report's pages and files (335 to 341 MiB and 3.5 to 5 s
#: of CPU for the smallest built-in scenes, measured; docs/robustness.md), with a
#: margin; each figure adds ``figure_seconds``, each further run in the same process (a
#: sweep's point) ``run_seconds``.
BASE = {"memory": 450 * 2**20, "seconds": 7.5, "figure_seconds": 0.5, "run_seconds": 0.15}
#: The names of the two parts of :attr:`Cost.parts` that a sweep's point does without (it
#: writes no report) and that every run shares (:func:`total`).
LIBRARIES, FIGURES = "the libraries a run loads", "the report's figures"
#: The space-time figure (matplotlib's ``pcolormesh`` rendered to PNG): bytes and seconds
#: per record value (measured: 108-182 B and 0.65-1 us a value, 9e4 to 9e6 values).
FIGURE = {"bytes": 128.0, "seconds": 2e-6}
#: Continuum methods measured on the built-in scenes: seconds per cell and step (or per
#: cell and output time for an exact method, whose cost is "samples"); right-hand sides
#: are counted in the step (``dsw``, CPU time: ``psystem_fv`` 92 ns, ``longwave_pypde``
#: about 150 ns). Steppers compiled per run (py-pde's: one per distinct step, off the
#: solver's clock but not off the wall) add ``compile`` seconds and ``compile_bytes``
#: each (measured: about 5 s and 18 to 31 MiB).
METHODS = {
    "characteristics": {"cell_step": 20e-6},
    "lax_oleinik": {"cell_step": 20e-6},
    "psystem_fv": {"cell_step": 150e-9},
    "longwave_pypde": {"cell_step": 250e-9, "compile": 8.0, "compile_bytes": 48 * 2**20},
    "pypde": {"cell_step": 250e-9, "compile": 8.0, "compile_bytes": 48 * 2**20},
}
_BYTES = 8  # float64


class BudgetError(SceneError):
    """A plan over its budget: the message names the driving key and the estimate."""


@dataclass(frozen=True, kw_only=True)
class Limits:
    """The budgets of one run.

    Attributes
    ----------
    max_memory : int
        Bytes the run may hold at once: the peak resident set of the process, refused
        against the estimate (:attr:`Cost.memory_bytes`: the libraries, the chain, its
        snapshots and record and the report's copies, the space-time figure, the
        continuum fields and compiled steppers).
    max_steps : int
        Lattice time steps.
    """

    max_memory: int = 4 * 2**30
    max_steps: int = 100_000_000


#: The defaults: 4 GiB, 10^8 lattice steps (minutes to hours on one core).
DEFAULT_LIMITS = Limits()


@dataclass(frozen=True, kw_only=True)
class Cost:
    """The estimated cost of a plan (see the module docstring).

    Attributes
    ----------
    beads, contacts : int
    integrator : str or None
        The lattice integrator (None: no lattice run).
    dt : float or None
        Its step (None: adaptive or no lattice).
    steps, force_evaluations : float
        Lattice steps (at least one per stored time) and force evaluations (floats: an
        impossible request is a number, not an overflow).
    snapshots, record_rows : int
        Stored profiles and rows of the space-time record.
    record_bytes : float
        Size of the space-time record.
    cells : float
        Continuum cells over every method.
    memory_bytes : float
        Upper bound of the run's peak memory (resident set).
    seconds : float
        Upper bound of the run's wall time on a machine like the calibration's.
    drivers : dict
        Cost -> the scene key that drives it (``"steps"``, ``"memory"``).
    parts : dict
        What the run spends, part by part: name -> (bytes, seconds); ``memory_bytes``
        and ``seconds`` are their sums.
    """

    beads: int = 0
    contacts: int = 0
    integrator: str | None = None
    dt: float | None = None
    steps: float = 0.0
    force_evaluations: float = 0.0
    snapshots: int = 0
    record_rows: float = 0.0
    record_bytes: float = 0.0
    cells: float = 0.0
    memory_bytes: float = 0.0
    seconds: float = 0.0
    drivers: dict | None = None
    parts: dict | None = None

    def dominant(self, index: int) -> tuple[str, float]:
        """The largest part of the memory (``index`` 0) or of the wall time (1): (its
        name, its size)."""
        parts = self.parts or {"the run": (self.memory_bytes, self.seconds)}
        name = max(parts, key=lambda k: parts[k][index])
        return name, parts[name][index]

    def describe(self) -> str:
        """One line for ``--dry-run``: the sizes, then the two bounds and the part that
        dominates each."""
        parts = [f"{self.beads} beads"]
        if self.integrator is not None:
            dt = "adaptive" if self.dt is None else f"dt = {self.dt:.3g}"
            parts += [f"{self.integrator} {dt}", f"{self.steps:.3g} steps",
                      f"{self.force_evaluations:.3g} force evaluations"]
        if self.record_rows:
            parts.append(f"record {self.record_rows:.3g} rows ({_size(self.record_bytes)})")
        if self.cells:
            parts.append(f"{self.cells:.3g} continuum cells")
        mem, mem_part = self.dominant(0)
        parts.append(f"memory <= {_size(self.memory_bytes)} (dominated by {mem}: "
                     f"{_size(mem_part)})")
        if self.seconds:
            wall, wall_part = self.dominant(1)
            parts.append(f"wall <= {_seconds(self.seconds)} (dominated by {wall}: "
                         f"{_seconds(wall_part)})")
        return "cost: " + ", ".join(parts) + " (estimated before running)"


def _size(n: float) -> str:
    for unit, scale in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n:.0f} B"


def _seconds(s: float) -> str:
    if s < 60:
        return f"{s:.2g} s"
    if s < 3 * 3600:
        return f"{s / 60:.3g} min"
    if s < 3 * 86400:
        return f"{s / 3600:.3g} h"
    return f"{s / 86400:.3g} days"


def _end_key(pl) -> str:
    out = pl.scene.outputs
    if pl.stop_at_shock or (out["shock_time"] is True and not pl.snapshot_times):
        return f"[outputs] shock_time = true (a search to {pl.lattice_end:.3g})"
    return f"[outputs] profile_times (up to t = {pl.lattice_end:.3g})"


def _sites_key(pl) -> str:
    sites = pl.scene.chain["sites"]
    if sites == "auto":
        return f"[chain] sites = \"auto\" ({pl.sites} beads, set by {_end_key(pl)})"
    return f"[chain] sites = {sites}"


def _stiffness_key(pl, omega_from_mass: float) -> str:
    s, fx = pl.scene, pl.scene.effects
    lattice = s.solvers.get("lattice", {})
    if lattice.get("dt") is not None:
        return f"[solvers.lattice] dt = {lattice['dt']!r}"
    if fx["masses"] is not None and omega_from_mass > 10:
        return f"[effects] masses = {list(fx['masses'])!r}"
    if fx["striker"] is not None:
        return f"[effects] striker velocity = {fx['striker']['velocity']!r}"
    return (f"[material] p = {s.p:g} with [initial] a = {s.initial['a']:g}, delta0 = "
            f"{s.delta0:g} (stiffness p (delta0 + y)^(p-1))")


def _lattice_step(pl, bound: bool = False):
    """(integrator name, its step, force evaluations per step, the least mass) for the
    plan's chain; with ``bound``, a step no smaller than the plan's (see
    :func:`compare.plan.bound`), or None where no such step is known."""
    import numpy as np

    from lattice import INTEGRATORS, Chain, Hertz, State, resolve_step

    s = pl.scene
    opts = s.solvers.get("lattice", {"integrator": "auto", "dt": None})
    fx = s.effects
    if bound and s.p < 1:  # the stiffness grows as the strain falls: no bound from a peak
        return None
    if pl.sites <= EXACT_SITES and not bound:
        from .bridge import build_chain, initial_state

        with np.errstate(over="ignore", invalid="ignore", under="ignore"):
            chain = build_chain(s, pl.sites)
            state = initial_state(s, chain, pl.center)
    else:  # the peak strain on a short chain with the same law, masses and effects
        law = Hertz(p=s.p, delta0=s.delta0, contact_loss=fx["contact_loss"])
        n = min(64, pl.sites) if bound else 64  # bound: a prefix of the masses' pattern
        masses = None if fx["masses"] is None else np.resize(np.array(fx["masses"]), n)
        chain = Chain(law=law, sites=n, boundary="fixed", masses=masses,
                      damping=fx["damping"])
        y0 = np.zeros(n + 1)
        y0[n // 2] = _peak_floor(s) if bound else s.initial["a"]
        state = (State.striker(chain, fx["striker"]["velocity"], 0) if fx["striker"]
                 else State.piston(chain, fx["piston"]["velocity"]) if fx["piston"] and bound
                 else State.from_strain(chain, y0))
    # bound: the largest step of the methods "auto" may choose (the choice reads the state)
    names = ((opts["integrator"],) if not bound or opts["integrator"] != "auto" or
             fx["damping"] else ("verlet", "blanes_moan4"))
    with np.errstate(over="ignore", invalid="ignore"):
        steps = []
        for name in names:
            try:
                steps.append(resolve_step(chain, state, name, opts["dt"]))
            except ValueError as exc:  # worded as the planner words it (one refusal)
                if bound:
                    return None
                raise SceneError(f"{s.source}: [solvers.lattice] {exc}") from None
    if any(dt is None for _, dt in steps):
        integ, dt = next((i, dt) for i, dt in steps if dt is None)
    else:
        integ, dt = max(steps, key=lambda step: step[1])
    name = integ.name
    cls = INTEGRATORS[name]
    stages = len(cls.a) if dt is not None else 12  # DOP853: 12 stages a step
    return name, dt, stages, float(np.min(chain.mass))


def _peak_floor(scene) -> float:
    """A strain the real initial state reaches at least at one contact: the sech pulse
    on the chain has a contact within one spacing of its centre, at ``a sech(b eps)``
    or more; a step has ``a`` behind it and ``right`` ahead; else 0 (a striker or
    piston state has no strain)."""
    ini, fx = scene.initial, scene.effects
    if fx["striker"] is not None or fx["piston"] is not None:
        return 0.0
    if ini["profile"] == "sech" and ini["a"] > 0:
        return ini["a"] / math.cosh(min(ini["b"] * scene.eps, 700.0))
    if ini["profile"] == "step":
        return max(ini["a"], ini["right"], 0.0)
    return 0.0


def _speed(scene) -> float:
    """An upper bound of the continuum's characteristic speed ``phi`` over the states a
    run reaches: the initial ones, twice the amplitude (the long-wave model's bound for
    dispersive overshoots) and, for ``p < 1`` (speed falling with the strain), the floor
    ``theta a`` or zero strain; 1 where none is finite."""
    d0, p, ini = scene.delta0, scene.p, scene.initial
    top = max(abs(ini["a"]), abs(ini.get("right", 0.0)))
    ys = [ini["a"], ini.get("right", 0.0), 2.0 * top, 0.0,
          (scene.outputs["theta"] or 1e-3) * abs(ini["a"])]
    speeds = []
    for y in ys:
        x = d0 + y
        if x > 0:
            log_phi = 0.5 * math.log(p) + 0.5 * (p - 1) * math.log(x)
            if log_phi < 700.0:
                speeds.append(math.exp(log_phi))
    return max(speeds, default=1.0)


def _intervals(times) -> int:
    """Distinct stepping intervals of a fixed-step run to ``times`` (one compiled stepper
    each, at most)."""
    t_now, n = 0.0, 0
    for t in times:
        if t > t_now:
            n, t_now = n + 1, t
    return n


def _continuum_parts(pl, contacts: int, record_rows: float) -> tuple[dict, float, float]:
    """Each continuum method's (bytes, seconds) over the plan's phases (name -> part),
    the cells over every method and the bytes of their fields."""
    from continuum.solve import SOLVERS  # a plan with continuum jobs has loaded it

    s = pl.scene
    phases = max(1, int(pl.phases))
    onset = "onset" in pl.scores and pl.record is not None
    parts, cells, field_bytes = {}, 0.0, 0.0
    speed = _speed(s)
    for method, times in pl.continuum.items():
        cls = SOLVERS[method]
        opts = s.solvers[method]
        per_site = opts.get("cells_per_site") or cls.default_cells_per_site
        n = float(per_site * contacts)
        cells += n
        # strain, velocity and the aligned copy per stored time, and the grid's arrays,
        # of phase 0 (the other phases' states and fields: compare.plan's phases check)
        fields = 3.0 * n * len(times) * _BYTES + 8.0 * n * _BYTES
        if onset:  # solved at every record time (an exact method at every 8th first)
            fields += (1.0 if not cls.exact else 0.25) * 2.0 * n * record_rows * _BYTES
        field_bytes += fields
        model = METHODS.get(method, {})
        per = model.get("cell_step", CALIBRATION["continuum_cell_step"])
        end = max(times, default=0.0)
        # the onset's run (phase 0) goes to the record's end, landing on every row
        onset_end = s.eps * pl.lattice_end if onset else 0.0
        onset_rows = record_rows if onset else 0.0
        if cls.cost == "steps":
            cfl = opts.get("cfl") or getattr(cls, "cfl", None) or 0.5
            rate = speed / (cfl * s.eps / per_site)  # steps per unit of continuum time
            steps = end * rate + len(times)
            extra = onset_end * rate + onset_rows if onset else 0.0
        else:  # exact: each cell at each stored time
            steps, extra = float(len(times)), onset_rows
        seconds = (phases * steps + extra) * n * per
        compiles = phases * _intervals(times) if "compile" in model else 0
        seconds += compiles * model.get("compile", 0.0)
        memory = fields + compiles * model.get("compile_bytes", 0.0)
        unit = "steps" if cls.cost == "steps" else "times"
        what = f"{n:.3g} cells x {steps:.3g} {unit} x {phases} phases"
        if compiles:
            what += f", {compiles} compiled steppers"
        parts[f"continuum {method} ({what})"] = (memory, seconds)
    return parts, cells, field_bytes


def _figures(pl) -> int:
    """The report's figures: profiles, space-time, scores (each when it has data)."""
    return (bool(pl.snapshot_times) + (pl.record is not None)
            + bool(pl.scores and pl.continuum))


def estimate(pl, limits: Limits | None = None, bound: bool = False) -> Cost:
    """The :class:`Cost` of the plan ``pl`` (nothing is run; milliseconds).

    With ``limits``, a plan over the memory budget stops at the memory estimate (no
    lattice step: nothing of the chain's size is built for a refusal). With ``bound``,
    ``pl`` holds lower bounds of the plan's sizes (:func:`compare.plan.bound`) and so
    does the cost: the lattice step is an upper bound of the real one, found on a short
    chain, and the wall time is not estimated.

    Raises
    ------
    BudgetError
        When no step size exists (the stability limit is not a finite number).
    """
    s = pl.scene
    beads = int(pl.sites)
    contacts = beads + 1
    drivers = {}
    name = dt = None
    steps = fevals = 0.0
    rows = 0.0
    snaps = len(pl.snapshot_times)
    # memory first: its refusal must come before any array of the chain's size exists
    state_bytes = 12.0 * contacts * _BYTES  # u, v, y, f, masses, work arrays
    snap_bytes = snaps * (2 * contacts) * _BYTES
    if pl.record:
        rows = math.floor(pl.lattice_end / pl.record) + 1
    record_bytes = rows * contacts * _BYTES
    values = rows * contacts if pl.record is not None else 0.0
    figures = _figures(pl)
    parts = {
        LIBRARIES: (float(BASE["memory"]), BASE["seconds"]),
        "the chain": (state_bytes, 0.0),
        "the snapshots": (2.0 * snap_bytes, 0.0),
        # the run's buffer and its array, then the report's copy (fields.nc)
        "the space-time record": (3.0 * record_bytes, 0.0),
        f"{FIGURES} ({figures}; the space-time one of {values:.3g} values)": (
            FIGURE["bytes"] * values,
            figures * BASE["figure_seconds"] + FIGURE["seconds"] * values)}
    method_parts, cells, _ = (_continuum_parts(pl, contacts, rows) if pl.continuum
                                       else ({}, 0.0, 0.0))
    parts.update(method_parts)
    memory = sum(m for m, _ in parts.values())
    keys = {
        "the space-time record": f"[outputs] resolution = {s.outputs['resolution']:g} (a "
                                 f"record of {rows:.3g} rows x {contacts} contacts)",
        "the snapshots": f"[outputs] profile_times ({snaps} profiles x {contacts} contacts)",
        "the chain": _sites_key(pl),
        LIBRARIES: f"the libraries every run loads ({_size(BASE['memory'])})"}
    biggest = max(parts, key=lambda k: parts[k][0])
    drivers["memory"] = keys.get(biggest, keys["the space-time record"]
                                 if biggest.startswith(FIGURES) else
                                 f"[solvers.<method>] cells_per_site ({cells:.3g} "
                                 "continuum cells)")
    cost = Cost(beads=beads, contacts=contacts, snapshots=snaps, record_rows=rows,
                record_bytes=record_bytes, cells=cells, memory_bytes=memory,
                drivers=drivers, parts=parts)
    if not pl.lattice or (limits is not None and memory > limits.max_memory):
        return dataclasses.replace(cost, seconds=sum(w for _, w in parts.values())
                                   if not bound else 0.0)
    step = _lattice_step(pl, bound)
    if step is None:  # bound: no step known
        return cost
    name, dt, stages, m_min = step
    landings = snaps + rows
    if dt is None:  # adaptive: about one step per 1/omega, a rough count
        steps = max(pl.lattice_end, float(landings))
    elif dt <= 0 or not math.isfinite(dt):
        raise BudgetError(f"{s.source}: no lattice step exists: dt = {dt!r} "
                          f"({_stiffness_key(pl, 1 / math.sqrt(m_min))})")
    else:
        steps = max(pl.lattice_end / dt, float(landings))
    fevals = steps * stages
    seconds = 0.0
    if not bound:
        from lattice._kernels import P_GENERAL, exponent_mode

        per_contact, per_eval = CALIBRATION[
            "general" if exponent_mode(s.p)[0] == P_GENERAL else "compiled"]
        # the other phases run to the last scored time, with the same step
        scored = max((max(ts, default=0.0) / s.eps for ts in pl.continuum.values()),
                     default=0.0)
        more = (max(1, int(pl.phases)) - 1) * stages * (
            scored / dt if dt is not None else scored)
        lattice = (fevals + more) * (contacts * per_contact + per_eval)
        parts[f"the lattice ({fevals + more:.3g} force evaluations)"] = (0.0, lattice)
        seconds = sum(w for _, w in parts.values())
    drivers["steps"] = (f"dt = {dt:.3g}" if dt is not None else "adaptive steps") + (
        f" set by {_stiffness_key(pl, 1 / math.sqrt(m_min))}, over {_end_key(pl)}")
    return Cost(beads=beads, contacts=contacts, integrator=name, dt=dt, steps=steps,
                force_evaluations=fevals, snapshots=snaps, record_rows=rows,
                record_bytes=record_bytes, cells=cells, memory_bytes=memory,
                seconds=seconds, drivers=drivers, parts=parts)


def total(costs, keep: bool = False, report=False, figures: int = 1) -> Cost:
    """The cost of the plans ``costs`` (their :class:`Cost`) run one after another in one
    process, as a sweep on one worker or ``reproduce`` does: the libraries once, every
    run's seconds and its bookkeeping (:data:`BASE` ``"run_seconds"``: the plan, the
    shock times from the record, the point's record), the largest run's memory
    (``keep``: every run's, for results kept until the end, as ``reproduce`` keeps its
    panels) and the command's own report of ``figures`` figures. ``report`` (one bool, or
    one per cost): the run draws its own report's figures; else (a sweep's point) they
    are left out.
    """
    costs = list(costs)
    reports = [report] * len(costs) if isinstance(report, bool) else list(report)
    memory, seconds = [], 0.0
    for c, drawn in zip(costs, reports, strict=True):
        parts = {k: v for k, v in (c.parts or {}).items()
                 if k != LIBRARIES and (drawn or not k.startswith(FIGURES))}
        memory.append(sum(m for m, _ in parts.values()))
        seconds += sum(w for _, w in parts.values()) + BASE["run_seconds"]
    runs = sum(memory) if keep else max(memory, default=0.0)
    parts = {LIBRARIES: (float(BASE["memory"]), BASE["seconds"]),
             f"the {len(costs)} runs": (runs, seconds),
             f"{FIGURES} ({figures})": (0.0, figures * BASE["figure_seconds"])}
    return Cost(beads=max((c.beads for c in costs), default=0),
                contacts=max((c.contacts for c in costs), default=0),
                steps=sum(c.steps for c in costs),
                force_evaluations=sum(c.force_evaluations for c in costs),
                cells=sum(c.cells for c in costs), memory_bytes=BASE["memory"] + runs,
                seconds=sum(w for _, w in parts.values()), parts=parts)


def limits_of(scene) -> Limits:
    """The scene's ``[limits]`` table as :class:`Limits` (defaults where absent)."""
    table = getattr(scene, "limits", None) or {}
    return Limits(max_memory=table.get("max_memory") or DEFAULT_LIMITS.max_memory,
                  max_steps=table.get("max_steps") or DEFAULT_LIMITS.max_steps)


def check(pl, limits: Limits | None = None, bound: bool = False) -> Cost:
    """The plan's :class:`Cost`, or a :class:`BudgetError` when it is over ``limits``
    (default: the scene's ``[limits]``); also refuses a pulse that is not on the chain.
    With ``bound`` (:func:`compare.plan.bound`), ``pl`` holds lower bounds and the
    refusal says "at least"."""
    s = pl.scene
    limits = limits_of(s) if limits is None else limits
    _check_geometry(pl, exact=not bound or s.chain["sites"] != "auto")
    cost = estimate(pl, limits, bound)
    about = "at least" if bound else "about"
    if cost.memory_bytes > limits.max_memory:
        raise BudgetError(f"{s.source}: needs {about} {_size(cost.memory_bytes)} of memory, "
                          f"over the budget {_size(limits.max_memory)}: driven by "
                          f"{cost.drivers['memory']}; allowed: raise [limits] max_memory "
                          "(or --max-memory), or ask for less")
    if cost.steps > limits.max_steps:
        raise BudgetError(f"{s.source}: needs {about} {cost.steps:.3g} lattice steps, over "
                          f"the budget {limits.max_steps:.3g}: {cost.drivers['steps']}; "
                          "allowed: raise [limits] max_steps (or --max-steps), or ask for "
                          "less")
    return cost


def log_shock_time_floor(p: float, delta0: float, a: float, b: float) -> float | None:
    """The natural log of a lower bound of the predicted shock time ``T_s`` (continuum
    time) of the sech pulse ``a sech(b X)``: ``2 / (sqrt(p) (p - 1) b (delta0 +
    a)^((p-1)/2))`` (see :func:`compare.plan.bound`), for ``a > 0``, ``p > 1``; else None. In logs:
    the bound itself may be beyond a float."""
    if not (a > 0 and p > 1 and b > 0 and delta0 >= 0):
        return None
    return (math.log(2.0) - 0.5 * math.log(p) - math.log(p - 1) - math.log(b)
            - 0.5 * (p - 1) * math.log(delta0 + a))


def shock_time_floor(scene) -> float | None:
    """A lower bound of the predicted shock time in lattice units (see :func:`compare.plan.bound`),
    or None where none is known."""
    ini = scene.initial
    if ini["profile"] != "sech":
        return None
    log_t = log_shock_time_floor(scene.p, scene.delta0, ini["a"], ini["b"])
    if log_t is None or not -700.0 < log_t - math.log(scene.eps) < 700.0:
        return None
    return math.exp(log_t - math.log(scene.eps)) * (1 - 1e-9)  # below its rounding too


def speed_floor(scene) -> float:
    """A lower bound of the planner's largest speed: ``phi(a) = sqrt(p) (delta0 +
    a)^((p-1)/2)`` where finite, else 0."""
    x = scene.delta0 + scene.initial["a"]
    if not x > 0:
        return 0.0
    log_phi = 0.5 * math.log(scene.p) + 0.5 * (scene.p - 1) * math.log(x)
    return math.exp(log_phi) * (1 - 1e-9) if log_phi < 700.0 else 0.0


def _check_geometry(pl, exact: bool = True) -> None:
    """The pulse must lie on the chain (else every score compares zeros) and be wider
    than a bead (else the continuum it is compared with does not describe it). Not
    ``exact`` (the chain's length is a lower bound), only a centre below 0 is refused."""
    s = pl.scene
    if not pl.lattice or s.effects["striker"] or s.effects["piston"]:
        return
    b, eps = s.initial["b"], s.eps
    if b * eps > 1.0:
        raise SceneError(f"{s.source}: the pulse is narrower than a bead: [initial] b = "
                         f"{b:g} gives a half-width 1/b = {1 / b:.3g} < eps = {eps:g} (the "
                         "bead spacing in X), where the quasi-continuum does not describe "
                         "the chain; allowed: b * eps <= 1")
    if s.initial["profile"] != "sech":
        return
    length = pl.sites * s.eps
    if not 0.0 <= pl.center <= length and (exact or pl.center < 0.0):
        key = ("[initial] center = " + f"{s.initial['center']:g}"
               if s.initial["center"] is not None else
               f"[chain] sites = {s.chain['sites']} (the automatic centre is "
               f"{pl.center:g})")
        span = f"{length:g}" if exact else "its end"
        raise SceneError(f"{s.source}: the pulse (centre X = {pl.center:g}) is not on the "
                         f"chain (X from 0 to {span}): {key}; allowed: a centre "
                         f"inside the chain, or more sites")
