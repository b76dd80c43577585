"""Our own conservative finite-volume schemes for ``Y_T + f(Y)_X = 0``.

:class:`Grid` (uniform cells), :class:`Godunov` and :class:`Muscl` (limiters in
:data:`LIMITERS`, SSP Runge-Kutta tables in :data:`TIME_STEPPERS`), one shared loop
(:func:`march`). Normally reached through :func:`continuum.solve`.
"""

from .grid import Grid
from .limiters import LIMITERS
from .schemes import BOUNDARIES, ContactLossError, FiniteVolume, Godunov, Muscl, march
from .stepping import TIME_STEPPERS, TimeStepper

__all__ = [
    "BOUNDARIES",
    "LIMITERS",
    "TIME_STEPPERS",
    "ContactLossError",
    "FiniteVolume",
    "Godunov",
    "Grid",
    "Muscl",
    "TimeStepper",
    "march",
]
