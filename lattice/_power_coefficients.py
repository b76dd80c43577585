r"""Derive the constants of the power kernel (``_power.py``) and check its two copies.

The kernel computes :math:`x^p = \exp(p \log x)` without tables (``docs/kernels.md``
states the method and the bound).  Every constant it uses is derived here, in exact
rational arithmetic (``fractions``) or in 60-digit decimal arithmetic (``decimal``,
whose ``ln`` and ``exp`` are correctly rounded), then rounded to doubles:

* **log reduction**: ``x = 2^k m`` with the bits of ``m`` in ``[OFF, OFF + 2^52)``,
  ``OFF`` the bits of :math:`\sqrt{1/2}` rounded down, so ``m`` in
  :math:`[\sqrt{1/2}, \sqrt 2)`; ``f = m - 1`` (exact) and
  :math:`s = f / (2 + f) = \tanh(\log(m) / 2)`, :math:`|s| \le s_{max} = 3 - 2\sqrt 2
  = 0.1716`.
* **log series**: :math:`\log m = 2\,\mathrm{atanh}(s) = 2s + \sum_{n=1}^{10}
  \frac{2}{2n+1} s^{2n+1}`, truncated after :math:`s^{21}`; the remainder is below
  :math:`\frac{2 s^{23}}{23 (1 - s^2)}` absolute.  The leading coefficient ``2/3`` is a
  double-double (``ATANH_C3_HI + ATANH_C3_LO``): its term is the largest correction.
* **exp reduction**: :math:`e^y = 2^{e}\, 2^{j/4}\, e^r` with ``n = 4 e + j =
  rint(4 y / ln 2)``, :math:`|r| \le \ln 2 / 8`; :math:`2^{j/4}` (``j = 0..3``) as
  double-doubles, selected without a table lookup.
* **exp series**: :math:`e^r - 1 = r + \sum_{n=2}^{10} r^n / n!` (Taylor); the relative
  remainder is below :math:`\frac{r^{11}}{11!\,(1 - r/12)} e^{r}`.
* :math:`\ln 2 = ` ``LN2_HI + LN2_LO`` (``LN2_HI``: 42 significant bits) and
  :math:`\ln 2 / 4 = ` ``LN2_4_HI + LN2_4_LO`` (40 bits), so that ``k * LN2_HI``
  (``|k| <= 1075``) and ``n * LN2_4_HI`` (``|n| < 2^13``) are exact.

:func:`error_budget` adds up the rounding and truncation errors of the whole kernel
into a bound in ulps; :func:`report` prints it.

The kernel lives in two byte-identical files, ``lattice/_power.py`` and
``continuum/_power.py`` (neither package may import the other).  Regenerate the
generated block in both and verify that they agree with::

    python -c "from lattice._power_coefficients import sync; sync(write=True)"

``sync()`` without ``write`` only checks, and raises if either copy is stale.
"""

from __future__ import annotations

import math
import os
import struct
from decimal import Context, Decimal
from fractions import Fraction
from pathlib import Path

__all__ = ["ATANH_TERMS", "EXP_DEGREE", "EXP_N", "OFF", "P_MAX", "coefficients",
           "error_budget", "render", "report", "s_max", "sync", "truncation_bounds"]

#: Terms of the atanh series after 2s: s^3 ... s^(2 ATANH_TERMS + 1).
ATANH_TERMS = 10
#: Degree of the Taylor polynomial of exp(r).
EXP_DEGREE = 10
#: exp reduction: 2**(j / EXP_N), j = 0 .. EXP_N - 1.
EXP_N = 4
#: The exponent range the error budget is stated for (the kernel's callers: (0, 50]).
P_MAX = 50.0

#: Bits of the smallest reduced argument m: sqrt(1/2) rounded down.
OFF = 0x3FE6A09E667F3BCC
_K_MAX = 1075  # |k| of x = 2**k m over the doubles (subnormals: k down to -1075)
_Y_MAX = 745.2  # |p log x| beyond which the result is 0 or inf (below 2**-1075 ...)

_CTX = Context(prec=60)
BEGIN = "# BEGIN GENERATED COEFFICIENTS (lattice/_power_coefficients.py)\n"
END = "# END GENERATED COEFFICIENTS\n"
COPIES = ("lattice/_power.py", "continuum/_power.py")


def _double(bits: int) -> float:
    return struct.unpack("<d", struct.pack("<Q", bits))[0]


def _ln2(bits: int = 200) -> Fraction:
    """ln 2 to ``bits`` bits: ln 2 = sum_k 1 / (k 2^k), remainder below 2^-bits."""
    total = Fraction(0)
    for k in range(1, bits + 8):
        total += Fraction(1, k * 2**k)
    return total


def _dec(q: Fraction) -> Decimal:
    return _CTX.divide(Decimal(q.numerator), Decimal(q.denominator))


def _split(value: Fraction, bits: int) -> tuple[float, float]:
    """``value`` as ``hi + lo``: ``hi`` rounded to ``bits`` significant bits, ``lo`` the
    nearest double to the rest."""
    e = math.floor(math.log2(value))
    q = Fraction(2) ** (e + 1 - bits)
    hi = round(value / q) * q  # exact in a double: `bits` <= 53 significant bits
    return float(hi), float(value - hi)


def s_max() -> Fraction:
    """The largest ``|s| = |m - 1| / (m + 1)`` over the reduction interval (exact ends)."""
    lo, hi = Fraction(_double(OFF)), Fraction(_double(OFF + 2**52 - 1))
    return max(abs(m - 1) / (m + 1) for m in (lo, hi))


def coefficients() -> dict[str, object]:
    """The generated constants, by name, as doubles."""
    ln2 = _ln2()
    ln2_hi, ln2_lo = _split(ln2, 42)
    ln2_4_hi, ln2_4_lo = _split(ln2 / EXP_N, 40)
    ln2_dec = _dec(ln2)
    t_hi, t_lo = [], []
    for j in range(EXP_N):
        t = Fraction(_CTX.exp(_CTX.multiply(_dec(Fraction(j, EXP_N)), ln2_dec)))
        t_hi.append(float(t))
        t_lo.append(float(t - Fraction(float(t))))
    c3_hi = float(Fraction(2, 3))
    return {
        "_ATANH_C3_HI": c3_hi,
        "_ATANH_C3_LO": float(Fraction(2, 3) - Fraction(c3_hi)),
        "_ATANH": tuple(float(Fraction(2, 2 * n + 1)) for n in range(2, ATANH_TERMS + 1)),
        "_EXPM1": tuple(float(Fraction(1, math.factorial(n))) for n in range(2, EXP_DEGREE + 1)),
        "_LN2_HI": ln2_hi,
        "_LN2_LO": ln2_lo,
        "_LN2_4_HI": ln2_4_hi,
        "_LN2_4_LO": ln2_4_lo,
        "_INV_LN2_4": float(EXP_N / ln2),
        "_EXP2_HI": tuple(t_hi),
        "_EXP2_LO": tuple(t_lo),
        "_LOG_OFF": OFF,
    }


def truncation_bounds() -> dict[str, float]:
    """Truncation bounds of the two series (absolute for log m, relative for exp(r))
    and the reduced arguments' ranges."""
    s = float(s_max())
    d = 2 * ATANH_TERMS + 3
    log_abs = 2 * s**d / (d * (1 - s * s))
    # |r| <= ln2/8 (rint), plus the rounding of y * 4/ln2 (|n| < 2**13) and |y_lo|
    r_exp = math.log(2.0) / (2 * EXP_N) * (1 + 2.0**-38) + 2.0**-40
    d = EXP_DEGREE + 1
    exp_rel = r_exp**d / math.factorial(d) / (1 - r_exp / (d + 1)) * math.exp(r_exp)
    return {"log_m_absolute": log_abs, "exp_r_relative": exp_rel,
            "s_max": s, "r_exp_max": r_exp}


def error_budget(p_max: float = P_MAX) -> dict[str, float]:
    """A bound on the kernel's error for normal results and ``0 < |p| <= p_max``, in
    ulps of the correctly rounded result, term by term (see ``docs/kernels.md``).

    A relative error ``d`` of the result is at most ``2^53 d`` ulps; the final rounding
    is half an ulp.  An absolute error ``e`` of ``y = p log x`` is a relative error
    ``e (1 + e)`` of ``e^y``.  ``u = 2^-53``.
    """
    u = 2.0**-53
    b = truncation_bounds()
    s, r = b["s_max"], b["r_exp_max"]
    z = s * s
    # log m = 2 s_hi + lo: s = s_hi + s_lo within 16 u^2 s (the quotient's and the
    # residual's roundings, tests/lattice/test_power.py checks it exactly);
    # lo = 2/3 s^3 + 2 s_lo (1 + z) + s^5 Q(z) + tail
    cubic = 2 * s**3 / 3
    tail = 2 * s**5 / 5 / (1 - z)
    lo = cubic + tail + 4 * u * s
    log_abs = (b["log_m_absolute"]
               + 2 / (1 - z) * 16 * u * u * s  # the quotient's double-double error
               + 2 * (2 * u * s) * z * z / (1 - z)  # s_lo's terms beyond 2 s_lo (1 + z)
               + 6 * u * tail  # the tail polynomial's roundings (four levels, the products)
               + 4 * u * u * cubic  # the cubic's product errors, carried by fma
               + 3 * u * (lo + u * _K_MAX)  # lo's sum, the two-sum's carry, k LN2_LO's fma
               + _K_MAX * u * 2.0**-42)  # LN2_LO's own rounding
    y_abs = p_max * log_abs + _Y_MAX * 2 * u * u
    # exp: r rounded once (u |r|); q = e^r - 1 = r + r^2 P(r): r^2, P (four levels), the
    # fma (u |q|); w = t_hi q + t_lo by fma (u |w| <= u t (q + u)); all over e^r t
    q = math.expm1(r)
    exp_rel = (u * r + 4 * u * (q - r) + u * q + u * (q + u) + u * u) / (1 - r)
    terms = {
        "final rounding": 0.5,
        "exp truncation": b["exp_r_relative"] / u,
        "exp roundings": exp_rel / u,
        f"log, times |p| <= {p_max:g}": y_abs * (1 + y_abs) / u,
    }
    terms["total"] = sum(terms.values())
    return terms


def render() -> str:
    """The generated block, exactly as it stands in ``_power.py``."""
    lines = [BEGIN]
    for name, value in coefficients().items():
        if isinstance(value, tuple):
            lines.append(f"{name} = (\n")
            lines.extend(f"    {v!r},\n" for v in value)
            lines.append(")\n")
        elif isinstance(value, int):
            lines.append(f"{name} = {value:#x}\n")
        else:
            lines.append(f"{name} = {value!r}\n")
    lines.append(END)
    return "".join(lines)


def report() -> str:
    """Truncation bounds and the error budget, for a reader (the block: :func:`render`)."""
    b = truncation_bounds()
    lines = [f"# log m truncation <= {b['log_m_absolute']:.3g} (absolute, "
             f"|s| <= {b['s_max']:.6f})",
             f"# exp(r) truncation <= {b['exp_r_relative']:.3g} (relative, "
             f"|r| <= {b['r_exp_max']:.6f})",
             "# error budget, ulps (normal results):"]
    lines += [f"#   {k}: {v:.4f}" for k, v in error_budget().items()]
    return "\n".join(lines) + "\n"


def sync(root: Path | str | None = None, write: bool = False) -> list[Path]:
    """Check (or, with ``write``, regenerate) the coefficient block of both copies.

    Parameters
    ----------
    root : path, optional
        The repository root (default: the parent of this package).
    write : bool
        Rewrite the block in both files and make the continuum copy equal to the
        lattice one.

    Returns
    -------
    list of Path
        The two files.

    Raises
    ------
    ValueError
        Without ``write``: a copy's block differs from :func:`render`, or the two files
        differ.
    """
    root = Path(__file__).resolve().parent.parent if root is None else Path(root)
    paths = [root / c for c in COPIES]
    block = render()
    texts = []
    for path in paths:
        text = path.read_text()
        i, j = text.find(BEGIN), text.find(END)
        if i < 0 or j < i:
            raise ValueError(f"`{path.name}` has no generated block (markers missing)")
        new = text[:i] + block + text[j + len(END):]
        if new != text and not write:
            raise ValueError(f"the coefficient block of `{path}` is stale; regenerate it "
                             "with sync(write=True)")
        texts.append(new)
    if write:
        for path in paths:  # atomically: a temporary file renamed into place
            tmp = path.with_name(f".{path.name}.tmp")
            tmp.write_text(texts[0])
            os.replace(tmp, path)
    elif texts[0] != texts[1]:
        raise ValueError(f"`{paths[0]}` and `{paths[1]}` differ; the kernel must be one "
                         "source in two identical copies (sync(write=True) copies the first)")
    return paths
