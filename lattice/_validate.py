"""Boundary checks shared by the lattice modules: one message format for every rule.

Every rule raises ``ValueError`` naming the parameter in backticks, the value and the
allowed range, so that a user reading one line knows what to change.
"""

from __future__ import annotations

import math

import numpy as np


def finite(name: str, value: float) -> float:
    """Return ``value`` as a float; raise if it is not a finite real number."""
    if isinstance(value, (str, bytes, bool)):
        raise TypeError(f"`{name}` must be a real number, got {value!r}")
    try:
        x = float(value)
    except OverflowError:  # an integer past a float
        raise ValueError(f"`{name}` = {show(value)} is past a float's range; allowed: a "
                         "finite real number") from None
    except (TypeError, ValueError):
        raise TypeError(f"`{name}` must be a real number, got {show(value)}") from None
    if not math.isfinite(x):
        raise ValueError(f"`{name}` = {value!r} is not finite; allowed: a finite real number")
    return x


def show(value) -> str:
    """``repr(value)`` on one short line (a long or multi-line repr is cut)."""
    r = repr(value)
    return r if "\n" not in r and len(r) <= 80 else r.splitlines()[0][:76] + " ..."


def positive(name: str, value: float) -> float:
    """A finite number > 0."""
    x = finite(name, value)
    if x <= 0:
        raise ValueError(f"`{name}` = {value!r} is out of range; allowed: {name} > 0")
    return x


def nonnegative(name: str, value: float) -> float:
    """A finite number >= 0."""
    x = finite(name, value)
    if x < 0:
        raise ValueError(f"`{name}` = {value!r} is out of range; allowed: {name} >= 0")
    return x


def array(name: str, value, shape: tuple[int, ...]) -> np.ndarray:
    """A finite float array of exactly ``shape`` (a fresh copy)."""
    if value is None or isinstance(value, str | bytes):
        raise TypeError(f"`{name}` must be an array of numbers of shape {shape}, got "
                        f"{show(value)}")
    try:
        if np.iscomplexobj(value):  # float() would drop the imaginary part silently
            raise TypeError
        a = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"`{name}` must be an array of real numbers of shape {shape}, got "
                        f"{show(value)}") from None
    if a.shape != shape:
        raise ValueError(f"`{name}` has shape {a.shape}; expected {shape}")
    if not np.all(np.isfinite(a)):
        bad = int(np.flatnonzero(~np.isfinite(a.ravel()))[0])
        raise ValueError(f"`{name}` has a non-finite entry at index {bad} "
                         f"({a.ravel()[bad]!r}); allowed: finite values")
    return a


def integer(name: str, value, lo: int, hi: int | None = None) -> int:
    """An integer with ``lo <= value < hi`` (no upper end if ``hi`` is None; numpy
    integers too, not bool or float)."""
    rng = f"{lo} <= {name} < {hi}" if hi is not None else f"{name} >= {lo}"
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise TypeError(f"`{name}` must be an integer, got {value!r}; allowed: {rng}")
    if not (lo <= value and (hi is None or value < hi)):
        raise ValueError(f"`{name}` = {value} is out of range; allowed: {rng}")
    return int(value)


def boolean(name: str, value) -> bool:
    """True or False (numpy's too); not 0/1, strings or arrays, which would pass silently."""
    if not isinstance(value, bool | np.bool_):
        raise TypeError(f"`{name}` must be True or False, got {show(value)}")
    return bool(value)


def choice(name: str, value: str, allowed) -> str:
    """One of ``allowed``; the error suggests the closest name."""
    allowed = list(allowed)
    if isinstance(value, str) and value in allowed:  # names only (no array comparisons)
        return value
    import difflib

    close = difflib.get_close_matches(str(value), allowed, n=1)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise ValueError(f"`{name}` = {show(value)} is unknown; allowed: {', '.join(allowed)}"
                     f"{hint}")
