r"""Time integrators of the chain: a registry of small frozen method objects.

Every fixed-step method is a kick-drift composition, i.e. *data*: drift
coefficients ``a`` and kick coefficients ``b`` with

.. math::

    e^{h b_0 B}\, e^{h a_0 A}\, e^{h b_1 B} \cdots e^{h a_{m-1} A}\, e^{h b_m B},
    \qquad \sum a_i = \sum b_i = 1,

where ``A`` drifts the displacements and ``B`` kicks the velocities.  One shared loop
(``_kernels.advance``) runs them all; the last kick's forces are reused by the next
step (first same as last), so a step costs ``m`` force evaluations.

A new method implements, numbered (as in scipy's ``integrate._ivp``):

1. class attributes ``name``, ``order``, ``symplectic``;
2. either the tables ``a`` and ``b`` (a :class:`Composition`) or ``advance``;
3. options as dataclass fields (``dt`` for fixed-step methods).

Fixed-step methods land exactly on every requested time: the interval to the next
time is split into ``ceil(interval / dt)`` equal steps.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from . import _validate as check
from .chain import BOUNDARIES

__all__ = [
    "INTEGRATORS",
    "Auto",
    "BlanesMoan4",
    "Composition",
    "DOP853",
    "Integrator",
    "Verlet",
    "Yoshida4",
    "Yoshida6",
    "get_integrator",
    "starts_at_kink",
    "stays_smooth",
]


@dataclass(frozen=True, kw_only=True)
class Integrator:
    """Base class; see the module docstring for what a method implements."""

    name = "integrator"
    order = 0
    symplectic = False
    #: Capabilities, read by the planner and the hard-case matrix: a fixed step
    #: (``dt``, resolved by the planner) or an adaptive one; never exact (a time
    #: discretization error of ``order``); every chain boundary; the cost model, force
    #: evaluations a step (``stages``) times the steps.
    fixed_step = False
    exact = False
    boundaries = tuple(BOUNDARIES)
    cost = "steps"

    def describe(self) -> dict:
        opts = {k: getattr(self, k) for k in self.__dataclass_fields__}
        return {"name": self.name, "order": self.order, **opts}


def _from_verlet_weights(w):
    """(a, b) of the composition of velocity-Verlet steps with weights ``w``."""
    w = np.asarray(w, dtype=float)
    b = np.empty(w.size + 1)
    b[0], b[-1] = w[0] / 2, w[-1] / 2
    b[1:-1] = (w[:-1] + w[1:]) / 2
    return tuple(w), tuple(b)


@cache
def _stability_limit(a: tuple, b: tuple) -> float:
    r"""Largest :math:`h\omega` for which the method is stable on :math:`\ddot q = -\omega^2 q`.

    The one-step map of the oscillator is a 2x2 matrix of determinant 1; it is stable
    while :math:`|\operatorname{tr} M| < 2`.
    """

    def trace(theta):  # the 2x2 products in floats: a fresh process needs this at once
        m00, m01, m10, m11 = 1.0, 0.0, 0.0, 1.0
        for i, bi in enumerate(b):
            kick = -bi * theta  # [[1, 0], [kick, 1]] @ m
            m10, m11 = kick * m00 + m10, kick * m01 + m11
            if i < len(a):
                drift = a[i] * theta  # [[1, drift], [0, 1]] @ m
                m00, m01 = m00 + drift * m10, m01 + drift * m11
        return abs(m00 + m11)

    grid = np.arange(1e-3, 8.0, 1e-3)
    bad = next((t for t in grid if trace(t) >= 2.0), None)
    if bad is None:
        return 8.0
    lo, hi = bad - 1e-3, bad
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if trace(mid) < 2.0 else (lo, mid)
    return lo


@dataclass(frozen=True, kw_only=True)
class Composition(Integrator):
    """A fixed-step kick-drift composition; subclasses set the tables ``a``, ``b``.

    Parameters
    ----------
    dt : float, optional
        Time step; ``None`` picks :meth:`default_dt` for the state.
    """

    dt: float | None = None
    fixed_step = True
    symplectic = True
    a: tuple = ()
    b: tuple = ()
    #: Default step as a fraction of the stability limit (set by measurement, see bench).
    safety = 0.25

    def __post_init__(self):
        if self.dt is not None:
            object.__setattr__(self, "dt", check.positive("dt", self.dt))

    @property
    def stages(self) -> int:
        """Force evaluations per step."""
        return len(self.a)

    @property
    def stability(self) -> float:
        r"""Stability limit of :math:`h\omega_{max}` (2 for Verlet)."""
        return _stability_limit(tuple(self.a), tuple(self.b))

    def max_dt(self, omega_max: float) -> float:
        return math.inf if omega_max == 0 else self.stability / omega_max

    def default_dt(self, omega_max: float) -> float:
        return self.safety * self.max_dt(omega_max) if omega_max > 0 else 0.1

    def steps(self, sys, t0: float, h: float, n: int) -> tuple[int, int]:
        """Take ``n`` steps of size ``h`` from ``t0``; return (steps, force evaluations)."""
        a = np.asarray(self.a)
        b = np.asarray(self.b)
        sys.compiled_steps(a, b, h, n, t0)
        return n, n * self.stages


@dataclass(frozen=True, kw_only=True)
class Verlet(Composition):
    """Velocity Verlet (Stoermer-Verlet), second order, one force evaluation a step."""

    name = "verlet"
    order = 2
    #: h*omega_max = 0.1 by default: second order needs small steps for ~1e-4 accuracy
    #: (measured, docs/lattice.md); the 4th-order methods keep 1/4 of their limit.
    safety = 0.05
    a: tuple = (1.0,)
    b: tuple = (0.5, 0.5)


_Y4 = 1.0 / (2.0 - 2.0 ** (1.0 / 3.0))


@dataclass(frozen=True, kw_only=True)
class Yoshida4(Composition):
    """Yoshida's (Forest-Ruth) 4th-order triple jump of Verlet: 3 evaluations a step."""

    name = "yoshida4"
    order = 4
    a: tuple = _from_verlet_weights([_Y4, 1 - 2 * _Y4, _Y4])[0]
    b: tuple = _from_verlet_weights([_Y4, 1 - 2 * _Y4, _Y4])[1]


_BM = dict(
    b1=0.0829844064174052,
    a1=0.245298957184271,
    b2=0.396309801498368,
    a2=0.604872665711080,
    b3=-0.0390563049223486,
)
_BM_a3 = 0.5 - (_BM["a1"] + _BM["a2"])
_BM_b4 = 1.0 - 2.0 * (_BM["b1"] + _BM["b2"] + _BM["b3"])


@dataclass(frozen=True, kw_only=True)
class BlanesMoan4(Composition):
    """Blanes & Moan (2002) optimised 6-stage 4th-order Runge-Kutta-Nystroem
    splitting (their SRKN_6^b): far smaller error constant than Yoshida4."""

    name = "blanes_moan4"
    order = 4
    a: tuple = (_BM["a1"], _BM["a2"], _BM_a3, _BM_a3, _BM["a2"], _BM["a1"])
    b: tuple = (_BM["b1"], _BM["b2"], _BM["b3"], _BM_b4, _BM["b3"], _BM["b2"], _BM["b1"])


_Y6 = (0.784513610477560, 0.235573213359357, -1.17767998417887)
_Y6_w0 = 1.0 - 2.0 * sum(_Y6)


@dataclass(frozen=True, kw_only=True)
class Yoshida6(Composition):
    """Yoshida's 6th-order composition of Verlet (his solution A): 7 evaluations."""

    name = "yoshida6"
    order = 6
    a: tuple = _from_verlet_weights([*_Y6, _Y6_w0, *_Y6[::-1]])[0]
    b: tuple = _from_verlet_weights([*_Y6, _Y6_w0, *_Y6[::-1]])[1]


@dataclass(frozen=True, kw_only=True)
class DOP853(Integrator):
    """scipy's adaptive 8th-order Dormand-Prince (``solve_ivp``): the reference."""

    name = "dop853"
    order = 8
    rtol: float = 1e-10
    atol: float = 1e-13

    #: scipy raises ``rtol`` below this to this value with only a warning (a silent
    #: change of the requested accuracy): refuse it at the boundary instead.
    min_rtol = 100 * np.finfo(float).eps

    def __post_init__(self):
        for key in ("rtol", "atol"):
            object.__setattr__(self, key, check.positive(key, getattr(self, key)))
        if self.rtol < self.min_rtol:
            raise ValueError(
                f"`rtol` = {self.rtol!r} is below what DOP853 can honour in double "
                f"precision; allowed: rtol >= {self.min_rtol:.3g} (100 machine epsilons)")

    def advance(self, sys, t0: float, t1: float, dt=None) -> tuple[int, int]:
        from scipy.integrate import solve_ivp

        from .errors import IncompleteRunError

        if t1 <= t0:
            return 0, 0
        n = sys.u.size
        sol = solve_ivp(
            sys.rhs, (t0, t1), np.concatenate([sys.u, sys.v]), method="DOP853",
            rtol=self.rtol, atol=self.atol,
        )
        if sol.status != 0 or sol.t[-1] != t1:
            raise IncompleteRunError(
                f"dop853 stopped at t = {sol.t[-1]:.6g} of {t1:.6g}: {sol.message}; loosen "
                f"`rtol` (= {self.rtol:g}) and `atol` (= {self.atol:g}), or use a fixed-step "
                "integrator ('verlet' where contacts open)")
        sys.u[:] = sol.y[:n, -1]
        sys.v[:] = sol.y[n:, -1]
        sys.refresh_forces(t1)
        return sol.t.size - 1, sol.nfev


#: A contact can open within a run only if its compression ``d0 + y`` falls below the
#: state's smallest by more than the state's wave size ``Delta`` (its strain range, or
#: the extension one bead's kinetic energy reaches, whichever is larger): over the hard
#: matrix's grid (p 0.2 ... 5, d0 1e-6 ... 1, amplitudes 1e-8 ... 1, up to 10 T_s) the
#: strain never fell more than 0.58 Delta below its initial minimum (docs/lattice.md),
#: so ``auto`` calls a state smooth when ``min(d0 + y) > OPEN_MARGIN * Delta``.
OPEN_MARGIN = 1.0
#: Below this exponent an opening contact's unbounded stiffness ``p x^(p-1)`` costs a
#: high-order method its advantage and Verlet's small default step pays off; measured
#: on the hard matrix's grid: Verlet is the cheaper choice at equal error where contacts
#: open for p = 0.2 and 0.5, Blanes-Moan 4 for p = 0.9 and above (the threshold lies in
#: between; 0.75 is its midpoint).
SINGULAR_P = 0.75
#: A contact *starts at the kink* of ``[d0 + y]_+^p`` when ``d0 = 0`` (the sonic
#: vacuum: every contact at rest sits at zero compression) or when the state's smallest
#: compression is within ``KINK_MARGIN`` of its wave size ``Delta`` (0: a contact open
#: or touching at the start).  Measured by ``hertzshock bench auto-rule --smoothness``
#: (a = 0.01, p = 1.5): Blanes-Moan 4's observed order falls to 3.1 and its energy error
#: walks to 5e-4 at d0 = 0.1 a, yet on the cost grid (``--quick``) a margin of 0.2 sent
#: runs that stayed smooth (p = 1.5, d0 = 0.01, a = 1) to Verlet at 4.7x the cost of
#: Blanes-Moan 4 at the same error: no margin is safe for both, so only contacts at
#: the kink from the start count (the energy caveat of a run catches the rest).
KINK_MARGIN = 0.0
#: Continuous derivatives of the force across an opening a 4th-order splitting needs to
#: keep its order: measured (same bench) it holds for p = 2.5, 3, 5 (the force C^2 across
#: the kink) and is lost for p = 1.2, 1.5, 2 (C^1: observed orders 1.5 ... 2.8, the energy
#: error a random walk over a 1e5-step run).
ORDER_REGULARITY = 2


def _extension_reach(law, energy: float, limit: float) -> float:
    """The extension ``s`` with ``W(-s) = energy``, bisected on ``[0, limit]``
    (``limit`` if even ``W(-limit)`` is below the energy)."""
    if energy <= 0.0:
        return 0.0
    if float(law.potential(np.array([-limit]))[0]) <= energy:
        return limit
    lo, hi = 0.0, limit
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if float(law.potential(np.array([-mid]))[0]) < energy else (lo, mid)
    return hi


def starts_at_kink(chain, state) -> bool:
    """Whether contacts of the run open and close all along it, so that the force's
    kink at zero compression is met at every step: a law with contact loss and
    ``d0 = 0``, or the state's smallest compression within :data:`KINK_MARGIN` of its
    wave size (the same ``Delta`` as :func:`stays_smooth`)."""
    law = chain.law
    if not law.contact_loss:
        return False
    d0 = float(getattr(law, "delta0", 0.0))
    if d0 <= 0.0:
        return True
    y = state.strain(chain)
    gap = d0 + float(np.min(y))
    kinetic = 0.5 * float(np.max(chain.mass * state.v**2, initial=0.0))
    wave = max(float(np.ptp(y)), _extension_reach(law, kinetic, d0))
    return gap <= KINK_MARGIN * wave


def stays_smooth(chain, state) -> bool:
    """Whether no contact can open along a run from ``state`` (the margin rule of
    :data:`OPEN_MARGIN`); laws without contact loss: ``law.smooth``."""
    from .laws import Hertz

    law = chain.law
    if not (isinstance(law, Hertz) and law.contact_loss):
        return law.smooth
    if law.delta0 <= 0.0 or state.piston_velocity != 0.0:
        return False
    y = state.strain(chain)
    gap = law.delta0 + float(np.min(y))
    if gap <= 0.0:
        return False
    kinetic = 0.5 * float(np.max(chain.mass * state.v**2, initial=0.0))
    wave = max(float(np.ptp(y)), _extension_reach(law, kinetic, law.delta0))
    return gap > OPEN_MARGIN * wave


@dataclass(frozen=True, kw_only=True)
class Auto(Integrator):
    """Chooses a method by what the run needs (rule in :meth:`choose`, measured over the
    hard matrix's grid in docs/lattice.md)."""

    name = "auto"
    dt: float | None = None

    def choose(self, chain, state=None) -> Composition:
        """The method a run needs (the rule measured in docs/lattice.md).

        With ``state``: Blanes-Moan 4 where no contact can open along the run
        (:func:`stays_smooth`); where one can, Verlet if the exponent is
        ``p < SINGULAR_P`` (unbounded stiffness at an opening), or if contacts open all
        along the run (:func:`starts_at_kink`: ``d0 = 0``, or the smallest compression
        near zero) and the force is less than :data:`ORDER_REGULARITY` times
        continuously differentiable there (``law.opening_regularity``: a 4th-order
        splitting loses its order and its energy error walks), else Blanes-Moan 4 (its
        default step is cheaper per unit time and more accurate than Verlet's); Verlet
        with damping (the dashpot sub-flow is second order).  Without ``state``, from
        the law alone: Blanes-Moan 4 where ``law.smooth``, else Verlet.
        """
        if chain.damping != 0.0:
            cls = Verlet
        elif state is None:
            cls = BlanesMoan4 if chain.law.smooth else Verlet
        elif stays_smooth(chain, state):
            cls = BlanesMoan4
        else:
            from .laws import Hertz

            law = chain.law
            singular = isinstance(law, Hertz) and law.contact_loss and law.p < SINGULAR_P
            kinked = (law.opening_regularity < ORDER_REGULARITY
                      and starts_at_kink(chain, state))
            cls = Verlet if singular or kinked else BlanesMoan4
        return cls(dt=self.dt)


#: Registry: name -> integrator class.  CLI choices, docs and tests come from it.
INTEGRATORS: dict[str, type[Integrator]] = {
    cls.name: cls for cls in (Verlet, Yoshida4, BlanesMoan4, Yoshida6, DOP853, Auto)
}


def get_integrator(spec, dt=None) -> Integrator:
    """An integrator from a name, a class or an instance."""
    if isinstance(spec, Integrator):
        if dt is not None:
            raise ValueError("`dt` is given twice: in the integrator and as an argument")
        return spec
    if isinstance(spec, type) and issubclass(spec, Integrator):
        cls = spec
    else:
        cls = INTEGRATORS[check.choice("integrator", spec, INTEGRATORS)]
    if "dt" in cls.__dataclass_fields__:
        return cls(dt=dt)
    if dt is not None:
        raise ValueError(f"`dt` = {dt!r} is not an option of {cls.name!r} (adaptive)")
    return cls()
