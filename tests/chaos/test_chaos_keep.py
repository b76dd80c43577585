"""SIGKILL of a ``run --force`` into a folder holding a user's files, at random instants:
after every trial each of the user's files is still in the folder, at its place or in
the kept folder, byte for byte, whatever instant the kill hit (before the swap the old
folder is untouched; after it the files are hard links in the new folder, and a
swapped-out folder left by the kill gives back what it alone holds).

Each child runs in its own session so that nothing it starts outlives the test.
"""

from __future__ import annotations

import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
MANIFEST = ".hertzshock.json"

SCENE = ('name = "{name}"\n[material]\np = 1.5\ndelta0 = 0.01\n[chain]\nsites = {sites}\n'
         "[outputs]\nprofile_times = [200, 400]\n")
#: The user's files: notes at the top, a figure inside the report's figures folder and
#: a report.md of their own, which a new report takes the name of (so it is moved aside).
MINE = {"NOTES.txt": "my notes\n", "figures/mine.png": "my figure\n",
        "report.md": "my own report\n", "data/raw.csv": "1,2,3\n"}


def _cli(tmp: Path, *args) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "TQDM_DISABLE": "1"}
    return subprocess.Popen([sys.executable, "-m", "compare.cli", *map(str, args)], cwd=tmp,
                            env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True, start_new_session=True)


def _mine_survived(out: Path) -> list[str]:
    """The user's files not found in ``out`` (at their place or under a kept folder)."""
    found: dict[str, set[bytes]] = {}
    for path in out.rglob("*"):
        if path.is_file() and path.name != MANIFEST:
            rel = path.relative_to(out).as_posix()
            if rel.startswith("hertzshock-kept-"):
                rel = rel.split("/", 1)[1]
            found.setdefault(rel, set()).add(path.read_bytes())
    return [rel for rel, text in MINE.items() if text.encode() not in found.get(rel, set())]


def _kill_trials(tmp: Path, trials: int, seed: int) -> dict:
    scenes = []
    for name, sites in (("alpha", 300), ("beta", 320)):
        path = tmp / f"{name}.toml"
        path.write_text(SCENE.format(name=name, sites=sites))
        scenes.append(path)
    out = tmp / "out"
    start = time.monotonic()
    first = _cli(tmp, "run", scenes[0], "--out", out)
    assert first.wait(timeout=600) == 0, first.stderr.read()
    first.stderr.close()
    duration = time.monotonic() - start
    for rel, text in MINE.items():
        (out / rel).parent.mkdir(parents=True, exist_ok=True)
        (out / rel).write_text(text)
    rng = random.Random(seed)
    counts = {"killed": 0, "finished": 0}
    for i in range(trials):
        proc = _cli(tmp, "run", scenes[(i + 1) % 2], "--out", out, "--force")
        try:
            proc.wait(timeout=rng.uniform(0.3 * duration, 1.1 * duration))
            counts["finished"] += 1
            assert proc.returncode == 0, proc.stderr.read()
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
            counts["killed"] += 1
        finally:
            proc.stderr.close()
        assert _mine_survived(out) == [], f"trial {i}: lost {_mine_survived(out)}"
    last = _cli(tmp, "run", scenes[0], "--out", out, "--force")
    assert last.wait(timeout=600) == 0, last.stderr.read()
    last.stderr.close()
    assert _mine_survived(out) == []
    assert not [p.name for p in tmp.iterdir() if ".staging-" in p.name]
    return counts


def test_sigkill_of_a_forced_run_never_loses_the_users_files(tmp_path):
    counts = _kill_trials(tmp_path, 4, seed=3)
    assert counts["killed"] + counts["finished"] == 4


@pytest.mark.slow
def test_sigkill_of_a_forced_run_never_loses_the_users_files_many_trials(tmp_path):
    counts = _kill_trials(tmp_path, 40, seed=4)
    assert counts["killed"] >= 10
