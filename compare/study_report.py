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

__all__ = ["continuum_limit_markdown", "convergence_figure", "convergence_markdown",
           "cost_markdown", "read_csv", "records_csv", "shock_csv", "write_continuum_limit",
           "work_precision_figure", "write_convergence", "write_work_precision"]

FIELDS = ("case", "family", "method", "model", "resolution_kind", "resolution", "h", "time",
          "reference", "reference_kind", "declared_order", "l1", "l2", "linf",
          "model_discrepancy", "seconds", "steps", "status")


def records_csv(result, path, fields=FIELDS) -> Path:
    """Write the records of a study, one row each with ``fields``, to ``path``
    (atomically)."""
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in result.records:
            w.writerow({k: r.get(k) for k in fields})
    return Path(path)


def read_csv(path) -> list[dict]:
    """The records of a study's CSV (numbers as floats, empty as NaN), to replot it."""
    text = {"case", "family", "method", "model", "resolution_kind", "reference",
            "reference_kind", "status"}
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


def _level_words(record) -> str:
    """Why a level has no error, in words (never a bare dash)."""
    status = str(record.get("status", "ok"))
    if status == "ok":
        return "no error (non-finite)"
    if status.startswith("ok (the reference level"):
        return "the reference"
    if status.startswith("not run"):
        return "not run (ladder stopped)"
    if "ill-posed" in status:
        return "refused: ill-posed on this grid"
    return "failed: " + status.split(":", 1)[0]


def _errors_cell(series, metric) -> str:
    out = []
    for r in series:
        value = r.get(metric)
        if isinstance(value, float) and math.isfinite(value):
            out.append(f"{value:.2e}")
        else:
            out.append(_level_words(r))
    return " / ".join(out)


def _discrepancy_cell(about: dict, metric: str) -> str:
    d = about.get("discrepancy")
    if d is None:
        return "n/a (lattice)"
    value = d.get(metric, math.nan)
    if not math.isfinite(value):
        return "unknown (no level ran)"
    note = about.get("discrepancy_note", "")
    return f"{value:.2e}" + (f" ({note})" if value == 0.0 and note else "")


def _verdict_cell(about: dict) -> str:
    v = about.get("verdict") or {}
    mark = {True: "yes", False: "**no**", None: "n/a"}[v.get("ok")]
    return f"{mark}: {v.get('words', '')}"


def convergence_markdown(result: StudyResult) -> str:
    """One table per case: errors per resolution, pairwise and fitted orders, what each
    method is converged against, whether its order is the one expected, and the model
    discrepancy (its own model's reference against the exact Burgers solution)."""
    lines = [f"# {result.kind.replace('_', '-')} study"
             + (f": {result.label}" if result.label else ""), "",
             f"Error: {METRIC_LABEL[result.metric]}; orders are slopes of log(error) against "
             f"log(h); time: solver only, minimum of {result.repeats} run(s), warm-up "
             "excluded. Each method is converged against its own model's reference "
             "(`reference`): the exact solution where one exists, otherwise the method "
             "itself on a grid two refinements beyond its finest level; `model "
             "discrepancy` is that reference against the exact Burgers solution, the "
             "distance between two models, not an error of the method. A level without an "
             "error says why (the CSV's `status` has the full reason).", ""]
    for case in _cases(result):
        recs = [r for r in result.records if r["case"] == case]
        kind = recs[0]["family"]
        lines += [f"## {case} ({kind}, t = {recs[0]['time']:.5g})", "",
                  "| method | model | reference | declared | resolutions | errors | seconds "
                  "| pairwise orders | fitted | expected | as expected? | model discrepancy "
                  "|", "|" + " --- |" * 12]
        stops = []
        for m in _methods(result, case):
            s = result.series(case, m)
            o = result.orders[case][m]
            about = result.info.get(case, {}).get(m, {})
            lines.append(
                f"| `{m}` | {about.get('model', s[0].get('model', '—'))} | "
                f"{about.get('reference', s[0]['reference'])} | {_num(o.declared, 'g')} | "
                f"{' / '.join(_num(r['resolution'], 'g') for r in s)} "
                f"({s[0]['resolution_kind']}) | {_errors_cell(s, result.metric)} | "
                f"{' / '.join(_num(r['seconds'], '.2g') for r in s)} | "
                f"{', '.join(_num(x, '.2f') for x in o.pairwise) or 'none'} | "
                f"**{_num(o.fitted, '.2f')}** | "
                f"{(about.get('expected') or {}).get('text', '')} | "
                f"{_verdict_cell(about)} | {_discrepancy_cell(about, result.metric)} |")
            if about.get("stopped"):
                stops.append(f"- `{m}`: {about['stopped']}.")
            failed = [r for r in s if r["status"] not in ("ok",)
                      and not r["status"].startswith(("ok (", "not run"))]
            if failed and not about.get("stopped"):
                stops += [f"- `{m}` at {_num(r['resolution'], 'g')} "
                          f"{r['resolution_kind']}: {r['status']}" for r in failed]
        lines.append("")
        if stops:
            lines += ["Levels without an error:", "", *stops, ""]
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

    series = {case: {m: {**about, "order": result.orders[case][m]}
                     for m, about in methods.items()}
              for case, methods in result.info.items()}
    return json.dumps(plain({"kind": result.kind, "metric": result.metric,
                             "repeats": result.repeats, "versions": versions(),
                             "series": series, **(extra or {})}), indent=2, default=str,
                      allow_nan=False)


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


LIMIT_FIELDS = ("level", "eps", "b_per_bead", "sites", "when", "fraction", "T", "t",
                "comparison", "offset", "window", "reference", "l1", "l2", "linf",
                "seconds")


def _orders_cell(order) -> str:
    pairs = ", ".join(_num(x, ".2f") for x in order.pairwise) or "none"
    return f"**{_num(order.fitted, '.2f')}** ({pairs})"


def continuum_limit_markdown(result) -> str:
    """The continuum-limit study as Markdown: the scores per level and their orders."""
    from .studies.limit import SCORE_NAMES

    lines = [f"# Continuum limit: {result.label}", "",
             "One continuum problem (the scene's pulse, `X = eps n`, `T = eps t`) solved "
             "by chains of spacing `eps / 2^k`: the pulse widens in beads, the chain grows "
             "and runs longer, and its strain is scored against the exact continuum "
             "solution at the same fractions of `T_s` "
             f"(T_s = {result.t_s:.6g}, integrator `{result.integrator}`). Scores: "
             "relative to the amplitude `a` over the pulse region (`compare.scores`: l1 "
             "mean, l2 root-mean-square, linf largest residual). Orders: slope of "
             "log(score) against log(eps), fitted (pairwise in brackets).", "",
             "**Alignment.** Contact `n` sits at `X = eps n`: the chain starts from "
             "`y_n(0) = Y0(eps n)`, so that is the point its strain approximates. The "
             "half-bead offsets `X = eps (n +- 1/2)` are scored beside it: a shift of "
             "half a bead is an O(eps) error, and their order is about 1.", ""]
    for when, title in (("before", "Before breaking (pointwise, against characteristics)"),
                        ("after", "Past breaking (against the exact entropy solution)")):
        recs = [r for r in result.records if r["when"] == when]
        if not recs:
            continue
        comps = list(dict.fromkeys(r["comparison"] for r in recs))
        lines += [f"## {title}: T = {recs[0]['fraction']:g} T_s", ""]
        if when == "after":
            lines += [f"`averaged`: the chain's strain averaged over {result.window} beads "
                      "(a centred moving average, the study's own: its width in X, "
                      f"{result.window} eps, shrinks with the spacing) against Lax-Oleinik; "
                      "`pointwise`: the raw strain, whose dispersive wave train has no "
                      "counterpart in the inviscid continuum.", ""]
        head = " | ".join(f"{c} {s}" for c in comps for s in SCORE_NAMES)
        lines += [f"| level | eps | b per bead | sites | t (lattice) | {head} |",
                  "|" + " --- |" * (5 + len(comps) * len(SCORE_NAMES))]
        for k in sorted({r["level"] for r in recs}):
            row = {r["comparison"]: r for r in recs if r["level"] == k
                   and r["offset"] == 0.0}
            first = next(iter(row.values()))
            vals = " | ".join(f"{row[c][s]:.3e}" for c in comps for s in SCORE_NAMES)
            lines.append(f"| {k} | {first['eps']:g} | {first['b_per_bead']:g} | "
                         f"{first['sites']} | {first['t']:.5g} | {vals} |")
        lines += ["", "| comparison | alignment | expected | " +
                  " | ".join(f"{s} order" for s in SCORE_NAMES) + " |",
                  "|" + " --- |" * (3 + len(SCORE_NAMES))]
        for comp in comps:
            for off, orders in result.orders[when][comp].items():
                expected = orders["l1"].declared
                where = "X = eps n" if off == 0.0 else f"X = eps (n {off:+g})"
                lines.append(f"| {comp} | {where} | "
                             f"{_num(expected, 'g') if math.isfinite(expected) else 'none'}"
                             f" | " + " | ".join(_orders_cell(orders[s])
                                                 for s in SCORE_NAMES) + " |")
        lines.append("")
    return "\n".join(lines)


def write_continuum_limit(result, out, meta: dict | None = None) -> list[Path]:
    """``continuum_limit.md``, ``continuum_limit.csv``, ``continuum_limit.png`` and
    ``study.json`` in ``out`` (the folder all or nothing)."""
    from ._io import plain
    from .figures.study import continuum_limit_figure

    fig = continuum_limit_figure(result)
    orders = {when: {comp: {f"{off:+g}": offs[off] for off in offs}
                     for comp, offs in comps.items()}
              for when, comps in result.orders.items()}
    text = json.dumps(plain({"kind": "continuum_limit", "label": result.label,
                             "t_s": result.t_s, "window_beads": result.window,
                             "integrator": result.integrator,
                             "alignment": "contact n at X = eps n (offset 0); offsets "
                                          "+-1/2 scored beside it",
                             "orders_against": "eps", "orders": orders,
                             "versions": versions(), **(meta or {})}),
                      indent=2, default=str, allow_nan=False)
    return write_folder(out, {
        "continuum_limit.md": continuum_limit_markdown(result),
        "continuum_limit.csv": lambda path: records_csv(result, path, LIMIT_FIELDS),
        "continuum_limit.png": lambda path: _save(fig, path),
        "study.json": text}, kind="converge")
