"""Our finite volumes (Godunov, MUSCL): order, shocks, invariants, boundaries, errors.

The problem is the paper's pulse ``Y0 = 0.01 sech(0.3 X)`` on ``p = 1.5, delta0 = 0.01``
(amplitude / precompression = 1, so the speed varies by 19 % over the pulse and the
nonlinearity matters: ``T_s = 101.45``).

Orders. Before the shock (``T = T_s / 2``) the references are the exact cell averages of
the characteristic solution; the observed L1 order must be within 0.2 of the declared
one. Godunov shows 0.93 -> 0.99 on 300..2400 cells; MUSCL is measured with the ``mc``
and ``van_leer`` limiters on 600..2400 cells (1.86, 1.94 and 1.93, 1.99), where it is
in its asymptotic range. ``minmod`` (1.77, 1.84) and ``superbee`` (1.40, 1.76) clip
more at the smooth maximum (all TVD limiters set the slope to 0 at an extremum, first
order on a few cells there) and are not held to 2 - 0.2.

After the shock (``T = 2 T_s``) the L1 error against the exact Lax-Oleinik cell averages
is dominated by the captured shock, a jump of O(1) smeared over a few cells: O(dx) for
every scheme. Where the shock sits inside its cell changes from grid to grid, so the
ratio of two successive errors scatters (MUSCL mc: 1.45, 0.60, 1.29); we fit the slope
over four grids spanning a factor 8 and require more than 0.7 (measured: Godunov 0.98,
MUSCL mc 1.08).
"""

import functools
import math

import numpy as np
import pytest

from continuum import (
    LIMITERS,
    SOLVERS,
    CFLError,
    ContactLossError,
    Flux,
    Godunov,
    Grid,
    IncompleteRunError,
    Muscl,
    NonFiniteError,
    Sech,
    Step,
    lax_oleinik,
    riemann,
    shock_time,
    shocks,
    solve,
)
from continuum.flux import CappedFlux
from continuum.fv.schemes import flux_values

P, D0 = 1.5, 0.01
PROFILE = Sech(a=0.01, b=0.3)


def _flux(direction=1, p=P, d0=D0):
    return Flux(p=p, delta0=d0, direction=direction)


T_S = shock_time(_flux(), PROFILE).time


def _t_s(p):
    return shock_time(_flux(p=p), PROFILE).time


def _pre_grid(cells):
    return Grid(x_min=-80.0, x_max=70.0, cells=cells)


def _post_grid(cells, direction=1, p=P):
    lo, hi = -60.0, 60.0 + 2 * _t_s(p) * float(np.max(_flux(p=p).df(np.array([0.0, 0.01]))))
    return Grid(x_min=lo, x_max=hi, cells=cells) if direction > 0 else Grid(
        x_min=-hi, x_max=-lo, cells=cells)


@functools.cache
def _run(method, cells, when, options=(), direction=1, p=P):
    grid = _pre_grid(cells) if when == "pre" else _post_grid(cells, direction, p)
    t = (0.5 if when == "pre" else 2.0) * _t_s(p)
    return solve(_flux(direction, p=p), PROFILE, grid, [t], method=method, **dict(options))


@functools.cache
def _exact(cells, when, direction=1, p=P):
    method = "characteristics" if when == "pre" else "lax_oleinik"
    return _run(method, cells, when, (), direction, p).strain[0]


def _l1(method, cells, when, options=(), p=P):
    field = _run(method, cells, when, options, 1, p)
    return float(np.sum(np.abs(field.strain[0] - _exact(cells, when, 1, p))) * field.dx)


def _slope(cells, errors):
    return -np.polyfit(np.log(cells), np.log(errors), 1)[0]


@pytest.mark.parametrize(
    ("method", "options", "cells"),
    [
        ("godunov", (), (600, 1200, 2400)),
        ("muscl", (("limiter", "mc"),), (600, 1200, 2400)),
        ("muscl", (("limiter", "van_leer"),), (600, 1200, 2400)),
        ("muscl", (("limiter", "mc"), ("time_stepping", "ssp_rk3")), (600, 1200, 2400)),
    ],
)
def test_fv_observed_order_before_the_shock_matches_the_declared_order(method, options, cells):
    errors = [_l1(method, n, "pre", options) for n in cells]
    orders = [math.log2(errors[i] / errors[i + 1]) for i in range(len(cells) - 1)]
    print(f"{method} {dict(options)} L1 {errors} observed orders {orders}")
    assert abs(orders[-1] - SOLVERS[method].order) < 0.2
    assert all(o > SOLVERS[method].order - 0.3 for o in orders)


@pytest.mark.parametrize("p", [1.5, 0.5], ids=["convex", "concave"])
@pytest.mark.parametrize(("method", "options"), [("godunov", ()), ("muscl", (("limiter", "mc"),))])
def test_fv_converges_at_first_order_after_the_shock(method, options, p):
    """p = 1.5 breaks at the front of the pulse, p = 0.5 at its back."""
    cells = (400, 800, 1600, 3200)
    errors = [_l1(method, n, "post", options, p) for n in cells]
    slope = _slope(cells, errors)
    print(f"p={p} {method} after the shock: L1 {errors}, fitted order {slope:.3f}")
    assert slope > 0.7
    assert errors[-1] < 0.2 * errors[0]  # dx / 8


@pytest.mark.parametrize("p", [1.5, 0.5], ids=["convex", "concave"])
@pytest.mark.parametrize(("method", "options"), [("godunov", ()), ("muscl", (("limiter", "mc"),)),
                                                  ("muscl", (("limiter", "minmod"),))])
def test_fv_shock_position_is_within_three_cells(method, options, p):
    cells = 1600
    field = _run(method, cells, "post", options, 1, p)
    grid = _post_grid(cells, 1, p)
    t = 2.0 * _t_s(p)
    found = shocks(_flux(p=p), PROFILE, x=np.linspace(grid.x_min, grid.x_max, 2001), t=t)
    assert len(found) == 1
    mid = 0.5 * (found.left[0] + found.right[0])
    u, x = field.strain[0], grid.centers
    crossing = np.nonzero(np.sign(u[1:] - mid) != np.sign(u[:-1] - mid))[0]
    j = crossing[np.argmin(np.abs(x[crossing] - found.position[0]))]
    at = x[j] + (mid - u[j]) / (u[j + 1] - u[j]) * grid.dx
    assert abs(at - found.position[0]) < 3 * grid.dx


@pytest.mark.parametrize(("method", "options"), [("godunov", ()), ("muscl", (("limiter", "mc"),)),
                                                  ("muscl", (("limiter", "superbee"),
                                                             ("time_stepping", "ssp_rk3")))])
def test_fv_conserves_mass_on_a_periodic_domain_past_the_shock(method, options):
    grid = Grid(x_min=-60.0, x_max=160.0, cells=1100)
    times = np.linspace(0.0, 2.0 * T_S, 5)
    field = solve(_flux(), PROFILE, grid, times, method=method, boundary="periodic",
                  **dict(options))
    mass = field.mass()
    assert np.max(np.abs(mass / mass[0] - 1.0)) < 1e-12
    assert mass[0] == pytest.approx(PROFILE.mass(domain=(grid.x_min, grid.x_max)), rel=1e-13)


def test_fv_conserves_mass_with_outflow_while_the_pulse_is_far_from_the_boundary():
    grid = Grid(x_min=-150.0, x_max=150.0, cells=1000)
    field = solve(_flux(), PROFILE, grid, [0.0, 1.5 * T_S], method="muscl")
    mass = field.mass()
    assert abs(mass[1] / mass[0] - 1.0) < 1e-12


TVD = [("godunov", {"cfl": 1.0})] + [
    ("muscl", {"limiter": name, "cfl": Muscl(limiter=name).cfl_limit}) for name in LIMITERS
]


@pytest.mark.parametrize(("method", "options"), TVD, ids=[str(o) for _, o in TVD])
@pytest.mark.parametrize("profile", [PROFILE, Step(left=0.01, right=0.0),
                                     Step(left=0.0, right=0.01)], ids=["sech", "shock", "fan"])
def test_fv_creates_no_new_extrema(method, options, profile):
    """TVD at the largest allowed CFL number: max never above, min never below the data's."""
    grid = Grid(x_min=-40.0, x_max=110.0, cells=300)
    field = solve(_flux(), profile, grid, np.linspace(0.0, 2.0 * T_S, 41), method=method,
                  **options)
    u0 = field.strain[0]
    scale = float(np.max(np.abs(u0)))
    assert field.strain.max() <= u0.max() + 1e-14 * scale
    assert field.strain.min() >= u0.min() - 1e-14 * scale
    assert field.stats.max_cfl <= options["cfl"] * (1 + 1e-12)


@pytest.mark.parametrize(("method", "options"), [("godunov", ()), ("muscl", (("limiter", "mc"),))])
def test_fv_left_moving_equation_mirrors_the_right_moving_one(method, options):
    right = _run(method, 800, "post", options, 1)
    left = _run(method, 800, "post", options, -1)
    np.testing.assert_allclose(left.strain[0][::-1], right.strain[0], rtol=0,
                               atol=1e-12 * PROFILE.a)
    np.testing.assert_allclose(left.x[::-1], -right.x, rtol=0, atol=1e-12)
    assert left.stats.steps == right.stats.steps


@pytest.mark.parametrize(("p", "left", "right"), [(1.5, 0.01, 0.0), (1.5, 0.0, 0.01),
                                                  (0.5, 0.0, 0.01), (0.5, 0.01, 0.0)])
@pytest.mark.parametrize("direction", [1, -1])
def test_fv_godunov_solves_riemann_problems(p, left, right, direction):
    """Shocks and fans of both convexities and directions, against the exact averages."""
    flux = _flux(direction, p=p)
    prof = Step(left=left, right=right)
    t = 40.0 / float(np.max(np.abs(flux.speed_range(0.0, 0.01))))
    grid = Grid(x_min=-50.0, x_max=50.0, cells=1000)
    field = solve(flux, prof, grid, [t], method="godunov")
    exact = solve(flux, prof, grid, [t], method="lax_oleinik").strain[0]
    err = np.sum(np.abs(field.strain[0] - exact)) * grid.dx
    sol = riemann(flux, left, right)
    if sol.kind == "shock":  # a captured shock: O(1) cells of O(jump) error
        assert err < 3 * grid.dx * abs(left - right)
    else:  # a fan: first-order diffusion smears its corners over sqrt(dx * travel)
        travel = t * float(np.max(np.abs(flux.speed_range(0.0, 0.01))))
        assert err < 0.25 * abs(left - right) * math.sqrt(grid.dx * travel)


def test_fv_periodic_linear_advection_returns_exactly_after_one_period():
    flux = Flux(p=1.0, delta0=0.01)  # speed exactly 1; cfl = 1 shifts one cell per step
    grid = Grid(x_min=-50.0, x_max=50.0, cells=200)
    field = solve(flux, PROFILE, grid, [grid.length], method="godunov", cfl=1.0,
                  boundary="periodic")
    np.testing.assert_allclose(field.strain[0], grid.averages(PROFILE), rtol=0,
                               atol=1e-13 * PROFILE.a)


@pytest.mark.parametrize("direction", [1, -1])
def test_fv_inflow_state_enters_from_upstream_as_a_shock(direction):
    flux = _flux(direction)
    grid = Grid(x_min=0.0, x_max=100.0, cells=500)
    t = 60.0
    field = solve(flux, Step(left=0.0, right=0.0), grid, [t], method="muscl",
                  boundary="inflow", inflow=0.01)
    speed = abs(float(flux.rankine_hugoniot(0.01, 0.0)))
    front = speed * t if direction > 0 else grid.x_max - speed * t
    u, x = field.strain[0], grid.centers
    behind = np.abs(x - front) > 10 * grid.dx
    expected = np.where((x < front) == (direction > 0), 0.01, 0.0)
    np.testing.assert_allclose(u[behind], expected[behind], rtol=0, atol=1e-5 * 0.01)
    assert field.mass()[0] == pytest.approx(0.01 * speed * t, rel=1e-12)


def test_fv_lands_exactly_on_each_requested_time():
    times = [0.0, 1.2345678, 10.0, 33.3]
    grid = Grid(x_min=-40.0, x_max=60.0, cells=200)
    field = solve(_flux(), PROFILE, grid, times, method="muscl")
    np.testing.assert_array_equal(field.t, times)
    np.testing.assert_array_equal(field.strain[0], grid.averages(PROFILE))
    alone = solve(_flux(), PROFILE, grid, [1.2345678], method="muscl")
    np.testing.assert_array_equal(alone.strain[0], field.strain[1])


@pytest.mark.parametrize(("p", "d0", "direction"), [(1.5, 0.01, 1), (0.5, 0.0, -1), (3.0, 0.0, 1)])
def test_fv_flux_values_in_place_equal_flux_f_bitwise(p, d0, direction):
    flux = Flux(p=p, delta0=d0, direction=direction)
    q = np.random.default_rng(5).uniform(-0.02, 0.02, (2, 101))
    np.testing.assert_array_equal(flux_values(flux, q, np.empty_like(q)), flux.f(q))
    capped = CappedFlux(flux=flux, level=0.001)
    np.testing.assert_array_equal(flux_values(capped, q, np.empty_like(q)), capped.f(q))


def test_fv_theta_solves_the_capped_law_of_tail_dominated_data():
    """p < 1, delta0 = 0: unbounded speed as Y -> 0; theta caps it as the exact solvers do."""
    flux, theta = Flux(p=0.5, delta0=0.0), 0.1
    t = 2.0 * shock_time(flux, PROFILE, theta=theta).time
    cells = (350, 700, 1400)
    errors = []
    for n in cells:
        grid = Grid(x_min=-60.0, x_max=60.0 + t * float(flux.df(theta * PROFILE.a)), cells=n)
        field = solve(flux, PROFILE, grid, [t], method="godunov", theta=theta)
        exact = solve(flux, PROFILE, grid, [t], method="lax_oleinik", theta=theta).strain[0]
        errors.append(float(np.sum(np.abs(field.strain[0] - exact)) * grid.dx))
    assert _slope(cells, errors) > 0.7
    assert field.meta["options"]["theta"] == theta


# -- validation and typed errors --------------------------------------------------------

@pytest.mark.parametrize(
    ("cls", "kwargs", "match"),
    [
        (Godunov, {"cfl": 1.01}, r"`cfl` = 1.01 is above the stability limit.*cfl <= 1"),
        (Godunov, {"cfl": 0.0}, "`cfl`"),
        (Muscl, {"cfl": 0.51}, r"`cfl`.*cfl <= 0.5"),
        (Muscl, {"limiter": "minmod", "cfl": 0.7}, r"`cfl`.*cfl <= 0.666667"),
        (Muscl, {"limiter": "vanleer"}, r"`limiter`.*did you mean 'van_leer'"),
        (Muscl, {"time_stepping": "rk3"}, r"`time_stepping`.*'ssp_rk3'"),
        (Godunov, {"boundary": "periodc"}, r"`boundary`.*did you mean 'periodic'"),
        (Godunov, {"boundary": "inflow"}, "`inflow`"),
        (Godunov, {"inflow": 0.01}, "`inflow`"),
        (Godunov, {"boundary": "inflow", "inflow": math.nan}, "`inflow`"),
        (Godunov, {"max_steps": 0}, "`max_steps`"),
        (Muscl, {"theta": 1.0}, "`theta`"),
    ],
)
def test_fv_scheme_rejects_bad_options(cls, kwargs, match):
    with pytest.raises(ValueError, match=match):
        cls(**kwargs)


def test_fv_accepts_cfl_at_its_limit():
    assert Muscl(limiter="minmod", cfl=2 / 3).cfl == pytest.approx(2 / 3)
    assert Godunov(cfl=1.0).cfl == 1.0


def test_fv_rejects_data_below_contact_loss():
    grid = Grid(x_min=-10.0, x_max=10.0, cells=20)
    with pytest.raises(ValueError, match="`profile`"):
        solve(_flux(), Step(left=-0.02, right=0.0), grid, [1.0], method="godunov")
    with pytest.raises(ValueError, match="`inflow`"):
        solve(_flux(), PROFILE, grid, [1.0], method="godunov", boundary="inflow", inflow=-0.5)


def test_fv_run_cut_short_by_max_steps_raises():
    grid = Grid(x_min=-40.0, x_max=60.0, cells=200)
    with pytest.raises(IncompleteRunError, match="max_steps = 5"):
        solve(_flux(), PROFILE, grid, [50.0], method="godunov", max_steps=5)


class _NaNFlux(Flux):
    """A broken flux: NaN above half the amplitude."""

    def f(self, y):
        y = np.asarray(y, dtype=float)
        return np.where(y > 0.005, np.nan, super().f(y))


class _LyingFlux(Flux):
    """A flux 50 times faster than the speed it reports: the scheme goes unstable."""

    def f(self, y):
        return 50.0 * super().f(y)


@pytest.mark.parametrize("method", ["godunov", "muscl"])
def test_fv_non_finite_state_raises(method):
    grid = Grid(x_min=-40.0, x_max=60.0, cells=200)
    with pytest.raises(NonFiniteError, match="non-finite cells"):
        solve(_NaNFlux(p=P, delta0=D0), PROFILE, grid, [10.0], method=method)


def test_fv_state_below_contact_loss_raises():
    grid = Grid(x_min=-40.0, x_max=60.0, cells=200)
    with pytest.raises(ContactLossError, match="-delta0"):
        solve(_LyingFlux(p=P, delta0=D0), PROFILE, grid, [10.0], method="godunov")


def test_fv_unbounded_speed_raises_cfl_error():
    grid = Grid(x_min=-40.0, x_max=60.0, cells=200)
    with pytest.raises(CFLError, match="unbounded"):
        solve(Flux(p=0.5, delta0=0.0), Step(left=0.01, right=0.0), grid, [1.0],
              method="godunov")


def test_fv_solution_matches_lax_oleinik_pointwise_away_from_the_shock():
    """A sanity check on the reference itself: exact averages vs point values."""
    grid = _post_grid(400)
    avg = _exact(400, "post")
    pts = lax_oleinik(_flux(), PROFILE, grid.centers, 2.0 * T_S)
    smooth = np.abs(avg - pts) < 1e-3 * PROFILE.a
    assert np.count_nonzero(~smooth) <= 3  # only the cells at and next to the shock differ
