"""Parameter validation shared by the continuum dataclasses and functions.

Every check raises :class:`ValueError` (or :class:`TypeError`) whose message names the
parameter in backticks, shows the value received and states the allowed range, as the
project style asks. Nothing here is numerics.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Hashable
from numbers import Real

import numpy as np

__all__ = [
    "as_points", "courant", "finite", "in_range", "in_set", "integer", "nonnegative",
    "optional_fraction", "positive", "time_value",
]


def _real(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, Real | np.floating | np.integer):
        raise TypeError(f"`{name}` must be a real number, got {value!r} ({type(value).__name__})")
    try:
        return float(value)
    except OverflowError:  # an integer past a float: as infinite, refused by the caller
        return math.inf if value > 0 else -math.inf


def finite(name: str, value: object) -> float:
    """Return ``value`` as a float, requiring it to be finite."""
    v = _real(name, value)
    if not math.isfinite(v):
        raise ValueError(f"`{name}` must be finite, got {v!r}; allowed: -inf < {name} < inf")
    return v


def positive(name: str, value: object) -> float:
    """Return ``value`` as a float, requiring ``0 < value < inf``."""
    v = _real(name, value)
    if not (math.isfinite(v) and v > 0.0):
        raise ValueError(
            f"`{name}` must be positive and finite, got {v!r}; allowed: 0 < {name} < inf"
        )
    return v


def nonnegative(name: str, value: object) -> float:
    """Return ``value`` as a float, requiring ``0 <= value < inf``."""
    v = _real(name, value)
    if not (math.isfinite(v) and v >= 0.0):
        raise ValueError(
            f"`{name}` must be non-negative and finite, got {v!r}; allowed: 0 <= {name} < inf"
        )
    return v


def in_set(name: str, value: object, allowed) -> object:
    """Return ``value`` if it is one of ``allowed`` (a name is suggested for a near miss)."""
    allowed = tuple(allowed)
    if isinstance(value, bool) or not isinstance(value, Hashable) or value not in allowed:
        names = [a for a in allowed if isinstance(a, str)]
        near = difflib.get_close_matches(value, names, n=1) if isinstance(value, str) else []
        hint = f"; did you mean {near[0]!r}?" if near else ""
        raise ValueError(f"`{name}` must be one of {allowed}, got {value!r}{hint}")
    return value


def integer(name: str, value: object, lo: int = 1, hi: int | None = None, *,
            optional: bool = False) -> int | None:
    """Return ``value`` as an int with ``lo <= value`` (``<= hi`` if given; ``None`` too
    if ``optional``)."""
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < lo or (
            hi is not None and value > hi):
        top = f" <= {hi}" if hi is not None else ""
        either = " (or None)" if optional else ""
        raise ValueError(f"`{name}` must be an integer with {lo} <= {name}{top}{either}, "
                         f"got {value!r}")
    return int(value)


def in_range(name: str, value: object, lo: float, hi: float, *, lo_open: bool = False,
             hi_open: bool = True, meaning: str = "") -> float:
    """Return ``value`` as a float in the interval from ``lo`` to ``hi`` (ends as told).

    ``meaning`` (optional) is printed after the range, e.g. what the value is relative to.
    """
    v = _real(name, value)
    ok = (v > lo if lo_open else v >= lo) and (v < hi if hi_open else v <= hi)
    if not (ok and math.isfinite(v)):
        rng = f"{lo:g} {'<' if lo_open else '<='} {name} {'<' if hi_open else '<='} {hi:g}"
        raise ValueError(f"`{name}` must satisfy {rng}{meaning}, got {v!r}")
    return v


def courant(value: object, limit: float, of: str) -> float:
    """Return the Courant number ``cfl`` with ``0 < cfl <= limit``, the stability limit
    of the scheme ``of`` (named in the message when ``cfl`` is above it)."""
    v = _real("cfl", value)
    if math.isfinite(v) and 0.0 < v <= limit:
        return v
    why = f"is above the stability limit of {of}" if v > limit else "is out of range"
    raise ValueError(f"`cfl` = {v!r} {why}; allowed: 0 < cfl <= {limit:.6g}")


def time_value(name: str, value: object) -> float:
    """Return a non-negative finite time."""
    return nonnegative(name, value)


def as_points(name: str, x: object) -> np.ndarray:
    """Return ``x`` as a finite float array (any shape, at least one element)."""
    try:
        if x is None or isinstance(x, str | bytes):
            raise TypeError
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        shown = repr(x) if len(repr(x)) <= 80 else repr(x)[:76] + " ..."
        raise TypeError(f"`{name}` must be an array of numbers, got {shown}") from None
    if arr.size == 0:
        raise ValueError(f"`{name}` must contain at least one point, got an empty array")
    if not np.all(np.isfinite(arr)):
        bad = np.count_nonzero(~np.isfinite(arr))
        first = arr.ravel()[np.flatnonzero(~np.isfinite(arr.ravel()))[0]]
        raise ValueError(f"`{name}` must be finite everywhere; got {bad} non-finite values "
                         f"(first: {first!r}); allowed: -inf < {name} < inf")
    return arr


def optional_fraction(name: str, value: object) -> float | None:
    """Return None or a float with ``0 < value < 1``."""
    if value is None:
        return None
    return in_range(name, value, 0.0, 1.0, lo_open=True)
