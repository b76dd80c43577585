"""Parameter sweeps that scale: a local process pool by default, Dask distributed beyond.

A sweep (:class:`Sweep`, a TOML file: a base scene, axes over any scene key, the
outputs wanted) spans points; :func:`run_sweep` computes each one on an executor
(:mod:`.executors`: this process, a process pool, Dask distributed), stores one record
per point atomically, keyed by the point's content (:mod:`.records`), so that running
it again computes only what is missing, and writes the summaries (:mod:`.summary`).
The command line: ``hertzshock sweep SWEEP.toml --out DIR [--workers N]
[--scheduler ADDRESS|local] [--scheduler-timeout SECONDS]``.  Ctrl-C, SIGTERM and SIGHUP
stop a sweep cleanly (its summaries written; compare._signals).  See docs/sweeps.md.
"""

from __future__ import annotations

from .._lazy import lazy_exports

#: Public name -> the module that defines it (loaded on first use: the command line
#: reads and checks a sweep file before any numerical library is imported).
_API = {
    "SweepFailed": "engine", "SweepInterrupted": "engine", "SweepResult": "engine",
    "run_sweep": "engine", "MAX_ATTEMPTS": "executors", "Dask": "executors",
    "Pool": "executors", "Serial": "executors", "make_executor": "executors",
    "RecordStore": "records", "Point": "spec", "Sweep": "spec", "axis_values": "spec",
    "builtin_sweeps": "spec", "point_key": "spec",
}

__all__ = ["MAX_ATTEMPTS", "Dask", "Point", "Pool", "RecordStore", "Serial", "Sweep",
           "SweepFailed", "SweepInterrupted", "SweepResult", "axis_values", "builtin_sweeps",
           "make_executor",
           "point_key", "run_sweep"]

__getattr__, __dir__ = lazy_exports(__name__, _API, __all__)
