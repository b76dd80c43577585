"""The quasi-continuum of a generalized Hertzian chain: a generalized inviscid Burgers law.

.. math::

    Y_T + \\partial_X f(Y) = 0, \\qquad f(Y) = \\pm\\,\\alpha\\,[\\delta_0 + Y]_+^{(p+1)/2}

Flux and initial profiles, the predicted breaking time, the exact solution by
characteristics before breaking, the exact entropy solution (Hopf-Lax / Lax-Oleinik)
at any time, exact Riemann solutions and the Osher (Godunov) flux. This package never
imports ``lattice`` or ``compare``.
"""

from .characteristics import characteristic_profile
from .errors import (
    BreakingError,
    CFLError,
    ContinuumError,
    IncompleteRunError,
    NonFiniteError,
)
from .flux import Flux
from .lax_oleinik import Shocks, lax_oleinik, shocks
from .profiles import Custom, Profile, Sech, Step
from .riemann import RiemannSolution, osher_flux, riemann
from .shock_time import ShockPrediction, shock_time

__all__ = [
    "BreakingError",
    "CFLError",
    "ContinuumError",
    "Custom",
    "Flux",
    "IncompleteRunError",
    "NonFiniteError",
    "Profile",
    "RiemannSolution",
    "Sech",
    "ShockPrediction",
    "Shocks",
    "Step",
    "characteristic_profile",
    "lax_oleinik",
    "osher_flux",
    "riemann",
    "shock_time",
    "shocks",
]
