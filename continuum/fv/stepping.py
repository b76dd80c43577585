"""Strong-stability-preserving Runge-Kutta time stepping, as coefficient tables.

Each method is a table of Shu-Osher weights ``w_k``; stage ``k`` is

.. math::

    u^{(k)} = w_k\\,u^n + (1 - w_k)\\big(u^{(k-1)} + \\Delta t\\,L(u^{(k-1)})\\big),
    \\qquad u^{(0)} = u^n,\\; u^{n+1} = u^{(s)},

a convex combination of forward-Euler steps, so every stage keeps the forward-Euler
TVD (and range) property at the same CFL number (SSP coefficient 1 for all three).
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["TIME_STEPPERS", "TimeStepper"]


@dataclass(frozen=True, kw_only=True)
class TimeStepper:
    """An explicit SSP Runge-Kutta method in Shu-Osher form.

    Attributes
    ----------
    name : str
        Registry name.
    order : int
        Classical order of accuracy.
    weights : tuple of float
        ``w_k`` of each stage, ``0 <= w_k < 1``; the first is 0 (a plain Euler step).
    """

    name: str
    order: int
    weights: tuple[float, ...]

    def __post_init__(self) -> None:
        if not self.weights or self.weights[0] != 0.0:
            raise ValueError(f"`weights` must start with 0.0, got {self.weights!r}")
        if not all(0.0 <= w < 1.0 for w in self.weights):
            raise ValueError(f"`weights` must satisfy 0 <= w < 1, got {self.weights!r}")

    @property
    def stages(self) -> int:
        """Number of right-hand-side evaluations per step."""
        return len(self.weights)


#: Name -> time stepper (forward Euler, Heun's SSP-RK2, Shu-Osher SSP-RK3).
TIME_STEPPERS: dict[str, TimeStepper] = {
    s.name: s
    for s in (
        TimeStepper(name="euler", order=1, weights=(0.0,)),
        TimeStepper(name="ssp_rk2", order=2, weights=(0.0, 0.5)),
        TimeStepper(name="ssp_rk3", order=3, weights=(0.0, 0.75, 1.0 / 3.0)),
    )
}
