"""Sweeps: the file format, keyed records, resume, faults, and the executors agreeing.

The points are the paper's shock-time runs (the base ``fig3a``: predicted and numerical
``t_s``, the lattice stopping once the detectors trip), 0.1-0.5 s each.
"""

import http.server
import json
import multiprocessing
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from compare.cli import main
from compare.scene import SceneError
from compare.sweeps import (
    RecordStore,
    Sweep,
    SweepInterrupted,
    axis_values,
    make_executor,
    point_key,
    run_sweep,
)

SIX = """
name = "six"
base = "fig3a"
[axes]
"material.p" = [1.5, 2.0, 3.0]
"material.delta0" = { log = [1e-3, 1e-2], num = 2 }
"""


def _sweep(text=SIX, **replace) -> Sweep:
    for old, new in replace.items():
        text = text.replace(old, new)
    return Sweep.from_toml(text, source="test.toml")


def _results(res) -> str:
    """The deterministic part of every record (no timings, pids, hosts): canonical JSON."""
    return json.dumps({k: r["result"] for k, r in res.records.items()}, sort_keys=True)


# --- the file format ----------------------------------------------------------------------

def test_axis_forms_give_the_stated_values():
    assert axis_values("x", [3, 1]) == (3, 1)
    assert axis_values("x", {"log": [1e-4, 1e-1], "num": 4}) == (1e-4, 1e-3, 1e-2, 1e-1)
    assert axis_values("x", {"linspace": [0.5, 1.0], "num": 3}) == (0.5, 0.75, 1.0)
    assert axis_values("x", {"range": [0.01, 0.05], "step": 0.01}) == (
        0.01, 0.02, 0.03, 0.04, 0.05)
    assert axis_values("x", {"range": [1.0, 0.0], "step": -0.5}) == (1.0, 0.5, 0.0)


@pytest.mark.parametrize("spec, words", [
    ([], "non-empty list"),
    ({"log": [0, 1], "num": 3}, "two positive numbers"),
    ({"log": [1e-3, 1], "num": 0}, "num = 0"),
    ({"range": [0, 1], "step": -1}, "step = -1"),
    ({"linspace": [0, "a"], "num": 3}, "two finite numbers"),
    ({"geomspace": [1, 2]}, "{ log = [lo, hi], num = n }"),
    ("1.5", "allowed: a list"),
])
def test_bad_axis_names_the_axis_value_and_allowed(spec, words):
    with pytest.raises(SceneError) as err:
        axis_values("material.p", spec, source="s.toml")
    msg = str(err.value)
    assert msg.startswith("s.toml: [axes] \"material.p\"") and words in msg
    assert "\n" not in msg


@pytest.mark.parametrize("text, words", [
    (SIX.replace('"material.p"', '"material.q"'), 'unknown key `q`'),
    (SIX.replace('"material.p"', '"sweep.key"'), "is not a scene key"),  # no [sweep]
    (SIX.replace('"material.p"', '"nothing.p"'), "is not a scene key"),
    (SIX.replace("[1.5, 2.0, 3.0]", "[1.5, -2.0]"), "point 2 (p=-2, delta0=0.001)"),
    (SIX.replace('base = "fig3a"', 'base = "nope"'), "nope"),
    (SIX + 'mode = "zip"\n', "mode"),
    ('base = "fig3a"\nmode = "zip"\n[axes]\n"material.p" = [1.5, 2]\n'
     '"material.delta0" = [0.1]\n', "axes of one length"),
    ('base = "fig3a"\n', "[axes] is missing"),
    (SIX + "\n[extra]\n", "unknown key `extra`"),
    (SIX + '\n[outputs]\nshock_time = "sometimes"\n', "shock_time = 'sometimes'"),
])
def test_bad_sweep_file_is_one_line_naming_the_key(text, words):
    with pytest.raises(SceneError) as err:
        Sweep.from_toml(text, source="s.toml")
    msg = str(err.value)
    assert msg.startswith("s.toml") and words in msg, msg
    assert "\n" not in msg


def test_grid_points_in_order_and_keys_follow_content():
    sweep = _sweep()
    pts = sweep.points()
    assert [(p.values["material.p"], p.values["material.delta0"]) for p in pts] == [
        (1.5, 1e-3), (1.5, 1e-2), (2.0, 1e-3), (2.0, 1e-2), (3.0, 1e-3), (3.0, 1e-2)]
    assert sweep.columns == {"material.p": "p", "material.delta0": "delta0"}
    assert len({p.key for p in pts}) == 6
    for p in pts:  # what a worker receives rebuilds the same point
        from compare.scene import Scene

        assert point_key(Scene.from_toml(p.scene.to_toml())) == p.key
    renamed = _sweep(**{'name = "six"': 'name = "other"'})
    assert [p.key for p in renamed.points()] == [p.key for p in pts]
    changed = _sweep(**{"[axes]": "[outputs]\nresolution = 1.0\n[axes]"})
    assert not {p.key for p in changed.points()} & {p.key for p in pts}


def test_scene_sweep_is_a_sweep():
    sweep = Sweep.load("fig3a")
    assert list(sweep.axes) == ["material.p"] and len(sweep.points()) == 12


# --- records, resume, faults (serial: the logic, not the executor) -------------------------

@pytest.fixture(scope="module")
def stored(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep") / "out"
    return out, run_sweep(_sweep(), out, workers=1)


def test_sweep_writes_records_and_summaries(stored):
    out, res = stored
    assert (res.computed, res.reused, res.failed) == (6, 0, 0)
    assert len(list((out / "records").glob("[!.]*.json"))) == 6
    for name in ("summary.csv", "summary.nc", "sweep.toml", "sweep.json", "report.html",
                 "report.md", "figures/shock_time_vs_p.png",
                 "figures/shock_time_vs_delta0.png"):
        assert (out / name).stat().st_size > 0, name
    assert not [p for p in out.rglob(".*") if p.name != ".hertzshock.json"], (
        "temporary files left behind")
    rows = res.rows
    assert [r["status"] for r in rows] == ["ok"] * 6
    # the paper's prediction for p = 2 (Eq. 5 in lattice time) is independent of eps = 1
    assert all(r["predicted"] > 0 and r["numerical"] > 0 for r in rows)
    ds = xr.open_dataset(out / "summary.nc")
    assert ds.sizes == {"p": 3, "delta0": 2}
    assert float(ds.predicted.sel(p=2.0, delta0=1e-3)) == rows[2]["predicted"]
    ds.close()
    manifest = json.loads((out / "sweep.json").read_text())
    assert manifest["computed"] == 6 and manifest["versions"]["hertzshock"]


def test_resume_computes_nothing_already_stored(stored):
    out, first = stored
    seen = []
    again = run_sweep(_sweep(), out, workers=1, on_record=seen.append)
    assert (again.computed, again.reused, seen) == (0, 6, [])
    assert _results(again) == _results(first)


def test_changed_sweep_computes_only_the_points_it_changed(stored, tmp_path):
    out, _ = stored
    seen = []
    wider = _sweep(**{"[1.5, 2.0, 3.0]": "[1.5, 2.0, 2.5, 3.0]"})
    res = run_sweep(wider, out, workers=1, on_record=seen.append)
    assert res.computed == 2 and res.reused == 6
    assert sorted(r["values"]["material.p"] for r in seen) == [2.5, 2.5]


def test_truncated_record_is_detected_and_recomputed(stored):
    out, first = stored
    key = first.points[3].key
    path = RecordStore(out).path(key)
    path.write_text(path.read_text()[:200])
    res = run_sweep(_sweep(), out, workers=1)
    assert res.computed == 1 and [k for k, _ in res.corrupt] == [key]
    assert "truncated" in res.corrupt[0][1]
    assert _results(res) == _results(first)
    text = path.read_text()  # a record edited by hand fails its checksum
    path.write_text(text.replace('"status": "ok"', '"status": "ok" ', 1))
    assert RecordStore(out).read(key)[1] is None
    path.write_text(text.replace("predicted\": ", "predicted\": 1", 1))
    assert "checksum" in RecordStore(out).read(key)[1]


def test_failing_point_is_recorded_and_the_others_finish(tmp_path):
    text = ('base = "fig1a"\n[axes]\n"material.p" = [1.0, 1.5]\n[outputs]\n'
            'profile_times = ["0.5 Ts"]\nscores = []\nspacetime = false\n')
    res = run_sweep(Sweep.from_toml(text), tmp_path, workers=1)
    rows = res.rows
    assert [r["status"] for r in rows] == ["error", "ok"] and res.failed == 1
    assert rows[0]["error"].startswith("SceneError: ") and (
        '[outputs] profile_times holds "0.5 Ts"' in rows[0]["error"]
        and "at p = 1 the flux is linear" in rows[0]["error"])
    assert np.isfinite(rows[1]["predicted"])
    seen = []
    run_sweep(Sweep.from_toml(text), tmp_path, workers=1, on_record=seen.append)
    assert seen == []  # a deterministic failure is kept ...
    run_sweep(Sweep.from_toml(text), tmp_path, workers=1, retry_failed=True,
              on_record=seen.append)
    assert [r["status"] for r in seen] == ["error"]  # ... unless asked to retry


def test_interrupt_keeps_finished_points_and_resumes(tmp_path):
    def stop_after_two(rec, seen=[]):  # noqa: B006 - a counter across calls
        seen.append(rec)
        if len(seen) == 2:
            raise KeyboardInterrupt

    with pytest.raises(SweepInterrupted) as err:
        run_sweep(_sweep(), tmp_path, workers=1, on_record=stop_after_two)
    assert err.value.result.stored == 2 and "run the same command again" in str(err.value)
    assert len(list((tmp_path / "records").glob("[!.]*.json"))) == 2
    assert [r["status"] for r in err.value.result.rows].count("missing") == 4
    assert (tmp_path / "summary.csv").exists()
    res = run_sweep(_sweep(), tmp_path, workers=1)
    assert (res.computed, res.reused) == (4, 2)


def test_bad_workers_name_the_parameter():
    with pytest.raises(ValueError, match=r"`workers` must be an integer >= 1, got 0"):
        make_executor(0)


# --- the executors: same results, and faults survived ------------------------------------

class KillAWorker:
    """``on_record``: once the first point is stored (the others in flight), SIGKILL one
    worker process of this process (pool workers, or the LocalCluster's worker processes)."""

    def __init__(self):
        self.killed = []

    def __call__(self, rec):
        if self.killed:
            return
        for proc in multiprocessing.active_children():
            if proc.pid and proc.is_alive():
                os.kill(proc.pid, signal.SIGKILL)
                self.killed.append(proc.pid)
                return


@pytest.fixture(scope="module")
def serial_reference(stored):
    return _results(stored[1])


def test_pool_and_dask_local_cluster_agree_bitwise_with_serial(serial_reference, tmp_path):
    pool = run_sweep(_sweep(), tmp_path / "pool", workers=2)
    dask = run_sweep(_sweep(), tmp_path / "dask", workers=2, scheduler="local")
    assert "2 workers" in pool.executor and "LocalCluster, 2 workers" in dask.executor
    assert pool.computed == dask.computed == 6
    assert len({r["worker"] for r in dask.records.values()}) == 2  # both workers ran points
    assert _results(pool) == serial_reference
    assert _results(dask) == serial_reference


def test_pool_reruns_the_points_of_a_killed_worker(serial_reference, tmp_path):
    kill = KillAWorker()
    res = run_sweep(_sweep(), tmp_path, workers=2, on_record=kill)
    assert kill.killed and res.reruns >= 1
    assert res.failed == 0 and res.computed == 6
    assert _results(res) == serial_reference


def test_dask_retries_the_task_of_a_killed_worker(serial_reference, tmp_path):
    kill = KillAWorker()
    res = run_sweep(_sweep(), tmp_path, workers=2, scheduler="local", on_record=kill)
    assert kill.killed
    assert res.failed == 0 and res.computed == 6
    assert _results(res) == serial_reference


# --- the command line ---------------------------------------------------------------------

def test_cli_sweep_exit_codes(tmp_path, capsys):
    path = tmp_path / "six.toml"
    path.write_text(SIX)
    assert main(["sweep", str(path), "--out", str(tmp_path / "o"), "--workers", "1",
                 "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["computed"] == 6 and summary["failed"] == 0
    assert main(["sweep", str(path), "--out", str(tmp_path / "o"), "--dry-run"]) == 0
    assert capsys.readouterr().out.count("material.p = ") == 6
    path.write_text(SIX.replace("[1.5, 2.0, 3.0]", "[1.5, 0.0]"))
    assert main(["sweep", str(path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("hertzshock: error: ") and "\n" not in err and "p = 0.0" in err
    assert main(["sweep", str(path), "--out", str(tmp_path / "o"), "--workers", "0"]) == 2
    assert "--workers" in capsys.readouterr().err


def _sigint_as_from_a_shell():
    """In the child before exec: SIGINT at its default and unblocked, as an interactive
    shell starts a command.  A test runner's worker process may hand down SIGINT ignored
    or blocked (both survive exec), and then Ctrl-C never reaches the sweep."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})


def test_cli_ctrl_c_stops_cleanly_and_keeps_finished_points(tmp_path):
    path = tmp_path / "many.toml"  # the sweep "six": its name begins each progress bar line
    # 140 points: far more than finish between the second record and the signal, even
    # when warm workers finish a point in a fraction of a second
    path.write_text(SIX.replace("[1.5, 2.0, 3.0]", "[1.5, 1.75, 2.0, 2.5, 3.0, 3.5, 4.0]")
                    .replace("num = 2", "num = 20"))
    out = tmp_path / "o"
    exe = Path(sys.executable).with_name("hertzshock")
    proc = subprocess.Popen([str(exe), "sweep", str(path), "--out", str(out), "--workers",
                             "2"], stderr=subprocess.PIPE, text=True,
                            preexec_fn=_sigint_as_from_a_shell)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and len(list(out.glob("records/[!.]*.json"))) < 2:
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "run the same command again to resume" in err and "Traceback" not in err
    said = [line for line in err.strip().splitlines() if not line.startswith("six")]
    assert len(said) == 1, err  # beside the progress bar, nothing from the stopped workers
    stored = list(out.glob("records/[!.]*.json"))
    assert 2 <= len(stored) < 140
    assert all(RecordStore(out).read(p.stem)[0] is not None for p in stored)
    assert not [p for p in out.rglob(".*") if p.name != ".hertzshock.json"], (
        "temporary files left behind")


def test_shipped_example_sweep_loads():
    root = Path(__file__).resolve().parents[2]
    sweep = Sweep.load(root / "docs" / "examples" / "shock_time_p_delta0.toml")
    assert len(sweep.points()) == 20 and sweep.columns == {"material.p": "p",
                                                           "material.delta0": "delta0"}


def test_dask_on_a_running_scheduler_address(serial_reference, tmp_path):
    """``--scheduler tcp://...``: a client on an existing cluster (here one we start)."""
    import logging

    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      silence_logs=logging.ERROR,
                      scheduler_kwargs={"dashboard": False, "dashboard_address": ":0"}
                      ) as cluster:
        res = run_sweep(_sweep(), tmp_path, scheduler=cluster.scheduler_address)
    assert cluster.scheduler_address in res.executor and res.computed == 6
    assert _results(res) == serial_reference


def test_unreachable_scheduler_is_a_clear_error(tmp_path):
    from compare.sweeps import Dask

    with pytest.raises(ValueError, match=r"cannot reach the Dask scheduler"):
        run_sweep(_sweep(), tmp_path, executor=Dask("tcp://127.0.0.1:9", timeout="1s"))
    assert not list(tmp_path.glob("records/*"))


# --- random sweep files: a sweep or one line, never a traceback ---------------------------

def test_random_sweep_files_load_or_fail_in_one_line():
    import tomllib

    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    value = st.one_of(st.integers(-3, 3), st.floats(allow_nan=True), st.text(max_size=4),
                      st.booleans(), st.lists(st.floats(-1, 5), max_size=3))
    good = st.one_of(st.lists(st.floats(0.2, 5), min_size=1, max_size=3),
                     st.fixed_dictionaries({"linspace": st.tuples(st.floats(0.2, 2),
                                                                  st.floats(2, 5)).map(list),
                                            "num": st.integers(1, 3)}))
    spec = st.one_of(
        good, good,
        st.lists(st.one_of(st.floats(0.2, 5), st.integers(-1, 5), st.text(max_size=3)),
                 max_size=3),
        st.fixed_dictionaries({"log": st.lists(st.floats(1e-4, 3), max_size=3)},
                              optional={"num": st.integers(-1, 4), "step": value}),
        st.dictionaries(st.sampled_from(["linspace", "range", "num", "step"]), value,
                        max_size=3),
        value)
    axis = st.sampled_from(["material.p", "material.delta0", "initial.a", "initial.eps",
                            "chain.sites", "solvers.lattice.dt", "material.q", "sweep.key",
                            "nothing", "outputs.resolution"])
    sweeps = st.fixed_dictionaries(
        {"axes": st.dictionaries(axis, spec, max_size=3)},
        optional={"base": st.sampled_from(["fig3a", "fig1a", "nope", 3]),
                  "mode": st.sampled_from(["grid", "zip", "other"]),
                  "outputs": st.dictionaries(st.sampled_from(["shock_time", "resolution",
                                                              "bogus"]), value, max_size=2),
                  "name": value})

    loaded = []

    @settings(max_examples=150, deadline=None, derandomize=True, database=None,
              suppress_health_check=[HealthCheck.too_slow])
    @given(sweeps)
    def check(data):
        data.setdefault("base", "fig3a")
        try:
            sweep = Sweep.from_dict(data, source="fuzz.toml")
        except SceneError as exc:
            msg = str(exc)
            assert msg.startswith("fuzz.toml") and "\n" not in msg, msg
            return
        loaded.append(sweep)
        for pt in sweep.points():  # a loaded sweep's points are scenes that round-trip
            text = pt.scene.to_toml()
            tomllib.loads(text)
            assert point_key(type(pt.scene).from_toml(text)) == pt.key

    check()
    assert len(loaded) >= 5  # the strategy reaches valid sweeps, not only refusals


# --- reaching a scheduler: a timeout, and a non-Dask endpoint refused before the bar -------

class _Quiet(http.server.BaseHTTPRequestHandler):
    def do_GET(self):  # noqa: N802 - the http.server name
        self.send_response(200)
        self.end_headers()

    def log_message(self, *args):
        pass


@pytest.fixture
def http_port():
    """A port on the loopback interface where an HTTP server (not Dask) listens."""
    import threading

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), _Quiet)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    yield server.server_address[1]
    server.shutdown()
    server.server_close()


def _closed_port() -> int:
    import socket

    with socket.socket() as sock:  # bound, then closed: nothing listens there
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _cli(tmp_path, *args, timeout=120):
    env = {k: v for k, v in os.environ.items() if k != "TQDM_DISABLE"}  # a bar would show
    env["PYTHONPATH"] = str(Path(__file__).resolve().parents[2])
    (tmp_path / "six.toml").write_text(SIX)
    return subprocess.run([sys.executable, "-m", "compare.cli", "sweep", "six.toml", "--out",
                           "o", *args], cwd=tmp_path, env=env, capture_output=True, text=True,
                          timeout=timeout)


def test_a_non_dask_endpoint_is_refused_in_one_line_before_the_progress_bar(tmp_path,
                                                                           http_port):
    address = f"tcp://127.0.0.1:{http_port}"
    done = _cli(tmp_path, "--scheduler", address, "--scheduler-timeout", "2")
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr  # no progress bar, no traceback
    assert lines[0].startswith(f"hertzshock: error: `--scheduler` {address!r}: cannot reach "
                               "the Dask scheduler (no Dask handshake within 2 s")
    assert not (tmp_path / "o" / "records").exists()


def test_a_closed_port_is_refused_at_once(tmp_path):
    import distributed.comm  # noqa: F401 - imported before the clock starts

    from compare.sweeps import Dask

    address = f"tcp://127.0.0.1:{_closed_port()}"
    start = time.perf_counter()
    with pytest.raises(ValueError, match=r"connection refused: nothing listens there"):
        Dask(address).prepare()  # the default timeout, 10 s: not waited for
    assert time.perf_counter() - start < 1.0
    done = _cli(tmp_path, "--scheduler", address)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "connection refused" in lines[0], done.stderr


def test_the_scheduler_timeout_is_a_keyword_of_run_sweep(tmp_path, http_port):
    start = time.perf_counter()
    with pytest.raises(ValueError, match=r"no Dask handshake within 0.5 s"):
        run_sweep(_sweep(), tmp_path, scheduler=f"tcp://127.0.0.1:{http_port}",
                  scheduler_timeout=0.5)
    assert time.perf_counter() - start < 0.5 + 5.0  # its timeout, plus a loaded machine
    assert not (tmp_path / "records").exists()
    with pytest.raises(ValueError, match=r"`scheduler_timeout` must be positive and finite, "
                                         r"got -1.0"):
        run_sweep(_sweep(), tmp_path, scheduler="local", scheduler_timeout=-1)


@pytest.mark.parametrize("args, words", [
    (["--scheduler", "local", "--scheduler-timeout", "0"], "'0' is not allowed; allowed: "
                                                           "seconds > 0"),
    (["--scheduler-timeout", "5"], "`--scheduler-timeout` = 5 is not allowed without "
                                   "--scheduler"),
])
def test_bad_scheduler_timeout_is_one_line(tmp_path, capsys, args, words):
    (tmp_path / "six.toml").write_text(SIX)
    assert main(["sweep", str(tmp_path / "six.toml"), "--out", str(tmp_path / "o"),
                 *args]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("hertzshock") and ": error: " in err, err  # sweep's parser, or
    assert "\n" not in err and words in err, err                    # the command's check
