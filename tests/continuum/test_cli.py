"""The ``python -m continuum.shock_time`` entry point."""

import json
import subprocess
import sys

import pytest

from continuum import Flux, Sech, shock_time
from continuum.shock_time import main


def test_cli_json_output_parses(capsys):
    assert main(["--p", "1.5", "--delta0", "0.001", "--eps", "0.5", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    ref = shock_time(Flux(p=1.5, delta0=0.001), Sech()).time
    assert record["T_s"] == pytest.approx(ref, rel=1e-15)
    assert record["t_s"] == pytest.approx(ref / 0.5, rel=1e-15)
    assert record["degenerate"] is False and record["x0"] > 0


def test_cli_reports_degeneracy_and_theta(capsys):
    assert main(["--p", "0.5", "--delta0", "0", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["degenerate"] is True and "tail-dominated" in record["reason"]
    assert main(["--p", "0.5", "--delta0", "0", "--theta", "0.01"]) == 0
    out = capsys.readouterr().out
    assert "T_s = 1.88571" in out and "degenerate: yes" in out


def test_cli_linear_prints_null_time(capsys):
    assert main(["--p", "1", "--delta0", "0.01", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["T_s"] is None


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--p", "-1", "--delta0", "0"], "`p` must be positive"),
        (["--delta0", "0"], "required: --p"),
        (["--p", "x", "--delta0", "0"], "invalid float value"),
        (["--p", "1.5", "--delta0", "0", "--theta", "2"], "`theta` must satisfy"),
        (["--p", "1.5", "--delta0", "0", "--eps", "0"], "`eps` must be positive"),
        (["--p", "1.5", "--delta0", "0", "--direction", "3"], "`direction` must be one of"),
    ],
)
def test_cli_bad_input_returns_2_with_one_line(capsys, argv, needle):
    assert main(argv) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0]


def test_cli_runs_as_module():
    ok = subprocess.run([sys.executable, "-m", "continuum.shock_time", "--p", "1.5",
                         "--delta0", "0", "--json"], capture_output=True, text=True, check=False)
    assert ok.returncode == 0 and ok.stderr == ""
    assert json.loads(ok.stdout)["T_s"] == pytest.approx(47.0673084819, rel=1e-10)
    bad = subprocess.run([sys.executable, "-m", "continuum.shock_time", "--p", "0"],
                         capture_output=True, text=True, check=False)
    assert bad.returncode == 2 and len(bad.stderr.strip().splitlines()) == 1
