"""SIGTERM, SIGHUP and SIGINT stop a command cleanly: exit code 128 + the signal, one
line on stderr and no traceback, finished work kept, a sweep's summaries agreeing with
its records, no staging folder, and no process of the command's session left.

Every child starts in a session of its own (its processes are found afterwards, see
test_chaos.py) with the three signals at their defaults and unblocked, as a shell starts
a command: a test runner's worker may hand them down ignored or blocked (both survive
exec), and then the signal would never arrive.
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

from tests.chaos.test_chaos import (
    SLOW_POINT,
    run_output,
    scene_text,
    session_processes,
    staging,
    wait_for,
    with_suppressed_kill,
)

ROOT = Path(__file__).resolve().parents[2]
SIGNALS = {"SIGTERM": signal.SIGTERM, "SIGHUP": signal.SIGHUP, "SIGINT": signal.SIGINT}
#: Seconds after the command's exit within which its session must be empty; and after
#: the signal, within which its workers must be gone (stated bound: 2 s, measured in
#: docs/robustness.md; the margin is for a loaded machine).
GONE_SECONDS = 5.0
#: A sweep of 140 points of 0.1-0.5 s each: far more than finish before the signal.
MANY = ('name = "many"\nbase = "fig3a"\n[axes]\n'
        '"material.p" = [1.5, 1.75, 2.0, 2.5, 3.0, 3.5, 4.0]\n'
        '"material.delta0" = { log = [1e-3, 1e-2], num = 20 }\n')


def _as_from_a_shell(ignore=()):
    def prepare():
        for signum in SIGNALS.values():
            signal.signal(signum, signal.SIG_IGN if signum in ignore else signal.SIG_DFL)
        signal.pthread_sigmask(signal.SIG_UNBLOCK, set(SIGNALS.values()))
    return prepare


class Child:
    """One command line in a session of its own; killed with its session at the end."""

    def __init__(self, tmp: Path, *args, ignore=(), root: Path = ROOT):
        env = {**os.environ, "PYTHONPATH": str(root), "TQDM_DISABLE": "1"}
        self.proc = subprocess.Popen([sys.executable, "-m", "compare.cli", *map(str, args)],
                                     cwd=tmp, env=env, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True,
                                     start_new_session=True,
                                     preexec_fn=_as_from_a_shell(ignore))

    def signal(self, signum, group=False):
        self.sent = time.monotonic()
        if group:  # as a terminal does: the whole foreground process group
            os.killpg(self.proc.pid, signum)
        else:
            self.proc.send_signal(signum)

    def finish(self, timeout=600):
        out, err = self.proc.communicate(timeout=timeout)
        return self.proc.returncode, out, err

    def cleanup(self):
        for pid in session_processes(self.proc.pid):
            with_suppressed_kill(pid)
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()


@pytest.fixture
def children():
    started = []

    def start(*args, **kwargs):
        child = Child(*args, **kwargs)
        started.append(child)
        return child

    yield start
    for child in started:
        child.cleanup()


def worker_processes(main: int) -> set[int]:
    """The live worker processes of the command ``main``: those the fork server forked
    (pool workers; their parent is not ``main``) and Dask's spawned ones; not the fork
    server, the resource tracker or the reaper, which end with ``main``."""
    found = set()
    for pid in session_processes(main):
        try:
            stat = Path(f"/proc/{pid}/stat").read_text()
            cmdline = Path(f"/proc/{pid}/cmdline").read_bytes()
        except OSError:
            continue
        ppid = int(stat[stat.rindex(")") + 2:].split()[1])
        if pid != main and (ppid != main or b"spawn_main" in cmdline):
            found.add(pid)
    return found


def _one_clean_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert "Traceback" not in err and len(lines) == 1, err
    assert lines[0].startswith("hertzshock: ")
    return lines[0]


def _said(signum) -> str:
    if signum == signal.SIGINT:
        return "interrupted"
    return f"stopped by {signal.Signals(signum).name}"


def _session_empty(child: Child) -> None:
    gone = wait_for(lambda: not session_processes(child.proc.pid), GONE_SECONDS)
    assert gone, f"alive {GONE_SECONDS} s after the exit: {session_processes(child.proc.pid)}"


def _lock_held(tmp: Path, child: Child) -> bool:
    lock = tmp / ".out.lock"
    try:
        return lock.read_text().strip() == str(child.proc.pid)
    except OSError:
        return False


# -- run ------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", list(SIGNALS))
def test_a_signal_stops_run_while_it_computes(children, tmp_path, name):
    signum = SIGNALS[name]
    (tmp_path / "quick.toml").write_text(scene_text("quick", 200, 100.0))
    (tmp_path / "slow.toml").write_text(SLOW_POINT)
    first = children(tmp_path, "run", "quick.toml", "--out", "out")
    assert first.finish()[0] == 0
    child = children(tmp_path, "run", "slow.toml", "--out", "out", "--force")
    assert wait_for(lambda: _lock_held(tmp_path, child), 300)  # planned, computing
    time.sleep(1.0)
    assert child.proc.poll() is None
    child.signal(signum)
    code, _, err = child.finish()
    assert code == 128 + signum
    assert _one_clean_line(err) == f"hertzshock: {_said(signum)}"
    assert run_output(tmp_path / "out") == "quick"  # the previous report, complete
    assert staging(tmp_path) == [] and not (tmp_path / ".out.lock").exists()
    _session_empty(child)


def test_a_signal_ignored_at_start_stays_ignored(children, tmp_path):
    """``nohup`` (SIGHUP ignored) and a background job: the run goes on to the end."""
    (tmp_path / "mid.toml").write_text(scene_text("mid", 1000, 2000.0))
    child = children(tmp_path, "run", "mid.toml", "--out", "out", ignore={signal.SIGHUP})
    assert wait_for(lambda: _lock_held(tmp_path, child), 300)
    child.signal(signal.SIGHUP)
    code, _, err = child.finish()
    assert code == 0, err
    assert run_output(tmp_path / "out") == "mid"


# -- while the entry point imports ----------------------------------------------------------

#: The console script's own code, with one change: the signal is sent to itself while
#: ``compare.cli`` imports its modules (the first one of them not imported yet).
_TRIP = r"""
import os, signal, sys
signum = int(sys.argv[1])
first = next(m for m in ("argparse", "shlex", "json", "logging", "dataclasses")
             if m not in sys.modules)
class Trip:
    def find_spec(self, name, path=None, target=None):
        if name == first:
            sys.meta_path.remove(self)
            os.kill(os.getpid(), signum)
        return None
sys.meta_path.insert(0, Trip())
sys.argv = [os.path.join(os.path.dirname(sys.executable), "hertzshock"), "methods"]
from compare.cli import main
sys.exit(main())
"""


@pytest.mark.parametrize("name", list(SIGNALS))
def test_a_signal_during_the_imports_exits_in_one_line(tmp_path, name):
    signum = SIGNALS[name]
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    done = subprocess.run([sys.executable, "-c", _TRIP, str(int(signum))], cwd=tmp_path,
                          env=env, capture_output=True, text=True, timeout=120,
                          preexec_fn=_as_from_a_shell())
    assert done.returncode == 128 + signum, done.stderr
    assert _one_clean_line(done.stderr) == f"hertzshock: {_said(signum)}"
    assert done.stdout == ""  # stopped before `methods` printed anything


# -- sweep ----------------------------------------------------------------------------------

def _stored(out: Path) -> int:
    return len(list(out.glob("records/[!.]*.json")))


def _complete_summaries(out: Path) -> int:
    """The summaries agree with the records: every record counted, every row one of them."""
    from compare.sweeps import RecordStore

    manifest = json.loads((out / "sweep.json").read_text())
    keys = [p.stem for p in (out / "records").glob("[!.]*.json")]
    assert all(RecordStore(out).read(k)[0] is not None for k in keys)
    rows = (out / "summary.csv").read_text().splitlines()[1:]
    assert manifest["stored"] == len(keys) == sum(",ok," in r or ",error," in r for r in rows)
    assert manifest["interrupted"] is True
    assert not [p for p in out.rglob(".*") if p.name != ".hertzshock.json"], (
        "temporary files left behind")
    return manifest["stored"]


CASES = [  # executor, signal, when, to the process group (a terminal's Ctrl-C)
    (["--workers", "1"], "SIGTERM", "early", False),
    (["--workers", "1"], "SIGHUP", "computing", False),
    (["--workers", "1"], "SIGINT", "computing", False),
    (["--workers", "2"], "SIGTERM", "computing", False),
    (["--workers", "2"], "SIGINT", "computing", True),
    (["--workers", "2"], "SIGHUP", "early", True),
    (["--workers", "2", "--scheduler", "local"], "SIGTERM", "computing", False),
    (["--workers", "2", "--scheduler", "local"], "SIGINT", "computing", True),
]


@pytest.mark.parametrize("executor, name, when, group", CASES,
                         ids=[f"{'-'.join(c[0][1::2])}-{c[1]}-{c[2]}{'-group' if c[3] else ''}"
                              for c in CASES])
def test_a_signal_stops_a_sweep_with_complete_summaries(children, tmp_path, executor, name,
                                                        when, group):
    signum = SIGNALS[name]
    (tmp_path / "many.toml").write_text(MANY)
    out = tmp_path / "out"
    child = children(tmp_path, "sweep", "many.toml", "--out", "out", *executor, "-q")
    if when == "early":  # the file read, the lock taken: planning, starting the workers
        assert wait_for(lambda: _lock_held(tmp_path, child), 300, step=0.01)
    else:
        assert wait_for(lambda: _stored(out) >= 1, 600, step=0.02)
    assert child.proc.poll() is None
    workers = worker_processes(child.proc.pid)
    child.signal(signum, group=group)
    # the workers are stopped at once (the summaries may take longer: they are written)
    assert wait_for(lambda: not worker_processes(child.proc.pid) & workers,
                    GONE_SECONDS, step=0.05)
    code, _, err = child.finish()
    assert code == 128 + signum
    line = _one_clean_line(err)
    assert line.startswith(f"hertzshock: {_said(signum)}: ") and "points stored" in line
    stored = _complete_summaries(out)
    assert stored < 140
    assert staging(tmp_path) == [] and not (tmp_path / ".out.lock").exists()
    _session_empty(child)


@pytest.mark.slow
def test_how_fast_the_workers_stop_on_ctrl_c(children, tmp_path):
    """Ctrl-C to the process group (a terminal's) while a sweep computes on two pool
    workers and on a LocalCluster of two: seconds until the workers are gone, until the
    command exits (its summaries written), and the lines on stderr; medians of
    :data:`ROUNDS` interleaved rounds.  ``HERTZSHOCK_BEFORE``, a checkout of another
    version, runs the same trials side by side (docs/robustness.md, "Signals")."""
    trees = {"this": ROOT}
    if os.environ.get("HERTZSHOCK_BEFORE"):
        trees["before"] = Path(os.environ["HERTZSHOCK_BEFORE"]).resolve()
    executors = {"pool": ["--workers", "2"],
                 "dask-local": ["--workers", "2", "--scheduler", "local"]}
    found: dict = {}
    for i in range(ROUNDS):
        for executor, args in executors.items():
            for tree, root in trees.items():
                tmp = tmp_path / f"{tree}-{executor}-{i}"
                tmp.mkdir()
                (tmp / "many.toml").write_text(MANY)
                child = children(tmp, "sweep", "many.toml", "--out", "out", *args, "-q",
                                 root=root)
                assert wait_for(lambda out=tmp / "out": _stored(out) >= 1, 600, step=0.02)
                workers = worker_processes(child.proc.pid)
                assert workers
                child.signal(signal.SIGINT, group=True)
                gone = None
                while child.proc.poll() is None:
                    if gone is None and not worker_processes(child.proc.pid) & workers:
                        gone = time.monotonic() - child.sent
                    time.sleep(0.02)
                code, _, err = child.finish()
                ended = time.monotonic() - child.sent
                found.setdefault((tree, executor), []).append(
                    (gone if gone is not None else ended, ended, len(err.splitlines()),
                     "Traceback" in err, code))
    import statistics

    print(f"\n{'tree':<8} {'executor':<11} {'workers gone s':>15} {'exit s':>8} "
          f"{'stderr lines':>13} {'tracebacks':>11} exit codes")
    for (tree, executor), rows in found.items():
        gone, ended, lines, tb, codes = zip(*rows, strict=True)
        print(f"{tree:<8} {executor:<11} {statistics.median(gone):>15.2f} "
              f"{statistics.median(ended):>8.2f} {statistics.median(lines):>13g} "
              f"{sum(tb):>11} {sorted(set(codes))}")
    for executor in executors:
        for gone, _, lines, tb, code in found[("this", executor)]:
            assert gone <= GONE_SECONDS and lines == 1 and not tb and code == 130


#: Interleaved rounds of the measurement above.
ROUNDS = 3
