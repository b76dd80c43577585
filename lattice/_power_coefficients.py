r"""Derive the coefficients of the power kernel (``_power.py``) and check its two copies.

The kernel's two polynomials are truncated Taylor series, so the coefficients are
exact rationals rounded to the nearest double, and the truncation error has a closed
bound (computed here in exact rational arithmetic, printed by :func:`report`):

* :math:`\log m = 2\,\mathrm{atanh}(s) = 2 s + s^3 \sum_{j=0}^{N-1} \frac{2}{2j + 3}
  s^{2j}`, ``N = 10`` terms, :math:`|s| \le s_{max} = 3 - 2\sqrt 2` (``m`` in
  :math:`[\sqrt{1/2}, \sqrt 2)`); the remainder is below
  :math:`\frac{2 s_{max}^{2N+3}}{(2N + 3)(1 - s_{max}^2)}`.
* :math:`e^r = 1 + r + r^2 \sum_{n=2}^{13} r^{n-2}/n!`, :math:`|r| \le r_{max}`
  (:math:`\ln 2 / 2` plus the reduction's slack); the relative remainder is below
  :math:`\frac{r_{max}^{14}}{14!\,(1 - r_{max}/15)}\,e^{r_{max}}`.
* :math:`\ln 2 = ` ``LN2_HI + LN2_LO`` with ``LN2_HI`` carrying 32 significant bits, so
  that ``j * LN2_HI`` is exact for every ``|j| < 2**21`` the kernel forms.

The kernel lives in two byte-identical files, ``lattice/_power.py`` and
``continuum/_power.py`` (neither package may import the other).  Regenerate the
coefficient block in both and verify that they agree with::

    python -c "from lattice._power_coefficients import sync; sync(write=True)"

``sync()`` without ``write`` only checks, and raises if either copy is stale.
"""

from __future__ import annotations

import math
import os
from fractions import Fraction
from pathlib import Path

__all__ = ["ATANH_TERMS", "EXP_DEGREE", "coefficients", "render", "report", "sync",
           "truncation_bounds"]

#: Number of terms of the series s^3 Q(s^2) of atanh (through s^(2N+1)).
ATANH_TERMS = 10
#: Degree of the Taylor polynomial of exp.
EXP_DEGREE = 13

BEGIN = "# BEGIN GENERATED COEFFICIENTS (lattice/_power_coefficients.py)\n"
END = "# END GENERATED COEFFICIENTS\n"
COPIES = ("lattice/_power.py", "continuum/_power.py")


def _ln2(bits: int = 200) -> Fraction:
    """ln 2 to ``bits`` bits: ln 2 = sum_k 1 / (k 2^k), remainder below 2^-bits."""
    total = Fraction(0)
    for k in range(1, bits + 8):
        total += Fraction(1, k * 2**k)
    return total


def coefficients() -> dict[str, object]:
    """The generated constants, by name, as doubles (nearest to the exact values)."""
    ln2 = _ln2()
    hi = Fraction(math.floor(ln2 * 2**32), 2**32)  # 32 significant bits (ln2 in [1/2, 1))
    return {
        "_ATANH": tuple(float(Fraction(2, 2 * j + 3)) for j in range(ATANH_TERMS)),
        "_EXP": tuple(float(Fraction(1, math.factorial(n))) for n in range(2, EXP_DEGREE + 1)),
        "_LN2_HI": float(hi),
        "_LN2_LO": float(ln2 - hi),
        "_INV_LN2": float(1 / ln2),
    }


def truncation_bounds() -> dict[str, float]:
    """Truncation bounds of the two series (absolute for log m, relative for exp r)."""
    s_max = 3 - 2 * math.sqrt(2.0)
    n = 2 * ATANH_TERMS + 3
    log_abs = 2 * s_max**n / (n * (1 - s_max**2))
    r_max = 0.5 * math.log(2.0) * (1 + 1e-12) + 1e-15
    d = EXP_DEGREE + 1
    exp_rel = r_max**d / math.factorial(d) / (1 - r_max / (d + 1)) * math.exp(r_max)
    return {"log_m_absolute": log_abs, "exp_r_relative": exp_rel,
            "s_max": s_max, "r_max": r_max}


def render() -> str:
    """The generated block, exactly as it stands in ``_power.py``."""
    lines = [BEGIN]
    for name, value in coefficients().items():
        if isinstance(value, tuple):
            lines.append(f"{name} = (\n")
            lines.extend(f"    {v!r},\n" for v in value)
            lines.append(")\n")
        else:
            lines.append(f"{name} = {value!r}\n")
    lines.append(END)
    return "".join(lines)


def report() -> str:
    """Coefficients and truncation bounds, for a reader."""
    b = truncation_bounds()
    return (render() + f"# log m truncation <= {b['log_m_absolute']:.3g} (absolute, "
            f"|s| <= {b['s_max']:.6f})\n# exp r truncation <= {b['exp_r_relative']:.3g} "
            f"(relative, |r| <= {b['r_max']:.6f})\n")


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
