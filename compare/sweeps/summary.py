"""A sweep's summaries: the tidy tables, the NetCDF dataset, the figures and the report.

``summary.csv`` and ``summary.nc`` hold one row per point (its axis values, the scene's
p, delta0, eps, a, b, status, error, predicted and numerical shock times, seconds);
``scores.csv`` one row per score record (point, method, score, t, value, ...) when the
scene asks for scores.  Figures: ``shock_time_vs_<axis>.png`` (predicted and numerical
``t_s`` against each axis, one line per value of the other axes) and
``scores_vs_<axis>.png``.  All numbers are lattice times, as in the scene reports.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence

import numpy as np
from matplotlib.figure import Figure

__all__ = ["point_rows", "score_rows", "to_csv", "to_dataset", "figures"]

#: The scene values every summary row carries, whatever the axes.
SCENE_COLUMNS = {"p": "material.p", "delta0": "material.delta0", "eps": "initial.eps",
                 "a": "initial.a", "b": "initial.b"}
_MAX_LINES = 12


def _scene_value(scene, dotted):
    table, _, key = dotted.partition(".")
    return getattr(scene, table)[key]


def point_rows(points, records: dict, columns: dict) -> list[dict]:
    """One row per point; ``status`` is ``"ok"``, ``"error"`` or ``"missing"``."""
    rows = []
    for pt in points:
        rec = records.get(pt.key)
        row = {"point": pt.index, **{columns[a]: v for a, v in pt.values.items()}}
        for col, dotted in SCENE_COLUMNS.items():
            row.setdefault(col, _scene_value(pt.scene, dotted))
        row["status"] = rec["status"] if rec else "missing"
        err = rec.get("error") if rec else None
        row["error"] = f"{err['type']}: {err['message']}" if err else ""
        shock = (rec.get("result") or {}).get("shock") if rec else None
        if pt.scene.outputs["shock_time"]:
            numerical = (shock or {}).get("numerical") or {}
            row["predicted"] = (shock or {}).get("predicted", math.nan)
            row["degenerate"] = (shock or {}).get("degenerate")
            for det in pt.scene.outputs["detectors"]:
                row[f"numerical_{det}"] = numerical.get(det, math.nan)
            first = pt.scene.outputs["detectors"][0] if pt.scene.outputs["detectors"] else None
            row["numerical"] = numerical.get("hump", numerical.get(first, math.nan))
        row["seconds"] = rec.get("seconds") if rec else None
        row["key"] = pt.key[:16]
        rows.append(row)
    return rows


def score_rows(points, records: dict, columns: dict) -> list[dict]:
    """One row per score record of every finished point."""
    rows = []
    for pt in points:
        rec = records.get(pt.key)
        if not rec or rec["status"] != "ok":
            continue
        for score in rec["result"].get("scores") or []:
            rows.append({"point": pt.index,
                         **{columns[a]: v for a, v in pt.values.items()}, **score})
    return rows


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, dict | list):
        return str(v)
    return v


def to_csv(rows: Sequence[dict]) -> str:
    """CSV text of ``rows`` (the union of their keys, first-seen order; empty for None)."""
    keys = list(dict.fromkeys(k for r in rows for k in r))
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=keys, lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({k: _cell(r.get(k)) for k in keys})
    return buf.getvalue()


def _column(values):
    """A numpy column: float (None -> NaN), int, bool as int8, or str."""
    present = [v for v in values if v is not None]
    if present and all(isinstance(v, bool) for v in present):
        return np.array([-1 if v is None else int(v) for v in values], dtype=np.int8), True
    if present and all(isinstance(v, int | float) and not isinstance(v, bool)
                       for v in present):
        if all(isinstance(v, int) for v in present) and len(present) == len(values):
            return np.array(values, dtype=np.int64), False
        return np.array([math.nan if v is None else float(v) for v in values]), False
    return np.array(["" if v is None else str(v) for v in values], dtype=object), False


def to_dataset(rows: Sequence[dict], axis_columns: Sequence[str], grid: bool, attrs: dict):
    """The point table as an ``xarray.Dataset``.

    With ``grid`` and every point present, the variables are laid out over the axes
    (``ds.sel(p=1.5, delta0=1e-3)``); otherwise over ``point`` with the axes as
    coordinates.  Booleans are stored as int8 (-1 where missing), attribute ``"boolean"``.
    """
    import xarray as xr

    keys = list(dict.fromkeys(k for r in rows for k in r))
    data = {}
    for k in keys:
        col, boolean = _column([r.get(k) for r in rows])
        data[k] = ("point", col, {"boolean": "1"} if boolean else {})
    ds = xr.Dataset({k: v for k, v in data.items() if k not in axis_columns},
                    coords={k: data[k] for k in axis_columns}, attrs=attrs)
    complete = rows and all(r["status"] != "missing" for r in rows)
    if grid and complete:
        try:
            if len(axis_columns) == 1:
                return ds.swap_dims(point=axis_columns[0])
            return ds.set_index(point=list(axis_columns)).unstack("point")
        except ValueError:  # repeated axis values: keep the flat layout
            pass
    return ds


# --- figures ----------------------------------------------------------------------------

def _numeric(rows, col):
    vals = [r.get(col) for r in rows]
    return all(isinstance(v, int | float) and not isinstance(v, bool) for v in vals)


def _log(values) -> bool:
    v = np.asarray([x for x in values if x is not None and np.isfinite(x)], float)
    return v.size > 1 and bool((v > 0).all()) and v.max() / v.min() >= 50


def _groups(rows, others):
    groups: dict = {}
    for r in rows:
        groups.setdefault(tuple(r.get(o) for o in others), []).append(r)
    return list(groups.items())[:_MAX_LINES]


def _label(others, values):
    return ", ".join(f"{o}={v:g}" if isinstance(v, float) else f"{o}={v}"
                     for o, v in zip(others, values, strict=True))


def _shock_figure(rows, col, others) -> Figure:
    fig = Figure(figsize=(6.4, 4.2), layout="constrained")
    ax = fig.subplots()
    colors = [f"C{i}" for i in range(10)]
    ys = []
    for i, (values, group) in enumerate(_groups(rows, others)):
        group = sorted(group, key=lambda r: r[col])
        x = np.array([r[col] for r in group], float)
        color = colors[i % len(colors)] if others else "k"
        label = _label(others, values)
        for key, marker, ls, name in (("numerical", "s", "-", "numerical"),
                                      ("predicted", "o", "--", "predicted")):
            y = np.array([math.nan if r.get(key) is None else float(r[key]) for r in group])
            ys += list(y)
            ax.plot(x, y, marker=marker, ls=ls, mfc="none", ms=6, color=color,
                    label=f"{name} {label}".strip())
    if _log([r[col] for r in rows]):
        ax.set_xscale("log")
    if _log(ys):
        ax.set_yscale("log")
    ax.set(xlabel=col, ylabel="shock time $t_s$ (lattice)",
           title=f"shock time against {col}: numerical (squares), predicted (circles)")
    ax.legend(fontsize="small")
    return fig


def _scores_figure(srows, col, others) -> Figure | None:
    names = sorted({(r["score"], r["method"]) for r in srows})
    scores = sorted({s for s, _ in names})
    fig = Figure(figsize=(4.2 * len(scores), 3.8), layout="constrained")
    axes = fig.subplots(1, len(scores), squeeze=False)[0]
    for ax, score in zip(axes, scores, strict=True):
        rows = [r for r in srows if r["score"] == score]
        last = max((r["t"] for r in rows if r.get("t") is not None and np.isfinite(r["t"])),
                   default=None)
        if last is not None:
            rows = [r for r in rows if r.get("t") == last] or rows
        for method in sorted({r["method"] for r in rows}):
            for values, group in _groups([r for r in rows if r["method"] == method], others):
                group = sorted(group, key=lambda r: r[col])
                x = np.array([r[col] for r in group], float)
                y = np.array([math.nan if r.get("value") is None else r["value"]
                              for r in group], float)
                ax.plot(x, y, marker="o", label=f"{method} {_label(others, values)}".strip())
        if _log([r[col] for r in rows]):
            ax.set_xscale("log")
        when = "" if last is None else f" at t = {last:g}"
        ax.set(xlabel=col, title=f"{score}{when}")
        ax.legend(fontsize="small")
    return fig


def figures(rows: Sequence[dict], srows: Sequence[dict], axis_columns: Sequence[str]) -> dict:
    """File name -> (figure, caption) for every numeric axis with more than one value."""
    out = {}
    finished = [r for r in rows if r["status"] == "ok"]
    for col in axis_columns:
        if not finished or not _numeric(finished, col) or len({r[col] for r in finished}) < 2:
            continue
        others = [c for c in axis_columns if c != col]
        if "predicted" in finished[0]:
            out[f"shock_time_vs_{col}.png"] = (
                _shock_figure(finished, col, others),
                f"predicted (circles, dashed) and numerical (squares) shock time against {col}")
        if srows and _numeric(srows, col):
            out[f"scores_vs_{col}.png"] = (
                _scores_figure(srows, col, others),
                f"scores against {col}, each at the last profile time")
    return out
