"""A sweep's summaries: the tidy tables, the NetCDF dataset, the figures and the report.

``summary.csv`` and ``summary.nc`` hold one row per point (its axis values, the scene's
p, delta0, eps, a, b, status, error, predicted and numerical shock times, seconds; a
failed point keeps its predicted time); ``scores.csv`` one row per score record (point,
method, score, t, value, ..., and for the per-time scores ``time_index``, the position
of ``t`` among the point's profile times, and ``t_over_ts``) when the scene asks for
scores.  ``summary.nc`` carries every score too, as variables over the axes
(:func:`score_variables`).  Figures (:func:`compare.figures.summary_figures`):
``shock_time_vs_<axis>.png`` and ``scores_vs_<axis>.png`` (by profile-time index).  All
numbers are lattice times, as in the scene reports.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence

import numpy as np

__all__ = ["figures", "point_rows", "score_rows", "score_variables",
           "to_csv", "to_dataset"]

#: The scene values every summary row carries, whatever the axes.
SCENE_COLUMNS = {"p": "material.p", "delta0": "material.delta0", "eps": "initial.eps",
                 "a": "initial.a", "b": "initial.b"}
#: Keys of a score row that are not a statistic of the score (the rest of its numeric
#: keys, ``value`` and any spread or side result, become variables of ``summary.nc``).
_NOT_VARIABLES = {"point", "score", "method", "t", "T", "time_index", "t_over_ts",
                  "predicted"}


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
        shock = shock or (rec.get("prediction") if rec else None)  # a failed point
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


def _profile_times(scene, predicted) -> list[float]:
    """The point's profile times in lattice time, sorted (empty when none resolves)."""
    try:
        return sorted({t.resolve(predicted) for t in scene.outputs["profile_times"] or ()})
    except ValueError:
        return []


def score_rows(points, records: dict, columns: dict) -> list[dict]:
    """One row per score record of every finished point.

    A per-time record (one per snapshot) gets ``time_index``, the position of its ``t``
    among the point's profile times (what the sweep figures select by, so that times in
    units of ``T_s`` line up across points), and ``t_over_ts``; every row the point's
    ``predicted`` shock time."""
    from ..scores import SCORES

    rows = []
    for pt in points:
        rec = records.get(pt.key)
        if not rec or rec["status"] != "ok":
            continue
        predicted = ((rec["result"].get("shock") or {}).get("predicted"))
        times = _profile_times(pt.scene, predicted)
        for score in rec["result"].get("scores") or []:
            row = {"point": pt.index, **{columns[a]: v for a, v in pt.values.items()},
                   **score}
            cls = SCORES.get(score.get("score"))
            t = score.get("t")
            if cls is not None and cls.per_time and times and isinstance(t, int | float):
                row["time_index"] = int(np.argmin(np.abs(np.asarray(times) - t)))
                row["t_over_ts"] = (t / predicted if isinstance(predicted, int | float)
                                    and math.isfinite(predicted) and predicted > 0
                                    else math.nan)
            row["predicted"] = predicted
            rows.append(row)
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


def _number(v) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool)


def score_variables(rows: Sequence[dict], srows: Sequence[dict]) -> dict:
    """The score rows as variables over ``point`` (and ``profile_time``): name ->
    (dims, array, attrs).

    A per-time score gives ``<score>__<method>`` over ``(point, profile_time)`` (the
    k-th of every point's profile times, ``time_index``) and ``<score>__<method>__t``
    (the lattice time there); a one-record score (``onset``, ``lead_speed``)
    ``<score>__<method>`` over ``point``. Every other numeric field of the records that
    is not a parameter of the score (a spread, a bracket such as ``t_before``, a side
    result) is one more variable ``<score>__<method>__<field>`` of the same shape; NaN
    where a point has no record.
    """
    from ..scores import SCORES, get_score

    index = {r["point"]: i for i, r in enumerate(rows)}
    table = set(rows[0]) if rows else set()  # the axes and scene columns, not statistics
    times = 1 + max((int(r["time_index"]) for r in srows if r.get("time_index") is not None),
                    default=-1)
    out: dict = {}
    for r in srows:
        score, method = r["score"], r["method"]
        cls = SCORES.get(score)
        if cls is None or r["point"] not in index:
            continue
        params = set(get_score(score).describe())
        per_time = r.get("time_index") is not None
        shape = (len(rows), times) if per_time else (len(rows),)
        dims = ("point", "profile_time") if per_time else ("point",)
        where = (index[r["point"]], int(r["time_index"])) if per_time else index[r["point"]]
        fields = ["value", *(["t"] if per_time else []),
                  *(k for k, v in r.items() if k not in _NOT_VARIABLES and k != "value"
                    and k not in params and _number(v) and not k.startswith("_")
                    and k not in table)]
        for f in fields:
            name = f"{score}__{method}" + ("" if f == "value" else f"__{f}")
            if name not in out:
                out[name] = (dims, np.full(shape, np.nan), {"score": score, "method": method,
                                                            "field": f})
            v = r.get(f)
            out[name][1][where] = math.nan if v is None else float(v)
    return out


def to_dataset(rows: Sequence[dict], axis_columns: Sequence[str], grid: bool, attrs: dict,
               scores: Sequence[dict] = ()):
    """The point table (and the ``scores`` rows, :func:`score_variables`) as an
    ``xarray.Dataset``.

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
    data.update(score_variables(rows, scores))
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


def figures(rows: Sequence[dict], srows: Sequence[dict], axis_columns: Sequence[str],
            title: str | None = None) -> dict:
    """File name -> (figure, caption) for every numeric axis with more than one value
    (:func:`compare.figures.summary_figures`)."""
    from ..figures import summary_figures

    return summary_figures(rows, srows, axis_columns, title=title)
