r"""Run a chain: :func:`simulate` and its result, :class:`LatticeRun`.

Only the requested snapshot times are stored, plus (if asked) a space-time record
decimated in time.  A ``stop`` event, checked at a stated interval, may end the run
early (a shock detector, for instance); a run that meets a non-finite value raises
:class:`~lattice.errors.NonFiniteError` and never returns NaN.
"""

from __future__ import annotations

import json
import math
import time as _time
from dataclasses import asdict, dataclass, field

import numpy as np

from . import _kernels as K
from . import _validate as check
from .chain import BOUNDARIES, Chain
from .errors import NonFiniteError
from .integrators import Auto, Composition, get_integrator
from .laws import HERTZ_CLIPPED, Hertz
from .state import State

__all__ = ["LatticeRun", "RunStats", "resolve_step", "simulate", "stability_bound"]

#: Steps between two finiteness checks of a fixed-step run.
CHECK_EVERY = 4096
#: Compressions below this are left out of the linear stability bound of a p < 1
#: contact (its stiffness p x^(p-1) is unbounded at x = 0 while its force x^p vanishes).
STIFFNESS_FLOOR = 1e-6
#: ... and so are compressions below this fraction of the largest one, so that the floor
#: scales with the pulse: an absolute floor above the whole pulse (amplitude 1e-8) left
#: only the peak in the bound, and Verlet's energy error at p = 0.2, d0 = 0 was 29 H(0).
STIFFNESS_FLOOR_REL = 1e-4


@dataclass(frozen=True)
class RunStats:
    """What a run cost: steps, force evaluations, wall seconds (compile time excluded)."""

    steps: int
    force_evaluations: int
    wall_seconds: float
    integrator: str
    dt: float | None
    stopped_early: bool = False
    stop_time: float | None = None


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
        Everything needed to rerun: chain, state kind, integrator and its options.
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

    def to_xarray(self):
        """An ``xarray.Dataset`` with dims (t, n) (and (t_record, n) for the record)."""
        import xarray as xr

        data = {
            "strain": (("t", "n"), self.strain, {"long_name": "contact strain y_n"}),
            "velocity": (("t", "bead"), self.velocity),
            "energy": (("t",), self.energy),
        }
        coords = {"t": self.t, "n": self.n, "bead": np.arange(self.velocity.shape[1])}
        if self.record_t is not None:
            data["record_strain"] = (("t_record", "n"), self.record_strain)
            coords["t_record"] = self.record_t
        attrs = {"source": "lattice", "meta": json.dumps(self.meta, default=str),
                 "stats": json.dumps(asdict(self.stats))}
        return xr.Dataset(data, coords=coords, attrs=attrs)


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
        self.numpy_power = self.code == HERTZ_CLIPPED and self.pmode == K.P_GENERAL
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
        self.refresh_forces(0.0)

    def wall(self, t):
        return self.wl0 + self.vp * t

    def refresh_forces(self, t):
        """Recompute the forces of the current displacements (first same as last)."""
        K.strains(self.u, self.y, self.bc, self.wall(t), self.wr, self.winding)
        if self.numpy_power:
            np.power(np.maximum(self.c1 + self.y, 0.0), self.c0, out=self.f)
        else:
            K.forces(self.code, self.pmode, self.k, self.c0, self.c1, self.y, self.f, 0,
                     self.y.size)
        K.close_ends(self.bc, self.code, self.f)

    def compiled_steps(self, a, b, h, n, t0):
        K.advance(self.u, self.v, self.f, self.y, self.invm, a, b, h, n, t0, self.bc,
                  self.wl0, self.vp, self.wr, self.winding, self.code, self.pmode, self.k,
                  self.c0, self.c1, self.gamma)

    def python_steps(self, a, b, h, n, t0):
        """General-p Hertz: compiled stages, numpy's SIMD power between them."""
        u, v, f, invm, bc = self.u, self.v, self.f, self.invm, self.bc
        wl0, vp, p, gamma = self.wl0, self.vp, self.c0, self.gamma
        power, stage, m = np.power, K.base_stage, a.size
        c = np.cumsum(a) * h
        prm = np.array([0.0, 0.0, wl0, self.wr, self.winding, self.c1])
        for s in range(n):
            t = t0 + s * h
            if gamma > 0.0:
                K.damp(v, f, invm, 0.5 * gamma * h, bc, vp, True)
            for i in range(m):
                prm[0], prm[1], prm[2] = b[i] * h, a[i] * h, wl0 + vp * (t + c[i])
                stage(u, v, f, invm, prm, bc)
                power(f, p, out=f)
            K.kick(v, f, invm, b[m] * h)
            if gamma > 0.0:
                K.damp(v, f, invm, 0.5 * gamma * h, bc, vp, True)

    def rhs(self, t, z):
        n = self.u.size
        acc = K.acceleration(z[:n], z[n:], self.y, self.f, self.invm, self.bc, self.wall(t),
                             self.wr, self.winding, self.code, self.pmode, self.k, self.c0,
                             self.c1, self.gamma, self.vp)
        return np.concatenate([z[n:], acc])

    def strain(self, t):
        return self.chain.strain(self.u, (self.wall(t), self.wr), self.winding)

    def energy(self, t):
        y = self.strain(t)
        kinetic = 0.5 * float(np.sum(self.chain.mass * self.v**2))
        potential = float(np.sum(self.law.potential(y)))
        if self.chain.boundary == "free":  # no walls carry F(0): unshifted potential
            potential += self.law.static_force * float(np.sum(y))
        return kinetic + potential

    def check_finite(self, t):
        bad = K.first_nonfinite(self.u, self.v)
        if bad >= 0:
            raise NonFiniteError(
                self.steps_done, t, bad,
                f"the state was finite at the previous check (t = {self.t_checked:.6g}); "
                "reduce `dt` or check the force law's range")
        self.t_checked = t


def _reach_strain(law, energy: float) -> float:
    """The largest compression energetically reachable: W(y) = energy (bisection)."""
    if energy <= 0:
        return 0.0
    lo, hi = 0.0, 1.0
    while law.potential(np.array([hi]))[0] < energy and hi < 1e12:
        hi *= 2.0
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if law.potential(np.array([mid]))[0] < energy else (lo, mid)
    return hi


def omega_max(chain: Chain, state: State) -> float:
    r"""Upper bound of the chain's linear frequencies about ``state``:
    :math:`2\sqrt{k_{max}/m_{min}}`, with :math:`k_{max}` over the state's strains and
    the compression its kinetic energy (or piston) can reach."""
    y = state.strain(chain)
    law = chain.law
    if isinstance(law, Hertz) and law.p < 1:
        x = law.delta0 + y
        y = y[x >= min(STIFFNESS_FLOOR, STIFFNESS_FLOOR_REL * float(np.max(x, initial=0.0)))]
    vmax = max(float(np.max(np.abs(state.v))), state.piston_velocity)
    mmax = float(np.max(chain.mass))
    reach = _reach_strain(law, 0.5 * mmax * vmax**2)
    probe = np.concatenate([y, [float(np.max(y, initial=0.0)) + reach]])
    k = law.max_stiffness(probe)
    return 2.0 * math.sqrt(k / float(np.min(chain.mass))) if math.isfinite(k) else math.inf


def stability_bound(chain: Chain, state: State, integrator="verlet") -> float:
    """The largest stable ``dt`` of a fixed-step integrator for this state."""
    integ = get_integrator(integrator)
    if isinstance(integ, Auto):
        integ = integ.choose(chain)
    return integ.max_dt(omega_max(chain, state)) if isinstance(integ, Composition) else math.inf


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


def resolve_step(chain: Chain, state: State, integrator="auto", dt=None):
    """The integrator and the time step :func:`simulate` uses for ``chain`` from ``state``.

    ``"auto"`` is replaced by the method it chooses; a fixed-step method without ``dt``
    gets its safety fraction of the stability limit. A planner calls this to state (and
    check) the step before any run; ``simulate`` calls it too, so both refuse alike.

    Returns
    -------
    (Integrator, float or None)
        The concrete integrator and its step (None for an adaptive method).

    Raises
    ------
    ValueError
        No stable step exists, ``dt`` is beyond the stability limit, or the damping
        sub-step is unstable.
    """
    state.check_against(chain)
    integ = get_integrator(integrator, dt)
    if isinstance(integ, Auto):
        integ = integ.choose(chain)
    step = None
    if isinstance(integ, Composition):
        w = omega_max(chain, state)
        if not math.isfinite(w):
            raise ValueError(
                f"no stable `dt` exists for this state: omega_max = {w} (the stiffness "
                "F'(y) is unbounded at a strain of the state or its reach, e.g. p < 1 "
                "with a compression that underflows); allowed: a state whose compressions "
                "are normal floats, or add precompression `delta0` > 0")
        limit = integ.max_dt(w)
        step = integ.dt if integ.dt is not None else integ.default_dt(w)
        if step > limit:
            raise ValueError(
                f"`dt` = {step!r} is beyond the stability limit {limit:.4g} of "
                f"{integ.name!r} for this state (h*omega_max < {integ.stability:.4g}, "
                f"omega_max = {w:.4g}); allowed: 0 < dt <= {limit:.4g}"
            )
        if chain.damping * step > 0.5:
            raise ValueError(
                f"`dt` = {step!r} with `damping` = {chain.damping!r}: the dashpot sub-step "
                f"needs damping*dt <= 0.5; allowed: dt <= {0.5 / chain.damping:.4g}"
            )
    return integ, step


def simulate(chain: Chain, state: State, times, integrator="auto", dt=None, record=None,
             stop=None, progress=False) -> LatticeRun:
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

    Returns
    -------
    LatticeRun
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
    integ, step = resolve_step(chain, state, integrator, dt)

    end = float(times[-1])
    landings = {float(t) for t in times}
    rec_times = np.empty(0)
    if record is not None:
        record = check.positive("record", record)
        rec_times = np.arange(0.0, end + 0.5 * record, record)
        rec_times = rec_times[rec_times <= end]
        landings |= set(rec_times.tolist())
    interval = getattr(stop, "interval", None) if stop is not None else None
    if interval is not None:
        interval = check.positive("stop.interval", interval)
        landings |= set(np.arange(interval, end, interval).tolist())
    landings = np.array(sorted(landings))

    sys = _System(chain, state)
    if isinstance(integ, Composition):  # compile (or load) the kernels off the clock
        integ.steps(sys, 0.0, 0.0, 0)
    snap_set = set(times.tolist())
    rec_set = set(rec_times.tolist())
    snaps_t, snaps_y, snaps_v, snaps_e = [], [], [], []
    rec_t, rec_y = [], []
    steps = fevals = 0
    stopped, stop_time = False, None
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=end, unit="t", desc=f"lattice {integ.name}", leave=False)
    clock = 0.0
    t_now = 0.0
    for t_next in landings:
        t0 = _time.perf_counter()
        s, e = _advance_checked(integ, sys, t_now, float(t_next), step)
        clock += _time.perf_counter() - t0
        steps, fevals = steps + s, fevals + e
        if bar is not None:
            bar.update(float(t_next) - t_now)
        t_now = float(t_next)
        strain = None
        if t_now in snap_set:
            strain = sys.strain(t_now)
            snaps_t.append(t_now)
            snaps_y.append(strain)
            snaps_v.append(sys.v.copy())
            snaps_e.append(sys.energy(t_now))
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
        bar.close()

    stats = RunStats(steps=steps, force_evaluations=fevals, wall_seconds=clock,
                     integrator=integ.name, dt=step, stopped_early=stopped,
                     stop_time=stop_time)
    meta = {
        "chain": chain.describe(),
        "state": state.kind,
        "integrator": integ.describe() | {"dt": step},
        "requested_times": times.tolist(),
        "record": record,
        "initial_state": state,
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
        s, e = integ.steps(sys, t0 + steps * h, h, chunk)
        steps, fevals = steps + s, fevals + e
        sys.steps_done += s
        sys.check_finite(t0 + steps * h)
    return steps, fevals
