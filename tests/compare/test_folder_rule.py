"""The rule of every writer: nothing this program did not write is ever deleted.

A folder is replaced only if it is missing, empty or an earlier output of the same
command, as its manifest lists it (unchanged since written); anything else is refused,
naming what is in the way, unless ``--force``, which keeps the files of others where
they are, or moves them into ``hertzshock-kept-<time>/`` where a new file takes their
name. Each case is a user's folder built in a temporary directory; the assertions
compare its files byte for byte before and after.
"""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from compare import _io
from compare.cli import main

ROOT = Path(__file__).resolve().parents[2]

SCENE = """name = "rule"
[material]
p = 1.5
delta0 = 0.01
[chain]
sites = 120
[solvers.characteristics]
[outputs]
profile_times = [0.0, "0.3 Ts"]
"""

SWEEP = """name = "tiny"
base = "base.toml"
[axes]
"material.delta0" = [0.01, 0.02]
"""


def files(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` (relative path -> bytes), manifests left out."""
    return {p.relative_to(folder).as_posix(): p.read_bytes()
            for p in sorted(folder.rglob("*")) if p.is_file() and p.name != _io.MANIFEST}


def user_files(folder: Path, names: dict[str, str]) -> dict[str, bytes]:
    for rel, text in names.items():
        (folder / rel).parent.mkdir(parents=True, exist_ok=True)
        (folder / rel).write_text(text)
    return {rel: text.encode() for rel, text in names.items()}


def kept_folder(folder: Path) -> Path:
    (kept,) = [p for p in folder.iterdir() if p.name.startswith("hertzshock-kept-")]
    return kept


def survived(folder: Path, mine: dict[str, bytes]) -> bool:
    """Every one of the user's files is in ``folder``, at its place or in the kept folder,
    byte for byte."""
    now = files(folder)
    for rel, data in mine.items():
        aside = [v for k, v in now.items() if k.startswith("hertzshock-kept-")
                 and k.split("/", 1)[1] == rel]
        if now.get(rel) != data and data not in aside:
            return False
    return True


# -- the library rule --------------------------------------------------------------------
NEW = {"report.md": "# new\n", "figures/a.png": b"png", "scores.json": "{}\n"}


def test_an_earlier_output_of_the_same_kind_is_replaced_whole(tmp_path):
    out = tmp_path / "out"
    _io.write_folder(out, {**NEW, "old_only.txt": "old"}, kind="run")
    _io.write_folder(out, NEW, kind="run")
    assert files(out) == {"report.md": b"# new\n", "figures/a.png": b"png",
                          "scores.json": b"{}\n"}


def test_files_of_others_refuse_naming_them_and_nothing_changes(tmp_path):
    out = tmp_path / "proj"
    mine = user_files(out, {"thesis.tex": "t", "figures/plot1.png": "f", "report.md": "n"})
    with pytest.raises(_io.FolderNotOurs, match=r"3 entries hertzshock did not write "
                       r"\('figures/plot1.png', 'report.md', 'thesis.tex'\).*--force"):
        _io.write_folder(out, NEW, kind="sweep")
    assert files(out) == mine


def test_force_keeps_files_of_others_and_moves_those_in_the_way(tmp_path, caplog):
    out = tmp_path / "proj"
    mine = user_files(out, {"thesis.tex": "t", "figures/plot1.png": "f", "report.md": "n",
                            "notes/empty/.keep": ""})
    (out / "empty_dir").mkdir()
    _io.write_folder(out, NEW, kind="sweep", force=True)
    now = files(out)
    assert now["thesis.tex"] == b"t" and now["figures/plot1.png"] == b"f"
    assert now["report.md"] == b"# new\n"  # the new report, and the user's aside:
    assert (kept_folder(out) / "report.md").read_bytes() == b"n"
    assert (out / "empty_dir").is_dir() and survived(out, mine)
    text = caplog.text
    assert "kept 4 entries" in text and "moved 1 entry" in text and kept_folder(out).name in text


def test_a_file_edited_since_it_was_written_is_the_users(tmp_path):
    out = tmp_path / "out"
    _io.write_folder(out, NEW, kind="run")
    (out / "report.md").write_text("# my edits\n")
    with pytest.raises(_io.FolderNotOurs, match="'report.md'"):
        _io.write_folder(out, NEW, kind="run")
    _io.write_folder(out, NEW, kind="run", force=True)
    assert (kept_folder(out) / "report.md").read_text() == "# my edits\n"


def test_another_commands_output_needs_force_and_is_then_replaced(tmp_path):
    out = tmp_path / "out"
    _io.write_folder(out, {"report.md": "repro", "shock_times.json": "[]"}, kind="reproduce")
    with pytest.raises(_io.FolderNotOurs, match="holds the output of .*not of a converge"):
        _io.write_folder(out, NEW, kind="converge")
    _io.write_folder(out, NEW, kind="converge", force=True)
    assert files(out) == {"report.md": b"# new\n", "figures/a.png": b"png",
                          "scores.json": b"{}\n"}


def test_a_folder_without_manifest_is_not_ours_even_with_our_file_names(tmp_path):
    out = tmp_path / "out"
    mine = user_files(out, {"report.md": "mine", "scores.json": "mine too"})
    with pytest.raises(_io.FolderNotOurs):
        _io.write_folder(out, NEW, kind="run")
    _io.write_folder(out, NEW, kind="run", force=True)
    assert survived(out, mine)


def test_a_file_that_appears_while_the_folder_is_written_is_kept(tmp_path, monkeypatch):
    out = tmp_path / "out"
    _io.write_folder(out, NEW, kind="run")
    real = _io._swap

    def late(stage, target):  # the user saves a file just before the swap
        (target / "NOTES.txt").write_text("late notes")
        (target / "report.md").unlink()
        (target / "report.md").write_text("late edit")
        real(stage, target)

    monkeypatch.setattr(_io, "_swap", late)
    _io.write_folder(out, NEW, kind="run")
    assert (out / "NOTES.txt").read_text() == "late notes"
    assert (kept_folder(out) / "report.md").read_text() == "late edit"
    assert (out / "report.md").read_text() == "# new\n"


def test_staging_clean_up_removes_only_its_own_folders_exact_pattern(tmp_path):
    live = tmp_path / f".a.staging-5.staging-{os.getppid()}-abcd"  # a live writer of a.staging-5
    dead_other = tmp_path / ".a.staging-999999999-abc.bak"  # not a staging name of `a`
    dead = tmp_path / ".a.staging-999999999-abc"
    for folder in (live, dead_other, dead):
        folder.mkdir()
        (folder / "x").write_text("x")
    _io.write_folder(tmp_path / "a", NEW, kind="run")
    assert live.is_dir() and dead_other.is_dir() and not dead.exists()


def test_a_dead_writers_swapped_out_folder_gives_back_what_was_not_carried(tmp_path):
    out = tmp_path / "out"
    _io.write_folder(out, NEW, kind="run")
    dead = tmp_path / ".out.staging-999999999-abc"  # a previous folder, swapped out, killed
    _io.write_folder(dead, {"report.md": "old"}, kind="run")
    (dead / "only_copy.txt").write_text("the user's, one link")
    _io.write_folder(out, NEW, kind="run", force=True)
    assert (out / "only_copy.txt").read_text() == "the user's, one link"
    assert not dead.exists()


def test_check_folder_refuses_before_work_with_the_same_message(tmp_path):
    out = tmp_path / "proj"
    user_files(out, {"thesis.tex": "t"})
    with pytest.raises(_io.FolderNotOurs) as before:
        _io.check_folder(out, "run")
    with pytest.raises(_io.FolderNotOurs) as after:
        _io.write_folder(out, NEW, kind="run")
    assert str(before.value) == str(after.value)
    token = _io.FORCE.set(True)
    try:
        assert _io.check_folder(out, "run").foreign == ("thesis.tex",)
    finally:
        _io.FORCE.reset(token)


# -- every writer of the command line ------------------------------------------------------
@pytest.fixture()
def scene(tmp_path) -> Path:
    path = tmp_path / "scene.toml"
    path.write_text(SCENE)
    return path


def test_run_refuses_a_folder_with_the_users_notes_and_force_keeps_them(tmp_path, scene,
                                                                       capsys):
    out = tmp_path / "res"
    assert main(["run", str(scene), "--out", str(out)]) == 0
    mine = user_files(out, {"NOTES.txt": "my notes"})
    capsys.readouterr()
    assert main(["run", str(scene), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "NOTES.txt" in err and "--force" in err and len(err.strip().splitlines()) == 1
    assert main(["run", str(scene), "--out", str(out), "--force"]) == 0
    assert "kept 1 entry" in capsys.readouterr().err
    assert survived(out, mine) and (out / "report.md").is_file()


def test_sweep_into_a_thesis_folder_refuses_before_computing_and_force_keeps_it(
        tmp_path, scene, capsys):
    (tmp_path / "base.toml").write_text(SCENE.replace('[outputs]\nprofile_times = [0.0, '
                                                      '"0.3 Ts"]', '[outputs]\nshock_time '
                                                      '= "predicted"'))
    (tmp_path / "tiny.toml").write_text(SWEEP)
    proj = tmp_path / "proj"
    mine = user_files(proj, {"thesis.tex": "t", "figures/plot1.png": "f", "report.md": "n"})
    args = ["sweep", str(tmp_path / "tiny.toml"), "--out", str(proj), "--workers", "1"]
    assert main(args) == 2
    assert "thesis.tex" in capsys.readouterr().err
    assert files(proj) == mine and not (proj / "records").exists()  # nothing computed
    assert main([*args, "--force"]) == 0
    assert survived(proj, mine) and (proj / "sweep.json").is_file()
    assert (kept_folder(proj) / "report.md").read_text() == "n"
    capsys.readouterr()
    assert main([*args, "--force"]) == 0  # again: the kept files stay kept
    assert survived(proj, mine)


def test_plot_into_a_folder_of_others_refuses_and_force_keeps_them(tmp_path, scene, capsys):
    o1 = tmp_path / "o1"
    assert main(["run", str(scene), "--out", str(o1)]) == 0
    proj2 = tmp_path / "proj2"
    mine = user_files(proj2, {"thesis.tex": "t", "scores.json": "{\"mine\": 1}"})
    assert main(["plot", str(o1), "--out", str(proj2)]) == 2
    assert files(proj2) == mine
    assert main(["plot", str(o1), "--out", str(proj2), "--force"]) == 0
    assert survived(proj2, mine) and (proj2 / "report.md").is_file()


def test_reproduce_report_keeps_a_users_run_folder_inside_it(tmp_path, scene):
    """`make demo`, `run fig1b --out out/fig1b`, notes in it, `make demo` again (the
    report's writer; the slow test runs the real `make demo` twice)."""
    from compare.report import write_reproduce_report

    out = tmp_path / "out"
    write_reproduce_report([], [], out)
    assert main(["run", str(scene), "--out", str(out / "fig1b")]) == 0
    notes = user_files(out / "fig1b", {"NOTES.txt": "notes"})
    before = files(out / "fig1b")
    with pytest.raises(_io.FolderNotOurs, match="'fig1b/"):
        write_reproduce_report([], [], out)
    token = _io.FORCE.set(True)
    try:
        write_reproduce_report([], [], out)
        write_reproduce_report([], [], out)
    finally:
        _io.FORCE.reset(token)
    assert files(out / "fig1b") == before and survived(out / "fig1b", notes)


@pytest.mark.slow
def test_make_demo_twice_keeps_the_users_folder_in_out(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cli = [sys.executable, "-m", "compare.cli"]
    out = tmp_path / "out"
    demo = [*cli, "reproduce", "--quick", "--out", str(out), "--force", "-q"]
    subprocess.run(demo, check=True, env=env, cwd=tmp_path, timeout=900)
    subprocess.run([*cli, "run", "fig1b", "--out", str(out / "fig1b"), "-q"], check=True,
                   env=env, cwd=tmp_path, timeout=900)
    notes = user_files(out / "fig1b", {"NOTES.txt": "notes"})
    before = files(out / "fig1b")
    subprocess.run(demo, check=True, env=env, cwd=tmp_path, timeout=900)
    assert files(out / "fig1b") == before and survived(out / "fig1b", notes)
    assert (out / "report.md").is_file()


def test_demo_has_its_own_default_folder():
    from compare.cli import parser

    assert parser().parse_args(["demo"]).out == "out/demo"


# -- plot takes the folder's lock ----------------------------------------------------------
def test_plot_refuses_a_folder_another_process_is_writing(tmp_path, scene, capsys):
    out = tmp_path / "x"
    assert main(["run", str(scene), "--out", str(out)]) == 0
    before = files(out)
    holder = subprocess.Popen(
        [sys.executable, "-c", "import sys, time; from compare._io import lock_folder\n"
         f"with lock_folder({str(out)!r}):\n print('held', flush=True); time.sleep(30)"],
        stdout=subprocess.PIPE, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        assert holder.stdout.readline().strip() == "held"
        capsys.readouterr()
        assert main(["plot", str(out)]) == 2
        err = capsys.readouterr().err
        assert f"in use by process {holder.pid}" in err
        assert files(out) == before
    finally:
        holder.kill()
        holder.communicate()
    assert main(["plot", str(out)]) == 0  # the holder gone: plot runs


def test_plot_waits_for_the_writer_with_wait(tmp_path, scene):
    out = tmp_path / "x"
    assert main(["run", str(scene), "--out", str(out)]) == 0
    released = threading.Event()

    def hold():
        with _io.lock_folder(out):
            time.sleep(1.0)
            released.set()

    # flock is per open file description: another thread's lock blocks this one too
    thread = threading.Thread(target=hold)
    thread.start()
    time.sleep(0.2)
    assert main(["plot", str(out), "--wait"]) == 0
    assert released.is_set()
    thread.join()


def plot_while(writer_args: list[str], out: Path) -> None:
    """Run the writer in a child and `plot out` in a loop until it ends: the writer
    succeeds and every plot either redraws (exit 0) or is refused by the lock (2)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cli = [sys.executable, "-m", "compare.cli"]
    writer = subprocess.Popen([*cli, *writer_args], env=env, stderr=subprocess.PIPE, text=True)
    codes = []
    while writer.poll() is None:
        codes.append(subprocess.run([*cli, "plot", str(out), "-q"], env=env,
                                    capture_output=True).returncode)
    _, err = writer.communicate()
    assert writer.returncode == 0, err
    assert set(codes) <= {0, 2}


def test_run_force_then_plot_race_never_undoes_the_run(tmp_path, scene):
    """`run --force` of another scene into X while `plot X` loops: X ends with the run's
    scene, never the redrawn old one (plot holds the lock, or is refused)."""
    other = tmp_path / "other.toml"
    other.write_text(SCENE.replace('name = "rule"', 'name = "other"'))
    out = tmp_path / "x"
    assert main(["run", str(scene), "--out", str(out)]) == 0
    plot_while(["run", str(other), "--out", str(out), "--force", "--wait", "-q"], out)
    assert 'name = "other"' in (out / "scene.toml").read_text()


def test_sweep_then_plot_race_loses_no_record(tmp_path):
    """`plot DIR` in a loop while a sweep writes DIR: every record stays (plot is refused
    while the sweep holds the lock, or redraws a finished folder)."""
    (tmp_path / "base.toml").write_text('[outputs]\nshock_time = "predicted"\n')
    sweep = tmp_path / "sw.toml"
    sweep.write_text('name = "sw"\nbase = "base.toml"\n[axes]\n'
                     '"material.p" = [1.5, 1.6, 1.7, 1.8, 1.9, 2.0, 2.1, 2.2]\n')
    out = tmp_path / "out"
    assert main(["sweep", str(sweep), "--out", str(out), "--workers", "1", "-q"]) == 0
    for record in (out / "records").glob("*.json"):
        record.unlink()  # the sweep computes them all again while plot loops
    plot_while(["sweep", str(sweep), "--out", str(out), "--workers", "1", "--wait", "-q"], out)
    assert len(list((out / "records").glob("*.json"))) == 8


# -- single files: the benchmarks' report -------------------------------------------------
def test_check_file_refuses_a_file_it_did_not_write_and_force_moves_it_aside(tmp_path):
    path = tmp_path / "bench.json"
    path.write_text("my own results")
    with pytest.raises(_io.FolderNotOurs, match="not written by hertzshock"):
        _io.check_file(path, lambda data: False)
    assert path.read_text() == "my own results"
    _io.check_file(path, lambda data: True)  # ours: nothing to do
    assert path.read_text() == "my own results"
    _io.check_file(path, lambda data: False, force=True)
    (aside,) = [p for p in tmp_path.iterdir() if p.name.startswith("bench.json.hertzshock-kept")]
    assert aside.read_text() == "my own results" and not path.exists()


def test_bench_refuses_to_overwrite_a_users_file_before_running(tmp_path, capsys):
    from benchmarks import run as bench

    out = tmp_path / "bench.json"
    out.write_text("thesis data")
    assert bench.main(["--out", str(out)]) == 2  # refused before any benchmark runs
    assert "not written by hertzshock" in capsys.readouterr().err
    assert out.read_text() == "thesis data"
    (tmp_path / "bench-lattice.jsonl").write_text("not json lines")
    out.write_text('{"rows": [], "summary": "", "machine": {}}')
    with pytest.raises(_io.FolderNotOurs, match="bench-lattice.jsonl"):
        bench.check_outputs(out, force=False)


@pytest.mark.parametrize("manifest", ["[]", '{"computed": "many"}'])
def test_plot_of_a_sweep_folder_with_a_bad_sweep_json_is_one_line(tmp_path, capsys, manifest):
    (tmp_path / "base.toml").write_text('[outputs]\nshock_time = "predicted"\n')
    sweep = tmp_path / "sw.toml"
    sweep.write_text('name = "sw"\nbase = "base.toml"\n[axes]\n"material.p" = [1.5, 2.0]\n')
    out = tmp_path / "out"
    assert main(["sweep", str(sweep), "--out", str(out), "--workers", "1", "-q"]) == 0
    (out / "sweep.json").write_text(manifest)
    capsys.readouterr()
    assert main(["plot", str(out), "--out", str(tmp_path / "again")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "sweep.json" in err[0] and "Traceback" not in err[0]


def test_a_hidden_file_inside_a_carried_tree_is_kept_but_not_a_temporary_one(tmp_path):
    out = tmp_path / "out"
    _io.write_folder(out, NEW, keep=("records",), kind="sweep")
    (out / "records").mkdir()
    (out / "records" / "r.json").write_text("{}")
    (out / "records" / ".my-notes").write_text("mine")
    (out / "records" / ".r.json.abcd1234.json").write_text("half")  # a killed write's
    _io.write_folder(out, NEW, keep=("records",), kind="sweep")
    assert sorted(p.name for p in (out / "records").iterdir()) == [".my-notes", "r.json"]


def test_a_file_named_like_another_writers_lock_is_carried_over_not_deleted(tmp_path):
    out = tmp_path / "out"
    _io.write_folder(out, NEW, kind="run")
    (out / ".project.lock").write_text("the user's, or a live writer's lock")
    _io.write_folder(out, NEW, kind="run")  # no refusal: a lock beside a folder inside
    assert (out / ".project.lock").read_text() == "the user's, or a live writer's lock"
