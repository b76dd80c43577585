r"""Initial states of a chain: displacements, velocities and the boundary data.

The constructors cover the paper's initialisation from a strain profile
(:meth:`State.from_strain`, moving as a simple wave: :meth:`State.simple_wave`), explicit
displacements (:meth:`State.from_displacement`),
an impact (:meth:`State.striker`) and a piston (:meth:`State.piston`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _validate as check
from .chain import Chain

__all__ = ["State"]


@dataclass(frozen=True, kw_only=True, eq=False)
class State:
    """Displacements and velocities of every bead at ``t = 0``, plus boundary data.

    Attributes
    ----------
    u, v : ndarray, shape (sites,)
        Displacements and velocities.
    walls : (float, float)
        Initial wall displacements ``(u_{-1}, u_N)``; fixed boundary only.
    piston_velocity : float
        Velocity of the left wall (``> 0`` pushes into the chain); fixed boundary only.
    winding : float
        ``W = sum_k y_k`` of a periodic chain (its total compression; constant).
    kind : str
        How the state was made (recorded in ``LatticeRun.meta``).
    """

    u: np.ndarray = field(repr=False)
    v: np.ndarray = field(repr=False)
    walls: tuple[float, float] = (0.0, 0.0)
    piston_velocity: float = 0.0
    winding: float = 0.0
    kind: str = "displacement"

    # -- constructors ------------------------------------------------------------
    @classmethod
    def from_displacement(cls, chain: Chain, u, v, *, walls=(0.0, 0.0), winding=0.0):
        """A state from bead displacements and velocities, each shape (sites,)."""
        n = chain.sites
        if isinstance(walls, str | bytes) or not hasattr(walls, "__len__") or len(walls) != 2:
            raise TypeError(f"`walls` must be a pair (left, right) of wall positions, got "
                            f"{check.show(walls)}")
        walls = (check.finite("walls[0]", walls[0]), check.finite("walls[1]", walls[1]))
        return cls(
            u=check.array("u", u, (n,)),
            v=check.array("v", v, (n,)),
            walls=walls,
            winding=check.finite("winding", winding),
        )

    @classmethod
    def from_strain(cls, chain: Chain, strain, strain_rate=None):
        r"""The paper's initialisation: a strain profile and its time derivative.

        Parameters
        ----------
        strain, strain_rate : array_like, shape (n_contacts,)
            :math:`y_k(0)` and :math:`\dot y_k(0)` on ``chain.contacts``.  For a
            right-moving pulse :math:`\dot y = -\varepsilon\,\phi(Y_0) Y_0'`.

        Notes
        -----
        Displacements are summed from the left end, which is at rest:
        :math:`u_n = u_{-1} - \sum_{k \le n} y_k`.  The strain rate of the one contact
        that closes the chain (the right wall, or contact 0 of a periodic chain) is
        implied by the others; for a pulse whose tails are at rest it is zero.
        A fixed chain's right wall is placed where the strain puts it.
        """
        m = chain.n_contacts
        y = check.array("strain", strain, (m,))
        ydot = (np.zeros(m) if strain_rate is None
                else check.array("strain_rate", strain_rate, (m,)))
        n = chain.sites
        if chain.boundary == "fixed":
            u, v = -np.cumsum(y)[:n], -np.cumsum(ydot)[:n]
            return cls(u=u, v=v, walls=(0.0, float(-y.sum())), kind="strain")
        if chain.boundary == "free":
            u = np.concatenate([[0.0], -np.cumsum(y)])
            v = np.concatenate([[0.0], -np.cumsum(ydot)])
            return cls(u=u, v=v, kind="strain")
        u = np.concatenate([[0.0], -np.cumsum(y[1:])])
        v = np.concatenate([[0.0], -np.cumsum(ydot[1:])])
        return cls(u=u, v=v, winding=float(y.sum()), kind="strain")

    @classmethod
    def simple_wave(cls, chain: Chain, strain, slope, *, eps: float = 1.0, direction: int = 1):
        r"""A strain profile moving as the simple wave of the long-wave limit.

        .. math::

            \dot y_k(0) = -d\,\varepsilon\,\phi(y_k)\,Y_0'(\varepsilon k),
            \qquad \phi(y) = \sqrt{F'(y)},

        with :math:`F'` the chain law's stiffness (for the Hertzian law
        :math:`\phi = \sqrt{p}\,(\delta_0 + y)^{(p-1)/2}`, the continuum's characteristic
        speed), so that the pulse leaves in the direction ``d`` without a counter-moving
        part. The one home of this initial velocity.

        Parameters
        ----------
        chain : Chain
        strain, slope : array_like, shape (n_contacts,)
            :math:`y_k(0) = Y_0(\varepsilon k)` and the profile's derivative
            :math:`Y_0'(\varepsilon k)` on ``chain.contacts``.
        eps : float
            ``> 0``: the continuum length of one contact, ``X = eps k``.
        direction : {1, -1}
            Right- or left-moving.
        """
        m = chain.n_contacts
        y = check.array("strain", strain, (m,))
        dy = check.array("slope", slope, (m,))
        eps = check.positive("eps", eps)
        if direction not in (1, -1) or isinstance(direction, bool):
            raise ValueError(f"`direction` must be 1 or -1, got {check.show(direction)}")
        with np.errstate(invalid="ignore"):
            phi = np.sqrt(np.asarray(chain.law.stiffness(y), dtype=float))
        state = cls.from_strain(chain, y, -direction * eps * phi * dy)
        return cls(u=state.u, v=state.v, walls=state.walls, winding=state.winding,
                   kind="simple_wave")

    @classmethod
    def striker(cls, chain: Chain, velocity: float, bead: int = 0):
        """The chain at rest in equilibrium, one bead given ``velocity`` (an impact)."""
        velocity = check.finite("velocity", velocity)
        bead = check.integer("bead", bead, 0, chain.sites)
        v = np.zeros(chain.sites)
        v[bead] = velocity
        return cls(u=np.zeros(chain.sites), v=v, kind="striker")

    @classmethod
    def piston(cls, chain: Chain, velocity: float):
        """The chain at rest, its left wall pushed in at constant ``velocity`` > 0."""
        if chain.boundary != "fixed":
            raise ValueError(
                f"`boundary` = {chain.boundary!r} cannot carry a piston; allowed: 'fixed'"
            )
        velocity = check.positive("velocity", velocity)
        z = np.zeros(chain.sites)
        return cls(u=z, v=z.copy(), piston_velocity=velocity, kind="piston")

    # -- derived ---------------------------------------------------------------
    def strain(self, chain: Chain) -> np.ndarray:
        """Contact strains of this state, shape (n_contacts,)."""
        return chain.strain(self.u, self.walls, self.winding)

    def check_against(self, chain: Chain) -> None:
        """Raise if this state does not fit ``chain``."""
        if self.u.shape != (chain.sites,) or self.v.shape != (chain.sites,):
            raise ValueError(
                f"`state` has {self.u.shape[0]} beads; the chain has `sites` = {chain.sites}"
            )
        if self.piston_velocity and chain.boundary != "fixed":
            raise ValueError(
                f"`boundary` = {chain.boundary!r} cannot carry a piston; allowed: 'fixed'"
            )
