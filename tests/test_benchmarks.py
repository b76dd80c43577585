"""benchmarks/run.py: records -> named ratios, targets both ways, regressions, the baseline.

Synthetic records only: the real benchmarks take minutes and never run here.
"""

import json
import math
from pathlib import Path

import pytest

from benchmarks import run
from benchmarks.lattice_bench import FIXED_STEP

ROOT = Path(__file__).resolve().parents[1]


# What a full run measures (the sizes and exponents of benchmarks.lattice_bench.main, full mode).
SIZES = [1000, 4096, 10_000, 100_000, 1_000_000]
EXPONENTS = [1.5, 0.5, 2.3]
FV_RATIOS = {"muscl_vs_clawpack_fortran_burgers_p3": 1.0,
             "wave_propagation_vs_clawpack_fortran_burgers_p3": 1.0,
             "godunov_vs_clawpack_p1.5": 3.0, "muscl_vs_clawpack_p1.5": 3.0,
             "wave_propagation_vs_clawpack_p1.5": 3.0}


def synthetic_records(scale=1.0):
    """Records shaped like the bench modules' output; every ratio about ``scale``."""
    lattice = []
    for p in EXPONENTS:
        for n in SIZES:
            for name in FIXED_STEP:
                lattice.append({"bench": "lattice.throughput", "p": p, "N": n,
                                "integrator": name, "particle_steps_per_s": 1e8 * scale,
                                "np_power_per_s": 1e8, "ratio_to_np_power": scale})
    for p in EXPONENTS:
        for name in FIXED_STEP:
            lattice.append({"bench": "lattice.scaling", "p": p, "integrator": name,
                            "N": SIZES, "exponent": scale, "target": [0.9, 1.1]})
    for p, d0 in [(1.5, 0.01), (0.5, 0.001)]:
        lattice.append({"bench": "lattice.matching_error", "p": p, "delta0": d0,
                        "integrator": "dop853", "rtol": 1e-8, "error": 1e-7, "seconds": 1.0})
        for k, name in enumerate(FIXED_STEP):
            lattice.append({"bench": "lattice.matching_error", "p": p, "delta0": d0,
                            "integrator": name, "dt": 1e-3, "error": 1e-7,
                            "target_error": 1e-7, "seconds": 1.0 / (scale * (k + 1)),
                            "speedup_vs_dop853": scale * (k + 1)})
    continuum = [
        {"bench": "shock_time", "case": "c", "ms_per_call": 10.0 * scale,
         "calls_per_s": 100.0, "target_ms": 10.0, "ok": True},
        {"bench": "characteristic_profile", "points": 10**6, "t_over_ts": 0.9,
         "seconds": 1.0, "points_per_s": 1e6 * scale, "target_points_per_s": 1e6, "ok": True},
        {"bench": "lax_oleinik", "points": 4096, "t_over_ts": 2.0, "seconds": 0.2 * scale,
         "target_seconds": 0.2, "ok": True},
    ]
    fv = [{"bench": "fv.throughput", "method": "godunov", "p": 1.5, "cells": 1000,
           "steps": 10, "seconds": 1.0, "cell_updates_per_s": 1e7}]
    fv += [{"bench": "fv.equal_error_ratio", "ratio": name, "speedup": scale * target,
            "target": target, "ok": True, "note": ""} for name, target in FV_RATIOS.items()]
    sweep = [{"bench": "sweep.executors", "points": 20, "repeats": 2,
              "median_seconds": {"pool1": 20.0, "pool2": 20.0 / (1.7 * scale),
                                 "dask2": 20.0 / (1.7 * scale) * 1.15 * scale},
              "pool2_vs_pool1": 1.7 * scale, "capacity": 2.0,
              "pool2_vs_pool1_over_capacity": 0.85 * scale, "dask_over_pool": 1.15 * scale}]
    return {"lattice": lattice, "continuum": continuum, "fv": fv, "sweep": sweep}


def by_name(ratios):
    return {r.name: r for r in ratios}


def test_reduce_names_the_target_ratios():
    ratios = by_name(run.reduce_records(synthetic_records()))
    for name in ["lattice.verlet_vs_np_power.p2.3.N4096",
                 "lattice.scaling_exponent.verlet.p1.5",
                 "lattice.speedup_vs_dop853.p0.5_d0.001",
                 "fv.wave_propagation_vs_clawpack_fortran.p3",
                 "fv.wave_propagation_vs_clawpack_python.p1.5",
                 "fv.muscl_vs_clawpack_python.p1.5",
                 "continuum.shock_time_ms_over_target",
                 "sweep.pool2_vs_pool1", "sweep.pool2_vs_pool1_over_capacity",
                 "sweep.dask_over_pool", "sweep.capacity"]:
        assert name in ratios
    assert len(ratios) == len(run.reduce_records(synthetic_records()))  # names unique


def test_reduce_values_and_targets():
    ratios = by_name(run.reduce_records(synthetic_records(scale=0.5)))
    verlet = ratios["lattice.verlet_vs_np_power.p2.3.N4096"]
    assert verlet.value == 0.5 and verlet.target.text() == ">= 0.6"
    assert ratios["lattice.verlet_vs_np_power.p2.3.N1000"].target is None
    best = ratios["lattice.speedup_vs_dop853.p0.5_d0.001"]
    assert best.value == pytest.approx(0.5 * len(FIXED_STEP)) and "yoshida6" in best.note
    assert ratios["lattice.scaling_exponent.yoshida4.p0.5"].target.text() == "0.9..1.1"
    shock = ratios["continuum.shock_time_ms_over_target"]
    assert shock.value == pytest.approx(0.5) and shock.better == "lower"
    assert ratios["fv.wave_propagation_vs_clawpack_fortran.p3"].value == pytest.approx(0.5)
    pool = ratios["sweep.pool2_vs_pool1"]
    assert pool.value == pytest.approx(0.85) and not pool.target.met(pool.value)
    dask = ratios["sweep.dask_over_pool"]
    assert dask.better == "lower" and dask.target.met(dask.value)  # 0.575 <= 1.15


def test_reduce_fv_not_reached_is_nan_and_missed():
    records = synthetic_records()
    records["fv"][-1]["speedup"] = float("nan")
    ratio = by_name(run.reduce_records(records))["fv.wave_propagation_vs_clawpack_python.p1.5"]
    row = run.compare(ratio, None)
    assert math.isnan(ratio.value) and row["ok"] is False and row["value"] is None
    assert "not reached" in ratio.note


def test_reduce_rejects_an_unknown_module():
    with pytest.raises(ValueError, match="unknown module"):
        run.reduce_records({"lattices": []})


@pytest.mark.parametrize(("target", "good", "bad"), [
    (run.Target(low=1.0), 1.0, 0.99),
    (run.Target(high=1.0), 1.0, 1.01),
    (run.Target(low=0.9, high=1.1), 0.9, 1.11),
])
def test_target_both_directions_and_band(target, good, bad):
    assert target.met(good) and not target.met(bad) and not target.met(float("nan"))


def test_target_needs_a_bound():
    with pytest.raises(ValueError, match="`Target` needs"):
        run.Target()
    with pytest.raises(ValueError, match="`low`"):
        run.Target(low=2.0, high=1.0)


def test_ratio_without_target_needs_direction():
    with pytest.raises(ValueError, match="`better`"):
        run.Ratio(name="x", value=1.0)


def _ratio(value, **kw):
    return run.Ratio(name="x", value=value, **kw)


@pytest.mark.parametrize(("better", "target", "value", "regression"), [
    ("higher", run.Target(low=0.5), 0.70, True),   # fell 30 % > 25 %
    ("higher", run.Target(low=0.5), 0.80, False),  # fell 20 %: within
    ("higher", run.Target(low=0.5), 2.00, False),  # improved
    ("higher", None, 0.70, True),                  # no target, still compared
    ("lower", run.Target(high=2.0), 1.30, True),   # rose 30 %
    ("lower", run.Target(high=2.0), 1.20, False),
    ("lower", run.Target(high=2.0), 0.10, False),  # improved
])
def test_compare_flags_worsening_beyond_tolerance(better, target, value, regression):
    row = run.compare(_ratio(value, target=target, better=better), 1.0)
    assert row["regression"] is regression
    assert row["change"] == pytest.approx(value - 1.0)


def test_compare_band_flags_moves_away_from_the_centre():
    band = run.Target(low=0.9, high=1.1)
    ratio = dict(target=band, tolerance=0.10)
    assert not run.compare(_ratio(1.09, **ratio), 1.0)["regression"]  # 9 %: within
    assert run.compare(_ratio(1.12, **ratio), 1.0)["regression"]
    assert run.compare(_ratio(0.88, **ratio), 1.0)["regression"]
    assert not run.compare(_ratio(1.0, **ratio), 1.2)["regression"]  # back to the centre


def test_compare_no_baseline_and_not_reached():
    row = run.compare(_ratio(1.0, better="higher"), None)
    assert row["change"] is None and not row["regression"] and row["ok"] is None
    assert run.compare(_ratio(float("nan"), better="higher"), 2.0)["regression"]
    assert not run.compare(_ratio(float("nan"), better="higher"), None)["regression"]


def test_summary_counts_met_missed_regressions():
    rows = [run.compare(_ratio(1.0, target=run.Target(low=0.5)), 1.0),
            run.compare(_ratio(0.4, target=run.Target(low=0.5)), 1.0),
            run.compare(_ratio(1.0, better="higher"), 1.0)]
    assert run.summary(rows) == "1 targets met, 1 missed, 1 regressions vs baseline"
    text = run.table(rows)
    assert text.count("\n") == len(rows) + 1 and "REGRESSION" in text


def test_baseline_parses_and_covers_every_full_ratio():
    data = json.loads((ROOT / "benchmarks/baseline.json").read_text())
    full = data["modes"]["full"]
    assert full["machine"]["nproc"] >= 1 and full["machine"]["cpu_model"]
    assert full["machine"]["numpy"] and full["date"]
    names = {r.name for r in run.reduce_records(synthetic_records())}
    assert names <= set(full["ratios"])
    assert all(v is None or math.isfinite(v) for v in full["ratios"].values())


def test_baseline_rows_compare_against_themselves(tmp_path):
    """A run equal to the baseline: no change, no regression."""
    path = tmp_path / "baseline.json"
    ratios = run.reduce_records(synthetic_records())
    run.update_baseline(path, "full", {"ratios": {r.name: r.value for r in ratios}})
    base, _ = run.load_baseline(path, "full")
    rows = run.compare_all(ratios, base)
    assert not any(row["regression"] for row in rows)
    assert {row["change"] for row in rows} == {0.0}


def test_main_writes_json_reports_regressions_and_returns_zero(tmp_path, monkeypatch, capsys):
    """End to end on synthetic records: baseline, then a slower run; exit code 0 both times."""
    baseline, out = tmp_path / "baseline.json", tmp_path / "out" / "bench.json"
    argv = ["--out", str(out), "--baseline", str(baseline)]
    monkeypatch.setattr(run, "run_modules", lambda quick: (synthetic_records(1.0), {"x": 1.0}))
    assert run.main([*argv, "--update-baseline", "--note", "synthetic"]) == 0
    assert json.loads(baseline.read_text())["modes"]["full"]["note"] == "synthetic"
    monkeypatch.setattr(run, "run_modules", lambda quick: (synthetic_records(0.3), {"x": 1.0}))
    assert run.main(argv) == 0
    last = capsys.readouterr().out.strip().splitlines()[-1]
    assert int(last.split(", ")[-1].split()[0]) > 0, last  # "K regressions vs baseline"
    written = json.loads(out.read_text())
    assert written["summary"] == last and (out.parent / "bench-lattice.jsonl").exists()
    assert any(row["regression"] for row in written["rows"])


def test_loaded_compares_the_one_minute_load_with_the_cores():
    assert run.loaded([2.5, 1.0, 1.0], [1.0, 1.0, 1.0], nproc=2)
    assert not run.loaded([1.9, 3.0, 3.0], [2.0, 3.0, 3.0], nproc=2)


def _power_records(avx512: bool):
    return [
        {"bench": "power.kernel", "n": 65536, "p": 1.37, "kernel_per_s": 90.0,
         "np_power_per_s": 100.0, "x_sqrt_x_per_s": 450.0, "avx512": avx512},
        {"bench": "power.verlet", "N": 4096, "p": 1.37, "particle_steps_per_s": 80.0,
         "special_p": 1.5, "special_per_s": 100.0, "np_power_per_s": 20.0, "avx512": avx512},
        {"bench": "power.integrators", "integrator": "yoshida4", "N": 1000, "p": 1.37,
         "per_s": 60.0, "special_per_s": 100.0},
        {"bench": "power.fv", "method": "godunov", "cells": 20000, "p": 0.7,
         "cell_updates_per_s": 69.0, "reference_p": 3.0, "reference_per_s": 100.0},
    ]


@pytest.mark.parametrize("avx512", [False, True])
def test_reduce_power_kernel_targets(avx512):
    ratios = by_name(run.reduce_records({"power": _power_records(avx512)}))
    special = ratios["power.verlet_vs_p1.5.p1.37.N4096"]
    assert special.value == pytest.approx(0.8) and special.target.met(special.value)
    vs_np = ratios["power.verlet_vs_np_power.p1.37.N4096"]
    assert vs_np.value == pytest.approx(4.0)
    assert (vs_np.target is None) == avx512  # the 3x bar only where np.power is scalar
    integ = ratios["power.yoshida4_vs_p1.5.p1.37.N1000"]
    assert integ.value == pytest.approx(0.6) and not integ.target.met(integ.value)
    fv = ratios["power.fv.godunov.p0.7_vs_p3"]
    assert fv.value == pytest.approx(0.69) and not fv.target.met(fv.value)
    kernel = ratios["power.kernel_vs_np_power.p1.37"]
    assert kernel.value == pytest.approx(0.9) and kernel.target is None
    assert ratios["power.kernel_vs_x_sqrt_x.p1.37"].value == pytest.approx(0.2)


def test_emulated_avx2_records_get_their_own_names_and_the_scalar_np_power_target():
    """The AVX2 child's records (numpy without its AVX-512 loops) are named apart from
    the machine's own and carry the >= 3x np.power bar."""
    tag = "AVX2 without SVML, emulated on this CPU"
    records = [{**r, "avx512": False, "emulated": tag} for r in _power_records(True)[:2]]
    ratios = by_name(run.reduce_records({"power": _power_records(True) + records}))
    own = ratios["power.verlet_vs_np_power.p1.37.N4096"]
    emulated = ratios["power.verlet_vs_np_power.p1.37.N4096.avx2_emulated"]
    assert own.target is None and emulated.target.text() == ">= 3"
    kernel = ratios["power.kernel_vs_np_power.p1.37.avx2_emulated"]
    assert tag in emulated.note and tag in kernel.note
    assert "power.verlet_vs_p1.5.p1.37.N4096.avx2_emulated" in ratios


def test_the_emulated_avx2_environment_names_a_cpu_numba_and_numpy_know():
    from benchmarks import power

    env = power.AVX2_ENV
    assert env["NUMBA_CPU_NAME"] == "haswell"
    assert "+avx2" in env["NUMBA_CPU_FEATURES"] and "avx512" not in env["NUMBA_CPU_FEATURES"]
    feats = power._numpy_features()
    assert all(name in feats for name in env["NPY_DISABLE_CPU_FEATURES"].split())


def test_the_power_bench_refuses_an_unknown_group():
    from benchmarks import power

    with pytest.raises(ValueError, match="unknown benchmark group.*kernal"):
        power.run(quick=True, only=["kernal"])
    with pytest.raises(SystemExit):
        power.main(["--only", "kernel,nope"])


def test_wave_propagation_vs_fortran_target_is_two():
    ratios = by_name(run.reduce_records(synthetic_records()))
    assert ratios["fv.wave_propagation_vs_clawpack_fortran.p3"].target.text() == ">= 2"


@pytest.mark.slow
def test_the_emulated_avx2_child_sees_no_avx512_and_its_records_are_marked():
    """The child process behind the ``.avx2_emulated`` rows (a quick run, ~20 s): its
    numpy has no AVX-512 loops, and every record says it was emulated."""
    from benchmarks import power

    if not power.avx512():
        pytest.skip("this machine has no AVX-512: there is nothing to emulate")
    records = power.bench_avx2(quick=True)
    assert {r["bench"] for r in records} == {"power.kernel", "power.verlet"}
    assert all(r["avx512"] is False and "emulated" in r["emulated"] for r in records)
