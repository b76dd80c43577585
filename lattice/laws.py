r"""Contact force laws of the chain.

A law is a frozen dataclass giving the compressive contact force as a function of the
strain :math:`y = u_{n-1} - u_n` measured from the precompressed equilibrium
(positive = compression), its potential and its stiffness.  The physics is a pure
function, separate from the integrator; kernels receive it as ``(code, params)``
plain numbers (:attr:`ForceLaw.kernel`).

.. math::

    \text{Hertz:}\quad F(y) = [\delta_0 + y]_+^p, \qquad
    W(y) = \int_0^y \bigl(F(s) - F(0)\bigr)\,ds .

The potential is shifted so that :math:`W(0) = W'(0) = 0`; the energy
:math:`H = \sum v_n^2/2 + \sum W(y_n)` is then the energy of the motion about the
precompressed equilibrium.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import _validate as check

__all__ = ["FPUT", "ForceLaw", "Hertz", "Linear", "Toda", "LAWS"]

# Kernel codes: the compiled force kernels switch on these (see lattice/_kernels.py).
HERTZ_CLIPPED, HERTZ_BONDED, LINEAR, FPUT_CODE, TODA = 0, 1, 2, 3, 4
#: Hertz potential: below |y/d0| = _SERIES_Z the binomial series replaces the cancelling
#: closed form (see ``Hertz.potential``); 0.25^28 < 2e-17.
_SERIES_Z, _SERIES_TERMS = 0.25, 30


@dataclass(frozen=True, kw_only=True)
class ForceLaw:
    """Base of the force laws.

    A new law implements, numbered:

    1. ``force(y)``: the compressive force, vectorized over ``y``;
    2. ``potential(y)``: :math:`\\int_0^y (F(s) - F(0)) ds`;
    3. ``stiffness(y)``: :math:`F'(y)`;
    4. ``kernel``: ``(code, params)`` for the compiled kernels, where ``code`` is one
       of the module's kernel codes and ``params`` a tuple of three floats.
    """

    name = "law"
    #: Capability: whether a contact of this law can open (no force in tension, a kink
    #: of the force at zero compression).  Read by ``auto``: a splitting method keeps
    #: its order only where the force is smooth enough across an opening.
    contact_loss = False

    @property
    def opening_regularity(self) -> float:
        """Continuous derivatives of the force across an opening contact (``inf`` for a
        law whose contacts never open): ``auto``'s smoothness capability."""
        return math.inf

    @property
    def static_force(self) -> float:
        """F(0): the load the walls carry in the precompressed equilibrium."""
        return float(self.force(np.zeros(1))[0])

    def max_stiffness(self, y: np.ndarray) -> float:
        """Largest finite stiffness over the strains ``y`` (inf where it is unbounded)."""
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            k = self.stiffness(np.asarray(y, dtype=float))
        k = np.where(np.isnan(k), 0.0, k)
        return float(np.max(k)) if k.size else 0.0

    @property
    def smooth(self) -> bool:
        """True when the force is infinitely differentiable on the strains met."""
        return True


@dataclass(frozen=True, kw_only=True)
class Hertz(ForceLaw):
    r"""The generalized Hertzian contact :math:`F(y) = [\delta_0 + y]_+^p`.

    Parameters
    ----------
    p : float
        Nonlinearity exponent, ``p > 0`` (3/2 for spheres; ``p < 1`` strain-softening).
    delta0 : float
        Precompression, ``delta0 >= 0`` (0 is the sonic vacuum).
    contact_loss : bool
        Apply the clip :math:`[\cdot]_+` (beads separate, no force in tension).  The
        bonded variant (``False``) is defined for integer ``p`` only.
    """

    p: float = 1.5
    delta0: float = 0.0
    contact_loss: bool = True
    name = "hertz"

    def __post_init__(self):
        object.__setattr__(self, "p", check.positive("p", self.p))
        object.__setattr__(self, "delta0", check.nonnegative("delta0", self.delta0))
        object.__setattr__(self, "contact_loss", check.boolean("contact_loss",
                                                               self.contact_loss))
        if not self.contact_loss and self.p != round(self.p):
            raise ValueError(
                f"`p` = {self.p!r} with `contact_loss` = False: the bonded law "
                "(d0 + y)^p is real for integer p only; allowed: integer p, or contact_loss=True"
            )

    def _base(self, y):
        x = self.delta0 + np.asarray(y, dtype=float)
        return np.maximum(x, 0.0) if self.contact_loss else x

    def force(self, y):
        return np.power(self._base(y), self.p)

    def potential(self, y):
        y = np.asarray(y, dtype=float)
        d0, p = self.delta0, self.p
        w = (np.power(self._base(y), p + 1) - d0 ** (p + 1)) / (p + 1) - d0**p * y
        if d0 == 0:
            return w
        # |y| << d0: the three terms above are ~d0^(p+1) while W ~ d0^(p-1) y^2, so they
        # cancel to round-off (every digit lost at y/d0 = 1e-8).  There the binomial
        # series d0^q/q sum_{k>=2} C(q, k) z^k, q = p + 1, z = y/d0, is exact to
        # round-off: |z| < 1/4 and 30 terms leave a relative remainder below 2e-17.
        z = y / d0
        small = np.abs(z) < _SERIES_Z
        if np.any(small):
            zs = z[small]
            q, coef, term, total = p + 1.0, 1.0, np.ones_like(zs), np.zeros_like(zs)
            for k in range(1, _SERIES_TERMS + 2):
                coef *= (q - k + 1) / k
                term = term * zs
                if k >= 2:
                    total += coef * term
            w = np.array(w, dtype=float)
            w[small] = d0**q / q * total
        return w

    def stiffness(self, y):
        x = self._base(y)
        with np.errstate(divide="ignore"):
            k = self.p * np.power(x, self.p - 1)
        if self.contact_loss:
            k = np.where(x > 0, k, 0.0)
        return k

    @property
    def opening_regularity(self) -> float:
        """``[x]_+^p`` is ``ceil(p) - 1`` times continuously differentiable at ``x = 0``
        (``p = 1.5``: the force and its slope, the curvature unbounded; ``p = 2``: a jump
        of the curvature); ``inf`` for the bonded law."""
        return float(math.ceil(self.p) - 1) if self.contact_loss else math.inf

    @property
    def smooth(self) -> bool:
        # p < 1: the stiffness is unbounded at zero compression; clipped contacts
        # that open and close make the force non-smooth for any non-integer p.
        return not self.contact_loss or (self.delta0 > 0 and self.p >= 1)

    @property
    def kernel(self):
        code = HERTZ_CLIPPED if self.contact_loss else HERTZ_BONDED
        return code, (self.p, self.delta0, 0.0)


@dataclass(frozen=True, kw_only=True)
class Linear(ForceLaw):
    r"""A linear spring :math:`F(y) = k(\delta_0 + y)`, never losing contact."""

    k: float = 1.0
    delta0: float = 0.0
    name = "linear"

    def __post_init__(self):
        object.__setattr__(self, "k", check.positive("k", self.k))
        object.__setattr__(self, "delta0", check.nonnegative("delta0", self.delta0))

    def force(self, y):
        return self.k * (self.delta0 + np.asarray(y, dtype=float))

    def potential(self, y):
        return 0.5 * self.k * np.asarray(y, dtype=float) ** 2

    def stiffness(self, y):
        return np.full(np.shape(y), self.k)

    @property
    def kernel(self):
        return LINEAR, (self.k, self.delta0, 0.0)


@dataclass(frozen=True, kw_only=True)
class FPUT(ForceLaw):
    r"""Fermi-Pasta-Ulam-Tsingou: :math:`F(y) = y + \alpha y^2 + \beta y^3`."""

    alpha: float = 0.0
    beta: float = 0.0
    name = "fput"

    def __post_init__(self):
        object.__setattr__(self, "alpha", check.finite("alpha", self.alpha))
        object.__setattr__(self, "beta", check.nonnegative("beta", self.beta))

    def force(self, y):
        y = np.asarray(y, dtype=float)
        return y + self.alpha * y**2 + self.beta * y**3

    def potential(self, y):
        y = np.asarray(y, dtype=float)
        return y**2 / 2 + self.alpha * y**3 / 3 + self.beta * y**4 / 4

    def stiffness(self, y):
        y = np.asarray(y, dtype=float)
        return 1 + 2 * self.alpha * y + 3 * self.beta * y**2

    @property
    def kernel(self):
        return FPUT_CODE, (self.alpha, self.beta, 0.0)


@dataclass(frozen=True, kw_only=True)
class Toda(ForceLaw):
    r"""The Toda lattice, :math:`F(y) = a\,(e^{b y} - 1)` (compression positive).

    With ``a = b = 1`` the one-soliton is exact:
    :math:`e^{y_n} - 1 = \sinh^2\kappa\,\operatorname{sech}^2(\kappa n - t\sinh\kappa)`.
    """

    a: float = 1.0
    b: float = 1.0
    name = "toda"

    def __post_init__(self):
        object.__setattr__(self, "a", check.positive("a", self.a))
        object.__setattr__(self, "b", check.positive("b", self.b))

    def force(self, y):
        return self.a * np.expm1(self.b * np.asarray(y, dtype=float))

    def potential(self, y):
        y = np.asarray(y, dtype=float)
        return self.a * (np.expm1(self.b * y) / self.b - y)

    def stiffness(self, y):
        return self.a * self.b * np.exp(self.b * np.asarray(y, dtype=float))

    @property
    def kernel(self):
        return TODA, (self.a, self.b, 0.0)


#: Registry: name -> law class (scenes and the CLI select laws by these names).
LAWS: dict[str, type[ForceLaw]] = {cls.name: cls for cls in (Hertz, Linear, FPUT, Toda)}

