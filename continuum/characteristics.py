"""The exact solution before breaking, by the method of characteristics (paper eq. 14).

Before the breaking time the solution is constant along straight characteristics,

.. math::

    Y(X, T) = Y_0(X_0), \\qquad X = X_0 + f'(Y_0(X_0))\\,T,

and the map ``X0 -> X0 + T f'(Y0(X0))`` is strictly increasing, so each ``X`` has one
foot ``X0`` inside the bracket ``[X - T s_max, X - T s_min]`` (``s`` the range of
speeds of the data). The feet are found for all points at once by bracketed Newton
(:func:`~continuum.roots.solve_increasing`).
"""

from __future__ import annotations

import numpy as np

from ._checks import as_points, optional_fraction, time_value
from .errors import BreakingError, ContinuumError
from .flux import CappedFlux, Flux
from .profiles import Profile
from .roots import solve_increasing
from .shock_time import shock_time

__all__ = ["characteristic_profile"]

XTOL = 1e-13  # foot tolerance, relative to max(|X|, profile width)


def characteristic_profile(
    flux: Flux,
    profile: Profile,
    x: np.ndarray,
    t: float,
    *,
    theta: float | None = None,
) -> np.ndarray:
    """Solution ``Y(x, t)`` by characteristics, valid for ``0 <= t <= T_s``.

    .. math::

        Y = Y_0\\big(X - T\\,f'(Y)\\big) \\quad\\Longleftrightarrow\\quad
        X = X_0 + T f'(Y_0(X_0)),\\; Y = Y_0(X_0)

    Parameters
    ----------
    flux : Flux
        Signed flux; both directions are handled.
    profile : Profile
        Smooth initial data (``Step`` has no classical characteristic solution: use
        :func:`~continuum.riemann.riemann` or :func:`~continuum.lax_oleinik.lax_oleinik`).
    x : array_like, any shape
        Positions ``X`` (continuum units), finite.
    t : float
        Time ``T >= 0`` (continuum units).
    theta : float, optional
        ``0 < theta < 1``: states below ``theta * profile.amplitude`` are carried at the
        speed of that level (a speed cap for tail-dominated data, ``p < 1`` with
        ``delta0 = 0``, whose unrestricted ``T_s`` is 0). The breaking check then uses
        the restricted ``T_s`` of :func:`shock_time` with the same ``theta``; values
        above the level are exact, values below it are tail values moved at a capped
        speed.

    Returns
    -------
    ndarray, shape of ``x``
        ``Y(x, t)``. Each foot satisfies the implicit equation to
        ``|dX0| <= 1e-13 max(|X|, |X0|, width)``, i.e. ``1e-12`` relative or better.

    Raises
    ------
    BreakingError
        If ``t > T_s`` (the characteristics have crossed); ``.shock_time`` holds ``T_s``.
    ContinuumError
        If a foot is not inside the bracket given by ``profile.bounds`` (wrong bounds).
    """
    if not isinstance(flux, Flux):
        raise TypeError(f"`flux` must be a Flux, got {type(flux).__name__}")
    if not isinstance(profile, Profile):
        raise TypeError(f"`profile` must be a Profile, got {type(profile).__name__}")
    if not profile.smooth:
        raise ValueError(
            f"`profile` must be smooth for characteristics, got a {type(profile).__name__} "
            f"with jumps at {profile.jumps}; use riemann() or lax_oleinik() for it"
        )
    x = as_points("x", x)
    t = time_value("t", t)
    theta = optional_fraction("theta", theta)
    if t == 0.0:
        return profile(x)
    if flux.convexity == "linear":  # p = 1: rigid translation at the constant speed
        return profile(x - t * float(flux.df(profile.bounds[1])))
    pred = shock_time(flux, profile, theta=theta)
    if t > pred.time:
        hint = f" ({pred.reason})" if pred.degenerate and theta is None else ""
        raise BreakingError(
            f"characteristics asked for at T = {t:g}, past the breaking time T_s = "
            f"{pred.time:.10g}{hint}; use lax_oleinik() for the entropy solution",
            shock_time=pred.time,
        )
    speed = flux if theta is None else CappedFlux(flux=flux, level=theta * profile.amplitude)
    s_lo, s_hi = speed.speed_range(*profile.bounds)

    flat = x.ravel()

    def fun(x0, _idx):
        y = profile(x0)
        dy = profile.derivative(x0)
        with np.errstate(invalid="ignore"):
            ds = np.where(dy == 0.0, 0.0, speed.d2f(y) * dy)
        return x0 + t * speed.df(y), 1.0 + t * ds

    guess = flat - t * speed.df(profile(flat))
    # positions are resolved relative to the largest term of X0 + T f' (a foot far
    # behind its point, X0 ~ -1e9 for X ~ 0, carries an ulp of 2e-7)
    scale = np.maximum(np.maximum(np.abs(flat), np.abs(guess)), profile.width)
    feet = solve_increasing(
        fun,
        flat,
        flat - t * s_hi,
        flat - t * s_lo,
        guess,
        xtol=XTOL * scale,
    )
    residual, _ = fun(feet, None)
    if np.any(np.abs(residual - flat) > 1e-9 * scale):
        raise ContinuumError(
            "characteristics: the speed bracket from `profile.bounds` "
            f"{profile.bounds} does not contain every foot; pass the true bounds"
        )
    return profile(feet).reshape(x.shape)
