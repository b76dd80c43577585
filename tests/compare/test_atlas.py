"""The chain's Riemann problems against the theories: the weak-jump limit, a direct
Toda lattice run against Toda-Whitham, the fan's convergence, and the atlas driver."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from compare.atlas import QUICK, AtlasPlan, AtlasPoint, run_point, summary_rows
from compare.edges import measure_dsw, measure_fan
from continuum.whitham import predict, predict_all, riemann_data, toda_lattice_edges
from lattice import Chain, Hertz, State, Toda, simulate


def _run(law, left, right, duration, speed, at=60, times=None):
    sites = at + int(1.3 * speed * duration) + 60
    chain = Chain(law=law, sites=sites, boundary="fixed")
    state = State.riemann(chain, left, right, at=at)
    times = np.linspace(0.0, duration, 41) if times is None else times
    return simulate(chain, state, times), at


def test_weak_lattice_dsw_meets_every_theory_within_the_derived_bound():
    # D/d0 = 0.1 at p = 1.5 (a = 0.025): the theories differ by <= 3 a^2 c_+ (second
    # order); the lattice's lead is a soliton still growing to 2D, slower than the edge
    # by at most the KdV soliton-speed deficit c_+ (p-1)(2D - A_min)/(6 d) of its
    # smallest amplitude in the fit window; the trailing edge lies within its fit's
    # 3 stderr + window spread.
    p, d0, D = 1.5, 1 / 1.1, 0.1 / 1.1
    data = riemann_data(p, d0, D, 0.0)
    run, _ = _run(Hertz(p=p, delta0=d0), D, 0.0, 1200.0, 1.25)
    m = measure_dsw(run.t, run.n, run.strain, D, 0.0)
    c, a = data.c_right, 0.025
    in_window = run.t >= m.window[0]
    a_min = np.nanmin(m.lead_excursion[in_window])
    deficit = c * (p - 1) * (2 * D - a_min) / (6 * d0)
    for name in ("kdv", "toda", "fit_chain", "fit_longwave"):
        pred = predict(name, data)
        slack = 3 * a * a * c + 3 * m.leading.stderr
        assert pred.leading - deficit - slack <= m.leading.value <= pred.leading + slack
        tol = 3 * a * a * c + 3 * m.trailing.stderr + m.trailing.spread
        assert abs(m.trailing.value - pred.trailing) <= tol, (name, m.trailing)
    assert m.plateau == pytest.approx(D, rel=1e-3)


def test_toda_lattice_riemann_run_meets_toda_whitham():
    # The Toda lattice is integrable and the edges exact: the lead is the Toda soliton
    # of amplitude A(t) -> 2 ln(2 rho - 1), its speed sinh K / K (cosh K = e^{A/2})
    # between that of the smallest amplitude in the window and the edge; the trailing
    # edge within 3 stderr + spread of its fit.
    jump = 0.8
    pred = toda_lattice_edges(1.0, 1.0, jump, 0.0)
    run, _ = _run(Toda(), jump, 0.0, 300.0, pred.leading)
    m = measure_dsw(run.t, run.n, run.strain, jump, 0.0)
    a_min = np.nanmin(m.lead_excursion[run.t >= m.window[0]])
    K = math.acosh(math.exp(a_min / 2))
    slowest = math.sinh(K) / K
    slack = 3 * m.leading.stderr
    assert slowest - slack <= m.leading.value <= pred.leading + slack
    assert abs(m.trailing.value - pred.trailing) <= 3 * m.trailing.stderr + m.trailing.spread
    assert m.lead_amplitude <= pred.lead_amplitude * (1 + 1e-3)
    assert m.lead_amplitude >= 0.9 * pred.lead_amplitude


def test_lattice_fan_converges_to_the_exact_fan():
    # Relative L1 distance over the fan's width N = (c_+ - c_-) t beads: the step's
    # short waves decay like N^(-1/2) in amplitude over O(N) beads, so the distance
    # falls at least like N^(-1/2) (the edge layers of width N^(1/3) give N^(-4/3));
    # the crossings' speeds meet the exact fan's.
    data = riemann_data(1.5, 0.5, 0.0, 0.5)
    run, at = _run(Hertz(p=1.5, delta0=0.5), 0.0, 0.5, 800.0, data.c_right,
                   times=[0.0, 200.0, 400.0, 600.0, 800.0])
    m = measure_fan(run.t, run.n, run.strain, data, at - 0.5)
    l1 = m.l1[[1, 2, 4]]  # t = 200, 400, 800: 39, 78, 156 beads
    orders = np.log2(l1[:-1] / l1[1:])
    assert np.all(orders >= 0.45), orders
    assert l1[-1] < 0.1
    assert m.head.value == pytest.approx(m.head_exact, rel=2e-3)
    assert m.tail.value == pytest.approx(m.tail_exact, rel=2e-3)


def test_run_point_tabulates_every_prediction_and_the_cost():
    point = AtlasPoint(p=1.5, ratio=1.0, wave="dsw", budget=2e7)
    rows = run_point(point)
    cost = [r for r in rows if r["quantity"] == "cost"]
    assert len(cost) == 1 and cost[0]["sites"] > 0 and cost[0]["seconds"] > 0
    methods = {r["method"] for r in rows if r["quantity"] == "leading"}
    assert methods == {"kdv", "toda", "fit_chain", "fit_longwave", "psystem_shock",
                       "burgers_shock"}
    for r in rows:
        if r["quantity"] != "cost" and math.isfinite(r["predicted"]) and r["predicted"]:
            assert r["rel_error"] == pytest.approx(r["measured"] / r["predicted"] - 1)
    # the lead amplitude and the trailing wavenumber: a fitted asymptote with a finite
    # standard error, beside the value at the last time and the fitted curve there
    for q in ("lead_amplitude", "trailing_wavenumber"):
        (r,) = [r for r in rows if r["quantity"] == q and r["method"] == "fit_chain"]
        assert all(math.isfinite(r[k]) for k in ("measured", "stderr", "spread", "last",
                                                 "at_last"))
        assert 0 < r["stderr"] < 0.05 * abs(r["measured"])
        assert r["rel_error_last"] == pytest.approx(r["last"] / r["predicted"] - 1)
    # the lead is still growing at the last time: its asymptote lies above the fitted
    # curve there by more than the fit's error
    (amp,) = [r for r in rows if r["quantity"] == "lead_amplitude" and r["method"] == "kdv"]
    assert amp["measured"] - amp["at_last"] > 3 * amp["stderr"] + amp["spread"]


def test_summary_holds_up_to_the_first_failure():
    rows = [{"p": 1.5, "wave": "dsw", "method": "kdv", "quantity": "leading", "ratio": r,
             "rel_error": e} for r, e in ((0.1, 0.001), (1.0, -0.04), (10.0, 0.3),
                                          (math.inf, 0.01))]
    (s,) = summary_rows(rows)
    assert s["within_to_ratio"] == 1.0 and s["worst_error_there"] == pytest.approx(0.04)
    rows[1]["reliable"] = False  # a scattered fit ends the range too
    (s,) = summary_rows(rows)
    assert s["within_to_ratio"] == 0.1


def test_plan_points_skip_the_vacuum_below_p_1():
    plan = AtlasPlan(name="t", exponents=(0.5, 1.5), ratios=(1.0, math.inf),
                     fan_ratios=(math.inf,), budget=1e6)
    pts = plan.points()
    assert all(math.isfinite(pt.ratio) for pt in pts if pt.p < 1)
    assert sum(pt.p > 1 for pt in pts) == 3
    with pytest.raises(ValueError, match="`wave`"):
        AtlasPoint(p=1.5, ratio=1.0, wave="shock").data()


@pytest.mark.slow
def test_continuum_models_numerical_waves_meet_their_own_theory(monkeypatch):
    # p = 1.5, D/d0 = 1, the run cut by a small budget (t ~ 220). The p-system's scheme
    # is conservative: its half-jump crossing stays within a cell or two of the Lax
    # shock, so the fitted slope over the window [T/2, T] is within 2 dx / (T/2). The
    # regularized long-wave model's lead is its solitary wave (speed s(A) from
    # s^2 A^2 / 2 = W(A), exact for that model) still growing to the fitted edge: its
    # speed lies between s of the smallest amplitude in the window and the edge; its
    # amplitude at the last time is below the fitted one.
    import compare.atlas as atlas_mod

    monkeypatch.setattr(atlas_mod, "CONTINUUM_BUDGET", 3e6)
    point = AtlasPoint(p=1.5, ratio=1.0, wave="dsw")
    data = point.data()
    (shock,) = atlas_mod.run_continuum_point(point, "psystem")
    assert shock["theory"] == "psystem_shock" and shock["quantity"] == "leading"
    assert abs(shock["measured"] - shock["predicted"]) <= (2 * shock["dx"]
                                                           / (0.5 * shock["duration"]))
    rows = {r["quantity"]: r for r in atlas_mod.run_continuum_point(point, "longwave")}
    lead, amp = rows["leading"], rows["lead_amplitude"]
    d, p = data.delta0 + data.right, data.p
    # the fitted a + c/t at the window's start T/2: a + 2 c/T = 2 at_last - a
    a_min = 2 * amp["at_last"] - amp["measured"]
    w = ((d + a_min) ** (p + 1) - d ** (p + 1)) / (p + 1) - d ** p * a_min
    slowest = math.sqrt(2 * w) / a_min
    slack = 3 * lead["stderr"]
    assert slowest - slack <= lead["measured"] <= lead["predicted"] + slack + lead["spread"]
    assert 0 < amp["last"] <= amp["predicted"] * (1 + 1e-3)
    with pytest.raises(ValueError, match="`model`"):
        atlas_mod.run_continuum_point(point, "kdv")
    with pytest.raises(ValueError, match="finite dispersive-shock"):
        atlas_mod.run_continuum_point(AtlasPoint(p=1.5, ratio=1.0, wave="fan"), "psystem")


def test_continuum_points_are_the_finite_dsws_from_the_weakest_run():
    from compare.atlas import CONTINUUM_MIN_RATIO, FULL, continuum_points

    pts = continuum_points(FULL)
    assert pts and all(pt.wave == "dsw" and math.isfinite(pt.ratio)
                       and pt.ratio >= CONTINUUM_MIN_RATIO for pt in pts)
    assert {pt.p for pt in pts} == set(FULL.exponents)


def test_continuum_rows_meet_the_lattice_in_the_markdown():
    from compare.atlas import continuum_lines, with_lattice

    lattice = [{"p": 1.5, "ratio": 1.0, "wave": "dsw", "quantity": "leading",
                "method": "kdv", "measured": 1.0}]
    cont = [{"p": 1.5, "ratio": 1.0, "wave": "dsw", "model": "psystem",
             "quantity": "leading", "measured": 1.1, "stderr": 1e-5, "spread": 0.0,
             "theory": "psystem_shock", "predicted": 1.1, "rel_theory": 0.0, "dx": 0.5,
             "duration": 100.0, "seconds": 1.0, "reliable": True}]
    (row,) = with_lattice(lattice, cont)
    assert row["lattice"] == 1.0 and row["rel_lattice"] == pytest.approx(0.1)
    text = "\n".join(continuum_lines([row]))
    assert "| 1.5 | 1 | psystem | leading | 1.1 |" in text and "+10.00" in text
    lattice[0]["reliable"] = False  # the chain's scattered fit is marked beside the model's
    assert "| 1 ? | +10.00 |" in "\n".join(continuum_lines(with_lattice(lattice, cont)))


@pytest.mark.slow
def test_quick_atlas_writes_its_files(tmp_path, capsys):
    from compare.cli import main

    assert main(["atlas", "--quick", "--out", str(tmp_path), "--json"]) == 0
    names = {Path(p).name for p in json.loads(capsys.readouterr().out)}
    assert {"atlas.md", "atlas.csv", "atlas.json"} <= names
    assert sum(n.endswith(".png") for n in names) == 2 * len(QUICK.exponents)
    assert "Where each theory" in (tmp_path / "atlas.md").read_text()


# --- the Riemann data as a scene profile: the chain and a continuum model, same data ---

STEP = """
name = "step"
[material]
p = 1.5
delta0 = 0.5
[initial]
profile = "step"
a = 0.5
right = 0.0
[solvers.lattice]
[solvers.psystem_fv]
[outputs]
profile_times = [0.0, 100.0, 200.0]
scores = ["l1"]
"""


def test_step_scene_sets_up_the_chain_and_the_continuum_alike():
    from compare.bridge import initial_profile
    from compare.plan import plan
    from compare.scene import Scene

    scene = Scene.from_toml(STEP, source="step.toml")
    pl = plan(scene)
    chain, state = pl.chain, pl.state
    data = riemann_data(1.5, 0.5, 0.5, 0.0)
    assert state.kind == "riemann"
    assert state.piston_velocity == pytest.approx(data.velocity, rel=1e-14)
    y = state.strain(chain)
    at = int(np.argmax(y < 0.25))
    profile = initial_profile(scene, pl.center)
    np.testing.assert_array_equal(profile(chain.contacts.astype(float)), y)
    assert profile.at == at - 0.5
    # walls beyond the reach of the fastest wave over the run
    assert chain.sites - at > 1.2 * data.c_left * 200.0


@pytest.mark.slow
def test_step_scene_runs_the_chain_and_a_model_from_the_same_riemann_data():
    from compare.run import run
    from compare.scene import Scene

    res = run(Scene.from_toml(STEP, source="step.toml"))
    data = riemann_data(1.5, 0.5, 0.5, 0.0)
    lat = res.lattice
    at = int(np.argmax(lat.strain[0] < 0.25))
    al = res.aligned["psystem_fv"]
    np.testing.assert_allclose(al.continuum[0], lat.strain[0], atol=1e-12)
    # the chain's train leads at the fitted speed, the p-system's shock (its half-jump
    # crossing) moves at its Lax speed: the same step, two answers
    m = measure_dsw(lat.t, lat.n, lat.strain, 0.5, 0.0, windows=(0.4,))
    assert m.leading.value == pytest.approx(predict("fit_longwave", data).leading, rel=0.02)
    cross = [al.n[np.argmax(y < 0.25)] for y in al.continuum]
    speed = (cross[-1] - cross[1]) / (al.t[-1] - al.t[1])
    assert speed == pytest.approx(predict("psystem_shock", data).leading, rel=0.01)
    assert cross[0] == pytest.approx(at, abs=1)


EDGES = STEP.replace("profile_times = [0.0, 100.0, 200.0]\nscores = [\"l1\"]",
                     "profile_times = [0.0, 150.0]\nedges = true").replace(
    "[solvers.psystem_fv]\n", "")


def test_step_scene_report_gains_the_edges_section_only_when_asked():
    # [outputs] edges = true: the plan records the chain's space-time and the report's
    # section sets its measured edges beside every prediction; the same scene without it
    # has neither the record nor the section
    from compare.atlas import scene_edges
    from compare.plan import plan
    from compare.report import _edges_blocks
    from compare.run import run
    from compare.scene import Scene

    scene = Scene.from_toml(EDGES, source="step.toml")
    assert plan(scene).record is not None
    assert plan(Scene.from_toml(EDGES.replace("edges = true", ""),
                                source="s.toml")).record is None
    res = run(scene)
    rows = scene_edges(res)
    data = riemann_data(1.5, 0.5, 0.5, 0.0)
    assert {r["method"] for r in rows} == set(predict_all(data))
    # the section's values are measure_dsw's on the record's rows it picks
    lat = res.lattice
    pick = np.unique(np.linspace(0, lat.record_t.size - 1, 81).round().astype(int))
    m = measure_dsw(lat.record_t[pick], lat.n, lat.record_strain[pick], 0.5, 0.0)
    lead = next(r for r in rows if r["quantity"] == "leading" and r["method"] == "fit_chain")
    assert lead["measured"] == m.leading.value and lead["stderr"] == m.leading.stderr
    assert lead["predicted"] == predict("fit_chain", data).leading
    for r in rows:
        assert r["rel_error"] == pytest.approx(r["measured"] / r["predicted"] - 1)
    heading, _, table = _edges_blocks(res)
    assert heading.text == "Riemann problem: the dispersive shock's edges"
    assert len(table.rows) == len(rows)


@pytest.mark.slow
def test_step_scene_report_md_holds_the_edges_section(tmp_path):
    from compare.report import write_report
    from compare.run import run
    from compare.scene import Scene

    write_report(run(Scene.from_toml(EDGES, source="step.toml")), tmp_path)
    report = (tmp_path / "report.md").read_text()
    assert "Riemann problem: the dispersive shock's edges" in report
    assert "| leading | fit_longwave |" in report


def test_edges_output_needs_a_step_profile():
    from compare.scene import Scene, SceneError

    text = STEP.replace('profile = "step"', 'profile = "front"\nb = 0.3').replace(
        'scores = ["l1"]', "edges = true")
    with pytest.raises(SceneError, match="edges"):
        Scene.from_toml(text, source="s.toml")


def test_step_scene_refuses_equal_states():
    from compare.scene import Scene, SceneError

    with pytest.raises(SceneError, match="`right`"):
        Scene.from_toml(STEP.replace("right = 0.0", "right = 0.5"), source="s.toml")


def test_compact_tables_mark_methods_outside_their_range():
    from compare.atlas import compact_tables

    base = {"p": 1.5, "wave": "dsw", "quantity": "leading", "measured": 1.2,
            "stderr": 1e-4, "spread": 2e-4}
    rows = [{**base, "ratio": 1.0, "method": "kdv", "rel_error": 0.0312, "valid": False},
            {**base, "ratio": 1.0, "method": "toda", "rel_error": -0.01, "valid": True},
            {**base, "ratio": 1.0, "method": "fan", "rel_error": math.nan, "valid": False}]
    text = "\n".join(compact_tables(rows, (1.5,)))
    assert "| kdv | toda |" in text and "fan" not in text
    assert "| (+3.12) | -1.00 |" in text


def test_the_bead_on_the_step_starts_as_asked_and_the_asymptote_does_not_care():
    # V, V/2 or 0 on the bead between the last contact behind and the first ahead: only
    # that bead's velocity changes. The start changes the transient, not the limit: the
    # fitted lead amplitudes of the starts V and 0 agree within the sum of their fits'
    # 3 stderr + window spread (measured: 0.94248 and 0.94259, stderr 2e-4)
    from compare.atlas import point_setup

    point = AtlasPoint(p=1.5, ratio=1.0, wave="dsw", budget=2e7)
    data, _, _, at, _, full = point_setup(point)
    _, _, _, at2, _, half = point_setup(AtlasPoint(p=1.5, ratio=1.0, wave="dsw",
                                                   budget=2e7, step_bead=0.5))
    assert at2 == at
    assert half.v[at - 1] == pytest.approx(0.5 * data.velocity, rel=1e-14)
    np.testing.assert_array_equal(np.delete(half.v, at - 1), np.delete(full.v, at - 1))
    assert full.v[at - 1] == full.v[0] == half.v[0] and half.v[at] == 0.0
    with pytest.raises(ValueError, match="`step_bead`"):
        point_setup(AtlasPoint(p=1.5, ratio=1.0, wave="dsw", step_bead=1.5))
    from compare.atlas import step_start_rows

    rows = [r for r in step_start_rows([point], starts=(1.0, 0.0))
            if r["quantity"] == "lead_amplitude"]
    assert [r["step_bead"] for r in rows] == [1.0, 0.0]
    a, b = rows
    bound = 3 * (a["stderr"] + b["stderr"]) + a["spread"] + b["spread"]
    assert abs(a["asymptote"] - b["asymptote"]) <= bound
    with pytest.raises(ValueError, match="`points`"):
        step_start_rows([AtlasPoint(p=1.5, ratio=1.0, wave="fan")])


def test_gap_rows_split_the_last_snapshots_gap_into_sampling_run_time_and_theory():
    from compare.atlas import gap_lines, gap_rows

    base = {"p": 1.5, "ratio": 0.3, "wave": "dsw", "quantity": "lead_amplitude",
            "stderr": 1e-4, "spread": 2e-4, "valid": True}
    rows = [{**base, "method": "kdv", "measured": 0.45, "last": 0.44, "at_last": 0.441,
             "predicted": 0.5},
            {**base, "method": "fit_chain", "measured": 0.45, "last": 0.44,
             "at_last": 0.441, "predicted": 0.46}]
    (g,) = gap_rows(rows)  # only KdV and Toda are split
    assert g["gap_last"] == pytest.approx(-0.12) and g["gap_asymptote"] == pytest.approx(-0.1)
    assert g["sampling"] == pytest.approx(-0.002) and g["run_time"] == pytest.approx(-0.018)
    assert g["sampling"] + g["run_time"] + g["gap_asymptote"] == pytest.approx(g["gap_last"])
    text = "\n".join(gap_lines([g]))
    assert "| -12.00 | -0.20 | -1.80 | -10.00 |" in text


def test_compact_tables_give_the_last_value_beside_a_fitted_asymptote():
    from compare.atlas import compact_tables

    rows = [{"p": 1.5, "wave": "dsw", "quantity": "lead_amplitude", "ratio": 1.0,
             "method": "kdv", "measured": 0.95, "stderr": 1e-4, "spread": 2e-4,
             "last": 0.925, "rel_error": -0.05, "valid": True}]
    text = "\n".join(compact_tables(rows, (1.5,)))
    assert "| D/d0 | lattice (t -> inf) | ± | spread | last | kdv |" in text
    assert "| 1 | 0.95 | 0.0001 | 0.0002 | 0.925 | -5.00 |" in text


def test_atlas_study_prefers_the_exponent_the_chain_shows():
    # p = 1.5, D/d0 = 1 run twice the atlas's length: with q = 1 the asymptote fitted on
    # [T/2, T] moves by under 0.1 % as T doubles (measured 0.05 %), with q = 1/2 by more
    # than 0.5 % (measured 1.2 %): the lead approaches its limit like 1/t
    from benchmarks.atlas_study import best_exponent, exponent_rows, main

    one, two = exponent_rows(AtlasPoint(p=1.5, ratio=1.0, wave="dsw", budget=2e7), (1, 2))
    assert two["T"] == pytest.approx(2 * one["T"], rel=1e-9)
    assert abs(two["q1"] / one["q1"] - 1) < 1e-3
    assert abs(two["q_half"] / one["q_half"] - 1) > 5e-3
    t = np.linspace(10.0, 100.0, 30)
    assert best_exponent(t, 2.0 - 5.0 / t ** 1.5) == pytest.approx(1.5)
    with pytest.raises(SystemExit) as err:
        main(["nonsense"])
    assert err.value.code == 2
