"""The finite-volume benchmark prints one JSON record per (scheme, cells)."""

import json

from continuum.fv.bench import main


def test_fv_bench_prints_json_lines(capsys):
    assert main(["--quick"]) == 0
    records = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [(r["method"], r["cells"]) for r in records] == [
        ("godunov", 1000), ("godunov", 10000), ("muscl", 1000), ("muscl", 10000)]
    assert all(r["cell_updates_per_s"] > 0 and r["steps"] >= 2 for r in records)
