"""Hard cases of every continuum method stay numerically stable (docs/hard-continuum.md).

The matrix of :mod:`benchmarks.hard_continuum_matrix`: p in {0.2 .. 5}, delta0 in {0 ..
1}, amplitudes 1e-8 .. 1, sech pulses up to 10 T_s and Riemann steps, for every method
of SOLVERS. A case finishes with its invariants within bounds derived from the method
(mass to rounding for the periodic finite volumes, to the exact potential's tolerance
for the exact methods; TV non-increasing and the data's range kept for the monotone /
TVD methods and the entropy solution; delta0 + Y >= 0 where promised; finite values;
every requested time), or it raises a typed error whose message names the cause and the
remedy. The full matrix is ``slow``; the fast suite runs a slice of every method and
every kind of outcome, and checks that the checks themselves can fail.
"""

import dataclasses
import math
import pathlib

import numpy as np
import pytest

from benchmarks.hard_continuum_matrix import FAST, THETA, Case, Record, cases, run_case, violations
from continuum import (
    SOLVERS,
    CFLError,
    ContactLossError,
    ContinuumError,
    Flux,
    Grid,
    Sech,
    Step,
    UnboundedSpeedError,
    shock_time,
    solve,
)

DOC = pathlib.Path(__file__).resolve().parents[2] / "docs" / "hard-continuum.md"


def _check(case: Case) -> Record:
    rec = run_case(case)
    bad = violations(rec)
    assert not bad, f"{case.id}: {bad}"
    return rec


# -- the fast slice ----------------------------------------------------------------------

@pytest.mark.parametrize("case", FAST, ids=lambda c: c.id)
def test_hard_continuum_fast_slice_finishes_with_invariants_or_refuses_typed(case):
    rec = _check(case)
    if rec.outcome == "finished":
        assert rec.finite and rec.complete and math.isfinite(rec.mass_error)


def test_hard_continuum_fast_slice_covers_every_method_and_outcome():
    assert {c.method for c in FAST} == set(SOLVERS)
    assert len(FAST) >= 24
    kinds = {run_case(c).outcome for c in FAST if c.method in ("godunov", "characteristics")}
    assert {"finished", "UnboundedSpeedError", "BreakingError", "IncompleteRunError",
            "ValueError"} <= kinds


# -- p < 1 at delta0 = 0: one rule for all 8 methods ------------------------------------

TAIL = Flux(p=0.5, delta0=0.0)
GRID = Grid(x_min=-40.0, x_max=60.0, cells=64)


@pytest.mark.parametrize("method", list(SOLVERS))
@pytest.mark.parametrize("profile", [Sech(a=1e-3, b=0.3), Step(left=0.01, right=0.0)],
                         ids=["sech", "step"])
def test_hard_continuum_infinite_speed_is_refused_by_every_method_naming_theta(method,
                                                                               profile):
    with pytest.raises(UnboundedSpeedError, match=(
            r"`theta` = None.*infinite at Y = 0\.0.*`p` = 0\.5 < 1 with `delta0` = 0\.0.*"
            r"pass 0 < theta < 1 \(the CappedFlux floor.*or use delta0 > 0")) as info:
        solve(TAIL, profile, GRID, [1.0], method=method)
    # one class, catchable as the bad parameter it is and as the CFL failure it causes
    assert isinstance(info.value, ValueError) and isinstance(info.value, CFLError)
    assert isinstance(info.value, ContinuumError)


@pytest.mark.parametrize("method", [m for m in SOLVERS if m != "pypde"])
def test_hard_continuum_every_method_takes_the_theta_floor(method):
    """With theta every method solves the capped law (pypde too, in the slow matrix)."""
    prof = Sech(a=1e-3, b=0.3)
    t = 0.5 * shock_time(TAIL, prof, theta=THETA).time
    opts = {} if method in ("characteristics", "lax_oleinik") else {"boundary": "periodic"}
    field = solve(TAIL, prof, GRID, [t], method=method, theta=THETA, **opts)
    assert field.meta["options"]["theta"] == THETA
    assert np.all(np.isfinite(field.strain))


def test_hard_continuum_pypde_takes_the_theta_floor_like_godunov():
    """py-pde's forward Euler is godunov's scheme: with theta, the same capped law."""
    prof = Sech(a=1e-3, b=0.3)
    t = 2.0 * shock_time(TAIL, prof, theta=THETA).time
    grid = Grid(x_min=-40.0, x_max=60.0, cells=64)
    ref = solve(TAIL, prof, grid, [t], method="godunov", theta=THETA, boundary="periodic",
                cfl=0.9)
    field = solve(TAIL, prof, grid, [t], method="pypde", theta=THETA, boundary="periodic")
    # same scheme, step sizes differ (adaptive against fixed): first-order close
    err = np.abs(field.strain - ref.strain).sum() * grid.dx / prof.mass()
    assert err < 0.05


@pytest.mark.parametrize("method", ["wave_propagation", "clawpack"])
def test_hard_continuum_undershoot_below_contact_is_refused_not_returned(method):
    """Not TVD: near the theta floor the Lax-Wendroff correction undershoots below -d0."""
    prof = Sech(a=1e-3, b=0.3)
    t = 10.0 * shock_time(TAIL, prof, theta=THETA).time
    with pytest.raises(ContactLossError, match=r"< -delta0 = .*use a TVD .*lower `cfl`"):
        solve(TAIL, prof, GRID, [t], method=method, theta=THETA, boundary="periodic")


def test_hard_continuum_shock_time_reports_the_tail_case_as_degenerate():
    pred = shock_time(TAIL, Sech(a=1e-3, b=0.3))
    assert pred.degenerate and pred.time == 0.0 and "tail-dominated" in pred.reason
    assert "`theta`" in pred.reason
    capped = shock_time(TAIL, Sech(a=1e-3, b=0.3), theta=THETA)
    assert capped.degenerate and 0.0 < capped.time < math.inf and capped.theta == THETA
    for step in (Step(left=0.01, right=0.0), Step(left=0.0, right=0.01)):
        pred = shock_time(TAIL, step)
        assert pred.degenerate and "infinite speed" in pred.reason and "`theta`" in pred.reason
    assert not shock_time(Flux(p=0.5, delta0=1e-3), Step(left=0.01, right=0.0)).degenerate


def test_hard_continuum_pypde_refuses_an_unaffordable_run_before_any_step():
    with pytest.raises(Exception, match=r"needs \d+ fixed steps > max_steps = 10; raise "
                                        r"`max_steps`") as info:
        solve(Flux(p=1.5, delta0=0.01), Sech(), GRID, [50.0], method="pypde", max_steps=10)
    assert type(info.value).__name__ == "IncompleteRunError"


# -- the checks can fail -----------------------------------------------------------------

def _finished(**changes) -> Record:
    case = Case(p=1.5, delta0=0.01, amplitude=0.01, profile="sech", method="godunov")
    rec = Record(case=case, mass_error=1e-16, mass_tol=1e-12, tv_increase=-1e-3,
                 tv_tol=1e-12, min_base=0.01, range_excess=0.0, range_tol=1e-13,
                 expected=("IncompleteRunError",))
    return dataclasses.replace(rec, **changes)


@pytest.mark.parametrize(("changes", "match"), [
    ({"finite": False}, "non-finite values returned as a success"),
    ({"complete": False}, "without every requested time"),
    ({"mass_error": 1e-9}, "mass error"),
    ({"tv_increase": 1e-6}, "TV increase"),
    ({"range_excess": 1e-9}, "range of the data"),
    ({"min_base": -1e-6}, r"delta0 \+ Y"),
    ({"must_refuse": True}, "must refuse"),
    ({"outcome": "NonFiniteError", "refused_as": ("NonFiniteError",),
      "message": "godunov: 3 non-finite cells; refine"}, "allowed"),
    ({"outcome": "IncompleteRunError", "refused_as": ("IncompleteRunError",),
      "message": "stopped early"}, "no cause or remedy"),
])
def test_hard_continuum_violations_catch_every_broken_promise(changes, match):
    assert not violations(_finished())
    bad = violations(_finished(**changes))
    assert bad and any(__import__("re").search(match, b) for b in bad), bad


def test_hard_continuum_mass_check_catches_a_real_leak():
    """An outflow boundary with the pulse leaving: the periodic-run bound flags it."""
    case = Case(p=1.5, delta0=0.01, amplitude=0.01, profile="sech", method="godunov")
    rec = run_case(case)
    flux, prof = Flux(p=1.5, delta0=0.01), Sech(a=0.01, b=0.3)
    grid = Grid(x_min=-20.0, x_max=20.0, cells=128)
    field = solve(flux, prof, grid, [rec.t_end], method="godunov")
    leak = abs(field.mass()[-1] - grid.averages(prof).sum() * grid.dx) / prof.mass()
    assert leak > 1e3 * rec.mass_tol


# -- the slow matrix and its table -------------------------------------------------------

@pytest.mark.slow
@pytest.mark.parametrize("case", cases(), ids=lambda c: c.id)
def test_hard_continuum_matrix(case):
    _check(case)


def test_hard_continuum_doc_is_the_current_matrix():
    text = DOC.read_text()
    assert "hertzshock bench hard-continuum --out docs/hard-continuum.md" in text
    assert f"({len(cases())} cases," in text
    for method in SOLVERS:
        assert f"| {method} |" in text
    assert "broken:" not in text  # the table shows no broken promise
