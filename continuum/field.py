"""The result of every continuum solver: :class:`ContinuumField` and its cost.

A field holds the strain ``Y`` at the requested times on the cells of a grid (cell
averages for the finite-volume schemes and, by default, for the exact methods too),
with the same field name and (time, space) layout as the lattice's ``LatticeRun``, so
the comparison code treats both alike. It carries its provenance (``meta``) and cost
(``stats``).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass, field

import numpy as np

__all__ = ["ContinuumField", "FieldStats"]


@dataclass(frozen=True, kw_only=True)
class FieldStats:
    """What a continuum run cost.

    Attributes
    ----------
    steps : int
        Time steps taken (0 for the exact methods).
    cells : int
        Number of cells (or points) of the field.
    max_cfl : float or None
        Largest Courant number ``dt max|f'| / dx`` of any step (None: no time stepping).
    wall_seconds : float
        Wall-clock seconds of the computation.
    rhs_evaluations : int
        Flux-difference evaluations (steps times stages; 0 for the exact methods).
    """

    steps: int
    cells: int
    max_cfl: float | None
    wall_seconds: float
    rhs_evaluations: int = 0

    @property
    def cell_updates_per_second(self) -> float:
        """``steps * cells / wall_seconds`` (``nan`` without steps or time)."""
        if self.steps == 0 or self.wall_seconds <= 0.0:
            return math.nan
        return self.steps * self.cells / self.wall_seconds


@dataclass(frozen=True, kw_only=True, eq=False)
class ContinuumField:
    """Snapshots of a continuum solution.

    Attributes
    ----------
    t : ndarray, shape (n_t,)
        Snapshot times ``T`` (continuum units), the requested ones exactly.
    x : ndarray, shape (n_x,)
        Cell centres ``X``.
    strain : ndarray, shape (n_t, n_x)
        ``Y`` at each time: cell averages over ``[x - dx/2, x + dx/2]`` (or point values
        at ``x`` when ``meta["values"] == "centers"``).
    stats : FieldStats
    meta : dict
        Everything needed to rerun: ``method``, ``options``, ``flux``, ``grid``,
        ``profile``, ``values`` (``"averages"`` or ``"centers"``).
    velocity : ndarray, shape (n_t, n_x), or None
        The second field of the two-field methods (``psystem_*``, ``longwave_pypde``):
        ``W = -v`` (minus the bead velocity, see :mod:`continuum.psystem`); None for the
        scalar methods.
    """

    t: np.ndarray
    x: np.ndarray
    strain: np.ndarray
    stats: FieldStats
    meta: dict = field(repr=False)
    velocity: np.ndarray | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        t = np.asarray(self.t, dtype=float)
        x = np.asarray(self.x, dtype=float)
        strain = np.asarray(self.strain, dtype=float)
        if t.ndim != 1 or x.ndim != 1:
            raise ValueError(f"`t` and `x` must be 1-D, got shapes {t.shape} and {x.shape}")
        if strain.shape != (t.size, x.size):
            raise ValueError(
                f"`strain` must have shape (n_t, n_x) = {(t.size, x.size)}, got {strain.shape}"
            )
        if not isinstance(self.stats, FieldStats):
            raise TypeError(f"`stats` must be a FieldStats, got {type(self.stats).__name__}")
        for name, arr in (("t", t), ("x", x), ("strain", strain)):
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)
        if self.velocity is not None:
            vel = np.array(self.velocity, dtype=float)
            if vel.shape != strain.shape:
                raise ValueError(f"`velocity` must have the shape of `strain` {strain.shape}, "
                                 f"got {vel.shape}")
            vel.flags.writeable = False
            object.__setattr__(self, "velocity", vel)

    @property
    def dx(self) -> float:
        """Cell width (``nan`` for a single cell without a grid in ``meta``)."""
        grid = self.meta.get("grid", {})
        if grid:
            return (grid["x_max"] - grid["x_min"]) / grid["cells"]
        return float(self.x[1] - self.x[0]) if self.x.size > 1 else math.nan

    def mass(self) -> np.ndarray:
        """``sum(strain) dx`` at each time, shape (n_t,) (exact for cell averages)."""
        return self.strain.sum(axis=1) * self.dx

    def to_xarray(self):
        """An ``xarray.Dataset`` with ``strain`` on dims (t, x); meta and stats as JSON attrs."""
        import xarray as xr

        data = {"strain": (("t", "x"), np.array(self.strain),
                           {"long_name": "strain Y", "values": self.meta.get("values", "")})}
        if self.velocity is not None:
            data["velocity"] = (("t", "x"), np.array(self.velocity),
                                {"long_name": "W = -(bead velocity)"})
        attrs = {"source": "continuum", "method": self.meta.get("method", ""),
                 "meta": json.dumps(self.meta, default=str),
                 "stats": json.dumps(asdict(self.stats))}
        return xr.Dataset(data, coords={"t": np.array(self.t), "x": np.array(self.x)},
                          attrs=attrs)
