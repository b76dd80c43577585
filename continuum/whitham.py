r"""Riemann data of the chain's long-wave limit and the predicted edges of its waves.

A strain step ``left`` (behind, ``n < n_0``) / ``right`` (ahead) on a chain precompressed
by ``delta0`` with the force law :math:`F(y) = [\delta_0 + y]^p` is, in the long-wave
(dispersionless) limit, the Lagrangian p-system :math:`y_t = -v_n`,
:math:`v_t = -F(y)_n` with sound speed :math:`c(y) = \sqrt{F'(\delta_0 + y)}`.  Moving the
part behind at the velocity :math:`V = \int_{right}^{left} c(s)\,ds` (the right-going
simple wave's Riemann invariant) leaves a single right-going wave:

* a **fan** when :math:`c(left) < c(right)` (the characteristics spread), exactly
  :math:`c(y) = n / t` between the tail speed ``c(left)`` and the head speed
  ``c(right)`` (the Burgers quasi-continuum has the same characteristic speed, so its
  fan is the same curve in these coordinates);
* a **dispersive shock** (DSW) when :math:`c(left) > c(right)`: for ``p > 1`` a
  compression, for ``p < 1`` a decompression (the roles of shock and fan swap).

Every prediction below is a pure function of ``(p, delta0, left, right)`` returning an
:class:`EdgePrediction`; :data:`PREDICTIONS` lists them by name with their model and
validity.  With :math:`\rho = c_-/c_+` (behind over ahead) and the right state's
sound speed :math:`c_+`:

``kdv``
    KdV / Whitham (Gurevich-Pitaevskii) about the state ahead: with
    :math:`a = (p-1)(left - right) / (2 (\delta_0 + right))`, leading
    :math:`c_+(1 + 2a/3)`, trailing :math:`c_+(1 - a)`, lead amplitude
    :math:`2|left - right|`, trailing wavenumber :math:`4\sqrt a`.  Error
    :math:`O(a^2)`.
``toda``
    The alpha-FPUT reduction (the force to second order about the state ahead) matched
    by the Toda law :math:`A(e^{b y} - 1)`, :math:`b = (p-1)/(\delta_0 + right)`; the
    Toda lattice's Whitham edges in closed form: with :math:`\rho = e^{b\,\Delta/2}`,
    leading :math:`2 c_+ \sinh(\tilde k/2)/\tilde k`, :math:`\cosh^2(\tilde k/4) = \rho`,
    lead amplitude :math:`(2/|b|)\ln(2\rho - 1)`, trailing :math:`c_+(2 - \rho)`,
    trailing wavenumber :math:`4\arccos\rho^{-1/2}`.  Valid while :math:`\rho \le 2`
    (beyond it the trailing wavenumber passes :math:`\pi`).
``fit_chain``
    El's DSW fitting on the chain's own linear dispersion
    :math:`\omega = 2 c(y) \sin(k/2)`: the same closed forms with the chain's
    :math:`\rho = c(left)/c(right)`; the lead amplitude from the long-wave solitary-wave
    relation :math:`s^2 A^2/2 = W(A)` (``W`` the potential about the state ahead).
``fit_longwave``
    DSW fitting on the regularized long-wave model,
    :math:`\omega^2 = c^2 k^2/(1 + k^2/12)`: with
    :math:`G(s) = s - 1 + \ln(2s/(1+s))`, trailing :math:`c_-/s^3` where
    :math:`G(s) = \ln\rho` (:math:`s \ge 1`, :math:`k_- = \sqrt{12(s^2-1)}`), leading
    :math:`c_+/\tilde s` where :math:`G(\tilde s) = -\ln\rho` (:math:`0 < \tilde s \le 1`);
    the lead amplitude from the model's exact solitary-wave relation
    :math:`s^2 A^2/2 = W(A)`.
``psystem_shock``, ``burgers_shock``
    The dispersionless answers: the p-system's Lax shock
    :math:`s^2 = (F(left) - F(right))/(left - right)` and the Burgers quasi-continuum's
    Rankine-Hugoniot speed; both edges at that one speed.
``fan``
    The exact rarefaction fan: head ``c(right)``, tail ``c(left)``.

The derivations are in the atlas chapter of the docs.  Speeds are in sites per unit
time, wavenumbers in radians per site, amplitudes in strain (the excursion of the lead
wave from the state ahead, its sign that of ``left - right``).  This module imports
nothing from ``lattice`` or ``compare``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ._checks import finite, in_set, positive

__all__ = ["PREDICTIONS", "EdgePrediction", "Prediction", "RiemannData", "fan_profile",
           "predict", "predict_all", "riemann_data", "sound_speed", "toda_lattice_edges"]

#: The two wave kinds of a one-wave Riemann problem.
WAVES = ("dsw", "fan")


def sound_speed(p: float, delta0: float, y) -> np.ndarray:
    """``c(y) = sqrt(p (delta0 + y)^(p-1))``: the long-wave sound speed at strain ``y``
    (``inf`` at zero compression for p < 1, 0 there for p > 1)."""
    x = np.maximum(delta0 + np.asarray(y, dtype=float), 0.0)
    with np.errstate(divide="ignore"):
        return np.sqrt(p * np.power(x, p - 1.0))


def _stress_potential(p: float, d: float, amp: float) -> float:
    """``W(A) = int_0^A (F(d + s) - F(d)) ds`` for ``F(x) = x^p``, ``d + A >= 0``."""
    return ((d + amp) ** (p + 1) - d ** (p + 1)) / (p + 1) - d ** p * amp


@dataclass(frozen=True, kw_only=True)
class RiemannData:
    """A one-wave strain step of the chain.

    Attributes
    ----------
    p, delta0 : float
        Exponent and precompression.
    left, right : float
        Strains behind and ahead of the step (compressions ``delta0 + left``,
        ``delta0 + right``, both ``>= 0``).
    wave : {"dsw", "fan"}
        ``"dsw"`` when ``c(left) > c(right)``, else ``"fan"``.
    c_left, c_right : float
        Sound speeds behind and ahead.
    velocity : float
        ``V = int_right^left c``: the velocity of the part behind relative to the part
        ahead (``> 0`` pushes, ``< 0`` pulls).
    ratio : float
        ``|left - right| / (delta0 + right)``: the jump over the compression ahead
        (``inf`` into the sonic vacuum).
    """

    p: float
    delta0: float
    left: float
    right: float
    wave: str
    c_left: float
    c_right: float
    velocity: float
    ratio: float

    @property
    def jump(self) -> float:
        """``left - right``."""
        return self.left - self.right

    @property
    def polarity(self) -> float:
        """``+1`` when the part behind is the more compressed, else ``-1``."""
        return 1.0 if self.left > self.right else -1.0


def riemann_data(p: float, delta0: float, left: float, right: float) -> RiemannData:
    """Validate a strain step and classify its wave (module docstring).

    Raises
    ------
    ValueError
        ``p`` not positive or equal to 1 (a linear chain has no nonlinear wave), a
        negative ``delta0``, a compression ``delta0 + left`` or ``delta0 + right`` below
        0, ``left == right``, or p < 1 with a zero compression (infinite sound speed).
    """
    p = positive("p", p)
    if p == 1.0:
        raise ValueError("`p` = 1.0 is the linear chain: a step there is carried without "
                         "change of shape, it makes neither a shock nor a fan; allowed: "
                         "0 < p < 1 or p > 1")
    delta0 = finite("delta0", delta0)
    if delta0 < 0:
        raise ValueError(f"`delta0` must be >= 0, got {delta0!r}")
    left, right = finite("left", left), finite("right", right)
    for name, y in (("left", left), ("right", right)):
        if delta0 + y < 0:
            raise ValueError(f"`{name}` = {y!r} is a tension beyond contact loss: "
                             f"allowed: {name} >= -delta0 = {-delta0!r}")
        if p < 1 and delta0 + y == 0:
            raise ValueError(f"`{name}` = {y!r} leaves zero compression at p = {p!r} < 1, "
                             f"where the sound speed is infinite; allowed: {name} > "
                             f"-delta0 = {-delta0!r}")
    if left == right:
        raise ValueError(f"`left` and `right` must differ (a step), got both {left!r}")
    cl, cr = (float(c) for c in sound_speed(p, delta0, [left, right]))
    alpha, q = 2.0 * math.sqrt(p) / (p + 1.0), (p + 1.0) / 2.0
    velocity = alpha * ((delta0 + left) ** q - (delta0 + right) ** q)
    d_right = delta0 + right
    ratio = abs(left - right) / d_right if d_right > 0 else math.inf
    return RiemannData(p=p, delta0=delta0, left=left, right=right,
                       wave="dsw" if cl > cr else "fan", c_left=cl, c_right=cr,
                       velocity=velocity, ratio=ratio)


@dataclass(frozen=True, kw_only=True)
class EdgePrediction:
    """The edges a theory predicts for one Riemann problem.

    Attributes
    ----------
    method : str
        The registry name.
    leading, trailing : float
        Edge speeds (sites per unit time); ``nan`` where the theory gives none.
    lead_amplitude : float
        Strain excursion of the lead wave from the state ahead (sign of
        ``left - right``); ``nan`` where not predicted.
    trailing_wavenumber : float
        Carrier wavenumber at the trailing (harmonic) edge, radians per site.
    valid : bool
        False outside the theory's stated range (the numbers are then still given
        when they exist, for the tables, but they are not a prediction).
    reason : str
        Why it is not valid ("" when it is).
    """

    method: str
    leading: float
    trailing: float
    lead_amplitude: float = math.nan
    trailing_wavenumber: float = math.nan
    valid: bool = True
    reason: str = ""


_NAN = math.nan


def _invalid(method: str, reason: str) -> EdgePrediction:
    return EdgePrediction(method=method, leading=_NAN, trailing=_NAN, valid=False,
                          reason=reason)


def _needs_dsw(method: str, data: RiemannData) -> EdgePrediction | None:
    if data.wave != "dsw":
        return _invalid(method, "a fan: no dispersive shock")
    if data.c_right == 0:
        return _invalid(method, "the state ahead is the sonic vacuum (no sound speed to "
                                "expand about)")
    return None


def _solitary_amplitude(data: RiemannData, speed: float) -> float:
    """The excursion ``A`` (sign of the jump) of the long-wave solitary wave of
    ``speed`` on the state ahead: ``speed^2 A^2 / 2 = W(A)``; nan if none exists."""
    p, d = data.p, data.delta0 + data.right
    sign = data.polarity

    def gap(mag: float) -> float:
        a = sign * mag
        return 2.0 * _stress_potential(p, d, a) / (a * a) - speed * speed

    if sign < 0:
        hi = d * (1.0 - 1e-12)
    else:
        hi = max(d, 1.0)
        while gap(hi) < 0 and hi < 1e12:
            hi *= 2.0
    # W(A) cancels to round-off for |A| << d: start the bracket at 1e-3 d (W's relative
    # error there ~1e-10)
    lo = 1e-3 * d if d > 0 else 1e-9 * hi
    if not (gap(lo) < 0 < gap(hi)):
        return _NAN
    return sign * brentq(gap, lo, hi, xtol=1e-14 * hi, rtol=1e-13)


def _discrete_edges(method: str, rho: float, c_plus: float, amplitude: float
                    ) -> EdgePrediction:
    """Leading and trailing edges of a DSW on ``omega = 2 c sin(k/2)`` with
    ``c_-/c_+ = rho`` (Toda and the chain alike)."""
    kt = 4.0 * math.acosh(math.sqrt(rho))
    leading = 2.0 * c_plus * math.sinh(kt / 2.0) / kt
    k_minus = 4.0 * math.acos(1.0 / math.sqrt(rho))
    valid = rho <= 2.0
    reason = "" if valid else (f"c_-/c_+ = {rho:.4g} > 2: the trailing wavenumber "
                               f"{k_minus:.4g} passes pi (binary oscillations behind)")
    return EdgePrediction(method=method, leading=leading, trailing=c_plus * (2.0 - rho),
                          lead_amplitude=amplitude, trailing_wavenumber=k_minus,
                          valid=valid, reason=reason)


def kdv_whitham(data: RiemannData) -> EdgePrediction:
    """KdV / Whitham edges about the state ahead (module docstring, ``kdv``)."""
    bad = _needs_dsw("kdv", data)
    if bad:
        return bad
    a = (data.p - 1.0) * data.jump / (2.0 * (data.delta0 + data.right))
    c = data.c_right
    return EdgePrediction(method="kdv", leading=c * (1 + 2 * a / 3), trailing=c * (1 - a),
                          lead_amplitude=2.0 * data.jump,
                          trailing_wavenumber=4.0 * math.sqrt(a),
                          valid=a <= 0.5, reason="" if a <= 0.5 else
                          f"a = (p-1) D / (2 d) = {a:.3g} > 0.5: beyond weak nonlinearity")


def toda_lattice_edges(a: float, b: float, left: float, right: float) -> EdgePrediction:
    """Whitham edges of the Toda lattice ``F(y) = a (e^{b y} - 1)`` for the step
    ``left > right`` (module docstring, ``toda``): ``c_+ = sqrt(a b e^{b right})``,
    ``rho = e^{b (left - right) / 2}``.  The lead is the Toda soliton whose speed and
    amplitude match the conjugate wavenumber at the leading edge."""
    a, b = positive("a", a), positive("b", b)
    left, right = finite("left", left), finite("right", right)
    if not left > right:
        raise ValueError(f"`left` must exceed `right` (a Toda DSW is compressive), got "
                         f"left = {left!r}, right = {right!r}")
    rho = math.exp(b * (left - right) / 2.0)
    c_plus = math.sqrt(a * b * math.exp(b * right))
    return _discrete_edges("toda", rho, c_plus, 2.0 / b * math.log(2.0 * rho - 1.0))


def toda_whitham(data: RiemannData) -> EdgePrediction:
    """Toda-lattice Whitham edges through the alpha-FPUT reduction (``toda``): the Toda
    law matching ``F`` to second order about the state ahead (mirrored, ``y -> -y``,
    for p < 1, whose Toda has ``b < 0``)."""
    bad = _needs_dsw("toda", data)
    if bad:
        return bad
    d = data.delta0 + data.right
    b = abs(data.p - 1.0) / d
    a = data.c_right ** 2 / b
    pred = toda_lattice_edges(a, b, abs(data.jump), 0.0)
    return EdgePrediction(method="toda", leading=pred.leading, trailing=pred.trailing,
                          lead_amplitude=data.polarity * pred.lead_amplitude,
                          trailing_wavenumber=pred.trailing_wavenumber, valid=pred.valid,
                          reason=pred.reason)


def fit_chain(data: RiemannData) -> EdgePrediction:
    """DSW fitting on the chain's discrete dispersion relation (``fit_chain``)."""
    bad = _needs_dsw("fit_chain", data)
    if bad:
        return bad
    rho = data.c_left / data.c_right
    pred = _discrete_edges("fit_chain", rho, data.c_right, _NAN)
    return EdgePrediction(method=pred.method, leading=pred.leading, trailing=pred.trailing,
                          lead_amplitude=_solitary_amplitude(data, pred.leading),
                          trailing_wavenumber=pred.trailing_wavenumber, valid=pred.valid,
                          reason=pred.reason)


def _g(s: float) -> float:
    return s - 1.0 + math.log(2.0 * s / (1.0 + s))


def fit_longwave(data: RiemannData) -> EdgePrediction:
    """DSW fitting on the regularized long-wave model's dispersion (``fit_longwave``)."""
    if data.wave != "dsw":
        return _invalid("fit_longwave", "a fan: no dispersive shock")
    trailing, k_minus = _NAN, _NAN
    if math.isfinite(data.c_left) and data.c_right > 0:
        log_rho = math.log(data.c_left / data.c_right)
        hi = 2.0
        while _g(hi) < log_rho:
            hi *= 2.0
        s = brentq(lambda x: _g(x) - log_rho, 1.0, hi, xtol=1e-15, rtol=1e-14)
        trailing, k_minus = data.c_left / s ** 3, math.sqrt(12.0 * (s * s - 1.0))
        target = -log_rho
        lo = 0.5
        while _g(lo) > target:
            lo /= 2.0
        st = brentq(lambda x: _g(x) - target, lo, 1.0, xtol=1e-16, rtol=1e-14)
        leading = data.c_right / st
    else:  # sonic vacuum ahead: G(st) -> ln st + ln 2 - 1, c_+ / st -> 2 c_- / e
        leading, trailing = 2.0 * data.c_left / math.e, 0.0
    amplitude = _solitary_amplitude(data, leading)
    return EdgePrediction(method="fit_longwave", leading=leading, trailing=trailing,
                          lead_amplitude=amplitude, trailing_wavenumber=k_minus)


def _shock(method: str, data: RiemannData, speed: float) -> EdgePrediction:
    if data.wave != "dsw":
        return _invalid(method, "a fan: no shock")
    return EdgePrediction(method=method, leading=speed, trailing=speed)


def psystem_shock(data: RiemannData) -> EdgePrediction:
    """The dispersionless p-system's Lax shock speed (both edges at it)."""
    d, p = data.delta0, data.p
    jump_f = (d + data.left) ** p - (d + data.right) ** p
    return _shock("psystem_shock", data, math.sqrt(jump_f / data.jump))


def burgers_shock(data: RiemannData) -> EdgePrediction:
    """The Burgers quasi-continuum's Rankine-Hugoniot speed (both edges at it)."""
    d, q = data.delta0, (data.p + 1.0) / 2.0
    alpha = 2.0 * math.sqrt(data.p) / (data.p + 1.0)
    jump_f = alpha * ((d + data.left) ** q - (d + data.right) ** q)
    return _shock("burgers_shock", data, jump_f / data.jump)


def fan(data: RiemannData) -> EdgePrediction:
    """The exact fan: head ``c(right)`` (leading), tail ``c(left)`` (trailing)."""
    if data.wave != "fan":
        return _invalid("fan", "a dispersive shock: no fan")
    return EdgePrediction(method="fan", leading=data.c_right, trailing=data.c_left)


def fan_profile(data: RiemannData, xi) -> np.ndarray:
    """The exact fan's strain at the similarity variable ``xi = n / t``: ``left`` behind
    the tail, ``right`` ahead of the head, and ``c(y) = xi`` between."""
    if data.wave != "fan":
        raise ValueError(f"`data` is a {data.wave!r}, not a fan; allowed: a step with "
                         "c(left) < c(right)")
    xi = np.asarray(xi, dtype=float)
    lo, hi = data.c_left, data.c_right
    inside = np.clip(xi, max(lo, 1e-300), hi)
    y = (inside * inside / data.p) ** (1.0 / (data.p - 1.0)) - data.delta0
    return np.where(xi <= lo, data.left, np.where(xi >= hi, data.right, y))


@dataclass(frozen=True, kw_only=True)
class Prediction:
    """A registered prediction: its name, the model it solves, where it holds."""

    name: str
    model: str
    waves: tuple[str, ...]
    validity: str
    func: Callable[[RiemannData], EdgePrediction]


#: name -> Prediction: every theory of the edges (module docstring).
PREDICTIONS: dict[str, Prediction] = {pr.name: pr for pr in (
    Prediction(name="kdv", model="KdV about the state ahead (Whitham / Gurevich-Pitaevskii)",
               waves=("dsw",), validity="weak jumps: error O(a^2), a = (p-1) D / (2 d)",
               func=kdv_whitham),
    Prediction(name="toda", model="Toda lattice matched to the alpha-FPUT reduction",
               waves=("dsw",), validity="d > 0 and c_-/c_+ <= 2 (trailing k <= pi)",
               func=toda_whitham),
    Prediction(name="fit_chain", model="DSW fitting, the chain's omega = 2 c sin(k/2)",
               waves=("dsw",), validity="d > 0 and c_-/c_+ <= 2 (trailing k <= pi)",
               func=fit_chain),
    Prediction(name="fit_longwave", model="DSW fitting, regularized long-wave model",
               waves=("dsw",), validity="the long-wave model's own DSW; any jump",
               func=fit_longwave),
    Prediction(name="psystem_shock", model="dispersionless p-system, Lax shock",
               waves=("dsw",), validity="no dispersion: one speed for both edges",
               func=psystem_shock),
    Prediction(name="burgers_shock", model="Burgers quasi-continuum, Rankine-Hugoniot",
               waves=("dsw",), validity="no dispersion: one speed for both edges",
               func=burgers_shock),
    Prediction(name="fan", model="exact rarefaction fan (p-system = Burgers here)",
               waves=("fan",), validity="exact for the dispersionless limit",
               func=fan),
)}


def predict(name: str, data: RiemannData) -> EdgePrediction:
    """The prediction ``name`` of :data:`PREDICTIONS` for ``data``."""
    in_set("name", name, tuple(PREDICTIONS))
    if not isinstance(data, RiemannData):
        raise TypeError(f"`data` must be a RiemannData (see riemann_data), got "
                        f"{type(data).__name__}")
    return PREDICTIONS[name].func(data)


def predict_all(data: RiemannData) -> dict[str, EdgePrediction]:
    """Every prediction that applies to ``data``'s wave kind, by name."""
    return {name: predict(name, data) for name, pr in PREDICTIONS.items()
            if data.wave in pr.waves}
