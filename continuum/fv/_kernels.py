"""Compiled loops of the finite-volume schemes (numba), one per algorithm.

Measured on this machine (see ``benchmarks/continuum_bench.py``): numpy's SIMD ``np.power`` is
about 4x faster than numba's scalar ``x ** c``, so the flux ``f`` is evaluated by numpy
on whole arrays, while the reconstruction (limiters are scalar functions inlined into
the loop, ~2 ns per interface against ~30 ns for the numpy expressions) and the Osher
selection fused with the flux difference and the Runge-Kutta stage run here, in one
pass each instead of a dozen numpy temporaries.
"""

from __future__ import annotations

import numba as nb
import numpy as np

__all__ = ["muscl_states", "osher_faces", "osher_stage"]

_jit = nb.njit(cache=True, error_model="numpy")


@nb.njit(error_model="numpy")
def muscl_states(slope, ext: np.ndarray, q: np.ndarray) -> None:
    """Limited interface states from ``ext`` (n + 4 cells, two ghosts per side).

    ``q[0, j]`` and ``q[1, j]``, ``j = 0 .. n``, are ``qL`` and ``qR`` at the interface
    between ``ext[j + 1]`` and ``ext[j + 2]``: ``u -+ slope(a, b) / 2`` of each side.
    """
    m = q.shape[1]
    left = ext[1] - ext[0]
    mid = ext[2] - ext[1]
    s_left = 0.5 * slope(left, mid)
    for j in range(m):
        right = ext[j + 3] - ext[j + 2]
        s_right = 0.5 * slope(mid, right)
        q[0, j] = ext[j + 1] + s_left
        q[1, j] = ext[j + 2] - s_right
        s_left = s_right
        mid = right


@nb.njit(cache=True, error_model="numpy", inline="always")
def _osher(ql: float, qr: float, fl: float, fr: float) -> float:
    """``min(fl, fr)`` if ``ql <= qr`` else ``max(fl, fr)``; NaN if either is non-finite."""
    if (fl - fl) + (fr - fr) != 0.0:
        return np.nan
    if ql <= qr:
        return fl if fl <= fr else fr
    return fl if fl >= fr else fr


@_jit
def osher_stage(u: np.ndarray, prev: np.ndarray, ql: np.ndarray, qr: np.ndarray,
                fl: np.ndarray, fr: np.ndarray, lam: float, w: float):
    """One Shu-Osher stage with the Osher (Godunov) flux, in place on ``u``.

    ``F_j = min(fl, fr)`` where ``ql <= qr`` else ``max(fl, fr)`` (the formula of
    :func:`continuum.riemann.osher_flux`, on precomputed ``f`` values), then
    ``u_i <- w prev_i + (1 - w) (u_i - lam (F_{i+1} - F_i))``.

    Returns
    -------
    lo, hi : float
        Smallest and largest finite new state.
    bad : int
        Number of non-finite new states.
    """
    n = u.size
    lo, hi, bad = np.inf, -np.inf, 0
    face = _osher(ql[0], qr[0], fl[0], fr[0])
    for i in range(n):
        nxt = _osher(ql[i + 1], qr[i + 1], fl[i + 1], fr[i + 1])
        v = u[i] - lam * (nxt - face)
        if w != 0.0:
            v = w * prev[i] + (1.0 - w) * v
        u[i] = v
        face = nxt
        if v - v != 0.0:  # NaN or inf
            bad += 1
        else:
            lo = min(lo, v)
            hi = max(hi, v)
    return lo, hi, bad


@_jit
def osher_faces(ql: np.ndarray, qr: np.ndarray, fl: np.ndarray, fr: np.ndarray) -> np.ndarray:
    """The interface fluxes ``osher_stage`` uses, shape of ``ql`` (for tests)."""
    out = np.empty(ql.size)
    for j in range(ql.size):
        out[j] = _osher(ql[j], qr[j], fl[j], fr[j])
    return out


@nb.njit(error_model="numpy")
def wave_stage(slope, u: np.ndarray, ext: np.ndarray, fe: np.ndarray, lam: float,
               smax: float, upwind: int):
    """One step of LeVeque's high-resolution wave-propagation scheme, in place on ``u``.

    At the interface ``j`` between ``ext[j + 1]`` and ``ext[j + 2]`` (two ghosts per
    side): the jump ``W_j``, its speed ``s_j = (f_r - f_l) / W_j`` (``|s_j|`` capped at
    ``smax``, the CFL speed: the quotient of nearly equal states is cancellation noise),
    the Godunov flux plus the limited Lax-Wendroff correction

    .. math::

        F_j = F^{G}_j + \tfrac12 |s_j| (1 - \\lambda |s_j|)\\,
        \\mathrm{limiter}(W_{j - \\mathrm{upwind}}, W_j),

    ``upwind = +1`` for a right-moving flux (the upwind jump is ``W_{j-1}``), ``-1``
    otherwise. Returns ``(lo, hi, bad)`` as :func:`osher_stage`.
    """
    n = u.size
    lo, hi, bad = np.inf, -np.inf, 0
    face = 0.0
    for j in range(n + 1):
        a, b = j + 1, j + 2
        w = ext[b] - ext[a]
        flux = _osher(ext[a], ext[b], fe[a], fe[b])
        if w != 0.0:
            s = abs((fe[b] - fe[a]) / w)
            s = s if s < smax else smax
            w_up = ext[a] - ext[a - 1] if upwind > 0 else ext[b + 1] - ext[b]
            flux += 0.5 * s * (1.0 - lam * s) * slope(w_up, w)
        if j > 0:
            v = u[j - 1] - lam * (flux - face)
            u[j - 1] = v
            if v - v != 0.0:
                bad += 1
            else:
                lo = min(lo, v)
                hi = max(hi, v)
        face = flux
    return lo, hi, bad
