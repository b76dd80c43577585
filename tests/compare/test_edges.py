"""Edge measurement on synthetic trains with known edges, and on a fan given exactly."""

import math

import numpy as np
import pytest
from scipy.special import ellipe, ellipk

from compare.edges import (
    fit_asymptote,
    fit_edge,
    measure_dsw,
    measure_fan,
    measure_front,
    soliton_peak,
)
from continuum.whitham import fan_profile, riemann_data


def _train(envelope, s_minus, s_plus, jump, k, times, n, sign=1.0, right=0.0):
    """A modulated train: mean ``jump`` behind, envelope ``jump * envelope(u)`` for
    ``u = (xi - s_-) / (s_+ - s_-)`` in [0, 1], carrier ``cos(k (n - s_+ t))`` (a maximum
    exactly at the leading edge ``s_+ t``), 0 ahead; ``sign`` flips the polarity."""
    out = np.zeros((times.size, n.size))
    for i, t in enumerate(times):
        xi = n / max(t, 1e-300)
        u = (xi - s_minus) / (s_plus - s_minus)
        z = np.where(u < 0, jump, 0.0)
        inside = (u >= 0) & (n <= s_plus * t + math.pi / (2 * k))
        z = np.where(inside, jump + jump * envelope(np.clip(u, 0, 1))
                     * np.cos(k * (n - s_plus * t)), z)
        out[i] = right + sign * z
    return out


def test_linear_envelope_gives_both_edges_wavenumber_and_amplitude():
    times = np.linspace(0, 2000, 21)
    n = np.arange(0, 3000, 1.0)
    s_m, s_p, k = 0.8, 1.1, 0.7
    strain = _train(lambda u: u, s_m, s_p, 0.05, k, times, n)
    m = measure_dsw(times, n, strain, 0.05, 0.0)
    assert m.leading.value == pytest.approx(s_p, rel=1e-4)
    # the line through the band's oscillations extrapolates to s_- (sampling: 1 site
    # in 2000 t)
    assert m.trailing.value == pytest.approx(s_m, abs=2e-3)
    assert m.lead_amplitude == pytest.approx(2 * 0.05, rel=1e-3)
    assert m.trailing_wavenumber == pytest.approx(k, rel=0.03)
    assert m.plateau == pytest.approx(0.05, rel=1e-12)
    assert m.leading.spread < 1e-3 and m.trailing.spread < 5e-3


def test_kdv_modulated_envelope_misses_the_trailing_edge_by_the_stated_bias():
    # KdV's exact modulation: half-height m at xi = V(m) (u_t + 6 u u_x + u_xxx = 0,
    # jump 1): the band (0.1, 0.3) extrapolates 0.17 % of the width short of s_-.
    mm = np.linspace(1e-6, 1 - 1e-9, 4000)
    V = 2 * (1 + mm) - 4 * mm * (1 - mm) * ellipk(mm) / (ellipe(mm) - (1 - mm) * ellipk(mm))
    u_of_m = (V + 6) / 10

    def envelope(u):
        return np.interp(u, u_of_m, mm)

    times = np.linspace(0, 4000, 21)
    n = np.arange(0, 6000, 1.0)
    s_m, s_p = 0.7, 1.2
    strain = _train(envelope, s_m, s_p, 0.02, 0.9, times, n)
    m = measure_dsw(times, n, strain, 0.02, 0.0)
    bias = (m.trailing.value - s_m) / (s_p - s_m)
    assert abs(bias) < 5e-3


def test_polarity_is_handled_by_the_sign_of_the_jump():
    times = np.linspace(0, 1500, 16)
    n = np.arange(0, 2500, 1.0)
    strain = _train(lambda u: u, 0.6, 0.9, 0.1, 0.8, times, n, sign=-1.0, right=0.3)
    m = measure_dsw(times, n, strain, 0.2, 0.3)
    assert m.leading.value == pytest.approx(0.9, rel=1e-4)
    assert m.lead_amplitude == pytest.approx(-0.2, rel=1e-3)
    assert m.plateau == pytest.approx(0.2, rel=1e-12)


def test_a_front_without_oscillations_has_no_trailing_edge():
    times = np.linspace(0, 100, 11)
    n = np.arange(0, 300, 1.0)
    strain = np.array([0.5 * 0.1 * (1 - np.tanh(0.3 * (n - 1.0 * t - 20))) for t in times])
    m = measure_dsw(times, n, strain, 0.1, 0.0)
    assert math.isnan(m.leading.value) and math.isnan(m.trailing.value)


def test_measured_front_of_a_travelling_shock_profile():
    # a tanh shock of width 3 sites from 0.2 behind to 0.05 ahead at speed 1.1: its
    # half-jump crossing is its centre, exactly (linear interpolation of a profile odd
    # about the centre, sampled at 1 site: error below the curvature's 1e-2 site)
    times = np.linspace(0, 500, 21)
    n = np.arange(0, 800, 1.0)
    left, right, s = 0.2, 0.05, 1.1
    strain = np.array([right + (left - right) * 0.5 * (1 - np.tanh((n - 40 - s * t) / 3))
                       for t in times])
    f = measure_front(times, n, strain, left, right)
    assert f.value == pytest.approx(s, abs=1e-2 / 250)
    assert f.spread < 1e-4
    with pytest.raises(ValueError, match="`level`"):
        measure_front(times, n, strain, left, right, level=1.0)


def test_measured_fan_of_the_exact_fan():
    data = riemann_data(1.5, 0.5, 0.0, 0.5)
    times = np.linspace(0, 1000, 11)
    n = np.arange(0, 1500, 1.0)
    origin = 100.0
    strain = np.array([fan_profile(data, (n - origin) / max(t, 1e-9)) for t in times])
    m = measure_fan(times, n, strain, data, origin)
    # linear interpolation of a smooth profile over one site in ~130 sites of fan
    assert m.head.value == pytest.approx(m.head_exact, rel=1e-4)
    assert m.tail.value == pytest.approx(m.tail_exact, rel=1e-4)
    assert np.nanmax(m.l1[1:]) < 0.02


def test_fit_edge_slopes_and_windows():
    t = np.linspace(0, 10, 11)
    f = fit_edge(t, 3 + 2 * t)
    assert f.value == pytest.approx(2.0, rel=1e-12) and f.spread < 1e-12
    with pytest.raises(ValueError, match="`windows`"):
        fit_edge(t, t, windows=(1.5,))


@pytest.mark.parametrize("kwargs, exc, match", [
    ({"left": 0.1, "right": 0.1}, ValueError, "`left` and `right`"),
    ({"level": 3.0}, ValueError, "`level`"),
    ({"band": (0.3, 0.1)}, ValueError, "`band`"),
    ({"band": "ab"}, TypeError, "`band`"),
])
def test_measure_dsw_refuses_bad_input(kwargs, exc, match):
    args = {"left": 0.1, "right": 0.0, **kwargs}
    left, right = args.pop("left"), args.pop("right")
    with pytest.raises(exc, match=match):
        measure_dsw(np.arange(3.0), np.arange(10.0), np.zeros((3, 10)), left, right, **args)


# --- the lead amplitude and trailing wavenumber fitted to t -> inf ---

def _window_times(end=400.0, snapshots=41):
    """The atlas's snapshots; the fit uses those of [T/2, T]."""
    return np.linspace(0.0, end, snapshots)


def test_fit_asymptote_is_exact_on_the_model_and_refuses_bad_input():
    t = _window_times()
    for q in (1.0, 0.5, 2.0):
        y = 0.7 - 3.0 * np.where(t > 0, t, 1.0) ** (-q)
        f = fit_asymptote(t, y, exponent=q)
        assert f.asymptote == pytest.approx(0.7, abs=1e-12)
        assert f.stderr < 1e-12 and f.spread < 1e-12
        assert f.last == y[-1] and f.at_last == pytest.approx(y[-1], abs=1e-12)
    with pytest.raises(ValueError, match="`exponent`"):
        fit_asymptote(t, t, exponent=0.0)
    with pytest.raises(ValueError, match="`values`"):
        fit_asymptote(t, t[:-1])
    with pytest.raises(ValueError, match="`phase`"):
        fit_asymptote(t, t, phase=t[:-1])
    # too few points for the model: nan, not a made-up number
    assert math.isnan(fit_asymptote(t[-3:], t[-3:], windows=(0.99,)).asymptote)


@pytest.mark.parametrize("q", [1.0, 0.5])
def test_fit_asymptote_recovers_the_limit_within_its_standard_error(q):
    # a + c t^-q plus Gaussian noise, the atlas's window (21 snapshots on [T/2, T]):
    # (a_hat - a) / stderr follows Student's t with 19 degrees of freedom, so
    # |a_hat - a| <= 2 stderr in 94.0 % of the draws; over 400 draws the observed share
    # lies within 4 binomial standard deviations (1.2 %) of it
    t = _window_times()
    rng = np.random.default_rng(7)
    a, c, sigma = 0.9, -2.0, 1e-3
    clean = a + c * np.where(t > 0, t, 1.0) ** (-q)
    hits, errs = 0, []
    for _ in range(400):
        f = fit_asymptote(t, clean + sigma * rng.standard_normal(t.size), exponent=q)
        hits += abs(f.asymptote - a) <= 2 * f.stderr
        errs.append(f.stderr)
    assert 0.940 - 0.048 <= hits / 400 <= 0.940 + 0.048
    # the error scales with the noise: the same draw, ten times the noise, ten times
    # the standard error and the deviation (the fit is linear, the model exact)
    noise = rng.standard_normal(t.size)
    f1 = fit_asymptote(t, clean + sigma * noise, exponent=q)
    f10 = fit_asymptote(t, clean + 10 * sigma * noise, exponent=q)
    assert f10.stderr == pytest.approx(10 * f1.stderr, rel=1e-9)
    assert f10.asymptote - a == pytest.approx(10 * (f1.asymptote - a), rel=1e-9)
    # and the stated error is the extrapolation's: sigma sqrt([(X^T X)^-1]_00)
    tw = t[t >= 200.0]
    design = np.column_stack([np.ones_like(tw), tw ** (-q)])
    expected = sigma * math.sqrt(np.linalg.inv(design.T @ design)[0, 0])
    assert np.median(errs) == pytest.approx(expected, rel=0.1)


def _sech2(x, width):
    e = np.exp(-2 * np.abs(x) / width)
    return 4 * e / (1 + e) ** 2


def test_soliton_peak_is_exact_for_a_gaussian_and_bounded_on_sech2():
    n = np.arange(-20.0, 21.0)
    for phase in np.linspace(-0.5, 0.5, 11):
        z = 0.8 * np.exp(-0.5 * ((n - phase) / 1.3) ** 2)
        j = int(np.argmax(z))
        assert soliton_peak(z, j) == pytest.approx(0.8, rel=1e-12)
        # sech^2 of width 1.5 sites: the stated range -1.4 % ... 0
        z = _sech2(n - phase, 1.5)
        j = int(np.argmax(z))
        assert -0.0143 <= soliton_peak(z, j) - 1 <= 1e-12
    # a sample at or below the baseline: the parabola's vertex
    z = np.array([0.0, 1.0, 0.5])
    assert soliton_peak(z, 1) == pytest.approx(1.0 - 0.25 / (8 * -1.5))


def test_phase_terms_take_the_sampling_error_out_of_the_lead_amplitude():
    # a sech^2 lead of width 1.5 sites growing as A(t) = 1 - 30/t, moving 0.3 % of a
    # site a snapshot more than a whole number of sites: its phase between samples
    # drifts slowly over the window (an alias), so the Gaussian reading's phase error
    # (up to 1.4 %) looks like a trend. With the phase's cosines in the fit the
    # asymptote is within 5e-4 of 1; without them 10 times further off.
    times = _window_times()
    n = np.arange(0.0, 700.0)
    amp = 1.0 - 30.0 / np.maximum(times, 1.0)
    speed = 1.2 + 0.03 / (times[1] - times[0])
    strain = np.array([a * _sech2(n - 50 - speed * t, 1.5)
                       for a, t in zip(amp, times, strict=True)])
    m = measure_dsw(times, n, strain, 0.5, 0.0)
    fit = m.lead_amplitude_fit
    assert fit.harmonics == 2
    assert abs(fit.asymptote - 1.0) < 5e-4
    assert fit.at_last == pytest.approx(amp[-1], abs=5e-4)
    plain = fit_asymptote(times, m.lead_excursion)
    assert abs(plain.asymptote - 1.0) > 10 * abs(fit.asymptote - 1.0)
