"""The figures of a sweep: shock times and scores against a swept parameter.

:func:`shock_time_vs` is the one plotter of ``shock_time_vs_<axis>.png``, for the
paper's Figs 3-4 in ``hertzshock reproduce`` and for every :mod:`compare.sweeps`
summary: each detector's numerical shock time (the paper's criterion as black squares,
``hump`` as blue diamonds) and the predicted one (red circles) against ``axis``, one
panel per value of the other parameters; a point where a series is undefined (a detector
that never tripped, a failed run) is an open triangle on the panel's top edge, counted
in the legend and the caption, never dropped.  :func:`scores_vs` draws the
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


def _plain_title(panels: Sequence[str], values: tuple) -> str:
    """A panel's values in plain text (captions): ``"p = 0.5"``."""
    return ", ".join(f"{c} = {v:g}" if isinstance(v, float) else f"{c} = {v}"
                     for c, v in zip(panels, values, strict=True))


def _grid(n: int, width: float = 4.2, height: float = 3.8):
    cols = min(COLUMNS, max(n, 1))
    rows = math.ceil(max(n, 1) / cols)
    fig = Figure(figsize=(width * cols, height * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    return fig, axes


#: The drawn style of each detector's numerical shock times (``numerical_<name>``
#: columns): the paper's criterion is the reproduced series, black squares as in the
#: paper; others after it.
DETECTOR_STYLES = {
    "paper": dict(marker="s", color="k", label="numerical, the paper's criterion"),
    "hump": dict(marker="D", color="tab:blue", label="numerical, hump detector"),
}
#: Markers and colours of further detectors, in order.
OTHER_STYLES = (("v", "tab:green"), ("P", "tab:purple"), ("X", "tab:brown"))
PREDICTED_STYLE = dict(marker="o", color="tab:red", label="predicted")
#: Marker of a point where a series is undefined: open, on the panel's top edge.
UNDEFINED_MARKER = "^"
#: Height (axes fraction) of the first series' undefined markers; each next one lower.
UNDEFINED_Y, UNDEFINED_STEP = 0.97, 0.045
_MARKER_WORDS = {"s": "squares", "D": "diamonds", "o": "circles", "v": "down triangles",
                 "P": "pluses", "X": "crosses"}
_COLOR_WORDS = {"k": "black", "tab:blue": "blue", "tab:red": "red", "tab:green": "green",
                "tab:purple": "purple", "tab:brown": "brown"}


def _detectors(rows: Sequence[dict]) -> list[str]:
    """The detectors with a ``numerical_<name>`` column, the paper's criterion first."""
    names = [k[len("numerical_"):] for k in dict.fromkeys(k for r in rows for k in r)
             if k.startswith("numerical_")]
    return sorted(names, key=lambda name: name != "paper")


def _series(rows: Sequence[dict]) -> list[tuple[str, dict]]:
    """(column, style with its ``label``) of each series a shock-time figure may draw:
    one per detector column then ``predicted``; rows with a single ``numerical``
    column (no detector named) draw it as black squares."""
    names = _detectors(rows)
    if not names:
        return [("numerical", dict(marker="s", color="k", label="numerical")),
                ("predicted", PREDICTED_STYLE)]
    out, others = [], iter(OTHER_STYLES * (1 + len(names) // len(OTHER_STYLES)))
    for name in names:
        style = DETECTOR_STYLES.get(name)
        if style is None:
            marker, color = next(others)
            style = dict(marker=marker, color=color, label=f"numerical, {name} detector")
        out.append((f"numerical_{name}", style))
    return [*out, ("predicted", PREDICTED_STYLE)]


def _groups(rows: Sequence[dict], axis: str, log, panels: tuple):
    """(panel keys drawn, key -> rows sorted along ``axis``, rows left off a log axis,
    panels left out beyond :data:`MAX_PANELS`)."""
    groups: dict = {}
    off = []
    for r in rows:
        if log and not as_float(r[axis]) > 0:
            off.append(r)
            continue
        groups.setdefault(tuple(r.get(c) for c in panels), []).append(r)
    keys = sorted(groups, key=lambda k: tuple(as_float(v) for v in k))
    return (keys[:MAX_PANELS], {k: sorted(groups[k], key=lambda r: as_float(r[axis]))
                                for k in keys}, off, len(keys) - len(keys[:MAX_PANELS]))


def _default_panels(rows: Sequence[dict], axis: str) -> tuple:
    other = {"p": "delta0", "delta0": "p"}.get(axis)
    return (other,) if other is not None and all(other in r for r in rows) else ()


def shock_time_vs(table: Sequence[dict], axis: str, log: bool | None = False,
                  panels: Sequence[str] | None = None, title: str | None = None) -> Figure:
    """Numerical and predicted shock time against ``axis`` (the paper's Figs 3-4).

    Parameters
    ----------
    table : sequence of dict
        Rows with ``axis``, ``"predicted"`` and each detector's numerical time as
        ``"numerical_<detector>"`` (lattice times; NaN or None where undefined: the
        detector did not trip, or the point failed and kept only its predicted time).
        Rows without a detector column may give one ``"numerical"`` instead.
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
        One axes per panel (at most :data:`MAX_PANELS`), each with one line per series
        that has a value somewhere in the table: the paper's criterion (black squares,
        "numerical, the paper's criterion"), every other detector (``hump``: blue
        diamonds), predicted (red circles); then, per series undefined at some of the
        panel's points, those points as open triangles on the panel's top edge,
        labelled ``"<series>: undefined at k of n"``.
    """
    rows = list(table)
    if not rows:
        raise ValueError("`table` is empty: nothing to plot")
    if not all(axis in r for r in rows):
        raise ValueError(f"`axis` must be a column of every row (e.g. 'p' or 'delta0'), "
                         f"got {axis!r}; columns: {sorted(rows[0])}")
    panels = tuple(_default_panels(rows, axis) if panels is None else panels)
    keys, groups, _, _ = _groups(rows, axis, log, panels)
    if not keys:
        raise ValueError(f"`table` has no row to draw against {axis!r}")
    series = [(col, style) for col, style in _series(rows)
              if any(math.isfinite(as_float(r.get(col))) for k in keys for r in groups[k])]
    fig, axes = _grid(len(keys))
    for ax, key in zip(axes, keys, strict=False):
        group = groups[key]
        x = np.array([as_float(r[axis]) for r in group])
        ys = []
        for col, style in series:
            y = np.array([as_float(r.get(col)) for r in group])
            ys += list(y)
            ax.plot(x, y, ls="none", mfc="none", ms=7, mew=1.5, **style)
        for i, (col, style) in enumerate(series):
            _undefined_marks(ax, x, [as_float(r.get(col)) for r in group], style, i)
        if log or (log is None and _wide(x)):
            ax.set_xscale("log")
        if log or (log is None and _wide(ys)):
            ax.set_yscale("log")
        ax.set(xlabel=_name(axis), ylabel="shock time $t_s$ (lattice)",
               title=_panel_title(panels, key) if panels else "")
        if ax.lines:  # below the panel: never over a point
            ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=2)
    if title:
        fig.suptitle(title, fontsize=10)
    return fig


def _short(style: dict) -> str:
    """A series' short name: ``"paper's criterion"``, ``"hump"``, ``"predicted"``."""
    label = style["label"]
    return label.removeprefix("numerical, ").removesuffix(" detector").replace(
        "the paper's", "paper's")


def _undefined_marks(ax, x, y, style: dict, index: int) -> None:
    """The points where a series is undefined: open triangles on the top edge."""
    bad = ~np.isfinite(np.asarray(y, dtype=float))
    if not bad.any():
        return
    ax.plot(x[bad], np.full(int(bad.sum()), UNDEFINED_Y - index * UNDEFINED_STEP),
            transform=ax.get_xaxis_transform(), clip_on=False, ls="none",
            marker=UNDEFINED_MARKER, mfc="none", mec=style["color"], ms=7, mew=1.2,
            label=f"{_short(style)}: undefined at {int(bad.sum())} of {bad.size}")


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
    """The rows of the sweeps along ``axis`` (rows grouped by ``"figure"`` when given):
    the groups with more than one value of ``axis`` (positive ones on a log axis), all
    their rows (the plotter leaves the non-positive ones off a log axis and the caption
    counts them)."""
    groups: dict = {}
    for row in table:
        groups.setdefault(row.get("figure"), []).append(row)
    return [r for rows in groups.values()
            if len({float(r[axis]) for r in rows if not log or float(r[axis]) > 0}) > 1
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
            out[f"shock_time_vs_{axis}"] = (fig, _shock_caption(fig, axis, rows, log))
    return out


def _words(style: dict) -> str:
    """``"black squares"``: how a series is drawn, in words."""
    return (f"{_COLOR_WORDS.get(style['color'], style['color'])} "
            f"{_MARKER_WORDS.get(style['marker'], 'markers')}")


def _meaning(col: str, rows: Sequence[dict]) -> str:
    """What a series measures, with the detector's parameters (its defaults, which
    every scene's run uses; the check interval is the rows' ``resolution``)."""
    if col == "predicted":
        return ("T_s = -1 / min phi(Y0)', when the characteristics first cross (the "
                "continuum's gradient catastrophe)")
    name = col.removeprefix("numerical_")
    from ..detect import DETECTORS, get_detector

    if name not in DETECTORS:
        return f"the first time the `{name}` detector tripped"
    d = get_detector(name).describe()
    if name == "paper":
        return (f"the first time the differences of adjacent strains y_(n+1) - y_n "
                f"larger than {d['tol']:g} max|y| change sign {d['min_changes']} or more "
                "times anywhere along the chain (the first slope reversal anywhere, "
                "small ripples ahead of and behind the pulse included)")
    if name == "hump":
        return (f"the same count over the differences inside the main hump "
                f"y > {d['theta']:g} max y only (a slope reversal of the pulse itself, "
                "which needs a dispersive oscillation deep enough to reverse its slope)")
    return f"the first time the `{name}` detector tripped ({_params_words(d)})"


def _params_words(d: dict) -> str:
    return ", ".join(f"{k} {v:g}" if isinstance(v, float) else f"{k} {v}"
                     for k, v in d.items() if k != "detector")


def _where(xs: Sequence[float], all_x: Sequence[float], axis: str) -> str:
    """The undefined points' positions: ``"delta0 <= 0.0003"`` when they are the
    smallest values, ``">="`` the largest, else listed."""
    xs, all_x = sorted(xs), sorted(all_x)
    if xs == all_x[:len(xs)] and len(xs) < len(all_x):
        return f"{axis} <= {xs[-1]:g}"
    if xs == all_x[len(all_x) - len(xs):] and len(xs) < len(all_x):
        return f"{axis} >= {xs[0]:g}"
    return f"{axis} = " + ", ".join(f"{x:g}" for x in xs)


def _undefined_note(col: str, style: dict, keys, groups, axis: str, panels) -> str:
    """``"hump at 2 of 12 points (p = 0.5: delta0 <= 0.0003): it did not trip within
    the run"``, or "" when the series is defined everywhere."""
    places, bad, total, failed = [], 0, 0, 0
    for key in keys:
        group = groups[key]
        total += len(group)
        out = [r for r in group if not math.isfinite(as_float(r.get(col)))]
        if not out:
            continue
        bad += len(out)
        failed += sum(r.get("status", "ok") != "ok" for r in out)
        where = _where([as_float(r[axis]) for r in out],
                       [as_float(r[axis]) for r in group], axis)
        places.append(f"{_plain_title(panels, key)}: {where}" if panels else where)
    if not bad:
        return ""
    why = ("no prediction" if col == "predicted" else "it did not trip within the run")
    if failed:
        why = (f"{failed} failed run(s)" if failed == bad else
               f"{failed} failed run(s), elsewhere {why}")
    return f"{_short(style)} at {bad} of {total} points ({'; '.join(places)}): {why}"


def _shock_caption(fig, axis: str, rows: Sequence[dict] = (), log=False,
                   panels: Sequence[str] | None = None) -> str:
    """The caption of a :func:`shock_time_vs` figure: what each drawn series is and
    measures (read off the figure's legends), the points where one is undefined (from
    ``rows``, drawn by the same rules), the rows left off a log axis."""
    labels = {x for ax in fig.axes if ax.get_visible()
              for x in ax.get_legend_handles_labels()[1]}
    rows = list(rows)
    panels = tuple(_default_panels(rows, axis) if panels is None else panels)
    keys, groups, off, beyond = _groups(rows, axis, log, panels)
    parts, missing, notes = [], [], []
    for col, style in _series(rows):
        if style["label"] not in labels:
            missing.append(_short(style))
            continue
        parts.append(f"{_words(style).capitalize()} ({style['label']}): "
                     f"{_meaning(col, rows)}.")
        note = _undefined_note(col, style, keys, groups, axis, panels)
        if note:
            notes.append(note)
    tail = []
    if notes:
        tail.append("Undefined (open triangles on the top edge): " + "; ".join(notes) + ".")
    if off:
        tail.append(f"{len(off)} point(s) with {axis} <= 0 left off the log axis.")
    if beyond:
        tail.append(f"{beyond} further panel(s) beyond {MAX_PANELS} not drawn.")
    if not _detectors(rows):  # one unnamed numerical column
        drawn = [what for key, what in (("numerical", "numerical (black squares)"),
                                        ("predicted", "predicted (red circles)"))
                 if key in labels]
        head = f"shock time against {axis}: {' and '.join(drawn)}"
        return " ".join([head + "." if tail else head, *tail])
    res = {as_float(r.get("resolution")) for r in rows}
    every = (f", the detectors checked every {res.pop():g}" if len(res) == 1
             and all(math.isfinite(x) for x in res) else "")
    split = f", one panel per {', '.join(panels)}" if panels else ""
    text = [f"Shock time against {axis}{split}.", *parts,
            f"All times in lattice units{every}.", *tail]
    if missing:
        text.append(f"No value at any point (not drawn): {', '.join(missing)}.")
    return " ".join(text)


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
        drawable = [r for r in rows if "predicted" in r and any(
            math.isfinite(as_float(r.get(c))) for c, _ in _series(rows))]
        if drawable:
            fig = shock_time_vs(drawable, col, log=None, panels=others, title=title)
            out[f"shock_time_vs_{col}.png"] = (fig, _shock_caption(fig, col, drawable, None,
                                                                   others))
        mine = [{**r, "_others": {c: r.get(c) for c in others}} for r in srows]
        if mine and len({r.get(col) for r in mine}) > 1:
            fig = scores_vs(mine, col, title=title)
            out[f"scores_vs_{col}.png"] = (
                fig, f"scores against {col}: the per-time ones at each profile time "
                     "(the k-th of every point's times), one line per method")
    return out
