"""What every hertzshock figure shares: colours, number cleaning, PNG output."""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from pathlib import Path

__all__ = ["PALETTE", "PREDICTED_GREY", "as_float", "method_colors", "png_bytes", "save_png"]

#: Colours of the continuum methods after the first (which is red).
PALETTE = ("tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:brown", "tab:cyan",
           "tab:pink", "tab:olive")
#: Grey of the predicted shock-time line (the paper's Figs 1-2, right column).
PREDICTED_GREY = "0.55"
#: Resolution of every PNG written.
DPI = 110


def method_colors(methods: Sequence[str]) -> dict[str, str]:
    """Colour of each continuum method: red for the exact solution before breaking
    (``characteristics``, the studies' reference before breaking; else the first), then
    :data:`PALETTE` in order."""
    from ..studies.cases import exact_references

    reference = exact_references()["before"]
    ordered = sorted(dict.fromkeys(methods), key=lambda m: m != reference)
    colors = {}
    for i, method in enumerate(ordered):
        colors[method] = "tab:red" if i == 0 else PALETTE[(i - 1) % len(PALETTE)]
    return colors


def as_float(value) -> float:
    """``float(value)``, or NaN for None and non-numbers."""
    try:
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def png_bytes(fig, dpi: int = DPI) -> bytes:
    """The figure as PNG bytes (for a report page)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


def save_png(fig, path, dpi: int = DPI) -> Path:
    """Write the figure to ``path`` as PNG, atomically; returns the path."""
    from .._io import atomic_path

    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=dpi, format="png")
    return Path(path)
