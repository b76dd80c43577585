"""The demo: space-time strain of the paper's p = 1.5 pulse (its figure 1, right column).

``hertzshock demo --out out/`` runs the chain for d0 = 0, 0.001, 0.01 from the
right-moving sech pulse (a = 0.01, b = 0.3, eps = 1) and writes

* ``spacetime_p1.5.png``: strain contours over (n, t) with the predicted shock time;
* ``spacetime_p1.5.nc``: the runs' space-time records (NetCDF, provenance in the attrs).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from lattice import simulate

from ._io import check_folder, versions, write_folder
from .plan import plan

P, A, B, EPS = 1.5, 0.01, 0.3, 1.0
PRECOMPRESSIONS = (0.0, 0.001, 0.01)


def _scene(d0: float, sites: int, t_end: float):
    """The demo's runs as scenes: the planner builds the chain and the moving pulse."""
    from .scene import Scene

    return Scene.from_dict({
        "name": f"demo_d0={d0:g}", "material": {"p": P, "delta0": d0},
        "initial": {"a": A, "b": B, "eps": EPS, "center": sites / 5 * EPS},
        "chain": {"sites": sites},
        "outputs": {"shock_time": "predicted", "profile_times": [t_end]},
    }, source="compare.demo")


def run(out: Path, sites=500, t_end=300.0, record=1.0) -> list[Path]:
    import xarray as xr
    from tqdm.auto import tqdm

    from .figures import spacetime_panels

    check_folder(out, "demo")  # refused before anything is run
    panels, datasets = [], {}
    for d0 in tqdm(PRECOMPRESSIONS, desc="demo runs"):
        pl = plan(_scene(d0, sites, t_end))
        chain, state = pl.chain, pl.state
        result = simulate(chain, state, [t_end], record=record)
        ts = pl.t_s
        front = result.n[np.argmax(result.record_strain[-1])]
        panels.append({"title": f"p = {P}, $\\delta_0$ = {d0:g}", "n": result.n,
                       "t": result.record_t, "strain": result.record_strain,
                       "t_s": None if ts is None else ts / EPS,
                       "xlim": (sites / 5 - 40, front + 40)})
        ds = result.to_xarray()
        ds.attrs["predicted_shock_time"] = np.nan if ts is None else ts
        datasets[f"d0={d0:g}"] = ds
    fig = spacetime_panels(panels)
    merged = xr.concat(
        [ds.drop_attrs().expand_dims(delta0=[float(k[3:])]) for k, ds in datasets.items()],
        dim="delta0",
    )
    merged.attrs = {"title": "hertzshock demo: p = 1.5 sech pulse",
                    "versions": json.dumps(versions()),
                    "runs": json.dumps({k: ds.attrs for k, ds in datasets.items()}, default=str)}
    return write_folder(out, {"spacetime_p1.5.png": lambda path: fig.savefig(path, dpi=120,
                                                                            format="png"),
                              "spacetime_p1.5.nc": lambda path: merged.to_netcdf(path)},
                        kind="demo")
