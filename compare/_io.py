"""Atomic output files: every file is written beside its target, then renamed into place.

An interrupted run therefore leaves either the previous file or none, never a
half-written one.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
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
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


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
