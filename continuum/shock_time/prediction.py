"""Predicted breaking (shock) time of smooth or step initial data (paper eq. 13).

Characteristics ``X = X0 + T f'(Y0(X0))`` first cross at

.. math::

    T_s = -\\frac{1}{\\min_X \\frac{d}{dX} f'(Y_0(X))}
        = -\\frac{1}{\\min_X f''(Y_0(X))\\,Y_0'(X)},

with ``f'`` the signed speed, so one function covers both directions. The slope is
evaluated analytically. For :class:`~continuum.profiles.Sech` the minimization is
reduced to a 1-D function of ``z = b |X - X_c|`` on the breaking side; other smooth
profiles are searched on a grid over a domain scaled by their width, then refined by a
bounded scalar minimization, so nothing hangs on a grid guess.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from .._checks import optional_fraction, positive
from ..flux import Flux
from ..profiles import Profile, Sech, Step, _domain

__all__ = ["ShockPrediction", "shock_time"]

_GRID = 2049
_LOG_MAX = math.log(np.finfo(float).max)  # 709.78
_REACH = 40.0  # default search half-width, in profile widths


@dataclass(frozen=True, kw_only=True)
class ShockPrediction:
    """The predicted breaking of a continuum solution.

    Attributes
    ----------
    time : float
        ``T_s`` in continuum units, ``0 <= time <= inf`` (``inf``: no breaking).
    x0 : float or None
        Initial position ``X0`` of the characteristic that breaks first (None if none).
    position : float or None
        Breaking position ``X0 + f'(Y0(X0)) T_s`` (None if no breaking).
    degenerate : bool
        True when ``time`` is not a property of the data alone (tail-dominated
        ``p < 1, delta0 = 0``: it depends on the search domain or on ``theta``).
    reason : str or None
        Why the case is special (no breaking, degenerate, restricted), else None.
    theta : float or None
        The amplitude restriction used (min over ``Y0 >= theta * amplitude``), if any.
    """

    time: float
    x0: float | None = None
    position: float | None = None
    degenerate: bool = False
    reason: str | None = None
    theta: float | None = None

    def __post_init__(self) -> None:
        t = float(self.time)
        if math.isnan(t) or t < 0.0:
            raise ValueError(f"`time` must satisfy 0 <= time <= inf, got {self.time!r}")
        object.__setattr__(self, "time", t)

    def lattice_time(self, eps: float) -> float:
        """Lattice time ``t_s = T_s / eps`` for the long-wave scaling ``T = eps t``."""
        return self.time / positive("eps", eps)

    def to_dict(self) -> dict:
        """JSON-ready fields (non-finite times become None)."""
        return {
            "time": self.time if math.isfinite(self.time) else None,
            "x0": self.x0,
            "position": self.position,
            "degenerate": self.degenerate,
            "reason": self.reason,
            "theta": self.theta,
        }


def shock_time(
    flux: Flux,
    profile: Profile,
    *,
    theta: float | None = None,
    domain: tuple[float, float] | None = None,
) -> ShockPrediction:
    """Predict when and where the characteristics of ``profile`` first cross.

    .. math::

        T_s = -1 \\big/ \\min_{X} \\big[f''(Y_0(X))\\,Y_0'(X)\\big]

    Parameters
    ----------
    flux : Flux
        The signed flux (direction included).
    profile : Profile
        Initial data. ``Step`` data break at ``T = 0`` if compressive.
    theta : float, optional
        ``0 < theta < 1``: restrict the minimum to ``Y0 >= theta * profile.amplitude``
        (the amplitude-restricted variant for tail-dominated data).
    domain : tuple of float, optional
        ``(lo, hi)``: restrict the minimum to ``lo <= X <= hi``. Default: the whole
        line for ``Sech``, ``center +- 40 width`` for other profiles.

    Returns
    -------
    ShockPrediction

    Notes
    -----
    Degenerate cases are explicit: ``p = 1`` gives ``time = inf`` ("linear flux");
    ``p < 1`` with ``delta0 = 0`` and a decaying pulse is tail-dominated (the slope is
    unbounded in the tails, ``T_s -> 0``): ``degenerate=True``, ``time = 0`` on the
    whole line, the domain-dependent value with ``domain``, the restricted value with
    ``theta``. For ``Sech`` with ``delta0 = 0`` and ``p > 1`` the closed form is
    ``T_s = 2 / (|p-1| sqrt(p) a^((p-1)/2) b h*)`` with
    ``h* = sqrt(2/(p+1)) ((p-1)/(p+1))^((p-1)/4)`` (see ``docs/continuum.md``).
    """
    if not isinstance(flux, Flux):
        raise TypeError(f"`flux` must be a Flux, got {type(flux).__name__}")
    if not isinstance(profile, Profile):
        raise TypeError(f"`profile` must be a Profile, got {type(profile).__name__}")
    theta = optional_fraction("theta", theta)
    dom = None if domain is None else _domain(domain)
    if flux.convexity == "linear":
        return ShockPrediction(
            time=math.inf, reason="linear flux (p = 1): no breaking", theta=theta
        )
    if isinstance(profile, Step):
        return _step(flux, profile, theta)
    if isinstance(profile, Sech):
        return _sech(flux, profile, theta, dom)
    return _generic(flux, profile, theta, dom)


def _finish(flux, profile, x0, slope, theta, degenerate=False, reason=None) -> ShockPrediction:
    if not slope < 0.0:
        return ShockPrediction(
            time=math.inf, reason="no compressive part: characteristics never cross", theta=theta
        )
    t = -1.0 / slope
    pos = x0 + float(flux.df(profile(x0))) * t if math.isfinite(t) else None
    return ShockPrediction(
        time=t, x0=float(x0), position=pos, degenerate=degenerate, reason=reason, theta=theta
    )


def _step(flux: Flux, step: Step, theta) -> ShockPrediction:
    sl, sr = float(flux.df(step.left)), float(flux.df(step.right))
    # a vacuum state (p < 1 at delta0 + Y = 0) moves infinitely fast: flagged, since no
    # solver takes such data without the `theta` floor
    vacuum = flux.p < 1.0 and flux.delta0 + min(step.left, step.right) <= 0.0
    extra = ("; a state at delta0 + Y = 0 with p < 1 has infinite speed: solvers need "
             "`theta` or delta0 > 0") if vacuum else ""
    if sl > sr:
        return ShockPrediction(
            time=0.0, x0=step.at, position=step.at, theta=theta, degenerate=vacuum,
            reason="discontinuous compressive data: a shock from T = 0" + extra,
        )
    why = "constant data" if step.left == step.right else "rarefaction step: no breaking"
    return ShockPrediction(time=math.inf, reason=why + extra, theta=theta, degenerate=vacuum)


_TAIL = "tail-dominated (p < 1, delta0 = 0): the slope is unbounded in the tails, T_s -> 0"


def _sech(flux: Flux, prof: Sech, theta, dom) -> ShockPrediction:
    p, d0, a, b = flux.p, flux.delta0, prof.a, prof.b
    side = 1.0 if flux.direction * (p - 1.0) > 0 else -1.0  # +1: breaks at X > center
    tail = p < 1.0 and d0 == 0.0
    # admissible z = b * side * (X - center) >= 0 on the breaking side
    z_lo, z_hi = 0.0, math.inf
    if theta is not None:
        z_hi = math.acosh(1.0 / theta)
    if dom is not None:
        ends = sorted(side * b * (v - prof.center) for v in dom)
        z_lo, z_hi = max(z_lo, ends[0]), min(z_hi, ends[1])
        if not z_hi > z_lo:
            return ShockPrediction(
                time=math.inf, theta=theta, reason="no compressive part of the pulse in `domain`"
            )
    if tail and not math.isfinite(z_hi):
        return ShockPrediction(time=0.0, degenerate=True, theta=theta,
                               reason=_TAIL + "; pass `theta` or `domain`")
    if not math.isfinite(z_hi):  # past the point where the pulse is small against d0
        z_hi = _REACH + (max(0.0, math.log(2.0 * a / d0)) if d0 > 0.0 else 0.0)
    e = 0.5 * (p - 3.0)

    def neg_h(z):  # -log h(z), h = tanh(z) sech(z) (d0 + a sech z)^e: in logs, since
        z = np.asarray(z, dtype=float)  # h under- or overflows at large |e|
        s = Sech._sech(z)
        with np.errstate(divide="ignore"):
            return -(np.log(np.tanh(z)) + np.log(s) + e * np.log(d0 + a * s))

    z = np.linspace(z_lo, z_hi, _GRID)
    k = int(np.argmin(neg_h(z)))
    lo, hi = z[max(k - 1, 0)], z[min(k + 1, z.size - 1)]
    res = optimize.minimize_scalar(neg_h, bounds=(lo, hi), method="bounded",
                                   options={"xatol": 1e-12 * max(1.0, hi)})
    zs, hs = float(res.x), -float(res.fun)
    for edge in (lo, hi):  # the bounded method never evaluates the interval ends
        he = -float(neg_h(edge))
        if he > hs:
            zs, hs = float(edge), he
    log_slope = math.log(abs(p - 1.0) * math.sqrt(p) * a * b * 0.5) + hs  # log |slope|
    if log_slope < -_LOG_MAX:
        raise ValueError(
            f"`p` = {p:g}, `delta0` = {d0:g}, `a` = {a:g}, `b` = {b:g}: the predicted "
            f"T_s = 10^{-log_slope / math.log(10):.1f} overflows a float (the slope "
            "f''(Y0) Y0' underflows); allowed: parameters with T_s < 1e308 (a larger `a` "
            "or `delta0` for this `p`)")
    slope = -math.exp(min(log_slope, _LOG_MAX))
    x0 = prof.center + side * zs / b
    reason = None
    if tail:
        reason = _TAIL + "; time is the minimum restricted by `theta`/`domain`"
    elif zs == z_hi and (theta is not None or dom is not None):
        reason = "minimum on the edge of the restriction (`theta`/`domain`)"
    return _finish(flux, prof, x0, slope, theta, degenerate=tail, reason=reason)


def _generic(flux: Flux, prof: Profile, theta, dom) -> ShockPrediction:
    if dom is None:
        dom = (prof.center - _REACH * prof.width, prof.center + _REACH * prof.width)
    amp = prof.amplitude

    def slope(x):
        x = np.asarray(x, dtype=float)
        dy = prof.derivative(x)
        with np.errstate(invalid="ignore"):
            out = flux.d2f(prof(x)) * dy
        return np.where(dy == 0.0, 0.0, out)

    def admissible(x):
        return np.ones(np.shape(x), bool) if theta is None else np.asarray(prof(x)) >= theta * amp

    x = np.linspace(dom[0], dom[1], 4 * _GRID)
    g = np.where(admissible(x), slope(x), np.inf)
    k = int(np.argmin(g))
    if not g[k] < 0.0:
        return _finish(flux, prof, 0.0, 0.0, theta)
    lo, hi = x[max(k - 1, 0)], x[min(k + 1, x.size - 1)]
    # clip the refinement interval to the admissible set (Y0 >= theta amp)
    level = 0.0 if theta is None else theta * amp
    clipped = []
    if not admissible(lo):
        lo = optimize.brentq(lambda s: float(prof(s)) - level, lo, x[k], xtol=1e-14)
        clipped.append(lo)
    if not admissible(hi):
        hi = optimize.brentq(lambda s: float(prof(s)) - level, x[k], hi, xtol=1e-14)
        clipped.append(hi)
    res = optimize.minimize_scalar(lambda s: float(slope(s)), bounds=(lo, hi), method="bounded",
                                   options={"xatol": 1e-12 * max(1.0, abs(hi), abs(lo))})
    xs, gs = float(res.x), float(res.fun)
    for edge in (lo, hi):
        ge = float(slope(edge))
        if ge < gs:
            xs, gs = float(edge), ge
    on_edge = k in (0, x.size - 1)
    restricted = xs in clipped
    tail = flux.p < 1.0 and flux.delta0 == 0.0
    reason = None
    if on_edge:
        reason = ("minimum on the edge of the search domain: tail-dominated, T_s depends "
                  "on `domain`")
    elif restricted and tail:
        reason = _TAIL + "; time is the restricted minimum (set by `theta`)"
    elif restricted:
        reason = f"minimum on the amplitude restriction Y0 >= {theta} amplitude"
    degenerate = on_edge or (restricted and tail)
    return _finish(flux, prof, xs, gs, theta, degenerate=degenerate, reason=reason)
