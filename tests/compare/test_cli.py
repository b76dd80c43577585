"""The console script: every subcommand, its help, logging, the output folder guard.

``hertzshock`` is the project's one argument parser (``compare.cli``): the shock-time
command, the demo and the ``benchmarks`` tools are its subcommands.
"""

import json
import logging
import re
import sys
from pathlib import Path

import pytest

import benchmarks
from compare import cli
from compare.cli import main
from compare.scene import Scene, builtin_scenes
from continuum import Flux, Sech, shock_time
from continuum.solve import SOLVERS
from lattice import INTEGRATORS

ROOT = Path(__file__).resolve().parents[2]
TOOLS = sorted(benchmarks.TOOLS)
COMMANDS = ["reproduce", "run", "converge", "work-precision", "sweep", "methods",
            "shock-time", "demo", "bench"]
SCENE = ('[material]\np = 1.5\ndelta0 = {d0}\n[solvers.characteristics]\n'
         '[outputs]\nprofile_times = [0.0, "0.5 Ts"]\nscores = ["l1"]\n')


def _help(capsys, argv):
    assert main([*argv, "--help"]) == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    return captured.out


# -- help, version ---------------------------------------------------------------------------
def test_version(capsys):
    assert main(["--version"]) == 0
    assert re.fullmatch(r"hertzshock \S+\n", capsys.readouterr().out)


@pytest.mark.parametrize("argv", [[], *([c] for c in COMMANDS),
                                  *(["bench", t] for t in TOOLS)])
def test_every_help_works_names_hertzshock_and_is_plain_text(capsys, argv):
    text = _help(capsys, argv)
    assert text.startswith(f"usage: {' '.join(['hertzshock', *argv])} "), text[:200]
    assert "python -m" not in text and "benchmarks/run.py" not in text
    for markup in ("``", ":func:", ":class:", ":mod:", ":data:", ":math:"):
        assert markup not in text, (markup, text)
    assert not re.search(r"^\s*\.\. \w+::", text, re.M)  # no directives


@pytest.mark.parametrize("command", [c for c in COMMANDS if c != "bench"])
def test_json_is_documented_wherever_it_is_offered(capsys, command):
    text = _help(capsys, [command])
    block = re.search(r"^ +--json +(.*?)(?=^ +-|^\S|\Z)", text, re.M | re.S)
    words = " ".join(block.group(1).split())
    assert words.startswith("print ") and "as JSON on stdout" in words, text


def test_top_help_lists_every_command(capsys):
    text = _help(capsys, [])
    assert all(re.search(rf"^\s+{c}\s", text, re.M) for c in COMMANDS)
    bench = _help(capsys, ["bench"])
    assert all(re.search(rf"^\s+{t}\s+\S", bench, re.M) for t in TOOLS)


def test_plain_strips_rst():
    assert cli.plain("``x`` and :func:`~a.b` then `y`::\n\n.. math::\n  z") == \
        "x and a.b then y:\n\n  z"


# -- methods, run --list ---------------------------------------------------------------------
def test_cli_methods_lists_the_registries(capsys):
    assert main(["methods", "--json"]) == 0
    names = {row["name"] for row in json.loads(capsys.readouterr().out)}
    assert set(INTEGRATORS) | set(SOLVERS) <= names


def test_run_list_names_every_builtin_scene_one_line_each(capsys):
    assert main(["run", "--list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == builtin_scenes()
    for line in lines:
        name = line.split()[0]
        assert line.endswith(Scene.load(name).description)
    assert main(["run", "--list", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["name"] for r in rows] == builtin_scenes() and all(r["description"] for r in rows)


# -- shock-time ------------------------------------------------------------------------------
def test_shock_time_json(capsys):
    assert main(["shock-time", "--p", "1.5", "--delta0", "0.001", "--eps", "0.5",
                 "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    ref = shock_time(Flux(p=1.5, delta0=0.001), Sech()).time
    assert record["T_s"] == pytest.approx(ref, rel=1e-15)
    assert record["t_s"] == pytest.approx(ref / 0.5, rel=1e-15)
    assert record["degenerate"] is False and record["x0"] > 0


def test_shock_time_degeneracy_theta_and_linear(capsys):
    assert main(["shock-time", "--p", "0.5", "--delta0", "0", "--json"]) == 0
    record = json.loads(capsys.readouterr().out)
    assert record["degenerate"] is True and "tail-dominated" in record["reason"]
    assert main(["shock-time", "--p", "0.5", "--delta0", "0", "--theta", "0.01"]) == 0
    out = capsys.readouterr().out
    assert "T_s = 1.88571" in out and "degenerate: yes" in out
    assert main(["shock-time", "--p", "1", "--delta0", "0.01", "--json"]) == 0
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
def test_shock_time_bad_input_exits_2_with_one_line(capsys, argv, needle):
    assert main(["shock-time", *argv]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0] and lines[0].startswith("hertzshock")


def test_cli_bad_input_exits_2_with_one_line(capsys):
    assert main(["no-such-command"]) == 2
    assert main([]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 2 and all(line.startswith("hertzshock: error: ") for line in err)


# -- run, --out, -v / -q ---------------------------------------------------------------------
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


def test_cli_run_writes_a_report_and_overwrites_only_the_same_scene(tmp_path, capsys):
    scene, other, out = tmp_path / "s.toml", tmp_path / "other.toml", tmp_path / "out"
    scene.write_text(SCENE.format(d0=0.01))
    other.write_text('name = "other"\n' + SCENE.format(d0=0.02))
    assert main(["run", str(scene), "--out", str(out), "--json", "-vv"]) == 0
    captured = capsys.readouterr()
    summary = json.loads(captured.out)
    names = {p.split("/")[-1] for p in summary["written"]}
    assert {"report.md", "report.html", "scores.json", "fields.nc", "scene.toml"} <= names
    assert summary["replaced"] is None
    assert "hertzshock: running scene scene into" in captured.err  # -v: INFO messages
    assert re.search(r"^hertzshock: total: \d", captured.err, re.M)
    assert re.search(r"^hertzshock: characteristics: FieldStats\(", captured.err, re.M)
    before = (out / "scene.toml").read_text()

    # another scene: refused before any work, the report untouched
    assert main(["run", str(other), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "holds the report of another scene (scene)" in err[0]
    assert "--force" in err[0] and (out / "scene.toml").read_text() == before

    # the same scene again: overwritten, and said so
    assert main(["run", str(scene), "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert captured.out.strip().endswith("(overwrote same scene)") and captured.err == ""
    assert (out / "scene.toml").read_text() == before


def test_cli_run_refuses_a_folder_of_other_files_unless_forced(tmp_path, capsys):
    from compare._io import write_folder

    out = tmp_path / "out"
    out.mkdir()
    (out / ".out2.lock").write_text("")  # another writer's lock does not count
    assert cli._same_scene(out, Scene.load("fig1b"), force=False) is None
    (out / "notes.txt").write_text("mine")
    assert main(["run", "fig1b", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "1 entry hertzshock did not write ('notes.txt')" in err
    assert len(err.splitlines()) == 1
    # files of others are no report: --force keeps them (write_folder), replaces nothing
    assert cli._same_scene(out, Scene.load("fig1b"), force=True) is None
    (out / "scene.toml").write_text(Scene.load("fig1b").to_toml())  # by hand: not ours
    assert cli._same_scene(out, Scene.load("fig1b"), force=False) is None
    (out / "notes.txt").unlink()
    (out / "scene.toml").unlink()
    write_folder(out, {"scene.toml": Scene.load("fig1b").to_toml()}, kind="run")
    assert cli._same_scene(out, Scene.load("fig1b"), force=False) == "same scene"
    with pytest.raises(ValueError, match=r"another scene \(fig1b\).*--force"):
        cli._same_scene(out, Scene.load("fig1c"), force=False)


def test_quiet_prints_no_summary_and_logging_is_restored(tmp_path, capsys):
    logger = logging.getLogger("compare")
    level, handlers = logger.level, list(logger.handlers)
    assert main(["demo", "--help"]) == 0 and "-q, --quiet" in capsys.readouterr().out
    assert main(["methods", "-q"]) == 0
    assert capsys.readouterr() == ("", "")
    assert main(["-q", "methods", "--json"]) == 0  # --json output is the result: kept
    assert json.loads(capsys.readouterr().out)
    assert logger.level == level and logger.handlers == handlers


def test_verbose_shows_library_log_messages(monkeypatch, capsys):
    def fake(args):
        logging.getLogger("lattice.simulate").info("from the library")
        logging.getLogger("continuum.solve").debug("detail")
        return 0

    monkeypatch.setattr(cli, "_methods", fake)
    for argv, shown in ((["methods"], []), (["-v", "methods"], ["from the library"]),
                        (["methods", "-vv"], ["from the library", "detail"]),
                        (["methods", "-q"], [])):
        assert main(argv) == 0
        lines = capsys.readouterr().err.splitlines()
        assert lines == [f"hertzshock: {m}" for m in shown], argv


# -- bench -----------------------------------------------------------------------------------
def test_bench_without_the_benchmarks_package_says_so_in_one_line(monkeypatch, capsys):
    monkeypatch.setitem(sys.modules, "benchmarks", None)  # as in an installed wheel
    assert main(["bench", "lattice", "--quick"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("hertzshock bench: error: the benchmarks "
                                               "package is not available")
    assert main(["bench", "--help"]) == 0
    assert "not available" in capsys.readouterr().out


def test_bench_runs_a_tool(capsys, monkeypatch):
    from benchmarks import continuum_bench

    monkeypatch.setattr(continuum_bench, "run", lambda quick: [{"bench": "x", "quick": quick}])
    assert main(["bench", "continuum", "--quick"]) == 0
    assert json.loads(capsys.readouterr().out) == {"bench": "x", "quick": True}


# -- one parser, tools out of the library ----------------------------------------------------
def test_one_argument_parser_and_no_file_loading_in_tests():
    library = [p for pkg in ("lattice", "continuum", "compare")
               for p in (ROOT / pkg).rglob("*.py")]
    parsers = [p.relative_to(ROOT).as_posix() for p in library
               if re.search(r"^\s*(import argparse|from argparse)", p.read_text(), re.M)]
    assert parsers == ["compare/cli.py"]
    mains = [p.relative_to(ROOT).as_posix() for p in library
             if p.name == "__main__.py" or "__name__ ==" in p.read_text()]
    assert mains == ["compare/cli.py"]
    code = [*library, *(ROOT / "benchmarks").glob("*.py")]
    assert not [p for p in code if re.search(r"ArgumentParser\.\w+\s*=", p.read_text())]
    printing = [p.relative_to(ROOT).as_posix() for p in library
                if re.search(r"^\s*print\(", p.read_text(), re.M)]
    assert printing == ["compare/cli.py"]  # the library logs; only the CLI prints
    loader = "spec_from_" + "file_location"
    assert not [p for p in (ROOT / "tests").rglob("*.py") if loader in p.read_text()]
    assert not [p for pkg in ("lattice", "continuum", "compare")
                for p in (ROOT / pkg).rglob("*bench*.py")]


def test_cli_sweep_replaces_its_summaries_and_says_so(tmp_path, capsys):
    (tmp_path / "base.toml").write_text('[outputs]\nshock_time = "predicted"\n')
    sweep = tmp_path / "sw.toml"
    sweep.write_text('name = "sw"\nbase = "base.toml"\n[axes]\n"material.p" = [1.5, 2.0]\n')
    out = tmp_path / "out"
    assert main(["sweep", str(sweep), "--out", str(out), "--workers", "1"]) == 0
    assert "replaced" not in capsys.readouterr().out  # a new folder: nothing replaced
    (out / "summary.csv").write_text("stale: not the one hertzshock wrote")
    assert main(["sweep", str(sweep), "--out", str(out), "--workers", "1"]) == 2
    assert "'summary.csv'" in capsys.readouterr().err  # an edited summary is the user's
    (out / "summary.csv").unlink()
    assert main(["sweep", str(sweep), "--out", str(out), "--workers", "1"]) == 0
    line = capsys.readouterr().out.strip()
    assert "2 reused" in line and line.endswith("; replaced the previous summaries"), line
    assert (out / "sweep.json").is_file() and (out / "summary.csv").is_file()
