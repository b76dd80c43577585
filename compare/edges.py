r"""Edges of a dispersive shock or a fan, measured in strain records over a time window.

The record is any ``(t, n, strain)``: a lattice run's contacts or a continuum field
sampled at ``X / eps``.  The wave starts at ``origin`` (the step's position, in the
units of ``n``) between a state ``left`` behind and ``right`` ahead.

**Dispersive shock** (:func:`measure_dsw`).  In ``z = s (y - right)``, ``s`` the sign
of ``left - right`` (so that the lead wave is a maximum of ``z`` for a compressive DSW
at p > 1 and for the decompressive one at p < 1 alike), at every snapshot:

* the *leading edge* is the foremost oscillation maximum above ``level |left - right|``
  (:func:`compare.dispersive.leading_peaks`, parabola-refined); the *lead amplitude* is
  its excursion from ``right``, the vertex of the Gaussian through the three samples at
  the peak (:func:`soliton_peak`: the parabola's vertex depends on where a narrow
  soliton sits between samples, by 4 % at a width of 1.5 sites; the Gaussian's by 1.4 %);
* the *trailing edge* is where the oscillation envelope vanishes: the half peak-to-trough
  heights ``a_j`` of the oscillations, taken from the lead backwards while
  ``a_j >= band[0] |left - right|``; the line through those with
  ``a_j <= band[1] |left - right|`` (at least ``TRAIL_POINTS``) is extrapolated to
  ``a = 0`` (the envelope is nearly linear in ``n / t`` there, so a plain threshold would
  bias the edge by the threshold over the envelope's slope, while small waves left
  behind by the start stay below ``band[0]``); the *trailing wavenumber* is ``2 pi``
  over the mean distance between those maxima (each parabola-refined);
* the *plateau* is the median strain between the wall and two wavelengths behind the
  trailing edge.

Each speed is the slope of a least-squares line through the positions at the times of
a window ``[f T, T]`` (``T`` the last time): the value is the fit over the first of
``windows``, ``stderr`` its standard error and ``spread`` the range of the slopes over
all ``windows`` (a drift as the train forms shows as spread).

The lead amplitude and the trailing wavenumber tend to constants as the train forms;
each is fitted over the same windows by ``a + c t^(-q)`` (:func:`fit_asymptote`,
``q = ASYMPTOTE_EXPONENT = 1``): the asymptote ``a``, its standard error, the spread
of ``a`` over the windows, the value measured at the last time and the fitted curve
there.  The lead amplitude's fit also takes out the error of reading a peak off samples,
an even periodic function of where the peak sits between them (``PHASE_HARMONICS``
cosines of that phase, zero with the peak on a sample).

**Fan** (:func:`measure_fan`).  In ``z = (y - left) / (right - left)``, the head is the
foremost crossing of ``1 - threshold`` and the tail the rearmost crossing of
``threshold`` (linear interpolation between samples), fitted as above; the exact fan's
crossings of the same levels (:func:`continuum.whitham.fan_profile`) are their
predictions, and the relative L1 distance of the profile to the exact fan over the fan's
width is given at every time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._checks import in_range, integer, positive, real
from .dispersive import leading_peaks

__all__ = ["ASYMPTOTE_EXPONENT", "AsymptoteFit", "DSWEdges", "EdgeFit", "FanEdges",
           "fit_asymptote", "fit_edge", "measure_dsw", "measure_fan", "measure_front",
           "soliton_peak", "trailing_edge"]

#: Oscillations fitted to extrapolate the envelope to zero at the trailing edge.
TRAIL_POINTS = 3
#: Half peak-to-trough heights (fractions of the jump) whose line gives the trailing
#: edge: on KdV's exact modulated train the extrapolation from (0.1, 0.3) misses the
#: harmonic edge by 0.17 % of the train's width.
BAND = (0.1, 0.3)
#: Default fit windows: the fraction of the last time where each fit starts.
WINDOWS = (0.5, 0.4, 0.6)
#: The exponent ``q`` of the approach ``a + c t^(-q)`` of the lead amplitude and the
#: trailing wavenumber to their asymptotes.  Measured on the chain (docs/atlas.md): a
#: free ``q`` fitted over ``[0.1 T, T]`` of runs two to four times the atlas's length
#: comes out 0.95-1.0 at ``p = 1.5``, ``D/d0 = 0.3`` and 1, and with ``q = 1`` the
#: asymptote fitted on ``[T/2, T]`` stays within its standard error as ``T`` doubles,
#: while ``q = 1/2`` drifts by many standard errors.
ASYMPTOTE_EXPONENT = 1.0
#: Harmonics of the lead's sampling phase fitted with its amplitude (:func:`fit_asymptote`).
PHASE_HARMONICS = 2


@dataclass(frozen=True)
class EdgeFit:
    """A fitted speed: ``value`` over the main window, its ``stderr``, and the ``spread``
    (max - min) of the slopes over every window."""

    value: float
    stderr: float
    spread: float


def _line(t: np.ndarray, x: np.ndarray) -> tuple[float, float]:
    use = np.isfinite(x)
    t, x = t[use], x[use]
    if t.size < 2 or np.ptp(t) == 0:
        return math.nan, math.nan
    coef, res, *_ = np.polyfit(t, x, 1, full=True)
    if t.size > 2:
        sxx = float(np.sum((t - t.mean()) ** 2))
        resid = x - np.polyval(coef, t)
        stderr = math.sqrt(float(np.sum(resid ** 2)) / (t.size - 2) / sxx)
    else:
        stderr = math.nan
    return float(coef[0]), stderr


def fit_edge(t, position, windows=WINDOWS) -> EdgeFit:
    """The speed of ``position(t)`` over the windows ``[f T, T]``, ``f`` in ``windows``
    (module docstring); nan where fewer than two finite positions fall in a window."""
    t, position = np.asarray(t, float), np.asarray(position, float)
    windows = _windows(windows)
    end = float(np.max(t)) if t.size else 0.0
    fits = [_line(t[t >= f * end], position[t >= f * end]) for f in windows]
    slopes = np.array([s for s, _ in fits])
    spread = float(np.ptp(slopes)) if np.all(np.isfinite(slopes)) else math.nan
    return EdgeFit(value=fits[0][0], stderr=fits[0][1], spread=spread)


@dataclass(frozen=True)
class AsymptoteFit:
    """A quantity tending to a constant as ``t -> inf``, fitted by ``a + c t^(-q)``
    (:func:`fit_asymptote`).

    Attributes
    ----------
    asymptote : float
        ``a`` over the main window.
    stderr : float
        Its standard error (from the residuals' scatter about the fitted curve).
    spread : float
        Range (max - min) of ``a`` over every window.
    last : float
        The value measured at the last time with a finite value.
    at_last : float
        The fitted curve at that time, ``a + c T^(-q)`` (with a phase: at phase 0, free
        of the sampling error).
    exponent : float
        ``q``.
    harmonics : int
        Harmonics of the sampling phase fitted (0 without a phase).
    """

    asymptote: float
    stderr: float
    spread: float
    last: float
    at_last: float
    exponent: float
    harmonics: int = 0


def _design(t: np.ndarray, q: float, phase, harmonics: int) -> np.ndarray:
    cols = [np.ones_like(t), t ** (-q)]
    if phase is not None:
        cols += [np.cos(2 * math.pi * k * phase) - 1 for k in range(1, harmonics + 1)]
    return np.column_stack(cols)


def _asymptote(t: np.ndarray, y: np.ndarray, q: float, phase, harmonics: int
               ) -> tuple[float, float, float]:
    """``(a, stderr(a), c)`` of the least-squares ``a + c t^(-q) [+ phase terms]``
    through the finite ``y``; nan with fewer than two points beyond the parameters.
    Phase harmonics that the phases seen do not determine (a phase that hardly varies:
    its cosines are constant, so a constant's share cannot be told from ``a``) are
    dropped, highest first."""
    use = np.isfinite(y) & (t > 0)
    if phase is not None:
        use &= np.isfinite(phase)
        phase = phase[use]
    t, y = t[use], y[use]
    for h in range(harmonics, -1, -1):
        design = _design(t, q, phase, h)
        if t.size < design.shape[1] + 2 or np.ptp(t) == 0:
            continue
        scale = np.max(np.abs(design), axis=0)
        if np.any(scale == 0) or np.linalg.cond(design / scale) > _ILL_CONDITIONED:
            continue
        coef, *_ = np.linalg.lstsq(design, y, rcond=None)
        resid = y - design @ coef
        var = float(resid @ resid) / (t.size - design.shape[1])
        cov = var * np.linalg.inv(design.T @ design)
        return float(coef[0]), math.sqrt(max(float(cov[0, 0]), 0.0)), float(coef[1])
    return math.nan, math.nan, math.nan


#: Condition number (of the column-scaled design) beyond which a fit's terms are
#: taken as undetermined.
_ILL_CONDITIONED = 1e8


def fit_asymptote(t, values, windows=WINDOWS, exponent: float = ASYMPTOTE_EXPONENT,
                  phase=None, harmonics: int = PHASE_HARMONICS) -> AsymptoteFit:
    """The limit as ``t -> inf`` of ``values(t)``, fitted by ``a + c t^(-exponent)`` over
    the windows ``[f T, T]``, ``f`` in ``windows`` (the windows of :func:`fit_edge`).

    The model is linear in its coefficients: a least-squares fit whose standard error of
    ``a`` is ``sqrt(s^2 [(X^T X)^-1]_00)``, ``s^2`` the residual variance on ``N - m``
    degrees of freedom (``m`` coefficients); it grows with the extrapolation from
    ``[f T, T]`` to ``t = inf`` (about 3.4 times the scatter over ``sqrt(N)`` for
    ``f = 1/2``, ``q = 1``).

    ``phase`` (per time, in ``[-1/2, 1/2]``): where the measured peak sits between two
    samples, in sample spacings.  A peak value read off samples is exact at phase 0 (the
    peak on a sample) and off by an even, periodic function of the phase elsewhere
    (:func:`soliton_peak`); the terms ``b_k (cos(2 pi k phase) - 1)``,
    ``k = 1 .. harmonics``, take it out of the fit, so that ``a`` is the value at phase
    0 and a phase that drifts slowly over the snapshots (an alias of the lead's motion)
    does not bias it.  nan where fewer than ``m + 2`` finite values (at ``t > 0``) fall
    in the main window.

    Parameters
    ----------
    t, values : array_like, shape (n_t,)
    windows : sequence of float
        Fractions ``0 <= f < 1`` of the last time.
    exponent : float
        ``q > 0``.
    phase : array_like, shape (n_t,), optional
    harmonics : int
        ``>= 1``, used with ``phase``.
    """
    t, values = np.asarray(t, float), np.asarray(values, float)
    if t.shape != values.shape or t.ndim != 1:
        raise ValueError(f"`values` has shape {values.shape}; expected that of `t`, "
                         f"{t.shape}, one-dimensional")
    q = positive("exponent", exponent)
    windows = _windows(windows)
    if phase is not None:
        harmonics = integer("harmonics", harmonics, 1, 8)
        phase = np.asarray(phase, float)
        if phase.shape != t.shape:
            raise ValueError(f"`phase` has shape {phase.shape}; expected that of `t`, "
                             f"{t.shape}")
    else:
        harmonics = 0
    end = float(np.max(t)) if t.size else 0.0
    fits = [_asymptote(t[t >= f * end], values[t >= f * end], q,
                       None if phase is None else phase[t >= f * end], harmonics)
            for f in windows]
    values_a = np.array([a for a, _, _ in fits])
    spread = float(np.ptp(values_a)) if np.all(np.isfinite(values_a)) else math.nan
    finite = np.flatnonzero(np.isfinite(values) & (t > 0))
    last = float(values[finite[-1]]) if finite.size else math.nan
    a, err, c = fits[0]
    at_last = a + c * float(t[finite[-1]]) ** (-q) if finite.size else math.nan
    return AsymptoteFit(asymptote=a, stderr=err, spread=spread, last=last, at_last=at_last,
                        exponent=q, harmonics=harmonics)


def soliton_peak(z: np.ndarray, j: int) -> float:
    """The peak value of the Gaussian through the samples ``j - 1, j, j + 1`` of ``z``
    (``z[j]`` a local maximum above the baseline 0): the vertex of the parabola through
    ``ln z``, evenly spaced samples.

    A narrow soliton's value at its sample nearest the peak, or a parabola's vertex,
    depends on where the peak sits between samples; the Gaussian's vertex much less.
    Over every sub-site position, relative errors: ``sech^2`` of width ``w`` sites
    (the long-wave soliton) -1.4 % to 0 at ``w = 1.5``, -0.1 % to 0 at ``w = 3`` (the
    parabola: -4.4 % and -0.4 %); the Toda soliton of peak 1.37 -2.0 % to 0 (parabola
    -12.6 %); a ``cos^4`` compact wave of half-width 2.5 sites (the sonic vacuum's at
    ``p = 1.5``) 0 to +4.1 % (parabola -9.5 %).  Falls back to the parabola's vertex
    where a sample is not above the baseline or ``ln z`` is not concave there."""
    zm, z0, zp = float(z[j - 1]), float(z[j]), float(z[j + 1])
    c = zm - 2 * z0 + zp
    parabola = z0 - (zm - zp) ** 2 / (8 * c) if c < 0 else z0
    if min(zm, z0, zp) <= 0:
        return parabola
    lm, l0, lp = math.log(zm), math.log(z0), math.log(zp)
    cl = lm - 2 * l0 + lp
    return math.exp(l0 - (lm - lp) ** 2 / (8 * cl)) if cl < 0 else parabola


def _windows(windows) -> tuple[float, ...]:
    windows = tuple(real("windows", f) for f in windows)
    if not windows or not all(0 <= f < 1 for f in windows):
        raise ValueError(f"`windows` must be fractions 0 <= f < 1 of the last time, got "
                         f"{windows!r}")
    return windows


def _checked(t, n, strain, left, right):
    t = np.asarray(t, float)
    n = np.asarray(n, float)
    strain = np.atleast_2d(np.asarray(strain, float))
    if strain.shape != (t.size, n.size):
        raise ValueError(f"`strain` has shape {strain.shape}; expected (len(t), len(n)) = "
                         f"({t.size}, {n.size})")
    left, right = real("left", left), real("right", right)
    if left == right:
        raise ValueError(f"`left` and `right` must differ, got both {left!r}")
    return t, n, strain, left, right


def _fraction(name: str, value, lo: float = 0.0, hi: float = 1.0) -> float:
    return in_range(name, value, lo, hi, lo_open=True)


def _extrema(z: np.ndarray, stop: int) -> tuple[np.ndarray, np.ndarray]:
    """Indices of the local maxima and minima of ``z[:stop + 1]``."""
    inner = z[1:stop]
    left, right = z[:stop - 1], z[2:stop + 1]
    maxima = np.flatnonzero((inner > left) & (inner >= right)) + 1
    minima = np.flatnonzero((inner < left) & (inner <= right)) + 1
    return maxima, minima


def _refined(z: np.ndarray, n: np.ndarray, j: np.ndarray) -> np.ndarray:
    """Positions of the maxima ``z[j]`` refined by the parabola through their three
    samples (on evenly spaced ``n``): sub-site positions, so that the spacing of a few
    maxima is not rounded to whole sites."""
    c = z[j - 1] - 2 * z[j] + z[j + 1]
    shift = np.where(c < 0, 0.5 * (z[j - 1] - z[j + 1]) / np.where(c < 0, c, -1.0), 0.0)
    step = n[np.minimum(j + 1, n.size - 1)] - n[j]
    return n[j] + shift * step


def trailing_edge(z: np.ndarray, n: np.ndarray, lead_index: int, band: tuple[float, float]
                  ) -> tuple[float, float, float]:
    """One snapshot's trailing edge (module docstring): ``(position, wavenumber,
    plateau_end)`` from ``z`` whose lead maximum is at ``lead_index``; nan if fewer than
    ``TRAIL_POINTS`` oscillations fall in the amplitude ``band``."""
    maxima, minima = _extrema(z, lead_index)
    if maxima.size == 0 or minima.size == 0:
        return math.nan, math.nan, math.nan
    # each maximum paired with the minimum just behind it
    behind = np.searchsorted(minima, maxima) - 1
    ok = behind >= 0
    maxima, troughs = maxima[ok], minima[behind[ok]]
    amp = 0.5 * (z[maxima] - z[troughs])
    keep = 0
    for a in amp[::-1]:  # from the lead backwards, while the envelope stands
        if a < band[0]:
            break
        keep += 1
    first = maxima.size - keep
    sel = np.arange(first, maxima.size)[amp[first:] <= band[1]]
    if sel.size < TRAIL_POINTS:
        return math.nan, math.nan, math.nan
    x = 0.5 * (n[maxima[sel]] + n[troughs[sel]])
    slope, icpt = np.polyfit(x, amp[sel], 1)
    pos = min(-icpt / slope, float(x[0])) if slope > 0 else float(x[0])
    gap = float(np.mean(np.diff(_refined(z, n, maxima[sel]))))
    k = 2 * math.pi / gap if gap > 0 else math.nan
    return float(pos), k, float(pos - 2 * gap)


@dataclass(frozen=True)
class DSWEdges:
    """A measured dispersive shock (module docstring).

    Attributes
    ----------
    leading, trailing : EdgeFit
        Edge speeds, in units of ``n`` per unit time.
    lead_amplitude : float
        The lead wave's excursion from ``right`` at the last time (signed).
    lead_amplitude_spread : float
        Range of that excursion over the main window (it grows as the train forms).
    trailing_wavenumber : float
        Median over the main window (radians per unit of ``n``).
    plateau : float
        Median strain behind the train at the last time.
    t, lead_position, trail_position, lead_excursion, trail_wavenumber : ndarray
        The per-snapshot measurements (nan where none).
    lead_phase : ndarray
        Where the lead's peak sits between samples, in sample spacings (in [-1/2, 1/2]).
    window : tuple[float, float]
        The main window ``(t_from, t_to)``.
    lead_amplitude_fit, trailing_wavenumber_fit : AsymptoteFit
        The lead excursion (signed; its sampling phase fitted out) and the trailing
        wavenumber extrapolated to ``t -> inf`` over the windows (:func:`fit_asymptote`).
    """

    leading: EdgeFit
    trailing: EdgeFit
    lead_amplitude: float
    lead_amplitude_spread: float
    trailing_wavenumber: float
    plateau: float
    t: np.ndarray
    lead_position: np.ndarray
    trail_position: np.ndarray
    lead_excursion: np.ndarray
    window: tuple[float, float]
    trail_wavenumber: np.ndarray
    lead_phase: np.ndarray
    lead_amplitude_fit: AsymptoteFit
    trailing_wavenumber_fit: AsymptoteFit


def measure_dsw(t, n, strain, left: float, right: float, *, level: float = 0.5,
                band=BAND, windows=WINDOWS) -> DSWEdges:
    """Measure the edges of a dispersive shock from ``left`` to ``right``.

    Parameters
    ----------
    t : array_like, shape (n_t,)
    n : array_like, shape (n_c,)
        Increasing positions (contacts, or ``X / eps``).
    strain : array_like, shape (n_t, n_c)
    left, right : float
        The states behind and ahead.
    level : float
        Lead maxima count from ``level |left - right|`` above ``right``, ``0 < level < 2``.
    band : (float, float)
        The half peak-to-trough heights, as fractions of ``|left - right|``, whose
        line is extrapolated to the trailing edge, ``0 < band[0] < band[1] < 1``.
    windows : sequence of float
        Fit windows (:func:`fit_edge`).
    """
    t, n, strain, left, right = _checked(t, n, strain, left, right)
    level = _fraction("level", level, 0.0, 2.0)
    if isinstance(band, str | bytes) or len(band) != 2:
        raise TypeError(f"`band` must be a pair (lo, hi), got {band!r}")
    lo, hi = _fraction("band[0]", band[0]), _fraction("band[1]", band[1])
    if not lo < hi:
        raise ValueError(f"`band` must satisfy band[0] < band[1], got {band!r}")
    sign, jump = math.copysign(1.0, left - right), abs(left - right)
    z = sign * (strain - right)
    pos, amp, _ = leading_peaks(z, n, level * jump)
    phase = np.full(t.size, np.nan)
    for i in np.flatnonzero(np.isfinite(pos)):  # the lead's peak, Gaussian-refined
        j = min(max(int(np.argmin(np.abs(n - pos[i]))), 1), n.size - 2)
        if z[i, j] >= max(z[i, j - 1], z[i, j + 1]):  # the sample at the maximum
            amp[i] = soliton_peak(z[i], j)
            phase[i] = (pos[i] - n[j]) / (n[j + 1] - n[j])
    trail = np.full(t.size, np.nan)
    wave = trail.copy()
    plateau_end = trail.copy()
    for i, zi in enumerate(z):
        if not np.isfinite(pos[i]):
            continue
        lead = int(np.searchsorted(n, pos[i]))
        lead = min(max(lead, 2), n.size - 2)
        trail[i], wave[i], plateau_end[i] = trailing_edge(zi, n, lead, (lo * jump, hi * jump))
    fits = (fit_edge(t, pos, windows), fit_edge(t, trail, windows))
    t_from = float(windows[0]) * float(np.max(t))
    main = t >= t_from
    amps = amp[main & np.isfinite(amp)]
    plateau = math.nan
    if np.isfinite(plateau_end[-1]):
        behind = n < plateau_end[-1]
        behind[:3] = False  # the wall's first contacts
        if behind.any():
            plateau = float(np.median(strain[-1, behind]))
    waves = wave[main & np.isfinite(wave)]
    excursion = sign * amp
    return DSWEdges(
        leading=fits[0], trailing=fits[1],
        lead_amplitude=sign * float(amp[-1]) if np.isfinite(amp[-1]) else math.nan,
        lead_amplitude_spread=float(np.ptp(amps)) if amps.size else math.nan,
        trailing_wavenumber=float(np.median(waves)) if waves.size else math.nan,
        plateau=plateau, t=t, lead_position=pos, trail_position=trail,
        lead_excursion=excursion, window=(t_from, float(np.max(t))), trail_wavenumber=wave,
        lead_phase=phase,
        lead_amplitude_fit=fit_asymptote(t, excursion, windows, phase=phase),
        trailing_wavenumber_fit=fit_asymptote(t, wave, windows))


@dataclass(frozen=True)
class FanEdges:
    """A measured fan (module docstring).

    Attributes
    ----------
    head, tail : EdgeFit
        Speeds of the ``1 - threshold`` and ``threshold`` crossings.
    head_exact, tail_exact : float
        The exact fan's speeds of the same crossings.
    t, l1 : ndarray
        Times and the relative L1 distance to the exact fan at each (nan at ``t = 0``).
    threshold : float
    """

    head: EdgeFit
    tail: EdgeFit
    head_exact: float
    tail_exact: float
    t: np.ndarray
    l1: np.ndarray
    threshold: float


def _crossing(n: np.ndarray, z: np.ndarray, value: float, from_front: bool) -> float:
    """Where ``z`` (rising from 0 behind to 1 ahead) crosses ``value``: the foremost
    crossing (``from_front``) or the rearmost, linearly interpolated; nan if none."""
    above = z >= value
    if from_front:
        cand = np.flatnonzero(~above[:-1] & above[1:])
        if cand.size == 0:
            return math.nan
        j = int(cand[-1])
    else:
        first = np.flatnonzero(above)
        if first.size == 0 or first[0] == 0:
            return math.nan
        j = int(first[0]) - 1
    z0, z1 = z[j], z[j + 1]
    frac = (value - z0) / (z1 - z0) if z1 != z0 else 0.5
    return float(n[j] + frac * (n[j + 1] - n[j]))


def measure_front(t, n, strain, left: float, right: float, *, level: float = 0.5,
                  windows=WINDOWS) -> EdgeFit:
    """The speed of a monotone front from ``left`` to ``right`` (a dispersionless
    model's shock): the foremost crossing of ``left + level (right - left)`` at every
    snapshot (linear interpolation), fitted as the edges above; ``0 < level < 1``."""
    t, n, strain, left, right = _checked(t, n, strain, left, right)
    level = _fraction("level", level)
    z = (strain - left) / (right - left)
    return fit_edge(t, np.array([_crossing(n, zi, level, True) for zi in z]), windows)


def measure_fan(t, n, strain, data, origin: float, *, threshold: float = 0.1,
                windows=WINDOWS) -> FanEdges:
    """Measure a fan of the step ``data`` (a :class:`continuum.whitham.RiemannData` with
    ``wave == "fan"``) started at ``origin`` (module docstring)."""
    from continuum.whitham import fan_profile, sound_speed

    t, n, strain, left, right = _checked(t, n, strain, data.left, data.right)
    threshold = _fraction("threshold", threshold, 0.0, 0.5)
    origin = real("origin", origin)
    z = (strain - left) / (right - left)
    head = np.array([_crossing(n, zi, 1 - threshold, True) for zi in z])
    tail = np.array([_crossing(n, zi, threshold, False) for zi in z])
    y_head = left + (1 - threshold) * (right - left)
    y_tail = left + threshold * (right - left)
    head_exact = float(sound_speed(data.p, data.delta0, y_head))
    tail_exact = float(sound_speed(data.p, data.delta0, y_tail))
    width = data.c_right - data.c_left
    l1 = np.full(t.size, np.nan)
    dn = float(np.mean(np.diff(n)))
    for i, ti in enumerate(t):
        if ti > 0:
            exact = fan_profile(data, (n - origin) / ti)
            l1[i] = float(np.sum(np.abs(strain[i] - exact)) * dn
                          / (abs(right - left) * width * ti))
    return FanEdges(head=fit_edge(t, head, windows), tail=fit_edge(t, tail, windows),
                    head_exact=head_exact, tail_exact=tail_exact, t=t, l1=l1,
                    threshold=threshold)
