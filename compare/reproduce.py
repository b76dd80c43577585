"""``hertzshock reproduce``: the paper's figures 1-4 and a table of shock times.

Figures 1-2 are the scenes ``fig1a`` ... ``fig2c`` (profiles, space-time); figures 3-4
are the built-in sweep files ``fig3a`` ... ``fig4b``, run through :mod:`compare.sweeps` (resumable,
one record per point), each point a scene that asks only for the predicted and numerical
shock times (its lattice run stops once every detector tripped).
``quick`` keeps every other sweep value and a coarser shock-time resolution.

The reproduced numerical shock time of Figs 3-4 is the paper's criterion (the ``paper``
detector); ``hump`` is drawn beside it. The report's table of the paper's claims about
Figs 3-4 is computed from the shock-time table by :func:`compare.claims.check_claims`
and stored with it in ``shock_times.json``.
"""

from __future__ import annotations

import logging
import time as _time
from pathlib import Path

from .run import run
from .scene import Scene

__all__ = ["PANELS", "SWEEPS", "reproduce", "shock_table"]

PANELS = ("fig1a", "fig1b", "fig1c", "fig2a", "fig2b", "fig2c")
SWEEPS = ("fig3a", "fig3b", "fig4a", "fig4b")
log = logging.getLogger(__name__)


def _quick(scene: Scene) -> Scene:
    return scene.replace(**{"outputs.resolution": max(scene.outputs["resolution"], 1.0)})


def _row(figure: str, r: dict, point) -> dict:
    """A table row from a sweep's point row: every detector's time as
    ``numerical_<detector>`` (the paper's criterion first) and the time resolution of
    the detectors (the point's ``outputs.resolution``, the interval they are checked
    at); no bare ``numerical`` column, which would not say whose time it is."""
    times = {k: v for k, v in r.items() if k.startswith("numerical_")}
    times = dict(sorted(times.items(), key=lambda kv: kv[0] != "numerical_paper"))
    return {"figure": figure, "p": r["p"], "delta0": r["delta0"],
            "predicted": r["predicted"], "degenerate": r["degenerate"], **times,
            "resolution": point.scene.outputs["resolution"], "seconds": r["seconds"]}


def shock_table(sweeps=SWEEPS, quick=False, progress=False, out=None,
                workers: int | None = 1) -> list[dict]:
    """One row per sweep point: figure, p, delta0, predicted and each detector's
    numerical t_s (``numerical_paper``, the paper's criterion, first; then
    ``numerical_hump``), the detectors' time ``resolution`` and the point's seconds.

    Each figure runs as a sweep (:func:`compare.sweeps.run_sweep`) with its records in
    ``out/<figure>`` (a temporary folder when ``out`` is None), so an interrupted
    ``reproduce`` resumes where it stopped.  ``workers``: 1 runs here; more, a local pool.

    Raises
    ------
    compare.sweeps.SweepFailed
        When a point failed (after every figure ran; the errors are in the records).
    """
    import tempfile

    from .sweeps import Sweep, SweepFailed, run_sweep

    rows, failed = [], []
    with tempfile.TemporaryDirectory(prefix="hertzshock-sweeps-") as tmp:
        for name in sweeps:
            sweep = Sweep.load(name)
            if quick:
                sweep = sweep.thinned(2, **{"outputs.resolution": max(
                    sweep.base.outputs["resolution"], 1.0)})
            folder = Path(out if out is not None else tmp) / name
            result = run_sweep(sweep, folder, workers=workers, progress=progress)
            failed += [f"{name}: {r['error']}" for r in result.rows if r["status"] != "ok"]
            rows += [_row(name, r, pt) for r, pt in zip(result.rows, result.points,
                                                         strict=True)]
    if failed:
        raise SweepFailed(f"{len(failed)} sweep point(s) failed; first: {failed[0]}")
    return rows


def reproduce(out, quick: bool = False, progress: bool = False,
              workers: int | None = 1) -> list[Path]:
    """Run every panel and sweep, write the combined report into ``out``; the paths.

    The sweeps' point records stay in ``out/sweeps/<figure>`` (run again, only what is
    missing is computed); ``workers`` > 1 runs their points on a local process pool."""
    from ._io import check_folder
    from .report import write_reproduce_report

    check_folder(out, "reproduce", keep=("sweeps",))  # refused before anything is run
    start = _time.perf_counter()
    panels = PANELS
    if progress:
        from tqdm.auto import tqdm

        panels = tqdm(PANELS, desc="figures 1-2", unit="scene")
    sections = []
    for name in panels:
        scene = Scene.load(name)
        sections.append(run(_quick(scene) if quick else scene))
    table = shock_table(quick=quick, progress=progress, out=Path(out) / "sweeps",
                        workers=workers)
    paths = write_reproduce_report(sections, table, Path(out))
    log.info("reproduce: %d scenes, %d sweep points in %.1f s", len(sections), len(table),
             _time.perf_counter() - start)
    return paths
