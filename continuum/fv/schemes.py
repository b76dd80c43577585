"""Conservative finite-volume schemes: Godunov and MUSCL, as data over one shared loop.

Both update cell averages by

.. math::

    \\frac{d u_i}{dT} = -\\frac{F_{i+1/2} - F_{i-1/2}}{\\Delta x}, \\qquad
    F_{i+1/2} = F^{\\rm Osher}(q^L_{i+1/2}, q^R_{i+1/2}),

with the exact Godunov flux of :func:`~continuum.riemann.osher_flux` at every interface
(``min f`` over ``[qL, qR]`` or ``max f`` over ``[qR, qL]``; for this monotone flux it
upwinds in either direction, and stays exact where the base is clipped), evaluated in
the compiled loop of :mod:`~continuum.fv._kernels` on ``f`` values computed by numpy.
A scheme is its reconstruction of the interface states (piecewise constant for
:class:`Godunov`, limited piecewise linear for :class:`Muscl`) plus a time stepper of
:mod:`~continuum.fv.stepping`; :func:`march` is the only loop. The step is CFL-adaptive,
``dt = cfl dx / max|f'(u)|`` (the largest speed over the current range of ``u``, exact
because ``|f'|`` is monotone), and lands exactly on each requested time.

Boundaries (ghost cells): ``outflow`` (zero gradient), ``periodic``, and ``inflow``
(the fixed state ``inflow`` upstream, i.e. on the left for ``direction = +1`` and on the
right for ``-1``; zero gradient downstream).
"""

from __future__ import annotations

import math
import time as _time
from abc import abstractmethod
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .._checks import courant, finite, in_set, integer, optional_fraction
from .._power import clipped_power
from ..errors import ContactLossError, IncompleteRunError, NonFiniteError
from ..flux import Flux
from ..solver import Outcome, Solver, floored_flux, speed_bound
from . import _kernels as K
from .grid import Grid
from .limiters import LIMITERS
from .stepping import TIME_STEPPERS, TimeStepper

__all__ = [
    "ContactLossError", "FiniteVolume", "Godunov", "Muscl", "WavePropagation",
    "flux_values", "march",
]

#: Default cap on the number of time steps of one run.
MAX_STEPS = 1_000_000
#: States below ``-delta0`` by more than this (relative to the data's scale) are an error.
CONTACT_TOL = 1e-12


@dataclass(frozen=True, kw_only=True)
class FiniteVolume(Solver):
    """Options shared by the finite-volume schemes (abstract).

    A scheme subclass

    1. sets ``name``, ``order`` and ``ghosts`` (ghost cells per side);
    2. implements the properties :attr:`cfl_limit` (its TVD Courant bound, checked at
       construction) and :attr:`stepper` (a table of :data:`TIME_STEPPERS`);
    3. implements :meth:`interfaces` (all interface states in one array, with scratch
       space from :meth:`buffer`) and :meth:`sides` (its left and right views).

    Parameters
    ----------
    cfl : float
        Courant number ``dt max|f'| / dx``, ``0 < cfl <= cfl_limit`` of the scheme.
    boundary : {"outflow", "periodic", "inflow"}
        Boundary condition at both ends (see the module docstring).
    inflow : float or None
        The fixed upstream state; required with ``boundary="inflow"``, else None.
    max_steps : int
        Time steps allowed before the run fails with
        :class:`~continuum.errors.IncompleteRunError`, ``1 <= max_steps``.
    theta : float or None
        ``0 < theta < 1``: solve the capped law of
        :class:`~continuum.flux.CappedFlux` (flux linear below ``theta * amplitude``),
        as the exact solvers do with the same ``theta``; needed for tail-dominated data
        (``p < 1``, ``delta0 = 0``), whose speed is unbounded as ``Y -> 0``.
    """

    cfl: float = 0.9
    boundaries: ClassVar[tuple[str, ...]] = ("outflow", "periodic", "inflow")
    boundary: str = "outflow"
    inflow: float | None = None
    max_steps: int = MAX_STEPS
    theta: float | None = None

    ghosts: ClassVar[int] = 1

    def __post_init__(self) -> None:
        object.__setattr__(self, "cfl", courant(self.cfl, self.cfl_limit, self.describe()))
        in_set("boundary", self.boundary, self.boundaries)
        if (self.boundary == "inflow") != (self.inflow is not None):
            raise ValueError(
                f"`inflow` must be a state exactly when boundary='inflow'; got "
                f"boundary={self.boundary!r}, inflow={self.inflow!r}"
            )
        if self.inflow is not None:
            object.__setattr__(self, "inflow", finite("inflow", self.inflow))
        object.__setattr__(self, "max_steps", integer("max_steps", self.max_steps))
        object.__setattr__(self, "theta", optional_fraction("theta", self.theta))

    # -- what a scheme defines -----------------------------------------------------
    @property
    @abstractmethod
    def cfl_limit(self) -> float:
        """Largest stable (TVD) Courant number."""

    @property
    @abstractmethod
    def stepper(self) -> TimeStepper:
        """The time-stepping table."""

    def describe(self) -> str:
        """A short human name of the scheme and its options."""
        return self.name

    def buffer(self, n: int) -> np.ndarray | None:
        """Scratch space of :meth:`interfaces` for ``n`` cells (None if it needs none)."""
        return None

    @abstractmethod
    def interfaces(self, ext: np.ndarray, buf: np.ndarray | None) -> np.ndarray:
        """The array ``q`` of all interface states, built from ``ext`` (n + 2 ghosts).

        ``flux.f`` is evaluated once on ``q``; :meth:`sides` splits ``q`` (and ``f(q)``)
        into the left and right states of the n + 1 interfaces.
        """

    @staticmethod
    @abstractmethod
    def sides(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(left, right)`` views of ``a``, each shape (n + 1,)."""

    def stage(self, flux, u, prev, ext, buf, fq, lam: float, w: float, speed: float):
        """One Shu-Osher stage in place on ``u``: interface states, ``f`` on all of them,
        the Osher flux and its difference (:func:`~continuum.fv._kernels.osher_stage`).
        Returns ``(lo, hi, bad)``: the range of the new states, the non-finite count."""
        q = self.interfaces(ext, buf)
        ql, qr = self.sides(q)
        fl, fr = self.sides(flux_values(flux, q, fq))
        return K.osher_stage(u, prev, ql, qr, fl, fr, lam, w)

    # -- the solver interface --------------------------------------------------------
    def _solve(self, flux, profile, grid: Grid, times: np.ndarray) -> Outcome:
        flux = floored_flux(flux, profile, self.theta, self.name)
        u0 = grid.averages(profile)
        floor = -flux.delta0
        if float(u0.min()) < floor - CONTACT_TOL * max(float(np.abs(u0).max()), flux.delta0):
            raise ValueError(
                f"`profile` has cell averages down to {float(u0.min())!r}, below contact "
                f"loss; allowed: Y0 >= -delta0 = {floor!r}"
            )
        if self.inflow is not None and self.inflow < floor:
            raise ValueError(
                f"`inflow` = {self.inflow!r} is below contact loss; allowed: "
                f"inflow >= -delta0 = {floor!r}"
            )
        if self.tvd:
            self._check_steps(flux, u0, grid.dx, times)
        return march(self, flux, u0, grid.dx, times)

    def _check_steps(self, flux, u0: np.ndarray, dx: float, times: np.ndarray) -> None:
        """Refuse at once a run that needs more than ``max_steps`` steps, as
        ``lattice.simulate`` does: a TVD scheme keeps the states within the range of
        the data (and the inflow), so every step's speed ``max |f'|`` over the current
        range is at least the smaller of ``|f'|`` at the range's ends (``|f'|`` is
        monotone), and ``dt <= cfl dx`` over it; and each time after 0 takes a step."""
        lo, hi = float(u0.min()), float(u0.max())
        if self.inflow is not None:
            lo, hi = min(lo, self.inflow), max(hi, self.inflow)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            slowest = float(np.min(np.abs(flux.df(np.array((lo, hi), dtype=float)))))
            least = float(times[-1]) * slowest / (self.cfl * dx)
        least = max(least, float(np.count_nonzero(times > 0)))  # a step or more per time
        if math.isfinite(least) and least > self.max_steps:
            raise IncompleteRunError(
                f"{self.name}: needs at least {least:.3g} steps to T = {float(times[-1]):.6g} "
                f"(dt <= cfl dx / {slowest:.3g}, the slowest speed of the data's range), "
                f"beyond the step budget max_steps = {self.max_steps}; raise `max_steps`, "
                "shorten `times` or coarsen the grid")


def _fill(ext: np.ndarray, u: np.ndarray, g: int, boundary: str, upstream_left: bool,
          inflow: float | None) -> None:
    """Copy ``u`` into ``ext[g:-g]`` and set the ``g`` ghost cells of each side."""
    ext[g:-g] = u
    if boundary == "periodic":
        ext[:g] = u[-g:] if u.size >= g else np.resize(u, g)
        ext[-g:] = u[:g] if u.size >= g else np.resize(u, g)
        return
    ext[:g] = u[0]
    ext[-g:] = u[-1]
    if boundary == "inflow":
        if upstream_left:
            ext[:g] = inflow
        else:
            ext[-g:] = inflow


def flux_values(flux, q: np.ndarray, out: np.ndarray) -> np.ndarray:
    """``flux.f(q)`` written into ``out`` (same shape as ``q``).

    For a plain :class:`~continuum.flux.Flux` the expression of ``Flux.f``,
    ``(direction alpha) [delta0 + q]_+^c``, is evaluated in place by the compiled power
    kernel (one pass, no temporaries); the result is bitwise that of ``flux.f``
    (tested). Any other flux goes through its own ``f``.
    """
    if type(flux) is Flux:
        clipped_power(q, flux.delta0, flux.c, flux.direction * flux.alpha, out=out)
    else:
        out[...] = flux.f(q)
    return out


def march(scheme: FiniteVolume, flux, u0: np.ndarray, dx: float,
          times: np.ndarray) -> Outcome:
    """The shared time loop of every finite-volume scheme.

    Per stage: ghost cells, the scheme's interface states, ``flux.f`` on all of them at
    once (numpy), then the Osher flux, its difference and the Shu-Osher combination in
    one compiled pass (:func:`~continuum.fv._kernels.osher_stage`), which also returns
    the range of the new states and counts the non-finite ones.

    Parameters
    ----------
    scheme : FiniteVolume
        Reconstruction, time stepper, CFL number, boundary, step cap.
    flux : Flux or CappedFlux
        Anything with ``f``, a monotone ``|df|``, ``delta0`` and ``direction``.
    u0 : ndarray, shape (n,)
        Initial cell averages.
    dx : float
        Cell width.
    times : ndarray, shape (n_t,)
        Strictly increasing snapshot times ``>= 0``.

    Returns
    -------
    Outcome
        ``strain`` of shape (n_t, n), steps, largest CFL number, RHS evaluations.

    Raises
    ------
    NonFiniteError
        A state became NaN or infinite.
    ContactLossError
        A state fell below ``-delta0`` (beyond rounding).
    CFLError
        The characteristic speed of the current states is unbounded.
    IncompleteRunError
        ``scheme.max_steps`` steps did not reach the last time.
    """
    n, g = u0.size, scheme.ghosts
    weights = scheme.stepper.weights
    upstream_left = flux.direction > 0
    inflow = scheme.inflow
    u = np.array(u0, dtype=float)
    if not np.all(np.isfinite(u)):
        raise NonFiniteError(f"{scheme.name}: the initial cell averages are not all finite")
    ext = np.empty(n + 2 * g)
    buf = scheme.buffer(n)
    fq = np.empty(ext.shape if buf is None else buf.shape)
    prev = np.empty(n)
    out = np.empty((times.size, n))
    floor = -flux.delta0
    scale = max(float(np.abs(u).max()), flux.delta0, abs(inflow or 0.0))
    tol = CONTACT_TOL * scale
    lo, hi = float(u.min()), float(u.max())
    t, steps, max_cfl = 0.0, 0, 0.0
    _warm_up(scheme, flux)
    clock = _time.perf_counter()
    with np.errstate(over="ignore", invalid="ignore"):
        for k, target in enumerate(times):
            while t < target:
                if lo < floor - tol:
                    raise ContactLossError(
                        f"{scheme.name}: a state fell to {lo!r} < -delta0 = {floor!r} at "
                        f"T = {t:.10g} after {steps} steps (an undershoot: the beads would "
                        "separate); use a TVD scheme (godunov, muscl), lower `cfl` or "
                        "raise `delta0`"
                    )
                if steps >= scheme.max_steps:
                    raise IncompleteRunError(
                        f"{scheme.name}: stopped at T = {t:.10g} < requested T = "
                        f"{float(times[-1]):.10g} after max_steps = {scheme.max_steps} "
                        "steps; raise `max_steps` or coarsen the grid"
                    )
                if inflow is not None:
                    lo, hi = min(lo, inflow), max(hi, inflow)
                speed = speed_bound(flux, lo, hi, scheme.name)
                dt = scheme.cfl * dx / speed if speed > 0.0 else target - t
                if t + dt >= target:
                    dt, t_new = target - t, float(target)
                else:
                    t_new = t + dt
                lam = dt / dx
                max_cfl = max(max_cfl, lam * speed)
                if len(weights) > 1:
                    prev[:] = u
                for w in weights:
                    _fill(ext, u, g, scheme.boundary, upstream_left, inflow)
                    lo, hi, bad = scheme.stage(flux, u, prev, ext, buf, fq, lam, w, speed)
                    if bad:
                        raise NonFiniteError(
                            f"{scheme.name}: {bad} non-finite cells at T = {t_new:.10g} "
                            f"(step {steps + 1}); the flux returned non-finite values"
                        )
                steps += 1
                t = t_new
            out[k] = u
    return Outcome(out, steps=steps, max_cfl=max_cfl,
                   rhs_evaluations=steps * len(weights),
                   compute_seconds=_time.perf_counter() - clock)


def _warm_up(scheme: FiniteVolume, flux) -> None:
    """Compile the scheme's kernels on four cells, off the clock (numba compiles a
    kernel that takes a limiter function once per limiter and process)."""
    n, g = 4, scheme.ghosts
    u = np.full(n, 0.5 * max(flux.delta0, 1e-3))
    ext = np.empty(n + 2 * g)
    _fill(ext, u, g, "outflow", True, None)
    buf = scheme.buffer(n)
    fq = np.empty(ext.shape if buf is None else buf.shape)
    scheme.stage(flux, u, u.copy(), ext, buf, fq, 0.0, 0.0, 1.0)


@dataclass(frozen=True, kw_only=True)
class Godunov(FiniteVolume):
    """First-order Godunov scheme: piecewise-constant states, exact Riemann flux, Euler.

    .. math::

        u_i^{n+1} = u_i^n - \\frac{\\Delta t}{\\Delta x}
        \\big(F(u_i, u_{i+1}) - F(u_{i-1}, u_i)\\big)

    Monotone (hence TVD, no new extrema) for ``cfl <= 1``.

    Parameters
    ----------
    cfl : float
        ``0 < cfl <= 1`` (default 0.9).
    boundary, inflow, max_steps
        See :class:`FiniteVolume`.
    """

    name: ClassVar[str] = "godunov"
    tvd: ClassVar[bool] = True
    contact: ClassVar[str] = "kept"
    order: ClassVar[float] = 1
    ghosts: ClassVar[int] = 1

    @property
    def cfl_limit(self) -> float:
        """1: a Riemann wave crosses at most one cell per step."""
        return 1.0

    @property
    def stepper(self) -> TimeStepper:
        """Forward Euler."""
        return TIME_STEPPERS["euler"]

    def interfaces(self, ext: np.ndarray, buf: None) -> np.ndarray:
        """``ext`` itself: the states at an interface are its two neighbouring averages."""
        return ext

    @staticmethod
    def sides(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(a[:-1], a[1:])``: left and right of each of the n + 1 interfaces."""
        return a[:-1], a[1:]


@dataclass(frozen=True, kw_only=True)
class Muscl(FiniteVolume):
    """Second-order MUSCL scheme: limited linear states, exact Riemann flux, SSP-RK.

    .. math::

        q^L_{i+1/2} = u_i + \\tfrac12 \\sigma_i, \\quad
        q^R_{i+1/2} = u_{i+1} - \\tfrac12 \\sigma_{i+1}, \\quad
        \\sigma_i = \\mathrm{limiter}(u_i - u_{i-1},\\; u_{i+1} - u_i)

    TVD (no new extrema) for ``cfl <= 1 / (1 + bound / 2)`` of the limiter (1/2 for
    ``mc``, ``van_leer``, ``superbee``; 2/3 for ``minmod``), the SSP time steppers
    keeping the forward-Euler bound. Second order in smooth monotone regions; the
    limiters clip at smooth extrema (first order on a few cells there).

    Parameters
    ----------
    limiter : str
        A name in :data:`~continuum.fv.limiters.LIMITERS` (default ``"mc"``).
    time_stepping : str
        A name in :data:`~continuum.fv.stepping.TIME_STEPPERS` (default ``"ssp_rk2"``).
    cfl : float
        ``0 < cfl <= cfl_limit`` (default 0.45).
    boundary, inflow, max_steps
        See :class:`FiniteVolume`.
    """

    limiter: str = "mc"
    time_stepping: str = "ssp_rk2"
    cfl: float = 0.45

    name: ClassVar[str] = "muscl"
    tvd: ClassVar[bool] = True
    contact: ClassVar[str] = "kept"
    order: ClassVar[float] = 2
    ghosts: ClassVar[int] = 2

    def __post_init__(self) -> None:
        in_set("limiter", self.limiter, LIMITERS)
        in_set("time_stepping", self.time_stepping, TIME_STEPPERS)
        super().__post_init__()

    @property
    def cfl_limit(self) -> float:
        """``1 / (1 + bound / 2)`` of the limiter (forward-Euler TVD bound, SSP kept)."""
        return 1.0 / (1.0 + 0.5 * LIMITERS[self.limiter].bound)

    @property
    def stepper(self) -> TimeStepper:
        """The table named by ``time_stepping``."""
        return TIME_STEPPERS[self.time_stepping]

    def describe(self) -> str:
        """``muscl (limiter=..., time_stepping=...)``."""
        return f"muscl (limiter={self.limiter!r}, time_stepping={self.time_stepping!r})"

    def buffer(self, n: int) -> np.ndarray:
        """Interface states ``[qL; qR]``, shape (2, n + 1)."""
        return np.empty((2, n + 1))

    def interfaces(self, ext: np.ndarray, buf: np.ndarray) -> np.ndarray:
        """Limited states at the n + 1 interfaces from ``ext`` (two ghosts per side)."""
        K.muscl_states(LIMITERS[self.limiter].slope, ext, buf)
        return buf

    @staticmethod
    def sides(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(a[0], a[1])``: the rows ``qL`` and ``qR`` (or their fluxes)."""
        return a[0], a[1]


@dataclass(frozen=True, kw_only=True)
class WavePropagation(Godunov):
    """LeVeque's high-resolution wave-propagation scheme (what PyClaw's classic solver
    runs): the Godunov scheme plus a limited Lax-Wendroff correction, one forward step.

    .. math::

        F_{i-1/2} = F^{G}(u_{i-1}, u_i)
            + \tfrac12 |s|\\Big(1 - \frac{\\Delta t}{\\Delta x}|s|\\Big)
              \\,\\mathrm{limiter}(W_{\\mathrm{upwind}}, W_{i-1/2}),
        \\qquad W_{i-1/2} = u_i - u_{i-1}

    Second order in smooth regions; stable for ``cfl <= 1``. For a nonlinear flux it is
    not strictly TVD at large Courant numbers: at ``cfl = 0.9`` (the default, PyClaw's
    too) the p = 3 pulse overshoots its initial maximum by 1% near breaking, exactly as
    PyClaw's Fortran ``burgers_1D`` does; at ``cfl <= 0.5`` no new extrema were seen for
    p in {0.5, 1.5, 3} and every limiter (tests/continuum/test_fv_wave.py).
    Limiting the *wave* with
    the Lax-Wendroff correction keeps far more of a smooth extremum than limiting the
    *slopes* of a MUSCL reconstruction: on the paper's pulse its error is about 9x
    smaller than ``muscl``'s on the same cells (docs/solvers.md).

    Parameters
    ----------
    limiter : str
        A name in :data:`~continuum.fv.limiters.LIMITERS` (default ``"mc"``); the wave
        limiter ``phi(theta) W`` is the symmetric slope limiter of the two jumps.
    cfl : float
        ``0 < cfl <= 1`` (default 0.9).
    """

    name: ClassVar[str] = "wave_propagation"
    tvd: ClassVar[bool] = False
    contact: ClassVar[str] = "checked"
    order: ClassVar[float] = 2
    ghosts: ClassVar[int] = 2

    limiter: str = "mc"

    def __post_init__(self) -> None:
        in_set("limiter", self.limiter, LIMITERS)
        super().__post_init__()

    # cfl_limit (1) and the forward-Euler stepper are Godunov's: the Lax-Wendroff
    # correction carries the second order in time.

    def describe(self) -> str:
        return f"wave_propagation (limiter={self.limiter!r})"

    @staticmethod
    def sides(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return a[1:-2], a[2:-1]

    def stage(self, flux, u, prev, ext, buf, fq, lam: float, w: float, speed: float):
        """The whole step: ``f`` on every cell (numpy), then one compiled pass."""
        fe = flux_values(flux, ext, fq)
        return K.wave_stage(LIMITERS[self.limiter].slope, u, ext, fe, lam, speed,
                            1 if flux.direction > 0 else -1)
