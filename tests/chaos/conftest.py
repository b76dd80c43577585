"""Shared by the chaos tests: the CLI in a child process of its own session, killed at
will, and checks that an output folder is one complete output set.

Every child starts a new session (``start_new_session``), so every process it starts
(pool workers, the fork server, the resource tracker, Dask's workers) carries its
session id: :func:`session_processes` finds them after the child died, orphans
included.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: Files of one ``hertzshock run`` of the scenes below (no continuum: no scores figure).
RUN_FILES = {"report.md", "report.html", "scores.json", "fields.nc", "scene.toml",
             "figures/profiles.png"}


def scene_text(name: str, sites: int, end: float) -> str:
    return (f'name = "{name}"\n[material]\np = 1.5\ndelta0 = 0.01\n[chain]\nsites = {sites}\n'
            f"[outputs]\nprofile_times = [{end / 2:g}, {end:g}]\n")


class Chaos:
    """Start the CLI, kill it, inspect what it left."""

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
