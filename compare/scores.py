r"""Scores of the discrepancy between a lattice run and its quasi-continuum.

Each score is a small frozen dataclass holding its parameters; calling it on an
:class:`~compare.align.Aligned` returns tidy records, a list of :class:`ScoreRecord`
(one per snapshot for the per-time scores, one for :class:`Onset`), with the
parameters in every record. :data:`SCORES` is the only list of scores;
:func:`get_score` builds one by name, :func:`evaluate` runs several and
:func:`records_to_table` turns records into plain rows for CSV or JSON.

With :math:`y_n(t)` the lattice strain, :math:`Y_n(t) = Y(\varepsilon n, \varepsilon t)`
the aligned continuum, :math:`r = y - Y` and :math:`A` the amplitude, the norms are

.. math::

    \ell_1 = \frac{1}{A\,|R|}\sum_{n \in R} |r_n|, \quad
    \ell_2 = \frac{1}{A}\Big(\frac{1}{|R|}\sum_{n \in R} r_n^2\Big)^{1/2}, \quad
    \ell_\infty = \frac{1}{A}\max_{n \in R} |r_n|,

over the pulse region :math:`R = \{n : |y_n| > \tau A \text{ or } |Y_n| > \tau A\}`
(``region_tol`` :math:`\tau = 10^{-3}`). The exact definitions of every score are in
``docs/scores.md``. Positions are in lattice units (contact index).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import asdict, dataclass, field
from numbers import Real
from typing import ClassVar

import numpy as np

from ._checks import in_range, integer, positive
from .align import Aligned
from .dispersive import fit_speed, leading_peaks
from .registries import resolve

__all__ = [
    "SCORES", "FrontPosition", "L1", "L2", "LeadAmplitude", "LeadSpeed", "Linf",
    "OscillationEnergy", "Onset", "PeakAmplitude", "PeakPosition", "Score", "ScoreRecord",
    "Shape", "Wavelength",
    "best_shift", "evaluate", "front_positions", "get_score", "oscillation_part",
    "peaks", "records_to_table", "robust_scores",
    "MEAN_NORMS", "MEAN_WINDOW", "POINTWISE_NORMS", "MeanL1", "MeanL2", "MeanLinf",
    "local_mean", "smearing_caveats",
]


# -- validation helpers ------------------------------------------------------------------
def _fraction(name: str, value: object, low_open: bool = False) -> float:
    return in_range(name, value, 0.0, 1.0, lo_open=low_open)


def _check_aligned(aligned: object) -> Aligned:
    if not isinstance(aligned, Aligned):
        raise TypeError(f"`aligned` must be a compare.align.Aligned (from align() or "
                        f"align_arrays()), got {type(aligned).__name__}")
    return aligned


# -- records -----------------------------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class ScoreRecord:
    """One value of one score.

    Attributes
    ----------
    score : str
        Registry name of the score.
    t : float
        Lattice time of the value (for ``onset``: the onset time, nan if never).
    T : float
        Continuum time ``eps * t``.
    value : float
        The score (nan where undefined, e.g. no maximum above zero).
    params : dict
        The score's parameters (always reported).
    extra : dict
        Side results: e.g. the ``shift`` of ``shape``, the two positions of
        ``peak_position``, the region size of the norms.
    """

    score: str
    t: float
    T: float
    value: float
    params: dict = field(default_factory=dict)
    extra: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """``{"score", "t", "T", "value", **params, **extra}`` (flat, one row)."""
        return {"score": self.score, "t": self.t, "T": self.T, "value": self.value,
                **self.params, **self.extra}


def records_to_table(records: Iterable[ScoreRecord], nan: object = None) -> list[dict]:
    """Flat rows ``{"score", "t", "T", "value", <params>, <extra>}`` for CSV or JSON.

    Parameters
    ----------
    records : iterable of ScoreRecord
    nan : object
        What replaces a non-finite float (default ``None``, JSON ``null``; pass
        ``float("nan")`` to keep NaN).

    Returns
    -------
    list of dict
        One row per record; numpy scalars become Python floats and ints.
    """
    def clean(v):
        if isinstance(v, np.generic):
            v = v.item()
        if isinstance(v, float) and not math.isfinite(v):
            return nan
        return v

    rows = []
    for rec in records:
        if not isinstance(rec, ScoreRecord):
            raise TypeError(f"`records` must hold ScoreRecord items, got {type(rec).__name__}")
        rows.append({k: clean(v) for k, v in rec.to_dict().items()})
    return rows


# -- base --------------------------------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class Score:
    """Base of every score.

    A new score must:

    1. set the class attribute ``name`` (lowercase snake_case, its :data:`SCORES` key);
    2. be a frozen keyword-only dataclass whose fields are its parameters, validated in
       ``__post_init__``;
    3. implement ``values(aligned) -> (value, extra)``: ``value`` of shape (n_t,) and
       ``extra`` a dict of (n_t,) arrays; or override ``__call__`` (one-record scores);
    4. set ``pointwise``: ``True`` (the default) when the value follows the strain
       profile sample by sample, so that it stops converging under dt refinement where
       the chain itself depends sensitively on its data (p < 1 with opening contacts,
       docs/hard-lattice.md); ``False`` only for a score measured to converge there.
    """

    name: ClassVar[str] = ""
    #: Follows the profile pointwise (no convergence in the sensitive regime); see 4.
    pointwise: ClassVar[bool] = True
    #: One record per snapshot (False: one record for the whole run, e.g. ``onset``).
    per_time: ClassVar[bool] = True

    def describe(self) -> dict:
        """The score's parameters."""
        return asdict(self)

    def values(self, aligned: Aligned) -> tuple[np.ndarray, dict]:  # pragma: no cover
        raise NotImplementedError

    def __call__(self, aligned: Aligned) -> list[ScoreRecord]:
        """One :class:`ScoreRecord` per snapshot of ``aligned``."""
        aligned = _check_aligned(aligned)
        value, extra = self.values(aligned)
        params = self.describe()
        return [
            ScoreRecord(score=self.name, t=float(aligned.t[i]), T=float(aligned.T[i]),
                        value=float(value[i]), params=params,
                        extra={k: np.asarray(v)[i].item() for k, v in extra.items()})
            for i in range(aligned.t.size)
        ]


# -- norms -------------------------------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class _Norm(Score):
    r"""A norm of the residual over the pulse region, relative to the amplitude.

    Parameters
    ----------
    region_tol : float
        ``0 <= region_tol < 1``: the region is where ``|lattice|`` or ``|continuum|``
        exceeds ``region_tol * amplitude`` (default ``1e-3``).
    """

    region_tol: float = 1e-3

    def __post_init__(self) -> None:
        object.__setattr__(self, "region_tol", _fraction("region_tol", self.region_tol))

    def region(self, aligned: Aligned) -> np.ndarray:
        """Pulse region, bool array of shape (n_t, n_c)."""
        level = self.region_tol * aligned.amplitude
        with np.errstate(invalid="ignore"):
            return (np.abs(aligned.lattice) > level) | (np.abs(aligned.continuum) > level)

    def values(self, aligned: Aligned) -> tuple[np.ndarray, dict]:
        region = self.region(aligned)
        size = region.sum(axis=1)
        err = np.where(region, np.abs(aligned.residual), 0.0)
        value = self._reduce(err, np.maximum(size, 1)) / aligned.amplitude
        return np.where(size > 0, value, 0.0), {"region_points": size}


@dataclass(frozen=True, kw_only=True)
class L1(_Norm):
    r"""Mean absolute residual over the region, relative to the amplitude.

    :math:`\ell_1 = \sum_{n \in R} |r_n| / (A |R|)` (0 for an empty region).
    """

    name: ClassVar[str] = "l1"

    @staticmethod
    def _reduce(err, size):
        return err.sum(axis=1) / size


@dataclass(frozen=True, kw_only=True)
class L2(_Norm):
    r"""Root-mean-square residual over the region, relative to the amplitude.

    :math:`\ell_2 = (\sum_{n \in R} r_n^2 / |R|)^{1/2} / A` (0 for an empty region).
    """

    name: ClassVar[str] = "l2"

    @staticmethod
    def _reduce(err, size):
        return np.sqrt((err**2).sum(axis=1) / size)


@dataclass(frozen=True, kw_only=True)
class Linf(_Norm):
    r"""Largest absolute residual over the region, relative to the amplitude.

    :math:`\ell_\infty = \max_{n \in R} |r_n| / A` (0 for an empty region).
    """

    name: ClassVar[str] = "linf"

    @staticmethod
    def _reduce(err, size):
        return err.max(axis=1)


# -- the locally averaged (Whitham-mean) comparison ---------------------------------------
#: Default ``window`` of the averaged norms, in contacts: at least one wavelength of the
#: trains seen past breaking at p = 1.5 (6 to 11 contacts; docs/scores.md, "Averaged
#: scores").
MEAN_WINDOW = 16


def _triangle(w: int) -> np.ndarray:
    """Weights ``(w - |j|) / w**2``, ``|j| < w``: the box of ``w`` applied twice."""
    j = np.arange(1 - w, w)
    return (w - np.abs(j)) / float(w * w)


def local_mean(strain, window: int) -> np.ndarray:
    r"""Centred local mean of each row: the triangular moving average of half-width ``window``.

    .. math::

        \bar y_n = \sum_{|j| < w} \frac{w - |j|}{w^2}\, y_{n+j},

    the centred box of ``w`` contacts applied twice (support ``2w - 1`` contacts). Like
    the box it returns the exact mean of an oscillation whose period divides ``w``, and
    of a linear profile; unlike the box, which lets up to 22 % of an oscillation of a
    shorter wavelength that does not divide ``w`` through, the triangle (the box's gain
    squared) lets through at most 4.8 % for ``w = 16`` (5.3 % for 8, 4.7 % for large
    ``w``), which matters for a wave train whose wavelength varies along it. Within
    ``w - 1`` contacts of a row's end the window shrinks symmetrically (half-width the
    distance to the end plus one), so it stays centred and the first and last points
    are their own mean. The mean is NaN within ``w - 1`` contacts of a
    NaN (a continuum value beyond a method's reach).

    Parameters
    ----------
    strain : array_like, shape (n_t, n_c) or (n_c,)
    window : int
        ``1 <= window`` and ``2 window - 1 <= n_c`` (``window = 1`` returns the rows).

    Returns
    -------
    ndarray, the shape of ``strain``
    """
    y = np.asarray(strain, dtype=float)
    rows = np.atleast_2d(y)
    nc = rows.shape[1]
    w = _mean_window(window, nc)
    bad = np.isnan(rows)
    filled = np.where(bad, 0.0, rows)
    out = np.empty_like(filled)
    kernel = _triangle(w)
    for i in range(rows.shape[0]):  # rows are few (snapshots); numpy's convolve is C
        out[i, w - 1:nc - w + 1] = np.convolve(filled[i], kernel, mode="valid")
    for m in range(min(w - 1, (nc + 1) // 2)):  # the shrinking windows at both ends
        k = _triangle(m + 1)
        for col in {m, nc - 1 - m}:
            out[:, col] = filled[:, col - m:col + m + 1] @ k
    if bad.any():
        hit = np.array([np.convolve(b, np.ones(2 * w - 1), mode="same") for b in
                        bad.astype(float)]) > 0.5
        out[hit] = np.nan
    return out.reshape(y.shape)


def _mean_window(window: object, nc: int | None = None) -> int:
    """``window`` as an int >= 1 (and ``2 window - 1 <= nc`` when ``nc`` is given)."""
    w = integer("window", window, 1, meaning=" (contacts)")
    if nc is not None and 2 * w - 1 > nc:
        raise ValueError(f"`window` = {w} needs 2 window - 1 = {2 * w - 1} contacts, the "
                         f"rows hold {nc}; allowed: 1 <= window <= {(nc + 1) // 2}")
    return w


@dataclass(frozen=True, kw_only=True)
class _MeanNorm(_Norm):
    r"""A norm of the locally averaged residual, relative to the amplitude.

    Both strains are averaged by :func:`local_mean` over the same window before the
    norm, :math:`\bar r = \bar y - \bar Y`: a comparison at scales above the window,
    where a chain's dispersive wave train counts by its local mean (its Whitham mean)
    and a continuum jump by the same smoothed step. The region is the pointwise norms'
    region of either the raw or the averaged strains.

    Parameters
    ----------
    region_tol : float
        As for the pointwise norms (default ``1e-3``).
    window : int
        Half-width of the triangular window in contacts, ``1 <= window`` and
        ``2 window - 1 <=`` the number of contacts (default :data:`MEAN_WINDOW`;
        ``window = 1`` gives the pointwise norm).
    """

    window: int = MEAN_WINDOW

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "window", _mean_window(self.window))

    def values(self, aligned: Aligned) -> tuple[np.ndarray, dict]:
        y, Y = (local_mean(a, self.window) for a in (aligned.lattice, aligned.continuum))
        level = self.region_tol * aligned.amplitude
        with np.errstate(invalid="ignore"):
            region = self.region(aligned) | (np.abs(y) > level) | (np.abs(Y) > level)
        size = region.sum(axis=1)
        err = np.where(region, np.abs(y - Y), 0.0)
        value = self._reduce(err, np.maximum(size, 1)) / aligned.amplitude
        return np.where(size > 0, value, 0.0), {"region_points": size}


@dataclass(frozen=True, kw_only=True)
class MeanL1(_MeanNorm):
    r"""Mean absolute averaged residual: :math:`\sum_R |\bar r_n| / (A |R|)`."""

    name: ClassVar[str] = "mean_l1"
    _reduce = staticmethod(L1._reduce)


@dataclass(frozen=True, kw_only=True)
class MeanL2(_MeanNorm):
    r"""Root-mean-square averaged residual: :math:`(\sum_R \bar r_n^2 / |R|)^{1/2} / A`."""

    name: ClassVar[str] = "mean_l2"
    _reduce = staticmethod(L2._reduce)


@dataclass(frozen=True, kw_only=True)
class MeanLinf(_MeanNorm):
    r"""Largest absolute averaged residual: :math:`\max_R |\bar r_n| / A`."""

    name: ClassVar[str] = "mean_linf"
    _reduce = staticmethod(Linf._reduce)


#: The pointwise norms whose ranking past breaking :func:`smearing_caveats` reads, and
#: their averaged counterparts (the same order).
POINTWISE_NORMS = ("l1", "l2", "linf")
MEAN_NORMS = ("mean_l1", "mean_l2", "mean_linf")


def _order_words(cls) -> str:
    if cls.exact:
        return "exact"
    words = {1: "first order", 2: "second order", 3: "third order"}
    return words.get(cls.order, f"order {cls.order:g}")


def _smears(cls) -> bool:
    """A method that captures a jump by numerical dissipation (not exact, and not a
    dispersive model, whose oscillations are physics)."""
    return not cls.exact and cls.model != "long_wave"


def _rankings(records, names, t_s: float) -> dict:
    """``(score, t) -> {method: value}`` for the records of ``names`` past ``t_s``."""
    out: dict = {}
    for r in records:
        v, t = r.get("value"), r.get("t")
        if (r.get("score") in names and isinstance(t, Real) and t > t_s
                and isinstance(v, Real) and math.isfinite(v) and r.get("method")):
            out.setdefault((r["score"], float(t)), {})[r["method"]] = float(v)
    return {k: v for k, v in out.items() if len(v) > 1}


def smearing_caveats(records, t_s) -> list[str]:
    """The caveat of a scene whose pointwise norms rank a smearing method first past
    breaking, or ``[]``.

    It is raised when, at a time past the predicted shock time ``t_s``, one of
    :data:`POINTWISE_NORMS` ranks closest to the lattice a method that smears a jump
    (a finite-volume or method-of-lines scheme: not exact, not the dispersive long-wave
    model) ahead of a compared method of higher order or an exact one. The sentence says
    why (a pointwise norm rewards a jump smeared over the chain's dispersive train) and
    points at :data:`MEAN_NORMS`, with the method they rank first when the records hold
    them.

    Parameters
    ----------
    records : iterable of dict
        Score records with ``score``, ``method``, ``t`` and ``value`` (a scene's).
    t_s : float or None
        Predicted shock time in lattice time (None or nan: no caveat).
    """
    if not (isinstance(t_s, Real) and math.isfinite(t_s)):
        return []
    records = list(records)
    ranked = _rankings(records, POINTWISE_NORMS, t_s)
    if not ranked:  # no continuum imported for a run without two methods past breaking
        return []
    from continuum.solve import SOLVERS

    flagged: dict = {}  # score -> (best, {higher-order methods}, [times])
    for (score, t), values in sorted(ranked.items()):
        best = min(values, key=values.get)
        cls = SOLVERS.get(best)
        if cls is None or not _smears(cls):
            continue
        sharper = {m for m in values if m in SOLVERS and m != best
                   and (SOLVERS[m].exact or SOLVERS[m].order > cls.order)}
        entry = flagged.setdefault(score, (best, set(), []))
        if sharper and entry[0] == best:
            entry[1].update(sharper)
            entry[2].append(t)
    groups: dict = {}  # the scores that say the same thing, stated once
    for score, (best, sharper, times) in flagged.items():
        if times:
            groups.setdefault((best, tuple(sorted(sharper)), tuple(times)), []).append(score)
    if not groups:
        return []
    parts = []
    for (best, sharper, times), scores in groups.items():
        ahead = ", ".join(f"{m} ({_order_words(SOLVERS[m])})" for m in sharper)
        when = ", ".join(f"{t:.4g}" for t in times)
        parts.append(f"{' and '.join(scores)} rank{'s' if len(scores) == 1 else ''} {best} "
                     f"({_order_words(SOLVERS[best])}) closest to the lattice, ahead of "
                     f"{ahead}, at t = {when}")
    windows = sorted({r["window"] for r in records if r.get("score") in MEAN_NORMS
                      and isinstance(r.get("window"), int)})
    width = (f"{' or '.join(map(str, windows))} contacts" if windows
             else f"{MEAN_WINDOW} contacts by default")
    text = (f"past the predicted breaking (t > T_s = {t_s:.4g}) " + "; ".join(parts)
            + ". After breaking the chain carries a dispersive wave train where the "
            "continuum has a jump: a pointwise norm charges a sharp jump for every "
            "oscillation about it and a smeared jump less, so it rewards numerical "
            "diffusion, not accuracy. The averaged scores (mean_l1, mean_l2, mean_linf: "
            f"both strains averaged over a triangular window of half-width {width}, "
            "docs/scores.md) compare the chain's local mean with the continuum's weak "
            "solution")
    firsts: dict = {}  # method(s) ranked first -> the averaged scores that rank them so
    for score in MEAN_NORMS:
        best = {min(v, key=v.get) for (sc, _), v in _rankings(records, (score,), t_s).items()
                if sc == score}
        if best:
            firsts.setdefault(" / ".join(sorted(best)), []).append(score)
    if firsts:
        text += "; on them " + "; ".join(f"{best} rank{'s' if ' / ' not in best else ''} "
                                         f"first ({', '.join(scores)})"
                                         for best, scores in firsts.items())
    else:
        text += "; list them in [outputs] scores to see them"
    return [text]


# -- peaks and fronts --------------------------------------------------------------------
def _masked_max(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Row maximum and argmax ignoring NaN; max is nan for an all-NaN row."""
    b = np.where(np.isnan(a), -np.inf, a)
    j = np.argmax(b, axis=1)
    m = np.take_along_axis(b, j[:, None], axis=1)[:, 0]
    return np.where(np.isneginf(m), np.nan, m), j


def peaks(strain: np.ndarray, n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    r"""Sub-cell position and value of each row's maximum, each shape (n_t,).

    The argmax ``j`` is refined by the parabola through ``j-1, j, j+1``: with
    :math:`c = y_{j-1} - 2 y_j + y_{j+1} < 0`, the vertex is at
    :math:`j + \tfrac12 (y_{j-1} - y_{j+1}) / c` (mapped to ``n`` by linear
    interpolation) with value :math:`y_j - (y_{j-1} - y_{j+1})^2 / (8 c)`; no refinement
    at an end or a flat top. NaN entries are ignored; an all-NaN row gives nan.
    """
    m, j = _masked_max(strain)
    rows = np.arange(strain.shape[0])
    jl, jr = np.clip(j - 1, 0, None), np.clip(j + 1, None, strain.shape[1] - 1)
    yl, y0, yr = strain[rows, jl], strain[rows, j], strain[rows, jr]
    curv = yl - 2.0 * y0 + yr
    interior = (j > 0) & (j < strain.shape[1] - 1) & (curv < 0.0) & np.isfinite(curv)
    safe = np.where(interior, curv, -1.0)
    off = np.where(interior, 0.5 * (yl - yr) / safe, 0.0)
    top = np.where(interior, y0 - (yl - yr) ** 2 / (8.0 * safe), m)
    pos = np.interp(j + off, np.arange(n.size), n)
    return np.where(np.isnan(m), np.nan, pos), top


def front_positions(strain: np.ndarray, n: np.ndarray, level: float,
                    direction: int) -> np.ndarray:
    """Where each row first reaches ``level`` scanning from ahead of the pulse, (n_t,).

    ``direction = +1`` scans from the last contact down, ``-1`` from the first up; the
    crossing is interpolated linearly between the last point below and the first at or
    above ``level``; nan if the row never reaches it.
    """
    y = strain if direction > 0 else strain[:, ::-1]
    above = np.nan_to_num(y, nan=-np.inf) >= level
    hit = above.any(axis=1)
    # index (in scan order from the right) of the first point at or above the level
    k = y.shape[1] - 1 - np.argmax(above[:, ::-1], axis=1)
    rows = np.arange(y.shape[0])
    ahead = np.clip(k + 1, None, y.shape[1] - 1)
    ya, yk = y[rows, ahead], y[rows, k]
    has_ahead = (k < y.shape[1] - 1) & np.isfinite(ya)
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.where(has_ahead, (yk - level) / np.where(has_ahead, yk - ya, 1.0), 0.0)
    idx = k + np.clip(frac, 0.0, 1.0)
    if direction < 0:
        idx = (y.shape[1] - 1) - idx
    return np.where(hit, np.interp(idx, np.arange(n.size), n), np.nan)


@dataclass(frozen=True, kw_only=True)
class PeakAmplitude(Score):
    r"""Relative error of the maximum: :math:`(\max y - \max Y) / \max Y`.

    Each maximum is the vertex of the parabola through the largest sample and its
    neighbours (:func:`peaks`). nan where the continuum maximum is not positive.
    Extra: both maxima.
    """

    name: ClassVar[str] = "peak_amplitude"

    def values(self, aligned: Aligned) -> tuple[np.ndarray, dict]:
        _, ml = peaks(aligned.lattice, aligned.n)
        _, mc = peaks(aligned.continuum, aligned.n)
        good = mc > 0.0
        with np.errstate(divide="ignore", invalid="ignore"):
            value = np.where(good, (ml - mc) / np.where(good, mc, 1.0), np.nan)
        return value, {"lattice_max": ml, "continuum_max": mc}


@dataclass(frozen=True, kw_only=True)
class PeakPosition(Score):
    """Lattice minus continuum position of the maximum, in contacts (sub-cell).

    Each maximum is refined by a parabola through the argmax and its neighbours.
    Extra: both positions.
    """

    name: ClassVar[str] = "peak_position"

    def values(self, aligned: Aligned) -> tuple[np.ndarray, dict]:
        pl, _ = peaks(aligned.lattice, aligned.n)
        pc, _ = peaks(aligned.continuum, aligned.n)
        return pl - pc, {"lattice_position": pl, "continuum_position": pc}


@dataclass(frozen=True, kw_only=True)
class FrontPosition(Score):
    r"""Lattice minus continuum front position, in contacts.

    The front is where the strain first reaches ``level * amplitude`` scanning from
    ahead of the pulse (from the right for ``direction = +1``), linearly interpolated
    between contacts; nan if a side never reaches it.

    Parameters
    ----------
    level : float
        ``0 < level < 1`` (default 0.5).
    direction : int
        ``+1`` right-moving (default) or ``-1`` left-moving.
    """

    name: ClassVar[str] = "front_position"
    #: The leading edge runs ahead of the re-closing contacts: at p = 0.5, d0 = 0.001,
    #: t = 100 its dt differences fall by 4.0 per halving (docs/hard-lattice.md).
    pointwise: ClassVar[bool] = False
    level: float = 0.5
    direction: int = 1

    def __post_init__(self) -> None:
        object.__setattr__(self, "level", _fraction("level", self.level, low_open=True))
        if isinstance(self.direction, bool) or self.direction not in (1, -1):
            raise ValueError(f"`direction` must be +1 or -1, got {self.direction!r}")
        object.__setattr__(self, "direction", int(self.direction))

    def values(self, aligned: Aligned) -> tuple[np.ndarray, dict]:
        lev = self.level * aligned.amplitude
        fl = front_positions(aligned.lattice, aligned.n, lev, self.direction)
        fc = front_positions(aligned.continuum, aligned.n, lev, self.direction)
        return fl - fc, {"lattice_front": fl, "continuum_front": fc}


# -- shape after the best shift ------------------------------------------------------------
def best_shift(a: np.ndarray, b: np.ndarray, iterations: int = 6) -> tuple[np.ndarray,
                                                                            np.ndarray]:
    r"""Shift ``s`` maximising the correlation of ``a`` with ``b`` shifted by ``s``.

    Rows of ``a`` and ``b`` (shape (n_t, n_c), finite) are zero-padded to
    ``M >= 2 n_c``; :math:`S_s b` is the band-limited (Fourier) shift
    :math:`(S_s b)_m \approx b_{m-s}`, and

    .. math::

        C(s) = \sum_m a_m (S_s b)_m
             = \frac1M \mathrm{Re} \sum_k \hat a_k \overline{\hat b_k} e^{2\pi i k s/M}.

    The integer maximiser of :math:`C` (an FFT cross-correlation) is refined by a
    parabola, then by Newton steps on :math:`C'(s) = 0`.

    Returns
    -------
    shift : ndarray, shape (n_t,)
        In index units; ``a[m] ~ b[m - shift]`` (positive: ``a`` is ahead).
    distance : ndarray, shape (n_t,)
        :math:`\| a - S_s b \|_2` at the shift (over the padded rows, by Parseval).
    """
    nt, nc = a.shape
    M = 1 << int(math.ceil(math.log2(max(2 * nc, 2))))
    fa = np.fft.fft(a, M, axis=1)
    fb = np.fft.fft(b, M, axis=1)
    g = fa * np.conj(fb)
    c = np.fft.ifft(g, axis=1).real
    j = np.argmax(c, axis=1)
    rows = np.arange(nt)
    cl, c0, cr = c[rows, (j - 1) % M], c[rows, j], c[rows, (j + 1) % M]
    curv = cl - 2.0 * c0 + cr
    ok = curv < 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        s = j + np.where(ok, 0.5 * (cl - cr) / np.where(ok, curv, 1.0), 0.0)
    s = np.where(s > M / 2, s - M, s)
    k = np.fft.fftfreq(M) * M
    w = 2j * np.pi * k / M

    def corr(s, order=0):
        phase = np.exp(np.outer(s, w))
        return (g * w**order * phase).sum(axis=1).real / M

    for _ in range(iterations):
        d1, d2 = corr(s, 1), corr(s, 2)
        ok = d2 < 0.0
        with np.errstate(divide="ignore", invalid="ignore"):
            step = np.where(ok, -d1 / np.where(ok, d2, 1.0), 0.0)
        s = s + np.clip(step, -0.5, 0.5)
    # || a - S_s b ||_2 by Parseval, free of the cancellation in |a|^2 + |b|^2 - 2 C(s)
    diff = fa - fb * np.exp(-np.outer(s, w))
    distance = np.sqrt((np.abs(diff) ** 2).sum(axis=1) / M)
    return s, distance


@dataclass(frozen=True, kw_only=True)
class Shape(Score):
    r"""Relative L2 error after the best shift (the shape error, a position error apart).

    .. math::

        \mathrm{shape} = \frac{\| y - S_s Y \|_2}{\| y \|_2},

    with ``s`` and the band-limited shift :math:`S_s` of :func:`best_shift` (the norm
    is evaluated spectrally, by Parseval, over the zero-padded rows). Extra: ``shift`` in contacts
    (``y_n ~ Y_{n - shift}``; positive: lattice ahead). nan for a row with NaN.
    """

    name: ClassVar[str] = "shape"

    def values(self, aligned: Aligned) -> tuple[np.ndarray, dict]:
        y, Y = aligned.lattice, aligned.continuum
        bad = ~np.all(np.isfinite(Y), axis=1)
        Yz = np.where(np.isfinite(Y), Y, 0.0)
        s, dist = best_shift(y, Yz)
        ny = (y**2).sum(axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            err = dist / np.sqrt(ny)
        spacing = float(np.mean(np.diff(aligned.n))) if aligned.n.size > 1 else 1.0
        err = np.where(bad | (ny == 0.0), np.nan, err)
        return err, {"shift": np.where(bad, np.nan, s * spacing)}


# -- oscillation energy ------------------------------------------------------------------
def oscillation_part(residual, cutoff: float = 8.0) -> np.ndarray:
    r"""Short-wave part of each row: the Fourier modes of wavelength below ``cutoff``.

    .. math::

        h = \mathcal F^{-1}\big[\mathbf 1_{|k| > 2\pi/\lambda_c}\,\mathcal F r\big],

    with :math:`\mathcal F` the discrete Fourier transform of the row (``rfft``: the
    row is taken as periodic, harmless for a residual that vanishes at both ends) and
    :math:`k = 2\pi m / n_c` in radians per contact.

    Parameters
    ----------
    residual : array_like, shape (n_t, n_c)
    cutoff : float
        Wavelength :math:`\lambda_c` in contacts, ``2 < cutoff < inf`` (the shortest
        lattice wave has wavelength 2).

    Returns
    -------
    ndarray, shape (n_t, n_c)
    """
    r = np.atleast_2d(np.asarray(residual, dtype=float))
    nc = r.shape[1]
    k = 2.0 * np.pi * np.fft.rfftfreq(nc)
    spec = np.fft.rfft(r, axis=1)
    spec[:, k <= 2.0 * np.pi / cutoff] = 0.0
    return np.fft.irfft(spec, nc, axis=1)


@dataclass(frozen=True, kw_only=True)
class OscillationEnergy(Score):
    r"""Energy of the residual's short waves relative to the lattice pulse's.

    .. math::

        E = \frac{\sum_n h_n^2}{\sum_n y_n^2},

    with :math:`h` the part of :math:`r = y - Y` of wavelength shorter than ``cutoff``
    contacts (:func:`oscillation_part`; by Parseval, the residual's spectral energy
    above :math:`2\pi/\lambda_c`). A smooth discrepancy (a lag, an amplitude error on
    a pulse much wider than ``cutoff``) contributes little; the dispersive oscillations
    the continuum lacks are kept. nan for a row with NaN or zero lattice strain.

    Parameters
    ----------
    cutoff : float
        Wavelength in contacts, ``2 < cutoff < inf`` (default 8: for the paper's pulse,
        ``b = 0.3``, the sech spectrum at :math:`k = \pi/4` is ``sech(pi k / 2b) ~ 0.03``
        of its peak; the residual of a one-contact lag keeps ~1 % of its energy).
    """

    name: ClassVar[str] = "oscillation_energy"
    cutoff: float = 8.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "cutoff", in_range(
            "cutoff", self.cutoff, 2.0, math.inf, lo_open=True,
            meaning=" (a wavelength in contacts)"))

    def values(self, aligned: Aligned) -> tuple[np.ndarray, dict]:
        r = aligned.residual
        bad = ~np.all(np.isfinite(r), axis=1)
        h = oscillation_part(np.where(bad[:, None], 0.0, r), self.cutoff)
        ny = (aligned.lattice**2).sum(axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            e = (h**2).sum(axis=1) / ny
        return np.where(bad | (ny == 0.0), np.nan, e), {}


# -- onset -------------------------------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class Onset(Score):
    """Discrepancy onset: the first snapshot whose base score exceeds ``tolerance``.

    One record: ``t`` and ``value`` are the lattice onset time (nan if never), ``T``
    its continuum time; extra ``t_before`` is the snapshot before it (the
    resolution bracket; nan for the first snapshot or no onset).

    Parameters
    ----------
    base : str or Score
        A per-time score (name or configured instance; default ``"linf"``); its
        absolute value is compared.
    tolerance : float
        ``0 < tolerance < inf`` (default 0.05: 5 % of the amplitude for ``linf``).
    """

    name: ClassVar[str] = "onset"
    per_time: ClassVar[bool] = False
    #: A threshold time, reached before the sensitive regime sets in: identical for dt
    #: from 0.01 to 3e-4 at p = 0.5, d0 = 0.001 (docs/hard-lattice.md).
    pointwise: ClassVar[bool] = False
    base: str | Score = "linf"
    tolerance: float = 0.05

    def __post_init__(self) -> None:
        allowed = ", ".join(k for k, cls in SCORES.items() if cls.per_time)
        try:
            base = get_score(self.base)
        except (TypeError, ValueError):
            raise ValueError(f"`base` must be a per-time score, got {self.base!r} (not a "
                             f"score); allowed: one of {allowed}") from None
        if not base.per_time:  # one record per run (onset, lead_speed): no time series
            raise ValueError(f"`base` must be a per-time score, got {base.name!r} (one "
                             f"record per run); allowed: one of {allowed}")
        object.__setattr__(self, "base", base)
        object.__setattr__(self, "tolerance", positive("tolerance", self.tolerance))

    def describe(self) -> dict:
        """``{"base": name, "tolerance": ..., "base_<param>": ...}``."""
        return ({"base": self.base.name, "tolerance": self.tolerance}
                | {f"base_{k}": v for k, v in self.base.describe().items()})

    def __call__(self, aligned: Aligned) -> list[ScoreRecord]:
        """One record: the onset time (nan if the base score never exceeds the tolerance)."""
        aligned = _check_aligned(aligned)
        value, _ = self.base.values(aligned)
        with np.errstate(invalid="ignore"):
            hit = np.flatnonzero(np.abs(value) > self.tolerance)
        if hit.size:
            i = int(hit[0])
            t, T = float(aligned.t[i]), float(aligned.T[i])
            before = float(aligned.t[i - 1]) if i > 0 else math.nan
        else:
            t = T = before = math.nan
        return [ScoreRecord(score=self.name, t=t, T=T, value=t, params=self.describe(),
                            extra={"t_before": before})]


# -- dispersive shocks -------------------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class _Leading(Score):
    """Base of the scores of the leading oscillation (the foremost maximum above
    ``level * amplitude``, :func:`compare.dispersive.leading_peaks`).

    Parameters
    ----------
    level : float
        ``0 < level < 2`` (default 0.5): maxima below ``level * amplitude`` do not count.
    """

    level: float = 0.5

    def __post_init__(self) -> None:
        object.__setattr__(self, "level", in_range("level", self.level, 0.0, 2.0,
                                                   lo_open=True))

    def both(self, aligned: Aligned):
        level = self.level * aligned.amplitude
        return (leading_peaks(aligned.lattice, aligned.n, level),
                leading_peaks(aligned.continuum, aligned.n, level))


@dataclass(frozen=True, kw_only=True)
class LeadAmplitude(_Leading):
    r"""Leading oscillation's amplitude, lattice minus continuum, relative to the
    amplitude: :math:`(y_{lead} - Y_{lead}) / A`.  nan where either side has none
    (a non-dispersive model never oscillates: its lead is its front maximum).
    Extra: both amplitudes."""

    name: ClassVar[str] = "lead_amplitude"

    def values(self, aligned: Aligned) -> tuple[np.ndarray, dict]:
        (_, al, _), (_, ac, _) = self.both(aligned)
        return (al - ac) / aligned.amplitude, {"lattice_amplitude": al,
                                               "continuum_amplitude": ac}


@dataclass(frozen=True, kw_only=True)
class Wavelength(_Leading):
    r"""Oscillation wavelength at the leading edge (distance from the leading maximum to
    the next one, in contacts), relative: :math:`\lambda_Y / \lambda_y - 1`.  nan where
    either side has fewer than two maxima above the level.  Extra: both wavelengths."""

    name: ClassVar[str] = "wavelength"

    def values(self, aligned: Aligned) -> tuple[np.ndarray, dict]:
        (_, _, gl), (_, _, gc) = self.both(aligned)
        with np.errstate(divide="ignore", invalid="ignore"):
            value = gc / gl - 1.0
        return value, {"lattice_wavelength": gl, "continuum_wavelength": gc}


@dataclass(frozen=True, kw_only=True)
class LeadSpeed(_Leading):
    r"""Speed of the leading oscillation, continuum over lattice, minus one.

    One record: each speed is the slope of a least-squares line through the leading
    maximum's positions at the snapshots with ``t >= fit_from * t_last`` (contacts per
    unit lattice time); ``t`` is the last snapshot.  nan with fewer than two such
    snapshots on either side.  Extra: both speeds.

    Parameters
    ----------
    level : float
        As for :class:`LeadAmplitude`.
    fit_from : float
        ``0 <= fit_from < 1`` (default 0.3): the train needs time to form.
    """

    name: ClassVar[str] = "lead_speed"
    per_time: ClassVar[bool] = False
    fit_from: float = 0.3

    def __post_init__(self) -> None:
        super().__post_init__()
        object.__setattr__(self, "fit_from", _fraction("fit_from", self.fit_from))

    def __call__(self, aligned: Aligned) -> list[ScoreRecord]:
        aligned = _check_aligned(aligned)
        t = np.asarray(aligned.t, float)
        sl, sc = (fit_speed(t, pos, self.fit_from * t[-1]) for pos, _, _ in self.both(aligned))
        value = sc / sl - 1.0 if math.isfinite(sl) and sl != 0.0 else math.nan
        return [ScoreRecord(score=self.name, t=float(t[-1]), T=float(aligned.T[-1]),
                            value=value, params=self.describe(),
                            extra={"lattice_speed": sl, "continuum_speed": sc})]


# -- registry ----------------------------------------------------------------------------
#: Score name -> class; the only list of scores.
SCORES: dict[str, type[Score]] = {
    cls.name: cls for cls in (L1, L2, Linf, PeakAmplitude, PeakPosition, FrontPosition,
                              Shape, Onset, OscillationEnergy, LeadAmplitude, LeadSpeed,
                              Wavelength, MeanL1, MeanL2, MeanLinf)
}


def robust_scores() -> tuple[str, ...]:
    """Names of the scores that converge where the strain profile does not
    (``pointwise = False``); the others follow the profile sample by sample."""
    return tuple(name for name, cls in SCORES.items() if not cls.pointwise)


def get_score(score: str | type[Score] | Score, **params) -> Score:
    """A configured score from a registry name, a class or an instance.

    Raises
    ------
    ValueError
        Unknown name (the message lists the names and suggests the closest).
    TypeError
        A parameter the score does not have, or parameters given with an instance.
    """
    return resolve("score", score, SCORES, Score, **params)


def evaluate(aligned: Aligned, scores: Iterable | Mapping | None = None) -> list[ScoreRecord]:
    """Run several scores on one :class:`~compare.align.Aligned`.

    Parameters
    ----------
    aligned : Aligned
    scores : iterable of (str or Score), or mapping name -> dict of parameters, optional
        Default: every score in :data:`SCORES` with its default parameters.

    Returns
    -------
    list of ScoreRecord
        The records of each score in turn.
    """
    aligned = _check_aligned(aligned)
    if scores is None:
        scores = list(SCORES)
    if isinstance(scores, Mapping):
        objs = [get_score(k, **dict(v or {})) for k, v in scores.items()]
    elif isinstance(scores, str):
        objs = [get_score(scores)]
    else:
        objs = [get_score(s) for s in scores]
    out: list[ScoreRecord] = []
    for s in objs:
        out.extend(s(aligned))
    return out
