"""Every figure of hertzshock, in one module family (matplotlib, Agg, no ``pyplot``).

Each function returns a fresh :class:`matplotlib.figure.Figure` built with the
object-oriented API, so no global figure state is created or leaked; save it with
:func:`save_png` (atomic) or ``fig.savefig(path)``.

* :mod:`compare.figures.scene`: one scene's result (profiles, space-time, scores over
  time; :func:`scene_figures` with captions read off what each figure draws) and the
  demo's side-by-side space-time panels;
* :mod:`compare.figures.sweep`: a sweep's shock times (:func:`shock_time_vs`, the one
  ``shock_time_vs_<axis>`` plotter of ``reproduce`` and of every sweep summary) and
  scores against a swept parameter by profile-time index;
* :mod:`compare.figures.atlas`: the Riemann atlas's edges against every prediction;
* :mod:`compare.figures.study`: convergence, work-precision and cost-of-knowing-``T_s``
  charts of :mod:`compare.studies`.
"""

from ._style import PALETTE, PREDICTED_GREY, as_float, method_colors, png_bytes, save_png
from .atlas import atlas_figure
from .scene import (
    OFFSET,
    QUIET,
    profiles,
    scene_figures,
    score_series,
    scores_over_time,
    spacetime,
    spacetime_panels,
)
from .study import convergence_figure, shock_time_figure, work_precision_figure
from .sweep import scores_vs, shock_time_vs, summary_figures, sweep_figures

__all__ = [
    "OFFSET", "PALETTE", "PREDICTED_GREY", "QUIET", "as_float", "atlas_figure",
    "convergence_figure",
    "method_colors", "png_bytes", "profiles", "save_png", "scene_figures", "score_series",
    "scores_over_time", "scores_vs", "shock_time_figure", "shock_time_vs", "spacetime",
    "spacetime_panels", "summary_figures", "sweep_figures", "work_precision_figure",
]
