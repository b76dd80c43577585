"""PyClaw (classic and SharpClaw) through ``continuum.solve``: orders, the p = 3 Burgers
map, conservation, mirror symmetry, guard rails and typed errors."""

import subprocess
import sys

import numpy as np
import pytest

from continuum import Flux, Sech, Step, shock_time, solve
from continuum.errors import CFLError, IncompleteRunError
from continuum.fv import Grid
from continuum.solve import SOLVERS

FLUX = Flux(p=1.5, delta0=0.01)
PULSE = Sech(a=0.01, b=0.3)
T_S = shock_time(FLUX, PULSE).time
# Wide enough that the sech tail at the ends is below 1e-12 of the amplitude: an
# outflow boundary on a non-zero tail caps the error of the high-order schemes.
WIDE = dict(x_min=-100.0, x_max=140.0)


def l1_errors(method, cells, t, **options):
    errs = []
    for n in cells:
        grid = Grid(cells=n, **WIDE)
        exact = solve(FLUX, PULSE, grid, [t], method="characteristics").strain[-1]
        field = solve(FLUX, PULSE, grid, [t], method=method, **options)
        errs.append(np.sum(np.abs(field.strain[-1] - exact)) * grid.dx / PULSE.mass())
    return np.array(errs)


def observed_order(errs):
    return np.log2(errs[:-1] / errs[1:])


def test_claw_methods_are_registered():
    assert {"clawpack", "sharpclaw"} <= set(SOLVERS)
    assert SOLVERS["clawpack"].requires == ("clawpack",)


@pytest.mark.parametrize("limiter", ["none", "mc"])
def test_clawpack_observed_order_before_the_shock(limiter):
    # Declared order 2; the mc limiter clips at the pulse's maximum (measured 1.89, 1.93).
    orders = observed_order(l1_errors("clawpack", [480, 960, 1920], 0.5 * T_S,
                                      limiter=limiter))
    assert np.all(np.abs(orders - SOLVERS["clawpack"].order) < 0.2), orders


def test_sharpclaw_is_more_accurate_than_classic():
    sharp = l1_errors("sharpclaw", [960], 0.25 * T_S)[0]
    classic = l1_errors("clawpack", [960], 0.25 * T_S)[0]
    assert sharp < 1e-4 and sharp < classic / 5


@pytest.mark.slow
def test_sharpclaw_observed_order_before_the_shock():
    # WENO5-JS loses accuracy at smooth extrema (Henrick et al. 2005): measured 4.6, 4.6.
    orders = observed_order(l1_errors("sharpclaw", [666, 1333, 2666], 0.25 * T_S))
    assert np.all(orders > SOLVERS["sharpclaw"].order - 0.7), orders


def test_clawpack_python_riemann_matches_fortran_burgers_for_p3():
    flux = Flux(p=3.0, delta0=0.01)
    grid = Grid(cells=400, **WIDE)
    t_s = shock_time(flux, PULSE).time
    times = [0.5 * t_s, 2.0 * t_s]
    ours = solve(flux, PULSE, grid, times, method="clawpack")
    fortran = solve(flux, PULSE, grid, times, method="clawpack", riemann="burgers")
    scale = PULSE.a
    assert np.max(np.abs(ours.strain - fortran.strain)) < 1e-10 * scale
    assert ours.stats.steps == fortran.stats.steps


@pytest.mark.parametrize("method", ["clawpack", "sharpclaw"])
def test_claw_mass_is_conserved_past_the_shock(method):
    grid = Grid(cells=480, **WIDE)
    field = solve(FLUX, PULSE, grid, [0.0, 2.0 * T_S], method=method, boundary="periodic")
    before, after = field.strain.sum(axis=1) * grid.dx
    assert abs(after - before) < 1e-12 * before


def test_clawpack_left_moving_mirrors_right_moving():
    grid = Grid(x_min=-120.0, x_max=120.0, cells=480)
    right = solve(FLUX, PULSE, grid, [2.0 * T_S], method="clawpack")
    left = solve(Flux(p=1.5, delta0=0.01, direction=-1), PULSE, grid, [2.0 * T_S],
                 method="clawpack")
    assert np.max(np.abs(left.strain[-1][::-1] - right.strain[-1])) < 1e-13


def test_clawpack_no_new_extrema_with_a_tvd_limiter():
    grid = Grid(cells=480, **WIDE)
    field = solve(FLUX, PULSE, grid, [T_S, 2.0 * T_S, 4.0 * T_S], method="clawpack")
    y0 = PULSE.cell_averages(grid.edges)
    assert field.strain.max() <= y0.max() * (1 + 1e-12)
    assert field.strain.min() >= y0.min() - 1e-12 * y0.max()


def test_clawpack_budget_exhausted_raises_incomplete_run():
    grid = Grid(cells=200, **WIDE)
    with pytest.raises(IncompleteRunError, match="max_steps"):
        solve(FLUX, PULSE, grid, [T_S], method="clawpack", max_steps=5)


def test_clawpack_infinite_speed_raises_cfl_error():
    # p < 1 at zero precompression: the vacuum state Y = 0 moves infinitely fast.
    grid = Grid(x_min=-10.0, x_max=10.0, cells=100)
    with pytest.raises(CFLError, match="infinite"):
        solve(Flux(p=0.5, delta0=0.0), Step(left=0.01, right=0.0), grid, [1.0],
              method="clawpack")


@pytest.mark.parametrize(("option", "value", "match"), [
    ("cfl", 1.5, "`cfl`"), ("scheme_order", 3, "`scheme_order`"),
    ("limiter", "vanleer", "`limiter`"), ("boundary", "wall", "`boundary`"),
    ("riemann", "roe", "`riemann`"),
])
def test_clawpack_rejects_bad_options(option, value, match):
    with pytest.raises(ValueError, match=match):
        SOLVERS["clawpack"](**{option: value})


def test_sharpclaw_cfl_limit_is_half():
    with pytest.raises(ValueError, match="0 < cfl <= 0.5"):
        SOLVERS["sharpclaw"](cfl=0.6)


def test_burgers_map_needs_p3():
    with pytest.raises(ValueError, match="p = 3"):
        solve(FLUX, PULSE, Grid(cells=100, **WIDE), [1.0], method="clawpack",
              riemann="burgers")


def test_pyclaw_import_leaves_no_log_file(tmp_path):
    code = "from continuum.claw import load_pyclaw; load_pyclaw()"
    subprocess.run([sys.executable, "-W", "error", "-c", code], cwd=tmp_path, check=True,
                   capture_output=True)
    assert not (tmp_path / "pyclaw.log").exists()


def test_godunov_agrees_with_fortran_burgers_first_order_for_p3():
    # Both are the first-order Godunov scheme (upwind for this monotone flux); they may
    # differ only through their time steps, far less than either differs from exact.
    flux = Flux(p=3.0, delta0=0.01)
    grid = Grid(cells=480, **WIDE)
    t = 2.0 * shock_time(flux, PULSE).time
    exact = solve(flux, PULSE, grid, [t], method="lax_oleinik").strain[-1]
    ours = solve(flux, PULSE, grid, [t], method="godunov").strain[-1]
    fortran = solve(flux, PULSE, grid, [t], method="clawpack", riemann="burgers",
                    scheme_order=1).strain[-1]
    l1 = lambda a, b: np.sum(np.abs(a - b)) * grid.dx  # noqa: E731
    assert l1(ours, fortran) < 0.2 * l1(ours, exact)
    muscl = solve(flux, PULSE, grid, [t], method="muscl").strain[-1]
    assert l1(muscl, exact) < 0.5 * l1(ours, exact)  # second order pays off past the shock
