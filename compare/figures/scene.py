"""The figures of one scene's result, in the style of the paper's Figs 1-2.

Profiles offset by time, the space-time strain of the lattice record with the shock
times, and the scores against time.  Lattice curves are solid black; the continuum
methods dashed, the first of them (``characteristics`` when present) red as in the
paper. Space is ``X = eps n``, time the lattice time ``t`` (continuum snapshots sit at
``T = eps t``). :func:`scene_figures` draws only what the result holds, each with a
caption that names only what that figure shows.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from ._style import PALETTE, PREDICTED_GREY, as_float, method_colors

__all__ = ["profiles", "scene_figures", "score_series", "scores_over_time", "spacetime"]

#: Vertical spacing of the offset profiles, in units of the largest lattice strain.
OFFSET = 1.2
#: Fraction of the largest strain below which a profile counts as quiet (sets the x range).
QUIET = 2e-2


def _snapshot(field, time: float) -> np.ndarray | None:
    """The row of ``field.strain`` at continuum time ``time`` (None if not stored)."""
    j = int(np.argmin(np.abs(field.t - time)))
    if abs(field.t[j] - time) <= 1e-9 * max(1.0, abs(time)):
        return field.strain[j]
    return None


def _active_range(x: np.ndarray, rows: np.ndarray, pad: float = 0.1) -> tuple[float, float]:
    """The x interval where any row exceeds :data:`QUIET` of the largest value, padded."""
    peak = np.max(np.abs(rows))
    active = np.flatnonzero(np.any(np.abs(rows) > QUIET * peak, axis=0)) if peak > 0 else []
    if len(active) == 0:
        return float(x[0]), float(x[-1])
    lo, hi = float(x[active[0]]), float(x[active[-1]])
    margin = pad * max(hi - lo, float(x[1] - x[0]) if x.size > 1 else 1.0)
    return max(float(x[0]), lo - margin), min(float(x[-1]), hi + margin)


def _shock_note(shock) -> str:
    if shock is None or shock.predicted is None:
        return ""
    return f"predicted $t_s$ = {shock.predicted:.4g}"


def profiles(result, inset: bool = True) -> Figure:
    r"""Strain profiles at the snapshot times, offset upwards (the paper's Figs 1-2, left).

    Each snapshot ``k`` is drawn as :math:`y / y_{max} + 1.2 k` over ``X = eps n``:
    lattice solid black, each continuum method dashed at ``T = eps t``. The vertical
    ticks mark the baselines and carry the times. The optional inset magnifies, at the
    snapshot nearest the predicted shock time, the region of the steepest lattice slope
    (the front for p > 1, the back for p < 1), in raw strain.

    Parameters
    ----------
    result : SceneResult
        Needs ``result.lattice`` (a ``LatticeRun``); uses ``result.continuum``,
        ``result.scene.eps`` and ``result.shock``.
    inset : bool
        Draw the inset when a finite predicted shock time exists.

    Returns
    -------
    matplotlib.figure.Figure
        One main axes holding ``n_t * (1 + n_methods)`` lines (fewer when a method lacks
        a snapshot), plus the inset axes as its child.
    """
    run = result.lattice
    if run is None:
        raise ValueError("`result.lattice` is None: profiles need the lattice snapshots")
    if np.asarray(run.t).size == 0:
        raise ValueError("`result.lattice` holds no snapshot (no [outputs] profile_times): "
                         "profiles need at least one")
    eps = float(result.scene.eps)
    X = eps * np.asarray(run.n, dtype=float)
    scale = float(np.max(np.abs(run.strain))) or 1.0
    colors = method_colors(list(result.continuum))
    fig = Figure(figsize=(6.4, 6.0), layout="constrained")
    ax = fig.add_subplot()
    drawn = set()
    for k, t in enumerate(run.t):
        base = OFFSET * k
        ax.plot(X, run.strain[k] / scale + base, color="k", lw=1.4,
                label="lattice" if k == 0 else None)
        for method, field in result.continuum.items():
            row = _snapshot(field, eps * t)
            if row is not None:  # a method's label on its first drawn snapshot
                ax.plot(field.x, row / scale + base, ls="--", lw=1.2, color=colors[method],
                        label=None if method in drawn else method)
                drawn.add(method)
    baselines = OFFSET * np.arange(len(run.t))
    ax.set_yticks(baselines, [f"t = {t:.4g}" for t in run.t])
    ax.set_xlim(*_active_range(X, run.strain))
    top = baselines[-1] + 1.05 if len(run.t) else 1.0
    lo = -0.15
    shock = result.shock
    want_inset = (inset and shock is not None and shock.predicted is not None
                  and math.isfinite(shock.predicted) and len(run.t) > 0)
    ax.set_ylim(lo, lo + (top - lo) / 0.6 if want_inset else top + 0.1)
    ax.set(xlabel=r"$X = \varepsilon n$", ylabel=r"$y / y_{max}$ + offset",
           title=f"{result.scene.name}: p = {result.scene.p:g}, "
                 f"$\\delta_0$ = {result.scene.delta0:g}, $\\varepsilon$ = {eps:g}")
    ax.legend(loc="upper right", fontsize=8)
    if want_inset:
        _inset(ax, result, X, colors)
    return fig


def _inset(ax, result, X: np.ndarray, colors: dict) -> None:
    """The magnified steepest part at the snapshot nearest the predicted shock time."""
    run, eps, ts = result.lattice, float(result.scene.eps), float(result.shock.predicted)
    k = int(np.argmin(np.abs(run.t - ts)))
    y = run.strain[k]
    steep = int(np.argmax(np.abs(np.gradient(y))))
    hump = X[np.abs(y) >= 0.5 * np.max(np.abs(y))]  # full width at half maximum
    half = max(1.5 * (hump[-1] - hump[0]), 3.0 * eps) if hump.size else 3.0 * eps
    window = (X[steep] - half, X[steep] + half)
    sub = ax.inset_axes([0.05, 0.64, 0.5, 0.33])
    inside = (X >= window[0]) & (X <= window[1])
    sub.plot(X[inside], y[inside], "k.-", lw=1.0, ms=3)
    for method, field in result.continuum.items():
        row = _snapshot(field, eps * run.t[k])
        if row is not None:
            keep = (field.x >= window[0]) & (field.x <= window[1])
            sub.plot(field.x[keep], row[keep], ls="--", lw=1.0, color=colors[method])
    sub.set_xlim(*window)
    sub.set_title(f"t = {run.t[k]:.4g} ({_shock_note(result.shock)})", fontsize=7)
    sub.tick_params(labelsize=6)


def spacetime(result) -> Figure:
    """Space-time strain of the lattice record with the shock times (Figs 1-2, right).

    Parameters
    ----------
    result : SceneResult
        Needs ``result.lattice.record_t`` and ``record_strain``; draws the predicted
        ``t_s`` as a solid grey line and each detector's numerical ``T_S`` dashed.

    Returns
    -------
    matplotlib.figure.Figure
        One axes with a ``pcolormesh`` over (``X = eps n``, ``t``) and a colour bar.
    """
    run = result.lattice
    if run is None or run.record_t is None or run.record_strain is None:
        raise ValueError("`result.lattice` has no space-time record (simulate(record=...))")
    eps = float(result.scene.eps)
    X = eps * np.asarray(run.n, dtype=float)
    t, strain = np.asarray(run.record_t), np.asarray(run.record_strain)
    fig = Figure(figsize=(6.4, 5.0), layout="constrained")
    ax = fig.add_subplot()
    mesh = ax.pcolormesh(X, t, strain, shading="auto", cmap="viridis", rasterized=True)
    fig.colorbar(mesh, ax=ax, label="strain $y_n$")
    shock = result.shock
    if shock is not None:
        span = f"(record ends at t = {t[-1]:.4g})"
        if shock.predicted is not None and math.isfinite(shock.predicted):
            beyond = "" if shock.predicted <= t[-1] else " " + span
            ax.axhline(shock.predicted, color=PREDICTED_GREY, lw=2.0,
                       label=_shock_note(shock) + beyond)
        for i, (name, ts) in enumerate(shock.numerical.items()):
            if ts is not None and math.isfinite(ts):
                beyond = "" if ts <= t[-1] else " " + span
                ax.axhline(ts, color=PALETTE[i % len(PALETTE)], ls="--", lw=1.5,
                           label=f"numerical $T_S$ ({name}) = {ts:.4g}{beyond}")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper left", fontsize=8)
    ax.set_xlim(*_active_range(X, strain))
    ax.set_ylim(t[0], t[-1])
    ax.set(xlabel=r"$X = \varepsilon n$", ylabel="t",
           title=f"{result.scene.name}: space-time strain")
    return fig


def score_series(records: Sequence[dict]) -> dict[str, dict[str, list[tuple[float, float]]]]:
    """Score -> method -> sorted ``(t, value)`` pairs of the records with finite both.

    Only the per-time scores (one record per snapshot): a one-record score such as
    ``onset`` (its value is itself a time) or ``lead_speed`` is no curve over time."""
    from ..scores import SCORES

    points: dict[str, dict[str, list]] = {}
    for rec in records:
        cls = SCORES.get(rec.get("score"))
        if cls is not None and not cls.per_time:
            continue
        t, v = as_float(rec.get("t")), as_float(rec.get("value"))
        if math.isfinite(t) and math.isfinite(v):
            points.setdefault(rec["score"], {}).setdefault(rec["method"], []).append((t, v))
    for methods in points.values():
        for method in methods:
            methods[method].sort()
    return points


def scores_over_time(result) -> Figure:
    """Each score's value against lattice time ``t``, one line per method.

    Parameters
    ----------
    result : SceneResult
        ``result.scores``: records with ``"score"``, ``"method"``, ``"t"``, ``"value"``;
        records without a finite ``t`` or ``value`` are not drawn.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per score that has a drawable record, one line per method; with a
        finite predicted shock time a top axis in units of it.
    """
    points = score_series(result.scores)
    if not points:
        raise ValueError("`result.scores` has no record with a finite `t` and `value`")
    colors = method_colors(list(result.continuum) + [m for s in points.values() for m in s])
    shock = getattr(result, "shock", None)
    ts = None if shock is None else as_float(shock.predicted)
    ts = ts if ts is not None and math.isfinite(ts) and ts > 0 else None
    ncols = min(3, len(points))
    nrows = math.ceil(len(points) / ncols)
    fig = Figure(figsize=(4.0 * ncols, 3.2 * nrows), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    for ax, (score, methods) in zip(axes, points.items(), strict=False):
        for method, tv in methods.items():
            ax.plot([p[0] for p in tv], [p[1] for p in tv], "o-", ms=3, color=colors[method],
                    label=method)
        ax.set(title=score, xlabel="t")
        if ts is not None:
            top = ax.secondary_xaxis("top", functions=(lambda t: t / ts, lambda x: x * ts))
            top.set_xlabel("t / $T_s$ (predicted)", fontsize=7)
        ax.legend(fontsize=7)
    for ax in axes[len(points):]:
        ax.set_visible(False)
    return fig


def _legend(fig) -> list[str]:
    return fig.axes[0].get_legend_handles_labels()[1] if fig.axes else []


def _profiles_caption(fig) -> str:
    methods = [m for m in _legend(fig) if m != "lattice"]
    return ("strain profiles offset by time, lattice (solid black)"
            + (f" and continuum {', '.join(methods)} (dashed)" if methods else ""))


def _spacetime_caption(fig) -> str:
    labels = _legend(fig)
    parts = (["the predicted shock time (grey line)"]
             if any(x.startswith("predicted") for x in labels) else [])
    parts += (["the numerical shock times (dashed lines)"]
              if any(x.startswith("numerical") for x in labels) else [])
    return "space-time strain of the lattice" + (f" with {' and '.join(parts)}"
                                                  if parts else "")


def _scores_caption(fig) -> str:
    titles = [ax.get_title() for ax in fig.axes if ax.get_visible()]
    return f"{', '.join(titles)} against lattice time t, one line per continuum method"


def scene_figures(result) -> dict[str, tuple[Figure, str]]:
    """The figures of one result that it holds the data for: name -> (figure, caption).

    ``profiles`` (lattice snapshots), ``spacetime`` (the lattice's space-time record, two
    rows at least), ``scores`` (a per-time score record with finite ``t`` and
    ``value``), in this order. Each caption is read off the figure drawn (its legend
    and panel titles), so it names only what the figure shows.
    """
    import compare.figures as family  # looked up at call time: a caller may wrap them

    run, name = result.lattice, result.scene.name
    record = None if run is None else getattr(run, "record_t", None)
    wanted = (
        ("profiles", run is not None and np.asarray(run.t).size > 0, family.profiles,
         _profiles_caption),
        ("spacetime", record is not None and np.asarray(record).size > 1, family.spacetime,
         _spacetime_caption),
        ("scores", bool(score_series(result.scores)), family.scores_over_time,
         _scores_caption),
    )
    out = {}
    for key, present, make, caption in wanted:
        if present:
            fig = make(result)
            out[key] = (fig, f"{name}: {caption(fig)}")
    return out


def spacetime_panels(panels: Sequence[dict], suptitle: str = "") -> Figure:
    """Space-time strain of several lattice runs side by side (the demo's figure).

    Parameters
    ----------
    panels : sequence of dict
        Each ``{"title", "n", "t", "strain"}`` (contact indices, record times, the
        record (n_t, n_c)) and optionally ``"t_s"`` (a predicted shock time, drawn as a
        grey line with its value in the legend) and ``"xlim"``.
    suptitle : str

    Returns
    -------
    matplotlib.figure.Figure
        One axes per panel, sharing the time axis, each with its colour bar.
    """
    if not panels:
        raise ValueError("`panels` is empty: nothing to plot")
    fig = Figure(figsize=(4.0 * len(panels), 4.0), layout="constrained")
    axes = fig.subplots(1, len(panels), sharey=True, squeeze=False)[0]
    for ax, panel in zip(axes, panels, strict=True):
        mesh = ax.pcolormesh(panel["n"], panel["t"], panel["strain"], shading="auto",
                             cmap="viridis", rasterized=True)
        ts = panel.get("t_s")
        if ts is not None and math.isfinite(ts):
            ax.axhline(ts, color=PREDICTED_GREY, lw=1.5, label=f"predicted $t_s$ = {ts:.1f}")
            ax.legend(loc="upper left", fontsize=8)
        ax.set(title=panel["title"], xlabel="contact n")
        if panel.get("xlim") is not None:
            ax.set_xlim(*panel["xlim"])
        fig.colorbar(mesh, ax=ax, label="strain $y_n$")
    axes[0].set_ylabel("t")
    if suptitle:
        fig.suptitle(suptitle, fontsize=10)
    return fig
