"""Files of a study: Markdown tables, a CSV of the records and log-log figures.

Figures are built without ``pyplot`` (no global state); every file is written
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

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import NullFormatter

from ._io import atomic_path, versions, write_folder
from .studies.series import TARGETS, StudyResult, cost_of_accuracy

__all__ = ["convergence_figure", "convergence_markdown", "cost_markdown", "read_csv",
           "records_csv", "shock_csv",
           "work_precision_figure", "write_convergence", "write_work_precision"]

FIELDS = ("case", "family", "method", "resolution_kind", "resolution", "h", "time",
          "reference", "declared_order", "l1", "l2", "linf", "seconds", "steps", "status")
METRIC_LABEL = {"l1": "relative L1 error", "l2": "relative L2 error",
                "linf": "relative max error"}
H_LABEL = {"cells": "dx (continuum units)", "dt": "dt (lattice units)", "rtol": "rtol"}


def _num(x, fmt=".3g") -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "—"
    return format(x, fmt)


def _cases(result: StudyResult) -> list[str]:
    return list(dict.fromkeys(r["case"] for r in result.records))


def _methods(result: StudyResult, case: str) -> list[str]:
    return list(dict.fromkeys(r["method"] for r in result.records if r["case"] == case))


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
    lines = [f"# {result.kind.replace('_', '-')} study", "",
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
           "Interpolated log-log along each series; `not reached` within its levels; "
           "`<=`: met at the coarsest level.", "", head,
           "| --- | --- |" + " --- |" * len(targets)]
    for r in rows:
        cells = []
        for t in targets:
            s = r["seconds"].get(t)
            met_first = f"{t:g} met at the coarsest" in r["note"]
            cells.append("not reached" if s is None else
                         ("<= " if met_first else "") + f"{s:.2g}")
        out.append(f"| {r['case']} | `{r['method']}` | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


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


def convergence_figure(result: StudyResult, cases: Sequence[str] | None = None) -> Figure:
    """Log-log error against resolution, one panel per case, reference slopes dotted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    cases = list(cases or _cases(result))
    fig = Figure(figsize=(4.3 * len(cases), 3.8), layout="constrained")
    axes = fig.subplots(1, len(cases), squeeze=False)[0]
    for ax, case in zip(axes, cases, strict=True):
        all_h, all_e, kinds = [], [], set()
        for m in _methods(result, case):
            s = result.series(case, m)
            if s[0]["resolution_kind"] == "rtol":
                continue  # a tolerance is not a step: on the work-precision chart only
            h = [r["h"] for r in s]
            e = [r[result.metric] for r in s]
            kinds.add(s[0]["resolution_kind"])
            fitted = _num(result.orders[case][m].fitted, ".2f")
            ax.loglog(h, e, "o-", ms=3, label=f"{m} ({fitted})")
            all_h += h
            all_e += e
        if all_h:
            _slopes(ax, all_h, all_e, (1, 2, 4))
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel(H_LABEL[kinds.pop()] if len(kinds) == 1 else "h")
        ax.set_ylabel(METRIC_LABEL[result.metric])
        ref = result.series(case, _methods(result, case)[0])[0]["reference"]
        ax.set_title(f"{case} (reference: {ref})", fontsize=9)
        ax.legend(fontsize=7)
    return fig


def work_precision_figure(result: StudyResult, family: str | None = None,
                          title: str | None = None) -> Figure:
    """Seconds against error, one curve per (case, method) of ``family``
    (``"continuum"``, ``"lattice"`` or both); failed runs are gaps.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=(6.0, 4.4), layout="constrained")
    ax = fig.subplots()
    recs = [r for r in result.records if family is None or r["family"] == family]
    groups: dict = {}
    for r in recs:
        groups.setdefault((r["case"], r["method"]), []).append(r)
    cases = list(dict.fromkeys(c for c, _ in groups))
    methods = list(dict.fromkeys(m for _, m in groups))
    colors = [f"C{i % 10}" for i in range(len(methods))]
    styles = ["-", "--", ":", "-."]
    for (case, m), s in groups.items():  # colour: the method; line style: the case
        e = [r[result.metric] for r in s]
        t = [r["seconds"] for r in s]
        ax.loglog(e, t, "o", ls=styles[cases.index(case) % 4], ms=3,
                  color=colors[methods.index(m)],
                  label=f"{case}: {m}" if len(cases) > 1 else m)
    ax.set_xlabel(METRIC_LABEL[result.metric])
    ax.set_ylabel(f"seconds (solver only, min of {result.repeats})")
    ax.invert_xaxis()
    ax.set_title(title or f"work-precision: {family or 'all methods'}", fontsize=9)
    ax.legend(fontsize=7, ncol=2 if len(groups) > 8 else 1)
    return fig


def _save(fig: Figure, path: Path) -> Path:
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    return path


def _meta(result: StudyResult, extra: dict | None = None) -> str:
    from ._io import plain

    return json.dumps(plain({"kind": result.kind, "metric": result.metric,
                             "repeats": result.repeats, "versions": versions(),
                             **(extra or {})}), indent=2, default=str, allow_nan=False)


def write_convergence(result: StudyResult, out, meta: dict | None = None) -> list[Path]:
    """``convergence.md``, ``convergence.csv``, ``convergence.png``, ``study.json`` in
    ``out``."""
    rows = cost_of_accuracy(result.records, metric=result.metric)
    fig = convergence_figure(result)
    return write_folder(out, {
        "convergence.md": convergence_markdown(result) + "\n" + cost_markdown(rows),
        "convergence.csv": lambda path: records_csv(result, path),
        "convergence.png": lambda path: _save(fig, path),
        "study.json": _meta(result, meta)})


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
            fig = work_precision_figure(result, family)
            files[f"wp_{family}.png"] = lambda path, fig=fig: _save(fig, path)
    if shock is not None:
        from .studies.shock import shock_markdown, shock_time_figure

        text += "\n" + shock_markdown(shock)
        fig = shock_time_figure(shock)
        files["wp_shock_time.png"] = lambda path, fig=fig: _save(fig, path)
        files["shock_time.csv"] = lambda path: shock_csv(shock, path)
    files["work_precision.md"] = text
    files["study.json"] = _meta(result, meta)
    return write_folder(out, files)
