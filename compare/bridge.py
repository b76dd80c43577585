r"""The bridge between the continuum and the chain: one scene, two set-ups.

Coordinates: :math:`X = \varepsilon n`, :math:`T = \varepsilon t`.  The lattice starts
from the continuum profile, :math:`y_n(0) = Y_0(\varepsilon n)`, moving in the scene's
direction:

.. math::

    \dot y_n(0) = -d\,\varepsilon\,\phi(Y_0)\,Y_0'(\varepsilon n),
    \qquad \phi(Y) = \sqrt{p}\,(\delta_0 + Y)^{(p-1)/2},\ d = \pm 1 .

Only plain numbers cross between the packages (the dependency rule of docs/design.md).
"""

from __future__ import annotations

import numpy as np

from .plan import Plan
from .scene import Scene, SceneError

__all__ = ["continuum_setup", "initial_profile", "lattice_setup"]


def lattice_setup(scene: Scene, plan: Plan):
    """The chain and its initial state for ``scene`` (``plan`` fixes sites and centre)."""
    from lattice import Chain, Hertz, State

    fx = scene.effects
    masses = None
    if fx["masses"] is not None:
        pattern = np.array(fx["masses"])
        masses = np.resize(pattern, plan.sites)
    chain = Chain(law=Hertz(p=scene.p, delta0=scene.delta0, contact_loss=fx["contact_loss"]),
                  sites=plan.sites, boundary=scene.chain["boundary"], masses=masses,
                  damping=fx["damping"])
    if fx["striker"] is not None:
        return chain, State.striker(chain, fx["striker"]["velocity"], fx["striker"]["bead"])
    if fx["piston"] is not None:
        return chain, State.piston(chain, fx["piston"]["velocity"])
    ini, eps = scene.initial, scene.eps
    if ini["profile"] == "step":
        # Riemann data: the part behind moves with the piston at the simple wave's V
        return chain, State.riemann(chain, ini["a"], ini["right"],
                                    at=_step_contact(plan.center, eps, chain.n_contacts))
    X = eps * chain.contacts.astype(float)
    profile = initial_profile(scene, plan.center)
    y0, dy0 = profile(X), profile.derivative(X)
    phi = np.sqrt(scene.p) * (scene.delta0 + y0) ** ((scene.p - 1) / 2)
    rate = -ini["direction"] * eps * phi * dy0
    state = State.from_strain(chain, y0, rate)
    if ini["profile"] == "front":
        # the compressed part moves at the simple wave's V = int_0^a phi, the chain ahead
        # is at rest, and the left wall moves with the part behind it: a piston at V
        speed = -float(state.v[-1])
        state = State(u=state.u, v=state.v + speed, walls=state.walls,
                      piston_velocity=speed, kind="front")
    return chain, state


def _step_contact(center: float, eps: float, n_contacts: int | None = None) -> int:
    """The first contact ahead of a step at ``X = center``: ``ceil(center / eps)``."""
    at = max(int(np.ceil(center / eps - 1e-9)), 1)
    return at if n_contacts is None else min(at, n_contacts - 2)


def initial_profile(scene: Scene, center: float = 0.0):
    """The continuum profile of ``scene``'s ``[initial]`` table, centred at ``center``:
    ``continuum.Sech`` (``profile = "sech"``), ``continuum.Front`` (``"front"``) or
    ``continuum.Step`` (``"step"``: ``a`` behind, ``right`` ahead, the jump half-way
    between the lattice's contacts on either side of ``center``)."""
    from continuum import Front, Sech, Step

    ini = scene.initial
    if ini["profile"] == "step":
        at = _step_contact(center, scene.eps)
        return Step(left=ini["a"], right=ini["right"], at=scene.eps * (at - 0.5))
    kind = {"sech": Sech, "front": Front}[ini["profile"]]
    return kind(a=ini["a"], b=ini["b"], center=center)


def continuum_setup(scene: Scene, plan: Plan, n_contacts: int, first_contact: int):
    """Flux, profile and grid covering the chain's contacts ``X = eps n``."""
    from continuum import Flux
    from continuum.fv import Grid

    if scene.effects["striker"] is not None or scene.effects["piston"] is not None:
        raise SceneError(f"{scene.source}: continuum methods start from the [initial] "
                         "profile; a striker or piston scene compares no continuum")
    ini, eps = scene.initial, scene.eps
    flux = Flux(p=scene.p, delta0=scene.delta0, direction=ini["direction"])
    profile = initial_profile(scene, plan.center)
    lo = eps * (first_contact - 0.5)
    hi = eps * (first_contact + n_contacts - 0.5)
    return flux, profile, lambda cells_per_site: Grid(
        x_min=lo, x_max=hi, cells=cells_per_site * n_contacts)
