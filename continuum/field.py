"""The result of every continuum solver: :class:`ContinuumField` and its cost.

A field holds the strain ``Y`` at the requested times on the cells of a grid (cell
averages for the finite-volume schemes and, by default, for the exact methods too),
with the same field name and (time, space) layout as the lattice's ``LatticeRun``, so
the comparison code treats both alike. It carries its provenance (``meta``) and cost
(``stats``).
"""

from __future__ import annotations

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

    def __repr__(self) -> str:
        s = self.stats
        span = f"T <= {float(self.t[-1]):.4g}" if self.t.size else "no times"
        cfl = "" if s.max_cfl is None else f", max CFL {s.max_cfl:.3g}"
        return (f"<ContinuumField {self.meta.get('method', '?')}: {self.t.size} times x "
                f"{self.x.size} cells, {span}, {s.steps} steps{cfl}, "
                f"{s.wall_seconds:.3g} s>")

    def _repr_html_(self) -> str:
        import html

        s, grid = self.stats, self.meta.get("grid", {})
        times = ", ".join(f"{float(x):.4g}" for x in self.t[:6]) + (
            ", ..." if self.t.size > 6 else "")
        rows = (("method", self.meta.get("method", "?")),
                ("options", self.meta.get("options", {})),
                ("times T", f"{self.t.size} ({times})"),
                ("cells", f"{self.x.size} on [{grid.get('x_min', '?')}, "
                          f"{grid.get('x_max', '?')}], {self.meta.get('values', '?')}"),
                ("cost", f"{s.steps} steps, max CFL {s.max_cfl}, {s.wall_seconds:.3g} s"))
        body = "".join(f"<tr><th style='text-align:left'>{html.escape(str(k))}</th>"
                       f"<td style='text-align:left'>{html.escape(str(v))}</td></tr>"
                       for k, v in rows)
        return f"<table><caption>ContinuumField</caption>{body}</table>"

    def to_xarray(self):
        """An ``xarray.Dataset`` with ``strain`` on dims (t, x).

        Every variable has ``units`` (``"1"``: nondimensional) and ``long_name``; the
        provenance and cost are typed attributes: ``method``, ``values``, ``profile``,
        ``options_*``, ``flux_*``, ``grid_*`` and ``stats_*`` (booleans as 0/1, None
        left out).
        """
        import xarray as xr

        data = {"strain": (("t", "x"), np.array(self.strain),
                           {"units": "1", "long_name": "strain Y",
                            "values": self.meta.get("values", "")})}
        if self.velocity is not None:
            data["velocity"] = (("t", "x"), np.array(self.velocity),
                                {"units": "1", "long_name": "W = -(bead velocity)"})
        attrs = {"source": "continuum"}
        attrs.update({k: str(self.meta[k]) for k in ("method", "values", "profile")
                      if k in self.meta})
        groups = {g: self.meta.get(g) or {} for g in ("options", "flux", "grid")}
        groups["stats"] = asdict(self.stats)
        for group, values in groups.items():
            for key, v in values.items():
                if v is not None:
                    attrs[f"{group}_{key}"] = np.int8(v) if isinstance(v, bool) else (
                        v if isinstance(v, int | float | str) else str(v))
        coords = {"t": ("t", np.array(self.t), {"units": "1", "long_name": "continuum time T"}),
                  "x": ("x", np.array(self.x),
                        {"units": "1", "long_name": "continuum position X (cell centres)"})}
        return xr.Dataset(data, coords=coords, attrs=attrs)
