"""The benchmark entry point prints one JSON record per kernel with its target."""

import json

from benchmarks.continuum_bench import main


def test_bench_prints_json_lines(capsys):
    assert main(["--quick"]) == 0
    records = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert [r["bench"] for r in records] == ["shock_time", "characteristic_profile",
                                             "lax_oleinik"]
    assert all(isinstance(r["ok"], bool) for r in records)
    assert records[0]["ms_per_call"] > 0 and records[1]["points_per_s"] > 0
