r"""A branch-free, vectorizable power kernel ``x ** p`` for ``x >= 0`` and any real ``p``.

Physics-free: this module imports only numba, llvmlite, numpy and math, so that it can be
kept as two byte-identical copies, ``lattice/_power.py`` and ``continuum/_power.py``
(the two packages never import each other; a test compares the files byte for byte).
The constants are generated, and both copies checked, by
``lattice/_power_coefficients.py``; ``docs/kernels.md`` states the method and the bound.

Method: :math:`x^p = \exp(p \log x)`, without tables, in double-double arithmetic where
an error would be multiplied by ``|p|`` (``docs/kernels.md`` has the derivation):

1. :func:`log_reduce`: ``x = 2^k m`` read off the bits (subnormal ``x`` scaled by
   :math:`2^{52}` first), ``m`` in :math:`[\sqrt{1/2}, \sqrt 2)`, ``f = m - 1`` exact;
   :math:`s = f / (2 + f)` as a double-double ``s_hi + s_lo`` (one division),
   :math:`|s| < 0.1716`.
2. :func:`log_finish`: :math:`\log m = 2\,\mathrm{atanh}(s)`, the series through
   :math:`s^{21}` with its cubic term in double-double; ``y = p log x`` as
   ``y_hi + y_lo``.  :func:`log_times` is the two steps together.
3. :func:`exp_dd`: :math:`e^y = 2^e\, 2^{j/4} e^r`, ``4 e + j = rint(4 y / ln 2)``,
   :math:`|r| \le \ln 2 / 8`; :math:`2^{j/4}` chosen by selects (``t_hi + t_lo``),
   :math:`e^r - 1` by its Taylor polynomial of degree 10; :math:`2^e` as two exact
   factors so that results that over- or underflow (to subnormals) are rounded once.

No branch in the arithmetic and no table: the special cases (``x`` in {0, inf, NaN},
``x < 0``, ``p`` in {0, +-inf, NaN}, results beyond the double range) are chosen by
selects, so that LLVM vectorizes loops over the kernel into plain vector arithmetic on
every SIMD level (``fastmath`` stays off: the double-double steps rely on the order of
the operations).  Measured largest error over ``x`` in [1e-300, 1e300] and subnormal
``x``, ``p`` in (0, 50]: see ``docs/kernels.md`` (``BOUND_ULP`` below is what the tests
hold it to).
"""

from __future__ import annotations

import numba as nb
import numpy as np
from llvmlite import ir
from numba.core import types
from numba.extending import intrinsic

__all__ = ["BOUND_ULP", "P_GENERAL", "P_HALF", "P_INTEGER", "clipped_general_into",
           "clipped_power", "clipped_power_into", "exp_dd", "exponent_mode", "ipow",
           "log_finish", "log_reduce", "log_times", "power", "power_array", "power_into",
           "power_signed", "signed_power_into"]

#: The error bound the tests hold :func:`power` to, in units in the last place of the
#: correctly rounded result (normal results; subnormal results: this many ulps of the
#: smallest normal).
BOUND_ULP = 2.0

# BEGIN GENERATED COEFFICIENTS (lattice/_power_coefficients.py)
_ATANH_C3_HI = 0.6666666666666666
_ATANH_C3_LO = 3.700743415417188e-17
_ATANH = (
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
_EXPM1 = (
    0.5,
    0.16666666666666666,
    0.041666666666666664,
    0.008333333333333333,
    0.001388888888888889,
    0.0001984126984126984,
    2.48015873015873e-05,
    2.7557319223985893e-06,
    2.755731922398589e-07,
)
_LN2_HI = 0.6931471805598903
_LN2_LO = 5.497923018708371e-14
_LN2_4_HI = 0.17328679514002943
_LN2_4_LO = -4.309861131403709e-14
_INV_LN2_4 = 5.7707801635558535
_EXP2_HI = (
    1.0,
    1.189207115002721,
    1.4142135623730951,
    1.681792830507429,
)
_EXP2_LO = (
    0.0,
    3.982015231465646e-17,
    -9.667293313452913e-17,
    8.199010020581497e-17,
)
_LOG_OFF = 0x3fe6a09e667f3bcc
# END GENERATED COEFFICIENTS

_A5, _A7, _A9, _A11, _A13, _A15, _A17, _A19, _A21 = _ATANH
_E2, _E3, _E4, _E5, _E6, _E7, _E8, _E9, _E10 = _EXPM1
_T0, _T1, _T2, _T3 = _EXP2_HI
_U0, _U1, _U2, _U3 = _EXP2_LO
_SHIFT = 6755399441055744.0  # 1.5 * 2**52: adding it rounds to an integer
_SHIFT_BITS = 0x4338000000000000  # bits of _SHIFT: bits(_SHIFT + n) = _SHIFT_BITS + n
_TINY = 2.2250738585072014e-308  # smallest normal double
_TWO52 = 4503599627370496.0
_Y_CLAMP = 1400.0  # |p log x| beyond this over/underflows; keeps 2**e in two factors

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


#: The LLVM function attribute of every loop function the kernel is compiled into:
#: vectors as wide as the CPU has.  LLVM prefers 256 bits on AVX-512 CPUs by default;
#: the kernel's loops measured 1.4 to 1.5 times faster 8 wide (``docs/kernels.md``).
#: Callers keep the tuned loops in functions of their own (:func:`clipped_general_into`,
#: :func:`signed_power_into`), so that the attribute reaches nothing else.
_TUNING = '"prefer-vector-width"="512"'


@intrinsic
def _tune(typingctx):
    """Mark the function being compiled with :data:`_TUNING` (no code).  A plain LLVM
    function attribute: on CPUs without 512-bit vectors it has no effect."""
    sig = types.none()

    def codegen(context, builder, signature, args):
        attrs = builder.function.attributes
        set.add(attrs, _TUNING)  # a string attribute
        attrs.add("noinline")  # inlined into an untuned caller, the attribute is lost
        return context.get_dummy_value()

    return sig, codegen


@_jit
def log_reduce(x):
    """``x = 2^k m`` and ``s = (m - 1) / (m + 1)`` for float ``x >= 0``: returns
    ``(s_hi, s_lo, k)``, ``s_hi + s_lo`` within ``16 u^2 |s|`` of ``s`` (``u = 2^-53``).
    Meaningless for ``x`` in {0, inf, NaN} or ``x < 0``; :func:`log_finish` maps them."""
    sub = x < _TINY
    bits = _bits(x * _TWO52 if sub else x)
    ki = (bits - _LOG_OFF) >> 52
    m = _float(bits - (ki << 52))  # bits(m) in [OFF, OFF + 2**52): m in [0.7071, 1.4142)
    k = _float((ki - (52 if sub else 0)) + _SHIFT_BITS) - _SHIFT  # int to float, exact
    f = m - 1.0  # exact (Sterbenz)
    d = m + 1.0
    d_lo = f - (d - 2.0)  # d + d_lo = m + 1 exactly: d - 2 is exact (Sterbenz)
    inv = 1.0 / d
    s_hi = f * inv
    # s - s_hi = (f - s_hi (d + d_lo)) / (d + d_lo); f - s_hi d is below 2 u |f| (s_hi's
    # two roundings), so the fma that forms it rounds it by at most 2 u^2 |f|
    s_lo = (_fma(-s_hi, d, f) - s_hi * d_lo) * inv
    return s_hi, s_lo, k


@_jit
def log_finish(x, s_hi, s_lo, k, p):
    """``p log x`` as a double-double ``(y_hi, y_lo)`` from :func:`log_reduce`'s
    ``(s_hi, s_lo, k)`` of ``x``; the special values are mapped so that :func:`exp_dd`
    of the pair is ``np.power(x, p)``'s (``y = 0``: 1; ``-inf``: 0; ``inf``: inf; NaN)."""
    # log m = 2 atanh(s) = 2 s + 2/3 s^3 + s^5 (A5 + A7 s^2 + ... + A21 s^16) + O(s^23)
    z = s_hi * s_hi
    ez = _fma(s_hi, s_hi, -z)  # s_hi^2 = z + ez exactly
    t = s_hi * z
    et = _fma(s_hi, z, -t)  # s_hi z = t + et exactly: s_hi^3 = t + et + s_hi ez
    c3 = _ATANH_C3_HI * t
    e3 = _fma(_ATANH_C3_HI, t, -c3)  # 2/3 s_hi^3 = c3 + e3 + (the small terms below)
    z2 = z * z
    z4 = z2 * z2
    q = _fma(_fma(_fma(_A21, z, _A19), z2, _fma(_A17, z, _A15)), z4,
             _fma(_fma(_A13, z, _A11), z2, _fma(_A9, z, _A7)))
    q = _fma(q, z, _A5)
    small = _fma(_ATANH_C3_HI, et + s_hi * ez, _fma(_ATANH_C3_LO, t, e3))
    small = small + _fma(2.0 * s_lo, z, 2.0 * s_lo)  # 2 s_lo d/ds atanh(s), to O(z^2)
    lo = c3 + _fma(t * z, q, small)
    # log x = k ln2_hi + 2 s_hi + (lo + k ln2_lo); k ln2_hi is exact (42-bit ln2_hi)
    t_hi = k * _LN2_HI
    two_s = 2.0 * s_hi
    h = t_hi + two_s  # fast two-sum, exact: t_hi = 0 or |t_hi| >= ln 2 > |2 s|
    e1 = (t_hi - h) + two_s
    lo = _fma(k, _LN2_LO, lo + e1)
    l_hi = h + lo  # |lo| << |h| (or h = 0, lo = 0): a fast two-sum, exact
    l_lo = lo - (l_hi - h)
    # y = p log x = y_hi + y_lo (exact product of p and l_hi by fma)
    y_hi = p * l_hi
    y_lo = _fma(p, l_lo, _fma(p, l_hi, -y_hi))
    # special values, by selects: exp_dd maps -inf, inf, 0, NaN to 0, inf, 1, NaN
    y_hi = (-p * np.inf) if x == 0.0 else y_hi
    y_hi = (p * np.inf) if x == np.inf else y_hi
    y_hi = np.nan if (x < 0.0 or x != x or p != p) else y_hi
    y_hi = 0.0 if (p == 0.0 or x == 1.0) else y_hi
    y_lo = 0.0 if (p == 0.0 or x == 0.0 or x == 1.0 or x == np.inf) else y_lo
    return y_hi, y_lo


@_jit
def log_times(x, p):
    """``p log x`` as a double-double ``(y_hi, y_lo)``, for float ``x >= 0`` and any
    float ``p`` (:func:`log_reduce`, then :func:`log_finish`)."""
    s_hi, s_lo, k = log_reduce(x)
    return log_finish(x, s_hi, s_lo, k, p)


@_jit
def exp_dd(y_hi, y_lo):
    """``exp(y_hi + y_lo)`` for ``|y_lo| <= ulp(y_hi)``, results that over- or underflow
    rounded once (to inf, 0 or a subnormal); NaN gives NaN."""
    big = y_hi > _Y_CLAMP or y_hi < -_Y_CLAMP  # False for NaN: NaN stays NaN
    y_lo = 0.0 if big else y_lo
    y_hi = (_Y_CLAMP if y_hi > 0.0 else -_Y_CLAMP) if big else y_hi
    # exp(y) = 2**e 2**(j/4) exp(r): n = 4 e + j = rint(y 4/ln2), |r| <= ln2/8
    kd = _fma(y_hi, _INV_LN2_4, _SHIFT)
    ni = _bits(kd) - _SHIFT_BITS
    nd = kd - _SHIFT
    r = (y_hi - nd * _LN2_4_HI) + _fma(-nd, _LN2_4_LO, y_lo)  # the first part exact
    r2 = r * r  # expm1(r) = r + r^2 (E2 + E3 r + ... + E10 r^8), Estrin's scheme
    r4 = r2 * r2
    e = _fma(_fma(_fma(_E10, r4, _fma(_E9, r, _E8)), r2, _fma(_E7, r, _E6)), r4,
             _fma(_fma(_E5, r, _E4), r2, _fma(_E3, r, _E2)))
    em = _fma(r2, e, r)
    odd = (ni & 1) != 0  # 2**(j/4) by selects (j = n mod 4; NaN: any j, NaN times it)
    up = (ni & 2) != 0
    t_hi = (_T3 if odd else _T2) if up else (_T1 if odd else _T0)
    t_lo = (_U3 if odd else _U2) if up else (_U1 if odd else _U0)
    er = t_hi + _fma(t_hi, em, t_lo)
    ei = ni >> 2
    e1 = ei >> 1
    return (er * _float((e1 + 1023) << 52)) * _float((ei - e1 + 1023) << 52)


@_jit
def power(x, p):
    """``x ** p`` for float ``x >= 0`` and any float ``p``, branch-free.

    Special values follow ``np.power``: ``p = 0`` gives 1 (also for NaN ``x``), ``x = 1``
    gives 1 (also for NaN ``p``), ``0 ** p`` is 0, 1, inf for ``p`` >, =, < 0,
    ``inf ** p`` likewise inf, 1, 0; NaN in gives NaN; ``x < 0`` gives NaN (the kernel is
    for bases clipped at zero; numpy's integer-``p`` sign rule is not reproduced).
    """
    y_hi, y_lo = log_times(x, p)
    return exp_dd(y_hi, y_lo)


@_jit
def power_signed(x, p):
    """``x ** p`` for any float ``x`` with numpy's rule for ``x < 0``: an integer ``p``
    keeps the sign of ``x ** p`` (odd ``p``: negative), any other ``p`` gives NaN."""
    r = power(abs(x), p)
    whole = p == np.floor(p)
    odd = whole and 0.5 * p != np.floor(0.5 * p)
    neg = (-r if odd else r) if whole else np.nan
    return neg if x < 0.0 else r


#: Elements per block of the three-pass loops: the intermediate values wait in buffers of
#: this size (L1-resident) between the passes.
_BLOCK = 256


@nb.njit(cache=True, fastmath=False, error_model="numpy")
def clipped_general_into(y, shift, p, scale, clip, keep_nan, out):
    """``out[i] = scale * power([shift + y[i]]_+, p)`` over 1-D float arrays (``clip``
    false: ``power(shift + y[i], p)``, so NaN for a negative base).

    In blocks of :data:`_BLOCK`, three vectorized passes: :func:`log_reduce` (the base
    into ``out``, ``s_hi, s_lo, k`` into buffers), :func:`log_finish` (``y_hi`` into
    ``out``, ``y_lo`` into a buffer), then :func:`exp_dd`.  Three short loops keep more
    elements in flight than one long one: the kernel's dependency chain is longer than
    the CPU's scheduler can overlap (measured in ``docs/kernels.md``).  ``keep_nan``: a
    NaN base gives NaN (else it is clipped to 0 like a negative one, the chain's rule).
    """
    _tune()
    buf = np.empty((3, _BLOCK))
    b1 = buf[0]
    b2 = buf[1]
    b3 = buf[2]
    n = y.size
    for b in range(0, n, _BLOCK):
        yb = y[b:b + _BLOCK]
        ob = out[b:b + _BLOCK]
        for j in range(yb.size):
            x = shift + yb[j]
            x = x if (not clip or x > 0.0 or (keep_nan and x != x)) else 0.0
            ob[j] = x
            b1[j], b2[j], b3[j] = log_reduce(x)
        for j in range(yb.size):
            ob[j], b1[j] = log_finish(ob[j], b1[j], b2[j], b3[j], p)
        for j in range(yb.size):
            ob[j] = scale * exp_dd(ob[j], b1[j])


@nb.njit(cache=True, fastmath=False, error_model="numpy")
def signed_power_into(y, shift, p, out):
    """``out[i] = power_signed(shift + y[i], p)`` over 1-D float arrays."""
    _tune()
    for i in range(y.size):
        out[i] = power_signed(shift + y[i], p)


@nb.njit(cache=True, fastmath=False, error_model="numpy")
def power_into(x, p, out):
    """``out[i] = power(x[i], p)`` over 1-D float arrays (the blocked three passes)."""
    clipped_general_into(x, 0.0, p, 1.0, False, True, out)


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
        clipped_general_into(y, shift, p, scale, True, True, out)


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
