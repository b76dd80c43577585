"""Files of a study: Markdown tables, a CSV of the records and log-log figures.

The charts are :mod:`compare.figures.study`'s (re-exported here); every file is written
atomically (:func:`compare._io.atomic_path`), and a whole study folder all or nothing
(:func:`compare._io.write_folder`). Failed runs are NaN in the records and
gaps in the curves. :func:`write_convergence` and :func:`write_work_precision` write a
whole study to a folder.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Sequence
from pathlib import Path

from ._io import atomic_path, versions, write_folder
from .figures import convergence_figure, save_png, shock_time_figure, work_precision_figure
from .figures.study import METRIC_LABEL, _cases, _methods, _num
from .studies.series import TARGETS, StudyResult, cost_of_accuracy

__all__ = ["convergence_figure", "convergence_markdown", "cost_markdown", "read_csv",
           "records_csv", "shock_csv",
           "work_precision_figure", "write_convergence", "write_work_precision"]

FIELDS = ("case", "family", "method", "resolution_kind", "resolution", "h", "time",
          "reference", "declared_order", "l1", "l2", "linf", "seconds", "steps", "status")


def records_csv(result: StudyResult, path) -> Path:
    """Write the records, one row each, to ``path`` (atomically)."""
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in result.records:
            w.writerow({k: r.get(k) for k in FIELDS})
    return Path(path)


def read_csv(path) -> list[dict]:
    """The records of a study's CSV (numbers as floats, empty as NaN), to replot it."""
    text = {"case", "family", "method", "resolution_kind", "reference", "status"}
    out = []
    with open(path, newline="") as fh:
        for row in csv.DictReader(fh):
            out.append({k: v if k in text else (float(v) if v not in ("", "None")
                                                else math.nan) for k, v in row.items()})
    return out


SHOCK_FIELDS = ("family", "method", "resolution", "estimate", "exact", "error", "seconds",
                "gap_to_prediction", "status")


def shock_csv(records: Sequence[dict], path) -> Path:
    """Write the cost-of-knowing-T_s records to ``path`` (atomically)."""
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=SHOCK_FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in records:
            w.writerow({k: r.get(k) for k in SHOCK_FIELDS})
    return Path(path)


def convergence_markdown(result: StudyResult) -> str:
    """One table per case: errors per resolution, pairwise and fitted orders."""
    lines = [f"# {result.kind.replace('_', '-')} study"
             + (f": {result.label}" if result.label else ""), "",
             f"Error: {METRIC_LABEL[result.metric]}; orders are slopes of log(error) against "
             f"log(h); time: solver only, minimum of {result.repeats} run(s), warm-up "
             "excluded. `—`: the run failed (reason in the CSV's `status`).", ""]
    for case in _cases(result):
        recs = [r for r in result.records if r["case"] == case]
        ref, kind = recs[0]["reference"], recs[0]["family"]
        lines += [f"## {case} ({kind}, t = {recs[0]['time']:.5g}, reference: {ref})", "",
                  "| method | declared | resolutions | errors | seconds | pairwise orders "
                  "| fitted |", "| --- | --- | --- | --- | --- | --- | --- |"]
        for m in _methods(result, case):
            s = result.series(case, m)
            o = result.orders[case][m]
            lines.append(
                f"| `{m}` | {_num(o.declared, 'g')} | "
                f"{' / '.join(_num(r['resolution'], 'g') for r in s)} "
                f"({s[0]['resolution_kind']}) | "
                f"{' / '.join(_num(r[result.metric], '.2e') for r in s)} | "
                f"{' / '.join(_num(r['seconds'], '.2g') for r in s)} | "
                f"{', '.join(_num(x, '.2f') for x in o.pairwise) or '—'} | "
                f"**{_num(o.fitted, '.2f')}** |")
        lines.append("")
    return "\n".join(lines)


def cost_markdown(rows: Sequence[dict], targets: Sequence[float] = TARGETS) -> str:
    """The cost-of-accuracy table: seconds to reach each error target."""
    head = "| case | method | " + " | ".join(f"error {t:g}" for t in targets) + " |"
    out = ["## Cost of accuracy (seconds to reach the error)", "",
           "Interpolated log-log along each series; `<=`: met at the coarsest level. A "
           "target beyond the finest level is *extrapolated* from the series' fitted "
           "order and cost exponent (marked `extrapolated`, with the resolution it "
           "would take); `not reached` only where no fit can place it.", "", head,
           "| --- | --- |" + " --- |" * len(targets)]
    for r in rows:
        cells = []
        for t in targets:
            s = r["seconds"].get(t)
            met_first = f"{t:g} met at the coarsest" in r["note"]
            x = r.get("extrapolated", {}).get(t)
            if s is not None:
                cells.append(("<= " if met_first else "") + f"{s:.2g}")
            elif x is not None:
                res = (f"{x['resolution']} cells" if x["resolution_kind"] == "cells"
                       else f"{x['resolution_kind']} {x['resolution']:.2g}")
                cells.append(f"~{x['seconds']:.2g} (extrapolated: {res}, order "
                             f"{x['order']:.2f})")
            else:
                cells.append("not reached")
        out.append(f"| {r['case']} | `{r['method']}` | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


_save = save_png


def _meta(result: StudyResult, extra: dict | None = None) -> str:
    from ._io import plain

    return json.dumps(plain({"kind": result.kind, "metric": result.metric,
                             "repeats": result.repeats, "versions": versions(),
                             **(extra or {})}), indent=2, default=str, allow_nan=False)


def write_convergence(result: StudyResult, out, meta: dict | None = None) -> list[Path]:
    """``convergence.md``, ``convergence.csv``, ``convergence.png``, ``study.json`` in
    ``out``."""
    rows = cost_of_accuracy(result.records, metric=result.metric)
    fig = convergence_figure(result, costs=rows)
    return write_folder(out, {
        "convergence.md": convergence_markdown(result) + "\n" + cost_markdown(rows),
        "convergence.csv": lambda path: records_csv(result, path),
        "convergence.png": lambda path: _save(fig, path),
        "study.json": _meta(result, meta)}, kind="converge")


def write_work_precision(result: StudyResult, out, shock=None,
                         meta: dict | None = None) -> list[Path]:
    """``work_precision.md`` (tables and cost of accuracy), ``work_precision.csv`` and
    ``wp_lattice.png``, ``wp_continuum.png`` (and ``wp_shock_time.png``,
    ``shock_time.csv`` with ``shock`` records from
    :func:`compare.studies.shock_time_costs`) in ``out``."""
    rows = cost_of_accuracy(result.records, metric=result.metric)
    text = convergence_markdown(result) + "\n" + cost_markdown(rows)
    files = {"work_precision.csv": lambda path: records_csv(result, path)}
    for family in ("lattice", "continuum"):
        if any(r["family"] == family for r in result.records):
            fig = work_precision_figure(result, family, costs=rows)
            files[f"wp_{family}.png"] = lambda path, fig=fig: _save(fig, path)
    if shock is not None:
        from .studies.shock import shock_markdown

        text += "\n" + shock_markdown(shock)
        fig = shock_time_figure(shock, label=result.label)
        files["wp_shock_time.png"] = lambda path, fig=fig: _save(fig, path)
        files["shock_time.csv"] = lambda path: shock_csv(shock, path)
    files["work_precision.md"] = text
    files["study.json"] = _meta(result, meta)
    return write_folder(out, files, kind="work-precision")
