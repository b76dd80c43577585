"""Onset on the space-time record, every subset of [outputs] writes a report, sweeps of
scores by profile-time index, and what the studies' charts carry."""

import importlib
import itertools
import math

import numpy as np
import pytest
import xarray as xr

from compare import figures
from compare.align import align, align_arrays
from compare.report import onset_sentences
from compare.run import run
from compare.scene import Scene, SceneError
from compare.scores import get_score
from compare.sweeps import Sweep, run_sweep
from continuum import solve

A = 0.01
BASE = {"material": {"p": 1.5, "delta0": 0.01},
        "initial": {"a": A, "b": 0.3, "eps": 1.0}}


def _scene(outputs: dict, solvers=("lax_oleinik",)) -> Scene:
    data = {**BASE, "name": "subset", "outputs": {"resolution": 1.0, **outputs},
            "solvers": {"lattice": {}, **{m: {} for m in solvers}}}
    return Scene.from_dict(data, source="test")


# --- onset on the record ----------------------------------------------------------------

@pytest.mark.parametrize("departure", [13.3, 41.5, 41.75, 77.0])
def test_onset_of_a_synthetic_pair_is_found_within_the_resolution(departure):
    """The pair agrees exactly until `departure`, then differs by 10 % of A: on a record
    every 0.5 the onset bracket [t_before, t) holds the departure and is 0.5 wide."""
    resolution = 0.5
    t = np.arange(0.0, 100.0 + resolution / 2, resolution)
    n = np.arange(200)
    Y = np.repeat((A / np.cosh(0.3 * (n - 80.0)))[None, :], t.size, axis=0)
    y = Y * (1.0 + 0.1 * (t > departure)[:, None])
    (rec,) = get_score("onset", tolerance=0.05)(align_arrays(t, n, y, Y, 1.0, amplitude=A))
    assert rec.extra["t_before"] <= departure < rec.t  # the last agreeing, first differing
    assert rec.t - rec.extra["t_before"] == pytest.approx(resolution, rel=1e-12)
    sentence = onset_sentences([{"method": "m", **rec.to_dict()}], predicted=2 * departure)[0]
    mid = (rec.t + rec.extra["t_before"]) / 2
    assert f"after t = {mid:.4g} +- 0.25 ({mid / (2 * departure):.2f} T_s)" in sentence
    assert "more than 5 % (linf)" in sentence
    # aggregated over sub-bead phases: stated at the median, with the phases' range
    row = {"method": "m", **rec.to_dict(), "value": rec.t + 1.0, "min": rec.t,
           "max": rec.t + 2.0, "phases": 4}
    sentence = onset_sentences([row], predicted=None)[0]
    assert f"after t = {mid + 1.0:.4g} +- 0.25" in sentence
    assert f"over 4 sub-bead phases t = {rec.t:.4g} .. {rec.t + 2.0:.4g}" in sentence


def test_onset_of_a_run_is_on_the_record_with_its_tolerance_from_the_scene(monkeypatch):
    runner = importlib.import_module("compare.run")  # the module (compare.run is the function)

    scene = _scene({"profile_times": ["0.5 Ts", "2 Ts"], "scores": ["linf", "onset"],
                    "score_params": {"onset": {"tolerance": 0.03}}, "resolution": 1.0})
    result = run(scene)
    (rec,) = [r for r in result.scores if r["score"] == "onset"]
    monkeypatch.setattr(runner, "ONSET_STRIDE", 1)  # every record row: the same onset
    (every,) = [r for r in run(scene).scores if r["score"] == "onset"]
    assert (every["t"], every["t_before"]) == (rec["t"], rec["t_before"])
    assert rec["on"] == "record" and rec["tolerance"] == 0.03
    # the bracket is one record interval, far finer than the profile times (0.5 T_s apart)
    assert rec["t"] - rec["t_before"] == pytest.approx(1.0, rel=1e-9)
    assert 0 < rec["t"] < 2 * result.plan.t_s  # (here before the first profile time)
    linf = get_score("linf")
    run_ = result.lattice
    k = int(np.flatnonzero(np.isclose(run_.record_t, rec["t"]))[0])
    job = result.plan.jobs["lax_oleinik"]
    field = solve(job.flux, job.profiles[0], job.grid, [run_.record_t[k - 1], run_.record_t[k]],
                  method="lax_oleinik", sample="centers")
    al = align(type("R", (), {"t": run_.record_t[k - 1:k + 1], "n": run_.n,
                              "strain": run_.record_strain[k - 1:k + 1]})(), field, 1.0,
               amplitude=A)
    before, at = linf.values(al)[0]
    assert before <= 0.03 < at  # the record crosses the tolerance exactly there


def test_score_params_are_checked_and_must_name_a_listed_score():
    with pytest.raises(SceneError, match="tolerance"):
        _scene({"profile_times": [10.0], "scores": ["onset"],
                "score_params": {"onset": {"tolerance": -1.0}}})
    with pytest.raises(SceneError, match="not in \\[outputs\\] scores"):
        _scene({"profile_times": [10.0], "scores": ["linf"],
                "score_params": {"onset": {"tolerance": 0.1}}})


# --- every subset of [outputs] ----------------------------------------------------------

TIMES = (None, [30.0, 60.0], ["0.5 Ts", 60.0])
#: The fast representatives (the others run with -m slow): shock time alone, nothing,
#: profiles in T_s with scores, everything.
FAST = {(0, False, True, ()), (0, False, False, ()),
        (2, False, "predicted", ("linf", "onset")), (1, True, True, ("linf", "onset"))}
SUBSETS = [pytest.param(TIMES[i], sp, sh, sc,
                        marks=() if (i, sp, sh, sc) in FAST else pytest.mark.slow)
           for i, sp, sh, sc in itertools.product(range(3), (False, True),
                                                  (False, "predicted", True),
                                                  ((), ("linf", "onset")))]


@pytest.mark.parametrize(("times", "spacetime", "shock", "scores"), SUBSETS)
def test_every_subset_of_outputs_writes_a_report(tmp_path, times, spacetime, shock, scores):
    """Each combination is refused (scores without profile times when loaded; a lattice
    output with no time to run to when planned, naming what to give) or runs and writes
    a whole report whose captions name only what their figure draws."""
    outputs = {"spacetime": spacetime, "shock_time": shock, "scores": list(scores)}
    if times is not None:
        outputs["profile_times"] = times
    try:
        scene = _scene(outputs)
    except SceneError as exc:
        assert scores and times is None and "profile_times" in str(exc)
        return
    if spacetime and times is None and shock is not True:
        with pytest.raises(SceneError, match="give a later profile time"):
            run(scene)
        return
    result = run(scene)
    paths = result.write(tmp_path / "out")
    names = {p.relative_to(tmp_path / "out").as_posix() for p in paths}
    assert {"report.md", "report.html", "scores.json", "scene.toml"} <= names
    text = (tmp_path / "out" / "report.md").read_text()
    assert ("figures/profiles.png" in names) == (times is not None)
    if "figures/profiles.png" in names:
        assert "continuum lax_oleinik (dashed)" in text
    if not shock and not any("Ts" in str(t) for t in times or ()):
        assert result.shock is None and "predicted shock time" not in text
    if "onset" in scores:
        assert "## When they part" in text


def test_shock_time_alone_writes_a_report(tmp_path):
    """The simplest question: only [material] and shock_time = true."""
    scene = Scene.from_dict({"material": {"p": 1.5, "delta0": 0.01},
                             "outputs": {"shock_time": True}}, source="test")
    paths = run(scene).write(tmp_path)
    assert (tmp_path / "report.md").exists() and len(paths) >= 5
    assert "numerical (hump)" in (tmp_path / "report.md").read_text()


# --- sweeps -------------------------------------------------------------------------------

SWEEP = """
name = "p-in-ts"
[base]
name = "pulse"
[base.material]
delta0 = 0.01
[base.solvers.lattice]
[base.solvers.lax_oleinik]
[axes]
"material.p" = [1.5, 2.0, 3.0]
[outputs]
profile_times = ["1 Ts", "2 Ts"]
scores = ["linf", "onset"]
shock_time = "predicted"
resolution = 2.0
"""


def test_sweep_over_p_with_times_in_ts_draws_every_point(tmp_path):
    res = run_sweep(Sweep.from_toml(SWEEP, source="test.toml"), tmp_path, workers=1)
    assert [r["status"] for r in res.rows] == ["ok"] * 3
    srows = res.score_rows
    figs = figures.summary_figures(res.rows, srows, ["p"])
    fig, caption = figs["scores_vs_p.png"]
    panels = {ax.get_title(): ax for ax in fig.axes if ax.get_visible()}
    assert set(panels) == {"linf at t = 1 $T_s$", "linf at t = 2 $T_s$",
                           "onset time / $T_s$"}
    for ax in panels.values():  # every point drawn, in every panel
        (line,) = ax.lines
        assert np.isfinite(line.get_ydata()).sum() == 3
    assert "profile time" in caption
    ds = xr.open_dataset(tmp_path / "summary.nc")
    assert ds["linf__lax_oleinik"].dims == ("p", "profile_time")
    assert np.isfinite(ds["linf__lax_oleinik"].values).all()
    assert ds["onset__lax_oleinik"].dims == ("p",)
    assert np.isfinite(ds["onset__lax_oleinik__t_before"].values).all()
    ds.close()


def test_failed_sweep_point_keeps_its_predicted_shock_time(tmp_path):
    """A step far beyond the stability bound fails every point; the rows keep T_s."""
    text = ('base = "fig1a"\n[axes]\n"material.p" = [1.5, 2.0]\n"solvers.lattice.dt" = '
            '[50.0]\n[outputs]\nprofile_times = ["0.5 Ts"]\nscores = []\nspacetime = false\n'
            'shock_time = "predicted"\n')
    res = run_sweep(Sweep.from_toml(text), tmp_path, workers=1)
    assert [r["status"] for r in res.rows] == ["error", "error"]
    assert all(math.isfinite(r["predicted"]) and r["predicted"] > 0 for r in res.rows)
    assert "shock_time_vs_p.png" in figures.summary_figures(res.rows, [], ["p"])


# --- studies ------------------------------------------------------------------------------

def test_study_charts_name_the_scene_mark_targets_and_extrapolate():
    from compare.studies import converge, cost_of_accuracy

    res = converge("fig1c", methods=["godunov"], levels=3)
    assert res.label.startswith("fig1c: p = 1.5, delta0 = ")
    rows = cost_of_accuracy(res.records, targets=(1e-6,))
    ext = [r["extrapolated"][1e-6] for r in rows if r["extrapolated"]]
    assert ext, "a target beyond the finest level is extrapolated"
    for x in ext:  # order ~1-2: far more cells than the finest level, and more time
        assert x["resolution_kind"] == "cells" and x["resolution"] > 800
        assert x["seconds"] > 0 and x["order"] > 0.5
    fig = figures.convergence_figure(res, costs=rows, targets=(1e-6,))
    assert "fig1c: p = 1.5" in fig.get_suptitle()
    for ax in fig.axes:
        labels = [t.get_text() for t in ax.get_yticklabels() + ax.get_xticklabels()
                  + ax.get_xticklabels(minor=True)]
        assert any(labels), "tick labels"
        assert any(a.get_text() == "target 1e-06" for a in ax.texts)
        assert "extrapolated (fitted order)" in ax.get_legend_handles_labels()[1]
