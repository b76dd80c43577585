"""The flux of the generalized inviscid Burgers equation (the quasi-continuum).

The right (``direction=+1``) and left (``direction=-1``) moving reductions of the
quasi-continuum of a generalized Hertzian chain are the scalar conservation law

.. math::

    Y_T + \\partial_X f(Y) = 0, \\qquad
    f(Y) = \\mathrm{direction}\\;\\alpha\\,[\\delta_0 + Y]_+^{c}, \\qquad
    c = \\frac{p+1}{2}, \\quad \\alpha = \\frac{2\\sqrt{p}}{p+1}.

Everything in :class:`Flux` is about the *signed* flux ``f`` above, so the PDE always
reads ``Y_T + f(Y)_X = 0`` and ``df`` is the signed characteristic speed; the unsigned
speed magnitude is :meth:`Flux.phi`, the paper's
:math:`\\phi(Y) = \\sqrt{p}\\,(\\delta_0 + Y)^{(p-1)/2}`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._checks import finite, in_set, nonnegative, positive
from ._power import clipped_power

__all__ = ["CappedFlux", "Flux"]


@dataclass(frozen=True, kw_only=True)
class Flux:
    """Signed flux of the one-way quasi-continuum of a Hertzian chain.

    .. math::

        f(Y) = d\\,\\alpha\\,[\\delta_0 + Y]_+^{c},\\quad
        f'(Y) = d\\,\\phi(Y),\\quad
        \\phi(Y) = \\sqrt{p}\\,[\\delta_0 + Y]_+^{(p-1)/2},\\quad
        f''(Y) = d\\,\\sqrt{p}\\,\\frac{p-1}{2}\\,[\\delta_0 + Y]_+^{(p-3)/2},

    with ``d = direction``. A base ``delta0 + Y < 0`` has no meaning (the beads have
    separated): the clipped flux is constant there, so ``df`` and ``d2f`` are 0 for
    ``delta0 + Y < 0``; at ``delta0 + Y = 0`` they take their limit from above
    (``0``, ``1`` or ``inf`` for ``df`` when ``p > 1``, ``= 1``, ``< 1``).

    Parameters
    ----------
    p : float
        Contact-law exponent, ``0 < p < inf`` (``p > 1`` strain hardening, Hertz 3/2).
    delta0 : float
        Precompression, ``0 <= delta0 < inf`` (``0`` is the sonic vacuum).
    direction : {+1, -1}
        ``+1`` for the right-moving reduction, ``-1`` for the left-moving one.
    """

    p: float
    delta0: float
    direction: int = 1

    def __post_init__(self) -> None:
        object.__setattr__(self, "p", positive("p", self.p))
        object.__setattr__(self, "delta0", nonnegative("delta0", self.delta0))
        object.__setattr__(self, "direction", int(in_set("direction", self.direction, (1, -1))))

    # -- constants -------------------------------------------------------------------
    @property
    def c(self) -> float:
        """Flux exponent ``c = (p + 1) / 2``."""
        return 0.5 * (self.p + 1.0)

    @property
    def alpha(self) -> float:
        """Flux prefactor ``alpha = 2 sqrt(p) / (p + 1)``."""
        return 2.0 * math.sqrt(self.p) / (self.p + 1.0)

    @property
    def convexity(self) -> str:
        """``"convex"``, ``"concave"`` or ``"linear"``: the shape of the *signed* flux.

        The sign of ``direction * (p - 1)``: a right-moving Hertz chain (p = 3/2) is
        convex, a right-moving strain-softening chain (p < 1) concave.
        """
        s = self.direction * (self.p - 1.0)
        return "convex" if s > 0 else "concave" if s < 0 else "linear"

    # -- evaluations -----------------------------------------------------------------
    def base(self, y: np.ndarray | float) -> np.ndarray:
        """The clipped base ``[delta0 + y]_+``, same shape as ``y``."""
        return np.maximum(self.delta0 + np.asarray(y, dtype=float), 0.0)

    def f(self, y: np.ndarray | float) -> np.ndarray:
        """Signed flux ``direction * alpha * [delta0 + y]_+^c``, same shape as ``y``
        (by the power kernel of ``continuum/_power.py``, docs/kernels.md)."""
        return clipped_power(y, self.delta0, self.c, self.direction * self.alpha)

    def phi(self, y: np.ndarray | float) -> np.ndarray:
        """Unsigned characteristic speed ``sqrt(p) [delta0 + y]_+^((p-1)/2)`` (0 where clipped)."""
        y = np.asarray(y, dtype=float)
        out = clipped_power(y, self.delta0, 0.5 * (self.p - 1.0), math.sqrt(self.p))
        return np.where(self.delta0 + y < 0.0, 0.0, out)

    def df(self, y: np.ndarray | float) -> np.ndarray:
        """Signed characteristic speed ``f'(y) = direction * phi(y)``, same shape as ``y``."""
        return self.direction * self.phi(y)

    def d2f(self, y: np.ndarray | float) -> np.ndarray:
        """Second derivative ``f''(y) = direction sqrt(p) (p-1)/2 [delta0+y]_+^((p-3)/2)``.

        0 where clipped and for ``p = 1``; ``+-inf`` at ``delta0 + y = 0`` when ``p < 3``.
        """
        y = np.asarray(y, dtype=float)
        if self.p == 1.0:
            return np.zeros_like(y)
        raw = self.delta0 + y
        k = self.direction * math.sqrt(self.p) * 0.5 * (self.p - 1.0)
        with np.errstate(divide="ignore", over="ignore"):  # -> inf at a subnormal base
            out = k * np.power(np.maximum(raw, 0.0), 0.5 * (self.p - 3.0))
        return np.where(raw < 0.0, 0.0, out)

    def inverse_df(self, s: np.ndarray | float) -> np.ndarray:
        """The state whose signed characteristic speed is ``s``: ``df(inverse_df(s)) = s``.

        .. math::

            Y = \\left(\\frac{d\\,s}{\\sqrt{p}}\\right)^{2/(p-1)} - \\delta_0 .

        Parameters
        ----------
        s : array_like
            Signed speeds with ``direction * s >= 0`` (``df`` never has the other sign).

        Returns
        -------
        ndarray, same shape as ``s``
            States ``Y >= -delta0``; ``s = 0`` gives ``-delta0`` (p > 1) or ``inf`` (p < 1).

        Raises
        ------
        ValueError
            For ``p = 1`` (the speed is constant, there is no inverse) or a speed of the
            wrong sign.
        """
        if self.p == 1.0:
            raise ValueError(
                "`p` = 1.0 has a constant speed `df`, which has no inverse; allowed: p != 1"
            )
        s = np.asarray(s, dtype=float)
        m = self.direction * s
        if np.any(m < 0.0) or np.any(np.isnan(m)):
            bad = s[(m < 0.0) | np.isnan(m)].ravel()[0]
            sign = ">= 0" if self.direction > 0 else "<= 0"
            raise ValueError(
                f"`s` must have the sign of `direction` = {self.direction} (s {sign}), got {bad!r}"
            )
        with np.errstate(divide="ignore", over="ignore"):
            return np.power(m / math.sqrt(self.p), 2.0 / (self.p - 1.0)) - self.delta0

    def speed_range(self, lo: float, hi: float) -> tuple[float, float]:
        """Smallest and largest signed speed ``df`` over states in ``[lo, hi]``.

        ``df`` is monotone, so these are the speeds of the two end states, sorted.
        """
        a, b = float(self.df(lo)), float(self.df(hi))
        return (min(a, b), max(a, b))

    def rankine_hugoniot(self, left: np.ndarray | float, right: np.ndarray | float) -> np.ndarray:
        """Shock speed ``(f(l) - f(r)) / (l - r)``; ``df(l)`` where ``l == r``."""
        return _rankine_hugoniot(self, left, right)


@dataclass(frozen=True, kw_only=True)
class CappedFlux:
    """A flux continued linearly below ``level``: the speed cap for tail-dominated data.

    .. math::

        f_\\ell(Y) = \\begin{cases} f(Y) & Y \\ge \\ell \\\\
                     f(\\ell) + f'(\\ell)\\,(Y - \\ell) & Y < \\ell \\end{cases}

    ``f_l`` is C1 and keeps the convexity of ``f`` (its derivative is continuous and
    monotone), so every entropy-solution result holds for it. States below ``level``
    move at the speed of ``level``; with ``p < 1, delta0 = 0`` this removes the infinite
    speed of the vacuum state. The error against ``f`` is confined to states below
    ``level`` and to shock speeds, perturbed by ``O(|f(l) - l f'(l)| / jump)``.

    Parameters
    ----------
    flux : Flux
        The flux to cap.
    level : float
        The state below which the flux is linear, finite, ``level > -delta0``.
    """

    flux: Flux
    level: float

    def __post_init__(self) -> None:
        if not isinstance(self.flux, Flux):
            raise TypeError(f"`flux` must be a Flux, got {type(self.flux).__name__}")
        lv = finite("level", self.level)
        if not lv > -self.flux.delta0:
            raise ValueError(
                f"`level` must satisfy level > -delta0 = {-self.flux.delta0}, got {lv}"
            )
        object.__setattr__(self, "level", lv)

    p = property(lambda self: self.flux.p)
    delta0 = property(lambda self: self.flux.delta0)
    direction = property(lambda self: self.flux.direction)
    convexity = property(lambda self: self.flux.convexity)

    def f(self, y):
        """Capped flux, same shape as ``y``."""
        y = np.asarray(y, dtype=float)
        lv = self.level
        lin = float(self.flux.f(lv)) + float(self.flux.df(lv)) * (y - lv)
        return np.where(y >= lv, self.flux.f(np.maximum(y, lv)), lin)

    def df(self, y):
        """Capped speed ``f'(max(y, level))``."""
        return self.flux.df(np.maximum(np.asarray(y, dtype=float), self.level))

    def d2f(self, y):
        """``f''(y)`` above ``level``, 0 below."""
        y = np.asarray(y, dtype=float)
        return np.where(y >= self.level, self.flux.d2f(np.maximum(y, self.level)), 0.0)

    def inverse_df(self, s):
        """The state ``>= level`` with speed ``s`` (``level`` at the capped speed)."""
        return np.maximum(self.flux.inverse_df(s), self.level)

    def speed_range(self, lo: float, hi: float) -> tuple[float, float]:
        """Smallest and largest capped speed over states in ``[lo, hi]``."""
        return self.flux.speed_range(max(lo, self.level), max(hi, self.level))

    def rankine_hugoniot(self, left, right):
        """Shock speed of the capped flux; ``df(l)`` where ``l == r``."""
        return _rankine_hugoniot(self, left, right)


def _rankine_hugoniot(flux, left, right) -> np.ndarray:
    """``(f(l) - f(r)) / (l - r)``, and ``df(l)`` where ``l == r``, for any flux object.

    For a convex or concave flux the speed lies between ``df(l)`` and ``df(r)`` (mean
    value theorem); it is clipped to that interval, which removes the cancellation
    noise of nearly equal states (a jump of 1e-19 between tail values of 1e-15 would
    otherwise give an arbitrary speed and wreck a CFL estimate).
    """
    left = np.asarray(left, dtype=float)
    right = np.asarray(right, dtype=float)
    jump = left - right
    dl, dr = flux.df(left), flux.df(right)
    with np.errstate(divide="ignore", invalid="ignore"):
        sigma = (flux.f(left) - flux.f(right)) / jump
    sigma = np.clip(sigma, np.minimum(dl, dr), np.maximum(dl, dr))
    return np.where(jump == 0.0, dl, sigma)
