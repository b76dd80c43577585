"""Exact Riemann solutions and the Osher (Godunov) flux of the continuum law.

For data ``left`` (``X < 0``) and ``right`` (``X > 0``) the entropy solution is
self-similar, ``Y = Q(X / T)``. The signed flux is convex or concave, so ``Q`` is a
single shock or a single rarefaction fan (a contact for the linear ``p = 1``).
Osher's formula gives it at every ``xi``,

.. math::

    Q(\\xi) = \\operatorname*{argmin}_{q \\in [q_L, q_R]} \\big(f(q) - \\xi q\\big)
    \\;(q_L \\le q_R), \\qquad
    \\operatorname*{argmax}_{q \\in [q_R, q_L]} \\big(f(q) - \\xi q\\big) \\;(q_L > q_R),

and the Godunov flux ``f(Q(0))`` is ``min_{[qL, qR]} f`` or ``max_{[qR, qL]} f``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._checks import finite, in_set
from .errors import ContinuumError
from .flux import Flux

__all__ = ["KINDS", "RiemannSolution", "osher_flux", "riemann"]

#: The wave kinds a :class:`RiemannSolution` can have.
KINDS = ("shock", "rarefaction", "contact", "constant")


@dataclass(frozen=True, kw_only=True)
class RiemannSolution:
    """Self-similar solution ``Y(X, T) = Q(X / T)`` of one Riemann problem.

    Attributes
    ----------
    flux : Flux
        The signed flux.
    left, right : float
        The states on either side of ``X = 0`` at ``T = 0``.
    kind : {"shock", "rarefaction", "contact", "constant"}
        ``shock``: compressive jump moving at ``speed``; ``rarefaction``: a fan between
        ``tail`` (= f'(left)) and ``head`` (= f'(right)); ``contact``: a jump carried at
        the constant characteristic speed of a linear flux; ``constant``: no wave.
    speed : float
        Rankine-Hugoniot speed ``(f(l) - f(r)) / (l - r)`` of a shock or contact, else
        ``nan``.
    tail, head : float
        Slowest and fastest characteristic speeds ``f'(left) <= f'(right)`` of a fan
        (may be ``+-inf`` at a vacuum state for ``p < 1``), else ``nan``.
    """

    flux: Flux
    left: float
    right: float
    kind: str
    speed: float = math.nan
    tail: float = math.nan
    head: float = math.nan

    def __post_init__(self) -> None:
        in_set("kind", self.kind, KINDS)

    def sample(self, xi: np.ndarray | float) -> np.ndarray:
        """``Q(xi)`` at similarity coordinates ``xi = X / T``, same shape as ``xi``.

        At a shock or contact (``xi == speed``) the right state is returned.
        """
        xi = np.asarray(xi, dtype=float)
        if self.kind == "constant":
            return np.full(xi.shape, self.left)
        if self.kind in ("shock", "contact"):
            return np.where(xi < self.speed, self.left, self.right)
        inner = self.flux.inverse_df(np.clip(xi, self.tail, self.head))
        return np.where(xi <= self.tail, self.left, np.where(xi >= self.head, self.right, inner))


def _state(name: str, value: object, flux: Flux) -> float:
    v = finite(name, value)
    if flux.delta0 + v < 0.0:
        raise ValueError(
            f"`{name}` = {v!r} is below contact loss; "
            f"allowed: {name} >= -delta0 = {-flux.delta0!r}"
        )
    return v


def riemann(flux: Flux, left: float, right: float) -> RiemannSolution:
    """Exact entropy solution of the Riemann problem ``(left | right)`` at ``X = 0``.

    Parameters
    ----------
    flux : Flux
        The signed flux.
    left, right : float
        States with ``delta0 + state >= 0``.

    Returns
    -------
    RiemannSolution

    Raises
    ------
    ContinuumError
        If a shock violated the Lax entropy condition ``f'(l) >= s >= f'(r)`` (cannot
        happen for this flux; checked so a regression cannot go unnoticed).
    """
    if not isinstance(flux, Flux):
        raise TypeError(f"`flux` must be a Flux, got {type(flux).__name__}")
    left, right = _state("left", left, flux), _state("right", right, flux)
    if left == right:
        return RiemannSolution(flux=flux, left=left, right=right, kind="constant")
    sl, sr = float(flux.df(left)), float(flux.df(right))
    sigma = float(flux.rankine_hugoniot(left, right))
    if flux.convexity == "linear":
        return RiemannSolution(flux=flux, left=left, right=right, kind="contact", speed=sigma)
    if sl > sr:
        if not (sl >= sigma >= sr):
            raise ContinuumError(
                f"shock ({left}, {right}) violates the Lax condition: {sl} >= {sigma} >= {sr}"
            )
        return RiemannSolution(flux=flux, left=left, right=right, kind="shock", speed=sigma)
    return RiemannSolution(flux=flux, left=left, right=right, kind="rarefaction", tail=sl, head=sr)


def osher_flux(flux: Flux, left: np.ndarray, right: np.ndarray) -> np.ndarray:
    """Godunov flux ``f(Q(0))`` by Osher's formula, vectorized.

    .. math::

        F(q_L, q_R) = \\begin{cases}
            \\min_{q \\in [q_L, q_R]} f(q) & q_L \\le q_R \\\\
            \\max_{q \\in [q_R, q_L]} f(q) & q_L > q_R
        \\end{cases}

    The signed flux is monotone (``f' = direction * phi`` never changes sign), so the
    extremum sits at an end point and the formula reduces to upwinding:
    ``f(q_L)`` for ``direction = +1``, ``f(q_R)`` for ``-1``. It is evaluated as the
    min/max of the two end values, which is exact for any monotone flux.

    Parameters
    ----------
    flux : Flux
    left, right : array_like, broadcastable
        Interface states ``q_L``, ``q_R``.

    Returns
    -------
    ndarray, the broadcast shape of ``left`` and ``right``
    """
    ql = np.asarray(left, dtype=float)
    qr = np.asarray(right, dtype=float)
    fl, fr = flux.f(ql), flux.f(qr)
    return np.where(ql <= qr, np.minimum(fl, fr), np.maximum(fl, fr))
