"""Breaking time: closed forms, p = 3 invariance, p -> 1 divergence, sides, degeneracy."""

import math

import numpy as np
import pytest

from continuum import Custom, Flux, Sech, ShockPrediction, Step, shock_time


def closed_form_d0_zero(p, a, b):
    """T_s for Y0 = a sech(b X), delta0 = 0, p > 1 (derived in docs/continuum.md)."""
    h = math.sqrt(2 / (p + 1)) * ((p - 1) / (p + 1)) ** ((p - 1) / 4)
    return 2 / ((p - 1) * math.sqrt(p) * a ** ((p - 1) / 2) * b * h)


def closed_form_theta(p, a, b, theta):
    """Amplitude-restricted T_s for delta0 = 0, p < 1 (minimum on Y0 = theta a)."""
    k = math.sqrt(p) * (1 - p) / 2 * a ** ((p - 1) / 2) * b
    return 1 / (k * math.sqrt(1 - theta**2) * theta ** ((p - 1) / 2))


@pytest.mark.parametrize("direction", [1, -1])
@pytest.mark.parametrize("p", [1.05, 1.5, 2.0, 3.0, 5.0])
@pytest.mark.parametrize(("a", "b"), [(0.01, 0.3), (0.5, 2.0)])
def test_shock_time_matches_closed_form_for_sonic_vacuum(p, a, b, direction):
    pred = shock_time(Flux(p=p, delta0=0.0, direction=direction), Sech(a=a, b=b))
    # bounded refinement to xatol 1e-12 at a smooth maximum: value error ~ 1e-24
    assert pred.time == pytest.approx(closed_form_d0_zero(p, a, b), rel=1e-12)
    assert not pred.degenerate and pred.reason is None
    z = math.atanh(math.sqrt(2 / (p + 1)))
    assert pred.x0 == pytest.approx(direction * z / b, rel=1e-6)


@pytest.mark.parametrize("direction", [1, -1])
def test_shock_time_p3_is_independent_of_delta0(direction):
    times = [shock_time(Flux(p=3.0, delta0=d0, direction=direction), Sech()).time
             for d0 in (0.0, 1e-4, 0.01, 1.0)]
    # closed form 2 / (sqrt(3) a b): f'' is constant for p = 3
    np.testing.assert_allclose(times, 2 / (math.sqrt(3) * 0.01 * 0.3), rtol=1e-12)


@pytest.mark.parametrize("d0", [0.001, 0.01])
def test_shock_time_diverges_as_p_tends_to_one_from_both_sides(d0):
    above = [shock_time(Flux(p=1 + e, delta0=d0), Sech()).time for e in (1e-1, 1e-2, 1e-3)]
    below = [shock_time(Flux(p=1 - e, delta0=d0), Sech()).time for e in (1e-1, 1e-2, 1e-3)]
    for seq in (above, below):
        assert np.all(np.diff(seq) > 0)
        # T_s ~ C / |p - 1|: each factor 10 in |p - 1| multiplies T_s by ~10
        ratios = np.array(seq[1:]) / np.array(seq[:-1])
        assert np.all((ratios > 5) & (ratios < 20))
    assert shock_time(Flux(p=1.0, delta0=d0), Sech()).time == math.inf


def test_shock_time_linear_flux_never_breaks():
    pred = shock_time(Flux(p=1.0, delta0=0.0), Sech())
    assert pred.time == math.inf and pred.x0 is None and not pred.degenerate
    assert "linear flux" in pred.reason


@pytest.mark.parametrize(("p", "d0"), [(1.5, 0.0), (1.5, 0.01), (0.5, 0.001), (0.5, 0.01)])
@pytest.mark.parametrize("direction", [1, -1])
def test_shock_time_breaks_at_front_for_hardening_and_back_for_softening(p, d0, direction):
    center = 5.0
    pred = shock_time(Flux(p=p, delta0=d0, direction=direction), Sech(center=center))
    front = direction * (pred.x0 - center) > 0
    assert front == (p > 1)
    # the breaking position is where the foot's characteristic is at T_s
    flux = Flux(p=p, delta0=d0, direction=direction)
    expected = pred.x0 + float(flux.df(Sech(center=center)(pred.x0))) * pred.time
    assert pred.position == pytest.approx(expected, rel=1e-14)


def test_shock_time_softening_sonic_vacuum_is_degenerate():
    flux = Flux(p=0.5, delta0=0.0)
    pred = shock_time(flux, Sech())
    assert pred.degenerate and pred.time == 0.0 and "tail-dominated" in pred.reason
    wide = shock_time(flux, Sech(), domain=(-200.0, 200.0)).time
    narrow = shock_time(flux, Sech(), domain=(-50.0, 50.0)).time
    assert 0 < wide < narrow  # domain dependent, -> 0 as the domain grows


@pytest.mark.parametrize("theta", [1e-4, 1e-2, 0.3])
@pytest.mark.parametrize("p", [0.3, 0.5, 0.9])
def test_shock_time_theta_variant_is_finite_and_matches_closed_form(p, theta):
    pred = shock_time(Flux(p=p, delta0=0.0), Sech(), theta=theta)
    assert pred.degenerate and pred.theta == theta and math.isfinite(pred.time)
    # the restricted minimum sits on the boundary Y0 = theta a, evaluated exactly
    assert pred.time == pytest.approx(closed_form_theta(p, 0.01, 0.3, theta), rel=1e-12)
    assert Sech()(pred.x0) == pytest.approx(theta * 0.01, rel=1e-9)


def test_shock_time_theta_inactive_when_optimum_is_above_it():
    flux = Flux(p=1.5, delta0=0.0)
    assert shock_time(flux, Sech(), theta=1e-3).time == pytest.approx(
        shock_time(flux, Sech()).time, rel=1e-14)


@pytest.mark.parametrize(("p", "d0"), [(1.5, 0.0), (1.5, 0.01), (0.5, 0.001), (2.5, 0.003)])
def test_shock_time_generic_search_agrees_with_sech_reduction(p, d0):
    a, b = 0.01, 0.3

    def f(x):
        return a / np.cosh(np.clip(b * x, -700, 700))

    def df(x):
        u = np.clip(b * x, -700, 700)
        return -a * b * np.tanh(u) / np.cosh(u)

    flux = Flux(p=p, delta0=d0)
    ref = shock_time(flux, Sech(a=a, b=b))
    got = shock_time(flux, Custom(func=f, dfunc=df, width=1 / b))
    assert got.time == pytest.approx(ref.time, rel=1e-10)
    assert got.x0 == pytest.approx(ref.x0, rel=1e-5)


def test_shock_time_steps_break_at_once_or_never():
    flux = Flux(p=1.5, delta0=0.0)
    assert shock_time(flux, Step(left=0.01, right=0.0)).time == 0.0
    assert shock_time(flux, Step(left=0.0, right=0.01)).time == math.inf
    soft = Flux(p=0.5, delta0=0.01)
    assert shock_time(soft, Step(left=0.0, right=0.01)).time == 0.0


def test_shock_time_rejects_bad_arguments():
    flux = Flux(p=1.5, delta0=0.0)
    with pytest.raises(ValueError, match=r"`theta` must satisfy 0 < theta < 1"):
        shock_time(flux, Sech(), theta=1.0)
    with pytest.raises(ValueError, match=r"`domain` must satisfy -inf < lo < hi < inf"):
        shock_time(flux, Sech(), domain=(1.0, -1.0))
    with pytest.raises(TypeError, match=r"`flux` must be a Flux"):
        shock_time("flux", Sech())
    with pytest.raises(TypeError, match=r"`profile` must be a Profile"):
        shock_time(flux, lambda x: x)


def test_shock_prediction_validates_and_converts():
    with pytest.raises(ValueError, match=r"`time` must satisfy 0 <= time <= inf"):
        ShockPrediction(time=-1.0)
    pred = shock_time(Flux(p=1.5, delta0=0.0), Sech())
    assert pred.lattice_time(0.5) == pytest.approx(2 * pred.time, rel=1e-15)
    with pytest.raises(ValueError, match=r"`eps` must be positive"):
        pred.lattice_time(0.0)
    assert ShockPrediction(time=math.inf).to_dict()["time"] is None


@pytest.mark.parametrize("half_width", [10.0, 20.0, 50.0])
def test_shock_time_softening_vacuum_on_a_domain_matches_closed_form(half_width):
    p, a, b = 0.5, 0.01, 0.3
    q = (p - 1) / 2
    z = b * half_width
    expected = 2 / ((1 - p) * math.sqrt(p) * a**q * b * math.tanh(z) * math.cosh(z) ** (-q))
    pred = shock_time(Flux(p=p, delta0=0.0), Sech(), domain=(-half_width, half_width))
    assert pred.degenerate and pred.x0 == pytest.approx(-half_width, rel=1e-15)
    assert pred.time == pytest.approx(expected, rel=1e-13)
