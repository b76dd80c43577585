"""The finite-volume benchmark prints JSON records and interpolates time to an error."""

import json

import numpy as np

from benchmarks import fv_bench as bench
from continuum import Flux


def test_fv_bench_throughput_records(monkeypatch, capsys):
    monkeypatch.setattr(bench, "METHODS", {"godunov": {}, "muscl": {}})
    monkeypatch.setattr(bench, "CELLS", (1000, 2000))
    monkeypatch.setattr(bench, "equal_error", lambda quick: [])
    assert bench.main(["--quick"]) == 0
    records = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [(r["method"], r["cells"]) for r in records] == [
        ("godunov", 1000), ("godunov", 2000), ("muscl", 1000), ("muscl", 2000),
        ("clawpack_fortran_burgers", 1000), ("clawpack_fortran_burgers", 2000)]
    assert all(r["cell_updates_per_s"] > 0 and r["steps"] >= 2 for r in records)


def test_fv_bench_time_to_error_interpolates_inside_the_series():
    errs, secs, t_target = bench._time_to_error(Flux(p=1.5, delta0=0.01), "godunov", {},
                                                (200, 400, 800, 1600), 1)
    assert np.all(np.diff(errs) < 0)  # refinement lowers the error
    if errs.min() <= bench.TARGET_ERROR <= errs.max():
        assert secs.min() <= t_target <= secs.max()
    else:
        assert np.isnan(t_target)
