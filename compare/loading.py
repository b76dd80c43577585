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

__all__ = ["LoadError", "check_manifest", "load", "redraw"]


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
    except FileNotFoundError:
        raise  # swapped out while read: read again (_consistent)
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


#: The keys of ``sweep.json`` a reader uses, and the type each must have (the engine's
#: ``SweepResult.manifest`` writes them; a key that is absent takes its default).
MANIFEST_TYPES = {"name": str, "description": str, "source": str, "mode": str,
                  "axes": dict, "points": int, "unique": int, "stored": int,
                  "computed": int, "reused": int, "failed": int, "reruns": int,
                  "interrupted": bool, "corrupt": list, "executor": str,
                  "seconds": (int, float), "written": str, "versions": dict}
_TYPE_WORDS = {str: "a string", dict: "an object", int: "an integer >= 0", bool: "true or false",
               list: "a list", (int, float): "a number >= 0"}


def check_manifest(manifest, path) -> dict:
    """``manifest`` (the parsed ``sweep.json`` at ``path``) if it has the shape the
    engine writes; else a :class:`compare.loading.LoadError` of one line naming the
    file, the key, the value found and what is allowed (never a ``TypeError`` or
    ``AttributeError`` of the reader)."""
    def refuse(key, value, allowed):
        shown = repr(value) if len(repr(value)) <= 60 else repr(value)[:57] + "..."
        raise LoadError(f"{path}: `{key}` = {shown} is not allowed; allowed: {allowed} "
                        "(sweep.json is written by `hertzshock sweep`; run it again)")

    if not isinstance(manifest, dict):
        shown = repr(manifest) if len(repr(manifest)) <= 60 else repr(manifest)[:57] + "..."
        raise LoadError(f"{path}: holds {shown}, not an object; allowed: the JSON object "
                        "`hertzshock sweep` writes (run it again)")
    for key, kind in MANIFEST_TYPES.items():
        if key not in manifest:
            continue
        value = manifest[key]
        ok = isinstance(value, kind) and (kind is bool or not isinstance(value, bool))
        if ok and kind in (int, (int, float)):
            ok = math.isfinite(value) and value >= 0
        if not ok:
            refuse(key, value, _TYPE_WORDS[kind])
    for i, entry in enumerate(manifest.get("corrupt", [])):
        if not (isinstance(entry, dict) and isinstance(entry.get("key"), str)
                and isinstance(entry.get("why"), str)):
            refuse(f"corrupt[{i}]", entry, 'an object {"key": "<point key>", "why": "<reason>"}')
    return manifest


def _load_sweep(folder: Path, real: Path | None = None):
    """A sweep folder read through ``folder`` (a snapshot of it, :func:`_consistent`);
    ``real`` its path (default ``folder``)."""
    from .scene import SceneError
    from .sweeps import RecordStore, Sweep, SweepResult

    real = folder if real is None else real
    try:
        manifest = json.loads((folder / "sweep.json").read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise
    except (OSError, json.JSONDecodeError) as exc:
        raise LoadError(f"{real / 'sweep.json'}: cannot be read ({exc})") from None
    manifest = check_manifest(manifest, real / "sweep.json")
    text = (folder / "sweep.toml").read_text(encoding="utf-8")
    origin = Path(str(manifest.get("source", "")))
    try:  # a relative `base` file is found beside the sweep file that was run
        sweep = Sweep.from_toml(text, source=str(manifest.get("source", real)),
                                folder=origin.parent if origin.parent.is_dir() else real)
    except SceneError:
        sweep = Sweep.load(str(manifest.get("source")))
    store = RecordStore(folder)
    records = {}
    for point in sweep.points():
        rec, _ = store.read(point.key)
        if rec is not None:
            records[point.key] = rec
    return SweepResult(
        sweep=sweep, out=real, records=records, computed=manifest.get("computed", 0),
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
    return _consistent(_folder(folder), lambda view, real: _read(view, real, folder))


def _read(view: Path, real: Path, folder):
    if (view / "sweep.toml").is_file():
        return _load_sweep(view, real)
    if (view / "fields.nc").is_file():
        return _load_scene(view)
    raise LoadError(f"`folder` = {str(folder)!r} holds neither fields.nc (a scene run) nor "
                    "sweep.toml (a sweep)")


#: Reads of a folder that a writer swapped out meanwhile, before :func:`_consistent`
#: gives up (each swap is one writer's whole output: many in a row means a loop).
RETRIES = 5


def _consistent(path: Path, read):
    """``read(view, path)`` of the folder ``path`` as one consistent snapshot.

    Writers swap a folder in whole (:func:`compare._io.write_folder`), so the folder is
    read through an open descriptor of it (``/proc/self/fd``): every file comes from the
    same folder even if a new one is swapped in meanwhile. If that happened (the name
    points at another folder when the read ends, or the old one's files were deleted
    under it), the read starts again on the new folder.
    """
    for _ in range(RETRIES):
        fd = os.open(path, os.O_RDONLY | os.O_DIRECTORY | getattr(os, "O_CLOEXEC", 0))
        try:
            view = Path(f"/proc/self/fd/{fd}")
            try:
                value = read(view if view.is_dir() else path, path)
            except FileNotFoundError:
                continue  # deleted under the read: the folder was swapped out
            try:
                same = os.stat(path).st_ino == os.fstat(fd).st_ino
            except FileNotFoundError:
                same = False
            if same:
                return value
        finally:
            os.close(fd)
    raise LoadError(f"`folder` = {str(path)!r} was replaced {RETRIES} times while it was "
                    "read; allowed: a folder no writer is replacing in a loop")


def redraw(folder, out=None) -> list[Path]:
    """Write the report and figures of ``folder`` again, into ``out`` (default: the same
    folder), from the stored data only; the files written.

    A scene folder gets every file of ``hertzshock run`` again (``fields.nc`` keeps its
    ``history`` and appends this command); a sweep folder its summaries, figures and
    report (``sweep.json`` gets a new ``written`` time).
    """
    target = Path(out) if out is not None else Path(folder)
    elsewhere = target.resolve() != Path(folder).resolve()

    def read(view: Path, real: Path):
        result = _read(view, real, folder)
        if hasattr(result, "sweep"):  # the records go along, from the same snapshot
            return result, _records(view) if elsewhere else {}
        import xarray as xr

        with xr.open_dataset(view / "fields.nc", engine="scipy") as ds:
            return result, str(ds.attrs.get("history", ""))

    result, extra = _consistent(_folder(folder), read)
    if hasattr(result, "sweep"):
        if extra:
            from ._io import write_folder

            write_folder(target, extra, kind="sweep")
        return result.write(target)
    from .report import write_report

    return write_report(result, target, history=extra)


def _records(src: Path) -> dict:
    """The point records of a sweep folder (relative path -> bytes), to go beside its
    redrawn summaries, so that the new folder loads too."""
    return {f"records/{p.name}": p.read_bytes() for p in sorted((src / "records").glob("*.json"))}
