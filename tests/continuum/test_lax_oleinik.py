"""Hopf-Lax / Lax-Oleinik: agreement before breaking, shocks after it, mass, Riemann data."""

import numpy as np
import pytest

from continuum import (
    Flux,
    Sech,
    Step,
    characteristic_profile,
    lax_oleinik,
    riemann,
    shock_time,
    shocks,
)
from continuum.flux import CappedFlux

CASES = [(1.5, 0.0, 1), (1.5, 0.01, -1), (0.5, 0.01, 1), (0.5, 0.001, -1), (3.0, 0.0, 1)]


def _window(flux, prof, t, reach=120.0, theta=None):
    if theta is not None:
        flux = CappedFlux(flux=flux, level=theta * prof.amplitude)
    s_lo, s_hi = flux.speed_range(*prof.bounds)
    return prof.center - reach + t * s_lo, prof.center + reach + t * s_hi


@pytest.mark.parametrize(("p", "d0", "direction"), CASES)
@pytest.mark.parametrize("fraction", [0.2, 0.95])
def test_lax_oleinik_equals_characteristics_before_breaking(p, d0, direction, fraction):
    flux, prof = Flux(p=p, delta0=d0, direction=direction), Sech()
    t = fraction * shock_time(flux, prof).time
    x = np.linspace(*_window(flux, prof, t), 4096)
    # both solve the same feet to |dX0| <= 1e-13 max(|X|, width): |dY| <= |Y0'| dX0
    diff = lax_oleinik(flux, prof, x, t) - characteristic_profile(flux, prof, x, t)
    assert np.max(np.abs(diff)) <= 1e-12 * prof.a


@pytest.mark.parametrize(("p", "d0", "direction"), CASES)
def test_lax_oleinik_shock_moves_at_rankine_hugoniot_speed(p, d0, direction):
    flux, prof = Flux(p=p, delta0=d0, direction=direction), Sech()
    t = 1.5 * shock_time(flux, prof).time
    x = np.linspace(*_window(flux, prof, t, reach=60.0), 1501)
    now = shocks(flux, prof, x=x, t=t)
    assert len(now) == 1 and bool(now.entropy[0])
    errors = []
    for dt in (1e-2 * t, 1e-3 * t):
        ahead, behind = shocks(flux, prof, x=x, t=t + dt), shocks(flux, prof, x=x, t=t - dt)
        speed = (ahead.position - behind.position) / (2 * dt)
        errors.append(abs(speed[0] / now.speed[0] - 1))
    # central difference: error = dt^2 x''' / 6, so it must fall by ~100 and be small
    assert errors[1] < 1e-6
    assert 50 < errors[0] / errors[1] < 200


@pytest.mark.parametrize(("p", "d0", "direction"), CASES)
def test_lax_oleinik_shock_satisfies_lax_entropy_condition(p, d0, direction):
    flux, prof = Flux(p=p, delta0=d0, direction=direction), Sech()
    t = 3.0 * shock_time(flux, prof).time
    found = shocks(flux, prof, x=np.linspace(*_window(flux, prof, t), 2001), t=t)
    assert len(found) == 1
    ql, qr, s = found.left[0], found.right[0], found.speed[0]
    assert flux.df(ql) > s > flux.df(qr)
    # the compressive side: hardening breaks at the front, softening at the back
    front_is_low = direction * (qr - ql) < 0
    assert front_is_low == (p > 1)


def _integral(flux, prof, t, theta=None):
    lo, hi = _window(flux, prof, t, theta=theta)
    cuts = shocks(flux, prof, x=np.linspace(lo, hi, 4001), t=t, theta=theta).position
    edges = np.concatenate([[lo], cuts, [hi]])
    nodes, weights = np.polynomial.legendre.leggauss(16)
    total = 0.0
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        panels = np.linspace(a, b, int(np.ceil((b - a) / 0.25)) + 1)
        mid, half = 0.5 * (panels[1:] + panels[:-1]), 0.5 * np.diff(panels)
        pts = (mid[:, None] + half[:, None] * nodes[None, :]).ravel()
        vals = lax_oleinik(flux, prof, pts, t, theta=theta).reshape(mid.size, -1)
        total += float(np.sum((vals @ weights) * half))
    return total


@pytest.mark.parametrize(("p", "d0", "direction"), CASES)
def test_lax_oleinik_conserves_mass_after_breaking(p, d0, direction):
    flux, prof = Flux(p=p, delta0=d0, direction=direction), Sech()
    t = 2.0 * shock_time(flux, prof).time
    # Gauss-Legendre on the smooth pieces between shocks: rounding-level quadrature;
    # tails beyond 120 widths/b carry e^{-36} of the mass
    assert _integral(flux, prof, t) == pytest.approx(prof.mass(), rel=1e-10)


def test_lax_oleinik_tail_dominated_needs_theta_and_conserves_mass():
    flux, prof = Flux(p=0.5, delta0=0.0), Sech()
    with pytest.raises(ValueError, match=r"`theta` is required"):
        lax_oleinik(flux, prof, [0.0], 10.0)
    assert _integral(flux, prof, 10.0, theta=1e-6) == pytest.approx(prof.mass(), rel=1e-10)


@pytest.mark.parametrize("direction", [1, -1])
@pytest.mark.parametrize("p", [1.5, 0.5])
@pytest.mark.parametrize(("left", "right"), [(0.01, 0.002), (0.002, 0.01)])
def test_lax_oleinik_of_a_step_is_the_riemann_solution(p, direction, left, right):
    flux = Flux(p=p, delta0=0.001, direction=direction)
    t = 4.0
    x = np.linspace(-20, 20, 801) + 3.7e-4  # keep the points off the shock position
    y = lax_oleinik(flux, Step(left=left, right=right), x, t)
    exact = riemann(flux, left, right).sample(x / t)
    np.testing.assert_allclose(y, exact, rtol=1e-12)


def test_lax_oleinik_linear_flux_translates_and_has_no_shocks():
    flux, prof = Flux(p=1.0, delta0=0.01), Sech()
    x = np.linspace(-10, 10, 21)
    np.testing.assert_allclose(lax_oleinik(flux, prof, x, 5.0), prof(x - 5.0), rtol=1e-15)
    assert len(shocks(flux, prof, x=x, t=5.0)) == 0


def test_lax_oleinik_rejects_bad_input():
    flux = Flux(p=0.5, delta0=0.001)
    with pytest.raises(ValueError, match=r"below contact loss"):
        lax_oleinik(flux, Step(left=-0.01, right=0.0), [0.0], 1.0)
    with pytest.raises(ValueError, match=r"`t` must be non-negative"):
        lax_oleinik(flux, Sech(), [0.0], -1.0)
    with pytest.raises(ValueError, match=r"`theta` must satisfy 0 < theta < 1"):
        lax_oleinik(flux, Sech(), [0.0], 1.0, theta=0.0)
    with pytest.raises(ValueError, match=r"`jump_tol` must satisfy 0 < jump_tol < 1"):
        shocks(flux, Sech(), x=[0.0, 1.0], t=1.0, jump_tol=2.0)


def test_pointwise_exact_solutions_share_one_signature():
    """(flux, profile, x, t) for all three; shocks takes x and t by name only, so its
    earlier positional order (t, x) is a TypeError, not a silently swapped call."""
    import inspect

    from continuum import characteristic_profile

    for fn in (lax_oleinik, characteristic_profile, shocks):
        assert list(inspect.signature(fn).parameters)[:4] == ["flux", "profile", "x", "t"]
    flux, prof, x = Flux(p=1.5, delta0=0.01), Sech(), np.linspace(-50.0, 250.0, 601)
    t = 2.0 * shock_time(flux, prof).time
    found = shocks(flux, prof, x=x, t=t)
    assert len(found) == 1
    with pytest.raises(TypeError, match=r"positional argument"):
        shocks(flux, prof, t, x)
    assert np.array_equal(lax_oleinik(flux, prof, x=x, t=t), lax_oleinik(flux, prof, x, t))
