"""py-pde's method of lines (``pypde``): first order, conservative, compile time kept
off the clock, typed errors."""

import time

import numpy as np
import pytest

from continuum import Flux, Sech, Step, shock_time, solve
from continuum.errors import CFLError
from continuum.fv import Grid
from continuum.solve import SOLVERS

FLUX = Flux(p=1.5, delta0=0.01)
PULSE = Sech(a=0.01, b=0.3)
T_S = shock_time(FLUX, PULSE).time
WIDE = dict(x_min=-100.0, x_max=140.0)


def test_pypde_observed_order_before_the_shock():
    errs = []
    for cells in (480, 960):
        grid = Grid(cells=cells, **WIDE)
        exact = solve(FLUX, PULSE, grid, [0.5 * T_S], method="characteristics").strain[-1]
        field = solve(FLUX, PULSE, grid, [0.5 * T_S], method="pypde")
        errs.append(np.sum(np.abs(field.strain[-1] - exact)) * grid.dx / PULSE.mass())
    order = np.log2(errs[0] / errs[1])  # measured 0.93 (480 -> 960), 0.97 (960 -> 1920)
    assert abs(order - SOLVERS["pypde"].order) < 0.2, order


def test_pypde_conserves_mass_and_keeps_compile_time_off_the_clock():
    grid = Grid(cells=240, **WIDE)
    start = time.perf_counter()
    field = solve(FLUX, PULSE, grid, [0.0, T_S, 2.0 * T_S], method="pypde",
                  boundary="periodic", scheme="rk")
    elapsed = time.perf_counter() - start
    mass = field.strain.sum(axis=1) * grid.dx
    assert np.all(np.abs(mass - mass[0]) < 1e-12 * mass[0])
    assert field.stats.steps > 0 and field.stats.rhs_evaluations == 6 * field.stats.steps
    # numba compiles each new py-pde stepper (seconds); the solver part takes far less.
    assert field.stats.wall_seconds < 0.5 * elapsed
    assert field.strain.max() <= PULSE.a * (1 + 1e-12)  # monotone scheme: no new maximum


def test_pypde_infinite_speed_raises_cfl_error():
    grid = Grid(x_min=-10.0, x_max=10.0, cells=100)
    with pytest.raises(CFLError, match="infinite"):
        solve(Flux(p=0.5, delta0=0.0), Step(left=0.01, right=0.0), grid, [1.0],
              method="pypde")


@pytest.mark.parametrize(("option", "value", "match"), [
    ("scheme", "heun", "`scheme`"), ("cfl", 0.0, "`cfl`"), ("cfl", 1.5, "`cfl`"),
    ("boundary", "inflow", "`boundary`"),
])
def test_pypde_rejects_bad_options(option, value, match):
    with pytest.raises(ValueError, match=match):
        SOLVERS["pypde"](**{option: value})
