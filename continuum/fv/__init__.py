"""Our own conservative finite-volume schemes for ``Y_T + f(Y)_X = 0``.

:class:`Grid` (uniform cells), :class:`Godunov`, :class:`Muscl` (limiters in
:data:`LIMITERS`, SSP Runge-Kutta tables in :data:`TIME_STEPPERS`) and
:class:`WavePropagation` (LeVeque's limited Lax-Wendroff correction), one shared loop
(:func:`march`). Normally reached through :func:`continuum.solve`.
"""

from .grid import Grid
from .limiters import LIMITERS
from .schemes import (
    ContactLossError,
    FiniteVolume,
    Godunov,
    Muscl,
    WavePropagation,
    march,
)
from .stepping import TIME_STEPPERS, TimeStepper

__all__ = [
    "LIMITERS",
    "TIME_STEPPERS",
    "ContactLossError",
    "FiniteVolume",
    "Godunov",
    "Grid",
    "Muscl",
    "TimeStepper",
    "WavePropagation",
    "march",
]
