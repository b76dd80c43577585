r"""Run a chain: :func:`simulate` and its result, :class:`LatticeRun`.

Only the requested snapshot times are stored, plus (if asked) a space-time record
decimated in time.  A ``stop`` event, checked at a stated interval, may end the run
early (a shock detector, for instance); a run that meets a non-finite value raises
:class:`~lattice.errors.NonFiniteError` and never returns NaN.
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import asdict, dataclass, field

import numpy as np

from . import _kernels as K
from . import _validate as check
from .chain import BOUNDARIES, Chain
from .errors import IncompleteRunError, NonFiniteError, TooLargeError
from .integrators import Composition
from .laws import Hertz
from .stability import resolve_step
from .state import State

__all__ = ["ENERGY_SAMPLES", "MAX_MEMORY", "MAX_STEPS", "LatticeRun", "RunStats", "simulate"]

#: Steps between two finiteness checks of a fixed-step run.
CHECK_EVERY = 4096
#: Default step budget of one run (``simulate(max_steps=...)``): generous, 1e8 steps is
#: hours of compute at a thousand beads; it turns a run whose cost was misjudged (a tiny
#: ``dt``, a far end time) into an :class:`~lattice.errors.IncompleteRunError`, never a
#: hang.  A ``dop853`` step counts as one (its 12 force evaluations as 12 / 12).
MAX_STEPS = 100_000_000
#: Force evaluations of one DOP853 step (its budget is counted in evaluations).
DOP853_STAGES = 12
#: The energy error of a run is sampled at every snapshot and at about this many of
#: its other landing times (record and stop-check times, evenly strided): one sample
#: costs a potential evaluation over the chain, about 0.3 ms at 2000 contacts.
ENERGY_SAMPLES = 512
#: The drift's standard error is that of the slope fitted to this many block means of
#: the samples (consecutive samples of an energy error are correlated: the slope's
#: naive standard error was 3-10x too small on the runs of docs/lattice.md).
DRIFT_BLOCKS = 20
#: Default memory cap of one run (``simulate(max_memory=...)``), in bytes: what its
#: snapshots, record and landing times would hold is counted from their numbers before
#: any is made, and a run over the cap is refused (:class:`~lattice.errors.TooLargeError`).
MAX_MEMORY = 4 * 2**30
#: Bytes a run holds per stored snapshot beyond its numbers (the strain and velocity
#: arrays' headers, the time and energy as Python floats, the entries of the lookup
#: sets and lists, the requested time in ``meta``), per record row and per landing of
#: a ``stop`` check: rounded up from ``sys.getsizeof`` of each.
SNAPSHOT_OVERHEAD, RECORD_OVERHEAD, LANDING_OVERHEAD = 450, 300, 150


@dataclass(frozen=True)
class RunStats:
    r"""What a run cost (steps, force evaluations, wall seconds, compile time excluded)
    and how well it kept its energy.

    The energy error is relative, :math:`e(t) = (H(t) - H(0)) / H_0` with
    :math:`H_0 = K(0) + \sum_n |W(y_n(0))|` (the initial kinetic energy plus the
    magnitudes of the contact potentials: :math:`H(0)` itself for every law whose
    potential is non-negative, and never a near-zero difference), sampled at the
    snapshots and at up to :data:`ENERGY_SAMPLES` other landing times.

    Attributes
    ----------
    energy_error : float or None
        :math:`\max_t |e(t)|` over the samples; ``None`` where the check does not apply.
    energy_drift : float or None
        Least-squares slope of :math:`e(t)` against ``t`` over the samples (per unit
        lattice time); ``energy_drift_stderr`` its standard error, that of the slope
        fitted to :data:`DRIFT_BLOCKS` block means of the samples (which are correlated
        in time); a drift within a few standard errors of zero is within the error's
        own fluctuation.
    energy_samples : int
        Number of samples behind both.
    energy_check : str
        ``"conservative"`` (the chain's energy is a constant of the motion) or why the
        check does not apply: a dashpot (``damping > 0``) dissipates energy and a
        piston works on the chain, and neither work is tracked.
    """

    steps: int
    force_evaluations: int
    wall_seconds: float
    integrator: str
    dt: float | None
    stopped_early: bool = False
    stop_time: float | None = None
    energy_error: float | None = None
    energy_drift: float | None = None
    energy_drift_stderr: float | None = None
    energy_samples: int = 0
    energy_check: str = "not recorded"


@dataclass(frozen=True, eq=False)
class LatticeRun:
    r"""Snapshots of a chain run.

    Attributes
    ----------
    t : ndarray, shape (n_t,)
        Snapshot times reached (all requested times unless ``stats.stopped_early``).
    n : ndarray, shape (n_contacts,)
        Contact indices; contact ``n`` joins beads ``n-1`` and ``n``.
    strain : ndarray, shape (n_t, n_contacts)
        :math:`y_n(t)`, positive in compression.
    velocity : ndarray, shape (n_t, sites)
        Bead velocities.
    energy : ndarray, shape (n_t,)
        :math:`H = \sum m v^2/2 + \sum W(y)` at each snapshot.
    record_t, record_strain : ndarray or None
        The decimated space-time record, shapes (n_r,) and (n_r, n_contacts).
    stats : RunStats
    meta : dict
        Everything needed to rerun: chain, state kind, integrator and its options, and
        ``initial_state``: the boundary data (``kind``, ``walls``, ``piston_velocity``,
        ``winding``) and the initial data as arrays (``strain``, ``displacement``,
        ``velocity``).
    """

    t: np.ndarray
    n: np.ndarray
    strain: np.ndarray
    velocity: np.ndarray
    energy: np.ndarray
    stats: RunStats
    meta: dict = field(repr=False)
    record_t: np.ndarray | None = field(default=None, repr=False)
    record_strain: np.ndarray | None = field(default=None, repr=False)

    def __repr__(self) -> str:
        s = self.stats
        dt = "adaptive" if s.dt is None else f"dt={float(s.dt):.3g}"
        end = f"{float(self.t[-1]):.4g}" if self.t.size else "-"
        return (f"<LatticeRun {self.t.size} snapshots x {self.n.size} contacts, "
                f"t <= {end}, {s.integrator} {dt}, {s.steps} steps, "
                f"{s.wall_seconds:.3g} s>")

    def _repr_html_(self) -> str:
        s, law = self.stats, self.meta.get("chain", {})
        rows = [("snapshots", f"{self.t.size} (t = {_times(self.t)})"),
                ("contacts", self.n.size),
                ("chain", f"{law.get('law', '?')} {law.get('law_params', '')}, "
                          f"{law.get('boundary', '?')} ends"),
                ("integrator", f"{s.integrator}, dt = {s.dt}"),
                ("cost", f"{s.steps} steps, {s.force_evaluations} force evaluations, "
                         f"{s.wall_seconds:.3g} s"),
                ("energy error", f"{s.energy_error:.3g} (drift {s.energy_drift:+.3g} per "
                                 "unit time)" if s.energy_error is not None
                 else s.energy_check),
                ("space-time record", "none" if self.record_t is None
                 else f"{self.record_t.size} times")]
        return _html_table("LatticeRun", rows)

    def to_xarray(self):
        """An ``xarray.Dataset`` with dims (t, n) (and (t_record, n) for the record).

        Every variable has ``units`` (``"1"``: nondimensional chain units) and
        ``long_name``; the initial state is data (``initial_strain``,
        ``initial_displacement``, ``initial_velocity``); the cost (``stats_*``) and the
        provenance (``chain_*``, ``integrator_*``, ...) are typed attributes.
        """
        import xarray as xr

        def nd(what):
            return {"units": "1", "long_name": what}

        data = {
            "strain": (("t", "n"), self.strain, nd("contact strain y_n (positive in "
                                                    "compression)")),
            "velocity": (("t", "bead"), self.velocity, nd("bead velocity")),
            "energy": (("t",), self.energy, nd("total energy")),
        }
        coords = {"t": ("t", self.t, nd("lattice time t")),
                  "n": ("n", self.n, nd("contact index n")),
                  "bead": ("bead", np.arange(self.velocity.shape[1]), nd("bead index"))}
        if self.record_t is not None:
            data["record_strain"] = (("t_record", "n"), self.record_strain,
                                     nd("contact strain y_n on the space-time record"))
            coords["t_record"] = ("t_record", self.record_t, nd("lattice time t of the record"))
        meta = dict(self.meta)
        initial = meta.pop("initial_state", None) or {}
        for key, dim in (("strain", "n"), ("displacement", "bead"), ("velocity", "bead")):
            if isinstance(initial, dict) and initial.get(key) is not None:
                data[f"initial_{key}"] = ((dim,), np.asarray(initial[key]),
                                          nd(f"initial {key} at t = 0"))
        attrs = {"source": "lattice", **_typed_attrs("stats", asdict(self.stats))}
        for key, value in meta.items():
            attrs.update(_typed_attrs(key, value))
        if isinstance(initial, dict):
            attrs.update(_typed_attrs("initial_state", {
                k: v for k, v in initial.items()
                if k not in ("strain", "displacement", "velocity")}))
        return xr.Dataset(data, coords=coords, attrs=attrs)


def _times(t: np.ndarray) -> str:
    shown = ", ".join(f"{float(x):.4g}" for x in t[:6])
    return shown + (", ..." if t.size > 6 else "")


def _html_table(title: str, rows) -> str:
    """A small two-column HTML table (the Jupyter view)."""
    import html

    body = "".join(f"<tr><th style='text-align:left'>{html.escape(str(k))}</th>"
                   f"<td style='text-align:left'>{html.escape(str(v))}</td></tr>"
                   for k, v in rows)
    return f"<table><caption>{html.escape(title)}</caption>{body}</table>"


def _typed_attrs(prefix: str, value) -> dict:
    """NetCDF-ready attributes ``prefix`` (or ``prefix_key`` for each key of a dict, one
    level deep): numbers and strings as themselves, booleans as 0/1, numeric sequences
    as arrays, None left out, anything else as its ``str``."""
    if isinstance(value, dict):
        out = {}
        for key, v in value.items():
            out.update(_typed_attrs(f"{prefix}_{key}", v) if not isinstance(v, dict)
                       else {f"{prefix}_{key}_{k}": _attr(x) for k, x in v.items()
                             if x is not None})
        return out
    return {} if value is None else {prefix: _attr(value)}


def _attr(v):
    if isinstance(v, bool | np.bool_):
        return np.int8(v)
    if isinstance(v, int | float | np.number | str):
        return v
    if isinstance(v, list | tuple | np.ndarray) and len(v) and all(
            isinstance(x, int | float | np.number) and not isinstance(x, bool) for x in v):
        return np.asarray(v, dtype=float)
    return str(v)


class _System:
    """The mutable state of a run and the kernel calls on it (internal)."""

    def __init__(self, chain: Chain, state: State):
        law = chain.law
        self.chain, self.law = chain, law
        self.code, (c0, c1, _) = law.kernel
        self.c0, self.c1 = c0, c1
        self.pmode, self.k = K.P_INTEGER, 0
        if isinstance(law, Hertz):
            self.pmode, self.k = K.exponent_mode(law.p)
        self.bc = BOUNDARIES[chain.boundary]
        self.u, self.v = state.u.copy(), state.v.copy()
        self.wl0, self.wr = state.walls
        self.vp, self.winding = state.piston_velocity, state.winding
        self.invm = None if chain.masses is None else 1.0 / np.asarray(chain.masses)
        self.gamma = chain.damping
        n = chain.sites
        self.y = np.empty(n + 1)
        self.f = np.empty(n + 1)
        self.steps_done = 0
        self.t_checked = 0.0
        self.max_steps = MAX_STEPS
        self.rhs_calls = 0
        self.refresh_forces(0.0)

    def wall(self, t):
        return self.wl0 + self.vp * t

    def refresh_forces(self, t):
        """Recompute the forces of the current displacements (first same as last)."""
        K.strains(self.u, self.y, self.bc, self.wall(t), self.wr, self.winding)
        K.forces(self.code, self.pmode, self.k, self.c0, self.c1, self.y, self.f, 0,
                 self.y.size)
        K.close_ends(self.bc, self.code, self.f)

    def compiled_steps(self, a, b, h, n, t0):
        K.advance(self.u, self.v, self.f, self.y, self.invm, a, b, h, n, t0, self.bc,
                  self.wl0, self.vp, self.wr, self.winding, self.code, self.pmode, self.k,
                  self.c0, self.c1, self.gamma)

    def rhs(self, t, z):
        self.rhs_calls += 1
        if self.rhs_calls > DOP853_STAGES * (self.max_steps + 1):
            raise IncompleteRunError(
                f"dop853 exceeded the step budget `max_steps` = {self.max_steps} "
                f"({self.rhs_calls} force evaluations, {DOP853_STAGES} a step) at "
                f"t = {t:.6g}; raise `max_steps`, loosen `rtol`, or use a fixed-step "
                "integrator")
        n = self.u.size
        acc = K.acceleration(z[:n], z[n:], self.y, self.f, self.invm, self.bc, self.wall(t),
                             self.wr, self.winding, self.code, self.pmode, self.k, self.c0,
                             self.c1, self.gamma, self.vp)
        return np.concatenate([z[n:], acc])

    def strain(self, t):
        return self.chain.strain(self.u, (self.wall(t), self.wr), self.winding)

    def energy(self, t, scale=False):
        """The total energy at ``t``; with ``scale``, also its magnitude ``H_0`` (the
        kinetic energy plus the magnitudes of the potential terms, see RunStats)."""
        y = self.strain(t)
        kinetic = 0.5 * float(np.sum(self.chain.mass * self.v**2))
        w = self.law.potential(y)
        potential = float(np.sum(w))
        size = kinetic + float(np.sum(np.abs(w)))
        if self.chain.boundary == "free":  # no walls carry F(0): unshifted potential
            shift = self.law.static_force * float(np.sum(y))
            potential, size = potential + shift, size + abs(shift)
        return (kinetic + potential, size) if scale else kinetic + potential

    def energy_check(self) -> str:
        """``"conservative"``, or why the chain's energy is not a constant of its motion."""
        if self.gamma != 0.0:
            return ("not applicable: the dashpot (damping > 0) dissipates energy and its "
                    "work is not tracked")
        if self.vp != 0.0:
            return ("not applicable: the piston works on the chain and its work is not "
                    "tracked")
        return "conservative"

    def check_finite(self, t):
        bad = K.first_nonfinite(self.u, self.v)
        if bad >= 0:
            raise NonFiniteError(
                self.steps_done, t, bad,
                f"the state was finite at the previous check (t = {self.t_checked:.6g}); "
                "reduce `dt` or check the force law's range")
        self.t_checked = t


def _check_times(times) -> np.ndarray:
    try:
        if times is None or isinstance(times, str | bytes):
            raise TypeError
        t = np.atleast_1d(np.asarray(times, dtype=float))
    except (TypeError, ValueError):
        raise TypeError(f"`times` must be a sequence of numbers, got {check.show(times)}"
                        ) from None
    if t.ndim != 1 or t.size == 0:
        raise ValueError(f"`times` has shape {t.shape}; expected a non-empty 1-D sequence")
    if not np.all(np.isfinite(t)):
        bad = int(np.flatnonzero(~np.isfinite(t))[0])
        raise ValueError(f"`times` has a non-finite entry at index {bad} ({float(t[bad])!r}); "
                         "allowed: finite times >= 0")
    if t[0] < 0:
        raise ValueError(f"`times`[0] = {float(t[0])!r} is before the start; "
                         "allowed: times >= 0")
    if np.any(np.diff(t) <= 0):
        i = int(np.flatnonzero(np.diff(t) <= 0)[0])
        raise ValueError(f"`times` must be strictly increasing; allowed: times[{i + 1}] > "
                         f"times[{i}], got {float(t[i + 1])!r} after {float(t[i])!r}")
    return t


def _run_bytes(chain: Chain, snapshots: float, rows: float, checks: float) -> dict:
    """Bytes a run holds at its end, by part: ``snapshots`` stored profiles (strain and
    velocity, each kept in a list and then copied into one array), ``rows`` of the
    space-time record (the same) and ``checks`` landing times of a ``stop`` check."""
    contacts, sites = chain.n_contacts, chain.sites
    return {"times": snapshots * (2 * 8.0 * (contacts + sites) + SNAPSHOT_OVERHEAD),
            "record": rows * (2 * 8.0 * contacts + RECORD_OVERHEAD),
            "stop.interval": checks * LANDING_OVERHEAD}


def _size(n: float) -> str:
    for unit, scale in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n:.0f} B"


def _check_memory(chain: Chain, times: np.ndarray, record, interval, max_memory) -> None:
    """Refuse a run whose snapshots, record and landing times are over ``max_memory``
    bytes, from their numbers alone (nothing of their size exists yet)."""
    end = float(times[-1])
    rows = math.floor(end / record) + 1.0 if record is not None and math.isfinite(
        end / record) else (math.inf if record is not None else 0.0)
    checks = end / interval if interval is not None else 0.0
    parts = _run_bytes(chain, float(times.size), rows, checks)
    total = sum(parts.values())
    if total <= max_memory:
        return
    key = max(parts, key=parts.get)
    per = {"times": 2 * 8.0 * (chain.n_contacts + chain.sites) + SNAPSHOT_OVERHEAD,
           "record": 2 * 8.0 * chain.n_contacts + RECORD_OVERHEAD,
           "stop.interval": float(LANDING_OVERHEAD)}[key]
    other = sum(v for k, v in parts.items() if k != key)
    room = max(max_memory - other, 0.0) / per  # how many of them fit
    if key == "times":
        what = (f"`times` holds {times.size} snapshot times x {chain.n_contacts} contacts "
                f"and {chain.sites} beads")
        allowed = f"at most about {int(room)} times here"
    elif key == "record":
        what = (f"`record` = {record!r} gives {rows:.3g} rows of the space-time record to "
                f"t = {end:.6g} x {chain.n_contacts} contacts")
        allowed = (f"record >= {end / max(room - 1.0, 1.0):.3g} here" if room >= 2
                   else "no record")
    else:
        what = f"`stop.interval` = {interval!r} gives {checks:.3g} checks to t = {end:.6g}"
        allowed = f"stop.interval >= {end / max(room, 1.0):.3g} here"
    held = f"about {_size(total)}" if math.isfinite(total) else "more than a float counts"
    raise TooLargeError(f"{what}: {held} held at once, over `max_memory` = "
                        f"{_size(max_memory)}; allowed: {allowed}, or a larger `max_memory`")


def simulate(chain: Chain, state: State, times, integrator="auto", dt=None, record=None,
             stop=None, progress=False, max_steps=MAX_STEPS,
             max_memory=MAX_MEMORY) -> LatticeRun:
    """Integrate ``chain`` from ``state`` and store the strain at ``times``.

    Parameters
    ----------
    chain : Chain
    state : State
    times : array_like, shape (n_t,)
        Snapshot times, strictly increasing, ``>= 0``; the run ends at the last.
    integrator : str, Integrator class or instance
        A name from :data:`~lattice.integrators.INTEGRATORS` (``"auto"`` by default).
    dt : float, optional
        Time step of a fixed-step method; default: the integrator's safety fraction of
        its stability limit for this state.  A larger ``dt`` than the limit is an error.
    record : float, optional
        Interval of a decimated space-time record of the strain.
    stop : callable ``(t, strain) -> bool``, optional
        Ends the run early when true; checked every ``stop.interval`` time units
        (attribute, default: at every snapshot and record time).
    progress : bool
        Show a progress bar over the landing times.
    max_steps : int
        Step budget, ``>= 1`` (default :data:`MAX_STEPS`, 1e8).  A fixed-step run whose
        steps to the last time exceed it is refused before it starts (without ``stop``;
        with ``stop`` it raises when the budget runs out); ``dop853`` raises once its
        force evaluations exceed 12 per budgeted step.
    max_memory : float
        Memory cap in bytes, ``> 0`` (default :data:`MAX_MEMORY`, 4 GiB): the snapshots,
        the record and the ``stop`` landing times the run would hold, counted from
        their numbers before any is made; a run over it is refused.

    Returns
    -------
    LatticeRun

    Raises
    ------
    TooLargeError
        What the run would hold is over ``max_memory`` (a ``ValueError``: nothing ran).
    IncompleteRunError
        The run needs more than ``max_steps`` steps.
    NonFiniteError
        The state became NaN or infinite.
    """
    if not isinstance(chain, Chain):
        raise TypeError(f"`chain` must be a lattice.Chain, got {type(chain).__name__} "
                        f"{check.show(chain)}")
    if not isinstance(state, State):
        raise TypeError(f"`state` must be a lattice.State, got {type(state).__name__} "
                        f"{check.show(state)}")
    if stop is not None and not callable(stop):
        raise TypeError(f"`stop` must be a callable (t, strain) -> bool, got "
                        f"{check.show(stop)}")
    state.check_against(chain)
    times = _check_times(times)
    max_steps = check.integer("max_steps", max_steps, 1, 2**62)
    max_memory = check.positive("max_memory", max_memory)
    if record is not None:
        record = check.positive("record", record)
    interval = getattr(stop, "interval", None) if stop is not None else None
    if interval is not None:
        interval = check.positive("stop.interval", interval)
    _check_memory(chain, times, record, interval, max_memory)  # before any of its arrays
    integ, step = resolve_step(chain, state, integrator, dt)

    end = float(times[-1])
    landings = {float(t) for t in times}
    rec_times = np.empty(0)
    if record is not None:
        rec_times = np.arange(0.0, end + 0.5 * record, record)
        rec_times = rec_times[rec_times <= end]
        landings |= set(rec_times.tolist())
    if interval is not None:
        landings |= set(np.arange(interval, end, interval).tolist())
    landings = np.array(sorted(landings))
    if step is not None and stop is None:
        planned = _planned_steps(landings, step)
        if planned > max_steps:
            raise IncompleteRunError(
                f"{integ.name} needs {planned} steps of dt = {step:.4g} to t = {end:.6g}, "
                f"beyond the step budget `max_steps` = {max_steps}; raise `max_steps`, "
                "shorten `times` or take a larger `dt`")

    sys = _System(chain, state)
    sys.max_steps = max_steps
    initial = {"kind": state.kind, "walls": list(state.walls),
               "piston_velocity": state.piston_velocity, "winding": state.winding,
               "strain": sys.strain(0.0), "displacement": state.u.copy(),
               "velocity": state.v.copy()}
    if isinstance(integ, Composition):  # compile (or load) the kernels off the clock
        integ.steps(sys, 0.0, 0.0, 0)
    snap_set = set(times.tolist())
    rec_set = set(rec_times.tolist())
    stride = max(1, math.ceil(landings.size / ENERGY_SAMPLES))
    energy_set = snap_set | set(landings[::stride].tolist())
    e0, e_scale = sys.energy(0.0, scale=True)
    energy_t, energy_v = [0.0], [e0]
    snaps_t, snaps_y, snaps_v, snaps_e = [], [], [], []
    rec_t, rec_y = [], []
    steps = fevals = 0
    stopped, stop_time = False, None
    bar = None
    if progress:
        from tqdm.auto import tqdm

        # whole units of lattice time: a float total prints as 0/4283.7857802220315
        bar = tqdm(total=max(1, math.ceil(end)), unit="t", desc=f"lattice {integ.name}",
                   leave=False)
    clock = 0.0
    t_now = 0.0
    for t_next in landings:
        t0 = _time.perf_counter()
        s, e = _advance_checked(integ, sys, t_now, float(t_next), step)
        clock += _time.perf_counter() - t0
        steps, fevals = steps + s, fevals + e
        t_now = float(t_next)
        if bar is not None:
            bar.update(min(math.floor(t_now), bar.total) - bar.n)
        strain = None
        if t_now in energy_set and t_now > 0.0:
            energy_t.append(t_now)
            energy_v.append(sys.energy(t_now))
        if t_now in snap_set:
            strain = sys.strain(t_now)
            snaps_t.append(t_now)
            snaps_y.append(strain)
            snaps_v.append(sys.v.copy())
            snaps_e.append(energy_v[-1] if t_now > 0.0 else e0)
        if t_now in rec_set:
            strain = sys.strain(t_now) if strain is None else strain
            rec_t.append(t_now)
            rec_y.append(strain)
        if stop is not None:
            strain = sys.strain(t_now) if strain is None else strain
            if t_now < end and stop(t_now, strain):
                stopped, stop_time = True, t_now
                break
    if bar is not None:
        if not stopped:  # the last, fractional unit reached too
            bar.update(bar.total - bar.n)
        bar.close()

    stats = RunStats(steps=steps, force_evaluations=fevals, wall_seconds=clock,
                     integrator=integ.name, dt=step, stopped_early=stopped,
                     stop_time=stop_time,
                     **_energy_stats(np.array(energy_t), np.array(energy_v), e_scale,
                                     sys.energy_check()))
    meta = {
        "chain": chain.describe(),
        "state": state.kind,
        "integrator": integ.describe() | {"dt": step},
        "requested_times": times.tolist(),
        "record": record,
        "initial_state": initial,
    }
    n_rec = len(rec_t)
    return LatticeRun(
        t=np.array(snaps_t), n=chain.contacts.copy(),
        strain=np.array(snaps_y).reshape(len(snaps_t), chain.n_contacts),
        velocity=np.array(snaps_v).reshape(len(snaps_t), chain.sites),
        energy=np.array(snaps_e), stats=stats, meta=meta,
        record_t=np.array(rec_t) if record is not None else None,
        record_strain=np.array(rec_y).reshape(n_rec, chain.n_contacts) if record else None,
    )


def _energy_stats(t: np.ndarray, energy: np.ndarray, scale: float, check: str) -> dict:
    """The ``energy_*`` fields of :class:`RunStats` from the sampled energies ``energy``
    at times ``t`` (``t[0] = 0``), relative to ``scale``."""
    out = {"energy_samples": int(t.size), "energy_check": check}
    if check != "conservative":
        return out
    if scale == 0.0:  # a chain at rest: exactly conserved, or any change is infinite
        e = np.where(energy == energy[0], 0.0, math.inf)
    else:
        e = (energy - energy[0]) / scale
    out["energy_error"] = float(np.max(np.abs(e)))
    if t.size < 3 or not np.all(np.isfinite(e)):
        return out | {"energy_drift": math.nan if t.size < 2 else
                      float((e[-1] - e[0]) / (t[-1] - t[0])),
                      "energy_drift_stderr": math.nan}
    tc = t - t.mean()
    slope = float(np.dot(tc, e) / np.dot(tc, tc))
    if t.size >= 2 * DRIFT_BLOCKS:  # block means: nearly independent, unlike the samples
        k = t.size // DRIFT_BLOCKS
        t, e = (x[:k * DRIFT_BLOCKS].reshape(DRIFT_BLOCKS, k).mean(axis=1) for x in (t, e))
        tc = t - t.mean()
    b = float(np.dot(tc, e) / np.dot(tc, tc))
    resid = e - e.mean() - b * tc
    stderr = math.sqrt(float(np.dot(resid, resid)) / (t.size - 2) / float(np.dot(tc, tc)))
    return out | {"energy_drift": slope, "energy_drift_stderr": stderr}


def _planned_steps(landings: np.ndarray, dt: float) -> int:
    """Steps a fixed-step run takes from 0 through every landing time (as
    :func:`_advance_checked` splits the intervals)."""
    gaps = np.diff(np.concatenate([[0.0], landings]))
    gaps = gaps[gaps > 0]
    return int(np.sum(np.maximum(1, np.ceil(gaps / dt * (1 - 1e-12)))))


def _advance_checked(integ, sys: _System, t0: float, t1: float, dt) -> tuple[int, int]:
    """Advance in chunks of at most CHECK_EVERY steps, checking finiteness after each."""
    if t1 <= t0:
        return 0, 0
    if not isinstance(integ, Composition):
        s, e = integ.advance(sys, t0, t1)
        sys.steps_done += s
        sys.check_finite(t1)
        return s, e
    n = max(1, math.ceil((t1 - t0) / dt * (1 - 1e-12)))
    h = (t1 - t0) / n
    steps = fevals = 0
    while steps < n:
        chunk = min(CHECK_EVERY, n - steps)
        if sys.steps_done + chunk > sys.max_steps:
            raise IncompleteRunError(
                f"{integ.name} stopped at t = {t0 + steps * h:.6g} before t = {t1:.6g}: "
                f"the step budget `max_steps` = {sys.max_steps} is spent; raise "
                "`max_steps`, shorten `times` or take a larger `dt`")
        s, e = integ.steps(sys, t0 + steps * h, h, chunk)
        steps, fevals = steps + s, fevals + e
        sys.steps_done += s
        sys.check_finite(t0 + steps * h)
    return steps, fevals
