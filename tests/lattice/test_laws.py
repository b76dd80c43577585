"""Force laws: values, potential and stiffness consistency, the compiled kernels'
agreement with the numpy definitions, and one validation test per rule."""

import math

import numpy as np
import pytest

from lattice import FPUT, LAWS, Chain, Hertz, Linear, State, Toda
from lattice.simulate import _System

ALL_LAWS = [
    Hertz(p=1.5, delta0=0.1),
    Hertz(p=0.5, delta0=0.2),
    Hertz(p=2.3, delta0=0.05),
    Hertz(p=3.0, delta0=0.1, contact_loss=False),
    Hertz(p=1.0, delta0=0.1, contact_loss=False),
    Linear(k=2.0, delta0=0.1),
    FPUT(alpha=0.5, beta=1.0),
    Toda(a=2.0, b=0.5),
]
# Strains in the smooth range of every law above (away from d0 + y = 0).
Y = np.linspace(-0.04, 0.5, 23)


def test_hertz_force_is_clipped_power():
    law = Hertz(p=1.5, delta0=0.1)
    y = np.array([-0.5, -0.1, 0.0, 0.3])
    np.testing.assert_allclose(law.force(y), [0.0, 0.0, 0.1**1.5, 0.4**1.5], rtol=1e-15)
    assert law.static_force == pytest.approx(0.1**1.5, rel=1e-15)


def test_hertz_bonded_force_keeps_sign_in_tension():
    law = Hertz(p=3, delta0=0.1, contact_loss=False)
    np.testing.assert_allclose(law.force(np.array([-0.3])), [(-0.2) ** 3], rtol=1e-15)


def test_toda_force_is_expm1():
    law = Toda(a=2.0, b=0.5)
    y = np.array([-1.0, 0.0, 2.0])
    np.testing.assert_allclose(law.force(y), 2.0 * np.expm1(0.5 * y), rtol=1e-15)


@pytest.mark.parametrize("law", ALL_LAWS, ids=repr)
def test_law_potential_vanishes_at_equilibrium(law):
    # W(0) is a difference of terms of size d0 F(0) (Hertz): zero up to their round-off.
    scale = max(1.0, abs(law.static_force) * 0.2)
    assert abs(law.potential(np.zeros(1))[0]) <= 4 * np.finfo(float).eps * scale


@pytest.mark.parametrize("law", ALL_LAWS, ids=repr)
def test_law_potential_derivative_is_force_minus_static(law):
    # Central difference: error h^2 W'''/6 ~ 1e-10 relative at h = 1e-5.
    h = 1e-5
    dw = (law.potential(Y + h) - law.potential(Y - h)) / (2 * h)
    expected = law.force(Y) - law.static_force
    np.testing.assert_allclose(dw, expected, rtol=1e-7, atol=1e-7 * np.max(np.abs(expected)))


@pytest.mark.parametrize("law", ALL_LAWS, ids=repr)
def test_law_stiffness_is_force_derivative(law):
    h = 1e-5
    df = (law.force(Y + h) - law.force(Y - h)) / (2 * h)
    np.testing.assert_allclose(law.stiffness(Y), df, rtol=1e-7)


def test_hertz_potential_is_linear_in_open_contact():
    # Past separation (y < -d0) the force is 0, so W' = -F(0): W is linear there.
    law = Hertz(p=1.5, delta0=0.1)
    y = np.array([-0.3, -0.2])
    slope = (law.potential(y[1:]) - law.potential(y[:1])) / 0.1
    assert slope[0] == pytest.approx(-law.static_force, rel=1e-12)


def test_hertz_stiffness_of_open_contact_is_zero():
    law = Hertz(p=0.5, delta0=0.0)
    np.testing.assert_array_equal(law.stiffness(np.array([-1.0, 0.0])), [0.0, 0.0])


def _kernel_forces(law, y):
    chain = Chain(law=law, sites=y.size - 1, boundary="fixed")
    system = _System(chain, State.from_strain(chain, y))
    return system.f.copy()


KERNEL_LAWS = [
    Hertz(p=1.5, delta0=0.1),    # p = k + 1/2 mode
    Hertz(p=16.5, delta0=0.1),   # last half-integer mode
    Hertz(p=2.0, delta0=0.1),    # integer mode
    Hertz(p=2.3, delta0=0.1),    # general p (numpy power)
    Hertz(p=17.0, delta0=0.1),   # integer beyond the product mode
    Hertz(p=0.5, delta0=0.1),
    Hertz(p=3.0, delta0=0.1, contact_loss=False),
    Hertz(p=1.0, delta0=0.1, contact_loss=False),
    Hertz(p=17.0, delta0=0.1, contact_loss=False),  # bonded beyond the product mode
    Linear(k=2.0, delta0=0.1),
    FPUT(alpha=-0.5, beta=1.0),
    Toda(a=2.0, b=0.5),
]


@pytest.mark.parametrize("law", KERNEL_LAWS, ids=repr)
def test_law_kernel_forces_match_numpy(law):
    # Strains on both sides of contact opening, none within 0.01 of d0 + y = 0.
    y = np.array([-0.5, -0.3, -0.15, -0.05, 0.0, 0.02, 0.1, 0.3, 0.45])
    expected = law.force(y)
    got = _kernel_forces(law, y)
    np.testing.assert_allclose(got, expected, rtol=1e-13, atol=1e-300)


def test_laws_registry_names_classes():
    assert LAWS == {"hertz": Hertz, "linear": Linear, "fput": FPUT, "toda": Toda}


def test_hertz_smooth_only_when_contacts_cannot_open_smoothly():
    assert Hertz(p=1.5, delta0=0.1).smooth
    assert not Hertz(p=1.5, delta0=0.0).smooth
    assert not Hertz(p=0.5, delta0=0.1).smooth
    assert Hertz(p=2, contact_loss=False).smooth


# -- validation: one test per rule ------------------------------------------------------
@pytest.mark.parametrize("p", [0.0, -1.5])
def test_hertz_rejects_nonpositive_p(p):
    with pytest.raises(ValueError, match=r"`p` = .* out of range; allowed: p > 0"):
        Hertz(p=p)


def test_hertz_rejects_negative_delta0():
    with pytest.raises(ValueError, match=r"`delta0` = -0.1 is out of range; allowed: delta0 >= 0"):
        Hertz(delta0=-0.1)


@pytest.mark.parametrize("value", [math.nan, math.inf])
def test_hertz_rejects_nonfinite_parameters(value):
    with pytest.raises(ValueError, match=r"`p` = .* is not finite"):
        Hertz(p=value)
    with pytest.raises(ValueError, match=r"`delta0` = .* is not finite"):
        Hertz(delta0=value)


@pytest.mark.parametrize("value", [None, "three halves"])
def test_hertz_rejects_nonnumeric_p(value):
    with pytest.raises(TypeError, match=r"`p` must be a real number"):
        Hertz(p=value)


def test_hertz_rejects_bonded_noninteger_p():
    with pytest.raises(ValueError, match=r"`p` = 1.5 with `contact_loss` = False"):
        Hertz(p=1.5, contact_loss=False)


def test_linear_rejects_nonpositive_k():
    with pytest.raises(ValueError, match=r"`k` = 0.0 is out of range; allowed: k > 0"):
        Linear(k=0.0)


def test_fput_rejects_negative_beta():
    with pytest.raises(ValueError, match=r"`beta` = -1.0 is out of range; allowed: beta >= 0"):
        FPUT(beta=-1.0)


def test_fput_rejects_nonfinite_alpha():
    with pytest.raises(ValueError, match=r"`alpha` = nan is not finite"):
        FPUT(alpha=math.nan)


@pytest.mark.parametrize("key", ["a", "b"])
def test_toda_rejects_nonpositive_parameters(key):
    with pytest.raises(ValueError, match=rf"`{key}` = -1.0 is out of range; allowed: {key} > 0"):
        Toda(**{key: -1.0})


def test_law_is_frozen_and_keyword_only():
    law = Hertz(p=1.5)
    with pytest.raises(AttributeError):
        law.p = 2.0
    with pytest.raises(TypeError):
        Hertz(1.5)


def test_hertz_rejects_a_string_exponent():
    with pytest.raises(TypeError, match="`p` must be a real number"):
        Hertz(p="1.5")
