"""A report as a list of blocks (headings, text, lists, code, tables, figures), each
rendered to Markdown and to self-contained HTML (figures embedded as base64 PNG).

The report writers (:mod:`compare.report`, the studies) build blocks; this module
renders them, and words the caveat of a scene in the sensitive regime
(:func:`sensitivity_caveat`).
"""

from __future__ import annotations

import base64
import dataclasses
import html
import re
from collections.abc import Sequence

import numpy as np

__all__ = ["CSS", "Code", "Heading", "Image", "Items", "Table", "Text", "render_html",
           "render_markdown", "sensitive_regime", "sensitivity_caveat"]

CSS = """body{font-family:system-ui,sans-serif;max-width:62rem;margin:2rem auto;padding:0 1rem;
color:#222;line-height:1.45}h1,h2,h3{line-height:1.2}table{border-collapse:collapse;
margin:.5rem 0 1rem}th,td{border:1px solid #ccc;padding:.25rem .6rem;text-align:left}
th{background:#f2f2f2}td.num{text-align:right;font-variant-numeric:tabular-nums}
pre{background:#f6f6f6;padding:.6rem;overflow-x:auto}figure{margin:1rem 0}
img{max-width:100%;height:auto;border:1px solid #eee}figcaption{color:#555;font-size:.9rem}"""


# --- the document: blocks, each rendered to Markdown (md) and to HTML (html) ------------

@dataclasses.dataclass(frozen=True)
class Heading:
    text: str
    level: int = 2

    def md(self):
        return f"{'#' * self.level} {self.text}"

    def html(self, images):
        return f"<h{self.level}>{html.escape(self.text)}</h{self.level}>"


@dataclasses.dataclass(frozen=True)
class Text:
    text: str

    def md(self):
        return self.text

    def html(self, images):
        return f"<p>{_inline(self.text)}</p>"


@dataclasses.dataclass(frozen=True)
class Items:
    lines: tuple

    def md(self):
        return "\n".join(f"- {line}" for line in self.lines)

    def html(self, images):
        return "<ul>" + "".join(f"<li>{_inline(x)}</li>" for x in self.lines) + "</ul>"


@dataclasses.dataclass(frozen=True)
class Code:
    text: str
    summary: str = ""  # HTML: folded under this summary line when given

    def md(self):
        return f"```\n{self.text.rstrip()}\n```"

    def html(self, images):
        pre = f"<pre><code>{html.escape(self.text.rstrip())}</code></pre>"
        if not self.summary:
            return pre
        return f"<details><summary>{html.escape(self.summary)}</summary>{pre}</details>"


@dataclasses.dataclass(frozen=True)
class Table:
    header: tuple
    rows: tuple

    def md(self):
        rows = [[str(c).replace("|", "\\|") for c in r] for r in (self.header, *self.rows)]
        lines = ["| " + " | ".join(r) + " |" for r in rows]
        return "\n".join([lines[0], "|" + "---|" * len(self.header), *lines[1:]])

    def html(self, images):
        head = "".join(f"<th>{html.escape(str(c))}</th>" for c in self.header)
        body = "".join("<tr>" + "".join(f"<td{' class=num' * _is_number(c)}>{_inline(c)}</td>"
                                        for c in row) + "</tr>" for row in self.rows)
        return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


@dataclasses.dataclass(frozen=True)
class Image:
    name: str  # file name under figures/
    caption: str

    def md(self):
        return f"![{self.caption}](figures/{self.name})\n\n*{self.caption}*"

    def html(self, images):
        data, cap = base64.b64encode(images[self.name]).decode("ascii"), html.escape(self.caption)
        return (f'<figure><img src="data:image/png;base64,{data}" alt="{cap}">'
                f"<figcaption>{cap}</figcaption></figure>")


def _inline(text) -> str:
    """Escaped HTML of one line of text, its Markdown links ``[a](b)`` as anchors."""
    return re.sub(r"\[([^\]]+)\]\(([^)\s]+)\)", r'<a href="\2">\1</a>', html.escape(str(text)))


def _is_number(text) -> bool:
    return bool(re.fullmatch(r"[-+]?(\d|inf|nan)[\d.e+-]*( %)?", str(text)))


def render_markdown(blocks: Sequence) -> str:
    """The blocks as Markdown (figures linked under ``figures/``)."""
    return "\n\n".join(b.md() for b in blocks) + "\n"


def render_html(blocks: Sequence, images: dict[str, bytes], title: str) -> str:
    """The blocks as one self-contained HTML page (figures embedded as base64 PNG)."""
    body = "\n".join(b.html(images) for b in blocks)
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f"<title>{html.escape(title)}</title><style>{CSS}</style></head>\n"
            f"<body>\n{body}\n</body></html>\n")


# --- the caveat of the sensitive regime --------------------------------------------------

def sensitive_regime(p: float, delta0: float, strains) -> bool:
    """True for p < 1 when a contact opened (``d0 + y < 0``) in any of ``strains``
    (arrays of recorded strains: snapshots, the space-time record; None ignored)."""
    if not p < 1:
        return False
    lows = [float(np.min(y)) for y in strains if y is not None and np.size(y)]
    return bool(lows) and delta0 + min(lows) < 0


def sensitivity_caveat(result) -> list:
    """One paragraph (``[Text]``) when ``result``'s lattice run is in the sensitive
    regime, else ``[]``.

    At p < 1 an opened contact re-closes with unbounded stiffness, and the chain depends
    sensitively on its data: measured at p = 0.5, d0 = 0.001 (docs/hard-lattice.md), a
    1e-12 perturbation grows about 2e4-fold by t = 100 and the strain profile stops
    converging pointwise under dt refinement while summary quantities still converge.
    """
    from .detect import DETECTORS
    from .scores import SCORES, robust_scores

    run = getattr(result, "lattice", None)
    scene = result.scene
    if run is None or not sensitive_regime(
            float(scene.p), float(scene.delta0),
            (run.strain, getattr(run, "record_strain", None))):
        return []
    robust = robust_scores()
    pointwise = [name for name in SCORES if name not in robust]
    low = min(float(np.min(y)) for y in (run.strain, run.record_strain) if y is not None
              and np.size(y))
    return [Text(
        f"Caveat: sensitive regime. With p = {float(scene.p):g} < 1, contacts opened in "
        f"this lattice run (min d0 + y = {float(scene.delta0) + low:.3g} < 0) and each "
        "re-closure is an impact with unbounded stiffness, so the chain depends "
        "sensitively on its data: a tiny change of the initial strain or of dt grows "
        "until the strain profile no longer converges pointwise (at p = 0.5, d0 = 0.001, "
        "t = 100 the largest change of a strain when dt is halved stays between 1.1e-3 "
        "and 1.9e-3 for dt from 0.01 to 6e-4, while the largest strain is 2.2e-3; "
        "docs/hard-lattice.md). The pointwise scores "
        f"({', '.join(pointwise)}) then describe one of many equally valid profiles, "
        "not a converged one. What does converge under dt refinement: the robust "
        f"scores ({', '.join(robust)}), the numerical shock times of the detectors "
        f"({', '.join(DETECTORS)}), the sum of strains and the front position.")]
