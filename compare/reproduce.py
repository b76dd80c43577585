"""``hertzshock reproduce``: the paper's figures 1-4 and a table of shock times.

Figures 1-2 are the scenes ``fig1a`` ... ``fig2c`` (profiles, space-time); figures 3-4
are the sweeps ``fig3a`` ... ``fig4b``, each point a scene that asks only for the
predicted and numerical shock times (its lattice run stops once every detector tripped).
``quick`` keeps every other sweep value and a coarser shock-time resolution.
"""

from __future__ import annotations

import math
import time as _time
from pathlib import Path

from .run import run
from .scene import Scene

__all__ = ["PANELS", "SWEEPS", "reproduce", "shock_table"]

PANELS = ("fig1a", "fig1b", "fig1c", "fig2a", "fig2b", "fig2c")
SWEEPS = ("fig3a", "fig3b", "fig4a", "fig4b")


def _quick(scene: Scene) -> Scene:
    changes = {"outputs.resolution": max(scene.outputs["resolution"], 1.0)}
    if scene.is_sweep:
        changes["sweep.values"] = list(scene.sweep["values"][::2])
    return scene.replace(**changes)


def shock_table(sweeps=SWEEPS, quick=False, progress=False) -> list[dict]:
    """One row per sweep point: figure, p, delta0, predicted and numerical t_s."""
    points = []
    for name in sweeps:
        scene = Scene.load(name)
        scene = _quick(scene) if quick else scene
        points += [(name, pt) for pt in scene.points()]
    if progress:
        from tqdm.auto import tqdm

        points = tqdm(points, desc="shock-time sweeps", unit="point")
    rows = []
    for name, pt in points:
        res = run(pt)
        shock = res.shock
        rows.append({"figure": name, "p": pt.p, "delta0": pt.delta0,
                     "predicted": shock.predicted, "degenerate": shock.degenerate,
                     **{f"numerical_{k}": v for k, v in shock.numerical.items()},
                     "numerical": shock.numerical.get("hump", math.nan),
                     "seconds": res.timings["total"]})
    return rows


def reproduce(out, quick: bool = False, progress: bool = False) -> list[Path]:
    """Run every panel and sweep, write the combined report into ``out``; the paths."""
    from .report import write_reproduce_report

    start = _time.perf_counter()
    panels = PANELS
    if progress:
        from tqdm.auto import tqdm

        panels = tqdm(PANELS, desc="figures 1-2", unit="scene")
    sections = []
    for name in panels:
        scene = Scene.load(name)
        sections.append(run(_quick(scene) if quick else scene))
    table = shock_table(quick=quick, progress=progress)
    paths = write_reproduce_report(sections, table, Path(out))
    if progress:
        print(f"reproduce: {len(sections)} scenes, {len(table)} sweep points in "
              f"{_time.perf_counter() - start:.1f} s")
    return paths
