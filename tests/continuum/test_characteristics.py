"""Characteristics: the implicit equation, mass, both directions, breaking."""

import math

import numpy as np
import pytest

from continuum import BreakingError, Flux, Sech, Step, characteristic_profile, shock_time

CASES = [(1.5, 0.0), (1.5, 0.001), (1.5, 0.01), (0.5, 0.001), (0.5, 0.01), (3.0, 0.0)]


@pytest.mark.parametrize("direction", [1, -1])
@pytest.mark.parametrize(("p", "d0"), CASES)
@pytest.mark.parametrize("fraction", [0.3, 0.99])
def test_characteristic_profile_satisfies_implicit_equation(p, d0, direction, fraction):
    flux, prof = Flux(p=p, delta0=d0, direction=direction), Sech()
    t = fraction * shock_time(flux, prof).time
    x = np.linspace(-150, 150, 3001) + direction * t * float(flux.phi(0.005))
    y = characteristic_profile(flux, prof, x, t)
    residual = y - prof(x - t * flux.df(y))  # paper eq. 14
    assert np.max(np.abs(residual)) <= 1e-12 * prof.a


@pytest.mark.parametrize("direction", [1, -1])
@pytest.mark.parametrize(("p", "d0"), CASES)
def test_characteristic_profile_conserves_mass(p, d0, direction):
    flux, prof = Flux(p=p, delta0=d0, direction=direction), Sech()
    t = 0.9 * shock_time(flux, prof).time
    shift = t * float(flux.df(0.005))
    x = np.linspace(-250, 250, 40001) + shift
    y = characteristic_profile(flux, prof, x, t)
    # trapezoid on a smooth, exponentially decaying function: error ~ tails e^{-b 250}
    # plus the aliasing error of a 0.0125 spacing against the steepened front (< 1e-9)
    assert np.trapezoid(y, x) == pytest.approx(prof.a * math.pi / prof.b, rel=1e-9)


def test_characteristic_profile_moves_the_peak_at_its_speed():
    flux, prof = Flux(p=1.5, delta0=0.01, direction=-1), Sech(center=3.0)
    t = 50.0
    peak = 3.0 + t * float(flux.df(prof.a))
    assert characteristic_profile(flux, prof, peak, t) == pytest.approx(prof.a, rel=1e-14)


def test_characteristic_profile_linear_flux_translates():
    flux, prof = Flux(p=1.0, delta0=0.01, direction=-1), Sech()
    x = np.linspace(-20, 20, 41)
    np.testing.assert_allclose(characteristic_profile(flux, prof, x, 7.0), prof(x + 7.0),
                               rtol=1e-15)


def test_characteristic_profile_raises_past_breaking_with_shock_time():
    flux, prof = Flux(p=1.5, delta0=0.0), Sech()
    ts = shock_time(flux, prof).time
    with pytest.raises(BreakingError, match=r"T_s = 47\.0673") as info:
        characteristic_profile(flux, prof, [0.0, 1.0], 1.01 * ts)
    assert info.value.shock_time == pytest.approx(ts, rel=1e-15)


def test_characteristic_profile_degenerate_needs_theta():
    flux, prof = Flux(p=0.5, delta0=0.0), Sech()
    with pytest.raises(BreakingError, match=r"tail-dominated"):
        characteristic_profile(flux, prof, [0.0], 0.5)
    theta = 1e-3
    ts = shock_time(flux, prof, theta=theta).time
    x = np.linspace(-60, 60, 1201)
    y = characteristic_profile(flux, prof, x, 0.9 * ts, theta=theta)
    above = y >= theta * prof.a  # exact there: the implicit equation with the true speed
    residual = y[above] - prof(x[above] - 0.9 * ts * flux.df(y[above]))
    assert np.max(np.abs(residual)) <= 1e-12 * prof.a


def test_characteristic_profile_rejects_bad_input():
    flux = Flux(p=1.5, delta0=0.0)
    with pytest.raises(ValueError, match=r"`profile` must be smooth for characteristics"):
        characteristic_profile(flux, Step(left=1.0, right=0.0), [0.0], 1.0)
    with pytest.raises(ValueError, match=r"`t` must be non-negative"):
        characteristic_profile(flux, Sech(), [0.0], -1.0)
    with pytest.raises(ValueError, match=r"`x` must be finite everywhere"):
        characteristic_profile(flux, Sech(), [np.nan], 1.0)
    with pytest.raises(ValueError, match=r"`x` must contain at least one point"):
        characteristic_profile(flux, Sech(), [], 1.0)
    with pytest.raises(ValueError, match=r"`theta` must satisfy 0 < theta < 1"):
        characteristic_profile(flux, Sech(), [0.0], 0.0, theta=2.0)


def test_characteristic_profile_keeps_the_shape_of_x():
    y = characteristic_profile(Flux(p=1.5, delta0=0.0), Sech(), np.zeros((3, 4)), 10.0)
    assert y.shape == (3, 4)


def test_characteristic_profile_detects_wrong_profile_bounds():
    from continuum import ContinuumError, Custom

    def f(x):
        return 0.01 / np.cosh(np.clip(0.3 * x, -700, 700))

    def df(x):
        u = np.clip(0.3 * x, -700, 700)
        return -0.003 * np.tanh(u) / np.cosh(u)

    wrong = Custom(func=f, dfunc=df, width=1 / 0.3, bounds=(0.009, 0.01))
    with pytest.raises(ContinuumError, match=r"does not contain every foot"):
        characteristic_profile(Flux(p=1.5, delta0=0.0), wrong, np.linspace(-30, 30, 61), 20.0)
