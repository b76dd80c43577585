"""Atomic output files: every file is written beside its target, then renamed into place.

An interrupted run therefore leaves either the previous file or none, never a
half-written one. :func:`write_folder` extends this to a set of files (a report, a
study): all are written into a hidden staging folder first, then moved into place, and
an error or interrupt while moving puts the previous files back.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path


@contextlib.contextmanager
def atomic_path(target: str | os.PathLike):
    """Yield a temporary path in the target's folder; rename it onto ``target`` on success."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix,
                               dir=target.parent)
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; give the file a normal mode
    try:
        yield Path(tmp)
        with open(tmp, "rb") as fh:  # on disk before the name points at it
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def write_folder(out: str | os.PathLike,
                 files: Mapping[str, str | bytes | Callable[[Path], object]],
                 last: Sequence[str] = ()) -> list[Path]:
    """Write ``files`` (relative path -> text, bytes or a writer ``f(path)``) into ``out``,
    all or nothing.

    Every file is first written (with :func:`atomic_path`) into a hidden staging folder
    beside ``out``; only when all are complete are they moved into ``out``, one
    ``os.replace`` each, the names in ``last`` last (their presence marks a complete
    set). If anything fails or is interrupted, ``out`` keeps its previous files: files
    already moved are put back (or removed when new) and the staging folder is deleted.
    Files in ``out`` that ``files`` does not name are left alone.

    Returns
    -------
    list of pathlib.Path
        The files written, in the order they were moved (``last`` at the end).
    """
    out = Path(out).resolve()
    out.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f".{out.name}.staging-", dir=out.parent))
    order = sorted(files, key=lambda r: last.index(r) if r in last else -1)
    moved: list[tuple[Path, Path | None]] = []  # (target, its previous content or None)
    made: list[Path] = []  # folders created here, removed again on failure
    try:
        for rel, data in files.items():
            with atomic_path(stage / "new" / rel) as tmp:
                if isinstance(data, str):
                    tmp.write_text(data, encoding="utf-8")
                elif isinstance(data, bytes):
                    tmp.write_bytes(data)
                else:
                    data(tmp)
        for i, rel in enumerate(order):
            target = out / rel
            missing = [d for d in (target.parent, *target.parent.parents) if not d.exists()]
            for folder in reversed(missing):
                folder.mkdir()
                made.append(folder)
            backup = None
            if target.is_file():
                backup = stage / "old" / str(i)
                backup.parent.mkdir(parents=True, exist_ok=True)
                try:  # a second name for the previous content (no copy)
                    os.link(target, backup)
                except OSError:
                    shutil.copy2(target, backup)
            moved.append((target, backup))
            os.replace(stage / "new" / rel, target)
        return [out / rel for rel in order]
    except BaseException:
        for target, backup in reversed(moved):
            if backup is not None:
                os.replace(backup, target)
            elif target.exists():
                target.unlink()
        for folder in reversed(made):
            with contextlib.suppress(OSError):
                folder.rmdir()
        raise
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def versions() -> dict:
    """Versions of Python and every dependency, for the provenance of an output."""
    import importlib.metadata as md
    import platform

    out = {"python": platform.python_version()}
    for dist in ("hertzshock", "numpy", "scipy", "numba", "matplotlib", "xarray", "py-pde",
                 "clawpack", "tqdm", "dask"):
        try:
            out[dist] = md.version(dist)
        except md.PackageNotFoundError:
            out[dist] = None
    return out


def plain(obj, keep_nonfinite: bool = False):
    """A JSON-ready copy: dataclasses as dicts, numpy scalars and arrays as Python.

    Non-finite floats become None (NaN) and ``"inf"`` / ``"-inf"`` for strict JSON; with
    ``keep_nonfinite`` they stay floats (Python's json writes and reads them back exactly:
    the sweep records, compared bit for bit).
    """
    import dataclasses
    import math

    import numpy as np

    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        obj = dataclasses.asdict(obj)
    if isinstance(obj, dict):
        return {str(k): plain(v, keep_nonfinite) for k, v in obj.items()}
    if isinstance(obj, list | tuple | np.ndarray):
        return [plain(v, keep_nonfinite) for v in obj]
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not keep_nonfinite and not math.isfinite(obj):
        return None if math.isnan(obj) else ("inf" if obj > 0 else "-inf")
    return obj
