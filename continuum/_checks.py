"""Parameter validation shared by the continuum dataclasses and functions.

Every check raises :class:`ValueError` (or :class:`TypeError`) whose message names the
parameter in backticks, shows the value received and states the allowed range, as the
project style asks. Nothing here is numerics.
"""

from __future__ import annotations

import math
from collections.abc import Hashable
from numbers import Real

import numpy as np

__all__ = [
    "as_points", "finite", "in_set", "nonnegative", "optional_fraction", "positive", "time_value",
]


def _real(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, Real | np.floating | np.integer):
        raise TypeError(f"`{name}` must be a real number, got {value!r} ({type(value).__name__})")
    return float(value)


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


def in_set(name: str, value: object, allowed: tuple) -> object:
    """Return ``value`` if it is one of ``allowed``."""
    if isinstance(value, bool) or not isinstance(value, Hashable) or value not in allowed:
        raise ValueError(f"`{name}` must be one of {allowed}, got {value!r}")
    return value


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
    v = _real(name, value)
    if not 0.0 < v < 1.0:
        raise ValueError(f"`{name}` must satisfy 0 < {name} < 1, got {v!r}")
    return v
