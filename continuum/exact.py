"""The exact solutions as solvers: characteristics and Lax-Oleinik through :func:`solve`.

Both return exact cell averages by default. The Hopf-Lax potential
``u(X, T) = integral^X Y dX`` is known in closed form at every edge from the local
state ``Y`` and its foot ``X0 = X - T f'(Y)``,

.. math::

    u(X, T) = U_0(X_0) + T\\,\\big(Y f'(Y) - f(Y)\\big),

(the Legendre transform ``L(f'(Y)) = Y f'(Y) - f(Y)``; continuous across shocks), so a
cell average is ``(u(X_{i+1}) - u(X_i)) / dx`` at the cost of ``n + 1`` point values.
This holds wherever the solution is a smooth-data value ``Y0(X0)`` or lies in a fan
issued by a jump of the data (whose foot is the jump), i.e. everywhere.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ._checks import in_set, optional_fraction
from .characteristics import characteristic_profile
from .errors import BreakingError
from .flux import CappedFlux
from .lax_oleinik import lax_oleinik
from .shock_time import shock_time
from .solver import Outcome, Solver, floored_flux

__all__ = ["SAMPLES", "Characteristics", "LaxOleinik"]

#: What an exact solver stores: exact cell averages, or point values at the centres.
SAMPLES = ("averages", "centers")


def _excess(flux, y: np.ndarray) -> np.ndarray:
    """``f(y) - f(0)`` without the cancellation of the precompression's flux.

    The potential ``U0(X0) + T (Y f'(Y) - f(Y))`` is defined up to a constant, and
    ``f(0) = alpha delta0^c`` is one: over a long run (``T f(0)`` of order 1e12 for
    ``delta0 = 1``) keeping it costs every digit of the cell averages of a small pulse
    (a relative mass error of 0.2 was seen). ``alpha delta0^c expm1(c log1p(y / delta0))``
    is the difference to full precision; a ``CappedFlux`` adds its linear part.
    """
    if isinstance(flux, CappedFlux):
        lv, s = flux.level, float(flux.flux.df(flux.level))
        return (_excess(flux.flux, np.maximum(y, lv)) + s * np.minimum(y - lv, 0.0)
                - (float(_excess(flux.flux, np.array(max(0.0, lv)))) + s * min(-lv, 0.0)))
    if flux.delta0 == 0.0:
        return flux.f(y)
    d0 = flux.delta0
    with np.errstate(divide="ignore"):  # log1p(-1) = -inf: the clipped base, f = 0
        rel = np.log1p(np.maximum(np.asarray(y, dtype=float) / d0, -1.0))
    return flux.direction * flux.alpha * d0 ** flux.c * np.expm1(flux.c * rel)


@dataclass(frozen=True, kw_only=True)
class _Exact(Solver):
    """Options of the exact solvers.

    Parameters
    ----------
    theta : float or None
        ``0 < theta < 1``: cap the speed of states below ``theta * amplitude``
        (tail-dominated data, see :func:`~continuum.characteristics.characteristic_profile`).
    sample : {"averages", "centers"}
        Exact cell averages (default) or point values at the cell centres.
    """

    theta: float | None = None
    sample: str = "averages"

    order: ClassVar[float] = math.inf

    def __post_init__(self) -> None:
        object.__setattr__(self, "theta", optional_fraction("theta", self.theta))
        in_set("sample", self.sample, SAMPLES)

    @property
    def values(self) -> str:  # type: ignore[override]
        """``"averages"`` or ``"centers"``, as asked by ``sample``."""
        return self.sample

    def _point(self, flux, profile, x: np.ndarray, t: float) -> np.ndarray:
        raise NotImplementedError  # pragma: no cover - abstract

    def _solve(self, flux, profile, grid, times: np.ndarray) -> Outcome:
        speed = floored_flux(flux, profile, self.theta, self.name)
        self._check(flux, profile, times)
        out = np.empty((times.size, grid.cells))
        edges = grid.edges
        for k, t in enumerate(times):
            t = float(t)
            if self.sample == "centers":
                out[k] = self._point(flux, profile, grid.centers, t)
            elif t == 0.0:
                out[k] = profile.cell_averages(edges)
            else:
                y = self._point(flux, profile, edges, t)
                slope = speed.df(y)
                u = profile.antiderivative(edges - t * slope) + t * (y * slope
                                                                     - _excess(speed, y))
                out[k] = np.diff(u) / grid.dx
        return Outcome(out)

    def _check(self, flux, profile, times) -> None:
        """Refuse what the method cannot do before computing anything."""


@dataclass(frozen=True, kw_only=True)
class Characteristics(_Exact):
    """Method of characteristics (paper eq. 14): exact before breaking, refused after.

    Raises :class:`~continuum.errors.BreakingError` (before any work) if a requested
    time is past the breaking time ``T_s``. Options as in :class:`_Exact`.
    """

    name: ClassVar[str] = "characteristics"
    exact: ClassVar[bool] = True
    before_breaking: ClassVar[bool] = True
    tvd: ClassVar[bool] = True
    contact: ClassVar[str] = "kept"
    cost: ClassVar[str] = "samples"
    default_cells_per_site: ClassVar[int] = 1

    def _check(self, flux, profile, times) -> None:
        if not profile.smooth or flux.convexity == "linear":
            return  # characteristic_profile raises (or translates) itself
        t_s = shock_time(flux, profile, theta=self.theta).time
        if float(times[-1]) > t_s:
            raise BreakingError(
                f"characteristics asked for at T = {float(times[-1]):g}, past the breaking "
                f"time T_s = {t_s:.10g}; use method='lax_oleinik' or a finite-volume scheme",
                shock_time=t_s,
            )

    def _point(self, flux, profile, x, t):
        return characteristic_profile(flux, profile, x, t, theta=self.theta)


@dataclass(frozen=True, kw_only=True)
class LaxOleinik(_Exact):
    """Exact entropy solution at any time (Hopf-Lax / Lax-Oleinik formula).

    Options as in :class:`_Exact`.
    """

    name: ClassVar[str] = "lax_oleinik"
    exact: ClassVar[bool] = True
    tvd: ClassVar[bool] = True
    contact: ClassVar[str] = "kept"
    cost: ClassVar[str] = "samples"
    default_cells_per_site: ClassVar[int] = 1

    def _point(self, flux, profile, x, t):
        return lax_oleinik(flux, profile, x, t, theta=self.theta)
