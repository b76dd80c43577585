"""The charts of a study: convergence, work-precision, the cost of knowing ``T_s``.

Every chart names what it measured (the scene and its parameters when the study ran on
a scene, :attr:`compare.studies.StudyResult.label`), labels its ticks (minor ticks on
log axes that span less than a decade carry the numbers), and marks the accuracy
targets of the cost-of-accuracy table (:data:`compare.studies.TARGETS`) as dotted
lines. A target a series does not reach is drawn where the fitted order puts it
(:func:`compare.studies.cost_of_accuracy`), as a hollow marker labelled
``extrapolated``; measured points are filled.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import LogFormatterSciNotation

__all__ = ["continuum_limit_figure", "convergence_figure", "shock_time_figure",
           "work_precision_figure"]

METRIC_LABEL = {"l1": "relative L1 error", "l2": "relative L2 error",
                "linf": "relative max error"}
H_LABEL = {"cells": "dx (continuum units)", "dt": "dt (lattice units)", "rtol": "rtol"}
TARGET_GREY = "0.6"


def _num(x, fmt=".3g") -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "—"
    return format(x, fmt)


def _cases(result) -> list[str]:
    return list(dict.fromkeys(r["case"] for r in result.records))


def _methods(result, case: str) -> list[str]:
    return list(dict.fromkeys(r["method"] for r in result.records if r["case"] == case))


def _ticks(ax) -> None:
    """Numbers on the minor ticks of a log axis spanning less than a decade or two."""
    for axis in (ax.xaxis, ax.yaxis):
        if axis.get_scale() == "log":
            axis.set_minor_formatter(LogFormatterSciNotation(labelOnlyBase=False,
                                                             minor_thresholds=(2, 0.5)))
    ax.tick_params(which="minor", labelsize=6)


def _targets(ax, targets: Sequence[float], vertical: bool) -> None:
    """Dotted lines at the accuracy targets, labelled on the axes."""
    for t in targets:
        if vertical:
            ax.axvline(t, color=TARGET_GREY, ls=":", lw=1)
            ax.annotate(f"target {t:g}", (t, 1.0), xycoords=("data", "axes fraction"),
                        rotation=90, va="top", ha="right", fontsize=6, color="0.4")
        else:
            ax.axhline(t, color=TARGET_GREY, ls=":", lw=1)
            ax.annotate(f"target {t:g}", (0.0, t), xycoords=("axes fraction", "data"),
                        va="bottom", fontsize=6, color="0.4")


def _slopes(ax, h, e, orders):
    """Dotted reference slopes through the geometric middle of the data."""
    h, e = np.asarray(h, float), np.asarray(e, float)
    ok = np.isfinite(e) & (e > 0)
    if not ok.any():
        return
    hm = math.exp(np.mean(np.log(h[ok])))
    em = math.exp(np.mean(np.log(e[ok])))
    hh = np.array([h[ok].min(), h[ok].max()])
    for q in orders:
        ax.loglog(hh, em * (hh / hm) ** q, ":", color="0.5", lw=1)
        ax.annotate(f"slope {q:g}", (hh[-1], em * (hh[-1] / hm) ** q), fontsize=7,
                    color="0.4")


def _extrapolated(rows, case: str, method: str) -> list[tuple[float, float, float]]:
    """``(target, h, seconds)`` of the extrapolated targets of one series."""
    for r in rows or ():
        if r["case"] == case and r["method"] == method:
            return [(t, x["h"], x["seconds"]) for t, x in r.get("extrapolated", {}).items()]
    return []


def _title(result, fallback: str) -> str:
    return getattr(result, "label", "") or fallback


def convergence_figure(result, cases: Sequence[str] | None = None,
                       costs: Sequence[dict] | None = None,
                       targets: Sequence[float] | None = None) -> Figure:
    """Log-log error against resolution, one panel per case, reference slopes dotted.

    Parameters
    ----------
    result : compare.studies.StudyResult
    cases : sequence of str, optional
        The cases to draw (default: all).
    costs : sequence of dict, optional
        :func:`compare.studies.cost_of_accuracy` rows: their extrapolated targets are
        drawn as hollow markers at the extrapolated ``h``.
    targets : sequence of float, optional
        Accuracy targets drawn as dotted lines (default: :data:`compare.studies.TARGETS`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ..studies.series import TARGETS

    targets = TARGETS if targets is None else tuple(targets)
    cases = list(cases or _cases(result))
    fig = Figure(figsize=(4.3 * len(cases), 4.0), layout="constrained")
    axes = fig.subplots(1, len(cases), squeeze=False)[0]
    for ax, case in zip(axes, cases, strict=True):
        all_h, all_e, kinds = [], [], set()
        for i, m in enumerate(_methods(result, case)):
            s = result.series(case, m)
            if s[0]["resolution_kind"] == "rtol":
                continue  # a tolerance is not a step: on the work-precision chart only
            h = [r["h"] for r in s]
            e = [r[result.metric] for r in s]
            kinds.add(s[0]["resolution_kind"])
            fitted = _num(result.orders[case][m].fitted, ".2f")
            color = f"C{i % 10}"
            own = s[0].get("reference_kind") == "own finest level"
            ax.loglog(h, e, "o-" if not own else "o--", ms=3, color=color,
                      label=f"{m} (order {fitted}" + (", against its own finest level)"
                                                      if own else ")"))
            for t, hx, _ in _extrapolated(costs, case, m):
                ax.loglog([h[-1], hx], [e[-1], t], ":", color=color, lw=1)
                ax.loglog([hx], [t], "o", mfc="none", color=color, ms=6)
            all_h += h
            all_e += e
        if all_h:
            _slopes(ax, all_h, all_e, (1, 2, 4))
            _targets(ax, targets, vertical=False)
        if any(_extrapolated(costs, case, m) for m in _methods(result, case)):
            ax.plot([], [], "o", mfc="none", color="0.3", label="extrapolated (fitted order)")
        _ticks(ax)
        ax.set_xlabel(H_LABEL[kinds.pop()] if len(kinds) == 1 else "h")
        ax.set_ylabel(METRIC_LABEL[result.metric])
        recs = [r for r in result.records if r["case"] == case]
        exact = next((r["reference"] for r in recs
                      if r.get("reference_kind", "exact") != "own finest level"), None)
        ax.set_title(f"{case} at t = {recs[0]['time']:.4g} (reference: "
                     f"{exact or 'each method its own finest level'})", fontsize=9)
        ax.legend(fontsize=7)
    fig.suptitle(f"convergence: {_title(result, ', '.join(cases))}", fontsize=10)
    return fig


def work_precision_figure(result, family: str | None = None, title: str | None = None,
                          costs: Sequence[dict] | None = None,
                          targets: Sequence[float] | None = None) -> Figure:
    """Seconds against error, one curve per (case, method) of ``family``
    (``"continuum"``, ``"lattice"`` or both); failed runs are gaps; the accuracy targets
    dotted, extrapolated costs hollow (``costs``: as for :func:`convergence_figure`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    from ..studies.series import TARGETS

    targets = TARGETS if targets is None else tuple(targets)
    fig = Figure(figsize=(6.0, 4.6), layout="constrained")
    ax = fig.subplots()
    recs = [r for r in result.records if family is None or r["family"] == family]
    groups: dict = {}
    for r in recs:
        groups.setdefault((r["case"], r["method"]), []).append(r)
    cases = list(dict.fromkeys(c for c, _ in groups))
    methods = list(dict.fromkeys(m for _, m in groups))
    colors = [f"C{i % 10}" for i in range(len(methods))]
    styles = ["-", "--", ":", "-."]
    extrapolated = False
    for (case, m), s in groups.items():  # colour: the method; line style: the case
        e = [r[result.metric] for r in s]
        t = [r["seconds"] for r in s]
        color = colors[methods.index(m)]
        ax.loglog(e, t, "o", ls=styles[cases.index(case) % 4], ms=3, color=color,
                  label=f"{case}: {m}" if len(cases) > 1 else m)
        for target, _, secs in _extrapolated(costs, case, m):
            ax.loglog([target], [secs], "o", mfc="none", ms=6, color=color)
            extrapolated = True
    if recs:
        _targets(ax, targets, vertical=True)
    if extrapolated:
        ax.plot([], [], "o", mfc="none", color="0.3", label="extrapolated (fitted order)")
    _ticks(ax)
    ax.set_xlabel(METRIC_LABEL[result.metric])
    ax.set_ylabel(f"seconds (solver only, min of {result.repeats})")
    ax.invert_xaxis()
    what = f"work-precision, {family or 'all methods'}"
    ax.set_title(title or f"{what}: {_title(result, ', '.join(cases))}", fontsize=9)
    ax.legend(fontsize=7, ncol=2 if len(groups) > 8 else 1)
    return fig


def shock_time_figure(records, label: str = "",
                      targets: Sequence[float] | None = None) -> Figure:
    """Seconds against the relative error of the breaking time, one curve per method
    (errors below 1e-16, the prediction's round-off, are drawn at 1e-16); ``label``
    names the scene; the accuracy targets dotted."""
    from ..studies.series import TARGETS

    targets = TARGETS if targets is None else tuple(targets)
    fig = Figure(figsize=(6.0, 4.6), layout="constrained")
    ax = fig.subplots()
    groups: dict = {}
    for r in records:
        groups.setdefault((r["family"], r["method"]), []).append(r)
    for (family, m), rs in groups.items():
        e = [max(r["error"], 1e-16) if math.isfinite(r["error"]) else math.nan for r in rs]
        ax.loglog(e, [r["seconds"] for r in rs], "o-" if len(rs) > 1 else "*", ms=4 if
                  len(rs) > 1 else 12, label=f"{family}: {m}")
    _targets(ax, targets, vertical=True)
    _ticks(ax)
    ax.set_xlabel("relative error of the breaking time T_s")
    ax.set_ylabel("seconds (solver only)")
    ax.invert_xaxis()
    ax.set_title("cost of knowing T_s to x" + (f": {label}" if label else ""), fontsize=9)
    ax.legend(fontsize=7)
    return fig


def _fit_line(ax, x, e, order, color):
    """The fitted line ``e = C x^q`` through the points' geometric mean, dashed."""
    x, e = np.asarray(x, float), np.asarray(e, float)
    ok = np.isfinite(e) & (e > 0)
    if ok.sum() < 2 or not math.isfinite(order):
        return
    xm, em = math.exp(np.mean(np.log(x[ok]))), math.exp(np.mean(np.log(e[ok])))
    xx = np.array([x[ok].min(), x[ok].max()])
    ax.loglog(xx, em * (xx / xm) ** order, "--", color=color, lw=0.8)


def continuum_limit_figure(result) -> Figure:
    """The chain against its continuum as the pulse widens: log-log score against the
    pulse's rate per bead ``b eps``, with the fitted slopes (dashed). Left: before
    breaking, pointwise, each score at the chain's alignment (contact ``n`` at
    ``X = eps n``, solid) and L1 at the half-bead offsets (dotted). Right: past breaking,
    the local average over the study's window against the entropy solution (solid) and
    the pointwise scores (dotted).

    Parameters
    ----------
    result : compare.studies.LimitResult

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(9.6, 4.2), layout="constrained")
    axes = fig.subplots(1, 2)
    panels = (("before", (("pointwise", "-"),)),
              ("after", (("averaged", "-"), ("pointwise", ":"))))
    for ax, (when, comps) in zip(axes, panels, strict=True):
        recs = [r for r in result.records if r["when"] == when]
        if not recs:
            continue
        for comp, style in comps:
            for i, score in enumerate(("l1", "l2", "linf")):
                rs = [r for r in recs if r["comparison"] == comp and r["offset"] == 0.0]
                if not rs:
                    continue
                x = [r["b_per_bead"] for r in rs]
                e = [r[score] for r in rs]
                o = result.orders[when][comp][0.0][score]
                what = f"{comp}, " if when == "after" else ""
                ax.loglog(x, e, "o", ls=style, ms=3, color=f"C{i}",
                          label=f"{what}{score} (order {_num(o.fitted, '.2f')})")
                if style == "-":
                    _fit_line(ax, x, e, o.fitted, f"C{i}")
        if when == "before":
            for j, off in enumerate(o for o in result.orders[when]["pointwise"] if o != 0.0):
                rs = [r for r in recs if r["comparison"] == "pointwise" and r["offset"] == off]
                o = result.orders[when]["pointwise"][off]["l1"]
                ax.loglog([r["b_per_bead"] for r in rs], [r["l1"] for r in rs], "s:",
                          ms=3, color=f"C{3 + j}",
                          label=f"l1, X = eps (n {off:+g}) (order {_num(o.fitted, '.2f')})")
        _slopes(ax, [r["b_per_bead"] for r in recs], [r["l1"] for r in recs],
                (1, 2) if when == "before" else (1,))
        _ticks(ax)
        ax.set_xlabel("pulse rate per bead b eps (eps = X per bead; halved per level)")
        ax.set_ylabel("score relative to a (lattice against exact continuum)")
        frac = recs[0]["fraction"]
        ref = recs[0]["reference"]
        extra = (f"; average over {result.window} beads" if when == "after" else
                 "; contact n at X = eps n")
        ax.set_title(f"{when} breaking: T = {frac:g} T_s (exact: {ref}){extra}", fontsize=8)
        ax.legend(fontsize=7)
    fig.suptitle(f"continuum limit of the chain: {result.label} (integrator "
                 f"{result.integrator}; dashed: fitted slopes)", fontsize=9)
    return fig
