"""Slope limiters of the MUSCL reconstruction, as scalar functions in one table.

A limiter maps the backward and forward differences ``a = u_i - u_{i-1}`` and
``b = u_{i+1} - u_i`` of a cell to its limited slope ``sigma_i`` (per cell, not per
``dx``); the reconstructed interface states are ``u_i -+ sigma_i / 2``. In Sweby's form
``sigma = phi(r) a`` with ``r = b / a``. All four are symmetric
(``sigma(a, b) = sigma(b, a)``), zero at extrema (``a b <= 0``) and TVD:
``0 <= phi(r) <= bound`` and ``0 <= phi(r) / r <= bound``. ``bound`` sets the
forward-Euler TVD time-step limit of the scheme,

.. math::

    \\nu = \\frac{\\Delta t \\max|f'|}{\\Delta x} \\le \\frac{1}{1 + \\mathrm{bound}/2},

(1/2 for ``mc``, ``van_leer``, ``superbee``; 2/3 for ``minmod``). A new limiter is a
scalar function of ``(a, b)`` decorated with :func:`register` and its ``bound``; it is
compiled (numba) and inlined into the reconstruction loop.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numba as nb
import numpy as np

__all__ = ["LIMITERS", "Limiter", "mc", "minmod", "register", "superbee", "van_leer"]


@dataclass(frozen=True, kw_only=True)
class Limiter:
    """A registered slope limiter.

    Attributes
    ----------
    name : str
        Registry name (the function's name).
    bound : float
        Sweby bound: ``phi(r) <= bound`` and ``phi(r) / r <= bound``.
    slope : callable
        The compiled scalar function ``(a, b) -> sigma``.
    """

    name: str
    bound: float
    slope: Callable[[float, float], float]

    def __call__(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Limited slopes of arrays ``a`` and ``b`` (broadcast), elementwise in Python.

        A reference evaluation (the pure-Python source of ``slope``, about 1 us per
        element), for tests and plots; the schemes inline the compiled ``slope``.
        """
        return np.vectorize(self.slope.py_func, otypes=[float])(a, b)


#: Limiter name -> :class:`Limiter`.
LIMITERS: dict[str, Limiter] = {}


def register(bound: float):
    """Decorator: compile a scalar limiter ``(a, b) -> sigma`` and add it to :data:`LIMITERS`."""

    def deco(fn) -> Limiter:
        lim = Limiter(name=fn.__name__, bound=float(bound),
                      slope=nb.njit(cache=True, error_model="numpy")(fn))
        LIMITERS[lim.name] = lim
        return lim

    return deco


@register(bound=1.0)
def minmod(a: float, b: float) -> float:
    """``minmod(a, b)``: the smaller difference (``phi = max(0, min(1, r))``)."""
    if a * b <= 0.0:
        return 0.0
    return a if abs(a) <= abs(b) else b


@register(bound=2.0)
def mc(a: float, b: float) -> float:
    """Monotonized central: ``minmod(2a, (a + b)/2, 2b)`` (van Leer 1977)."""
    if a * b <= 0.0:
        return 0.0
    m = min(2.0 * abs(a), 2.0 * abs(b), 0.5 * abs(a + b))
    return m if a > 0.0 else -m


@register(bound=2.0)
def van_leer(a: float, b: float) -> float:
    """Harmonic mean ``2 a b / (a + b)`` where ``a b > 0``, else 0 (``phi = 2r/(1+r)``)."""
    ab = a * b
    if ab <= 0.0:
        return 0.0
    return 2.0 * ab / (a + b)


@register(bound=2.0)
def superbee(a: float, b: float) -> float:
    """Roe's superbee: ``maxmod(minmod(2a, b), minmod(a, 2b))``."""
    if a * b <= 0.0:
        return 0.0
    aa, bb = abs(a), abs(b)
    m = max(min(2.0 * aa, bb), min(aa, 2.0 * bb))
    return m if a > 0.0 else -m
