"""Reload a folder written by ``hertzshock run`` or ``hertzshock sweep``: :func:`load`.

A scene folder comes back as the :class:`~compare.result.SceneResult` that wrote it:
fields, score records, shock times, timings and versions from ``fields.nc``
(:func:`compare.netcdf.result_parts`), the scene from its resolved TOML (kept in
``fields.nc``) and the plan re-derived from that scene (a few microseconds: no chain or
continuum run), checked against the plan recorded in the file. A sweep folder comes
back as its :class:`~compare.sweeps.SweepResult`: the sweep from ``sweep.toml``, the
point records from ``records/`` and the counts of the run that wrote it from
``sweep.json``. :func:`redraw` writes either one's report again
(``hertzshock plot DIR [--out DIR2]``) without computing anything.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

__all__ = ["LoadError", "load", "redraw"]


class LoadError(ValueError):
    """A folder that :func:`load` cannot read back; the message says which file and why."""


def _folder(folder) -> Path:
    if not isinstance(folder, str | os.PathLike):
        raise TypeError(f"`folder` must be a path, got {folder!r}")
    path = Path(folder)
    if not path.is_dir():
        raise LoadError(f"`folder` = {str(folder)!r} is not a folder; allowed: a folder "
                        "written by `hertzshock run` or `hertzshock sweep`")
    return path


def _load_scene(folder: Path):
    import xarray as xr

    from .netcdf import result_parts
    from .plan import plan
    from .result import SceneResult
    from .scene import Scene, SceneError

    try:
        with xr.open_dataset(folder / "fields.nc", engine="scipy") as opened:
            ds = opened.load()
    except (OSError, ValueError, TypeError) as exc:  # scipy: TypeError for a non-NetCDF file
        why = str(exc).splitlines()[0]
        raise LoadError(f"{folder / 'fields.nc'}: cannot be read as NetCDF ({why})") from None
    if "scene_toml" not in ds.attrs:
        raise LoadError(f"{folder / 'fields.nc'}: no `scene_toml` attribute: not written by "
                        "this version of hertzshock (run the scene again)")
    try:
        scene = Scene.from_toml(ds.attrs["scene_toml"],
                                source=ds.attrs.get("scene_source", str(folder)))
    except SceneError as exc:
        raise LoadError(f"{folder / 'fields.nc'}: its scene no longer loads: {exc}") from None
    pl = plan(scene)
    for key in ("sites", "center", "t_s"):
        stored, now = ds.attrs.get(f"plan_{key}"), getattr(pl, key)
        if stored is not None and now is not None and not (
                float(stored) == float(now) or (math.isnan(stored) and math.isnan(now))):
            raise LoadError(f"{folder}: planned {key} = {now!r} today but {float(stored)!r} "
                            "when written: the folder comes from another version of "
                            "hertzshock (run the scene again)")
    return SceneResult(scene=scene, plan=pl, **result_parts(ds))


def _load_sweep(folder: Path):
    from .scene import SceneError
    from .sweeps import RecordStore, Sweep, SweepResult

    try:
        manifest = json.loads((folder / "sweep.json").read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise LoadError(f"{folder / 'sweep.json'}: cannot be read ({exc})") from None
    text = (folder / "sweep.toml").read_text(encoding="utf-8")
    origin = Path(str(manifest.get("source", "")))
    try:  # a relative `base` file is found beside the sweep file that was run
        sweep = Sweep.from_toml(text, source=str(manifest.get("source", folder)),
                                folder=origin.parent if origin.parent.is_dir() else folder)
    except SceneError:
        sweep = Sweep.load(str(manifest.get("source")))
    store = RecordStore(folder)
    records = {}
    for point in sweep.points():
        rec, _ = store.read(point.key)
        if rec is not None:
            records[point.key] = rec
    return SweepResult(
        sweep=sweep, out=folder, records=records, computed=manifest.get("computed", 0),
        reused=manifest.get("reused", 0), failed=manifest.get("failed", 0),
        reruns=manifest.get("reruns", 0),
        corrupt=[(c["key"], c["why"]) for c in manifest.get("corrupt", [])],
        interrupted=manifest.get("interrupted", False),
        executor=manifest.get("executor", ""), seconds=manifest.get("seconds", 0.0))


def load(folder):
    """The result of a folder written by ``hertzshock run`` or ``hertzshock sweep``.

    Parameters
    ----------
    folder : str or os.PathLike
        A scene folder (with ``fields.nc``) or a sweep folder (with ``sweep.toml``).

    Returns
    -------
    SceneResult or SweepResult
        As the run that wrote the folder returned it (see the module docstring).

    Raises
    ------
    LoadError
        Not such a folder, an unreadable file, or a folder whose recorded plan differs
        from the plan its scene gives with this version.
    """
    path = _folder(folder)
    if (path / "sweep.toml").is_file():
        return _load_sweep(path)
    if (path / "fields.nc").is_file():
        return _load_scene(path)
    raise LoadError(f"`folder` = {str(folder)!r} holds neither fields.nc (a scene run) nor "
                    "sweep.toml (a sweep)")


def redraw(folder, out=None) -> list[Path]:
    """Write the report and figures of ``folder`` again, into ``out`` (default: the same
    folder), from the stored data only; the files written.

    A scene folder gets every file of ``hertzshock run`` again (``fields.nc`` keeps its
    ``history`` and appends this command); a sweep folder its summaries, figures and
    report (``sweep.json`` gets a new ``written`` time).
    """
    result = load(folder)
    target = Path(out) if out is not None else Path(folder)
    if hasattr(result, "sweep"):
        if target.resolve() != Path(folder).resolve():
            _copy_records(Path(folder), target)
        return result.write(target)
    import xarray as xr

    from .report import write_report

    with xr.open_dataset(Path(folder) / "fields.nc", engine="scipy") as ds:
        history = str(ds.attrs.get("history", ""))
    return write_report(result, target, history=history)


def _copy_records(src: Path, dst: Path) -> None:
    """The point records beside a redrawn sweep, so that the new folder loads too."""
    from ._io import write_folder

    files = {f"records/{p.name}": p.read_bytes() for p in sorted((src / "records").glob("*.json"))}
    if files:
        write_folder(dst, files)
