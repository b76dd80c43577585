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


def test_cli_run_bad_scene_is_one_line_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[material]\np = 1.5\nq = 2\n")
    assert main(["run", str(bad), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bad.toml" in err[0] and "`q`" in err[0] and "allowed" in err[0]
    assert not (tmp_path / "out").exists()


def test_cli_run_dry_run_prints_the_plan_and_runs_nothing(capsys):
    assert main(["run", "fig1b", "--dry-run", "--json"]) == 0
    lines = json.loads(capsys.readouterr().out)
    assert any(line.startswith("lattice:") for line in lines)
    assert any("predicted shock time" in line for line in lines)


def test_cli_run_writes_a_report(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text('[material]\np = 1.5\ndelta0 = 0.01\n[solvers.characteristics]\n'
                     '[outputs]\nprofile_times = [0.0, "0.5 Ts"]\nscores = ["l1"]\n')
    assert main(["run", str(scene), "--out", str(tmp_path / "out"), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    names = {p.split("/")[-1] for p in summary["written"]}
    assert {"report.md", "report.html", "scores.json", "fields.nc", "scene.toml"} <= names
