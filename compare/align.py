r"""Put a lattice run and a continuum field on the same points: :func:`align`.

The long-wave scaling of the paper relates the chain's contact index and time to the
continuum's coordinates,

.. math::

    X = \varepsilon n, \qquad T = \varepsilon t, \qquad y_n(t) \approx Y(X, T),

so the comparison happens on the lattice's own points: at each lattice snapshot ``t``
the continuum field must hold the time ``T = eps t`` (no interpolation in time), and its
strain is interpolated linearly in space to ``X = eps n``. The result, :class:`Aligned`,
is the input of every score in :mod:`compare.scores`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._checks import positive

__all__ = ["Aligned", "align", "align_arrays"]

#: Relative tolerance of the time match ``field.t == eps * run.t``.
TIME_RTOL = 1e-12
#: Values of ``outside``: what to do with lattice points beyond the field's centres.
OUTSIDE = ("raise", "nan")


def _readonly(a) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.flags.writeable = False
    return a


@dataclass(frozen=True, kw_only=True, eq=False)
class Aligned:
    r"""A lattice run and a continuum field on the same (t, n) points.

    Attributes
    ----------
    t : ndarray, shape (n_t,)
        Lattice times.
    T : ndarray, shape (n_t,)
        Continuum times ``eps * t``.
    n : ndarray, shape (n_c,)
        Contact indices.
    X : ndarray, shape (n_c,)
        Continuum positions ``eps * n``.
    lattice : ndarray, shape (n_t, n_c)
        Lattice strain :math:`y_n(t)`.
    continuum : ndarray, shape (n_t, n_c)
        Continuum strain :math:`Y(X, T)` at the same points (NaN where the field does
        not reach, if ``align(..., outside="nan")``).
    eps : float
        The long-wave scale, ``0 < eps < inf``.
    amplitude : float
        Reference strain of the relative scores, ``0 < amplitude < inf``: by default
        ``max |lattice|`` of the first snapshot (the initial pulse when the run's
        snapshots start at ``t = 0``).
    meta : dict
        Where the two sides came from (solver name, value kind, ...).
    """

    t: np.ndarray
    T: np.ndarray
    n: np.ndarray
    X: np.ndarray
    lattice: np.ndarray
    continuum: np.ndarray
    eps: float
    amplitude: float
    meta: dict = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        t, T, n, X = (_readonly(a) for a in (self.t, self.T, self.n, self.X))
        lat, con = _readonly(self.lattice), _readonly(self.continuum)
        if t.ndim != 1 or t.size == 0 or n.ndim != 1 or n.size == 0:
            raise ValueError(f"`t` and `n` must be non-empty 1-D arrays, got shapes "
                             f"{t.shape} and {n.shape}")
        if T.shape != t.shape or X.shape != n.shape:
            raise ValueError(f"`T` and `X` must have the shapes of `t` {t.shape} and `n` "
                             f"{n.shape}, got {T.shape} and {X.shape}")
        for name, a in (("lattice", lat), ("continuum", con)):
            if a.shape != (t.size, n.size):
                raise ValueError(f"`{name}` must have shape (n_t, n_c) = "
                                 f"{(t.size, n.size)}, got {a.shape}")
        if not np.all(np.isfinite(lat)):
            raise ValueError("`lattice` has non-finite values; allowed: finite strains")
        if np.any(np.isinf(con)):
            raise ValueError("`continuum` has infinite values; allowed: finite strains, "
                             "or NaN where the field does not reach")
        for name, a in (("t", t), ("n", n)):
            if not np.all(np.isfinite(a)) or np.any(np.diff(a) <= 0):
                raise ValueError(f"`{name}` must be finite and strictly increasing, got "
                                 f"{a[:6].tolist()}{' ...' if a.size > 6 else ''}")
        object.__setattr__(self, "eps", positive("eps", self.eps))
        object.__setattr__(self, "amplitude", positive("amplitude", self.amplitude))
        for name, a in (("t", t), ("T", T), ("n", n), ("X", X), ("lattice", lat),
                        ("continuum", con)):
            object.__setattr__(self, name, a)

    @property
    def residual(self) -> np.ndarray:
        """``lattice - continuum``, shape (n_t, n_c)."""
        return self.lattice - self.continuum

    @property
    def shape(self) -> tuple[int, int]:
        """``(n_t, n_c)``."""
        return self.lattice.shape

    def to_xarray(self):
        """An ``xarray.Dataset``: ``lattice``, ``continuum``, ``residual`` on dims (t, n).

        ``T`` and ``X`` are coordinates on ``t`` and ``n``; ``eps`` and ``amplitude`` attrs.
        """
        import json

        import xarray as xr

        dims = ("t", "n")
        data = {"lattice": (dims, np.array(self.lattice), {"long_name": "lattice strain y_n"}),
                "continuum": (dims, np.array(self.continuum),
                              {"long_name": "continuum strain Y(eps n, eps t)"}),
                "residual": (dims, self.residual, {"long_name": "lattice - continuum"})}
        coords = {"t": np.array(self.t), "n": np.array(self.n), "T": ("t", np.array(self.T)),
                  "X": ("n", np.array(self.X))}
        attrs = {"eps": self.eps, "amplitude": self.amplitude,
                 "meta": json.dumps(self.meta, default=str)}
        return xr.Dataset(data, coords=coords, attrs=attrs)


def _interpolate(x: np.ndarray, values: np.ndarray, X: np.ndarray, outside: str) -> np.ndarray:
    """Linear interpolation of each row of ``values`` (n_t, n_x) from ``x`` to ``X``."""
    span = max(abs(float(x[0])), abs(float(x[-1])), float(x[-1] - x[0]))
    slack = 1e-12 * span
    out = (X < x[0] - slack) | (X > x[-1] + slack)
    if np.any(out) and outside == "raise":
        bad = X[out]
        raise ValueError(
            f"{bad.size} lattice point(s) X = eps n lie outside the field's cell centres "
            f"[{x[0]:.6g}, {x[-1]:.6g}] (first: X = {bad[0]:.6g}); widen the continuum grid "
            "or pass `outside`='nan'")
    if x.size == 1:
        res = np.repeat(values[:, :1], X.size, axis=1)
    else:
        Xc = np.clip(X, x[0], x[-1])
        j = np.clip(np.searchsorted(x, Xc, side="right") - 1, 0, x.size - 2)
        w = (Xc - x[j]) / (x[j + 1] - x[j])
        res = values[:, j] * (1.0 - w) + values[:, j + 1] * w
    res[:, out] = np.nan
    return res


def align(run, field, eps: float, *, amplitude: float | None = None,
          outside: str = "raise") -> Aligned:
    r"""Sample a continuum field at a lattice run's points ``X = eps n``, ``T = eps t``.

    Parameters
    ----------
    run : lattice.LatticeRun
        ``t`` (n_t,), ``n`` (n_c,), ``strain`` (n_t, n_c).
    field : continuum.ContinuumField
        ``t`` must equal ``eps * run.t`` (relative tolerance ``1e-12``); ``x`` (n_x,)
        increasing cell centres, ``strain`` (n_t, n_x).
    eps : float
        Long-wave scale, ``0 < eps < inf``.
    amplitude : float, optional
        Reference strain of the relative scores; default ``max |run.strain[0]|``.
    outside : {"raise", "nan"}
        Lattice points beyond the field's first or last centre raise ``ValueError``
        (default) or get NaN.

    Returns
    -------
    Aligned

    Notes
    -----
    The continuum strain is the piecewise-linear interpolant of the field's cell values
    through the cell centres. Cell averages (``field.meta["values"] == "averages"``,
    the finite-volume default) are treated as values at the centres: the average differs
    from the centre value by :math:`\Delta x^2 Y''/24`, so the sampled field is
    second-order consistent with the exact one (its interpolation error is also
    :math:`O(\Delta x^2)`) wherever :math:`Y` is smooth. Point values
    (``"centers"``) are interpolated as they are.
    """
    _has("run", run, ("t", "n", "strain"), "a lattice.LatticeRun")
    _has("field", field, ("t", "x", "strain"), "a continuum.ContinuumField")
    eps = positive("eps", eps)
    if outside not in OUTSIDE:
        raise ValueError(f"`outside` must be one of {OUTSIDE}, got {outside!r}")
    t = np.asarray(run.t, dtype=float)
    T = eps * t
    ft = np.asarray(field.t, dtype=float)
    if ft.shape != T.shape:
        raise ValueError(
            f"the continuum field holds {ft.size} time(s) {ft.tolist()[:6]}, the lattice run "
            f"{T.size}: `field.t` must equal eps * run.t = {T.tolist()[:6]} (eps = {eps!r})")
    scale = float(np.max(np.abs(T), initial=0.0))
    bad = np.flatnonzero(np.abs(ft - T) > TIME_RTOL * scale)
    if bad.size:
        i = int(bad[0])
        raise ValueError(
            f"time mismatch: `field.t`[{i}] = {float(ft[i])!r} but eps * run.t[{i}] = "
            f"{float(T[i])!r} (eps = {eps!r}, run.t[{i}] = {float(t[i])!r}); solve the "
            f"continuum at T = eps * t (relative tolerance {TIME_RTOL:g})")
    x = np.asarray(field.x, dtype=float)
    if x.ndim != 1 or x.size == 0 or np.any(np.diff(x) <= 0):
        raise ValueError("`field.x` must be strictly increasing cell centres")
    X = eps * np.asarray(run.n, dtype=float)
    continuum = _interpolate(x, np.asarray(field.strain, dtype=float), X, outside)
    meta = {"continuum": {k: field.meta.get(k) for k in ("method", "values")
                          if k in getattr(field, "meta", {})},
            "outside": outside}
    return align_arrays(t, run.n, run.strain, continuum, eps, amplitude=amplitude, meta=meta)


def _has(name: str, value, attributes: tuple, what: str) -> None:
    """A ``TypeError`` naming the argument unless ``value`` has every attribute."""
    missing = [a for a in attributes if not hasattr(value, a)]
    if missing:
        shown = repr(value) if len(repr(value)) <= 60 else repr(value)[:57] + "..."
        raise TypeError(f"`{name}` must be {what} (with {', '.join(attributes)}), got "
                        f"{type(value).__name__} {shown}")


def align_arrays(t, n, lattice, continuum, eps: float, *, amplitude: float | None = None,
                 meta: dict | None = None) -> Aligned:
    """An :class:`Aligned` from arrays already on the same points (synthetic tests).

    Parameters
    ----------
    t : array_like, shape (n_t,)
        Lattice times.
    n : array_like, shape (n_c,)
        Contact indices.
    lattice, continuum : array_like, shape (n_t, n_c)
        The two strains.
    eps : float
        Long-wave scale, ``0 < eps < inf`` (gives ``T = eps t``, ``X = eps n``).
    amplitude : float, optional
        Reference strain; default ``max |lattice[0]|``.
    meta : dict, optional

    Returns
    -------
    Aligned
    """
    eps = positive("eps", eps)
    for name, a in (("t", t), ("n", n), ("lattice", lattice), ("continuum", continuum)):
        if np.iscomplexobj(a):
            raise TypeError(f"`{name}` is complex; allowed: real numbers")
    t = np.atleast_1d(np.asarray(t, dtype=float))
    n = np.atleast_1d(np.asarray(n, dtype=float))
    lattice = np.asarray(lattice, dtype=float)
    if amplitude is None:
        if lattice.ndim != 2 or lattice.shape[0] == 0:
            raise ValueError(f"`lattice` must have shape (n_t, n_c), got {lattice.shape}")
        amplitude = float(np.max(np.abs(lattice[0])))
        if not amplitude > 0.0:
            raise ValueError("`amplitude` defaults to max |lattice[0]|, which is 0; "
                             "pass `amplitude` (0 < amplitude < inf)")
    return Aligned(t=t, T=eps * t, n=n, X=eps * n, lattice=lattice, continuum=continuum,
                   eps=eps, amplitude=amplitude, meta=dict(meta or {}))
