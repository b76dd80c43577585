"""Flux: validation, signed derivatives, inverse speed, convexity, the speed cap."""

import math

import numpy as np
import pytest

from continuum import Flux
from continuum.flux import CappedFlux


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"p": 0.0, "delta0": 0.0}, r"`p` must be positive"),
        ({"p": -1.0, "delta0": 0.0}, r"`p` must be positive"),
        ({"p": math.inf, "delta0": 0.0}, r"`p` must be positive and finite"),
        ({"p": math.nan, "delta0": 0.0}, r"`p` must be positive"),
        ({"p": 1.5, "delta0": -1e-3}, r"`delta0` must be non-negative"),
        ({"p": 1.5, "delta0": math.inf}, r"`delta0` must be non-negative and finite"),
        ({"p": 1.5, "delta0": 0.0, "direction": 0}, r"`direction` must be one of \(1, -1\)"),
        ({"p": 1.5, "delta0": 0.0, "direction": 2}, r"`direction` must be one of"),
    ],
)
def test_flux_rejects_bad_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Flux(**kwargs)


def test_flux_rejects_non_numbers():
    with pytest.raises(TypeError, match=r"`p` must be a real number"):
        Flux(p="1.5", delta0=0.0)


def test_flux_is_keyword_only_and_frozen():
    with pytest.raises(TypeError):
        Flux(1.5, 0.0)  # noqa
    flux = Flux(p=1.5, delta0=0.0)
    with pytest.raises(AttributeError):
        flux.p = 2.0


@pytest.mark.parametrize("direction", [1, -1])
@pytest.mark.parametrize(("p", "d0"), [(1.5, 0.0), (1.5, 0.01), (0.5, 0.01), (3.0, 0.001)])
def test_flux_derivatives_match_finite_differences(p, d0, direction):
    flux = Flux(p=p, delta0=d0, direction=direction)
    y = np.linspace(0.001, 0.02, 9)
    h = 1e-6 * (d0 + y)
    # central differences: relative truncation error ~ (h / (d0 + y))^2 = 1e-12, rounding
    # ~ 1e-16 / 1e-6; 1e-8 covers both with margin
    fd1 = (flux.f(y + h) - flux.f(y - h)) / (2 * h)
    fd2 = (flux.df(y + h) - flux.df(y - h)) / (2 * h)
    np.testing.assert_allclose(flux.df(y), fd1, rtol=1e-8)
    np.testing.assert_allclose(flux.d2f(y), fd2, rtol=1e-8)
    np.testing.assert_allclose(flux.df(y), direction * flux.phi(y), rtol=0)


def test_flux_phi_is_the_paper_speed():
    flux = Flux(p=1.5, delta0=0.01, direction=-1)
    y = np.array([0.0, 0.005, 0.01])
    np.testing.assert_allclose(flux.phi(y), np.sqrt(1.5) * (0.01 + y) ** 0.25, rtol=1e-15)
    assert np.all(flux.phi(y) > 0)


@pytest.mark.parametrize("direction", [1, -1])
@pytest.mark.parametrize(("p", "d0"), [(1.5, 0.0), (0.5, 0.01), (4.0, 0.002)])
def test_flux_inverse_df_round_trips(p, d0, direction):
    flux = Flux(p=p, delta0=d0, direction=direction)
    y = np.linspace(0.0005, 0.02, 7)
    np.testing.assert_allclose(flux.inverse_df(flux.df(y)), y, rtol=1e-12)


def test_flux_inverse_df_rejects_linear_and_wrong_sign():
    with pytest.raises(ValueError, match=r"`p` = 1.0 has a constant speed"):
        Flux(p=1.0, delta0=0.0).inverse_df(1.0)
    with pytest.raises(ValueError, match=r"`s` must have the sign of `direction` = 1"):
        Flux(p=1.5, delta0=0.0).inverse_df(-0.1)
    with pytest.raises(ValueError, match=r"`s` must have the sign of `direction` = -1"):
        Flux(p=1.5, delta0=0.0, direction=-1).inverse_df(0.1)


@pytest.mark.parametrize(
    ("p", "direction", "expected"),
    [(1.5, 1, "convex"), (1.5, -1, "concave"), (0.5, 1, "concave"), (0.5, -1, "convex"),
     (1.0, 1, "linear"), (1.0, -1, "linear")],
)
def test_flux_convexity_is_that_of_the_signed_flux(p, direction, expected):
    flux = Flux(p=p, delta0=0.01, direction=direction)
    assert flux.convexity == expected
    if expected != "linear":
        sign = 1.0 if expected == "convex" else -1.0
        assert np.all(sign * flux.d2f(np.linspace(0, 0.01, 5)) > 0)


def test_flux_clips_below_contact_loss():
    flux = Flux(p=0.5, delta0=0.001)
    y = np.array([-0.01, -0.002])
    assert np.all(flux.f(y) == 0) and np.all(flux.df(y) == 0) and np.all(flux.d2f(y) == 0)
    assert np.all(np.isfinite(Flux(p=1.5, delta0=0.0).f(y)))


def test_flux_rankine_hugoniot_is_the_secant():
    flux = Flux(p=1.5, delta0=0.0)
    ql, qr = 0.01, 0.002
    secant = (flux.f(ql) - flux.f(qr)) / (ql - qr)
    assert flux.rankine_hugoniot(ql, qr) == pytest.approx(secant, rel=1e-15)
    assert flux.rankine_hugoniot(ql, ql) == pytest.approx(flux.df(ql), rel=1e-15)


def test_capped_flux_is_linear_below_the_level_and_c1():
    flux = Flux(p=0.5, delta0=0.0)
    cap = CappedFlux(flux=flux, level=1e-4)
    y = np.array([0.0, 5e-5])
    np.testing.assert_allclose(cap.df(y), flux.df(1e-4), rtol=1e-15)
    assert cap.f(1e-4) == pytest.approx(flux.f(1e-4), rel=1e-15)
    assert np.all(cap.d2f(y) == 0)
    with pytest.raises(ValueError, match=r"`level` must satisfy level > -delta0"):
        CappedFlux(flux=flux, level=-1.0)
