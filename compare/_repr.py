"""The notebook views of compare's results: one-line ``__repr__`` and a small HTML table."""

from __future__ import annotations

import html
import math

#: Rows of a table shown in a notebook at most.
MAX_ROWS = 12


def cell(value) -> str:
    """A value as a short string: floats with 4 significant digits, None as a dash."""
    if value is None:
        return "-"
    if isinstance(value, float) or hasattr(value, "dtype"):
        try:
            return f"{float(value):.4g}"
        except (TypeError, ValueError):
            pass
    return str(value)


def table(title: str, rows, header=None) -> str:
    """An HTML table: ``rows`` of cells (a two-column key/value table without
    ``header``), the first :data:`MAX_ROWS` of them and a note of the rest."""
    rows = list(rows)
    head = "" if header is None else "<tr>" + "".join(
        f"<th>{html.escape(cell(h))}</th>" for h in header) + "</tr>"
    body = "".join("<tr>" + "".join(
        (f"<th style='text-align:left'>{html.escape(cell(c))}</th>" if j == 0 and header is None
         else f"<td style='text-align:left'>{html.escape(cell(c))}</td>")
        for j, c in enumerate(row)) + "</tr>" for row in rows[:MAX_ROWS])
    more = (f"<tr><td colspan='{len(rows[0])}'>... {len(rows) - MAX_ROWS} more</td></tr>"
            if len(rows) > MAX_ROWS else "")
    return f"<table><caption>{html.escape(title)}</caption>{head}{body}{more}</table>"


def latest_scores(records) -> dict:
    """(score, method) -> the record at the latest finite time (the report's headline)."""
    latest: dict = {}
    for r in records:
        t = r.get("t")
        t = -math.inf if t is None or not math.isfinite(float(t)) else float(t)
        key = (r.get("score"), r.get("method"))
        if key not in latest or t >= latest[key][0]:
            latest[key] = (t, r)
    return {k: r for k, (_, r) in latest.items()}
