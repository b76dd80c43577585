r"""The lattice hard-case matrix: every integrator on p x d0 x amplitude.

Each case is a fixed chain of ``SITES`` beads with the paper's right-moving sech pulse
``a sech(b (n - CENTER))``, ``b = 0.3``, eps = 1, run with the integrator's default
step to ``t_end = min(10 t_s, T_CAP tau)`` where ``t_s = T_s / eps`` is the continuum's
predicted shock time and :math:`\tau = 1/\sqrt{F'(d_0 + a)}` the time a signal takes to
cross one bead at the pulse's peak (the pulse moves about ``T_CAP`` beads by then, so it
never reaches a wall); for p = 1 and the degenerate predictions (p < 1 at d0 = 0) there
is no finite ``T_s`` and ``t_end = T_CAP tau`` (a fixed long time in the chain's own
units: at d0 = 0 amplitude only rescales time, y -> a y(a^((p-1)/2) t)).  The case either
finishes and its invariants are measured, or raises a typed error (``lattice.errors``)
or ``ValueError`` whose text is kept.

Run from the repository root (writes ``docs/hard-lattice.md``'s table)::

    hertzshock bench hard-lattice --markdown out/hard_matrix.md

``tests/hard/test_lattice_matrix.py`` runs the same cases (:func:`run_case`) and asserts
the bounds of :func:`energy_bound`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from benchmarks import parser
from lattice import INTEGRATORS, Chain, Hertz, State, simulate
from lattice.errors import LatticeError
from lattice.integrators import Auto, Composition
from lattice.stability import omega_max, stability_bound

P_VALUES = (0.2, 0.5, 0.9, 0.99, 1.01, 1.1, 1.5, 3.0, 5.0)
D0_VALUES = (0.0, 1e-6, 1e-3, 1e-2, 1.0)
AMPLITUDES = (1e-8, 1e-3, 1.0)
INTEGRATOR_NAMES = tuple(INTEGRATORS)
SITES = 100
CENTER = 30.0
B = 0.3
#: Longest time of a case in units of tau (and the time of the cases with no finite T_s).
T_CAP = 40.0
#: Snapshots per case (evenly spaced, the last at t_end).
SNAPSHOTS = 5
#: Safety factor of every bound below.
SAFETY = 10.0
#: Energy constants C_k of ``|H - H0| / H0 <= C_k (h w_max)^k``, measured on the easy case
#: that excites every frequency up to w_max: a linear chain (``Linear()``, 100 beads,
#: fixed ends) struck at bead 50 with v = 0.01, run to t = 200 at the default dt
#: (``calibrate()``; values rounded up).
ENERGY_C = {"verlet": 0.072, "yoshida4": 0.019, "blanes_moan4": 1.5e-6, "yoshida6": 8.0e-4}


@dataclass(frozen=True)
class Case:
    p: float
    d0: float
    a: float
    integrator: str
    #: ``dt = dt_factor * stability_bound`` instead of the default step (refusal cases).
    dt_factor: float | None = None

    @property
    def id(self) -> str:
        tail = "" if self.dt_factor is None else f"-dt{self.dt_factor:g}limit"
        return f"p{self.p:g}-d{self.d0:g}-a{self.a:g}-{self.integrator}{tail}"

    @property
    def label(self) -> str:
        tail = "" if self.dt_factor is None else f" (dt = {self.dt_factor:g} x limit)"
        return self.integrator + tail


def all_cases() -> list[Case]:
    return [Case(p, d0, a, name) for p in P_VALUES for d0 in D0_VALUES for a in AMPLITUDES
            for name in INTEGRATOR_NAMES]


#: (p, d0, a) of the refusal cases: the hardest stiffness, the paper's sensitive case,
#: the strongest hardening, a nearly linear law with a vanishing precompression.
REFUSAL_KEYS = ((0.2, 0.0, 1e-8), (0.5, 1e-3, 1e-3), (5.0, 0.0, 1.0), (1.01, 1e-6, 1.0))


def refusal_cases() -> list[Case]:
    """Every fixed-step method asked for 1.5 times its stability limit: ValueError."""
    fixed = [n for n, cls in INTEGRATORS.items() if issubclass(cls, Composition)]
    return [Case(p, d0, a, name, 1.5) for p, d0, a in REFUSAL_KEYS for name in fixed]


def end_time(p: float, d0: float, a: float) -> tuple[float, str]:
    """``(t_end, why)``: ``min(10 t_s, T_CAP tau)`` from the continuum's prediction."""
    from continuum import Flux, Sech, shock_time

    cap = T_CAP / math.sqrt(p * (d0 + a) ** (p - 1))
    pred = shock_time(Flux(p=p, delta0=d0), Sech(a=a, b=B, center=CENTER))
    if pred.degenerate or not math.isfinite(pred.time):
        return cap, "no finite T_s: 40 tau"
    ts = float(pred.time)  # eps = 1: lattice time = continuum time
    if 10 * ts > cap:
        return cap, f"40 tau < 10 t_s = {10 * ts:.3g}"
    return 10 * ts, "10 t_s"


def chain_and_state(p: float, d0: float, a: float):
    chain = Chain(law=Hertz(p=p, delta0=d0), sites=SITES)
    n = chain.contacts.astype(float)
    z = B * (n - CENTER)
    y0 = a / np.cosh(z)
    return chain, State.simple_wave(chain, y0, -B * np.tanh(z) * y0, eps=1.0)


@dataclass(frozen=True)
class Outcome:
    case: Case
    t_end: float
    why: str
    status: str  # "finished" or the error's class name
    message: str = ""
    energy_error: float = math.nan
    strain_sum_error: float = math.nan
    min_gap: float = math.nan  # min over snapshots of d0 + y
    h_omega: float = math.nan  # dt * omega_max of the fixed-step methods
    steps: int = 0
    seconds: float = 0.0
    finite: bool = False
    method: str = ""  # the integrator that ran (auto's choice)
    run: object = None

    @property
    def smooth(self) -> bool:
        """The force stayed analytic along the run: d0 > 0 and every contact kept at
        least half its precompression at the snapshots (min d0 + y >= d0 / 2)."""
        return self.case.d0 > 0 and self.min_gap >= 0.5 * self.case.d0

    @property
    def energy_bound(self) -> float:
        """The stated bound of the energy error (see :func:`energy_bound`)."""
        return energy_bound(self)


def run_case(case: Case) -> Outcome:
    """Run one case; an exception of lattice's failure types or ValueError is recorded."""
    t_end, why = end_time(case.p, case.d0, case.a)
    chain, state = chain_and_state(case.p, case.d0, case.a)
    times = np.linspace(t_end / SNAPSHOTS, t_end, SNAPSHOTS)
    integ = INTEGRATORS[case.integrator]()
    if isinstance(integ, Auto):
        integ = integ.choose(chain, state)
    h_omega, dt = math.nan, None
    if case.dt_factor is not None:
        dt = float(case.dt_factor * stability_bound(chain, state, case.integrator))
    if isinstance(integ, Composition):
        w = omega_max(chain, state)
        h_omega = (integ.default_dt(w) if dt is None else dt) * w
    t0 = time.perf_counter()
    try:
        run = simulate(chain, state, times, case.integrator, dt=dt)
    except (LatticeError, ValueError) as exc:
        return Outcome(case, t_end, why, type(exc).__name__, str(exc), h_omega=h_omega,
                       seconds=time.perf_counter() - t0)
    y0 = state.strain(chain)
    h0 = _energy(chain, state)
    method = run.stats.integrator
    e = run.energy
    finite = bool(np.all(np.isfinite(run.strain)) and np.all(np.isfinite(run.velocity))
                  and np.all(np.isfinite(e)))
    sums = run.strain.sum(axis=1)
    return Outcome(
        case, t_end, why, "finished",
        energy_error=float(np.max(np.abs(e - h0)) / h0),
        strain_sum_error=float(np.max(np.abs(sums - y0.sum())) / np.sum(np.abs(y0))),
        min_gap=float(case.d0 + min(np.min(run.strain), np.min(y0))),
        h_omega=h_omega, steps=run.stats.steps, seconds=time.perf_counter() - t0,
        finite=finite, method=method, run=run)


def energy_bound(o: Outcome) -> float:
    r"""Bound of ``max |H - H0| / H0`` for a finished case.

    * Fixed-step composition of order k, smooth regime (:attr:`Outcome.smooth`): the
      symplectic order bound ``SAFETY C_k (h w_max)^k``.
    * Fixed-step composition, non-smooth regime (a contact opened or came near, or
      d0 = 0): the force's derivatives jump or blow up at ``d0 + y = 0``, so the
      high-order cancellations of a composition are lost and every method falls back to
      second order with Verlet's constant: ``SAFETY C_verlet (h w_max)^2``.
    * dop853 (no step size): the local errors, each within ``rtol`` of the state plus
      ``atol`` against a state of size ``a``, summed over the steps:
      ``SAFETY steps (rtol + atol / a)``.
    """
    from lattice import DOP853

    if o.method == "dop853":
        d = DOP853()
        return SAFETY * o.steps * (d.rtol + d.atol / o.case.a)
    k = INTEGRATORS[o.method].order
    if o.smooth:
        return SAFETY * ENERGY_C[o.method] * o.h_omega**k
    return SAFETY * ENERGY_C["verlet"] * o.h_omega**2


#: Bound of the strain-sum error relative to sum |y(0)|: the sum telescopes to
#: u_{-1} - u_N, so only the round-off of summing the contacts remains.
def strain_sum_bound() -> float:
    return SITES * float(np.finfo(float).eps)


def calibrate() -> dict:
    """Measure ``ENERGY_C``: the linear-chain striker (every frequency excited)."""
    from lattice import Linear

    out = {}
    for name in ENERGY_C:
        chain = Chain(law=Linear(), sites=100)
        state = State.striker(chain, 0.01, bead=50)
        integ = INTEGRATORS[name]()
        w = omega_max(chain, state)
        hw = integ.default_dt(w) * w
        run = simulate(chain, state, np.linspace(20.0, 200.0, 10), name)
        h0 = 0.5 * 0.01**2
        out[name] = float(np.max(np.abs(run.energy - h0)) / h0) / hw**integ.order
    return out


def _energy(chain, state) -> float:
    y = state.strain(chain)
    return 0.5 * float(np.sum(state.v**2)) + float(np.sum(chain.law.potential(y)))


def table_rows(outcomes) -> list[tuple]:
    rows = []
    for o in outcomes:
        c = o.case
        rows.append((f"{c.p:g}", f"{c.d0:g}", f"{c.a:g}", c.label, f"{o.t_end:.3g}", o.why,
                     o.status if o.status == "finished" else f"refused: {o.status}",
                     o.method, ("smooth" if o.smooth else "non-smooth")
                     if o.status == "finished" else "",
                     f"{o.energy_error:.2e}",
                     f"{o.energy_bound:.1e}" if o.status == "finished" else "",
                     f"{o.strain_sum_error:.1e}",
                     f"{o.min_gap:.3g}", f"{o.h_omega:.3g}", str(o.steps),
                     f"{o.seconds:.2f}"))
    return rows


HEADER = ("p", "d0", "amplitude", "integrator", "t_end", "t_end from", "outcome",
          "method", "regime", "energy rel. err", "bound", "strain-sum err", "min(d0+y)",
          "h w_max", "steps", "wall s")


def summary_rows(outcomes) -> list[tuple]:
    """Per integrator: cases, finished (smooth / non-smooth), refused, the largest
    energy error and the largest error / bound ratio, the largest strain-sum error."""
    rows = []
    for name in dict.fromkeys(o.case.integrator for o in outcomes):
        mine = [o for o in outcomes if o.case.integrator == name]
        done = [o for o in mine if o.status == "finished"]
        smooth = sum(o.smooth for o in done)
        rows.append((name, str(len(mine)), f"{len(done)} ({smooth} / {len(done) - smooth})",
                     str(len(mine) - len(done)),
                     f"{max((o.energy_error for o in done), default=math.nan):.2e}",
                     f"{max((o.energy_error / o.energy_bound for o in done), default=0):.2g}",
                     f"{max((o.strain_sum_error for o in done), default=math.nan):.1e}",
                     f"{sum(o.seconds for o in mine):.0f}"))
    return rows


SUMMARY = ("integrator", "cases", "finished (smooth / non-smooth)", "refused",
           "max energy err", "max err / bound", "max strain-sum err", "wall s")


def _table(header, rows) -> list[str]:
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header),
            *("| " + " | ".join(r) + " |" for r in rows)]


def markdown(outcomes) -> str:
    lines = _table(SUMMARY, summary_rows(outcomes)) + [""]
    lines += _table(HEADER, table_rows(outcomes))
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = parser("hard-lattice", __doc__)
    ap.add_argument("--markdown", type=Path, help="write the table here")
    ap.add_argument("--p", type=float, nargs="*", help="only these p")
    ap.add_argument("--integrators", nargs="*", choices=INTEGRATOR_NAMES,
                    help="only these integrators")
    ap.add_argument("--refusals", action="store_true",
                    help="the refusal cases (dt = 1.5 x the stability limit) instead")
    args = ap.parse_args(argv)
    cases = [c for c in (refusal_cases() if args.refusals else all_cases())
             if (not args.p or c.p in args.p)
             and (not args.integrators or c.integrator in args.integrators)]
    outcomes = []
    t0 = time.perf_counter()
    for c in cases:
        o = run_case(c)
        outcomes.append(o)
        print(" ".join(table_rows([o])[0]), flush=True)
    counts: dict[str, int] = {}
    for o in outcomes:
        counts[o.status] = counts.get(o.status, 0) + 1
    print(f"{len(outcomes)} cases in {time.perf_counter() - t0:.0f} s: {counts}")
    if args.markdown:
        from compare._io import atomic_path  # written beside, renamed into place

        with atomic_path(args.markdown) as tmp:
            tmp.write_text(markdown(outcomes), encoding="utf-8")
    return 0

