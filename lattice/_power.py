r"""A branch-free, vectorizable power kernel ``x ** p`` for ``x >= 0`` and any real ``p``.

Physics-free: this module imports only numba, llvmlite, numpy and math, so that it can be
kept as two byte-identical copies, ``lattice/_power.py`` and ``continuum/_power.py``
(the two packages never import each other; a test compares the files byte for byte).
The coefficients are generated, and both copies checked, by
``lattice/_power_coefficients.py``; ``docs/kernels.md`` states the method and the bound.

Method: :math:`x^p = \exp(p \log x)` with both steps in double-double arithmetic.

1. ``x = 2^k m`` with ``m`` in :math:`[\sqrt{1/2}, \sqrt 2)`, read off the bits of ``x``
   (subnormal ``x`` scaled by :math:`2^{52}` first); :math:`\log x = k \ln 2 + \log m` with
   :math:`\log m = 2\,\mathrm{atanh}(s)`, :math:`s = (m - 1)/(m + 1)` carried as
   ``s_hi + s_lo``, :math:`|s| \le 3 - 2\sqrt2`; the odd series of ``atanh`` is cut after
   :math:`s^{21}` (truncation below :math:`2.3 \cdot 10^{-19}` absolute).
2. :math:`y = p \log x` as an exact product ``y_hi + y_lo`` (Dekker's two-product).
3. :math:`e^y = 2^j e^r`, ``j = rint(y / ln 2)``, :math:`|r| \le \ln 2 / 2` carried as
   ``r_hi + r_lo``; :math:`e^r` by its Taylor series through :math:`r^{13}` (truncation
   below :math:`6 \cdot 10^{-18}` relative); :math:`2^j` as two exact factors so that
   results that over- or underflow (to subnormals) are rounded once.

No branch in the arithmetic: the special cases (``x`` in {0, inf, NaN}, ``x < 0``,
``p`` in {0, +-inf, NaN}, results beyond the double range) are chosen by selects at the
end, so that LLVM vectorizes loops over :func:`power` (``fastmath`` stays off: the
double-double steps rely on the order of the operations).  Measured largest error over
``x`` in [1e-300, 1e300] and subnormal ``x``, ``p`` in (0, 50]: see ``docs/kernels.md``
(``BOUND_ULP`` below is what the tests hold it to).
"""

from __future__ import annotations

import numba as nb
import numpy as np
from llvmlite import ir
from numba.core import types
from numba.extending import intrinsic

__all__ = ["BOUND_ULP", "P_GENERAL", "P_HALF", "P_INTEGER", "clipped_power",
           "clipped_power_into", "exponent_mode", "ipow", "power", "power_array",
           "power_into", "power_signed"]

#: The error bound the tests hold :func:`power` to, in units in the last place of the
#: correctly rounded result (normal results; subnormal results: this many ulps of the
#: smallest normal).
BOUND_ULP = 2.0

# BEGIN GENERATED COEFFICIENTS (lattice/_power_coefficients.py)
_ATANH = (
    0.6666666666666666,
    0.4,
    0.2857142857142857,
    0.2222222222222222,
    0.18181818181818182,
    0.15384615384615385,
    0.13333333333333333,
    0.11764705882352941,
    0.10526315789473684,
    0.09523809523809523,
)
_EXP = (
    0.5,
    0.16666666666666666,
    0.041666666666666664,
    0.008333333333333333,
    0.001388888888888889,
    0.0001984126984126984,
    2.48015873015873e-05,
    2.7557319223985893e-06,
    2.755731922398589e-07,
    2.505210838544172e-08,
    2.08767569878681e-09,
    1.6059043836821613e-10,
)
_LN2_HI = 0.6931471803691238
_LN2_LO = 1.9082149292705877e-10
_INV_LN2 = 1.4426950408889634
# END GENERATED COEFFICIENTS

_A0, _A1, _A2, _A3, _A4, _A5, _A6, _A7, _A8, _A9 = _ATANH
_E0, _E1, _E2, _E3, _E4, _E5, _E6, _E7, _E8, _E9, _E10, _E11 = _EXP
_SHIFT = 6755399441055744.0  # 1.5 * 2**52: adding it rounds to an integer
_TINY = 2.2250738585072014e-308  # smallest normal double
_TWO52 = 4503599627370496.0
_SQRT_HALF_BITS = 0x3FE6A09E667F3BCD  # bits of sqrt(1/2)
_Y_CLAMP = 1400.0  # |p log x| beyond this over/underflows; keeps 2**j in two factors

_jit = nb.njit(cache=True, fastmath=False, error_model="numpy", inline="always")


@intrinsic
def _bits(typingctx, x):
    """The IEEE-754 bits of a float64 as an int64 (a bitcast, vectorizable)."""
    sig = types.int64(types.float64)

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))

    return sig, codegen


@intrinsic
def _float(typingctx, i):
    """The float64 whose bits are the int64 ``i`` (a bitcast)."""
    sig = types.float64(types.int64)

    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())

    return sig, codegen


@intrinsic
def _fma(typingctx, a, b, c):
    """``a * b + c`` rounded once (``llvm.fma``: one instruction where the CPU has FMA,
    else libm's ``fma``; either way the same correctly rounded result)."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        dbl = ir.DoubleType()
        fn = builder.module.declare_intrinsic("llvm.fma", [dbl], ir.FunctionType(dbl, [dbl] * 3))
        return builder.call(fn, args)

    return sig, codegen


@_jit
def power(x, p):
    """``x ** p`` for float ``x >= 0`` and any float ``p``, branch-free.

    Special values follow ``np.power``: ``p = 0`` gives 1 (also for NaN ``x``), ``x = 1``
    gives 1 (also for NaN ``p``), ``0 ** p`` is 0, 1, inf for ``p`` >, =, < 0,
    ``inf ** p`` likewise inf, 1, 0; NaN in gives NaN; ``x < 0`` gives NaN (the kernel is
    for bases clipped at zero; numpy's integer-``p`` sign rule is not reproduced).
    """
    # x = 2**k * m, m in [sqrt(1/2), sqrt(2)); subnormal x scaled into the normals first
    sub = x < _TINY
    xs = x * _TWO52 if sub else x
    bits = _bits(xs)
    ki = (bits - _SQRT_HALF_BITS) >> 52
    m = _float(bits - (ki << 52))
    k = float(ki) - (52.0 if sub else 0.0)
    # s = (m - 1) / (m + 1) = f / d as s_hi + s_lo; d = 2 + f as d_hi + d_lo (exact)
    f = m - 1.0
    d_hi = 2.0 + f
    d_lo = f - (d_hi - 2.0)
    inv = 1.0 / d_hi
    s_hi = f * inv
    s_lo = (_fma(-s_hi, d_hi, f) - s_hi * d_lo) * inv  # the fma residual is exact
    # log m = 2 atanh(s) = 2 s_hi + tail, tail = s^3 Q(s^2) + 2 s_lo (1 + s^2)
    z = s_hi * s_hi
    q = _fma(_A9, z, _A8)
    q = _fma(q, z, _A7)
    q = _fma(q, z, _A6)
    q = _fma(q, z, _A5)
    q = _fma(q, z, _A4)
    q = _fma(q, z, _A3)
    q = _fma(q, z, _A2)
    q = _fma(q, z, _A1)
    q = _fma(q, z, _A0)
    tail = _fma(s_hi * z, q, 2.0 * s_lo * (1.0 + z))
    # log x = k ln2_hi + 2 s_hi (exact sum: |k ln2_hi| >= |2 s_hi| or k = 0) + the rest
    a = k * _LN2_HI
    hi = a + 2.0 * s_hi
    lo = (2.0 * s_hi - (hi - a)) + _fma(k, _LN2_LO, tail)
    l_hi = hi + lo
    l_lo = lo - (l_hi - hi)
    # y = p log x = y_hi + y_lo (exact product of p and l_hi by fma)
    y_hi = p * l_hi
    y_lo = _fma(p, l_lo, _fma(p, l_hi, -y_hi))
    big = not (y_hi <= _Y_CLAMP and y_hi >= -_Y_CLAMP)
    y_hi = (_Y_CLAMP if y_hi > 0.0 else -_Y_CLAMP) if big else y_hi
    y_lo = 0.0 if big else y_lo
    # exp(y) = 2**j exp(r): j = rint(y_hi / ln2), r = r_hi + r_lo, |r| <= ln2 / 2
    j = (y_hi * _INV_LN2 + _SHIFT) - _SHIFT
    r0 = y_hi - j * _LN2_HI
    c = _fma(-j, _LN2_LO, y_lo)
    r_hi = r0 + c  # fast two-sum: |c| <= 4e-7, so where |r0| < |c| its error is ~1e-22
    r_lo = c - (r_hi - r0)
    e = _fma(_E11, r_hi, _E10)
    e = _fma(e, r_hi, _E9)
    e = _fma(e, r_hi, _E8)
    e = _fma(e, r_hi, _E7)
    e = _fma(e, r_hi, _E6)
    e = _fma(e, r_hi, _E5)
    e = _fma(e, r_hi, _E4)
    e = _fma(e, r_hi, _E3)
    e = _fma(e, r_hi, _E2)
    e = _fma(e, r_hi, _E1)
    e = _fma(e, r_hi, _E0)
    er = 1.0 + (r_hi + _fma(r_hi * r_hi, e, _fma(r_lo, r_hi, r_lo)))
    ji = np.int64(j)
    j1 = ji >> 1
    res = (er * _float((j1 + 1023) << 52)) * _float((ji - j1 + 1023) << 52)
    # special values, by selects
    res = (0.0 if p > 0.0 else (np.inf if p < 0.0 else 1.0)) if x == 0.0 else res
    res = (np.inf if p > 0.0 else (0.0 if p < 0.0 else 1.0)) if x == np.inf else res
    res = np.nan if (x < 0.0 or x != x or p != p) else res
    res = 1.0 if (p == 0.0 or x == 1.0) else res
    return res


@_jit
def power_signed(x, p):
    """``x ** p`` for any float ``x`` with numpy's rule for ``x < 0``: an integer ``p``
    keeps the sign of ``x ** p`` (odd ``p``: negative), any other ``p`` gives NaN."""
    r = power(abs(x), p)
    whole = p == np.floor(p)
    odd = whole and 0.5 * p != np.floor(0.5 * p)
    neg = (-r if odd else r) if whole else np.nan
    return neg if x < 0.0 else r


@nb.njit(cache=True, fastmath=False, error_model="numpy")
def power_into(x, p, out):
    """``out[i] = power(x[i], p)`` over 1-D float arrays (a vectorized loop)."""
    for i in range(x.size):
        out[i] = power(x[i], p)


def _contiguous(x) -> np.ndarray:
    """``x`` as a C-contiguous float array of its own shape (0-d kept 0-d)."""
    a = np.asarray(x, dtype=float)
    return a if a.flags.c_contiguous else a.copy()


def power_array(x, p) -> np.ndarray:
    """``power`` over an array of any shape (a new float array, same shape as ``x``)."""
    a = _contiguous(x)
    out = np.empty_like(a)
    power_into(a.reshape(-1), float(p), out.reshape(-1))
    return out[()] if out.ndim == 0 else out


# -- the special exponents: products and sqrt where they are exact and faster ----------
P_GENERAL, P_HALF, P_INTEGER = 0, 1, 2


def exponent_mode(p: float) -> tuple[int, int]:
    """``(mode, k)`` of an exponent: integer ``p = k`` (``k`` products), ``p = k + 1/2``
    (``k`` products and a ``sqrt``), both up to 16, else general (:func:`power`)."""
    if p == round(p) and 0 <= p <= 16:
        return P_INTEGER, int(round(p))
    if 2 * p == round(2 * p) and 0 < p <= 16.5:
        return P_HALF, int(p - 0.5)
    return P_GENERAL, 0


@_jit
def ipow(x, k):
    """``x ** k`` for an integer ``k >= 0`` by ``k`` products (1 for ``k = 0``)."""
    r = 1.0
    for _ in range(k):
        r *= x
    return r


@nb.njit(cache=True, fastmath=False, error_model="numpy")
def clipped_power_into(y, shift, p, mode, k, scale, out):
    """``out[i] = scale * [shift + y[i]]_+ ** p`` over 1-D arrays, one vectorized loop
    per exponent mode (``(mode, k) = exponent_mode(p)``); NaN stays NaN."""
    if mode == P_INTEGER:
        for i in range(y.size):
            x = shift + y[i]
            x = x if (x > 0.0 or x != x) else 0.0
            out[i] = scale * ipow(x, k)
    elif mode == P_HALF:
        for i in range(y.size):
            x = shift + y[i]
            x = x if (x > 0.0 or x != x) else 0.0
            out[i] = scale * (ipow(x, k) * np.sqrt(x))
    else:
        for i in range(y.size):
            x = shift + y[i]
            x = x if (x > 0.0 or x != x) else 0.0
            out[i] = scale * power(x, p)


def clipped_power(y, shift: float, p: float, scale: float = 1.0, out=None):
    """``scale * [shift + y]_+ ** p`` for an array (or number) ``y`` of any shape.

    Exponents ``p = k`` and ``p = k + 1/2`` (``k <= 16``) take products and a ``sqrt``,
    every other ``p`` the kernel :func:`power`.  Returns a new array (``out`` if given,
    C-contiguous, same shape), or a numpy scalar for a scalar ``y``.
    """
    a = _contiguous(y)
    if out is None:
        out = np.empty_like(a)
    elif out.shape != a.shape or out.dtype != np.float64 or not out.flags.c_contiguous:
        raise ValueError(f"`out` must be a C-contiguous float64 array of shape {a.shape}, "
                         f"got {out.dtype} {out.shape}")
    mode, k = exponent_mode(p)
    clipped_power_into(a.reshape(-1), float(shift), float(p), mode, k, float(scale),
                       out.reshape(-1))
    return out[()] if out.ndim == 0 else out
