"""Typed failures of a lattice run.

Bad *input* raises ``ValueError``/``TypeError`` at the boundary (see ``_validate``);
the exceptions here are for a run that was set up correctly but did not succeed.
A run never returns non-finite data or stops short of its last requested time
as if it were a success.

One name, one contract, in both packages: ``lattice`` and ``continuum`` each define
:class:`NonFiniteError` ("a computed state or field held NaN or inf; the run raises
instead of returning it, and says where: time and site or cell") and
:class:`IncompleteRunError` ("a run ended before its last requested time without being
asked to stop, e.g. a step budget or an adaptive integrator that gave up; the message
names the time reached and the option to change"), each under the package's base
(:class:`LatticeError`, a ``RuntimeError``). They are two classes, not one, because the
packages never import each other (the dependency rule, docs/design.md) and a third,
shared package for two exception classes would be a dependency of its own; a caller
that runs both (``compare``, the CLI) catches ``(lattice.LatticeError,
continuum.ContinuumError)`` or the two classes of one name.
"""

from __future__ import annotations

__all__ = ["IncompleteRunError", "LatticeError", "NonFiniteError", "TooLargeError"]


class LatticeError(RuntimeError):
    """Base class of every runtime failure raised by :mod:`lattice`."""


class NonFiniteError(LatticeError):
    """The state became non-finite (NaN or inf) during a run (the shared contract in
    the module docstring; ``continuum.NonFiniteError`` is its twin).

    Attributes
    ----------
    step : int
        Index of the first time step after which a non-finite value was seen.
    time : float
        Lattice time at that step.
    site : int
        Index of the first bead with a non-finite displacement or velocity.
    """

    def __init__(self, step: int, time: float, site: int, hint: str = ""):
        self.step, self.time, self.site = int(step), float(time), int(site)
        msg = (
            f"non-finite state at step {self.step} (t = {self.time:.6g}), bead {self.site}"
        )
        if hint:
            msg += f"; {hint}"
        super().__init__(msg)


class IncompleteRunError(LatticeError):
    """A run ended before its last requested time without being asked to stop (the
    shared contract in the module docstring; ``continuum.IncompleteRunError`` is its
    twin)."""


class TooLargeError(ValueError):
    """A request whose arrays would be over the memory cap of one call
    (``simulate(max_memory=...)``, 4 GiB by default): bad input, refused before anything
    of its size is allocated, the message naming the parameter, its value and the
    allowed range. A ``ValueError``, not a :class:`LatticeError`: nothing ran."""
