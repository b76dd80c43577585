r"""Clawpack's PyClaw as a continuum solver: classic (Lax-Wendroff-LeVeque) and SharpClaw.

PyClaw solves :math:`Y_T + f(Y)_X = 0` with a Riemann solver written here in
vectorized Python for :math:`f = \pm\alpha(\delta_0 + Y)^c` (one wave: the jump, moving
at the Rankine-Hugoniot speed; fluctuations split at the exact Godunov flux, so
transonic rarefactions need no entropy fix).  For ``p = 3`` the problem maps exactly to
Burgers, :math:`u = 2\alpha(\delta_0 + Y)`, and PyClaw's own Fortran ``burgers_1D``
serves as an independent reference (:func:`run_pyclaw` with ``riemann="burgers"``).

Guard rails around PyClaw's traps (docs/science.md, section 5):

* ``import clawpack.pyclaw`` writes ``pyclaw.log`` into the working directory: the
  import skips PyClaw's logging configuration;
* the step budget ``max_steps`` comes from the CFL estimate, and running out of it
  raises :class:`IncompleteRunError` (PyClaw's bare ``Exception``);
* every frame's time is checked against the requested time, and its values for
  finiteness (a NaN wave speed passes PyClaw's CFL check) and contact loss
  (``delta0 + Y < 0`` beyond rounding, as the finite volumes of :mod:`continuum.fv` do);
* a custom Python Riemann solver needs ``kernel_language = "Python"`` and
  ``num_eqn``/``num_waves`` set by hand.
"""

from __future__ import annotations

import time as _time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ._checks import courant, in_set, integer, optional_fraction
from .errors import CFLError, ContactLossError, IncompleteRunError, NonFiniteError
from .flux import CappedFlux, Flux
from .fv.schemes import CONTACT_TOL
from .riemann import osher_flux
from .solver import Outcome, Solver, floored_flux, speed_bound

__all__ = ["ClawResult", "Clawpack", "SharpClaw", "load_pyclaw", "run_pyclaw"]

_PYCLAW = None
#: PyClaw's wave limiters, name -> its integer code (``solver.limiters``); the names are
#: those of :data:`continuum.fv.LIMITERS`, the slope limiters of our own schemes.
CLAW_LIMITERS = {"none": 0, "minmod": 1, "superbee": 2, "van_leer": 3, "mc": 4}


def load_pyclaw():
    """Import ``clawpack.pyclaw`` without its logging configuration.

    PyClaw's ``__init__`` runs ``logging.config.fileConfig``, which opens ``pyclaw.log``
    in the working directory (and a syslog socket it never closes).  The call is
    skipped for the import; PyClaw's loggers then fall back to the root logger.
    """
    global _PYCLAW
    if _PYCLAW is None:
        import logging.config
        from unittest import mock

        with mock.patch.object(logging.config, "fileConfig"):
            from clawpack import pyclaw
        _PYCLAW = pyclaw
    return _PYCLAW


def riemann_solver(flux: Flux):
    """PyClaw's Python Riemann-solver callable for ``flux`` (one equation, one wave)."""

    def rp(q_l, q_r, aux_l, aux_r, problem_data):
        ql, qr = q_l[0], q_r[0]
        fl, fr = flux.f(ql), flux.f(qr)
        fstar = osher_flux(flux, ql, qr)
        wave = (qr - ql)[None, None, :]
        speed = flux.rankine_hugoniot(ql, qr)[None, :]
        return wave, speed, (fstar - fl)[None, :], (fr - fstar)[None, :]

    return rp


@dataclass(frozen=True)
class ClawResult:
    """Frames of a PyClaw run: times, cell averages (n_t, n_x), and its cost."""

    t: np.ndarray
    strain: np.ndarray
    steps: int
    cfl_max: float
    wall_seconds: float


#: The Riemann solvers PyClaw can be given: ours for any flux, or its Fortran Burgers.
RIEMANN = ("python", "burgers")


def _check_options(*, kind, order, limiter, cfl, boundary, riemann, max_steps,
                   order_name="order", of=None) -> None:
    """The PyClaw options, checked once for :func:`run_pyclaw` and the solver classes."""
    in_set("kind", kind, ("classic", "sharpclaw"))
    in_set(order_name, order, (1, 2))
    in_set("limiter", limiter, CLAW_LIMITERS)
    courant(cfl, 1.0 if kind == "classic" else 0.5, of or kind)
    in_set("boundary", boundary, Clawpack.boundaries)
    in_set("riemann", riemann, RIEMANN)
    integer("max_steps", max_steps, optional=True)


def run_pyclaw(flux: Flux, q0: np.ndarray, x_min: float, x_max: float, times, *,
               kind="classic", order=2, limiter="mc", cfl=0.9, boundary="outflow",
               riemann="python", max_steps=None) -> ClawResult:
    """Run PyClaw from the cell averages ``q0`` and return the frames at ``times``.

    Parameters
    ----------
    flux : Flux
    q0 : ndarray, shape (n_x,)
        Initial cell averages on ``n_x`` equal cells of ``[x_min, x_max]``.
    times : sequence of float
        Increasing output times ``>= 0``.
    kind : {"classic", "sharpclaw"}
        ``ClawSolver1D`` (order 1 or 2, TVD wave limiters) or ``SharpClawSolver1D``
        (WENO5 with PyClaw's default ten-stage fourth-order SSP Runge-Kutta, SSP104).
    order : {1, 2}
        Classic solver only.
    limiter : {"none", "minmod", "superbee", "van_leer", "mc"}
        Classic solver's wave limiter.
    cfl : float
        Desired Courant number, ``0 < cfl <= 1`` (classic) or ``<= 0.5`` (sharpclaw).
    boundary : {"outflow", "periodic"}
    riemann : {"python", "burgers"}
        Our Python solver for ``flux``, or PyClaw's Fortran ``burgers_1D`` on the mapped
        variable ``u = 2 alpha (d0 + Y)`` (``p = 3`` only).
    max_steps : int, optional
        Step budget of the whole run (all frames); default ten times the CFL estimate
        of the steps needed.
    """
    _check_options(kind=kind, order=order, limiter=limiter, cfl=cfl, boundary=boundary,
                   riemann=riemann, max_steps=max_steps)
    if riemann == "burgers" and (flux.p != 3 or isinstance(flux, CappedFlux)):
        raise ValueError(f"`riemann` = 'burgers' maps p = 3 only; got `p` = {flux.p!r}")
    q0 = np.asarray(q0, dtype=float)
    times = np.asarray(times, dtype=float)

    pyclaw = load_pyclaw()
    if riemann == "burgers":
        from clawpack import riemann as rmod

        rp, scale = rmod.burgers_1D, 2.0 * flux.alpha
        q_init = scale * (flux.delta0 + q0) * flux.direction
    else:
        rp, scale, q_init = riemann_solver(flux), 1.0, q0

    if kind == "classic":
        solver = pyclaw.ClawSolver1D(rp)
        solver.order = order
        solver.limiters = CLAW_LIMITERS[limiter]
        solver.cfl_max = 1.0
    else:
        solver = pyclaw.SharpClawSolver1D(rp)
        solver.weno_order = 5
        solver.cfl_max = 0.5 * 1.1
    if riemann == "python":
        solver.kernel_language = "Python"
        solver.num_eqn, solver.num_waves, solver.fwave = 1, 1, False
    solver.cfl_desired = cfl
    bc = pyclaw.BC.periodic if boundary == "periodic" else pyclaw.BC.extrap
    solver.bc_lower[0] = solver.bc_upper[0] = bc

    x = pyclaw.Dimension(x_min, x_max, q0.size, name="x")
    domain = pyclaw.Domain(x)
    state = pyclaw.State(domain, 1)
    state.problem_data["efix"] = True
    state.q[0, :] = q_init
    solution = pyclaw.Solution(state, domain)
    dx = (x_max - x_min) / q0.size
    speed = speed_bound(flux, float(q0.min()), float(q0.max()), kind)
    budget = int(10 * (times[-1] * speed / (cfl * dx)) + 1000) if max_steps is None \
        else int(max_steps)
    solver.max_steps = budget
    solver.dt_initial = cfl * dx / max(speed, 1e-12)
    solver.dt_max = max(times[-1], 1.0)

    contact_tol = CONTACT_TOL * max(float(np.abs(q0).max()), flux.delta0)
    frames, clock = [], 0.0
    for t in times:
        t0 = _time.perf_counter()
        try:
            if t > solution.t:
                # PyClaw's max_steps counts the steps of one call: keep it a total budget
                solver.max_steps = budget - int(solver.status["numsteps"])
                solver.evolve_to_time(solution, float(t))
        except Exception as exc:  # PyClaw raises bare Exception: translate it
            text = str(exc)
            if "Maximum number of timesteps" in text:
                raise IncompleteRunError(
                    f"PyClaw stopped at T = {solution.t:.6g} before T = {t:.6g}: the step "
                    f"budget max_steps = {budget} ran out; raise `max_steps`") from exc
            if "CFL" in text:
                raise CFLError(f"PyClaw: {text} (at T = {solution.t:.6g})") from exc
            raise
        clock += _time.perf_counter() - t0
        if abs(solution.t - t) > 1e-9 * max(1.0, abs(t)):
            raise IncompleteRunError(f"PyClaw's frame is at T = {solution.t!r}, "
                                     f"not the requested T = {t!r}")
        q = np.array(solution.state.q[0], dtype=float)
        if not np.all(np.isfinite(q)):
            bad = int(np.flatnonzero(~np.isfinite(q))[0])
            raise NonFiniteError(f"PyClaw produced a non-finite value in cell {bad} "
                                 f"by T = {t:.6g}; reduce `cfl` or refine the grid")
        y = q / scale * flux.direction - flux.delta0 if riemann == "burgers" else q
        if float(y.min()) < -flux.delta0 - contact_tol:
            raise ContactLossError(
                f"PyClaw ({kind}): a state fell to {float(y.min())!r} < -delta0 = "
                f"{-flux.delta0!r} by T = {t:.6g} (an undershoot: the beads would separate); "
                "use a TVD method (godunov, muscl, scheme_order=1), lower `cfl` or raise "
                "`delta0`")
        frames.append(y)
    return ClawResult(t=times.copy(), strain=np.array(frames),
                      steps=int(solver.status["numsteps"]),
                      cfl_max=float(solver.status["cflmax"]), wall_seconds=clock)


@dataclass(frozen=True, kw_only=True)
class Clawpack(Solver):
    """PyClaw's classic solver (``ClawSolver1D``) with our Python Riemann solver.

    Parameters
    ----------
    scheme_order : {1, 2}
        1: Godunov; 2: Lax-Wendroff-LeVeque with wave limiters (default).
    limiter : {"mc", "minmod", "superbee", "van_leer", "none"}
    cfl : float
        Desired Courant number, ``0 < cfl <= 1`` (default 0.9).
    boundary : {"outflow", "periodic"}
    riemann : {"python", "burgers"}
        ``"burgers"`` runs PyClaw's Fortran ``burgers_1D`` on ``u = 2 alpha (d0 + Y)``
        (p = 3 only): an independent reference.
    max_steps : int, optional
        Step budget (default ten times the CFL estimate).
    theta : float or None
        ``0 < theta < 1``: solve the capped law (flux linear below ``theta * amplitude``,
        :class:`~continuum.flux.CappedFlux`), as every other method does with the same
        ``theta``; required for ``p < 1`` with ``delta0 = 0`` (infinite speed at
        ``Y = 0``). Not with ``riemann="burgers"``.
    """

    name: ClassVar[str] = "clawpack"
    contact: ClassVar[str] = "checked"
    boundaries: ClassVar[tuple[str, ...]] = ("outflow", "periodic")
    step_budget: ClassVar[int] = 3_000
    order: ClassVar[float] = 2
    requires: ClassVar[tuple[str, ...]] = ("clawpack",)
    kind: ClassVar[str] = "classic"

    scheme_order: int = 2
    limiter: str = "mc"
    cfl: float = 0.9
    boundary: str = "outflow"
    riemann: str = "python"
    max_steps: int | None = None
    theta: float | None = None

    def __post_init__(self):
        _check_options(kind=self.kind, order=self.scheme_order, limiter=self.limiter,
                       cfl=self.cfl, boundary=self.boundary, riemann=self.riemann,
                       max_steps=self.max_steps, order_name="scheme_order", of=self.name)
        object.__setattr__(self, "theta", optional_fraction("theta", self.theta))
        if self.theta is not None and self.riemann == "burgers":
            raise ValueError(f"`theta` = {self.theta!r} caps the flux, which PyClaw's "
                             "Fortran Burgers solver cannot; use riemann='python' with theta")

    def _solve(self, flux, profile, grid, times) -> Outcome:
        flux = floored_flux(flux, profile, self.theta, self.name)
        result = run_pyclaw(flux, profile.cell_averages(grid.edges), grid.x_min, grid.x_max,
                            times, kind=self.kind, order=self.scheme_order,
                            limiter=self.limiter, cfl=self.cfl, boundary=self.boundary,
                            riemann=self.riemann, max_steps=self.max_steps)
        return Outcome(result.strain, steps=result.steps, max_cfl=result.cfl_max,
                       rhs_evaluations=result.steps * (1 if self.kind == "classic" else 3),
                       compute_seconds=result.wall_seconds)


@dataclass(frozen=True, kw_only=True)
class SharpClaw(Clawpack):
    """PyClaw's ``SharpClawSolver1D``: WENO5 reconstruction, PyClaw's default time
    stepping (``SSP104``: ten stages, fourth order), ``cfl <= 0.5``.

    ``scheme_order`` and ``limiter`` do not apply.  The declared ``order`` is 4: at a
    fixed Courant number the time step shrinks with the cell, so the fourth-order time
    stepping bounds the global order, whatever WENO5's spatial order. Observed L1 order
    on the sech pulse before breaking: 4.2 to 4.6 (at these resolutions the spatial error
    still dominates; WENO5-JS also loses accuracy at smooth extrema, Henrick et al. 2005),
    see tests/continuum/test_claw.py and docs/studies.md.
    """

    name: ClassVar[str] = "sharpclaw"
    step_budget: ClassVar[int] = 1_500
    order: ClassVar[float] = 4
    kind: ClassVar[str] = "sharpclaw"

    cfl: float = 0.45
