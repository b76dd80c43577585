"""The dispersive long-wave model (``longwave_pypde``): the compacton and its speed,
the regularized form's solitary wave and observed order, conservation, the split of a
pulse at rest, the small-eps limit, the ill-posed grids refused, bad options."""

import math

import numpy as np
import pytest

from continuum import Custom, Flux, Sech, shock_time, solve
from continuum.fv import Grid
from continuum.longwave import LongWave, compacton, solitary_wave
from continuum.solve import SOLVERS

A = 0.01


def hump(p, form, eps=1.0):
    """The travelling wave ``Y0`` and its ``W0 = -c Y0`` (``Y_T = W_X`` with
    ``Y = Y(X - c T)``), as profiles, with its ``k`` (or ``beta``) and ``c``."""
    m = 2.0 / (p - 1.0)
    if form == "regularized":
        k, c = solitary_wave(p, A, eps)

        def f(x):
            return A / np.cosh(k * x) ** m
    else:
        k, c = compacton(p, A, eps, form)

        def f(x):
            z = np.clip(k * np.asarray(x, dtype=float), -np.pi / 2, np.pi / 2)
            return A * np.cos(z) ** m

    def df(x):  # not used by the finite differences (point values)
        return np.gradient(f(x))

    y = Custom(func=f, dfunc=df, width=1.0 / k, bounds=(0.0, A))
    w = Custom(func=lambda x: -c * f(x), dfunc=lambda x: -c * df(x), width=1.0 / k,
               bounds=(-c * A, 0.0))
    return y, w, k, c


def peak(x, y):
    """Peak position by a parabola through the largest sample and its neighbours."""
    i = int(np.argmax(y))
    a, b, c = y[i - 1], y[i], y[i + 1]
    return x[i] + 0.5 * (a - c) / (a - 2 * b + c) * (x[1] - x[0])


def travel(p, form, dx, distance=60.0, length=200.0):
    y0, w0, k, c = hump(p, form)
    grid = Grid(x_min=-length / 2, x_max=length / 2, cells=int(round(length / dx)))
    times = np.linspace(0.0, distance / c, 7)
    field = LongWave(form=form, initial_velocity=w0, boundary="periodic").run(
        Flux(p=p, delta0=0.0), y0, grid, times)
    pos = [peak(grid.centers, u) for u in field.strain[1:]]
    return np.polyfit(times[1:], pos, 1)[0], k, c, field


@pytest.mark.parametrize("form", ["boussinesq", "nesterenko"])
@pytest.mark.parametrize("p", [1.5, 3.0, 1.2])
def test_longwave_compacton_satisfies_its_travelling_wave_equation(form, p):
    # c^2 Y = S(Y) on a fine mesh, S by central differences (no solver): the formulas
    # of `compacton` by substitution; the residual is the differences' O(h^2), O(h) at
    # the hump's edges for p = 3 (Y = A cos(k xi) has a kink there; measured 2.6e-5)
    y0, _, k, c = hump(p, form)
    x = np.linspace(-1.2, 1.2, 24001) * (np.pi / 2) / k
    h = x[1] - x[0]
    y = y0(x)
    d2 = np.zeros_like(y)
    if form == "boussinesq":
        s = y ** p
        d2[1:-1] = (s[2:] - 2 * s[1:-1] + s[:-2]) / h ** 2
        stress = s + d2 / 12.0
    else:
        g = y ** ((p + 1) / 2)
        d2[1:-1] = (g[2:] - 2 * g[1:-1] + g[:-2]) / h ** 2
        stress = y ** p + p / (6 * (p + 1)) * y ** ((p - 1) / 2) * d2
    residual = np.abs(c ** 2 * y - stress)[1:-1]
    assert residual.max() < 1e-4 * c ** 2 * A, residual.max() / (c ** 2 * A)
    # and a wrong speed is caught
    assert np.abs(1.01 * c ** 2 * y - stress)[1:-1].max() > 1e-3 * c ** 2 * A


@pytest.mark.parametrize("form", ["boussinesq", "nesterenko"])
def test_longwave_compacton_travels_at_its_exact_speed(form):
    # The discrete model is stable only for dx > eps/sqrt(3) (module docstring): dx = 0.6
    # puts 8 to 9 cells on the hump. Bound: the relative error of the compact second
    # difference on the hump's main harmonic cos(2 k xi), (2 k dx)^2 / 12 (0.040 and
    # 0.048 here); measured speed errors 1.1% (boussinesq) and 1.0% (nesterenko).
    dx = 0.6
    speed, k, c, field = travel(1.5, form, dx)
    print(f"{form} compacton speed {c:.8g}, measured {speed:.8g}, relative error "
          f"{speed / c - 1:.2e}, bound {(2 * k * dx) ** 2 / 12:.3g}")
    assert abs(speed / c - 1.0) < (2 * k * dx) ** 2 / 12, (speed, c)
    assert field.strain.max() <= 1.05 * A  # it stays one hump of its own height


def test_longwave_regularized_solitary_wave_speed_converges_at_second_order():
    # measured relative speed errors 2.3e-3 (dx = 0.2), 5.9e-4 (dx = 0.1): order 1.96
    errs = [abs(travel(1.5, "regularized", dx)[0] / solitary_wave(1.5, A)[1] - 1.0)
            for dx in (0.2, 0.1)]
    order = math.log2(errs[0] / errs[1])
    print(f"regularized solitary wave speed errors {errs}, observed order {order:.3f}")
    assert abs(order - LongWave.order) < 0.3, (errs, order)


def test_longwave_pulse_at_rest_splits_symmetrically_and_conserves_both_masses():
    flux, prof = Flux(p=1.5, delta0=0.01), Sech(a=A, b=0.3)
    grid = Grid(x_min=-80.0, x_max=80.0, cells=200)
    field = solve(flux, prof, grid, [0.0, 40.0, 120.0], method=LongWave(
        initial_velocity="zero", boundary="periodic"))
    y, w = field.strain, field.velocity
    mass = y.sum(axis=1) * grid.dx
    assert np.all(np.abs(mass - mass[0]) < 1e-12 * mass[0])
    assert np.all(np.abs(w.sum(axis=1) * grid.dx) < 1e-12 * mass[0])
    # mirror symmetry of the split (Y: cell averages of a symmetric pulse; the
    # staggered W is averaged to the centres)
    assert np.max(np.abs(y[1] - y[1][::-1])) < 1e-12 * A
    assert y[1].max() < 0.75 * A  # it has split into two smaller halves
    assert field.meta["values"] == "averages"
    np.testing.assert_allclose(y[0], grid.averages(prof), rtol=0, atol=1e-17)


def test_longwave_small_eps_approaches_the_scalar_law_before_breaking():
    # eps = 0.1 on a pulse of width 1/b = 3.3: the dispersion eps^2 k^2/12 ~ 1e-4;
    # against characteristics (cell averages) the error is the central differences'
    # O(dx^2) plus O(eps^2): measured 2.5e-3 on 960 cells (2.2e-3 at eps = 1e-3, where
    # the scheme alone converges at 1.98, 2.00; 3.3e-2 at eps = 1, where dispersion shows)
    flux, prof = Flux(p=1.5, delta0=0.01), Sech(a=A, b=0.3)
    t = 0.5 * shock_time(flux, prof).time
    grid = Grid(x_min=-100.0, x_max=140.0, cells=960)
    exact = solve(flux, prof, grid, [t], method="characteristics").strain[-1]
    field = solve(flux, prof, grid, [t], method="longwave_pypde", eps=0.1,
                  form="regularized")
    err = np.abs(field.strain[-1] - exact).sum() * grid.dx / prof.mass()
    print(f"longwave eps = 0.1 against characteristics: L1 {err:.3e}")
    assert err < 4e-3, err


def test_longwave_is_registered():
    assert SOLVERS["longwave_pypde"] is LongWave and LongWave.requires == ("pde",)
    assert {"psystem_fv", "psystem_clawpack"} <= set(SOLVERS)


def test_longwave_refuses_the_ill_posed_grids_naming_the_bound():
    grid = Grid(x_min=-10.0, x_max=10.0, cells=40)  # dx = 0.5 < 1/sqrt(3)
    with pytest.raises(ValueError, match=r"dx > eps/sqrt\(3\) = 0\.57735.*form='regularized'"):
        LongWave().run(Flux(p=1.5, delta0=0.01), Sech(a=A, b=0.3), grid, [1.0])


@pytest.mark.parametrize(("option", "value", "match"), [
    ("eps", 0.0, "`eps`"), ("form", "kdv", "`form`"), ("scheme", "heun", "`scheme`"),
    ("cfl", 1.5, "`cfl`"), ("boundary", "wall", "`boundary`"),
    ("initial_velocity", "still", "`initial_velocity`"), ("max_steps", 0, "`max_steps`"),
])
def test_longwave_rejects_bad_options(option, value, match):
    with pytest.raises(ValueError, match=match):
        LongWave(**{option: value})


def test_longwave_nesterenko_with_theta_is_refused():
    with pytest.raises(ValueError, match="`theta`"):
        LongWave(form="nesterenko", theta=0.1)


@pytest.mark.parametrize("periodic", [True, False])
def test_longwave_tridiagonal_solve_of_the_regularized_form(periodic):
    from continuum.longwave import _solve_tridiagonal

    n, a = 50, 3.7
    m = np.diag(np.full(n, 1 + 2 * a)) - a * (np.eye(n, k=1) + np.eye(n, k=-1))
    if periodic:
        m[0, -1] = m[-1, 0] = -a
    else:  # mirror ghosts x_{-1} = x_0, x_n = x_{n-1}
        m[0, 0] = m[-1, -1] = 1 + a
    rhs = np.random.default_rng(3).standard_normal(n)
    x = _solve_tridiagonal(a, rhs, periodic)
    np.testing.assert_allclose(m @ x, rhs, rtol=0, atol=1e-13 * np.abs(rhs).max())


def test_longwave_outflow_ends_do_not_disturb_the_interior():
    # a right-moving pulse in the middle of the domain: with outflow ends as with
    # periodic ones until its tails (1e-13 of a) reach them; the regularized form's
    # inverse couples all cells, but with weights exp(-sqrt(12) distance / eps)
    flux, prof = Flux(p=1.5, delta0=0.01), Sech(a=A, b=0.3)
    grid = Grid(x_min=-100.0, x_max=100.0, cells=400)
    out = [LongWave(form="regularized", boundary=b).run(flux, prof, grid, [20.0])
           for b in ("periodic", "outflow")]
    diff = np.abs(out[0].strain - out[1].strain).max()
    assert diff < 1e-10 * A, diff
    assert np.abs(out[1].strain[-1]).max() > 0.9 * A
