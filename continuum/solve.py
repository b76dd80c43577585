"""One entry point for every continuum method: :func:`solve` and the :data:`SOLVERS` table.

The registry is the only list of methods: the CLI choices, ``hertzshock methods``, the
docs tables and the test parametrization all come from it.
"""

from __future__ import annotations

import dataclasses
import difflib

import numpy as np

from .claw import Clawpack, SharpClaw
from .exact import Characteristics, LaxOleinik
from .field import ContinuumField
from .flux import CappedFlux, Flux
from .fv.grid import Grid
from .fv.schemes import Godunov, Muscl, WavePropagation
from .longwave import LongWave
from .mol import PyPDE
from .profiles import Profile
from .psystem import PSystemClawpack, PSystemFV
from .solver import Solver

__all__ = ["SOLVERS", "get_solver", "solve"]

#: Method name -> solver class (each with ``name``, ``order``, ``requires``).
SOLVERS: dict[str, type[Solver]] = {
    cls.name: cls for cls in (
        Characteristics, LaxOleinik, Godunov, Muscl, WavePropagation, Clawpack, SharpClaw,
        PyPDE, PSystemFV, PSystemClawpack, LongWave)
}


def get_solver(method: str | type[Solver] | Solver, **options) -> Solver:
    """A configured solver from a registry name, a solver class or an instance.

    Raises
    ------
    ValueError
        Unknown name (the message lists the names and suggests the closest).
    TypeError
        An option the method does not have, or options given with an instance.
    """
    if isinstance(method, Solver):
        if options:
            raise TypeError(
                f"options {sorted(options)} given with a configured {method.name!r} solver; "
                "pass the method by name or class instead"
            )
        return method
    if isinstance(method, type) and issubclass(method, Solver):
        cls = method
    elif isinstance(method, str) and method in SOLVERS:
        cls = SOLVERS[method]
    else:
        near = difflib.get_close_matches(str(method), list(SOLVERS), n=1, cutoff=0.4)
        hint = f"; did you mean {near[0]!r}?" if near else ""
        raise ValueError(f"`method` must be one of {tuple(SOLVERS)}, got {method!r}{hint}")
    allowed = [f.name for f in dataclasses.fields(cls)]
    unknown = sorted(set(options) - set(allowed))
    if unknown:
        raise TypeError(
            f"method {cls.name!r} has no option(s) {unknown}; allowed: {sorted(allowed)}"
        )
    return cls(**options)


def solve(
    flux: Flux | CappedFlux,
    profile: Profile,
    grid: Grid,
    times: np.ndarray,
    method: str | type[Solver] | Solver = "muscl",
    *,
    max_memory: float | None = None,
    **options,
) -> ContinuumField:
    """Solve the quasi-continuum ``Y_T + f(Y)_X = 0`` from ``profile`` on ``grid``.

    .. math::

        Y_T + \\partial_X f(Y) = 0, \\qquad Y(X, 0) = Y_0(X)

    Parameters
    ----------
    flux : Flux or CappedFlux
        The signed flux (direction, p, delta0).
    profile : Profile
        Initial data ``Y0 >= -delta0``.
    grid : Grid
        Uniform cells; finite volumes start from the exact cell averages.
    times : array_like, shape (n_t,)
        Strictly increasing snapshot times ``T >= 0`` (continuum units).
    method : str, Solver class or Solver
        A name in :data:`SOLVERS` (``"characteristics"``, ``"lax_oleinik"``,
        ``"godunov"``, ``"muscl"``), a class, or a configured instance.
    max_memory : float, optional
        Memory cap in bytes of this call (default: the grid's, 4 GiB): a run whose
        stored times and work arrays are over it is refused before anything is
        allocated (:class:`~continuum.errors.TooLargeError`).
    **options
        The method's options, e.g. ``limiter="van_leer"``, ``cfl=0.4``,
        ``boundary="periodic"``, ``time_stepping="ssp_rk3"``, ``max_steps``, ``theta``.

    Returns
    -------
    ContinuumField
        ``strain`` of shape (n_t, grid.cells) with ``stats`` and ``meta``.

    Examples
    --------
    >>> from continuum import Flux, Sech, solve
    >>> from continuum.fv import Grid
    >>> field = solve(Flux(p=1.5, delta0=0.01), Sech(), Grid(x_min=-60, x_max=90, cells=300),
    ...               [0.0, 50.0], method="godunov")
    >>> field.strain.shape
    (2, 300)
    """
    return get_solver(method, **options).run(flux, profile, grid, times,
                                             max_memory=max_memory)
