r"""The problems a study refines: one continuum or lattice problem with its reference.

A *case* is a frozen description of one problem at one time and of the reference its
errors are measured against:

* continuum (:class:`ContinuumCase`): the quasi-continuum of a scene on a domain wide
  enough that the sech tails are below ``1e-12`` at both ends over the whole run; the
  reference is exact, the characteristic cell averages before the breaking time
  :math:`T_s` and the Lax-Oleinik entropy solution after, both through
  :func:`continuum.solve` on the *same* :class:`~continuum.fv.Grid`;
* lattice (:class:`LatticeCase`): the linear chain's Bessel solution
  :math:`y_{n_0+j}(t) = A J_{2j}(2t)` and the Toda soliton
  :math:`e^{y_n} - 1 = \sinh^2\kappa\,\operatorname{sech}^2(\kappa(n-n_0) - t\sinh\kappa)`
  are exact; the Hertzian chain of a scene has no closed form and is measured against
  ``dop853`` at ``rtol = 1e-12, atol = 1e-15`` (its own error ~1e-10 relative, far below
  the errors studied; fits ignore errors under :data:`REFERENCE_FLOOR`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

__all__ = ["EXACT_FLOOR", "REFERENCE_FLOOR", "ContinuumCase", "LatticeCase", "bessel_case",
           "continuum_cases", "exact_references", "lattice_case", "toda_case"]

#: Relative errors below this are at the level of a numerical reference's own error.
REFERENCE_FLOOR = 1e-9
#: The same for exact references (round-off of a relative error of O(1) data).
EXACT_FLOOR = 1e-13
#: Half-width kept around the pulse, in units of 1/b: sech tail exp(-25) ~ 1e-11 a.
TAIL_WIDTHS = 28.0


@dataclass(frozen=True, kw_only=True)
class ContinuumCase:
    """One continuum problem: ``Y_T + f(Y)_X = 0`` from ``profile`` on ``[x_min, x_max]``.

    Attributes
    ----------
    name : str
        Label of the case in records (e.g. ``"before"``, ``"after"``).
    flux : continuum.Flux
    profile : continuum.Profile
    x_min, x_max : float
        The domain; the number of cells is the study's resolution.
    time : float
        The continuum time ``T`` at which errors are measured.
    reference : str
        The exact solver giving the reference cell averages on the same grid: one of
        :func:`exact_references` (the continuum methods whose ``exact`` capability is
        set), the one valid before breaking up to ``T_s`` and the other after it.
    t_s : float
        The predicted breaking time (for labels).
    eps : float
        The scene's long-wave scale, the dispersive length a long-wave method takes
        (default 1).
    """

    name: str
    flux: object
    profile: object
    x_min: float
    x_max: float
    time: float
    reference: str
    t_s: float = math.nan
    eps: float = 1.0

    def __post_init__(self) -> None:
        allowed = tuple(exact_references().values())
        if self.reference not in allowed:
            raise ValueError(f"`reference` must be one of {allowed}, got {self.reference!r}")
        if not (math.isfinite(self.time) and self.time > 0):
            raise ValueError(f"`time` must be finite with 0 < time, got {self.time!r}")

    def grid(self, cells: int):
        from continuum.fv import Grid

        return Grid(x_min=self.x_min, x_max=self.x_max, cells=int(cells))


@dataclass(frozen=True, kw_only=True)
class LatticeCase:
    """One chain problem: ``chain`` from ``state`` to ``time``, against a reference.

    Attributes
    ----------
    name : str
        Label of the case (``"bessel"``, ``"toda"``, the scene's name).
    chain : lattice.Chain
    state : lattice.State
    time : float
        Lattice time at which the strain is compared.
    reference : str
        ``"bessel"``, ``"toda"`` (exact) or ``"dop853"`` (rtol 1e-12).
    exact : callable or None
        ``exact() -> ndarray, shape (n_contacts,)``, the exact strain at ``time``.
    """

    name: str
    chain: object
    state: object
    time: float
    reference: str
    exact: Callable[[], np.ndarray] | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.time) and self.time > 0):
            raise ValueError(f"`time` must be finite with 0 < time, got {self.time!r}")

    def reference_strain(self) -> np.ndarray:
        """The reference strain at ``time``, shape (n_contacts,)."""
        if self.exact is not None:
            return np.asarray(self.exact(), dtype=float)
        from lattice import DOP853, simulate

        run = simulate(self.chain, self.state, [self.time],
                       integrator=DOP853(rtol=1e-12, atol=1e-15))
        return run.strain[-1]

    def stability_bound(self, integrator: str) -> float:
        from lattice import stability_bound

        return stability_bound(self.chain, self.state, integrator)


def exact_references() -> dict[str, str]:
    """The exact references of the scalar model, read from the solvers' capabilities.

    ``{"before": name, "after": name}``: among the continuum methods of the Burgers
    model whose ``exact`` class attribute is set, the one valid only before breaking
    (``before_breaking``) and the one valid at every time, as the planner and the
    runner read the same attributes (no method is named here).
    """
    from continuum.models import MODELS
    from continuum.solve import SOLVERS

    exact = [SOLVERS[m] for m in MODELS["burgers"].exact_methods()]
    before = [cls.name for cls in exact if cls.before_breaking]
    after = [cls.name for cls in exact if not cls.before_breaking]
    if len(before) != 1 or len(after) != 1:  # a second exact method must say which it is
        raise RuntimeError(f"the exact Burgers methods {[c.name for c in exact]} give no "
                           "single reference before and after breaking")
    return {"before": before[0], "after": after[0]}


def _scene_numbers(scene):
    ini = scene.initial
    if scene.effects["striker"] is not None or scene.effects["piston"] is not None:
        raise ValueError(f"`scene` {scene.name!r} starts from a striker or piston; a study "
                         "needs an [initial] sech profile")
    return scene.p, scene.delta0, ini["a"], ini["b"], ini["direction"]


def continuum_cases(scene, times=None) -> list[ContinuumCase]:
    """The continuum cases of a scene: ``T = T_s/2`` (exact: characteristics) and
    ``T = 2 T_s`` (exact: Lax-Oleinik) unless ``times`` (continuum units) are given."""
    from continuum import Flux, Sech, shock_time

    p, d0, a, b, direction = _scene_numbers(scene)
    flux = Flux(p=p, delta0=d0, direction=direction)
    profile = Sech(a=a, b=b, center=0.0)
    eps = float(scene.eps)
    t_s = shock_time(flux, profile).time
    if times is None:
        if not math.isfinite(t_s):
            raise ValueError(f"`scene` {scene.name!r} has no finite breaking time; give "
                             "`times`")
        pairs = [("before", 0.5 * t_s), ("after", 2.0 * t_s)]
    else:
        pairs = [(f"T={float(t):.4g}", float(t)) for t in np.atleast_1d(times)]
    with np.errstate(divide="ignore"):
        speeds = flux.phi(np.array([0.0, a]))
    vmax = float(np.max(speeds[np.isfinite(speeds)]))
    refs = exact_references()
    out = []
    for name, t in pairs:
        width = TAIL_WIDTHS / b
        travel = 1.1 * vmax * t
        lo, hi = (-width, width + travel) if direction > 0 else (-width - travel, width)
        ref = refs["before"] if t <= t_s else refs["after"]
        out.append(ContinuumCase(name=name, flux=flux, profile=profile, x_min=lo, x_max=hi,
                                 time=t, reference=ref, t_s=t_s, eps=eps))
    return out


def lattice_case(scene, time=None) -> LatticeCase:
    """The scene's chain from its sech pulse to ``time`` (default: the predicted shock
    time ``t_s = T_s / eps``, lattice units), against dop853 at rtol 1e-12."""
    from continuum import Flux, Sech, shock_time

    from ..plan import plan

    pl = plan(scene)
    chain, state = pl.chain, pl.state
    if time is None:
        p, d0, a, b, direction = _scene_numbers(scene)
        t_s = shock_time(Flux(p=p, delta0=d0, direction=direction), Sech(a=a, b=b)).time
        if not math.isfinite(t_s):
            raise ValueError(f"`scene` {scene.name!r} has no finite shock time; give `time`")
        time = t_s / scene.eps
    return LatticeCase(name=scene.name, chain=chain, state=state, time=float(time),
                       reference="dop853")


def bessel_case(amplitude: float = 1e-3, time: float = 20.0) -> LatticeCase:
    """The linear chain from a strain delta at contact 60 of 121:
    ``y_{60+j}(t) = A J_{2j}(2t)`` (walls unreached for ``t <= 20``)."""
    from scipy.special import jv

    from lattice import Chain, Linear, State

    chain = Chain(law=Linear(k=1.0), sites=121, boundary="fixed")
    y = np.zeros(chain.n_contacts)
    y[60] = amplitude
    return LatticeCase(name="bessel", chain=chain, state=State.from_strain(chain, y),
                       time=time, reference="bessel",
                       exact=lambda: amplitude * jv(2 * (chain.contacts - 60), 2 * time))


def toda_soliton(n, t, kappa: float, n0: float):
    """Strain and strain rate of the exact Toda (a = b = 1) one-soliton."""
    s = math.sinh(kappa)
    theta = kappa * (np.asarray(n, dtype=float) - n0) - t * s
    sech2 = 1.0 / np.cosh(theta) ** 2
    return np.log1p(s**2 * sech2), 2 * s**3 * sech2 * np.tanh(theta) / (1 + s**2 * sech2)


def toda_case(kappa: float = 1.0, time: float = 20.0) -> LatticeCase:
    """The Toda (a = b = 1) one-soliton on 120 beads from ``n0 = 30`` to ``time``."""
    from lattice import Chain, State, Toda

    chain = Chain(law=Toda(a=1.0, b=1.0), sites=120, boundary="fixed")
    y0, rate = toda_soliton(chain.contacts, 0.0, kappa, 30.0)
    return LatticeCase(name="toda", chain=chain, state=State.from_strain(chain, y0, rate),
                       time=time, reference="toda",
                       exact=lambda: toda_soliton(chain.contacts, time, kappa, 30.0)[0])
