r"""py-pde's method of lines as an independent continuum comparator (``pypde``).

The conservative upwind semi-discretisation

.. math::

    \frac{dY_i}{dT} = -\frac{f(Y_i) - f(Y_{i-1})}{\Delta X} \quad (\text{direction} = +1;
    \text{forward differences for } -1)

uses py-pde's one-sided operators ``d_dx_backward``/``d_dx_forward`` applied to the
flux values, compiled by numba through ``make_evolution_rate`` (the old
``_make_pde_rhs_numba`` hook is ignored by py-pde 0.59), and py-pde's explicit fixed-step
solvers.  With the forward Euler scheme it is exactly the first-order Godunov scheme
(the flux is monotone); its observed order is 1 (tests/continuum/test_mol.py).

Traps handled (SCIENCE.md section 5): a fixed-step py-pde run ends at
``round(T/dt) dt``, so each interval is split into an integer number of equal steps;
py-pde compiles on every new stepper, so steppers are cached per step size and the
compilation is kept off the recorded wall time (warm-up call).
"""

from __future__ import annotations

import math
import time as _time
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .errors import NonFiniteError
from .solver import Outcome, Solver, speed_bound

__all__ = ["PyPDE"]

#: scheme -> (py-pde solver class name, largest cfl, right-hand sides a step)
SCHEMES = {"euler": ("EulerSolver", 1.0, 1), "rk": ("RungeKuttaSolver", 1.0, 6)}


def _equation(flux, periodic: bool):
    """The py-pde equation object of ``Y_T + f(Y)_X = 0`` (built lazily: py-pde is heavy)."""
    from pde import PDEBase, ScalarField

    sign, alpha, c, d0 = float(flux.direction), float(flux.alpha), float(flux.c), flux.delta0
    operator = "d_dx_backward" if flux.direction > 0 else "d_dx_forward"
    bc = "periodic" if periodic else "auto_periodic_neumann"

    class UpwindConservationLaw(PDEBase):
        def evolution_rate(self, state, t=0.0):
            data = sign * alpha * np.maximum(d0 + state.data, 0.0) ** c
            return -ScalarField(state.grid, data).apply_operator(operator, bc)

        def make_evolution_rate(self, state, backend):
            d_dx = state.grid.make_operator(operator, bc=bc, backend=backend,
                                            dtype=state.dtype)

            def rhs(state_data, t=0.0):
                f = np.empty_like(state_data)
                for i in range(state_data.size):
                    x = d0 + state_data[i]
                    f[i] = sign * alpha * (x if x > 0.0 else 0.0) ** c
                return -d_dx(f)

            return rhs

    return UpwindConservationLaw()


@dataclass(frozen=True, kw_only=True)
class PyPDE(Solver):
    """Conservative upwind method of lines in py-pde (numba backend).

    Parameters
    ----------
    scheme : {"euler", "rk"}
        py-pde's forward Euler (default: exactly the Godunov scheme) or its fixed-step
        Runge-Kutta 5(4) (time error negligible; still first order in space).
    cfl : float
        Courant number ``0 < cfl <= 1`` of the fixed step, from the largest speed of
        the initial data (a bound for all times: the entropy solution stays within the
        initial range and the speed is monotone in Y).
    boundary : {"outflow", "periodic"}
    progress : bool
        A progress bar over the requested times.
    """

    name: ClassVar[str] = "pypde"
    order: ClassVar[float] = 1
    requires: ClassVar[tuple[str, ...]] = ("pde",)

    scheme: str = "euler"
    cfl: float = 0.9
    boundary: str = "outflow"
    progress: bool = False

    def __post_init__(self):
        if self.scheme not in SCHEMES:
            raise ValueError(f"`scheme` = {self.scheme!r} is unknown; allowed: "
                             f"{', '.join(SCHEMES)}")
        if not (isinstance(self.cfl, int | float) and 0 < self.cfl <= SCHEMES[self.scheme][1]):
            raise ValueError(f"`cfl` = {self.cfl!r} is out of range; allowed: "
                             f"0 < cfl <= {SCHEMES[self.scheme][1]}")
        if self.boundary not in ("outflow", "periodic"):
            raise ValueError(f"`boundary` = {self.boundary!r} is unknown; allowed: "
                             "'outflow', 'periodic'")

    def _solve(self, flux, profile, grid, times) -> Outcome:
        import pde
        import pde.solvers

        q0 = profile.cell_averages(grid.edges)
        speed = speed_bound(flux, float(q0.min()), float(q0.max()), self.name)
        periodic = self.boundary == "periodic"
        pgrid = pde.CartesianGrid([[grid.x_min, grid.x_max]], [grid.cells], periodic=periodic)
        field = pde.ScalarField(pgrid, q0.copy())
        eq = _equation(flux, periodic)
        dt_max = self.cfl * grid.dx / max(speed, 1e-300)
        steppers: dict[float, object] = {}
        frames, steps, clock, t_now = [], 0, 0.0, 0.0
        bar = None
        if self.progress:
            from tqdm.auto import tqdm

            bar = tqdm(total=len(times), desc="py-pde", unit="frame", leave=False)
        for t in times:
            if t > t_now:
                n = max(1, math.ceil((t - t_now) / dt_max * (1 - 1e-12)))
                dt = (t - t_now) / n
                key = round(dt, 15)
                if key not in steppers:
                    cls = getattr(pde.solvers, SCHEMES[self.scheme][0])
                    solver = cls(eq, backend="numba", adaptive=False)
                    steppers[key] = solver.make_stepper(field, dt=dt)
                    steppers[key](field.copy(), 0.0, dt)  # compile off the clock
                t0 = _time.perf_counter()
                steppers[key](field, t_now, t)
                clock += _time.perf_counter() - t0
                steps += n
                t_now = float(t)
            data = np.array(field.data, dtype=float)
            if not np.all(np.isfinite(data)):
                raise NonFiniteError(f"py-pde produced a non-finite value by T = {t:.6g}; "
                                     "reduce `cfl`")
            frames.append(data)
            if bar is not None:
                bar.update(1)
        if bar is not None:
            bar.close()
        return Outcome(np.array(frames), steps=steps, max_cfl=self.cfl if steps else None,
                       rhs_evaluations=steps * SCHEMES[self.scheme][2],
                       compute_seconds=clock)
