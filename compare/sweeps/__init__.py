"""Parameter sweeps that scale: a local process pool by default, Dask distributed beyond.

A sweep (:class:`Sweep`, a TOML file: a base scene, axes over any scene key, the
outputs wanted) spans points; :func:`run_sweep` computes each one on an executor
(:mod:`.executors`: this process, a process pool, Dask distributed), stores one record
per point atomically, keyed by the point's content (:mod:`.records`), so that running
it again computes only what is missing, and writes the summaries (:mod:`.summary`).
The command line: ``hertzshock sweep SWEEP.toml --out DIR [--workers N]
[--scheduler ADDRESS|local]``.  See docs/sweeps.md.
"""

from .engine import SweepFailed, SweepInterrupted, SweepResult, run_sweep
from .executors import MAX_ATTEMPTS, Dask, Pool, Serial, make_executor
from .records import RecordStore
from .spec import Point, Sweep, axis_values, builtin_sweeps, point_key

__all__ = ["MAX_ATTEMPTS", "Dask", "Point", "Pool", "RecordStore", "Serial", "Sweep",
           "SweepFailed", "SweepInterrupted", "SweepResult", "axis_values", "builtin_sweeps",
           "make_executor",
           "point_key", "run_sweep"]
