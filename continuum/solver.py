"""The interface every continuum solver implements, and the checks of its inputs.

One solver is one frozen keyword-only dataclass of its options (``Muscl(limiter="mc")``)
registered by name in :data:`continuum.solve.SOLVERS`. :meth:`Solver.run` validates the
problem (flux, profile, grid, times), checks the optional imports, times the call and
wraps the arrays into a :class:`~continuum.field.ContinuumField` with its provenance, so
a method only computes.
"""

from __future__ import annotations

import importlib.util
import math
import time as _time
from abc import ABC, abstractmethod
from dataclasses import asdict
from typing import ClassVar

import numpy as np

from ._checks import positive
from .field import ContinuumField, FieldStats
from .flux import CappedFlux, Flux
from .profiles import Profile

__all__ = ["BOUNDARIES", "Outcome", "Solver", "as_times", "floored_flux", "flux_meta",
           "speed_bound"]

#: Arrays of one value a cell that any method's run holds besides its stored times (the
#: state, its ghost-padded copy, interface states and fluxes, stage copies): a floor.
WORK_ARRAYS = 8
#: The boundary conditions of the continuum methods, name -> meaning: the package's one
#: vocabulary. Each method offers a subset, its class attribute ``boundaries``.
BOUNDARIES = {
    "outflow": "zero-gradient ghost cells: waves leave the domain",
    "periodic": "the domain closes on itself",
    "inflow": "a fixed upstream state (the option `inflow`)",
    "wall": "a reflecting wall (the p-system: velocity odd, strain even)",
}


def as_times(times: object) -> np.ndarray:
    """Validate snapshot times: 1-D, finite, ``>= 0``, strictly increasing, non-empty."""
    try:
        if times is None or isinstance(times, str | bytes):
            raise TypeError
        t = np.atleast_1d(np.asarray(times, dtype=float))
    except (TypeError, ValueError):
        raise TypeError(f"`times` must be a sequence of numbers T >= 0, got {times!r}"
                        ) from None
    if t.ndim != 1 or t.size == 0:
        raise ValueError(f"`times` must be a non-empty 1-D sequence, got shape {t.shape}")
    if not np.all(np.isfinite(t)) or np.any(t < 0.0):
        raise ValueError(f"`times` must be finite with 0 <= T < inf, got {t.tolist()!r}")
    if np.any(np.diff(t) <= 0.0):
        raise ValueError(f"`times` must be strictly increasing, got {t.tolist()!r}")
    return t


def flux_meta(flux: Flux | CappedFlux) -> dict:
    """The plain numbers of a flux: ``p``, ``delta0``, ``direction`` (and a cap ``level``)."""
    meta = {"p": flux.p, "delta0": flux.delta0, "direction": flux.direction}
    if isinstance(flux, CappedFlux):
        meta["level"] = flux.level
    return meta


def speed_bound(flux, lo: float, hi: float, who: str) -> float:
    """Largest ``|f'|`` over states in ``[lo, hi]`` (``|f'|`` is monotone in ``Y``).

    Raises
    ------
    CFLError
        The speed is unbounded (infinite): p < 1 at ``delta0 + Y = 0``.
    """
    from .errors import CFLError

    speed = float(np.abs(flux.df(np.array((lo, hi), dtype=float))).max())
    if not math.isfinite(speed):
        raise CFLError(
            f"{who}: the characteristic speed of the states in [{lo!r}, {hi!r}] is unbounded "
            "(infinite at delta0 + Y = 0 for p < 1); cap it with theta (a CappedFlux) or "
            "use delta0 > 0")
    return speed


def floored_flux(flux, profile: Profile, theta: float | None, who: str):
    """The flux a method integrates: ``flux`` capped at ``theta * amplitude``, or itself.

    The one rule every method of :data:`continuum.solve.SOLVERS` applies to the
    tail-dominated case: with ``theta`` the flux is continued linearly below
    ``theta * profile.amplitude`` (:class:`~continuum.flux.CappedFlux`, a finite speed
    floor); without it, data whose range reaches a state of infinite speed
    (``p < 1`` at ``delta0 + Y = 0``, e.g. every ``Sech`` with ``delta0 = 0``) are
    refused before any work.

    Raises
    ------
    UnboundedSpeedError
        ``theta`` is None and ``|f'|`` is infinite on the range ``profile.bounds``.
    """
    from .errors import UnboundedSpeedError

    if theta is not None:
        return CappedFlux(flux=flux, level=theta * profile.amplitude)
    lo, hi = profile.bounds
    with np.errstate(divide="ignore"):
        speed = float(np.abs(flux.df(np.array((lo, hi), dtype=float))).max())
    if not math.isfinite(speed):
        raise UnboundedSpeedError(
            f"{who}: `theta` = None, but the characteristic speed sqrt(p) (delta0 + Y)^"
            f"((p-1)/2) is unbounded, infinite at Y = {lo!r}, which the data reach "
            f"(`p` = {flux.p!r} < 1 with `delta0` = {flux.delta0!r}); pass 0 < theta < 1 "
            "(the CappedFlux floor: states below theta * amplitude move at its speed) or "
            "use delta0 > 0")
    return flux


class Outcome:
    """What :meth:`Solver._solve` returns: the strain and the counters (internal)."""

    __slots__ = ("compute_seconds", "max_cfl", "rhs_evaluations", "steps", "strain",
                 "velocity")

    def __init__(self, strain: np.ndarray, *, steps: int = 0, max_cfl: float | None = None,
                 rhs_evaluations: int = 0, compute_seconds: float | None = None,
                 velocity: np.ndarray | None = None):
        self.strain, self.steps, self.max_cfl = strain, steps, max_cfl
        #: A second field of the two-field (p-system) methods, shape of ``strain``.
        self.velocity = velocity
        self.rhs_evaluations = rhs_evaluations
        #: Seconds of the computation proper, when the method can tell them apart from
        #: compilation (py-pde compiles every new stepper); else the whole call is timed.
        self.compute_seconds = compute_seconds


class Solver(ABC):
    """Base of the continuum solvers.

    A new method is a frozen keyword-only dataclass subclass that

    1. sets the class attributes ``name`` (registry name, snake_case), ``order``
       (declared order of accuracy; ``math.inf`` for exact methods) and ``requires``
       (top-level modules it imports lazily, e.g. ``("clawpack",)``);
    2. validates its options in ``__post_init__`` (ValueError naming the option);
    3. implements ``_solve(flux, profile, grid, times) -> Outcome`` with ``strain`` of
       shape ``(len(times), grid.cells)``, raising the typed errors of
       :mod:`continuum.errors` on failure; ``values`` says what the strain holds.

    :meth:`run` does the rest (input checks, timing, provenance).

    Capabilities: what a method is and needs, declared once on its class and read by
    every caller (the planner, the runner, the studies, the hard-case matrix); a new
    method overrides the defaults that do not hold for it.
    """

    name: ClassVar[str]
    order: ClassVar[float]
    requires: ClassVar[tuple[str, ...]] = ()
    values: ClassVar[str] = "averages"
    #: The continuum model it solves, a key of :data:`continuum.models.MODELS`:
    #: ``"burgers"`` (the scalar reduction), ``"p_system"`` (strain and velocity) or
    #: ``"long_wave"`` (dispersive). The model says what is solved, the class how.
    model: ClassVar[str] = "burgers"
    #: Exact (no discretization error beyond rounding); sampled at the contacts.
    exact: ClassVar[bool] = False
    #: Valid only before breaking (refused past the shock time, BreakingError).
    before_breaking: ClassVar[bool] = False
    #: Total variation non-increasing and the range of the data kept (TVD/monotone).
    tvd: ClassVar[bool] = False
    #: ``delta0 + Y >= 0``: ``"kept"`` (by construction), ``"checked"`` (else a
    #: ContactLossError) or ``"none"`` (not promised).
    contact: ClassVar[str] = "none"
    #: The values of its ``boundary`` option, from :data:`BOUNDARIES` (empty: no
    #: boundary, a whole-line solution).
    boundaries: ClassVar[tuple[str, ...]] = ()
    #: Scene quantities it takes as options: ``"theta"`` (the speed floor, every
    #: method) and ``"eps"`` (the dispersive length of a long-wave model).
    takes: ClassVar[frozenset[str]] = frozenset({"theta"})
    #: Cost model: ``"samples"`` (cells x times, no time stepping) or ``"steps"``
    #: (cells x time steps, the steps set by the CFL bound).
    cost: ClassVar[str] = "steps"
    #: Time steps allowed in the hard-case matrix before an IncompleteRunError.
    step_budget: ClassVar[int] = 20_000
    #: Cells per lattice contact in a scene unless ``cells_per_site`` is given (1 puts
    #: the cell centres on the contacts: point values, no interpolation).
    default_cells_per_site: ClassVar[int] = 4

    @abstractmethod
    def _solve(self, flux, profile: Profile, grid, times: np.ndarray) -> Outcome: ...

    def options(self) -> dict:
        """The options of this solver as a plain dict (its dataclass fields)."""
        return asdict(self)  # type: ignore[call-overload]

    def memory_bytes(self, cells: int, n_times: int) -> float:
        """Bytes a run on ``cells`` cells storing ``n_times`` times holds at least: the
        stored field (two for the p-system: strain and velocity) and
        :data:`WORK_ARRAYS` arrays of one value a cell."""
        fields = 2 if self.model == "p_system" else 1
        return 8.0 * cells * (fields * n_times + WORK_ARRAYS)

    def _check_memory(self, grid, times: np.ndarray, cap: float) -> None:
        from .errors import TooLargeError
        from .fv.grid import _size

        need = self.memory_bytes(grid.cells, times.size)
        if need > cap:
            most = int(cap / (8.0 * grid.cells)) - WORK_ARRAYS
            allowed = (f"at most {most // (2 if self.model == 'p_system' else 1)} times on "
                       "this grid" if most >= 1 else "a coarser grid")
            raise TooLargeError(
                f"{self.name}: `times` holds {times.size} times x `grid` of {grid.cells} "
                f"cells: at least {_size(need)}, over `max_memory` = {_size(cap)}; "
                f"allowed: {allowed}, or a larger `max_memory`")

    def run(self, flux: Flux | CappedFlux, profile: Profile, grid,
            times: np.ndarray, *, max_memory: float | None = None) -> ContinuumField:
        """Solve ``Y_T + f(Y)_X = 0`` from ``profile`` on ``grid`` and store ``times``.

        Parameters
        ----------
        flux : Flux or CappedFlux
        profile : Profile
            Initial data ``Y0 >= -delta0``.
        grid : Grid
        times : array_like, shape (n_t,)
            Strictly increasing snapshot times ``T >= 0``.
        max_memory : float, optional
            Memory cap in bytes (default: the grid's, 4 GiB unless it was given one): the
            field at every time and the method's work arrays (:meth:`memory_bytes`),
            counted before any is allocated.

        Returns
        -------
        ContinuumField
            ``strain`` of shape ``(n_t, grid.cells)``.

        Raises
        ------
        TooLargeError
            The run would hold more than ``max_memory`` (a ``ValueError``: nothing ran).
        """
        from .fv.grid import Grid  # continuum.fv imports this module

        if not isinstance(flux, Flux | CappedFlux):
            raise TypeError(f"`flux` must be a Flux or CappedFlux, got {type(flux).__name__}")
        if not isinstance(profile, Profile):
            raise TypeError(f"`profile` must be a Profile, got {type(profile).__name__}")
        if not isinstance(grid, Grid):
            raise TypeError(f"`grid` must be a Grid, got {type(grid).__name__}")
        times = as_times(times)
        self._check_memory(grid, times, grid.max_memory if max_memory is None else
                           positive("max_memory", max_memory))
        missing = [m for m in self.requires if importlib.util.find_spec(m) is None]
        if missing:
            raise ModuleNotFoundError(
                f"method {self.name!r} needs the optional module(s) {missing}; install them"
            )
        t0 = _time.perf_counter()
        out = self._solve(flux, profile, grid, times)
        wall = _time.perf_counter() - t0
        if out.compute_seconds is not None:
            wall = out.compute_seconds
        if not np.all(np.isfinite(out.strain)):  # never a silent NaN, whatever the method
            from .errors import NonFiniteError

            bad = np.argwhere(~np.isfinite(out.strain))[0]
            raise NonFiniteError(
                f"{self.name}: non-finite strain at T = {float(times[bad[0]]):.10g}, cell "
                f"{int(bad[1])}; refine the grid, lower `cfl` or give `theta`")
        stats = FieldStats(steps=out.steps, cells=grid.cells, max_cfl=out.max_cfl,
                           wall_seconds=wall, rhs_evaluations=out.rhs_evaluations)
        meta = {"method": self.name, "options": self.options(), "flux": flux_meta(flux),
                "grid": grid.to_dict(), "profile": repr(profile), "values": self.values}
        return ContinuumField(t=times, x=grid.centers, strain=out.strain, stats=stats,
                              meta=meta, velocity=out.velocity)
