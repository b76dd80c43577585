r"""Initial states of a chain: displacements, velocities and the boundary data.

The constructors cover the paper's initialisation from a strain profile
(:meth:`State.from_strain`, moving as a simple wave: :meth:`State.simple_wave`), explicit
displacements (:meth:`State.from_displacement`), an impact (:meth:`State.striker`), a
piston (:meth:`State.piston`) and Riemann data, a strain step whose part behind moves
with a piston (:meth:`State.riemann`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import _validate as check
from .chain import Chain
from .laws import Hertz

__all__ = ["State"]

#: Gauss-Legendre nodes of the simple-wave integral of a law without a closed form.
_QUAD_NODES = 64


def _simple_wave_velocity(law, lo: float, hi: float) -> float:
    """``int_lo^hi sqrt(F'(s)) ds``: closed form for Hertz (its stiffness may be singular
    at zero compression), Gauss-Legendre on ``_QUAD_NODES`` nodes for smooth laws."""
    if isinstance(law, Hertz):
        q = (law.p + 1.0) / 2.0
        return 2.0 * np.sqrt(law.p) / (law.p + 1.0) * (
            max(law.delta0 + hi, 0.0) ** q - max(law.delta0 + lo, 0.0) ** q)
    x, w = np.polynomial.legendre.leggauss(_QUAD_NODES)
    s = 0.5 * (hi - lo) * x + 0.5 * (hi + lo)
    return float(0.5 * (hi - lo) * np.sum(w * np.sqrt(law.stiffness(s))))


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

    @classmethod
    def riemann(cls, chain: Chain, left: float, right: float, at: int, velocity=None):
        r"""A strain step: ``left`` on the contacts ``k < at``, ``right`` on the others.

        The beads ahead (``n >= at``) are at rest; those behind move at ``velocity``, and
        so does the left wall (a piston), so that the part behind stays uniform.  The
        default ``velocity`` is :math:`V = \int_{right}^{left} \sqrt{F'(s)}\,ds`, the
        right-going simple wave's Riemann invariant: the long-wave limit then carries a
        single right-going wave (a dispersive shock or a fan), nothing to the left.
        ``V < 0`` for a step down (the piston pulls out).

        Parameters
        ----------
        chain : Chain
            A chain with the fixed boundary.
        left, right : float
            Strains behind and ahead, finite, each at least ``-delta0`` for a Hertz law.
        at : int
            First contact of the part ahead, ``1 <= at < n_contacts``.
        velocity : float, optional
            Velocity of the part behind; default the simple wave's ``V``.
        """
        if chain.boundary != "fixed":
            raise ValueError(
                f"`boundary` = {chain.boundary!r} cannot carry Riemann data (its part "
                "behind moves with the left wall); allowed: 'fixed'"
            )
        left, right = check.finite("left", left), check.finite("right", right)
        at = check.integer("at", at, 1, chain.n_contacts - 1)
        law = chain.law
        floor = -law.delta0 if isinstance(law, Hertz) and law.contact_loss else -np.inf
        for name, y in (("left", left), ("right", right)):
            if y < floor:
                raise ValueError(f"`{name}` = {y!r} is below zero compression; allowed: "
                                 f"{name} >= -delta0 = {floor!r}")
        if velocity is None:
            velocity = _simple_wave_velocity(law, right, left)
        velocity = check.finite("velocity", velocity)
        y = np.where(np.arange(chain.n_contacts) < at, left, right)
        u = -np.cumsum(y)[:chain.sites]
        v = np.where(np.arange(chain.sites) < at, velocity, 0.0)
        return cls(u=u, v=v, walls=(0.0, float(-y.sum())), piston_velocity=velocity,
                   kind="riemann")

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
