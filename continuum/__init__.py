"""The quasi-continuum of a generalized Hertzian chain: a generalized inviscid Burgers law.

.. math::

    Y_T + \\partial_X f(Y) = 0, \\qquad f(Y) = \\pm\\,\\alpha\\,[\\delta_0 + Y]_+^{(p+1)/2}

Flux and initial profiles, the predicted breaking time, the exact solution by
characteristics before breaking, the exact entropy solution (Hopf-Lax / Lax-Oleinik)
at any time, exact Riemann solutions and the Osher (Godunov) flux, our own finite-volume
schemes (:mod:`continuum.fv`) and one entry point for every method, :func:`solve`. This
package never imports ``lattice`` or ``compare``.
"""

from .characteristics import characteristic_profile
from .errors import (
    BreakingError,
    CFLError,
    ContinuumError,
    IncompleteRunError,
    NonFiniteError,
    TooLargeError,
    UnboundedSpeedError,
)
from .field import ContinuumField, FieldStats
from .flux import Flux
from .fv import LIMITERS, TIME_STEPPERS, ContactLossError, Godunov, Grid, Muscl, WavePropagation
from .lax_oleinik import Shocks, lax_oleinik, shocks
from .models import MODELS, Model
from .profiles import Custom, Front, Profile, Sech, Step
from .riemann import RiemannSolution, osher_flux, riemann
from .shock_time import ShockPrediction, shock_time
from .solve import SOLVERS, get_solver, solve
from .solver import Solver

__all__ = [
    "MODELS",
    "Model",
    "BreakingError",
    "CFLError",
    "ContactLossError",
    "ContinuumError",
    "ContinuumField",
    "Custom",
    "FieldStats",
    "Flux",
    "Front",
    "Godunov",
    "Grid",
    "IncompleteRunError",
    "LIMITERS",
    "Muscl",
    "WavePropagation",
    "NonFiniteError",
    "Profile",
    "RiemannSolution",
    "SOLVERS",
    "Sech",
    "ShockPrediction",
    "Shocks",
    "Solver",
    "Step",
    "TIME_STEPPERS",
    "TooLargeError",
    "UnboundedSpeedError",
    "characteristic_profile",
    "get_solver",
    "lax_oleinik",
    "osher_flux",
    "riemann",
    "shock_time",
    "shocks",
    "solve",
]
