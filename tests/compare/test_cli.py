"""The console script: registries listed, shock time delegated, bad input exits 2."""

import json

from compare.cli import main
from continuum.solve import SOLVERS
from lattice import INTEGRATORS


def test_cli_methods_lists_the_registries(capsys):
    assert main(["methods", "--json"]) == 0
    names = {row["name"] for row in json.loads(capsys.readouterr().out)}
    assert set(INTEGRATORS) | set(SOLVERS) <= names


def test_cli_shock_time_json(capsys):
    assert main(["shock-time", "--p", "3", "--delta0", "0.5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["T_s"] > 0 and out["degenerate"] is False


def test_cli_bad_input_exits_2_with_one_line(capsys):
    assert main(["shock-time", "--p", "-1", "--delta0", "0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "`p`" in err[0]
    assert main(["no-such-command"]) == 2
    assert main([]) == 2
