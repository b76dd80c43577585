"""Vectorized bracketed root finding for monotone scalar maps.

One kernel serves the characteristics (solve ``X0 + T df(Y0(X0)) = X``) and the
Hopf-Lax branches: Newton's method safeguarded by bisection inside a bracket that
shrinks at every step, applied to all points at once and only to the points that have
not converged. It cannot leave the bracket, so it converges for any continuous
increasing map; near a simple root it is quadratic.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .errors import ContinuumError

__all__ = ["solve_increasing"]


def solve_increasing(
    fun: Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]],
    target: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    x0: np.ndarray,
    *,
    xtol: np.ndarray | float,
    maxiter: int = 200,
) -> np.ndarray:
    """Solve ``F(x) = target`` elementwise for ``x`` in ``[lo, hi]``, ``F`` increasing.

    Parameters
    ----------
    fun : callable
        ``fun(x, index) -> (F, dF)``: the map and its derivative at ``x`` for the
        points ``index`` (so per-point data can be gathered); arrays of shape ``(k,)``.
    target, lo, hi, x0 : ndarray, shape (n,)
        Right-hand sides, brackets with ``F(lo) <= target <= F(hi)``, first guesses
        (moved to the bracket midpoint if outside).
    xtol : float or ndarray, shape (n,)
        Absolute tolerance on ``x``: a point stops when its Newton step or its bracket
        is shorter than ``xtol``, or its residual is exactly zero.
    maxiter : int
        Iteration cap; reaching it raises.

    Returns
    -------
    ndarray, shape (n,)

    Raises
    ------
    ContinuumError
        If some point has not converged after ``maxiter`` iterations.
    """
    x = np.array(x0, dtype=float, copy=True)
    lo = np.array(lo, dtype=float, copy=True)
    hi = np.array(hi, dtype=float, copy=True)
    target = np.asarray(target, dtype=float)
    tol = np.broadcast_to(np.asarray(xtol, dtype=float), x.shape)
    outside = ~((x >= lo) & (x <= hi))
    x[outside] = 0.5 * (lo[outside] + hi[outside])
    active = np.arange(x.size)
    for _ in range(maxiter):
        if active.size == 0:
            return x
        xa, la, ha = x[active], lo[active], hi[active]
        value, slope = fun(xa, active)
        r = value - target[active]
        la = np.where(r < 0.0, xa, la)
        ha = np.where(r > 0.0, xa, ha)
        with np.errstate(divide="ignore", invalid="ignore"):
            xn = xa - r / slope
        bad = ~((xn > la) & (xn < ha))
        xn = np.where(bad, 0.5 * (la + ha), xn)
        done = (np.abs(xn - xa) <= tol[active]) | (r == 0.0) | (ha - la <= tol[active])
        xn = np.where(r == 0.0, xa, xn)
        x[active], lo[active], hi[active] = xn, la, ha
        active = active[~done]
    if active.size:
        raise ContinuumError(
            f"bracketed Newton did not converge for {active.size} points in {maxiter} iterations"
        )
    return x
