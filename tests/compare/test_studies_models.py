"""Studies converge each continuum method against its own model: the exact solution
where one exists (the p-system's simple wave before breaking), its own finest level
otherwise; the distance between models is a column of its own; a ladder stops, in
words, where a method says it is ill-posed."""

import math

import numpy as np
import pytest

from compare.scene import Scene
from compare.studies import _run, continuum_cases, converge, observed_order
from compare.studies.own import (
    NOISE_FLOOR,
    ORDER_TOLERANCE,
    REFINEMENTS,
    expectation,
    judge,
    reference_kind,
    study_options,
)
from compare.study_report import convergence_markdown, write_convergence


@pytest.fixture(scope="module")
def fig1b_cases():
    return continuum_cases(Scene.load("fig1b"))


@pytest.fixture(scope="module")
def fig1b_small(fig1b_cases):
    """fig1b's continuum at T_s/2 and 2 T_s on three levels (the CLI's first three):
    two Burgers methods and the p-system by our finite volumes and by PyClaw."""
    methods = ["godunov", "wave_propagation", "psystem_fv", "psystem_clawpack"]
    return converge(fig1b_cases, methods=methods, levels=3)


def test_observed_order_reports_the_fit_standard_error():
    h = np.array([0.4, 0.2, 0.1, 0.05])
    exact = observed_order(h, 3 * h**2)
    assert exact.stderr == pytest.approx(0.0, abs=1e-12)
    # log-errors off the line by +-d alternately: residuals +-d, s.e. of the slope known
    d = 0.1
    e = 3 * h**2 * np.exp(d * np.array([1, -1, 1, -1]))
    o = observed_order(h, e)
    x = np.log(h)
    resid = np.log(e) - np.polyval(np.polyfit(x, np.log(e), 1), x)
    assert o.stderr == pytest.approx(math.sqrt(np.sum(resid**2) / 2 / np.sum(
        (x - x.mean()) ** 2)), rel=1e-12)
    assert math.isnan(observed_order(h[:2], 3 * h[:2] ** 2).stderr)


def test_judge_the_declared_order_and_first_order_past_a_shock():
    declared = {"kind": "declared", "text": ""}
    near = observed_order([0.2, 0.1, 0.05], [4e-2, 1.1e-2, 2.9e-3], declared=2.0)
    assert judge(near, declared)["ok"] is True
    far = observed_order([0.2, 0.1], [4e-2, 2e-2], declared=2.0)  # order 1 against 2
    assert judge(far, declared)["ok"] is False
    assert "beyond 0.3" in judge(far, declared)["words"]
    shock = {"kind": "first order at most", "text": ""}
    assert judge(far, shock)["ok"] is True
    fast = observed_order([0.2, 0.1], [4e-2, 1e-2], declared=2.0)  # 2 > 1 + NOISE_FLOOR
    assert judge(fast, shock)["ok"] is False and 1 + NOISE_FLOOR < 2
    assert ORDER_TOLERANCE == 0.3


def test_what_each_model_is_converged_against(fig1b_cases):
    from continuum.solve import SOLVERS

    before, after = fig1b_cases
    fv, lw, god = SOLVERS["psystem_fv"], SOLVERS["longwave_pypde"], SOLVERS["godunov"]
    assert reference_kind(before, god, {}) == reference_kind(after, god, {}) == "exact"
    # the p-system's simple wave is the Burgers solution until T_s, not after
    assert reference_kind(before, fv, {}) == "exact"
    assert reference_kind(after, fv, {}) == "own finest level"
    # from rest the pulse splits in two: no longer the Burgers solution
    assert reference_kind(before, fv, {"initial_velocity": "zero"}) == "own finest level"
    # the dispersive model differs from Burgers at O(eps^2) at every time
    assert reference_kind(before, lw, {}) == "own finest level"
    assert expectation(after, fv)["kind"] == "first order at most"
    assert expectation(after, lw)["kind"] == "declared"  # no shock in its own solution
    assert expectation(before, fv)["kind"] == "declared"


def test_study_options_use_the_well_posed_form_and_the_scene_eps(fig1b_cases):
    from continuum.solve import SOLVERS

    case = fig1b_cases[0]
    lw = SOLVERS["longwave_pypde"]
    assert study_options(lw, case, {}) == {"form": "regularized", "eps": case.eps}
    assert study_options(lw, case, {"form": "boussinesq"})["form"] == "boussinesq"
    assert study_options(SOLVERS["psystem_fv"], case, {}) == {}


def test_fig1b_before_the_shock_every_method_has_its_declared_order(fig1b_small):
    """Before T_s the p-system is converged against its exact simple wave (the
    characteristic solution): second order, no model discrepancy."""
    for m, o in fig1b_small.orders["before"].items():
        about = fig1b_small.info["before"][m]
        print("before", m, o.fitted, o.pairwise, about["reference"])
        assert about["reference"] == "characteristics"
        assert abs(o.fitted - o.declared) <= ORDER_TOLERANCE, m
        assert about["verdict"]["ok"] is True, m
        assert about["discrepancy"]["l1"] == 0.0


def test_fig1b_past_the_shock_the_p_system_converges_to_itself(fig1b_small):
    """Against the Burgers reference the p-system's error would saturate at the distance
    between the two models (2.1e-2); against its own finest level it converges (first
    order: a captured shock), and that distance is reported apart, as the model
    discrepancy, larger than the method's own error at its finest level."""
    res = fig1b_small
    for m, o in res.orders["after"].items():
        about = res.info["after"][m]
        print("after", m, o.fitted, o.pairwise, o.stderr, about["reference"],
              about["discrepancy"])
        noise = max(2 * o.stderr, NOISE_FLOOR)
        assert o.fitted <= 1 + noise, m
        assert o.fitted > 0.5, m  # it converges
        assert about["verdict"]["ok"] is True, m
    for m in ("psystem_fv", "psystem_clawpack"):
        about = res.info["after"][m]
        assert about["reference_kind"] == "own finest level"
        finest = res.series("after", m)[-1]["resolution"] * 2**REFINEMENTS
        assert about["reference"] == f"{m} at {finest} cells (its own finest level)"
        assert about["discrepancy"]["l1"] == pytest.approx(2.1e-2, rel=0.1)
        assert res.series("after", m)[-1]["l1"] < 0.8 * about["discrepancy"]["l1"]
    for m in ("godunov", "wave_propagation"):
        assert res.info["after"][m]["reference"] == "lax_oleinik"


def test_the_table_has_the_model_discrepancy_in_its_own_column(fig1b_small, tmp_path):
    import json

    text = convergence_markdown(fig1b_small)
    assert "| model discrepancy |" in text
    row = next(line for line in text.splitlines()
               if line.startswith("| `psystem_fv` | p_system | psystem_fv at 4496 cells"))
    gap = fig1b_small.info["after"]["psystem_fv"]["discrepancy"]["l1"]
    assert row.rstrip().endswith(f"| {gap:.2e} |")
    write_convergence(fig1b_small, tmp_path / "c")
    meta = json.loads((tmp_path / "c" / "study.json").read_text())
    fv = meta["series"]["after"]["psystem_fv"]
    assert fv["reference_kind"] == "own finest level" and fv["discrepancy"]["l1"] > 1e-2
    assert meta["series"]["before"]["psystem_fv"]["reference"] == "characteristics"


def test_the_ladder_stops_where_the_method_is_ill_posed_and_says_why(fig1b_cases,
                                                                     monkeypatch):
    """A refusal naming ill-posedness ends the ladder: the finer levels are not run
    (not even tried), and the table says why in words, not with a dash."""
    calls = []

    def refusing(case, method, options):
        def run(cells):
            calls.append(cells)
            if cells > 200:
                raise ValueError(f"{method}: form='boussinesq' is ill-posed above the "
                                 f"wavenumber sqrt(12)/eps; got {cells} cells")
            return np.full(cells, 1e-3) * (1 + 1.0 / cells), 1e-3, cells
        return run

    monkeypatch.setattr(_run, "continuum_runner", refusing)
    res = converge(fig1b_cases[0], methods=["longwave_pypde"], levels=4, cells=100,
                   options={"longwave_pypde": {"form": "boussinesq"}})
    assert calls == [100, 100, 200, 400]  # warm-up, then the ladder up to the refusal
    status = [r["status"] for r in res.series("before", "longwave_pypde")]
    assert status[0] == "ok"
    assert status[1].startswith("ok (the reference level")
    assert "ill-posed" in status[2] and status[3].startswith("not run: the ladder stops "
                                                              "at 400 cells")
    about = res.info["before"]["longwave_pypde"]
    assert "ill-posed" in about["stopped"] and about["reference"].endswith(
        "at 200 cells (its own finest level)")
    text = convergence_markdown(res)
    row = next(line for line in text.splitlines() if line.startswith("| `longwave_pypde`"))
    assert "the reference / refused: ill-posed on this grid / not run (ladder stopped)" in row
    assert "Levels without an error:" in text and "the ladder stops at 400 cells" in text


@pytest.mark.slow
def test_cli_converge_fig1b_every_method_against_its_own_model(tmp_path):
    """The CLI's default `converge fig1b` (4 levels, every installed method): each
    series meets its expected order, before the shock within 0.3 of its declared order
    (sharpclaw's 4: its SSP104 time stepping bounds it) and past it at most first order;
    the p-system's distance to the Burgers model is its own column."""
    import json

    from compare.cli import main

    out = tmp_path / "cv"
    assert main(["converge", "fig1b", "--out", str(out)]) == 0
    meta = json.loads((out / "study.json").read_text())
    for case, methods in meta["series"].items():
        for m, about in methods.items():
            assert about["verdict"]["ok"] is True, (case, m, about["order"]["fitted"],
                                                    about["verdict"]["words"])
    after = meta["series"]["after"]
    for m in ("psystem_fv", "psystem_clawpack"):
        assert after[m]["reference_kind"] == "own finest level"
        assert after[m]["discrepancy"]["l1"] == pytest.approx(2.1e-2, rel=0.1)
        assert after[m]["order"]["fitted"] > 0.7
    before = meta["series"]["before"]["longwave_pypde"]
    assert before["stopped"] is None and before["options"]["form"] == "regularized"
    assert before["order"]["points"] == 4
    text = (out / "convergence.md").read_text()
    assert "| model discrepancy |" in text and "| `longwave_pypde` | long_wave |" in text
