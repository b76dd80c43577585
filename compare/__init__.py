"""compare: scenes, plans, runs, scores, reports and studies of lattice against continuum.

The public API, importable from ``compare`` directly::

    import compare

    scene = compare.Scene.load("fig1b")   # a built-in scene, or a TOML file
    print(compare.plan(scene).describe())  # what would run (nothing runs)
    result = compare.run(scene)            # a SceneResult
    result.write("out/fig1b")              # report.md/html, scores.json, fields.nc, ...
    again = compare.load("out/fig1b")      # the same result, read back from the folder

Sweeps (:func:`run_sweep`, :class:`Sweep`, :class:`SweepResult`), studies
(:func:`converge`, :func:`work_precision`), alignment (:class:`Aligned`) and scores
(:func:`evaluate`, :data:`SCORES`) are loaded on first use. ``compare.plan`` and
``compare.run`` are the functions; their modules stay importable by name
(``importlib.import_module("compare.run")``), as in :mod:`lattice`.
"""

from __future__ import annotations

import importlib

from .loading import LoadError, load, redraw
from .plan import Plan, plan
from .result import SceneResult, ShockTimes
from .run import run
from .scene import Scene, SceneError, builtin_scenes

#: Names loaded on first use: name -> module.
_LAZY = {
    "run_sweep": ".sweeps", "Sweep": ".sweeps", "SweepResult": ".sweeps",
    "converge": ".studies", "work_precision": ".studies", "StudyResult": ".studies",
    "Aligned": ".align", "evaluate": ".scores", "SCORES": ".scores",
    "fields_dataset": ".netcdf",
}

__all__ = ["LoadError", "Plan", "Scene", "SceneError", "SceneResult", "ShockTimes",
           "builtin_scenes", "load", "plan", "redraw", "run", *sorted(_LAZY)]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'compare' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_LAZY})
