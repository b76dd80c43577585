r"""The bridge between the continuum and the chain: one scene, two set-ups.

Coordinates: :math:`X = \varepsilon n`, :math:`T = \varepsilon t`.  The lattice starts
from the continuum profile, :math:`y_n(0) = Y_0(\varepsilon n)`, moving in the scene's
direction as the simple wave (:meth:`lattice.State.simple_wave`):

.. math::

    \dot y_n(0) = -d\,\varepsilon\,\phi(Y_0)\,Y_0'(\varepsilon n),
    \qquad \phi(Y) = \sqrt{F'(Y)} = \sqrt{p}\,(\delta_0 + Y)^{(p-1)/2},\ d = \pm 1 .

Only plain numbers cross between the packages (the dependency rule, docs/design.md).
The planner (:func:`compare.plan.plan`) is the only caller: it reads the scene and
passes what it resolved (sites, centre); this module imports nothing of ``compare``
but the scene's error type, so the direction is one-way, plan -> bridge.
"""

from __future__ import annotations

import numpy as np

from .scene import Scene

__all__ = ["build_chain", "continuum_flux", "contact_grid", "initial_profile",
           "initial_state", "step_contact"]


def build_chain(scene: Scene, sites: int):
    """The chain of ``scene`` with ``sites`` beads (law, boundary, masses, damping)."""
    from lattice import Chain, Hertz

    fx = scene.effects
    masses = None
    if fx["masses"] is not None:
        masses = np.resize(np.array(fx["masses"]), sites)
    return Chain(law=Hertz(p=scene.p, delta0=scene.delta0, contact_loss=fx["contact_loss"]),
                 sites=sites, boundary=scene.chain["boundary"], masses=masses,
                 damping=fx["damping"])


def initial_state(scene: Scene, chain, center: float):
    """The chain's state at ``t = 0``: the striker, the piston, or the ``[initial]``
    profile centred at ``center`` moving as the simple wave."""
    from lattice import State

    fx = scene.effects
    if fx["striker"] is not None:
        return State.striker(chain, fx["striker"]["velocity"], fx["striker"]["bead"])
    if fx["piston"] is not None:
        return State.piston(chain, fx["piston"]["velocity"])
    ini, eps = scene.initial, scene.eps
    if ini["profile"] == "step":
        # Riemann data: the part behind moves with the piston at the simple wave's V
        return State.riemann(chain, ini["a"], ini["right"],
                             at=step_contact(center, eps, chain.n_contacts))
    X = eps * chain.contacts.astype(float)
    profile = initial_profile(scene, center)
    state = State.simple_wave(chain, profile(X), profile.derivative(X), eps=eps,
                              direction=ini["direction"])
    if ini["profile"] == "front":
        # the compressed part moves at the simple wave's V = int_0^a phi, the chain ahead
        # is at rest, and the left wall moves with the part behind it: a piston at V
        speed = -float(state.v[-1])
        state = State(u=state.u, v=state.v + speed, walls=state.walls,
                      piston_velocity=speed, kind="front")
    return state


def step_contact(center: float, eps: float, n_contacts: int | None = None) -> int:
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
        at = step_contact(center, scene.eps)
        return Step(left=ini["a"], right=ini["right"], at=scene.eps * (at - 0.5))
    kind = {"sech": Sech, "front": Front}[ini["profile"]]
    return kind(a=ini["a"], b=ini["b"], center=center)


def continuum_flux(scene: Scene):
    """The signed flux of ``scene`` (p, delta0, direction)."""
    from continuum import Flux

    return Flux(p=scene.p, delta0=scene.delta0, direction=scene.initial["direction"])


def contact_grid(contacts: np.ndarray, eps: float, cells_per_site: int,
                 max_memory: float | None = None):
    """Cells covering the contacts ``X = eps n``, ``cells_per_site`` per contact (with
    1 the cell centres sit on the contacts); ``max_memory``: the grid's memory cap (the
    scene's budget; default the continuum's, 4 GiB), which its solves take too."""
    from continuum.fv import Grid

    first, n = int(contacts[0]), int(contacts.size)
    cap = {} if max_memory is None else {"max_memory": max_memory}
    return Grid(x_min=eps * (first - 0.5), x_max=eps * (first + n - 0.5),
                cells=cells_per_site * n, **cap)
