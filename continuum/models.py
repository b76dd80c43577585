r"""The continuum models, apart from the numerical methods that solve them.

A *model* is an equation of the chain's long waves; a *method* (a :class:`Solver`
subclass in :data:`continuum.SOLVERS`) is one way of solving it, and names its model by
the class attribute ``model``. The split is PyClaw's (a Riemann solver says what is
solved, a solver how): the planner asks a method for its capabilities, and asks a model
what a method's output means (its unknowns) and which theory predicts its Riemann
problem (a name in :data:`continuum.whitham.PREDICTIONS`).

- ``burgers``: :math:`Y_T + f(Y)_X = 0` with :math:`f' = \pm\sqrt{F'(\delta_0 + Y)}`
  (one-way); its Riemann problem: a Rankine-Hugoniot shock or a fan.
- ``p_system``: :math:`Y_T = W_X,\ W_T = F(\delta_0 + Y)_X` (strain ``Y``, velocity
  ``W``); a Lax shock or a fan.
- ``long_wave``: the p-system with the dispersive stress
  :math:`F + \epsilon^2 F_{XX} / 12` (regularized); a dispersive shock, its edges by
  DSW fitting.

Adding a model: one :class:`Model` in :data:`MODELS`, and its methods name it.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["MODELS", "Model", "methods_of"]


@dataclass(frozen=True, kw_only=True)
class Model:
    """A continuum model of the chain.

    Attributes
    ----------
    name : str
        Registry name, the value of its methods' ``model`` attribute.
    equation : str
        The equation in words and symbols (for tables and reports).
    unknowns : tuple of str
        The fields a method's output holds (``ContinuumField.strain``, and ``velocity``
        for two-field models).
    dispersive : bool
        Whether the model keeps the lattice's dispersion (a dispersive shock instead of a
        discontinuity).
    theory : str
        The prediction of its own Riemann problem, a key of
        :data:`continuum.whitham.PREDICTIONS`.
    simple_wave_exact : bool
        Whether, before breaking, its solution from simple-wave data (a pulse moving one
        way, its methods' default initial velocity) is the Burgers model's, so that the
        exact Burgers methods are its exact references up to ``T_s``. True of the
        p-system: a simple wave keeps the Riemann invariant ``W = -(f(Y) - f(0))``, and
        then ``Y_T + f(Y)_X = 0`` holds exactly (:mod:`continuum.psystem`); past the
        shock its Lax shock differs from the Burgers one (a reflected wave, another
        speed). False of a dispersive model, whose solution differs at ``O(eps^2)``.
    """

    name: str
    equation: str
    unknowns: tuple[str, ...]
    dispersive: bool
    theory: str
    simple_wave_exact: bool = False

    def methods(self) -> tuple[str, ...]:
        """The registered methods solving this model, in registry order."""
        return methods_of(self.name)

    def exact_methods(self) -> tuple[str, ...]:
        """Its methods whose class declares them exact."""
        from .solve import SOLVERS

        return tuple(m for m in self.methods() if SOLVERS[m].exact)


#: Model name -> :class:`Model`.
MODELS: dict[str, Model] = {m.name: m for m in (
    Model(name="burgers", equation="Y_T + f(Y)_X = 0, the one-way quasi-continuum",
          unknowns=("strain",), dispersive=False, theory="burgers_shock",
          simple_wave_exact=True),
    Model(name="p_system", equation="Y_T = W_X, W_T = F(d0 + Y)_X",
          unknowns=("strain", "velocity"), dispersive=False, theory="psystem_shock",
          simple_wave_exact=True),
    Model(name="long_wave",
          equation="the p-system with the stress F + eps^2 F_XX / 12 (regularized)",
          unknowns=("strain", "velocity"), dispersive=True, theory="fit_longwave"),
)}


def methods_of(model: str) -> tuple[str, ...]:
    """Names of the registered methods whose ``model`` is ``model``."""
    from .solve import SOLVERS  # the registry imports the methods, which import nothing here

    if model not in MODELS:
        raise ValueError(f"`model` must be one of {tuple(MODELS)}, got {model!r}")
    return tuple(name for name, cls in SOLVERS.items() if cls.model == model)
