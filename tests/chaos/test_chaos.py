"""SIGKILL at random instants, two writers on one folder, the parent's death with workers
alive: what the outputs and the processes look like afterwards.

The fast suite runs a handful of trials; ``-m slow`` runs :data:`SLOW_TRIALS` kills of
``run`` and of ``sweep`` and a few of ``reproduce`` (the counts are stated in
docs/robustness.md).  Each trial kills the CLI at a random instant of a run (from start-up
to the last rename), so some land while it computes and some while it writes.
"""

from __future__ import annotations

import json
import os
import random
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: Files of one ``hertzshock run`` of the scenes below (no continuum: no scores figure),
#: its manifest included (written last: a folder without it is incomplete).
RUN_FILES = {"report.md", "report.html", "scores.json", "fields.nc", "scene.toml",
             "figures/profiles.png", ".hertzshock.json"}


def scene_text(name: str, sites: int, end: float) -> str:
    return (f'name = "{name}"\n[material]\np = 1.5\ndelta0 = 0.01\n[chain]\nsites = {sites}\n'
            f"[outputs]\nprofile_times = [{end / 2:g}, {end:g}]\n")


class Chaos:
    """Start the CLI, kill it, inspect what it left.

    Every child starts a new session (``start_new_session``), so every process it starts
    (pool workers, the fork server, the resource tracker, Dask's workers) carries its
    session id: :func:`session_processes` finds them after the child died, orphans
    included."""

    def __init__(self, tmp: Path):
        self.tmp = tmp
        self.children: list[subprocess.Popen] = []

    def start(self, *args, env=None) -> subprocess.Popen:
        environ = {**os.environ, "PYTHONPATH": str(ROOT), "TQDM_DISABLE": "1",
                   **(env or {})}
        proc = subprocess.Popen([sys.executable, "-m", "compare.cli", *map(str, args)],
                                cwd=self.tmp, env=environ, stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, start_new_session=True)
        self.children.append(proc)
        return proc

    def run(self, *args, timeout=600) -> subprocess.CompletedProcess:
        proc = self.start(*args)
        out, err = proc.communicate(timeout=timeout)
        return subprocess.CompletedProcess(proc.args, proc.returncode, out, err)

    def kill_after(self, proc: subprocess.Popen, seconds: float) -> bool:
        """SIGKILL ``proc`` after ``seconds`` (True) unless it ended first (False)."""
        try:
            proc.wait(timeout=seconds)
            return False
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGKILL)
            proc.wait()
            return True

    def cleanup(self):
        for proc in self.children:
            for pid in session_processes(proc.pid):
                with_suppressed_kill(pid)
            if proc.poll() is None:
                proc.kill()
                proc.wait()
            for stream in (proc.stdout, proc.stderr):
                if stream is not None:
                    stream.close()


def with_suppressed_kill(pid: int) -> None:
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass


def session_processes(sid: int) -> list[int]:
    """PIDs of the live (not zombie) processes of session ``sid``."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2:].split()
        state, session = fields[0], int(fields[3])
        if session == sid and state != "Z":
            found.append(int(entry.name))
    return found


def wait_for(predicate, timeout: float, step: float = 0.1) -> bool:
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(step)
    return predicate()


def staging(parent: Path) -> list[str]:
    return sorted(p.name for p in parent.iterdir() if ".staging-" in p.name)


def files(folder: Path) -> set[str]:
    return {p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file()}


def run_output(out: Path) -> str | None:
    """The scene whose complete ``hertzshock run`` output ``out`` holds (None: no
    folder); an AssertionError when it is incomplete or mixed."""
    if not out.exists():
        return None
    assert files(out) == RUN_FILES, f"incomplete or stale set: {sorted(files(out))}"
    name = (out / "scene.toml").read_text().split('"')[1]
    assert json.loads((out / "scores.json").read_text())["scene"] == name, "mixed set"
    assert f"hertzshock report: {name}" in (out / "report.html").read_text(), "mixed set"
    assert f"{name}" in (out / "report.md").read_text(), "mixed set"
    return name


@pytest.fixture
def chaos(tmp_path):
    c = Chaos(tmp_path)
    yield c
    c.cleanup()


SLOW_TRIALS = 50
#: Kills of ``reproduce --quick`` (minutes a run).
REPRODUCE_TRIALS = 10
#: Long enough to kill a sweep with its workers busy (each point about 10-20 s here).
SLOW_POINT = scene_text("slowpt", 3000, 20000.0)
SUMMARY = {"summary.csv", "summary.nc", "sweep.toml", "sweep.json", "report.md",
           "report.html"}


def _scenes(tmp: Path) -> list[Path]:
    paths = []
    for name, sites in (("alpha", 300), ("beta", 320)):
        path = tmp / f"{name}.toml"
        path.write_text(scene_text(name, sites, 400.0))
        paths.append(path)
    return paths


def _kill_runs(chaos, trials: int, seed: int) -> dict:
    tmp = chaos.tmp
    scenes = _scenes(tmp)
    out = tmp / "out"
    start = time.monotonic()
    done = chaos.run("run", scenes[0], "--out", out)
    assert done.returncode == 0, done.stderr
    duration = time.monotonic() - start
    assert run_output(out) == "alpha"
    rng = random.Random(seed)
    counts = {"killed": 0, "writing": 0, "finished": 0, "old": 0, "new": 0}
    previous = "alpha"
    for i in range(trials):
        scene = scenes[(i + 1) % 2]
        proc = chaos.start("run", scene, "--out", out, "--force")  # the other scene's
        killed = chaos.kill_after(proc, rng.uniform(0.0, 1.1 * duration))
        counts["killed" if killed else "finished"] += 1
        counts["writing"] += bool(killed and staging(tmp))  # killed with its staging folder
        assert killed or proc.returncode == 0, proc.stderr.read()  # finished: it succeeded
        found = run_output(out)  # complete, never mixed
        assert found in (previous, scene.stem)
        counts["old" if found == previous else "new"] += 1
        previous = found
        assert len(staging(tmp)) <= 1  # the last kill's at most: earlier ones were removed
    done = chaos.run("run", scenes[0], "--out", out, "--force")
    assert done.returncode == 0, done.stderr
    assert run_output(out) == "alpha"
    assert staging(tmp) == []
    return counts


def test_sigkill_of_run_leaves_the_old_or_the_new_report(chaos):
    counts = _kill_runs(chaos, 4, seed=1)
    assert counts["killed"] >= 1


@pytest.mark.slow
def test_sigkill_of_run_many_trials(chaos):
    counts = _kill_runs(chaos, SLOW_TRIALS, seed=2)
    print(f"run: {SLOW_TRIALS} trials: {counts}")
    assert counts["killed"] >= SLOW_TRIALS // 2


def _sweep_files(tmp: Path) -> Path:
    (tmp / "pt.toml").write_text(scene_text("pt", 200, 200.0))
    sweep = tmp / "sw.toml"
    sweep.write_text('name = "sw"\nbase = "pt.toml"\n[axes]\n'
                     '"material.p" = [1.5, 2.0, 2.5, 3.0]\n')
    return sweep


def _sweep_output(out: Path) -> int | None:
    """Points stored according to a complete, unmixed set of summaries (None: none yet)."""
    if not (out / "sweep.json").exists():
        assert not (files(out) & SUMMARY), f"summaries without sweep.json: {files(out)}"
        return None
    assert SUMMARY <= files(out), f"incomplete summaries: {sorted(files(out))}"
    stored = json.loads((out / "sweep.json").read_text())["stored"]
    rows = (out / "summary.csv").read_text().splitlines()[1:]
    assert sum(",ok," in row or ",error," in row for row in rows) == stored, "mixed set"
    for record in (out / "records").glob("*.json"):
        json.loads(record.read_text())  # every record complete
    return stored


def _kill_sweeps(chaos, trials: int, seed: int) -> dict:
    tmp = chaos.tmp
    sweep = _sweep_files(tmp)
    out = tmp / "out"
    start = time.monotonic()
    done = chaos.run("sweep", sweep, "--out", out, "--workers", "1")
    assert done.returncode == 0, done.stderr
    duration = time.monotonic() - start
    assert _sweep_output(out) == 4
    rng = random.Random(seed)
    counts = {"killed": 0, "writing": 0, "finished": 0}
    for _ in range(trials):
        stored = sorted((out / "records").glob("*.json"))
        for record in rng.sample(stored, k=min(2, len(stored))):
            record.unlink()  # up to two points to compute again
        proc = chaos.start("sweep", sweep, "--out", out, "--workers", "1")
        killed = chaos.kill_after(proc, rng.uniform(0.0, 1.1 * duration))
        counts["killed" if killed else "finished"] += 1
        counts["writing"] += bool(killed and staging(tmp))
        assert killed or proc.returncode == 0, proc.stderr.read()
        _sweep_output(out)
        assert len(staging(tmp)) <= 1
    done = chaos.run("sweep", sweep, "--out", out, "--workers", "1")
    assert done.returncode == 0, done.stderr
    assert _sweep_output(out) == 4
    assert staging(tmp) == []
    return counts


def test_sigkill_of_sweep_leaves_complete_summaries(chaos):
    counts = _kill_sweeps(chaos, 3, seed=3)
    assert counts["killed"] >= 1


@pytest.mark.slow
def test_sigkill_of_sweep_many_trials(chaos):
    counts = _kill_sweeps(chaos, SLOW_TRIALS, seed=4)
    print(f"sweep: {SLOW_TRIALS} trials: {counts}")
    assert counts["killed"] >= SLOW_TRIALS // 2


@pytest.mark.slow
def test_sigkill_of_reproduce_leaves_the_old_or_the_new_report(chaos):
    out = chaos.tmp / "out"
    start = time.monotonic()
    done = chaos.run("reproduce", "--quick", "--out", out, timeout=1800)
    assert done.returncode == 0, done.stderr
    duration = time.monotonic() - start
    expected = files(out) - {p for p in files(out) if p.startswith("sweeps/")}
    rng = random.Random(5)
    counts = {"killed": 0, "writing": 0, "finished": 0}
    for _ in range(REPRODUCE_TRIALS):
        stored = sorted(out.glob("sweeps/*/records/*.json"))
        for record in rng.sample(stored, k=min(3, len(stored))):
            record.unlink()
        proc = chaos.start("reproduce", "--quick", "--out", out)
        killed = chaos.kill_after(proc, rng.uniform(0.0, 1.1 * duration))
        counts["killed" if killed else "finished"] += 1
        counts["writing"] += bool(killed and staging(chaos.tmp))
        assert killed or proc.returncode == 0, proc.stderr.read()
        assert expected <= files(out)  # the complete report, old or new
        assert json.loads((out / "shock_times.json").read_text())["table"]
        assert len(staging(chaos.tmp)) <= 1
    done = chaos.run("reproduce", "--quick", "--out", out, timeout=1800)
    assert done.returncode == 0, done.stderr
    assert staging(chaos.tmp) == [] and staging(out / "sweeps") == []
    print(f"reproduce: {REPRODUCE_TRIALS} trials ({duration:.0f} s a run): {counts}")
    assert counts["killed"] >= 1


# -- one writer per folder ---------------------------------------------------------------
def _holder(chaos, *args) -> object:
    proc = chaos.start(*args)
    lock = chaos.tmp / ".out.lock"
    assert wait_for(lambda: lock.exists() and lock.read_text().strip() == str(proc.pid), 120)
    return proc


def test_a_second_writer_is_refused_naming_the_holder(chaos):
    (chaos.tmp / "slow.toml").write_text(SLOW_POINT)
    first = _holder(chaos, "run", "slow.toml", "--out", "out")
    second = chaos.run("run", "slow.toml", "--out", "out")
    assert second.returncode == 2
    lines = second.stderr.strip().splitlines()
    assert len(lines) == 1 and f"in use by process {first.pid}" in lines[0]
    first.send_signal(signal.SIGKILL)
    first.wait()
    # the kernel released the dead holder's lock: the next writer goes ahead
    third = chaos.start("run", "slow.toml", "--out", "out", "--dry-run")
    assert third.wait(timeout=120) == 0


def test_wait_waits_for_the_holder(chaos):
    (chaos.tmp / "slow.toml").write_text(SLOW_POINT)
    (chaos.tmp / "quick.toml").write_text(scene_text("quick", 200, 100.0))
    first = _holder(chaos, "run", "slow.toml", "--out", "out")
    second = chaos.start("run", "quick.toml", "--out", "out", "--wait")
    line = []
    reader = threading.Thread(target=lambda: line.append(second.stderr.readline()),
                              daemon=True)
    reader.start()
    reader.join(timeout=180)  # its first line: whom it waits for
    assert line and f"waiting for process {first.pid}" in line[0]
    assert second.poll() is None  # still waiting
    first.send_signal(signal.SIGKILL)
    first.wait()
    assert second.wait(timeout=300) == 0
    assert run_output(chaos.tmp / "out") == "quick"


# -- no orphans ----------------------------------------------------------------------------
@pytest.mark.parametrize("executor", [["--workers", "2"],
                                      ["--workers", "2", "--scheduler", "local"]],
                         ids=["pool", "dask-local"])
def test_no_process_outlives_a_killed_sweep(chaos, executor):
    (chaos.tmp / "slow.toml").write_text(SLOW_POINT)
    (chaos.tmp / "sw.toml").write_text('name = "sw"\nbase = "slow.toml"\n[axes]\n'
                                       '"material.p" = [1.5, 2.0, 2.5, 3.0]\n')
    proc = chaos.start("sweep", "sw.toml", "--out", "out", *executor)
    # the sweep's process and its two workers at least, busy on their points
    assert wait_for(lambda: len(session_processes(proc.pid)) >= 3, 180)
    time.sleep(3.0)
    before = session_processes(proc.pid)
    assert proc.poll() is None, proc.stderr.read()
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    gone = wait_for(lambda: not session_processes(proc.pid), 5.0)
    assert gone, f"alive 5 s after the kill: {session_processes(proc.pid)} of {before}"
