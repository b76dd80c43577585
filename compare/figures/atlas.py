"""The Riemann atlas's figure (:mod:`compare.atlas`): measured edges against every
prediction over the jump strength."""

from __future__ import annotations

import math

from matplotlib.figure import Figure

__all__ = ["atlas_figure"]


def atlas_figure(rows: list[dict], p: float, wave: str) -> Figure:
    """Edge speeds and lead amplitude against D/d0 for one exponent and wave: the
    lattice as black dots, each prediction as a line where it is inside its stated
    range (the vacuum point at the right); the lead amplitude's black dot is its fitted
    asymptote ``t -> inf`` with its standard error as a bar, the open circle its value
    at the last time."""
    sel = [r for r in rows if r["p"] == p and r["wave"] == wave and r["quantity"] != "cost"]
    quantities = [q for q in ("leading", "trailing", "lead_amplitude")
                  if any(r["quantity"] == q for r in sel)]
    ratios = sorted({r["ratio"] for r in sel})
    finite = [r for r in ratios if math.isfinite(r)]
    vac = 10 * max(finite) if finite else 1.0

    def x(r):
        return r if math.isfinite(r) else vac

    # fixed margins: the constrained layout's tick-label measuring cost about a second
    # a figure, as much as drawing it
    fig = Figure(figsize=(4.2 * len(quantities), 3.6))
    fig.subplots_adjust(left=0.35 / len(quantities) + 0.02, right=0.98, bottom=0.14,
                        top=0.88, wspace=0.32)
    for i, q in enumerate(quantities):
        ax = fig.add_subplot(1, len(quantities), i + 1)
        rq = [r for r in sel if r["quantity"] == q]
        methods = sorted({r["method"] for r in rq})
        for method in methods:
            pts = sorted((r for r in rq if r["method"] == method), key=lambda r: r["ratio"])
            xs = [x(r["ratio"]) for r in pts]
            ys = [r["predicted"] if r["valid"] else math.nan for r in pts]
            ax.plot(xs, ys, marker=".", lw=1, label=method)
        pts = sorted({(r["ratio"], r["measured"], r.get("stderr", math.nan),
                       r.get("last", math.nan)) for r in rq})
        xs = [x(r) for r, *_ in pts]
        if q == "lead_amplitude":
            ax.errorbar(xs, [m for _, m, _, _ in pts],
                        yerr=[e if math.isfinite(e) else 0.0 for _, _, e, _ in pts],
                        fmt="ko", ms=4, capsize=2, label="lattice, t -> inf")
            ax.plot(xs, [last for *_, last in pts], "o", mfc="none", mec="k", ms=5,
                    label="lattice, last time")
        else:
            ax.plot(xs, [m for _, m, _, _ in pts], "ko", ms=4, label="lattice")
        ax.set_xscale("log")
        ax.set_xlabel("D / d0 (rightmost: d0 = 0)")
        ax.set_ylabel({"leading": "leading edge speed (sites per unit time)",
                       "trailing": "trailing edge speed (sites per unit time)",
                       "lead_amplitude": "lead excursion (strain)"}[q])
        if i == 0 or q == "lead_amplitude":
            ax.legend(fontsize=7)
    fig.suptitle(f"p = {p}, {wave}: lattice (black) and each prediction inside its "
                 "stated range")
    return fig
