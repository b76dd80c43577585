"""Profiles: validation, exact derivatives, antiderivatives, cell averages and mass."""

import math

import numpy as np
import pytest
from scipy import integrate

from continuum import Custom, Sech, Step


def _sech_funcs(a=0.01, b=0.3):
    def f(x):
        return a / np.cosh(np.clip(b * x, -700, 700))

    def df(x):
        u = np.clip(b * x, -700, 700)
        return -a * b * np.tanh(u) / np.cosh(u)

    return f, df


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"a": 0.0}, r"`a` must be positive"),
        ({"a": -0.01}, r"`a` must be positive"),
        ({"b": 0.0}, r"`b` must be positive"),
        ({"b": math.inf}, r"`b` must be positive and finite"),
        ({"center": math.nan}, r"`center` must be finite"),
    ],
)
def test_sech_rejects_bad_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Sech(**kwargs)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"left": math.nan, "right": 0.0}, r"`left` must be finite"),
        ({"left": 0.0, "right": math.inf}, r"`right` must be finite"),
        ({"left": 0.0, "right": 1.0, "at": math.inf}, r"`at` must be finite"),
    ],
)
def test_step_rejects_bad_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Step(**kwargs)


def test_custom_rejects_bad_parameters():
    f, df = _sech_funcs()
    with pytest.raises(TypeError, match=r"`func` must be callable"):
        Custom(func=1.0, dfunc=df)
    with pytest.raises(ValueError, match=r"`width` must be positive"):
        Custom(func=f, dfunc=df, width=0.0)
    with pytest.raises(ValueError, match=r"`nodes` must be an integer with 2 <= nodes <= 64"):
        Custom(func=f, dfunc=df, nodes=1)
    with pytest.raises(ValueError, match=r"`bounds` must satisfy lo <= hi"):
        Custom(func=f, dfunc=df, bounds=(1.0, 0.0))
    with pytest.raises(ValueError, match=r"`func` must return finite values"):
        Custom(func=lambda x: np.where(x > 0, np.nan, 0.0), dfunc=df)


def test_profile_cell_averages_reject_bad_edges():
    with pytest.raises(ValueError, match=r"`edges` must be strictly increasing"):
        Sech().cell_averages([0.0, 1.0, 0.5])
    with pytest.raises(ValueError, match=r"`edges` must be 1-D with at least 2 entries"):
        Sech().cell_averages([0.0])
    with pytest.raises(ValueError, match=r"`domain` must satisfy -inf < lo < hi < inf"):
        Sech().mass((1.0, 0.0))


def test_sech_derivative_and_antiderivative_are_consistent():
    s = Sech(a=0.01, b=0.3, center=2.0)
    x = np.linspace(-30, 30, 101)
    h = 1e-5
    # central differences, relative error ~ (b h)^2 + 1e-16 / h: 1e-9 margin
    np.testing.assert_allclose(s.derivative(x), (s(x + h) - s(x - h)) / (2 * h),
                               rtol=1e-7, atol=1e-9 * s.a * s.b)
    # U0 ~ a / b: its rounding, ~1e-16 a / b, divided by h sets the absolute floor
    fd_u = (s.antiderivative(x + h) - s.antiderivative(x - h)) / (2 * h)
    np.testing.assert_allclose(s(x), fd_u, rtol=1e-7, atol=100 * 1e-16 * (s.a / s.b) / h)
    assert s(2.0) == pytest.approx(0.01, rel=1e-15)


def test_sech_cell_averages_are_exact_even_in_the_tails():
    s = Sech()
    edges = np.linspace(-150, 150, 61)
    ref = [integrate.quad(s, a, b, epsabs=0, epsrel=1e-13)[0] / (b - a)
           for a, b in zip(edges[:-1], edges[1:], strict=True)]
    np.testing.assert_allclose(s.cell_averages(edges), ref, rtol=1e-11)


def test_sech_mass_is_a_pi_over_b():
    s = Sech(a=0.02, b=0.7)
    assert s.mass() == pytest.approx(0.02 * math.pi / 0.7, rel=1e-15)
    assert s.mass((-200.0, 200.0)) == pytest.approx(s.mass(), rel=1e-14)


def test_step_cell_averages_are_exact():
    st = Step(left=1.0, right=0.25, at=0.3)
    avg = st.cell_averages([-1.0, 0.0, 0.5, 1.0])
    np.testing.assert_allclose(avg, [1.0, (0.3 * 1.0 + 0.2 * 0.25) / 0.5, 0.25], rtol=1e-15)
    assert st.mass((-1.0, 1.0)) == pytest.approx(1.3 + 0.7 * 0.25, rel=1e-15)
    with pytest.raises(ValueError, match=r"`domain` is required for the mass of Step"):
        st.mass()


def test_custom_quadrature_matches_the_exact_sech():
    f, df = _sech_funcs()
    c = Custom(func=f, dfunc=df, width=1 / 0.3)
    s = Sech()
    edges = np.linspace(-60, 60, 41)
    # Gauss-Legendre, 10 nodes on panels of width/8: rounding level for analytic data
    np.testing.assert_allclose(c.cell_averages(edges), s.cell_averages(edges), rtol=1e-12)
    assert c.mass() == pytest.approx(s.mass(), rel=1e-10)
    assert c.bounds[1] == pytest.approx(0.01, rel=1e-15)


# --- Front: a smooth compressive front (the dispersive-shock initial data) ---------------

def test_front_values_derivative_antiderivative_and_averages():
    from scipy.integrate import quad

    from continuum import Front

    f = Front(a=0.001, b=0.3, center=50.0)
    x = np.linspace(-400.0, 500.0, 31)
    assert f(50.0) == pytest.approx(0.0005, rel=1e-15) and f.bounds == (0.0, 0.001)
    assert f(-1e6) == pytest.approx(0.001, rel=1e-15) and f(1e6) == 0.0
    h = 1e-4  # central differences: error ~ h^2 |f'''| / 6
    np.testing.assert_allclose((f(x + h) - f(x - h)) / (2 * h), f.derivative(x),
                               atol=1e-12)
    np.testing.assert_allclose((f.antiderivative(x + h) - f.antiderivative(x - h)) / (2 * h),
                               f(x), atol=1e-11)
    assert np.isfinite(f.antiderivative(np.array([-1e10, 1e10]))).all()
    e = np.linspace(-200.0, 300.0, 11)
    ref = [quad(f, e[i], e[i + 1], epsabs=1e-17)[0] / (e[i + 1] - e[i]) for i in range(10)]
    np.testing.assert_allclose(f.cell_averages(e), ref, rtol=1e-12, atol=1e-18)
    assert f.mass((0.0, 100.0)) == pytest.approx(0.05, rel=1e-12)  # antisymmetric about 50
    with pytest.raises(ValueError, match="`domain` is required"):
        f.mass()
    with pytest.raises(ValueError, match="`a`"):
        Front(a=0.0)
