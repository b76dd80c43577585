"""hertzshock.lattice: the discrete generalized-Hertzian chain.

.. math::

    \\ddot u_n = [\\delta_0 + u_{n-1} - u_n]_+^p - [\\delta_0 + u_n - u_{n+1}]_+^p

Force laws (:mod:`lattice.laws`), the chain and its effects (:mod:`lattice.chain`),
initial states (:mod:`lattice.state`), integrators (:mod:`lattice.integrators`) and
:func:`simulate` (:mod:`lattice.simulate`).  This package never imports
``continuum`` or ``compare``.
"""

from .chain import BOUNDARIES, Chain
from .errors import IncompleteRunError, LatticeError, NonFiniteError
from .integrators import (
    DOP853,
    INTEGRATORS,
    Auto,
    BlanesMoan4,
    Integrator,
    Verlet,
    Yoshida4,
    Yoshida6,
    get_integrator,
)
from .laws import FPUT, LAWS, ForceLaw, Hertz, Linear, Toda
from .simulate import LatticeRun, RunStats, resolve_step, simulate, stability_bound
from .state import State

__all__ = [
    "BOUNDARIES", "DOP853", "FPUT", "INTEGRATORS", "LAWS", "Auto", "BlanesMoan4", "Chain",
    "ForceLaw", "Hertz", "IncompleteRunError", "Integrator", "LatticeError", "LatticeRun",
    "Linear", "NonFiniteError", "RunStats", "State", "Toda", "Verlet", "Yoshida4",
    "Yoshida6", "get_integrator", "resolve_step", "simulate", "stability_bound",
]
