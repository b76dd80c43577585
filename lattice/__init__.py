"""hertzshock.lattice: the discrete generalized-Hertzian chain.

.. math::

    \\ddot u_n = [\\delta_0 + u_{n-1} - u_n]_+^p - [\\delta_0 + u_n - u_{n+1}]_+^p

Force laws (:mod:`lattice.laws`), the chain and its effects (:mod:`lattice.chain`),
initial states (:mod:`lattice.state`), integrators (:mod:`lattice.integrators`) and
:func:`simulate` (:mod:`lattice.simulate`).  This package never imports
``continuum`` or ``compare``.
"""

from __future__ import annotations

import importlib
import sys
import types

#: Public name -> the module that defines it, loaded on first use: the laws, the chain,
#: states, integrators and the step (:mod:`lattice.stability`) need only numpy, and the
#: compiled kernels load with :func:`simulate`.
_API = {
    "BOUNDARIES": "chain", "Chain": "chain",
    "IncompleteRunError": "errors", "LatticeError": "errors", "NonFiniteError": "errors",
    "TooLargeError": "errors",
    "DOP853": "integrators", "INTEGRATORS": "integrators", "Auto": "integrators",
    "BlanesMoan4": "integrators", "Integrator": "integrators", "Verlet": "integrators",
    "Yoshida4": "integrators", "Yoshida6": "integrators", "get_integrator": "integrators",
    "FPUT": "laws", "LAWS": "laws", "ForceLaw": "laws", "Hertz": "laws", "Linear": "laws",
    "Toda": "laws",
    "LatticeRun": "simulate", "RunStats": "simulate", "simulate": "simulate",
    "resolve_step": "stability", "stability_bound": "stability",
    "State": "state",
}

__all__ = [
    "BOUNDARIES", "DOP853", "FPUT", "INTEGRATORS", "LAWS", "Auto", "BlanesMoan4", "Chain",
    "ForceLaw", "Hertz", "IncompleteRunError", "Integrator", "LatticeError", "LatticeRun",
    "Linear", "NonFiniteError", "RunStats", "State", "Toda", "TooLargeError", "Verlet",
    "Yoshida4",
    "Yoshida6", "get_integrator", "resolve_step", "simulate", "stability_bound",
]


class _Package(types.ModuleType):
    """This package's module type: ``lattice.simulate`` stays the function. The import
    system sets a package's attribute to each submodule it loads; for ``simulate`` (a
    module and its function) that binding is skipped (the module stays in
    ``sys.modules``: ``from lattice.simulate import LatticeRun`` works as ever)."""

    def __setattr__(self, name, value):
        if name == "simulate" and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package


def __getattr__(name: str):
    if name not in _API:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f".{_API[name]}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
