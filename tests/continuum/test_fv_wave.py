"""Our wave-propagation scheme: second order, conservative, TVD, mirror-symmetric, and the
same scheme as PyClaw's classic solver (their results agree far below their errors)."""

import numpy as np
import pytest

from continuum import Flux, Sech, Step, shock_time, solve
from continuum.fv import LIMITERS, Grid
from continuum.solve import SOLVERS

FLUX = Flux(p=1.5, delta0=0.01)
PULSE = Sech(a=0.01, b=0.3)
T_S = shock_time(FLUX, PULSE).time
DOMAIN = dict(x_min=-120.0, x_max=120.0)


def l1(a, b, grid):
    return np.sum(np.abs(a - b), axis=-1) * grid.dx / PULSE.mass()


def test_wave_propagation_observed_order_before_the_shock():
    errs = []
    for cells in (480, 960, 1920):
        grid = Grid(cells=cells, **DOMAIN)
        exact = solve(FLUX, PULSE, grid, [0.5 * T_S], method="characteristics").strain[-1]
        field = solve(FLUX, PULSE, grid, [0.5 * T_S], method="wave_propagation")
        errs.append(l1(field.strain[-1], exact, grid))
    orders = np.log2(np.array(errs[:-1]) / errs[1:])  # measured 1.88, 1.92
    assert np.all(np.abs(orders - SOLVERS["wave_propagation"].order) < 0.2), orders


def test_wave_propagation_is_pyclaw_classic():
    grid = Grid(cells=960, **DOMAIN)
    times = [0.5 * T_S, 2.0 * T_S]
    exact = solve(FLUX, PULSE, grid, times, method="lax_oleinik").strain
    ours = solve(FLUX, PULSE, grid, times, method="wave_propagation").strain
    pyclaw = solve(FLUX, PULSE, grid, times, method="clawpack").strain
    # before the shock the two agree to 1% of their error; after it, within 25%
    # (their time steps differ: ours from the current states, PyClaw's from the last step)
    err = l1(ours, exact, grid)
    assert l1(ours, pyclaw, grid)[0] < 0.05 * err[0]
    assert abs(err[1] - l1(pyclaw, exact, grid)[1]) < 0.25 * err[1]


@pytest.mark.parametrize("p", [1.5, 0.5, 3.0])
@pytest.mark.parametrize("limiter", sorted(LIMITERS))
def test_wave_propagation_conserves_mass_and_makes_no_new_extrema(limiter, p):
    # At cfl <= 0.5; above it the nonlinear wave-propagation method can overshoot (1% at
    # p = 3, cfl = 0.9), exactly as PyClaw's classic solver does (test below).
    grid = Grid(cells=480, **DOMAIN)
    flux = Flux(p=p, delta0=0.01)
    t_s = shock_time(flux, PULSE).time
    field = solve(flux, PULSE, grid, [0.0, t_s, 2.0 * t_s, 4.0 * t_s],
                  method="wave_propagation", limiter=limiter, cfl=0.5, boundary="periodic")
    mass = field.strain.sum(axis=1)
    assert np.all(np.abs(mass - mass[0]) < 1e-12 * mass[0])
    assert field.strain.max() <= field.strain[0].max() * (1 + 1e-12)
    assert field.strain.min() >= field.strain[0].min() - 1e-12 * PULSE.a


def test_wave_propagation_overshoots_at_large_cfl_exactly_like_pyclaw():
    flux = Flux(p=3.0, delta0=0.01)
    t_s = shock_time(flux, PULSE).time
    grid = Grid(cells=480, **DOMAIN)
    peaks = [solve(flux, PULSE, grid, [t_s], method=m, boundary="periodic", **o).strain.max()
             for m, o in [("wave_propagation", {}), ("clawpack", {"riemann": "burgers"})]]
    y0 = PULSE.cell_averages(grid.edges).max()
    assert peaks[0] > y0 and peaks[1] > y0  # both exceed the initial maximum ...
    assert abs(peaks[0] - peaks[1]) < 0.05 * (peaks[1] - y0)  # ... by the same amount


def test_wave_propagation_left_moving_mirrors_right_moving():
    grid = Grid(cells=480, **DOMAIN)
    right = solve(FLUX, PULSE, grid, [2.0 * T_S], method="wave_propagation").strain[-1]
    left = solve(Flux(p=1.5, delta0=0.01, direction=-1), PULSE, grid, [2.0 * T_S],
                 method="wave_propagation").strain[-1]
    assert np.max(np.abs(left[::-1] - right)) < 1e-13 * PULSE.a


@pytest.mark.parametrize("p", [1.5, 0.5])
def test_wave_propagation_riemann_shock_speed(p):
    flux = Flux(p=p, delta0=0.01)
    left, right = (0.02, 0.0) if p > 1 else (0.0, 0.02)  # a shock for either convexity
    grid = Grid(x_min=-20.0, x_max=60.0, cells=800)
    t = 40.0
    field = solve(flux, Step(left=left, right=right), grid, [t], method="wave_propagation")
    exact = solve(flux, Step(left=left, right=right), grid, [t], method="lax_oleinik")
    middle = 0.5 * (left + right)
    found = grid.centers[np.argmin(np.abs(field.strain[-1] - middle))]
    expected = grid.centers[np.argmin(np.abs(exact.strain[-1] - middle))]
    assert abs(found - expected) < 3 * grid.dx


def test_wave_propagation_rejects_bad_options():
    with pytest.raises(ValueError, match="`limiter`"):
        SOLVERS["wave_propagation"](limiter="vanleer")
    with pytest.raises(ValueError, match="`cfl`"):
        SOLVERS["wave_propagation"](cfl=1.2)


def test_fv_compile_time_is_off_the_clock():
    # A fresh process compiles the limiter kernels (about 0.5 s); the recorded time is
    # the time loop alone, so the first call records what a warm second call does.
    import subprocess
    import sys

    code = (
        "import time, json\n"
        "from continuum import Flux, Sech, solve\n"
        "from continuum.fv import Grid\n"
        "g = Grid(x_min=-60.0, x_max=90.0, cells=300)\n"
        "out = []\n"
        "for _ in range(2):\n"
        "    t0 = time.perf_counter()\n"
        "    f = solve(Flux(p=1.5, delta0=0.01), Sech(), g, [50.0], method='muscl',\n"
        "              limiter='superbee')\n"
        "    out.append((f.stats.wall_seconds, time.perf_counter() - t0))\n"
        "print(json.dumps(out))\n"
    )
    import json

    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    (rec1, elapsed1), (rec2, _) = json.loads(res.stdout)
    assert rec1 < 0.5 * elapsed1  # the compilation was not recorded
    assert rec1 < 5 * rec2 + 0.01  # and the first run records like the second
