r"""The paper's claims about its Figs 3-4, checked on the shock times of a reproduction.

From its Figs 3-4 (numerical against predicted shock time, over p at two
precompressions and over :math:`\delta_0` at p = 0.5 and 1.5) the paper concludes:

a. in the sonic vacuum the numerical shock time nearly coincides with the prediction;
b. the difference between the two grows as p approaches 1 (Fig 3);
c. it grows as the precompression :math:`\delta_0` grows (Fig 4);
d. where they differ, the numerical time comes *before* the predicted breaking.

:func:`check_claims` turns each into a measured quantity and a verdict by a stated rule,
computed from the rows of the shock-time table (:func:`compare.reproduce.shock_table`);
no verdict is written in. The quantity is the *relative gap* of a point,

.. math::

    g = T_S / T_s - 1 ,

:math:`T_S` a detector's numerical shock time, :math:`T_s` the predicted one (both in
lattice time). A detector is checked every ``resolution`` time units, so it tripped in
``(T_S - resolution, T_S]`` and the gap lies in ``[g_lo, g]`` with
``g_lo = (T_S - resolution) / T_s - 1``.

The rules (their thresholds are the parameters of :func:`check_claims`):

a. at the smallest :math:`\delta_0` of each Fig 4 panel with p > 1 (the sweep's nearest
   point to the sonic vacuum): *holds* when ``|g| <= agreement`` over the whole
   bracket, *does not hold* when the whole bracket is beyond it, else *not resolved*.
   A sonic vacuum exists only for p > 1: the linear sound speed
   :math:`\sqrt{p}\,\delta_0^{(p-1)/2}` vanishes as :math:`\delta_0 \to 0` there, and
   grows without bound for p < 1, so a p < 1 panel is not judged on this claim;
b. per Fig 3 panel: the rank (Spearman) correlation :math:`\rho` of ``|g|`` with
   ``|p - 1|`` over the panel's points; *holds* when :math:`\rho \le` ``-rank``;
c. per Fig 4 panel: :math:`\rho` of ``|g|`` with :math:`\delta_0`; *holds* when
   :math:`\rho \ge` ``rank``;
d. over every distinct (p, :math:`\delta_0`) of the table: among the points where the
   two part (the whole bracket beyond ``agreement``), the fraction with
   :math:`T_S < T_s`; *holds* when it is at least ``majority``.

A panel is a group of rows with the same ``"figure"`` that varies one of p and
``delta0`` (Fig 3 varies p, Fig 4 varies ``delta0``). A point whose detector never
tripped, or whose prediction is missing, infinite or degenerate, is left out of the
claim and counted in ``undefined``; b-d need :data:`MIN_POINTS` points, else they are
*not resolved*.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ._checks import in_range

__all__ = ["AGREEMENT", "CLAIMS", "MAJORITY", "MIN_POINTS", "RANK", "VERDICTS",
           "check_claims", "rank_correlation", "relative_gap"]

#: Largest relative gap ``|T_S / T_s - 1|`` read as agreement (a fifth of T_s).
AGREEMENT = 0.2
#: Smallest rank correlation read as a trend (in magnitude).
RANK = 0.5
#: Smallest fraction of the parting points with T_S < T_s read as "before".
MAJORITY = 0.75
#: Fewest points a trend or a fraction is judged on.
MIN_POINTS = 3
#: The three verdicts.
VERDICTS = ("holds", "does not hold", "not resolved")
#: Claim -> the paper's statement, in one line.
CLAIMS = {
    "a": "In the sonic vacuum the numerical shock time nearly coincides with the "
         "predicted one.",
    "b": "The difference between numerical and predicted shock time grows as p "
         "approaches 1 (Fig 3).",
    "c": "The difference grows as the precompression delta0 grows (Fig 4).",
    "d": "Where the two differ, the numerical shock time comes before the predicted "
         "breaking.",
}


def _num(value) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def relative_gap(row: dict, detector: str = "paper") -> dict | None:
    """The point of one table row for ``detector``, or None where it is undefined.

    Parameters
    ----------
    row : dict
        A shock-table row: ``p``, ``delta0``, ``predicted``, ``numerical_<detector>``,
        optionally ``resolution`` (0 when missing) and ``degenerate``.
    detector : str

    Returns
    -------
    dict or None
        ``{"p", "delta0", "t", "predicted", "resolution", "gap", "gap_lo"}``; None when
        the detector did not trip (NaN or None) or the prediction is missing,
        non-positive, infinite or degenerate.
    """
    t, ts = _num(row.get(f"numerical_{detector}")), _num(row.get("predicted"))
    if not (math.isfinite(t) and math.isfinite(ts) and ts > 0) or row.get("degenerate"):
        return None
    res = _num(row.get("resolution"))
    res = res if math.isfinite(res) and res > 0 else 0.0
    return {"p": _num(row.get("p")), "delta0": _num(row.get("delta0")), "t": t,
            "predicted": ts, "resolution": res, "gap": t / ts - 1.0,
            "gap_lo": (t - res) / ts - 1.0}


def _nearest_zero(pt: dict) -> float:
    """The smallest ``|g|`` over the point's bracket ``[g_lo, g]``."""
    lo, hi = pt["gap_lo"], pt["gap"]
    return 0.0 if lo <= 0.0 <= hi else min(abs(lo), abs(hi))


def _farthest(pt: dict) -> float:
    return max(abs(pt["gap_lo"]), abs(pt["gap"]))


def _ranks(v: np.ndarray) -> np.ndarray:
    """Ranks 1..n of ``v``, tied values sharing their mean rank."""
    ranks = np.empty(v.size)
    ranks[np.argsort(v, kind="stable")] = np.arange(1, v.size + 1)
    _, tie = np.unique(v, return_inverse=True)
    return (np.bincount(tie, weights=ranks) / np.bincount(tie))[tie]


def rank_correlation(x, y) -> float:
    """Spearman's rank correlation of ``x`` and ``y`` (ties get their mean rank); NaN
    for fewer than two points or a constant sequence. (Computed here: importing
    ``scipy.stats`` for it would cost ``reproduce`` a few tenths of a second.)"""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.size < 2 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return math.nan
    return float(np.corrcoef(_ranks(x), _ranks(y))[0, 1])


def _panels(table: Sequence[dict]) -> dict:
    """``"figure"`` -> (the column it varies, its rows), for groups varying exactly one
    of ``p`` and ``delta0``."""
    groups: dict = {}
    for row in table:
        groups.setdefault(row.get("figure"), []).append(row)
    out = {}
    for name, rows in groups.items():
        varied = [c for c in ("p", "delta0") if len({_num(r.get(c)) for r in rows}) > 1]
        if len(varied) == 1:
            out[name] = (varied[0], rows)
    return out


def _record(claim, panel, detector, measured, value, criterion, verdict, points,
            undefined, **extra) -> dict:
    return {"claim": claim, "panel": panel, "detector": detector,
            "statement": CLAIMS[claim], "measured": measured, "value": value,
            "criterion": criterion, "verdict": verdict, "holds": {
                "holds": True, "does not hold": False}.get(verdict), "points": points,
            "undefined": undefined, **extra}


def _fixed(rows: Sequence[dict]) -> str:
    """The value the panel holds fixed, e.g. ``"p = 1.5"``."""
    for col in ("p", "delta0"):
        if len({_num(r.get(col)) for r in rows}) == 1:
            return f"{col} = {_num(rows[0].get(col)):g}"
    return ""


def _claim_a(name, rows, detector, agreement) -> dict:
    criterion = (f"holds if |T_S/T_s - 1| <= {agreement:g} over the whole bracket "
                 "(T_S - resolution, T_S], does not hold if beyond it over the whole "
                 "bracket, else not resolved; judged at the smallest delta0 of a panel "
                 "with p > 1 (only there is there a sonic vacuum)")
    first = min(rows, key=lambda r: _num(r.get("delta0")))
    d0 = _num(first.get("delta0"))
    pt = relative_gap(first, detector)
    if pt is None:
        return _record("a", name, detector,
                       f"{detector} undefined at the smallest delta0 = {d0:g} "
                       f"({_fixed(rows)})", None, criterion, "not resolved", 0, 1)
    verdict = ("holds" if _farthest(pt) <= agreement else
               "does not hold" if _nearest_zero(pt) > agreement else "not resolved")
    ratio = (f"{1 + pt['gap']:.2f}" if pt["resolution"] == 0 else
             f"{1 + pt['gap_lo']:.2f}..{1 + pt['gap']:.2f}")
    return _record("a", name, detector,
                   f"T_S/T_s = {ratio} at delta0 = {d0:g}, {_fixed(rows)} (T_S = "
                   f"{pt['t']:g}, T_s = {pt['predicted']:.4g})", pt["gap"], criterion,
                   verdict, 1, 0, interval=[pt["gap_lo"], pt["gap"]])


def _trend(claim, name, rows, detector, rank) -> dict:
    """Claims b (against |p - 1|, falling) and c (against delta0, rising)."""
    pts = [pt for r in rows if (pt := relative_gap(r, detector)) is not None]
    undefined = len(rows) - len(pts)
    if claim == "b":
        x = [abs(pt["p"] - 1.0) for pt in pts]
        against, sign = "|p - 1|", -1.0
    else:
        x = [pt["delta0"] for pt in pts]
        against, sign = "delta0", 1.0
    criterion = (f"holds if rho(|gap|, {against}) {'<=' if sign < 0 else '>='} "
                 f"{sign * rank:+g} over at least {MIN_POINTS} points")
    rho = rank_correlation(x, [abs(pt["gap"]) for pt in pts])
    if len(pts) < MIN_POINTS or not math.isfinite(rho):
        why = (f"only {len(pts)} point(s) with {detector} defined, {undefined} undefined"
               if len(pts) < MIN_POINTS else f"no rank order: |gap| or {against} constant")
        return _record(claim, name, detector, f"{why} ({_fixed(rows)})",
                       rho if math.isfinite(rho) else None, criterion, "not resolved",
                       len(pts), undefined)
    big = max(pts, key=lambda pt: abs(pt["gap"]))
    col = "p" if claim == "b" else "delta0"
    measured = (f"rho = {rho:+.2f} over {len(pts)} points ({_fixed(rows)}); largest "
                f"|gap| {abs(big['gap']):.2f} at {col} = {big[col]:g}")
    verdict = "holds" if sign * rho >= rank else "does not hold"
    return _record(claim, name, detector, measured, rho, criterion, verdict, len(pts),
                   undefined)


def _claim_d(table, detector, agreement, majority) -> dict:
    distinct: dict = {}
    for r in table:
        distinct.setdefault((_num(r.get("p")), _num(r.get("delta0"))), r)
    pts = [pt for r in distinct.values() if (pt := relative_gap(r, detector)) is not None]
    undefined = len(distinct) - len(pts)
    parting = [pt for pt in pts if _nearest_zero(pt) > agreement]
    before = sum(pt["t"] < pt["predicted"] for pt in parting)
    overall = sum(pt["t"] < pt["predicted"] for pt in pts)
    criterion = (f"holds if at least {majority:.0%} of the points where they part "
                 f"(|T_S/T_s - 1| > {agreement:g} over the bracket) have T_S < T_s")
    share = before / len(parting) if parting else math.nan
    measured = (f"{before} of {len(parting)} parting points before "
                f"({share:.0%}); {overall} of {len(pts)} overall" if parting else
                f"no point parts by more than {agreement:g} ({len(pts)} points)")
    verdict = ("not resolved" if len(parting) < MIN_POINTS else
               "holds" if share >= majority else "does not hold")
    return _record("d", "all", detector, measured, None if not parting else share,
                   criterion, verdict, len(parting), undefined)


def check_claims(table: Sequence[dict], detectors: Sequence[str] = ("paper", "hump"), *,
                 agreement: float = AGREEMENT, rank: float = RANK,
                 majority: float = MAJORITY) -> list[dict]:
    """The paper's claims about Figs 3-4, measured on a shock-time table.

    Parameters
    ----------
    table : sequence of dict
        Shock-table rows (:func:`compare.reproduce.shock_table`): ``figure``, ``p``,
        ``delta0``, ``predicted``, ``numerical_<detector>``, ``resolution``.
    detectors : sequence of str
        The detectors to judge, each a ``numerical_<name>`` column (the first is the
        reproduced one: the paper's criterion).
    agreement : float
        Largest ``|T_S / T_s - 1|`` that counts as agreement, ``0 < agreement < 1``.
    rank : float
        Smallest ``|rho|`` that counts as a trend, ``0 < rank < 1``.
    majority : float
        Smallest fraction that counts as "before", ``0.5 < majority <= 1``.

    Returns
    -------
    list of dict
        One record per claim, panel and detector, in the order a, b, c, d:
        ``claim``, ``panel`` (the figure, ``"all"`` for d), ``detector``, ``statement``,
        ``measured`` (one line), ``value`` (the gap, rho or fraction; None when there is
        none), ``criterion``, ``verdict`` (one of :data:`VERDICTS`), ``holds`` (True,
        False or None), ``points`` (judged on), ``undefined`` (left out); claim a also
        ``interval`` (the gap's bracket).
    """
    agreement = in_range("agreement", agreement, 0.0, 1.0, lo_open=True)
    rank = in_range("rank", rank, 0.0, 1.0, lo_open=True)
    majority = in_range("majority", majority, 0.5, 1.0, lo_open=True, hi_open=False)
    rows = list(table)
    panels = _panels(rows)
    by_axis = {axis: [(name, r) for name, (a, r) in panels.items() if a == axis]
               for axis in ("p", "delta0")}
    out = []
    for det in detectors:
        out += [_claim_a(name, r, det, agreement) for name, r in by_axis["delta0"]
                if all(_num(row.get("p")) > 1 for row in r)]
        out += [_trend("b", name, r, det, rank) for name, r in by_axis["p"]]
        out += [_trend("c", name, r, det, rank) for name, r in by_axis["delta0"]]
        if rows:
            out.append(_claim_d(rows, det, agreement, majority))
    order = {c: i for i, c in enumerate(CLAIMS)}
    return sorted(out, key=lambda c: (order[c["claim"]], c["panel"],
                                      list(detectors).index(c["detector"])))
