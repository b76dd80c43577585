"""What every output says about where it came from: the paper, the code, its version.

:data:`PAPER` is the reference the toolkit reproduces (in the report footer, the NetCDF
``references`` attribute, ``CITATION.cff`` and the docs); :func:`source` names the code
that wrote an output (``hertzshock 0.1.0``, plus the git commit when the package is run
from a git checkout).
"""

from __future__ import annotations

import functools
import subprocess
from pathlib import Path

__all__ = ["PAPER", "git_commit", "paper_reference", "source", "version"]

#: The paper the toolkit reproduces. Its volume, pages and DOI are left out: they could
#: not be verified when this was written (a DOI is given only once verified).
PAPER = {
    "authors": ("H. Yasuda", "C. Chong", "J. Yang", "P. G. Kevrekidis"),
    "title": "Shock and rarefaction waves in generalized Hertzian contact models",
    "journal": "Physical Review E",
    "year": 2017,
}


def paper_reference() -> str:
    """The paper as one line: authors, title, journal, year."""
    authors = ", ".join(PAPER["authors"][:-1]) + " and " + PAPER["authors"][-1]
    return f'{authors}, "{PAPER["title"]}", {PAPER["journal"]} ({PAPER["year"]})'


def version() -> str:
    """The installed hertzshock version (``"unknown"`` outside an installed package)."""
    import importlib.metadata as md

    try:
        return md.version("hertzshock")
    except md.PackageNotFoundError:
        return "unknown"


@functools.cache
def git_commit() -> str | None:
    """The commit of the git checkout this package runs from, or None (an installed
    wheel, no git, or not a checkout). A checkout with uncommitted changes gets
    ``"+modified"`` after the hash."""
    root = Path(__file__).resolve().parents[1]
    if not (root / ".git").exists():
        return None
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"],
                              capture_output=True, text=True, timeout=10, check=True)
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain",
                                "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10, check=True)
    except (OSError, subprocess.SubprocessError):
        return None
    commit = head.stdout.strip()
    return commit + ("+modified" if dirty.stdout.strip() else "") if commit else None


def source() -> str:
    """``"hertzshock <version>"``, with ``" (git <commit>)"`` when run from a checkout."""
    commit = git_commit()
    return f"hertzshock {version()}" + (f" (git {commit})" if commit else "")
