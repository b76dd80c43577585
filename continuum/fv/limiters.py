"""Slope limiters of the MUSCL reconstruction, as functions in one table.

A limiter maps the backward and forward differences ``a = u_i - u_{i-1}`` and
``b = u_{i+1} - u_i`` of each cell to a limited slope ``sigma_i`` (per cell, not per
``dx``); the reconstructed interface states are ``u_i -+ sigma_i / 2``. In Sweby's form
``sigma = phi(r) a`` with ``r = b / a``. All four are symmetric
(``sigma(a, b) = sigma(b, a)``), zero at extrema (``a b <= 0``) and TVD:
``0 <= phi(r) <= bound`` and ``0 <= phi(r) / r <= bound``. ``bound`` sets the
forward-Euler TVD time-step limit of the scheme,

.. math::

    \\nu = \\frac{\\Delta t \\max|f'|}{\\Delta x} \\le \\frac{1}{1 + \\mathrm{bound}/2},

(1/2 for ``mc``, ``van_leer``, ``superbee``; 2/3 for ``minmod``). A new limiter is a
vectorized function registered with :func:`register` and its ``bound``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

__all__ = ["LIMITERS", "mc", "minmod", "register", "superbee", "van_leer"]

#: Limiter name -> function ``(a, b) -> sigma``; each function has a ``bound`` attribute.
LIMITERS: dict[str, Callable[[np.ndarray, np.ndarray], np.ndarray]] = {}


def register(bound: float):
    """Decorator: add a limiter to :data:`LIMITERS` under its function name."""

    def deco(fn):
        fn.bound = float(bound)
        LIMITERS[fn.__name__] = fn
        return fn

    return deco


def _sign(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``sign(a)`` where ``a`` and ``b`` have the same strict sign, else 0."""
    return 0.5 * (np.sign(a) + np.sign(b))


@register(bound=1.0)
def minmod(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``minmod(a, b)``: the smaller difference (``phi = max(0, min(1, r))``)."""
    return _sign(a, b) * np.minimum(np.abs(a), np.abs(b))


@register(bound=2.0)
def mc(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Monotonized central: ``minmod(2a, (a + b)/2, 2b)`` (van Leer 1977)."""
    return _sign(a, b) * np.minimum(np.minimum(2.0 * np.abs(a), 2.0 * np.abs(b)),
                                    0.5 * np.abs(a + b))


@register(bound=2.0)
def van_leer(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Harmonic mean ``2 a b / (a + b)`` where ``a b > 0``, else 0 (``phi = 2r/(1+r)``)."""
    ab = a * b
    s = a + b
    return np.divide(2.0 * ab, s, out=np.zeros_like(ab), where=ab > 0.0)


@register(bound=2.0)
def superbee(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Roe's superbee: ``maxmod(minmod(2a, b), minmod(a, 2b))``."""
    aa, bb = np.abs(a), np.abs(b)
    return _sign(a, b) * np.maximum(np.minimum(2.0 * aa, bb), np.minimum(aa, 2.0 * bb))
