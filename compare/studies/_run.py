"""What every refinement series shares: the error metrics and one continuum run.

Kept apart so that :mod:`compare.studies.series` and :mod:`compare.studies.own` both
import it and not each other.
"""

from __future__ import annotations

import numpy as np

__all__ = ["METRICS", "continuum_runner", "failures", "relative_errors"]

#: Error metrics of a record, all relative to the reference's norm.
METRICS = ("l1", "l2", "linf")


def relative_errors(y, ref, dx: float = 1.0) -> dict[str, float]:
    """``{"l1", "l2", "linf"}`` of ``y`` against ``ref`` (same shape), relative."""
    d = np.abs(np.asarray(y, dtype=float) - np.asarray(ref, dtype=float))
    r = np.abs(np.asarray(ref, dtype=float))
    return {"l1": float(np.sum(d) / np.sum(r)),
            "l2": float(np.sqrt(np.sum(d**2) / np.sum(r**2))),
            "linf": float(np.max(d) / np.max(r))}


def failures() -> tuple:
    """The exceptions a level may end with and become a record: the typed run errors
    and ``ValueError`` (a refused grid or step)."""
    from ..errors import RUN_ERRORS

    return (*RUN_ERRORS, ValueError)


def continuum_runner(case, method: str, options: dict):
    """``run(cells) -> (strain at case.time, solver seconds, steps)`` of one method."""
    from continuum import solve

    def run(cells):
        grid = case.grid(cells)
        field = solve(case.flux, case.profile, grid, [case.time], method=method, **options)
        return field.strain[-1], field.stats.wall_seconds, field.stats.steps
    return run
