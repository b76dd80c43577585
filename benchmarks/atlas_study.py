r"""The atlas's fitted amplitudes examined: the model of their approach, the start of the
bead on the step, and the gaps to KdV and Toda split into run time and theory.

    hertzshock bench atlas-study [exponent] [starts] [gaps]

prints, as markdown (all three sections by default):

* ``exponent``: the approach ``a + c t^(-q)`` of the lead amplitude tested on runs
  longer than the atlas's (:func:`exponent_rows`): the asymptote fitted over ``[T/2, T]``
  for ``T`` = 1, 2 and 4 times the atlas's duration, with ``q = 1`` and ``q = 1/2``, and
  the ``q`` that fits best over ``[T_max / 10, T_max]``;
* ``starts``: the lead amplitude and trailing wavenumber with the bead on the step
  started at ``V``, ``V/2`` and ``0`` (:func:`compare.atlas.step_start_rows`);
* ``gaps``: each of KdV's and Toda's gaps on the lead amplitude at the last time and of
  the fitted asymptote (:func:`compare.atlas.gap_rows`).

The points are those of docs/atlas.md: ``p = 1.5`` at ``D/d0 = 0.3`` and 1 (and 0.1 for
the gaps), each at the full atlas's budget.
"""

from __future__ import annotations

import math

import numpy as np

from compare.atlas import (
    FULL,
    AtlasPoint,
    gap_lines,
    gap_rows,
    run_point,
    step_start_lines,
    step_start_rows,
)
from compare.edges import PHASE_HARMONICS, fit_asymptote, measure_dsw

__all__ = ["EXPONENT_POINTS", "GAP_POINTS", "START_POINTS", "best_exponent",
           "exponent_lines", "exponent_rows", "main"]

#: Points of the exponent test: the atlas's duration times each factor.
EXPONENT_POINTS = ((AtlasPoint(p=1.5, ratio=1.0, wave="dsw"), (1, 2, 4)),
                   (AtlasPoint(p=1.5, ratio=0.3, wave="dsw"), (1, 2)))
#: Points of the step-start comparison.
START_POINTS = (AtlasPoint(p=1.5, ratio=0.3, wave="dsw"),
                AtlasPoint(p=1.5, ratio=1.0, wave="dsw"))
#: Points of the gap table: the DSWs inside KdV's and Toda's stated range.
GAP_POINTS = tuple(AtlasPoint(p=1.5, ratio=r, wave="dsw", budget=FULL.budget)
                   for r in (0.1, 0.3, 1.0))
#: Snapshots per atlas duration (the atlas's spacing, ``SNAPSHOTS - 1`` intervals).
PER_DURATION = 40
#: The sections :func:`main` prints.
SECTIONS = ("exponent", "starts", "gaps")
#: Exponents searched by :func:`best_exponent`.
EXPONENTS = tuple(np.round(np.arange(0.25, 3.001, 0.05), 2))


def best_exponent(t, values, exponents=EXPONENTS, phase=None) -> float:
    """The ``q`` of ``exponents`` whose least-squares ``a + c t^(-q)`` (with the phase
    terms of :func:`compare.edges.fit_asymptote` if ``phase`` is given) through the
    finite ``values`` (at ``t > 0``) leaves the smallest residual."""
    t, values = np.asarray(t, float), np.asarray(values, float)
    use = np.isfinite(values) & (t > 0)
    if phase is not None:
        use &= np.isfinite(phase)
        phase = np.asarray(phase, float)[use]
    t, values = t[use], values[use]
    if t.size < 3 + 2 * (phase is not None):
        return math.nan

    def residual(q):
        cols = [np.ones_like(t), t ** (-q)]
        if phase is not None:
            cols += [np.cos(2 * math.pi * k * phase) - 1
                     for k in range(1, PHASE_HARMONICS + 1)]
        design = np.column_stack(cols)
        coef, *_ = np.linalg.lstsq(design, values, rcond=None)
        return float(np.sum((values - design @ coef) ** 2))

    return float(min(exponents, key=residual))


def exponent_rows(point: AtlasPoint, factors=(1, 2, 4)) -> list[dict]:
    """One run of ``point`` for ``max(factors)`` times the atlas's duration ``T_0``,
    with the atlas's snapshot spacing; for each factor ``f`` the lead amplitude's
    asymptote fitted over ``[f T_0 / 2, f T_0]`` with ``q = 1`` and ``q = 1/2``: rows
    ``{"p", "ratio", "T", "last", "q1", "q1_stderr", "q_half", "q_half_stderr",
    "best_q"}`` (``best_q`` over ``[T_max / 10, T_max]``, on the longest row)."""
    from compare.atlas import point_setup
    from lattice import simulate

    data, _, base, *_ = point_setup(point)
    longest = max(factors)
    data, _, duration, _, chain, state = point_setup(point, base * longest)
    run = simulate(chain, state, np.linspace(0.0, duration, PER_DURATION * longest + 1))
    m = measure_dsw(run.t, run.n, run.strain, data.left, data.right)
    t, y = run.t, m.lead_excursion
    out = []
    for f in factors:
        end = base * f * (1 + 1e-12)
        sel = t <= end
        one = fit_asymptote(t[sel], y[sel], (0.5,), phase=m.lead_phase[sel])
        half = fit_asymptote(t[sel], y[sel], (0.5,), 0.5, phase=m.lead_phase[sel])
        out.append({"p": data.p, "ratio": point.ratio, "T": float(t[sel][-1]),
                    "last": one.last, "q1": one.asymptote, "q1_stderr": one.stderr,
                    "q_half": half.asymptote, "q_half_stderr": half.stderr,
                    "best_q": math.nan})
    late = t >= 0.1 * t[-1]
    out[-1]["best_q"] = best_exponent(t[late], y[late], phase=m.lead_phase[late])
    return out


def exponent_lines(rows: list[dict]) -> list[str]:
    """Markdown lines of :func:`exponent_rows`."""
    lines = ["| p | D/d0 | T | last | a (q = 1) | ± | a (q = 1/2) | ± | best q over "
             "[T/10, T] |", "|---" * 9 + "|"]

    def f(x, d=5):
        return "-" if not math.isfinite(x) else f"{x:.{d}g}"

    for r in rows:
        lines.append(f"| {r['p']:g} | {r['ratio']:g} | {r['T']:.0f} | {f(r['last'])} | "
                     f"{f(r['q1'])} | {f(r['q1_stderr'], 2)} | {f(r['q_half'])} | "
                     f"{f(r['q_half_stderr'], 2)} | {f(r['best_q'], 3)} |")
    return lines + [""]


def main(argv=None) -> int:
    """Print the sections asked for (module docstring)."""
    from benchmarks import parser as tool_parser

    parser = tool_parser("atlas-study", __doc__.split("\n\n")[0])
    parser.add_argument("sections", nargs="*", metavar="SECTION",
                        help="exponent, starts or gaps (default: all three)")
    sections = parser.parse_args(argv).sections or list(SECTIONS)
    bad = [s for s in sections if s not in SECTIONS]
    if bad:
        parser.error(f"SECTION = {bad[0]!r} is not allowed; allowed: {', '.join(SECTIONS)}")
    if "exponent" in sections:
        rows = [r for pt, factors in EXPONENT_POINTS for r in exponent_rows(pt, factors)]
        print("\n".join(["## The approach of the lead amplitude", "", *exponent_lines(rows)]))
    if "starts" in sections:
        print("\n".join(["## The bead on the step", "",
                         *step_start_lines(step_start_rows(START_POINTS))]))
    if "gaps" in sections:
        rows = [r for pt in GAP_POINTS for r in run_point(pt)]
        print("\n".join(["## The lead amplitude's gaps: run time and theory", "",
                         *gap_lines(gap_rows(rows))]))
    return 0

