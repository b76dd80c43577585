"""Riemann problems: wave kinds for every ordering, speeds, fans, the Osher flux."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from continuum import Flux, RiemannSolution, osher_flux, riemann

HI, LO = 0.01, 0.002


@pytest.mark.parametrize("direction", [1, -1])
@pytest.mark.parametrize("p", [1.5, 0.5])
@pytest.mark.parametrize(("left", "right"), [(HI, LO), (LO, HI)])
def test_riemann_kind_for_each_ordering(p, direction, left, right):
    flux = Flux(p=p, delta0=0.001, direction=direction)
    sol = riemann(flux, left, right)
    convex = direction * (p - 1) > 0
    expected = "shock" if (left > right) == convex else "rarefaction"
    assert sol.kind == expected


@pytest.mark.parametrize("direction", [1, -1])
@pytest.mark.parametrize("p", [1.5, 0.5, 3.0])
def test_riemann_shock_speed_is_rankine_hugoniot_and_entropic(p, direction):
    flux = Flux(p=p, delta0=0.0, direction=direction)
    left, right = (HI, LO) if flux.convexity == "convex" else (LO, HI)
    sol = riemann(flux, left, right)
    assert sol.kind == "shock"
    expected = (flux.f(left) - flux.f(right)) / (left - right)
    assert sol.speed == pytest.approx(float(expected), rel=1e-15)
    assert flux.df(left) > sol.speed > flux.df(right)
    xi = sol.speed + np.array([-1e-9, 1e-9])
    np.testing.assert_array_equal(sol.sample(xi), [left, right])


@pytest.mark.parametrize("direction", [1, -1])
@pytest.mark.parametrize("p", [1.5, 0.5])
def test_riemann_fan_has_characteristic_speed_xi(p, direction):
    flux = Flux(p=p, delta0=0.001, direction=direction)
    left, right = (LO, HI) if flux.convexity == "convex" else (HI, LO)
    sol = riemann(flux, left, right)
    assert sol.kind == "rarefaction" and sol.tail < sol.head
    xi = np.linspace(sol.tail, sol.head, 33)[1:-1]
    np.testing.assert_allclose(flux.df(sol.sample(xi)), xi, rtol=1e-13)
    edges = sol.sample(np.array([sol.tail - 1.0, sol.tail, sol.head, sol.head + 1.0]))
    np.testing.assert_allclose(edges, [left, left, right, right], rtol=1e-13)


def test_riemann_linear_and_trivial_cases():
    assert riemann(Flux(p=1.0, delta0=0.01), HI, LO).kind == "contact"
    sol = riemann(Flux(p=1.5, delta0=0.0), HI, HI)
    assert sol.kind == "constant" and np.all(sol.sample(np.linspace(-1, 1, 5)) == HI)


def test_riemann_vacuum_fan_for_softening_sonic_vacuum():
    sol = riemann(Flux(p=0.5, delta0=0.0), HI, 0.0)
    assert sol.kind == "rarefaction" and sol.head == np.inf
    assert sol.sample(1e6) == pytest.approx(Flux(p=0.5, delta0=0.0).inverse_df(1e6), rel=1e-14)


@pytest.mark.parametrize("direction", [1, -1])
@pytest.mark.parametrize("p", [1.5, 0.5, 1.0])
def test_osher_flux_is_godunov_flux_of_the_exact_riemann_solution(p, direction):
    flux = Flux(p=p, delta0=0.001, direction=direction)
    rng = np.random.default_rng(3)
    ql, qr = rng.uniform(0.0, 0.02, (2, 50))
    got = osher_flux(flux, ql, qr)
    ref = [float(flux.f(riemann(flux, a, b).sample(0.0))) for a, b in zip(ql, qr, strict=True)]
    np.testing.assert_allclose(got, ref, rtol=1e-14)
    upwind = flux.f(ql) if direction > 0 else flux.f(qr)
    np.testing.assert_allclose(got, upwind, rtol=1e-15)
    assert osher_flux(flux, ql.reshape(5, 10), 0.01).shape == (5, 10)


def test_riemann_rejects_bad_input():
    flux = Flux(p=1.5, delta0=0.001)
    with pytest.raises(ValueError, match=r"`left` = -0.01 is below contact loss"):
        riemann(flux, -0.01, 0.0)
    with pytest.raises(ValueError, match=r"`right` must be finite"):
        riemann(flux, 0.0, np.nan)
    with pytest.raises(ValueError, match=r"`kind` must be one of"):
        RiemannSolution(flux=flux, left=0.0, right=1.0, kind="wave")
    with pytest.raises(TypeError, match=r"`flux` must be a Flux"):
        riemann(None, 0.0, 1.0)


@settings(max_examples=200, deadline=None)
@given(
    p=st.floats(0.2, 4.0),
    d0=st.floats(0.0, 0.05),
    direction=st.sampled_from([1, -1]),
    left=st.floats(1e-4, 0.05),
    right=st.floats(1e-4, 0.05),
)
def test_riemann_property_entropy_and_godunov_flux(p, d0, direction, left, right):
    flux = Flux(p=p, delta0=d0, direction=direction)
    sol = riemann(flux, left, right)
    if sol.kind == "shock":
        assert flux.df(left) >= sol.speed >= flux.df(right)
    xi = np.linspace(-10.0, 10.0, 201)
    q = sol.sample(xi)
    lo, hi = min(left, right), max(left, right)
    assert np.all((q >= lo * (1 - 1e-12)) & (q <= hi * (1 + 1e-12)))  # maximum principle
    assert np.all(np.diff(q) * np.sign(right - left) >= -1e-15)  # monotone in xi
    godunov = float(flux.f(sol.sample(0.0)))
    assert float(osher_flux(flux, left, right)) == pytest.approx(godunov, rel=1e-12, abs=1e-300)
