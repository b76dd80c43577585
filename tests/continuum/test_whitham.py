"""The edge predictions: closed forms against their definitions, the weak-jump limit
(every theory agrees with KdV to second order in the jump), and the bad input."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from continuum.whitham import (
    PREDICTIONS,
    fan_profile,
    predict,
    predict_all,
    riemann_data,
    sound_speed,
    toda_lattice_edges,
)

DSW_THEORIES = ("toda", "fit_chain", "fit_longwave")


def _dsw(p, ratio):
    """The DSW orientation at jump ratio ``ratio`` on d = 1 ahead."""
    return riemann_data(p, 1.0, ratio if p > 1 else -ratio, 0.0)


@pytest.mark.parametrize("p", [0.5, 1.5, 2.5, 3.0])
def test_weak_jumps_agree_with_kdv_to_second_order(p):
    # Every theory expands as c_+ (1 + kappa_1 a + kappa_2 a^2 + ...) with KdV's
    # kappa_1 (2/3 leading, -1 trailing): the difference over c_+ a^2 tends to a
    # constant (second order, checked by a tenfold smaller jump), at most 3 here.
    for name in DSW_THEORIES:
        scaled = []
        for ratio in (1e-2, 1e-3):
            data = _dsw(p, ratio)
            a = (p - 1) * data.jump / 2
            kdv, other = predict("kdv", data), predict(name, data)
            scaled.append([(other.leading - kdv.leading) / (data.c_right * a * a),
                           (other.trailing - kdv.trailing) / (data.c_right * a * a)])
        scaled = np.array(scaled)
        assert np.all(np.abs(scaled) <= 3.0), (name, scaled)
        np.testing.assert_allclose(scaled[1], scaled[0], rtol=0.05, atol=0.02)


@pytest.mark.parametrize("p", [0.5, 1.5, 2.5])
def test_weak_jump_amplitudes_and_wavenumbers_agree_with_kdv_to_first_order(p):
    # KdV's 2D and 4 sqrt(a) are the leading terms: relative differences O(a).
    for name in DSW_THEORIES:
        for ratio in (1e-2, 1e-3):
            data = _dsw(p, ratio)
            a = (p - 1) * data.jump / 2
            kdv, other = predict("kdv", data), predict(name, data)
            assert abs(other.lead_amplitude / kdv.lead_amplitude - 1) <= 1.0 * a
            assert abs(other.trailing_wavenumber / kdv.trailing_wavenumber - 1) <= 1.5 * a


def test_fit_chain_trailing_edge_closed_form():
    # El's ODE dk/dy = c' 2 sin(k/2) / (c (1 - cos(k/2))) from k = 0 ahead: cos^2(k/4) =
    # c_+ / c, so s_- = c_- cos(k_-/2) = 2 c_+ - c_-; its second-order coefficient
    # against KdV is (1 - q) / (2 q), q = (p - 1) / 2.
    data = riemann_data(2.0, 0.3, 0.2, 0.0)
    pred = predict("fit_chain", data)
    assert pred.trailing == pytest.approx(2 * data.c_right - data.c_left, rel=1e-14)
    k = pred.trailing_wavenumber
    assert math.cos(k / 4) ** 2 == pytest.approx(data.c_right / data.c_left, rel=1e-14)
    assert data.c_left * math.cos(k / 2) == pytest.approx(pred.trailing, rel=1e-13)
    p, r = 1.5, 1e-3
    d = _dsw(p, r)
    a, q = (p - 1) * r / 2, (p - 1) / 2
    diff = (predict("fit_chain", d).trailing - predict("kdv", d).trailing) / d.c_right
    assert diff / a**2 == pytest.approx(-(q - 1) / (2 * q), rel=2e-3)


def test_fit_chain_leading_edge_solves_el_conjugate_ode():
    # d k~/dy = (d w~/dy) / (c - d w~/dk~), w~ = 2 c sinh(k~/2), from k~ = 0 behind,
    # integrated numerically across the jump, against the closed form.
    from scipy.integrate import solve_ivp

    p, d0, left = 1.5, 0.4, 0.3
    data = riemann_data(p, d0, left, 0.0)
    c = lambda y: float(sound_speed(p, d0, y))  # noqa: E731
    dc = lambda y: 0.5 * (p - 1) * c(y) / (d0 + y)  # noqa: E731

    def rhs(y, k):
        kk = k[0]
        return [2 * dc(y) * math.sinh(kk / 2) / (c(y) * (1 - math.cosh(kk / 2)))]

    # start just off k~ = 0, where k~^2 ~ 16 ln(c_- / c) (the closed form's expansion)
    y0 = left - 1e-6
    k0 = math.sqrt(16 * math.log(c(left) / c(y0)))
    sol = solve_ivp(rhs, (y0, 0.0), [k0], rtol=1e-11, atol=1e-12)
    kt = sol.y[0, -1]
    pred = predict("fit_chain", data)
    assert 2 * data.c_right * math.sinh(kt / 2) / kt == pytest.approx(pred.leading,
                                                                       rel=1e-6)


def test_fit_longwave_edges_satisfy_their_dispersion_relation():
    # trailing: the group velocity c_- / s^3 of omega = c k / sqrt(1 + k^2/12) at k_-;
    # the ODE integral ln(c_-/c_+) = G(s) - G(1) done by quadrature
    data = riemann_data(1.5, 0.2, 0.5, 0.0)
    pred = predict("fit_longwave", data)
    k = pred.trailing_wavenumber
    s = math.sqrt(1 + k * k / 12)
    assert pred.trailing == pytest.approx(data.c_left / s**3, rel=1e-13)
    integrand = lambda q: (math.sqrt(1 + q) - 1 / (1 + q)) / (2 * q)  # noqa: E731
    lhs, _ = quad(integrand, 0.0, k * k / 12, epsabs=1e-14, epsrel=1e-13)
    assert lhs == pytest.approx(math.log(data.c_left / data.c_right), rel=1e-10)


def test_fit_longwave_reaches_its_sonic_vacuum_limit():
    # c_+ -> 0: the leading edge tends to 2 c_- / e (the closed form at d0 = 0)
    vac = predict("fit_longwave", riemann_data(1.5, 0.0, 1.0, 0.0))
    near = predict("fit_longwave", riemann_data(1.5, 1e-9, 1.0, 0.0))
    assert vac.leading == pytest.approx(2 * math.sqrt(1.5) / math.e, rel=1e-14)
    assert near.leading == pytest.approx(vac.leading, rel=1e-3)


def test_lead_amplitude_is_the_solitary_wave_of_the_leading_speed():
    # s^2 A^2 / 2 = W(A), W the potential about the state ahead
    for p, left in ((1.5, 0.3), (0.5, -0.3)):
        data = riemann_data(p, 1.0, left, 0.0)
        pred = predict("fit_longwave", data)
        A = pred.lead_amplitude
        assert math.copysign(1, A) == math.copysign(1, left)
        W = ((1 + A) ** (p + 1) - 1) / (p + 1) - A
        assert pred.leading**2 * A * A / 2 == pytest.approx(W, rel=1e-9)


def test_toda_edges_match_the_toda_soliton():
    # the lead: the Toda soliton e^{y} - 1 = sinh^2(K) sech^2(...) of speed sinh(K)/K,
    # K = k~/2, its peak 2 ln cosh K
    pred = toda_lattice_edges(1.0, 1.0, 0.6, 0.0)
    rho = math.exp(0.3)
    K = 2 * math.acosh(math.sqrt(rho))
    assert pred.leading == pytest.approx(math.sinh(K) / K, rel=1e-14)
    assert pred.lead_amplitude == pytest.approx(2 * math.log(math.cosh(K)), rel=1e-13)
    assert pred.trailing == pytest.approx(2 - rho, rel=1e-14)


def test_toda_reduction_matches_the_force_to_second_order():
    # A (e^{b y} - 1) with A b = F'(d), A b^2 = F''(d): the Toda of the chain at any jump
    # equals toda_lattice_edges with those constants
    p, d = 2.5, 0.7
    data = riemann_data(p, d, 0.2, 0.0)
    b = (p - 1) / d
    A = p * d ** (p - 1) / b
    assert A * b * b == pytest.approx(p * (p - 1) * d ** (p - 2), rel=1e-14)
    direct = toda_lattice_edges(A, b, 0.2, 0.0)
    assert predict("toda", data).leading == pytest.approx(direct.leading, rel=1e-14)


def test_the_validity_flags_follow_the_stated_ranges():
    strong = _dsw(1.5, 30.0)  # c_-/c_+ = 31^(1/4) > 2
    assert not predict("fit_chain", strong).valid
    assert "pi" in predict("fit_chain", strong).reason
    vac = riemann_data(1.5, 0.0, 1.0, 0.0)
    for name in ("kdv", "toda", "fit_chain"):
        got = predict(name, vac)
        assert not got.valid and math.isnan(got.leading)
    assert set(predict_all(riemann_data(1.5, 1.0, 0.0, 0.5))) == {"fan"}


def test_shock_speeds_are_rankine_hugoniot():
    data = riemann_data(1.5, 0.5, 0.5, 0.0)
    f = lambda y: (0.5 + y) ** 1.5  # noqa: E731
    assert predict("psystem_shock", data).leading == pytest.approx(
        math.sqrt((f(0.5) - f(0)) / 0.5), rel=1e-14)
    g = lambda y: 2 * math.sqrt(1.5) / 2.5 * (0.5 + y) ** 1.25  # noqa: E731
    assert predict("burgers_shock", data).trailing == pytest.approx(
        (g(0.5) - g(0)) / 0.5, rel=1e-14)


@pytest.mark.parametrize("p, left, right", [(1.5, 0.0, 0.4), (0.5, 0.4, 0.0)])
def test_fan_profile_is_self_similar_c_of_y(p, left, right):
    data = riemann_data(p, 0.3, left, right)
    assert data.wave == "fan"
    xi = np.linspace(data.c_left, data.c_right, 50)[1:-1]
    y = fan_profile(data, xi)
    np.testing.assert_allclose(sound_speed(p, 0.3, y), xi, rtol=1e-13)
    assert fan_profile(data, [data.c_left - 1])[0] == left
    assert fan_profile(data, [data.c_right + 1])[0] == right


def test_registry_names_models_and_validity():
    for name, pr in PREDICTIONS.items():
        assert pr.name == name and pr.model and pr.validity
        assert set(pr.waves) <= {"dsw", "fan"}


@pytest.mark.parametrize("args, match", [
    ((1.0, 0.1, 0.1, 0.0), "`p`"),
    ((1.5, -0.1, 0.1, 0.0), "`delta0`"),
    ((1.5, 0.1, -0.2, 0.0), "`left`"),
    ((1.5, 0.1, 0.1, 0.1), "`left` and `right`"),
    ((0.5, 0.0, 0.1, 0.0), "`right`"),
])
def test_riemann_data_refuses_bad_input(args, match):
    with pytest.raises(ValueError, match=match):
        riemann_data(*args)


def test_predict_refuses_unknown_names_and_data():
    data = riemann_data(1.5, 0.1, 0.1, 0.0)
    with pytest.raises(ValueError, match="`name`"):
        predict("whitham", data)
    with pytest.raises(TypeError, match="`data`"):
        predict("kdv", (1.5, 0.1, 0.1, 0.0))
    with pytest.raises(ValueError, match="`left`"):
        toda_lattice_edges(1.0, 1.0, 0.0, 0.1)
