"""The uniform mesh of a finite-volume run: cells, edges, centres and initial averages.

A :class:`Grid` is pure geometry. The unknowns of every finite-volume scheme of
:mod:`continuum.fv` are the cell averages ``(1/dx) integral_{cell} Y dX`` on it, and the
initial averages are the profile's exact ones (:meth:`Grid.averages`), which a scheme
needs for its full order (point values cap the order at 2).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .._checks import finite, integer, positive
from ..errors import TooLargeError
from ..profiles import Profile

__all__ = ["MAX_MEMORY", "Grid"]

#: Default memory cap of one call of the package, in bytes (``Grid(max_memory=...)``,
#: ``solve(..., max_memory=...)``): what it would allocate is counted from its sizes
#: first, and a request over the cap is a :class:`~continuum.errors.TooLargeError`.
MAX_MEMORY = 4 * 2**30
#: Arrays of one value a cell that a grid's use holds at least: its edges, centres,
#: the initial averages and one state.
GRID_ARRAYS = 4


@dataclass(frozen=True, kw_only=True)
class Grid:
    """A uniform grid of ``cells`` cells on ``[x_min, x_max]``.

    Parameters
    ----------
    x_min, x_max : float
        Domain ends (continuum units ``X``), finite, ``x_min < x_max``.
    cells : int
        Number of cells, ``1 <= cells <= max_memory / 32`` (the grid's own arrays,
        :data:`GRID_ARRAYS` of 8 bytes a cell, within the cap).
    max_memory : float
        Memory cap in bytes, ``> 0`` (default :data:`MAX_MEMORY`, 4 GiB; not part of the
        geometry: not compared, not in :meth:`to_dict`).

    Examples
    --------
    >>> g = Grid(x_min=0.0, x_max=1.0, cells=4)
    >>> g.dx, g.centers.tolist()
    (0.25, [0.125, 0.375, 0.625, 0.875])
    """

    x_min: float
    x_max: float
    cells: int
    max_memory: float = field(default=MAX_MEMORY, compare=False, repr=False)

    def __post_init__(self) -> None:
        lo, hi = finite("x_min", self.x_min), finite("x_max", self.x_max)
        if not lo < hi:
            raise ValueError(
                f"`x_max` must be larger than `x_min` = {lo!r}, got {hi!r}; "
                "allowed: x_min < x_max"
            )
        n = integer("cells", self.cells)
        cap = positive("max_memory", self.max_memory)
        if n * 8 * GRID_ARRAYS > cap:  # counted (in integers: no overflow), never allocated
            raise TooLargeError(
                f"`cells` = {n} needs at least {_size(n * 8 * GRID_ARRAYS)} for the grid's "
                f"arrays ({GRID_ARRAYS} of 8 bytes a cell: edges, centres, averages, a "
                f"state), over `max_memory` = {_size(cap)}; allowed: 1 <= cells <= "
                f"{int(cap // (8 * GRID_ARRAYS))}, or a larger `max_memory`")
        object.__setattr__(self, "x_min", lo)
        object.__setattr__(self, "x_max", hi)
        object.__setattr__(self, "cells", int(n))
        if not (self.x_max - self.x_min) / self.cells > 0.0:
            raise ValueError(f"`cells` = {n} makes dx underflow on [{lo}, {hi}]")

    @property
    def length(self) -> float:
        """Domain length ``x_max - x_min``."""
        return self.x_max - self.x_min

    @property
    def dx(self) -> float:
        """Cell width ``(x_max - x_min) / cells``."""
        return self.length / self.cells

    @property
    def edges(self) -> np.ndarray:
        """Cell edges, shape (cells + 1,), from ``x_min`` to ``x_max`` exactly."""
        return np.linspace(self.x_min, self.x_max, self.cells + 1)

    @property
    def centers(self) -> np.ndarray:
        """Cell centres, shape (cells,)."""
        return self.x_min + self.dx * (np.arange(self.cells) + 0.5)

    def averages(self, profile: Profile) -> np.ndarray:
        """Exact cell averages of ``profile`` on this grid, shape (cells,)."""
        if not isinstance(profile, Profile):
            raise TypeError(f"`profile` must be a Profile, got {type(profile).__name__}")
        return profile.cell_averages(self.edges)

    def to_dict(self) -> dict:
        """``{"x_min", "x_max", "cells"}``: enough to rebuild the grid."""
        return {"x_min": self.x_min, "x_max": self.x_max, "cells": self.cells}


def _size(n: float) -> str:
    """Bytes as the messages show them (``"29.8 GiB"``)."""
    if not n < 2**1000:  # an integer past a float
        return "more bytes than a float counts"
    for unit, scale in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n:.0f} B"
