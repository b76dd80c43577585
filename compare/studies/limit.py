r"""The lattice's own convergence to the continuum: :func:`continuum_limit`.

The chain is the continuum only in the long-wave limit. This study solves *one*
continuum problem, the scene's ``Y0(X) = a sech(b X)`` under ``Y_T + f(Y)_X = 0``, with
chains of ever finer spacing: level ``k`` has ``eps_k = eps / 2^k`` (the scene's ``eps``
first), so the lattice pulse ``y_n(0) = Y0(eps_k n)`` is ``2^k`` times wider in beads
(its rate per bead is ``b eps_k``), the chain has ``2^k`` times more sites and runs
``2^k`` times longer in lattice time (``T = eps_k t``: the same continuum times). The
scores are taken at fixed fractions of the breaking time ``T_s``:

* **before breaking** (default ``0.5 T_s``): the chain's strain against the exact
  characteristic solution, pointwise scores :class:`~compare.scores.L1`,
  :class:`~compare.scores.L2`, :class:`~compare.scores.Linf` (relative to ``a`` over the
  pulse region). The chain's error against its long-wave limit is ``O(eps^2)`` (the
  first neglected term of the expansion of the second difference), so the expected
  order in ``eps`` (equivalently in the pulse rate per bead) is 2.
* **past breaking** (default ``1.5 T_s``): the chain carries a dispersive wave train
  where the continuum has a jump; pointwise scores do not converge there. The study
  scores the chain's *local average* against the exact entropy solution
  (Lax-Oleinik): a centred moving average of the strain over ``window`` beads (odd;
  the contacts within ``(window - 1) / 2`` of each one, the chain's zero strain beyond
  its ends), the same average at every level, so its width in ``X`` is
  ``window * eps_k`` and shrinks with the spacing. (The toolkit has no averaged score
  in :mod:`compare.scores`; this average is the study's own.) No order is expected
  there: the window smears the jump over ``O(eps)`` (first order), but the wave train's
  modulated zone keeps a width of order ``T`` in ``X`` as ``eps -> 0`` (the
  zero-dispersion limit), where the chain's local mean need not be the entropy
  solution; measured, the average's L1 order is about 1 over the first levels and
  falls to 0.5-0.6 at the finest (docs/studies.md).

**Alignment.** Contact ``n`` sits at ``X = eps (n + offset)``. The chain starts from
``y_n(0) = Y0(eps n)``, so ``offset = 0`` is the convention that matches its data; the
study also scores ``offset = +-1/2`` (a contact at the midpoint of its two beads, as
if the strain were a bond's): a half-bead shift is an ``O(eps)`` error of position,
and the order before breaking drops to about 1. Orders are fitted against ``eps_k``
(least squares of ``log score`` on ``log eps``, pairwise slopes too,
:func:`~compare.studies.observed_order`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .._checks import in_range, integer

__all__ = ["OFFSETS", "LimitResult", "continuum_limit", "moving_average"]

#: The alignments scored: contact n at X = eps (n + offset); 0 is the chain's own.
OFFSETS = (0.0, 0.5, -0.5)
#: Default window of the local average past breaking, in beads (odd).
WINDOW = 9
SCORE_NAMES = ("l1", "l2", "linf")
#: The order expected of each comparison (the ``declared`` of its orders): 2 before
#: breaking (the O(eps^2) of the long-wave expansion); none past it (measured: the
#: average converges at about 1 over the first levels, then slows, module docstring).
EXPECTED = {("before", "pointwise"): 2.0, ("after", "averaged"): math.nan,
            ("after", "pointwise"): math.nan}
#: Half-width kept around the pulse, in units of 1/b (sech tail ~ exp(-28)).
TAIL_WIDTHS = 28.0


def moving_average(strain: np.ndarray, window: int) -> np.ndarray:
    """Centred moving average of ``strain`` (last axis) over ``window`` contacts (odd),
    zero strain beyond the ends (the chain at rest there)."""
    window = integer("window", window, 1)
    if window % 2 == 0:
        raise ValueError(f"`window` must be an odd number of beads, got {window!r}")
    kernel = np.ones(window) / window
    a = np.atleast_2d(np.asarray(strain, dtype=float))
    return np.array([np.convolve(row, kernel, mode="same") for row in a]).reshape(
        np.shape(strain))


@dataclass(frozen=True, kw_only=True)
class LimitResult:
    """The records and orders of a continuum-limit study.

    Attributes
    ----------
    records : list of dict
        One per (level, time, comparison, offset): ``level``, ``eps``, ``b_per_bead``
        (``b eps``, the lattice pulse's rate), ``sites``, ``when`` (``"before"`` or
        ``"after"``), ``fraction`` (of ``T_s``), ``T`` (continuum), ``t`` (lattice),
        ``comparison`` (``"pointwise"`` or ``"averaged"``), ``offset``, ``window``
        (beads, averaged only), ``reference`` (the exact method), ``l1``, ``l2``,
        ``linf``, ``seconds`` (the chain's solver time).
    orders : dict
        ``{when: {comparison: {offset: {score: Order}}}}``, fitted against ``eps``.
    label : str
        The scene and its parameters.
    t_s : float
        The continuum breaking time ``T_s``.
    window : int
        The average's width in beads.
    integrator : str
        The chain's integrator.
    """

    records: list = field(default_factory=list)
    orders: dict = field(default_factory=dict)
    label: str = ""
    t_s: float = math.nan
    window: int = WINDOW
    integrator: str = "auto"

    def order(self, when: str = "before", score: str = "l1", offset: float = 0.0,
              comparison: str | None = None):
        """The :class:`~compare.studies.Order` of one series (``comparison`` defaults to
        ``"pointwise"`` before breaking and ``"averaged"`` past it)."""
        comp = comparison or ("pointwise" if when == "before" else "averaged")
        return self.orders[when][comp][float(offset)][score]


def _setup(scene, eps: float, t_end: float, t_s: float):
    """The chain and its simple-wave state at spacing ``eps``, long enough for the pulse
    (``TAIL_WIDTHS / b`` each side) and its travel to ``t_end`` (continuum time)."""
    from continuum import Sech
    from lattice import State

    from ..bridge import build_chain

    ini, direction = scene.initial, scene.initial["direction"]
    a, b = ini["a"], ini["b"]
    flux = _flux(scene)
    with np.errstate(divide="ignore"):
        speeds = flux.phi(np.array([0.0, a]))
    vmax = float(np.max(speeds[np.isfinite(speeds)]))
    width, travel = TAIL_WIDTHS / b, 1.1 * vmax * t_end
    length = 2 * width + travel
    sites = int(math.ceil(length / eps)) + 2
    chain = build_chain(scene, sites)
    n = chain.contacts.astype(float)
    center = eps * n[0] + (width if direction > 0 else width + travel)
    profile = Sech(a=a, b=b, center=center)
    X = eps * n
    state = State.simple_wave(chain, profile(X), profile.derivative(X), eps=eps,
                              direction=direction)
    return chain, state, profile, n


def _flux(scene):
    from ..bridge import continuum_flux

    return continuum_flux(scene)


def _exact(flux, profile, X, T, when):
    from continuum.characteristics import characteristic_profile
    from continuum.lax_oleinik import lax_oleinik

    if when == "before":
        return characteristic_profile(flux, profile, X, T)
    return lax_oleinik(flux, profile, X, T)


def _scores(t, n, lattice, continuum, eps, amplitude) -> dict:
    from ..align import align_arrays
    from ..scores import L1, L2, Linf

    al = align_arrays([t], n, lattice[None, :], continuum[None, :], eps,
                      amplitude=amplitude)
    return {s.name: float(s(al)[0].value) for s in (L1(), L2(), Linf())}


def continuum_limit(scene, *, levels: int = 4, before: float = 0.5, after: float = 1.5,
                    window: int = WINDOW, offsets=OFFSETS,
                    integrator: str | None = None) -> LimitResult:
    """The chain converging to its continuum as the pulse widens (module docstring).

    Parameters
    ----------
    scene : Scene or str
        A scene with an ``[initial]`` sech pulse (object, built-in name or TOML path);
        its ``eps`` is the first level's spacing.
    levels : int
        Spacings ``eps / 2^k``, ``k < levels``, ``2 <= levels <= 8``.
    before, after : float
        The fractions of ``T_s`` scored before breaking (``0 < before < 1``, pointwise)
        and past it (``1 < after <= 10``, pointwise and averaged).
    window : int
        The local average's width in beads, odd, ``1 <= window <= 101``.
    offsets : sequence of float
        Alignments scored, contact ``n`` at ``X = eps (n + offset)``; ``0`` first is
        the chain's own (its orders are the study's result), each ``-1 <= offset <= 1``.
    integrator : str, optional
        The chain's integrator (default: the scene's ``[solvers.lattice]``).

    Returns
    -------
    LimitResult

    Examples
    --------
    >>> from compare.studies import continuum_limit
    >>> res = continuum_limit("fig1c", levels=3)        # doctest: +SKIP
    >>> round(res.order("before", "l1").fitted, 1)      # doctest: +SKIP
    2.0
    """
    from continuum import Sech, shock_time
    from lattice import simulate

    from ..scene import Scene
    from .series import observed_order, scene_label

    if isinstance(scene, str):
        scene = Scene.load(scene)
    if not isinstance(scene, Scene):
        raise TypeError(f"`scene` must be a Scene or a scene name, got {scene!r}")
    levels = integer("levels", levels, 2, 8)
    before = in_range("before", before, 0.0, 1.0, lo_open=True, hi_open=True,
                      meaning=" (a fraction of T_s)")
    after = in_range("after", after, 1.0, 10.0, lo_open=True, hi_open=False,
                     meaning=" (a fraction of T_s)")
    window = integer("window", window, 1, 101)
    if window % 2 == 0:
        raise ValueError(f"`window` must be an odd number of beads, got {window!r}")
    offsets = tuple(in_range("offsets", o, -1.0, 1.0, hi_open=False) for o in offsets)
    if not offsets:
        raise ValueError("`offsets` must name at least one alignment, e.g. (0.0,)")
    ini = scene.initial
    fx = scene.effects
    if ini["profile"] != "sech" or fx["striker"] is not None or fx["piston"] is not None:
        raise ValueError(f"`scene` {scene.name!r} does not start from an [initial] sech "
                         "pulse; the continuum limit widens a sech pulse")
    flux = _flux(scene)
    t_s = shock_time(flux, Sech(a=ini["a"], b=ini["b"])).time
    if not math.isfinite(t_s):
        raise ValueError(f"`scene` {scene.name!r} has no finite breaking time T_s; the "
                         "study scores fractions of it")
    integ = integrator or scene.solvers.get("lattice", {}).get("integrator", "auto")
    times = {"before": before * t_s, "after": after * t_s}
    records = []
    for k in range(levels):
        eps = scene.eps / 2**k
        chain, state, profile, n = _setup(scene, eps, times["after"], t_s)
        run = simulate(chain, state, [times["before"] / eps, times["after"] / eps],
                       integrator=integ)
        seconds = run.stats.wall_seconds
        for j, when in enumerate(("before", "after")):
            T = times[when]
            strain = run.strain[j]
            comps = [("pointwise", strain)]
            if when == "after":
                comps.append(("averaged", moving_average(strain, window)))
            for off in offsets:
                ref = _exact(flux, profile, eps * (n + off), T, when)
                for comp, y in comps:
                    rec = {"level": k, "eps": eps, "b_per_bead": ini["b"] * eps,
                           "sites": chain.sites, "when": when,
                           "fraction": T / t_s, "T": T, "t": T / eps,
                           "comparison": comp, "offset": off,
                           "window": window if comp == "averaged" else None,
                           "reference": "characteristics" if when == "before"
                           else "lax_oleinik", "seconds": seconds}
                    records.append(rec | _scores(T / eps, n, y, ref, eps, ini["a"]))
    orders: dict = {}
    for r in records:
        orders.setdefault(r["when"], {}).setdefault(r["comparison"], {}).setdefault(
            r["offset"], {})
    for when, comps in orders.items():
        for comp, offs in comps.items():
            for off in offs:
                rs = [r for r in records if (r["when"], r["comparison"], r["offset"])
                      == (when, comp, off)]
                declared = EXPECTED[(when, comp)]
                offs[off] = {s: observed_order([r["eps"] for r in rs], [r[s] for r in rs],
                                               declared=declared, floor=1e-13)
                             for s in SCORE_NAMES}
    return LimitResult(records=records, orders=orders, label=scene_label(scene), t_s=t_s,
                       window=window, integrator=str(integ))
