"""Studies: the machinery recovers known orders, failed runs are NaN records, compile
time stays off the clock, cost of accuracy interpolates, and the CLI writes its files."""

import math

import numpy as np
import pytest

from compare.cli import main
from compare.scene import Scene
from compare.studies import (
    REFERENCE_FLOOR,
    ContinuumCase,
    _run,
    continuum_cases,
    converge,
    cost_of_accuracy,
    exact_references,
    observed_order,
    relative_errors,
    shock_time_costs,
    toda_case,
    work_precision,
)
from compare.study_report import read_csv, write_convergence, write_work_precision


@pytest.fixture(scope="module")
def fig1c_before():
    return continuum_cases(Scene.load("fig1c"))[0]


def test_observed_order_of_a_synthetic_power_law():
    h = [0.4, 0.2, 0.1, 0.05]
    o = observed_order(h, [7.0 * x**1.5 for x in h], declared=1.5)
    assert o.fitted == pytest.approx(1.5, abs=1e-12)
    assert o.pairwise == pytest.approx((1.5, 1.5, 1.5), abs=1e-12)
    assert o.points == 4


def test_observed_order_leaves_out_nan_and_the_reference_floor():
    o = observed_order([0.4, 0.2, 0.1, 0.05], [1e-2, math.nan, 2.5e-3, 0.1 * REFERENCE_FLOOR])
    assert o.points == 2 and o.pairwise == () and o.fitted == pytest.approx(1.0)


def test_converge_recovers_a_synthetic_method_order(fig1c_before, monkeypatch):
    """A fake solver whose error is C dx^q, run through the whole series machinery."""
    from continuum import solve

    q = 3.0

    def fake(case, method, options):
        def run(cells):
            grid = case.grid(cells)
            exact = solve(case.flux, case.profile, grid, [case.time],
                          method=case.reference).strain[-1]
            return exact * (1 + 5.0 * grid.dx**q), 1e-3, cells
        return run

    monkeypatch.setattr(_run, "continuum_runner", fake)
    res = converge(fig1c_before, methods=["godunov"], levels=3, cells=100)
    order = res.orders["before"]["godunov"]
    assert order.fitted == pytest.approx(q, abs=1e-6)
    assert [r["resolution"] for r in res.records] == [100, 200, 400]


def test_converge_godunov_before_the_shock_is_first_order(fig1c_before):
    res = converge(fig1c_before, methods=["godunov"], levels=3, cells=800)
    o = res.orders["before"]["godunov"]
    print("godunov", o)
    assert o.pairwise[-1] == pytest.approx(1.0, abs=0.1)
    assert o.fitted == pytest.approx(1.0, abs=0.1)
    assert all(r["status"] == "ok" and r["seconds"] > 0 for r in res.records)


def test_converge_verlet_on_the_toda_soliton_is_second_order():
    res = converge(toda_case(), methods=["verlet", "yoshida4"], levels=3, dt=0.1)
    assert res.orders["toda"]["verlet"].fitted == pytest.approx(2.0, abs=0.1)
    assert res.orders["toda"]["yoshida4"].fitted == pytest.approx(4.0, abs=0.1)
    assert {r["reference"] for r in res.records} == {"toda"}
    for r in res.records:
        assert r["steps"] == round(20.0 / r["h"])


def test_dt_beyond_the_stability_limit_is_a_nan_record_not_a_crash():
    case = toda_case()
    bound = case.stability_bound("verlet")
    res = converge(case, methods=["verlet"], levels=3, dt=1.5 * bound)
    first, *rest = res.records
    assert math.isnan(first["l1"]) and math.isnan(first["seconds"])
    assert first["status"].startswith("ValueError") and "stability" in first["status"]
    assert all(r["status"] == "ok" and r["l1"] < 1 for r in rest)
    assert res.orders["toda"]["verlet"].points == 2
    (row,) = cost_of_accuracy(res.records)
    assert row["method"] == "verlet"


def test_a_raising_solver_becomes_nan_records(fig1c_before, monkeypatch):
    from continuum.errors import CFLError

    def broken(case, method, options):
        def run(cells):
            if cells > 100:
                raise CFLError(f"synthetic failure at {cells} cells")
            return np.ones(cells), 1e-3, 1
        return run

    monkeypatch.setattr(_run, "continuum_runner", broken)
    res = work_precision(fig1c_before, methods=["muscl"], levels=3, cells=100, repeats=2)
    assert [r["status"] == "ok" for r in res.records] == [True, False, False]
    assert "CFLError: synthetic failure at 200 cells" in res.records[1]["status"]
    assert all(math.isnan(r["l1"]) for r in res.records[1:])


FRESH = """
import json, time
from compare.studies import continuum_cases, converge, toda_case
from compare.scene import Scene
out = {}
for name, case, kw in (("yoshida6", toda_case(), {"dt": 0.01}),
                       ("godunov", continuum_cases(Scene.load("fig1c"))[0], {"cells": 3200})):
    t = time.perf_counter()
    first = converge(case, methods=[name], levels=2, warmup=False, **kw).records[0]
    call = time.perf_counter() - t
    later = converge(case, methods=[name], levels=2, repeats=3, **kw).records[0]
    out[name] = [first["seconds"], later["seconds"], call]
print(json.dumps(out))
"""


def test_numba_compile_time_is_not_recorded():
    """In a fresh process, without warm-up, the first recorded run of a numba method
    costs about what later ones do (runs of ~10 ms, with 20 ms of slack for the
    machine's scheduling noise), while the call that compiled (or loaded numba's
    cache) took far longer (0.4-1.5 s)."""
    import json
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-c", FRESH], capture_output=True, text=True,
                          check=True, timeout=120)
    for name, (first, later, call) in json.loads(done.stdout).items():
        print(f"{name}: first {first:.2e} s, later {later:.2e} s, first call {call:.2e} s")
        assert first < 3 * later + 0.02, name
        assert first < 0.3 * call, name


def test_the_continuum_references_are_read_from_the_solvers_capabilities(fig1c_before):
    from continuum.solve import SOLVERS

    refs = exact_references()
    assert refs == {"before": "characteristics", "after": "lax_oleinik"}
    assert SOLVERS[refs["before"]].exact and SOLVERS[refs["before"]].before_breaking
    assert SOLVERS[refs["after"]].exact and not SOLVERS[refs["after"]].before_breaking
    after = continuum_cases(Scene.load("fig1c"))[1]
    assert (fig1c_before.reference, after.reference) == (refs["before"], refs["after"])
    with pytest.raises(ValueError, match=r"`reference` must be one of \('characteristics', "
                                         r"'lax_oleinik'\), got 'godunov'"):
        ContinuumCase(name="x", flux=None, profile=None, x_min=0.0, x_max=1.0, time=1.0,
                      reference="godunov")


def test_relative_errors_are_relative():
    e = relative_errors([1.1, 2.2], [1.0, 2.0])
    assert e == pytest.approx({"l1": 0.1, "l2": 0.1, "linf": 0.1})


def test_cost_of_accuracy_interpolates_log_log():
    recs = [{"case": "c", "method": "m", "l1": e, "seconds": s}
            for e, s in ((1e-1, 1.0), (1e-2, 10.0), (1e-3, 100.0))]
    (row,) = cost_of_accuracy(recs, targets=(0.5, 10**-1.5, 1e-5))
    assert row["seconds"][0.5] == 1.0 and "coarsest" in row["note"]
    assert row["seconds"][10**-1.5] == pytest.approx(10**0.5)
    assert row["seconds"][1e-5] is None


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"levels": 1}, "`levels`"), ({"repeats": 0}, "`repeats`"),
    ({"metric": "l3"}, "`metric`"), ({"methods": ["godunv"]}, "did you mean 'godunov'"),
    ({"methods": ["auto"]}, "alias"), ({"cells": 0}, "`cells`"), ({"dt": -0.1}, "`dt`"),
])
def test_converge_validates_its_parameters(kwargs, match):
    with pytest.raises(ValueError, match=match):
        converge(toda_case(), **kwargs)


def test_cost_of_accuracy_validates_targets():
    with pytest.raises(ValueError, match="`targets`"):
        cost_of_accuracy([], targets=(2.0,))


def test_writers_produce_tables_csv_and_figures(tmp_path):
    res = converge(toda_case(), methods=["verlet", "dop853"], levels=2, dt=0.1)
    paths = write_convergence(res, tmp_path / "c")
    assert {p.name for p in paths} == {"convergence.md", "convergence.csv",
                                       "convergence.png", "study.json"}
    text = (tmp_path / "c" / "convergence.md").read_text()
    assert "| `verlet` | chain | toda | 2 |" in text and "Cost of accuracy" in text
    paths = write_work_precision(res, tmp_path / "w")
    assert (tmp_path / "w" / "wp_lattice.png").stat().st_size > 1000
    back = read_csv(tmp_path / "w" / "work_precision.csv")
    assert [r["l1"] for r in back] == pytest.approx([r["l1"] for r in res.records], rel=1e-12)
    assert [r["method"] for r in back] == [r["method"] for r in res.records]
    hidden = [p.name for p in (tmp_path / "w").glob(".*")]
    assert hidden == [".hertzshock.json"]  # the manifest; no temporary file left


def test_cli_converge_writes_its_files(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["converge", "fig1c", "--methods", "godunov", "verlet", "--levels", "2",
                 "--out", str(out), "--json"]) == 0
    assert {"convergence.md", "convergence.csv", "convergence.png"} <= {
        p.name for p in out.iterdir()}
    assert "`godunov`" in (out / "convergence.md").read_text()


def test_cli_converge_bad_levels_exits_2(tmp_path, capsys):
    assert main(["converge", "fig1c", "--levels", "1", "--out", str(tmp_path)]) == 2
    assert "`levels`" in capsys.readouterr().err


def test_shock_time_costs_every_class_converges_towards_t_s():
    from compare.studies.shock import shock_markdown

    recs = shock_time_costs("fig2b", methods=["wave_propagation"], levels=2,
                            lattice_levels=2, repeats=1)
    by = {}
    for r in recs:
        by.setdefault(r["family"], []).append(r)
    (pred,) = by["prediction"]
    assert pred["error"] < 1e-10 and pred["seconds"] < 0.05
    fv = [r["error"] for r in by["continuum"]]
    assert fv[1] < fv[0] < 1  # the refinement-pair detector closes in on T_s
    assert all(r["error"] > 0 and "gap_to_prediction" in r for r in by["lattice"])
    assert "| prediction | `characteristics` |" in shock_markdown(recs)


def test_cli_work_precision_writes_charts(tmp_path, capsys):
    out = tmp_path / "wp"
    assert main(["work-precision", "fig2b", "--methods", "godunov", "verlet", "--levels",
                 "2", "--repeats", "1", "--no-shock-time", "--out", str(out)]) == 0
    names = {p.name for p in out.iterdir()}
    assert {"work_precision.md", "work_precision.csv", "wp_lattice.png",
            "wp_continuum.png"} <= names
    assert "Cost of accuracy" in (out / "work_precision.md").read_text()


@pytest.mark.slow
@pytest.mark.parametrize("scene", ["fig1c", "fig2b"])
def test_scene_study_orders_before_the_shock_match_the_declared(scene):
    """The documented study (docs/studies.md), four levels: every finite-volume method
    of ours and PyClaw's classic within 0.2 of its declared order before the shock,
    every one first order (0.7..1.6) after it."""
    methods = ["godunov", "muscl", "wave_propagation", "clawpack"]
    res = converge(continuum_cases(Scene.load(scene)), methods=methods, levels=4)
    for m in methods:
        before, after = res.orders["before"][m], res.orders["after"][m]
        print(scene, m, before.pairwise, after.fitted)
        assert before.pairwise[-1] == pytest.approx(before.declared, abs=0.2), m
        assert 0.7 < after.fitted < 1.6, m
