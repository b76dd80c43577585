"""The figures of a sweep: shock times and scores against a swept parameter.

:func:`shock_time_vs` is the one plotter of ``shock_time_vs_<axis>.png``, for the
paper's Figs 3-4 in ``hertzshock reproduce`` and for every :mod:`compare.sweeps`
summary: numerical (black squares) and predicted (red circles) shock time against
``axis``, one panel per value of the other parameters.  :func:`scores_vs` draws the
scores of a sweep against an axis, each per-time score selected by its *profile-time
index* (the k-th of the scene's profile times), so a sweep whose profile times are
written in units of the predicted ``T_s`` (``"2 Ts"``) shows every point, each at its
own time; the panel says the time in units of ``T_s``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

from ._style import as_float

__all__ = ["scores_vs", "shock_time_vs", "summary_figures", "sweep_figures"]

#: Panels of one figure at most (further values of the other parameters are left out).
MAX_PANELS = 12
#: Profile-time rows of a scores figure at most (evenly chosen, the last one kept).
MAX_TIMES = 4
#: Panels per row.
COLUMNS = 4
NAMES = {"p": "p", "delta0": r"$\delta_0$"}


def _name(column: str) -> str:
    return NAMES.get(column, column)


def _wide(values) -> bool:
    """Positive values spanning a factor 50 or more: drawn on a log axis."""
    v = np.asarray([x for x in values if math.isfinite(x)], float)
    return v.size > 1 and bool((v > 0).all()) and v.max() / v.min() >= 50


def _panel_title(panels: Sequence[str], values: tuple) -> str:
    return ", ".join(f"{_name(c)} = {v:g}" if isinstance(v, float) else f"{_name(c)} = {v}"
                     for c, v in zip(panels, values, strict=True))


def _grid(n: int, width: float = 4.2, height: float = 3.8):
    cols = min(COLUMNS, max(n, 1))
    rows = math.ceil(max(n, 1) / cols)
    fig = Figure(figsize=(width * cols, height * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    return fig, axes


def shock_time_vs(table: Sequence[dict], axis: str, log: bool | None = False,
                  panels: Sequence[str] | None = None, title: str | None = None) -> Figure:
    """Numerical and predicted shock time against ``axis`` (the paper's Figs 3-4).

    Parameters
    ----------
    table : sequence of dict
        Rows with ``axis``, ``"predicted"`` and ``"numerical"`` (lattice times; NaN or
        None where missing: a failed point keeps its predicted time).
    axis : str
        The horizontal variable, a key of every row (``"p"``, ``"delta0"``, ...).
    log : bool or None
        Log-log axes (Fig 4; rows with a non-positive ``axis`` value are left out);
        ``None``: each axis logarithmic when its positive values span a factor 50.
    panels : sequence of str, optional
        Columns whose values split the panels (default: ``delta0`` against ``p`` and
        ``p`` against ``delta0``, when the rows have it; nothing otherwise).
    title : str, optional
        The figure's title (e.g. the sweep's name).

    Returns
    -------
    matplotlib.figure.Figure
        One axes per panel (at most :data:`MAX_PANELS`), each with two lines:
        numerical (black squares) and predicted (red circles).
    """
    rows = list(table)
    if not rows:
        raise ValueError("`table` is empty: nothing to plot")
    if not all(axis in r for r in rows):
        raise ValueError(f"`axis` must be a column of every row (e.g. 'p' or 'delta0'), "
                         f"got {axis!r}; columns: {sorted(rows[0])}")
    if panels is None:
        other = {"p": "delta0", "delta0": "p"}.get(axis)
        panels = (other,) if other is not None and all(other in r for r in rows) else ()
    panels = tuple(panels)
    groups: dict = {}
    for r in rows:
        if log and not as_float(r[axis]) > 0:
            continue
        groups.setdefault(tuple(r.get(c) for c in panels), []).append(r)
    keys = sorted(groups, key=lambda k: tuple(as_float(v) for v in k))[:MAX_PANELS]
    if not keys:
        raise ValueError(f"`table` has no row to draw against {axis!r}")
    fig, axes = _grid(len(keys))
    for ax, key in zip(axes, keys, strict=False):
        group = sorted(groups[key], key=lambda r: as_float(r[axis]))
        x = np.array([as_float(r[axis]) for r in group])
        ys = []
        for col, style in (("numerical", dict(marker="s", color="k")),
                           ("predicted", dict(marker="o", color="tab:red"))):
            y = np.array([as_float(r.get(col)) for r in group])
            if not np.isfinite(y).any():
                continue  # nothing to draw: no line, no legend entry
            ys += list(y)
            ax.plot(x, y, ls="none", mfc="none", ms=7, mew=1.5, label=col, **style)
        if log or (log is None and _wide(x)):
            ax.set_xscale("log")
        if log or (log is None and _wide(ys)):
            ax.set_yscale("log")
        ax.set(xlabel=_name(axis), ylabel="shock time $t_s$ (lattice)",
               title=_panel_title(panels, key) if panels else "")
        if ax.lines:
            ax.legend(fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig


def _index_label(group: Sequence[dict]) -> str:
    """The profile time of one index across points: in T_s units when that is what the
    points share, else the lattice times' range."""
    ratio = [as_float(r.get("t_over_ts")) for r in group]
    ratio = [x for x in ratio if math.isfinite(x)]
    t = [as_float(r.get("t")) for r in group if math.isfinite(as_float(r.get("t")))]
    if ratio and max(ratio) - min(ratio) <= 1e-9 * max(1.0, max(ratio)):
        return f"t = {ratio[0]:.3g} $T_s$"
    if t and max(t) == min(t):
        span = f" ({min(ratio):.3g}-{max(ratio):.3g} $T_s$)" if ratio else ""
        return f"t = {t[0]:.4g}{span}"
    span = f"{min(ratio):.3g}-{max(ratio):.3g} $T_s$" if ratio else (
        f"t = {min(t):.4g}-{max(t):.4g}" if t else "")
    return span


def scores_vs(srows: Sequence[dict], axis: str, title: str | None = None) -> Figure:
    """Scores of a sweep against ``axis``, per-time scores by profile-time index.

    Parameters
    ----------
    srows : sequence of dict
        Score rows (:func:`compare.sweeps.summary.score_rows`): ``score``, ``method``,
        ``value``, ``axis``; the per-time ones also ``time_index`` (position among the
        point's profile times), ``t`` and ``t_over_ts``; ``onset`` rows their value in
        lattice time (drawn in units of ``T_s`` when the row has ``predicted``).
    axis : str
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
        One row of panels per profile-time index drawn (at most :data:`MAX_TIMES`), one
        column per per-time score; then one panel per one-record score (``onset``,
        ``lead_speed``). One line per method (and value of the other axes); records
        aggregated over sub-bead phases (``phases`` > 1, ``min``, ``max``) get their
        range as a band.
    """
    per_time = [r for r in srows if r.get("time_index") is not None]
    single = [r for r in srows if r.get("time_index") is None]
    scores = sorted({r["score"] for r in per_time})
    indices = sorted({int(r["time_index"]) for r in per_time})
    if len(indices) > MAX_TIMES:
        picks = np.linspace(0, len(indices) - 1, MAX_TIMES)
        indices = [indices[i] for i in sorted({round(x) for x in picks})]
    singles = sorted({r["score"] for r in single})
    cells = [(s, k) for k in indices for s in scores] + [(s, None) for s in singles]
    if not cells:
        raise ValueError("`srows` holds no score row to draw")
    fig, axes = _grid(len(cells), 4.0, 3.4)
    for ax, (score, k) in zip(axes, cells, strict=False):
        rows = [r for r in (per_time if k is not None else single)
                if r["score"] == score and (k is None or int(r["time_index"]) == k)]
        in_ts = score == "onset" and all(as_float(r.get("predicted")) > 0 for r in rows)
        for (method, other), group in sorted(_lines(rows, axis).items()):
            group = sorted(group, key=lambda r: as_float(r[axis]))
            x = np.array([as_float(r[axis]) for r in group])
            y = np.array([as_float(r.get("value")) / (as_float(r["predicted"]) if in_ts
                                                       else 1.0) for r in group])
            if np.isfinite(y).any():
                (line,) = ax.plot(x, y, marker="o", ms=4, label=f"{method} {other}".strip())
                _spread(ax, x, group, line.get_color(), in_ts)
        if _wide([as_float(r[axis]) for r in rows]):
            ax.set_xscale("log")
        if k is not None:
            name = f"{score} at {_index_label(rows)}"
        else:
            name = f"{score} time / $T_s$" if in_ts else (
                f"{score} (lattice time)" if score == "onset" else score)
        ax.set(xlabel=_name(axis), title=name)
        ax.title.set_fontsize(9)
        if ax.lines:
            ax.legend(fontsize=7)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig


def _spread(ax, x, group, color, in_ts: bool) -> None:
    """The [min, max] band of records aggregated over sub-bead phases (``phases`` > 1),
    labelled as such; nothing for single-phase records."""
    if not all((r.get("phases") or 1) > 1 for r in group):
        return
    scale = np.array([as_float(r["predicted"]) if in_ts else 1.0 for r in group])
    lo = np.array([as_float(r.get("min")) for r in group]) / scale
    hi = np.array([as_float(r.get("max")) for r in group]) / scale
    if np.isfinite(lo).any() and np.isfinite(hi).any():
        ax.fill_between(x, lo, hi, color=color, alpha=0.2, lw=0,
                        label=f"[min, max] over {group[0]['phases']} phases")


def _lines(rows, axis) -> dict:
    """(method, "other=value, ...") -> rows: one line per method and value of the axes
    other than ``axis`` (given in each row's ``_others``)."""
    out: dict = {}
    for r in rows:
        others = r.get("_others") or {}
        label = ", ".join(f"{c}={v:g}" if isinstance(v, float) else f"{c}={v}"
                          for c, v in others.items() if c != axis)
        out.setdefault((r["method"], label), []).append(r)
    return out


def _sweep_rows(table: Sequence[dict], axis: str, log: bool) -> list[dict]:
    """The rows of the sweeps along ``axis`` (rows grouped by ``"figure"`` when given)."""
    groups: dict = {}
    for row in table:
        if not log or float(row[axis]) > 0:
            groups.setdefault(row.get("figure"), []).append(row)
    return [r for rows in groups.values() if len({float(r[axis]) for r in rows}) > 1
            for r in rows]


def sweep_figures(table: Sequence[dict]) -> dict[str, tuple[Figure, str]]:
    """Figs 3-4 of a shock-time table: ``shock_time_vs_p`` and (log-log)
    ``shock_time_vs_delta0``, each drawn from the sweeps that vary that parameter."""
    import compare.figures as family  # looked up at call time: a caller may wrap it

    out = {}
    for axis, log in (("p", False), ("delta0", True)):
        rows = _sweep_rows(table, axis, log)
        if rows:
            fig = family.shock_time_vs(rows, axis, log=log)
            out[f"shock_time_vs_{axis}"] = (fig, _shock_caption(fig, axis))
    return out


def _shock_caption(fig, axis: str) -> str:
    labels = {x for ax in fig.axes if ax.get_visible()
              for x in ax.get_legend_handles_labels()[1]}
    drawn = [what for key, what in (("numerical", "numerical (black squares)"),
                                    ("predicted", "predicted (red circles)"))
             if key in labels]
    return f"shock time against {axis}: {' and '.join(drawn)}"


def summary_figures(rows: Sequence[dict], srows: Sequence[dict],
                    axis_columns: Sequence[str], title: str | None = None) -> dict:
    """A sweep summary's figures, file name -> (figure, caption), for every numeric axis
    with more than one value: ``shock_time_vs_<axis>.png`` (every point with a predicted
    time, failed ones included) and ``scores_vs_<axis>.png``."""
    out = {}
    for col in axis_columns:
        values = {r.get(col) for r in rows}
        if len(values) < 2 or not all(isinstance(v, int | float) and not isinstance(v, bool)
                                      for v in values):
            continue
        others = [c for c in axis_columns if c != col]
        drawable = [r for r in rows if "predicted" in r and (
            math.isfinite(as_float(r.get("predicted")))
            or math.isfinite(as_float(r.get("numerical"))))]
        if drawable:
            fig = shock_time_vs(drawable, col, log=None, panels=others, title=title)
            out[f"shock_time_vs_{col}.png"] = (fig, _shock_caption(fig, col))
        mine = [{**r, "_others": {c: r.get(c) for c in others}} for r in srows]
        if mine and len({r.get(col) for r in mine}) > 1:
            fig = scores_vs(mine, col, title=title)
            out[f"scores_vs_{col}.png"] = (
                fig, f"scores against {col}: the per-time ones at each profile time "
                     "(the k-th of every point's times), one line per method")
    return out
