"""Typed runtime failures of the continuum solvers.

Bad *input* raises :class:`ValueError` or :class:`TypeError` at the boundary; the
exceptions here are for computations that were asked something they cannot deliver
(characteristics past breaking, non-finite values, a violated CFL bound, a run that
stopped before its end time). All derive from :class:`ContinuumError`, so a caller
(the CLI, a study) can catch the family in one clause.

:class:`NonFiniteError` and :class:`IncompleteRunError` share their names and their
contract with ``lattice.errors`` (stated there, in its module docstring): two classes
because the packages never import each other, one meaning, so a caller that runs both
catches either by name.
"""

from __future__ import annotations

__all__ = [
    "BreakingError",
    "CFLError",
    "ContactLossError",
    "ContinuumError",
    "IncompleteRunError",
    "NonFiniteError",
    "TooLargeError",
    "UnboundedSpeedError",
]


class ContinuumError(RuntimeError):
    """Base class of every runtime failure raised by :mod:`continuum`."""


class BreakingError(ContinuumError):
    """The method-of-characteristics solution was asked for past the breaking time.

    Parameters
    ----------
    message : str
        What was asked and what to do instead.
    shock_time : float
        The breaking time ``T_s`` (continuum units) that was exceeded.

    Attributes
    ----------
    shock_time : float
        The breaking time ``T_s`` (continuum units).
    """

    def __init__(self, message: str, *, shock_time: float) -> None:
        super().__init__(message)
        self.shock_time = float(shock_time)


class NonFiniteError(ContinuumError):
    """A computed field contains NaN or infinite values (the shared contract in the
    module docstring; ``lattice.NonFiniteError`` is its twin)."""


class CFLError(ContinuumError):
    """A time step violates the Courant-Friedrichs-Lewy bound of the scheme."""


class UnboundedSpeedError(CFLError, ValueError):
    """The data reach a state of infinite characteristic speed and no floor was given.

    ``p < 1`` with ``delta0 = 0``: ``phi(Y) = sqrt(p) (delta0 + Y)^((p-1)/2)`` is infinite
    at ``Y = 0``, which every ``Sech`` approaches in its tails. No time step satisfies the
    CFL bound (hence a :class:`CFLError`) and the problem is ill-posed without a speed
    floor, which is a missing parameter (hence also a :class:`ValueError`): every method
    raises it before any work, and the message names ``theta`` (the
    :class:`~continuum.flux.CappedFlux` floor) or ``delta0 > 0`` as the remedy.
    """


class IncompleteRunError(ContinuumError):
    """A time integration stopped before reaching its requested end time (the shared
    contract in the module docstring; ``lattice.IncompleteRunError`` is its twin)."""


class ContactLossError(ContinuumError):
    """A finite-volume state fell below contact loss, ``delta0 + Y < 0``."""


class TooLargeError(ValueError):
    """A request whose arrays would be over the memory cap of one call (``Grid(...,
    max_memory=...)``, ``solve(..., max_memory=...)``, 4 GiB by default): bad input,
    refused before anything of its size is allocated, the message naming the
    parameter, its value and the allowed range. A ``ValueError``, not a
    :class:`ContinuumError`: nothing ran (``lattice.TooLargeError`` is its twin)."""
