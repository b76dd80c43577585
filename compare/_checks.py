"""compare's one module of parameter checks: one message shape for every rule.

Each check returns the cleaned value or raises ``TypeError`` (not a number) or
``ValueError`` (out of range) whose message names the parameter in backticks, shows the
value received and states the allowed range. The scene file's keys have their own
declarative schema (``compare.scene.SCENE_SCHEMA``), whose value checks return the
allowed range for the scene to word with the key's path; everything called with
Python arguments (scores, detectors, alignment, studies, sweeps, edges) checks here.
"""

from __future__ import annotations

import math
import re
from numbers import Integral, Real

__all__ = ["integer", "in_range", "parse_size", "positive", "real"]

_UNITS = {"": 1, "b": 1, "kb": 10**3, "mb": 10**6, "gb": 10**9, "tb": 10**12,
          "kib": 2**10, "mib": 2**20, "gib": 2**30, "tib": 2**40}


def real(name: str, value: object) -> float:
    """``value`` as a float; ``TypeError`` naming ``name`` if it is not a real number."""
    if isinstance(value, bool) or not isinstance(value, Real):  # numpy's numbers too
        raise TypeError(f"`{name}` must be a real number, got {value!r}")
    return float(value)


def positive(name: str, value: object) -> float:
    """A finite real number > 0."""
    v = real(name, value)
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(f"`{name}` must be positive and finite, got {v!r}; "
                         f"allowed: 0 < {name} < inf")
    return v


def in_range(name: str, value: object, lo: float, hi: float, *, lo_open: bool = False,
             hi_open: bool = True, meaning: str = "") -> float:
    """A real number between ``lo`` and ``hi`` (ends closed or open as told), finite
    unless ``hi`` is infinite and open; ``meaning`` follows the range in the message."""
    v = real(name, value)
    ok = (v > lo if lo_open else v >= lo) and (v < hi if hi_open else v <= hi)
    if not (ok and math.isfinite(v)):
        rng = f"{lo:g} {'<' if lo_open else '<='} {name} {'<' if hi_open else '<='} {hi:g}"
        raise ValueError(f"`{name}` must satisfy {rng}{meaning}, got {v!r}")
    return v


def integer(name: str, value: object, lo: int, hi: int | None = None, *,
            meaning: str = "") -> int:
    """An integer (numpy's too, not bool or float) with ``lo <= value`` (``<= hi``)."""
    if isinstance(value, bool) or not isinstance(value, Integral) or value < lo or (
            hi is not None and value > hi):
        rng = f"with {lo} <= {name} <= {hi}" if hi is not None else f">= {lo}"
        raise ValueError(f"`{name}` must be an integer {rng}{meaning}, got {value!r}")
    return int(value)


def parse_size(value, name: str = "max_memory") -> int:
    """Bytes from a number of bytes or a string such as ``"4 GiB"`` or ``"500MB"``."""
    if isinstance(value, int | float) and not isinstance(value, bool):
        size = float(value)
    elif isinstance(value, str) and (m := re.fullmatch(r"\s*([0-9.eE+]+)\s*([A-Za-z]*)\s*",
                                                       value)) and m.group(2).lower() in _UNITS:
        try:
            size = float(m.group(1)) * _UNITS[m.group(2).lower()]
        except ValueError:
            size = math.nan
    else:
        size = math.nan
    if not (math.isfinite(size) and size >= 1):
        raise ValueError(f"`{name}` = {value!r} is not allowed; allowed: a size in bytes "
                         "> 0, a number or a string like \"4 GiB\" or \"500 MB\"")
    return int(size)


class FileKindError(ValueError):
    """A file that is not what may be read: ``kind`` says what it is (``"a folder"``,
    ``"a named pipe"``, ``"a symbolic link"``, ``"too large"``, ...); ``size`` its size
    in bytes when it is too large (None when it grew while read)."""

    def __init__(self, message: str, kind: str, size: int | None = None):
        super().__init__(message)
        self.kind = kind
        self.size = size


def file_kind(mode: int) -> str:
    """What a file of ``st_mode`` ``mode`` is, as the messages word it."""
    import stat

    kinds = {stat.S_IFREG: "a regular file", stat.S_IFDIR: "a folder",
             stat.S_IFIFO: "a named pipe", stat.S_IFCHR: "a character device",
             stat.S_IFBLK: "a block device", stat.S_IFSOCK: "a socket",
             stat.S_IFLNK: "a symbolic link"}
    return kinds.get(stat.S_IFMT(mode), "not a regular file")


def read_regular(path, limit: int, *, what: str = "file", follow_symlinks: bool = True
                 ) -> bytes:
    """The bytes of ``path``, read as an input must be: a regular file of at most
    ``limit`` bytes, never a device, a named pipe, a socket or a folder, and (with
    ``follow_symlinks`` false) not a symbolic link either.

    The file is opened without blocking (a named pipe is refused, not waited on) and
    checked on the open descriptor (what is read is what was checked); with
    ``follow_symlinks`` false it is also checked before opening (``lstat``: a device is
    refused without being opened) and opened with ``O_NOFOLLOW``. At most ``limit + 1``
    bytes are ever read (a file that grows meanwhile is refused too).

    Raises
    ------
    FileNotFoundError
        No such file.
    FileKindError
        Not a regular file, or larger than ``limit``: the message names ``path``,
        ``what`` it should be and what is allowed; ``kind`` says what it is.
    OSError
        Any other failure to read it.
    """
    import errno
    import os
    import stat

    def refuse(kind: str, detail: str = "", size: int | None = None):
        raise FileKindError(f"{path}: the {what} is {kind}{detail}; allowed: a regular file "
                            f"of at most {limit} bytes", kind, size)

    flags = os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0)
    if not follow_symlinks:
        mode = os.lstat(path).st_mode
        if not stat.S_ISREG(mode):
            refuse(file_kind(mode))
        flags |= getattr(os, "O_NOFOLLOW", 0)
    try:
        fd = os.open(path, flags)
    except OSError as exc:
        if exc.errno == errno.ELOOP and not follow_symlinks:
            refuse("a symbolic link")  # swapped in after the check above
        raise
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            refuse(file_kind(info.st_mode))
        if info.st_size > limit:
            refuse("too large", f" ({info.st_size} bytes)", info.st_size)
        chunks, size = [], 0
        while size <= limit:
            chunk = os.read(fd, limit + 1 - size)
            if not chunk:
                break
            chunks.append(chunk)
            size += len(chunk)
    finally:
        os.close(fd)
    if size > limit:
        refuse("too large", f" (more than {limit} bytes: it grew while read)")
    return b"".join(chunks)
