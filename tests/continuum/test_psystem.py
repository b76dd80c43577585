"""The p-system ``Y_T - W_X = 0, W_T - sigma(Y)_X = 0`` by our finite volumes
(``psystem_fv``) and PyClaw (``psystem_clawpack``): d'Alembert's split of a pulse at rest
with the observed order, Rankine-Hugoniot shock speeds, agreement with each other and
with the scalar characteristics before breaking, conservation, typed errors."""

import math

import numpy as np
import pytest

from continuum import Flux, Sech, Step, shock_time, solve
from continuum.errors import IncompleteRunError, UnboundedSpeedError
from continuum.fv import Grid
from continuum.psystem import PSystemClawpack, PSystemFV, initial_state

METHODS = (PSystemFV, PSystemClawpack)
PULSE = Sech(a=0.01, b=0.3)


def rel_l1(u, v, dx, mass):
    return float(np.abs(u - v).sum() * dx / mass)


def dalembert_errors(cls, cells, t=30.0):
    """L1 errors of a pulse at rest against ``(Y0(X - T) + Y0(X + T)) / 2`` (p = 1)."""
    flux = Flux(p=1.0, delta0=0.0)  # sigma = Y: c0 = 1
    errs = []
    for n in cells:
        grid = Grid(x_min=-100.0, x_max=100.0, cells=n)
        field = cls(initial_velocity="zero").run(flux, PULSE, grid, [t])
        exact = 0.5 * (Sech(a=0.01, b=0.3, center=t).cell_averages(grid.edges)
                       + Sech(a=0.01, b=0.3, center=-t).cell_averages(grid.edges))
        errs.append(rel_l1(field.strain[-1], exact, grid.dx, PULSE.mass()))
    return np.array(errs)


@pytest.mark.parametrize("cls", METHODS, ids=lambda c: c.name)
def test_psystem_pulse_at_rest_splits_dalembert_at_the_declared_order(cls):
    # measured: psystem_fv (mc) 1.78, 1.83; psystem_clawpack (mc) 1.95, 2.01. Limited
    # slopes clip at the two maxima (first order on a few cells), as for muscl.
    errs = dalembert_errors(cls, [240, 480, 960] if cls is PSystemClawpack else
                            [480, 960, 1920])
    orders = np.log2(errs[:-1] / errs[1:])
    print(f"{cls.name} d'Alembert L1 {errs} observed orders {orders}")
    assert abs(orders[-1] - cls.order) < 0.2, (errs, orders)
    assert np.all(orders > cls.order - 0.3), (errs, orders)


def test_psystem_dalembert_halves_carry_opposite_velocities():
    # the right half has W = -Y (simple wave, direction +1, c = 1), the left W = +Y
    flux = Flux(p=1.0, delta0=0.0)
    grid = Grid(x_min=-100.0, x_max=100.0, cells=960)
    field = PSystemFV(initial_velocity="zero").run(flux, PULSE, grid, [40.0])
    y, w, x = field.strain[-1], field.velocity[-1], grid.centers
    right, left = x > 0, x < 0
    scale = PULSE.mass() / 2
    assert rel_l1(w[right], -y[right], grid.dx, scale) < 1e-2
    assert rel_l1(w[left], y[left], grid.dx, scale) < 1e-2
    # W has mass zero at rest and keeps it (both fields are conserved)
    assert abs(w.sum() * grid.dx) < 1e-12 * PULSE.mass()


@pytest.mark.parametrize("cls", METHODS, ids=lambda c: c.name)
@pytest.mark.parametrize("d0", [0.01, 0.0])
def test_psystem_shock_moves_at_the_rankine_hugoniot_speed(cls, d0):
    # a 2-shock: Y jumps from a to 0, W on the Hugoniot locus [W] = -s [Y],
    # s = sqrt([sigma]/[Y]); d0 = 0 runs into the vacuum (c = 0: the impedance floor)
    p, a = 1.5, 0.01
    flux = Flux(p=p, delta0=d0)
    s = math.sqrt(((d0 + a) ** p - d0 ** p) / a)
    grid = Grid(x_min=-40.0, x_max=40.0, cells=400)
    times = np.array([10.0, 20.0, 30.0, 40.0]) / s
    field = cls(initial_velocity=Step(left=-s * a, right=0.0, at=-20.0)).run(
        flux, Step(left=a, right=0.0, at=-20.0), grid, times)
    pos = []
    for y in field.strain:  # where the profile crosses a / 2 (linear interpolation)
        i = np.flatnonzero((y[:-1] >= a / 2) & (y[1:] < a / 2))[-1]
        pos.append(grid.centers[i] + (y[i] - a / 2) / (y[i] - y[i + 1]) * grid.dx)
    speed = np.polyfit(times, pos, 1)[0]
    print(f"{cls.name} d0={d0} RH speed {s:.10g}, measured {speed:.10g}, "
          f"relative error {speed / s - 1:.2e}")
    # a steady discrete shock profile moves at s; its crossing wobbles within a cell:
    # bound one cell over the span of the fit (measured: |error| / s <= 7e-5)
    assert abs(speed - s) < grid.dx / (times[-1] - times[0]), (speed, s)
    assert np.all(field.strain >= -1e-12 * a)


def test_psystem_methods_agree_with_each_other_and_with_characteristics():
    # a right-moving simple wave before breaking: both reduce to Y_T + f(Y)_X = 0
    flux = Flux(p=1.5, delta0=0.01)
    t = 0.5 * shock_time(flux, PULSE).time
    errs, diffs = {c.name: [] for c in METHODS}, []
    for n in (480, 960):
        grid = Grid(x_min=-100.0, x_max=140.0, cells=n)
        exact = solve(flux, PULSE, grid, [t], method="characteristics").strain[-1]
        out = {c.name: c().run(flux, PULSE, grid, [t]) for c in METHODS}
        for name, fld in out.items():
            errs[name].append(rel_l1(fld.strain[-1], exact, grid.dx, PULSE.mass()))
            # W stays the Riemann invariant of the simple wave, -(f(Y) - f(0))
            w_exact = -(flux.f(exact) - flux.f(0.0))
            assert rel_l1(fld.velocity[-1], w_exact, grid.dx,
                          float(np.abs(w_exact).sum() * grid.dx)) < 0.1
        diffs.append(rel_l1(out["psystem_fv"].strain[-1], out["psystem_clawpack"].strain[-1],
                            grid.dx, PULSE.mass()))
    # measured (480, 960): fv 2.2e-2, 6.7e-3; clawpack 2.9e-3, 7.7e-4; diff 2.3e-2, 6.8e-3
    print(f"simple wave L1 {errs}, fv - clawpack {diffs}")
    for name, e in errs.items():
        assert math.log2(e[0] / e[1]) > 1.7, (name, e)
    assert math.log2(diffs[0] / diffs[1]) > 1.6, diffs
    assert diffs[1] <= errs["psystem_fv"][1] + errs["psystem_clawpack"][1]


def test_psystem_fv_matches_the_scalar_muscl_on_a_simple_wave():
    # same reconstruction, limiter and stepper: the p-system's right-moving simple wave
    # is the scalar law; the two differ by the second field's errors only (measured 1%)
    flux = Flux(p=1.5, delta0=0.01)
    t = 0.5 * shock_time(flux, PULSE).time
    grid = Grid(x_min=-100.0, x_max=140.0, cells=960)
    sys_ = PSystemFV().run(flux, PULSE, grid, [t]).strain[-1]
    scalar = solve(flux, PULSE, grid, [t], method="muscl").strain[-1]
    exact = solve(flux, PULSE, grid, [t], method="characteristics").strain[-1]
    e_scalar = rel_l1(scalar, exact, grid.dx, PULSE.mass())
    assert rel_l1(sys_, exact, grid.dx, PULSE.mass()) < 1.2 * e_scalar


@pytest.mark.parametrize("cls", METHODS, ids=lambda c: c.name)
def test_psystem_conserves_both_masses_periodic_past_the_shock(cls):
    flux = Flux(p=1.5, delta0=0.01)
    t_s = shock_time(flux, PULSE).time
    grid = Grid(x_min=-60.0, x_max=100.0, cells=240)
    field = cls(boundary="periodic").run(flux, PULSE, grid, [0.0, 2.0 * t_s])
    y0, w0 = initial_state(flux, PULSE, grid, "simple_wave")
    for u, ref in ((field.strain, y0), (field.velocity, w0)):
        mass = u.sum(axis=1) * grid.dx
        scale = np.abs(ref).sum() * grid.dx
        assert np.all(np.abs(mass - ref.sum() * grid.dx) < 1e-12 * scale)


@pytest.mark.parametrize("cls", METHODS, ids=lambda c: c.name)
def test_psystem_wall_reflects_a_pulse_at_the_lattice_speed(cls):
    # p = 1, a fixed end (v = 0): the right-moving pulse comes back unchanged in shape
    flux = Flux(p=1.0, delta0=0.0)
    grid = Grid(x_min=-50.0, x_max=50.0, cells=400)
    field = cls(boundary="wall").run(flux, PULSE, grid, [100.0])
    exact = PULSE.cell_averages(grid.edges)
    assert rel_l1(field.strain[-1], exact, grid.dx, PULSE.mass()) < 0.05


def test_psystem_initial_velocity_is_the_lattice_simple_wave():
    # v = -W, and the chain's rate y_n'(0) = eps W_X = -direction eps phi(Y0) Y0'
    for direction in (1, -1):
        flux = Flux(p=1.5, delta0=0.01, direction=direction)
        grid = Grid(x_min=-30.0, x_max=30.0, cells=3000)
        _, w0 = initial_state(flux, PULSE, grid, "simple_wave")
        x = grid.centers
        rate = np.gradient(w0, grid.dx)
        lattice = -direction * flux.phi(PULSE(x)) * PULSE.derivative(x)
        assert np.max(np.abs(rate - lattice)) < 1e-4 * np.max(np.abs(lattice))


def test_psystem_p_below_one_without_theta_refuses_and_with_theta_runs():
    flux = Flux(p=0.5, delta0=0.0)
    grid = Grid(x_min=-40.0, x_max=60.0, cells=64)
    prof = Sech(a=1e-3, b=0.3)
    with pytest.raises(UnboundedSpeedError, match="theta"):
        PSystemFV().run(flux, prof, grid, [1.0])
    field = PSystemFV(theta=0.1, boundary="periodic").run(flux, prof, grid, [1.0, 10.0])
    assert np.all(np.isfinite(field.strain)) and np.all(np.isfinite(field.velocity))


def test_psystem_budget_exhausted_raises_incomplete_run():
    grid = Grid(x_min=-50.0, x_max=50.0, cells=100)
    for cls in METHODS:
        with pytest.raises(IncompleteRunError, match="max_steps"):
            cls(max_steps=3).run(Flux(p=1.5, delta0=0.01), PULSE, grid, [50.0])


@pytest.mark.parametrize(("cls", "option", "value", "match"), [
    (PSystemFV, "cfl", 0.6, "`cfl`"), (PSystemFV, "limiter", "vanleer", "`limiter`"),
    (PSystemFV, "time_stepping", "rk4", "`time_stepping`"),
    (PSystemFV, "boundary", "inflow", "`boundary`"),
    (PSystemFV, "initial_velocity", "still", "`initial_velocity`"),
    (PSystemFV, "floor", 1.0, "`floor`"), (PSystemFV, "max_steps", 0, "`max_steps`"),
    (PSystemClawpack, "cfl", 1.5, "`cfl`"), (PSystemClawpack, "scheme_order", 3,
                                             "`scheme_order`"),
    (PSystemClawpack, "limiter", "vanleer", "`limiter`"),
])
def test_psystem_rejects_bad_options(cls, option, value, match):
    with pytest.raises(ValueError, match=match):
        cls(**{option: value})


def test_continuum_field_velocity_is_optional_read_only_and_shape_checked():
    flux = Flux(p=1.5, delta0=0.01)
    grid = Grid(x_min=-50.0, x_max=50.0, cells=50)
    field = PSystemFV().run(flux, PULSE, grid, [0.0, 1.0])
    assert field.velocity.shape == field.strain.shape and not field.velocity.flags.writeable
    assert "velocity" in field.to_xarray()
    assert solve(flux, PULSE, grid, [1.0], method="godunov").velocity is None
    import dataclasses

    with pytest.raises(ValueError, match="`velocity`"):
        dataclasses.replace(field, velocity=np.zeros((2, 3)))


def test_psystem_impedance_floor_vanishes():
    # d0 = 0, p = 1.5: the tails are at the vacuum, sigma' -> 0; the floor only enters
    # the splitting and its effect disappears as floor -> 0 (floor = 0 is its limit).
    # Measured against floor = 0: 1.1e-5 (0.1), 5.8e-9 (0.01), 0 (1e-4 and below)
    flux, grid = Flux(p=1.5, delta0=0.0), Grid(x_min=-60.0, x_max=60.0, cells=240)
    run = [PSystemFV(floor=f, initial_velocity="zero").run(flux, PULSE, grid, [100.0])
           .strain[-1] for f in (0.0, 1e-1, 1e-2, 1e-12)]
    d = [rel_l1(u, run[0], grid.dx, PULSE.mass()) for u in run[1:]]
    assert d[0] > d[1] > d[2] and d[1] < 1e-7, d


@pytest.mark.parametrize(("p", "d0"), [(1.5, 0.01), (1.5, 0.0), (0.5, 0.01), (1.0, 0.0),
                                       (3.0, 0.0)])
def test_psystem_stress_fast_path_equals_its_definition(p, d0):
    from continuum.psystem import Stress

    stress = Stress(flux=Flux(p=p, delta0=d0), floor=0.0)
    y = np.concatenate([np.linspace(0.0, 0.01, 101), [-d0, -d0 - 1e-3]])
    s, d = stress.both(y)
    with np.errstate(divide="ignore"):
        s_ref, d_ref = stress.sigma(y), stress.dsigma(y)
    np.testing.assert_array_equal(s, s_ref)
    np.testing.assert_array_equal(np.isinf(d), np.isinf(d_ref))
    fin = np.isfinite(d_ref)
    np.testing.assert_allclose(d[fin], d_ref[fin], rtol=4e-15, atol=0.0)


def test_psystem_fv_time_step_follows_the_interface_speeds_past_a_gap():
    # p = 0.2 over d0 = 1e-3, an order-one pulse: the p-system opens a gap
    # (d0 + Y < 0, where sigma' = 0) next to states of speed ~ (d0 + Y)^(-0.4); a time
    # step from the range of Y misses them (measured before the fix: TV x 296, 76 steps;
    # after: x 0.70, 416 steps)
    flux = Flux(p=0.2, delta0=1e-3)
    prof = Sech(a=1.0, b=0.3)
    grid = Grid(x_min=-66.7, x_max=90.0, cells=128)
    field = PSystemFV(boundary="periodic").run(flux, prof, grid, [27.2])
    tv = lambda u: np.abs(np.diff(np.append(u, u[0]))).sum()  # noqa: E731
    y0 = grid.averages(prof)
    assert tv(field.strain[-1]) < 1.1 * tv(y0), (tv(field.strain[-1]), tv(y0))
    assert field.stats.max_cfl <= 0.5 + 1e-12
