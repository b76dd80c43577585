"""Limiter and time-stepper tables: the invariants every entry must satisfy."""

import math

import numpy as np
import pytest

from continuum import LIMITERS, TIME_STEPPERS, Flux, osher_flux
from continuum.fv import TimeStepper
from continuum.fv import _kernels as K

R = np.concatenate([-np.logspace(-3, 3, 50), [0.0], np.logspace(-6, 6, 400)])


@pytest.mark.parametrize("name", sorted(LIMITERS))
def test_limiter_is_symmetric_and_zero_at_extrema(name):
    lim = LIMITERS[name]
    rng = np.random.default_rng(1)
    a, b = rng.normal(size=1000), rng.normal(size=1000)
    np.testing.assert_array_equal(lim(a, b), lim(b, a))
    np.testing.assert_array_equal(lim(-a, -b), -lim(a, b))
    assert np.all(lim(a, b)[a * b <= 0.0] == 0.0)
    assert np.all(lim(np.zeros(3), np.zeros(3)) == 0.0)


@pytest.mark.parametrize("name", sorted(LIMITERS))
def test_limiter_lies_in_the_tvd_region_of_its_bound(name):
    lim = LIMITERS[name]
    phi = lim(np.ones_like(R), R)  # sigma = phi(r) a with a = 1, b = r
    bound = lim.bound
    assert np.all(phi >= 0.0) and np.all(phi <= bound * (1 + 1e-15))
    pos = R > 0
    assert np.all(phi[pos] / R[pos] <= bound * (1 + 1e-12))
    assert lim(np.ones(1), np.ones(1))[0] == 1.0  # consistent: exact for linear data
    assert math.isclose(float(np.max(phi)), bound, rel_tol=1e-5)  # the bound is attained


def test_limiter_registry_names_are_function_names():
    assert set(LIMITERS) == {"minmod", "mc", "van_leer", "superbee"}
    assert all(lim.name == name and lim.slope(1.0, 1.0) == 1.0 for name, lim in LIMITERS.items())


def test_osher_kernel_equals_osher_flux_bitwise():
    """The compiled stage uses the formula of continuum.riemann.osher_flux, exactly."""
    rng = np.random.default_rng(7)
    for flux in (Flux(p=1.5, delta0=0.01), Flux(p=0.5, delta0=0.01, direction=-1)):
        ql = rng.uniform(-0.02, 0.02, 1000)  # includes clipped states below -delta0
        qr = np.where(rng.random(1000) < 0.1, ql, rng.uniform(-0.02, 0.02, 1000))
        faces = K.osher_faces(ql, qr, flux.f(ql), flux.f(qr))
        np.testing.assert_array_equal(faces, osher_flux(flux, ql, qr))
    bad = K.osher_faces(np.zeros(3), np.ones(3), np.array([np.nan, 0.0, np.inf]),
                        np.array([1.0, np.nan, 1.0]))
    assert np.all(np.isnan(bad))


@pytest.mark.parametrize("name", sorted(LIMITERS))
def test_muscl_states_kernel_matches_the_numpy_reconstruction(name):
    rng = np.random.default_rng(3)
    ext = np.cumsum(rng.normal(size=54))
    q = np.empty((2, 51))
    K.muscl_states(LIMITERS[name].slope, ext, q)
    d = np.diff(ext)
    half = 0.5 * LIMITERS[name](d[:-1], d[1:])
    np.testing.assert_array_equal(q[0], ext[1:-2] + half[:-1])
    np.testing.assert_array_equal(q[1], ext[2:-1] - half[1:])


@pytest.mark.parametrize("name", sorted(TIME_STEPPERS))
def test_time_stepper_has_its_declared_order_on_a_linear_ode(name):
    st = TIME_STEPPERS[name]
    errors = []
    for z in (1e-2, 5e-3):  # u' = -u, dt = z: one-step error is O(z^(order+1))
        u0, u = 1.0, 1.0
        for w in st.weights:
            u = w * u0 + (1 - w) * (u - z * u)
        errors.append(abs(u - math.exp(-z)))
    observed = math.log2(errors[0] / errors[1]) - 1
    assert abs(observed - st.order) < 0.05
    assert st.stages == len(st.weights) and st.name == name


def test_time_stepper_rejects_bad_tables():
    with pytest.raises(ValueError, match="`weights`"):
        TimeStepper(name="x", order=1, weights=(0.5,))
    with pytest.raises(ValueError, match="`weights`"):
        TimeStepper(name="x", order=1, weights=(0.0, 1.5))
