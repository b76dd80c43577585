"""What a worker does for one sweep point: run the scene, return a plain summary.

:func:`compute` takes the point's resolved scene as TOML text (small, and the same on
every executor) and returns only JSON-ready Python values, so that a record is the same
bit for bit whichever process, pool or Dask worker, computed it.  An exception raised by
the point is caught and returned as its error: the sweep goes on.
"""

from __future__ import annotations

import functools
import os
import socket
import time

from .._io import plain

__all__ = ["compute", "summarise"]



@functools.cache
def _versions() -> dict:
    from .._io import versions

    return versions()


def summarise(result) -> dict:
    """The part of a :class:`~compare.result.SceneResult` a sweep keeps: shock times,
    score records and the size of the lattice run (the fields stay with the worker).
    Deterministic: the same scene gives the same summary on every executor."""
    shock = None
    if result.shock is not None:
        s = result.shock
        shock = {"predicted": s.predicted, "degenerate": s.degenerate, "reason": s.reason,
                 "numerical": dict(s.numerical), "resolution": s.resolution}
    lattice = None
    if result.lattice is not None:
        run = result.lattice
        stats = run.stats
        t_end = stats.stop_time if stats.stopped_early else (run.t[-1] if run.t.size else None)
        lattice = {"contacts": int(run.strain.shape[1]), "t_end": t_end,
                   "steps": int(stats.steps), "stopped_early": bool(stats.stopped_early)}
    return plain({"shock": shock, "scores": list(result.scores), "lattice": lattice},
                 keep_nonfinite=True)


def _prediction(scene) -> dict | None:
    """A failed point's predicted shock time (microseconds; the characteristics of its
    initial profile), so that its row still shows ``T_s``; None when even that fails."""
    if scene is None:
        return None
    from continuum import Flux, shock_time
    from continuum.errors import ContinuumError

    from ..bridge import initial_profile

    try:
        pred = shock_time(Flux(p=scene.p, delta0=scene.delta0,
                               direction=scene.initial["direction"]),
                          initial_profile(scene), theta=scene.outputs["theta"])
    except (ContinuumError, ValueError, ArithmeticError):
        return None
    return plain({"predicted": pred.time / scene.eps, "degenerate": pred.degenerate,
                  "reason": pred.reason}, keep_nonfinite=True)


def compute(scene_toml: str, source: str = "sweep point") -> dict:
    """Run one point: ``{"status", "result", "error", "seconds", "worker", "versions"}``
    (and ``"timings"``, seconds per stage, when it succeeded).

    ``status`` is ``"ok"`` or ``"error"``; an error is ``{"type", "message"}`` with the
    exception's class name and first line.  Only :class:`Exception` is caught: an
    interrupt or a dying process is the executor's to handle.
    """
    from ..run import run
    from ..scene import Scene

    start = time.perf_counter()
    out = {"worker": f"{socket.gethostname()}:{os.getpid()}", "versions": _versions()}
    scene = None
    try:
        scene = Scene.from_toml(scene_toml, source=source)
        result = run(scene)
        out.update(status="ok", result=summarise(result), error=None,
                   timings=plain(result.timings, keep_nonfinite=True))
    except Exception as exc:  # noqa: BLE001 - recorded, and the sweep goes on
        lines = str(exc).strip().splitlines()
        out.update(status="error", result=None, error={
            "type": type(exc).__name__, "message": lines[0] if lines else repr(exc),
            "retry": False}, prediction=_prediction(scene))
    out["seconds"] = time.perf_counter() - start
    return out

