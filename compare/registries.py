"""The names of every registry a scene may refer to, from the registries themselves.

One source of truth per family: continuum solvers (``continuum.solve.SOLVERS``),
lattice integrators (``lattice.INTEGRATORS``), scores (``compare.scores.SCORES``) and
shock detectors (``compare.detect.DETECTORS``).
"""

from __future__ import annotations


def names(kind: str) -> list[str]:
    """Registered names of ``kind``: "solvers", "integrators", "scores" or "detectors"."""
    if kind == "solvers":
        from continuum.solve import SOLVERS

        return list(SOLVERS)
    if kind == "integrators":
        from lattice import INTEGRATORS

        return list(INTEGRATORS)
    if kind == "scores":
        from .scores import SCORES

        return list(SCORES)
    if kind == "detectors":
        from .detect import DETECTORS

        return list(DETECTORS)
    raise ValueError(f"`kind` = {kind!r} is unknown; allowed: solvers, integrators, scores, "
                     "detectors")
