"""The power kernel (``lattice/_power.py``, copied to ``continuum/_power.py``): its error
bound against an extended-precision reference, its special values against ``np.power``,
the two copies and the generated coefficients."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from lattice import _power as P
from lattice._power_coefficients import coefficients, render, sync, truncation_bounds

ROOT = Path(__file__).resolve().parents[2]
TINY = np.finfo(float).tiny


def _reference(x: np.ndarray, p: float) -> np.ndarray:
    """``x ** p`` in x87 extended precision (64-bit mantissa: 1/2048 ulp of a double)."""
    if np.finfo(np.longdouble).nmant < 63:
        pytest.skip("the reference needs an 80-bit long double (x86)")
    with np.errstate(over="ignore", under="ignore"):
        return np.power(x.astype(np.longdouble), np.longdouble(p))


def _ulp_error(x: np.ndarray, p: float) -> float:
    """Largest error of the kernel in ulps of the correctly rounded result (results that
    round to 0 or overflow must be exactly 0 or inf)."""
    got = P.power_array(x, p)
    ref = _reference(x, p)
    with np.errstate(over="ignore", under="ignore"):
        rounded = ref.astype(float)
    edge = (rounded == 0.0) | np.isinf(rounded)
    assert np.all(got[edge] == rounded[edge]) or np.all(
        np.abs(got[edge] - rounded[edge]) <= 5e-324), "over/underflow differs"
    ok = ~edge
    err = np.abs(got[ok].astype(np.longdouble) - ref[ok]) / np.spacing(np.abs(rounded[ok]))
    return float(err.max(initial=0.0))


_RNG = np.random.default_rng(20261217)
_EXPONENTS = sorted({*np.exp(_RNG.uniform(np.log(1e-6), np.log(50.0), 48)).tolist(),
                     0.3, 0.7, 0.9, 1.37, 2.5, 1.5 + 1e-12, 7.0 / 3.0, 49.999, 50.0})


@pytest.mark.parametrize("p", _EXPONENTS, ids=lambda p: f"p{p:.4g}")
def test_power_error_bound_over_the_full_range(p):
    """x in [1e-300, 1e300] (log-uniform), the subnormals, and dense near 1 and in the
    chain's strain range [0.01, 0.02]: at most BOUND_ULP ulps."""
    x = np.concatenate([
        10.0 ** _RNG.uniform(-300, 300, 4000),
        10.0 ** _RNG.uniform(np.log10(5e-324), np.log10(TINY), 400),
        [5e-324, 1e-323, TINY, np.nextafter(TINY, 0), 1e-300, 1e300, np.finfo(float).max],
        _RNG.uniform(0.01, 0.02, 1000),
        1.0 + _RNG.uniform(-1e-6, 1e-6, 300),
        np.nextafter(1.0, [0.0, 2.0]),
    ])
    assert _ulp_error(x, p) <= P.BOUND_ULP


def _reduction_points() -> np.ndarray:
    """Both ends and the middle of the log's reduction interval of ``m`` (where ``|s|``
    is largest and smallest), next to ``m = 1``, in every binade from the subnormals to
    the largest doubles (``x = 2^k m``)."""
    off = P._LOG_OFF
    top = off + (1 << 52) - 1
    one = np.float64(1.0).view(np.int64)
    bits = np.array([off, off + 1, top - 1, top, one - 1, one + 1, one - 3, one + 3,
                     (off + top) // 2], dtype=np.int64)
    m = bits.view(np.float64)
    k = np.arange(-1074, 1024)
    x = np.ldexp(m[None, :], k[:, None]).ravel()
    return x[(x > 0) & np.isfinite(x)]


@pytest.mark.parametrize("p", [0.7, 1.37, 13.7, 50.0])
def test_power_error_bound_at_the_ends_of_the_log_reduction(p):
    x = _reduction_points()
    m_bits = x[x >= TINY].view(np.int64)
    z = (m_bits - P._LOG_OFF) & ((1 << 52) - 1)  # bits of m above OFF
    assert z.min() == 0 and z.max() == (1 << 52) - 1  # both ends, in every binade
    assert _ulp_error(x, p) <= P.BOUND_ULP


@pytest.mark.parametrize("p", [0.7, 1.37, 13.7])
def test_power_error_bound_on_every_exp_reduction_entry(p):
    """y = p log x at every 2**(j/4) the exp step selects, near both ends of its
    interval, over results from 2**-1000 to 2**1000 (x finite; the entry: the
    reference's rint(4 y / ln 2) mod 4)."""
    n_tab = len(P._EXP2_HI)
    e_max = int(min(1000, 700 * p / np.log(2.0)))  # x = exp(y / p) stays finite
    j = np.arange(-e_max * n_tab, e_max * n_tab, 7)  # 7 is prime to 4: every residue
    y = np.concatenate([j + d for d in (-0.499, 0.0, 0.499)]) * np.log(2.0) / n_tab
    x = np.exp(y / p)
    with np.errstate(divide="ignore"):
        y_ref = p * np.log(x.astype(np.longdouble))
    hit = np.rint(y_ref * n_tab / np.log(np.longdouble(2.0))).astype(np.int64) % n_tab
    assert np.unique(hit).size == n_tab
    assert _ulp_error(x, p) <= P.BOUND_ULP


def test_power_bound_is_tight_where_it_is_stated():
    """The measured error is near the stated bound's scale (a kernel far more accurate
    than the bound would make the bound a loose statement: keep BOUND_ULP honest)."""
    x = 10.0 ** _RNG.uniform(-300, 300, 20000)
    worst = max(_ulp_error(x, p) for p in (0.7, 1.37, 13.7))
    assert 0.5 < worst <= P.BOUND_ULP


_SPECIAL_X = [0.0, 5e-324, TINY, 0.5, 1.0, 2.0, 1e300, np.inf, np.nan]
_SPECIAL_P = [0.0, 1e-300, 0.5, 1.37, 50.0, 1e300, np.inf, -1.37, -np.inf, np.nan]


@pytest.mark.parametrize("p", _SPECIAL_P)
def test_power_special_values_as_np_power(p):
    x = np.array(_SPECIAL_X)
    with np.errstate(all="ignore"):
        expected = np.power(x, p)
    got = P.power_array(x, p)
    np.testing.assert_array_equal(np.isnan(got), np.isnan(expected))
    np.testing.assert_array_equal(np.isinf(got), np.isinf(expected))
    np.testing.assert_array_equal(got == 0.0, expected == 0.0)
    finite = np.isfinite(expected) & (expected != 0.0)
    np.testing.assert_allclose(got[finite], expected[finite],
                               rtol=(P.BOUND_ULP + 1) * np.finfo(float).eps)


def test_power_of_zero_under_the_clip_is_zero():
    """The chain's open contacts: [d0 + y]_+ = 0 gives the force 0 for every p > 0."""
    for p in (1e-9, 0.3, 1.37, 50.0):
        assert P.power_array(0.0, p) == 0.0
        assert P.clipped_power(np.array([-1.0, -1e-300, 0.0]), 0.0, p).tolist() == [0.0] * 3


def test_power_of_a_negative_base_is_nan_and_signed_power_follows_numpy():
    assert np.isnan(P.power_array(-2.0, 1.37))
    x = np.array([-2.0, -0.5, 0.0, 3.0])
    for p in (17.0, 18.0, 1.37):
        with np.errstate(invalid="ignore"):
            expected = np.power(x, p)
        got = np.array([P.power_signed(v, p) for v in x])
        np.testing.assert_allclose(got, expected, rtol=(P.BOUND_ULP + 1) * 2.3e-16)


@pytest.mark.parametrize("p", [1.0, 2.0, 3.0, 1.5, 2.5, 16.0, 16.5, 1.37, 17.0])
def test_clipped_power_modes_agree_with_np_power(p):
    y = np.concatenate([_RNG.uniform(-0.05, 0.05, 1000), [np.nan]])
    with np.errstate(invalid="ignore"):
        expected = -0.3 * np.power(np.maximum(0.01 + y, 0.0), p)
    got = P.clipped_power(y.reshape(1, -1), 0.01, p, -0.3)
    assert got.shape == (1, y.size)
    # k sequential products round k - 1 times (half an ulp each), the kernel BOUND_ULP;
    # plus the scale's and np.power's own rounding
    mode, k = P.exponent_mode(p)
    ulps = P.BOUND_ULP if mode == P.P_GENERAL else 0.5 * k + 0.5
    np.testing.assert_allclose(got[0], expected, rtol=(ulps + 1.5) * 2.3e-16)
    assert np.isnan(got[0, -1])


def test_clipped_power_refuses_an_out_it_cannot_fill():
    with pytest.raises(ValueError, match="`out` must be a C-contiguous float64"):
        P.clipped_power(np.ones((2, 4)), 0.0, 1.37, out=np.empty((4, 2)).T)


def test_clipped_power_of_a_number_is_a_numpy_scalar():
    v = P.clipped_power(0.25, 0.0, 1.37)
    assert isinstance(v, float) and np.ndim(v) == 0


def test_the_two_copies_of_the_kernel_are_byte_identical():
    a = (ROOT / "lattice" / "_power.py").read_bytes()
    b = (ROOT / "continuum" / "_power.py").read_bytes()
    assert a == b


def test_the_generated_coefficients_are_current_in_both_copies():
    sync(ROOT)  # raises if either block is stale or the copies differ
    text = (ROOT / "lattice" / "_power.py").read_text()
    assert render() in text
    c = coefficients()
    assert c["_LN2_HI"] + c["_LN2_LO"] == pytest.approx(np.log(2.0), rel=1e-16)
    # k * LN2_HI exact for |k| <= 1075 < 2**11, n * LN2_4_HI for |n| < 2**13: both are
    # multiples of 2**-42 (LN2_HI has 42 significant bits, LN2_4_HI, below 1/4, 40)
    assert (Fraction(c["_LN2_HI"]) * 2**42).denominator == 1
    assert c["_LN2_4_HI"] + c["_LN2_4_LO"] == pytest.approx(np.log(2.0) / 4, rel=1e-16)
    assert (Fraction(c["_LN2_4_HI"]) * 2**42).denominator == 1


def test_sync_detects_a_stale_copy(tmp_path):
    for rel in ("lattice/_power.py", "continuum/_power.py"):
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text((ROOT / rel).read_text())
    other = tmp_path / "continuum/_power.py"
    text = other.read_text()
    assert "    0.4,\n" in text  # the coefficient 2/5 of atanh (another double next)
    other.write_text(text.replace("    0.4,\n", "    0.4000000000000001,\n"))
    with pytest.raises(ValueError, match="stale"):
        sync(tmp_path)
    sync(tmp_path, write=True)
    assert other.read_bytes() == (tmp_path / "lattice/_power.py").read_bytes()
    sync(tmp_path)


def test_truncation_bounds_are_below_the_kernel_bound():
    """The series truncations cost a small fraction of an ulp: log m's absolute error
    times the largest p (50) and exp's relative error, both against 2**-53."""
    b = truncation_bounds()
    assert 50 * b["log_m_absolute"] < 0.1 * 2.0**-53
    assert b["exp_r_relative"] < 0.1 * 2.0**-53


def test_the_log_reduction_is_a_double_double_quotient():
    """``s_hi + s_lo`` is ``(m - 1) / (m + 1)`` within ``16 u^2 |s|`` (the bound the error
    budget uses), at the interval's ends, next to 1 and at random ``m``, exactly in
    rationals; and ``x = 2^k m`` is read off exactly."""
    import numba as nb

    @nb.njit
    def reduce_all(x, s_hi, s_lo, k):
        for i in range(x.size):
            s_hi[i], s_lo[i], k[i] = P.log_reduce(x[i])

    off, top = P._LOG_OFF, P._LOG_OFF + (1 << 52) - 1
    one = np.float64(1.0).view(np.int64)
    bits = np.concatenate([[off, off + 1, top - 1, top, one - 1, one + 1],
                           _RNG.integers(off, top, 2000)]).astype(np.int64)
    m = bits.view(np.float64)
    x = np.concatenate([m, np.ldexp(m[:50], -1060), np.ldexp(m[:50], 1000)])
    s_hi, s_lo, k = (np.empty(x.size) for _ in range(3))
    reduce_all(x, s_hi, s_lo, k)
    u = Fraction(1, 2**53)
    for i in range(x.size):
        mi = Fraction(x[i]) / Fraction(2) ** int(k[i])
        if i < m.size:  # the first block is m itself: k = 0
            assert mi == Fraction(m[i])
        assert Fraction(m[0]) <= mi < 2 * Fraction(m[0])
        s = (mi - 1) / (mi + 1)
        assert abs(Fraction(s_hi[i]) + Fraction(s_lo[i]) - s) <= 16 * u * u * abs(s)
