"""Inputs that once ended in tracebacks, hangs, huge allocations or silent wrong answers:
each is refused in one line naming its key or file, fast, without allocating its size."""

from __future__ import annotations

import math
import os
import time
import tracemalloc

import numpy as np
import pytest

from compare import cost
from compare.align import align_arrays
from compare.cli import main
from compare.plan import bound_plan, plan
from compare.scene import MAX_FILE_BYTES, Scene, SceneError
from compare.sweeps import Sweep
from continuum import Flux, Sech, shock_time
from lattice import Chain, Hertz, State, resolve_step

#: The issue's requests that planned runs which cannot finish: TOML -> key named.
OVER_BUDGET = {
    "p50": ("[material]\np = 50\ndelta0 = 0\n[initial]\na = 10\n[chain]\nsites = 200\n"
            "[outputs]\nprofile_times = [100]\n", r"lattice steps.*\[material\] p = 50"),
    "tiny_mass": ("[effects]\nmasses = [1e-300]\n[outputs]\nprofile_times = [100]\n",
                  r"lattice steps.*\[effects\] masses"),
    "tiny_dt": ("[solvers.lattice]\ndt = 1e-9\n[outputs]\nprofile_times = [100]\n",
                r"lattice steps.*\[solvers.lattice\] dt = 1e-09"),
    "long_shock_search": ("[material]\np = 1.0001\ndelta0 = 0.01\n[outputs]\n"
                          "shock_time = true\n", r"memory.*\[outputs\] resolution"),
    "billion_sites": ("[chain]\nsites = 1000000000\n[outputs]\nprofile_times = [1e9]\n",
                      r"memory.*\[chain\] sites = 1000000000"),
    "fine_record": ("[outputs]\nresolution = 1e-9\nshock_time = true\n",
                    r"memory.*\[outputs\] resolution = 1e-09"),
    "fast_striker": ("[effects]\nstriker = { velocity = 1e300 }\n[outputs]\n"
                     "profile_times = [10]\n", r"lattice steps.*\[effects\] striker"),
    "many_times": ("[chain]\nsites = 20000\n[outputs]\nprofile_times = ["
                   + ", ".join(str(float(i)) for i in range(1, 30001)) + "]\n",
                   r"memory.*\[outputs\] profile_times \(30000 profiles"),
}


@pytest.fixture(scope="module")
def warm():
    """Libraries imported and kernels compiled once: the timings below are the refusals'."""
    plan(Scene.from_toml("[outputs]\nprofile_times = [1]\nshock_time = true\n"))


@pytest.mark.parametrize("name", list(OVER_BUDGET))
def test_a_request_over_budget_is_refused_fast_without_allocating(name, warm):
    text, key = OVER_BUDGET[name]
    scene = Scene.from_toml(text, source=f"{name}.toml")
    tracemalloc.start()
    start = time.perf_counter()
    with pytest.raises(cost.BudgetError, match=key) as info:
        plan(scene)
    seconds = time.perf_counter() - start
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert "\n" not in str(info.value) and str(info.value).startswith(f"{name}.toml: ")
    assert seconds < 1.0, seconds
    assert peak < 8 * 2**20, peak  # bytes: the refusal allocates nothing of the run's size


def test_limits_raise_the_budget_and_the_estimate_is_the_simulated_step():
    text = "[chain]\nsites = 300\n[outputs]\nprofile_times = [50, 100]\n"
    scene = Scene.from_toml(text)
    pl = plan(scene)
    estimate = cost.estimate(pl)
    integ, dt = resolve_step(pl.chain, pl.state)
    name = integ.name
    assert (estimate.integrator, estimate.dt) == (name, dt)
    assert estimate.steps == pytest.approx(100.0 / dt, rel=1e-12)
    with pytest.raises(cost.BudgetError, match=r"over the budget 10"):
        plan(scene.replace(**{"limits.max_steps": 10}))
    assert plan(scene.replace(**{"limits.max_steps": 10**6})).sites == 300
    tight = scene.replace(**{"limits.max_memory": "10 KiB"})
    with pytest.raises(cost.BudgetError, match=r"over the budget 10 KiB"):
        plan(tight)


def test_damping_100_takes_the_step_auto_chose():
    scene = Scene.from_toml("[effects]\ndamping = 100\n[outputs]\nprofile_times = [1]\n")
    pl = plan(scene)
    _, dt = resolve_step(pl.chain, pl.state)
    assert dt * 100 <= 0.5


@pytest.mark.parametrize("text, key", [
    ("[initial]\ncenter = -1e6\n[outputs]\nprofile_times = [10]\n", r"\[initial\] center"),
    ("[chain]\nsites = 50\n[outputs]\nprofile_times = [10]\n",
     r"\[chain\] sites = 50 \(the automatic centre is 83.3"),
    ("[initial]\nb = 5\n[outputs]\nprofile_times = [10]\n", r"narrower than a bead.*b = 5"),
])
def test_a_pulse_off_the_chain_or_narrower_than_a_bead_is_refused(text, key):
    with pytest.raises(SceneError, match=key):
        plan(Scene.from_toml(text, source="s.toml"))


@pytest.mark.parametrize("target", ["/dev/zero", "/dev/urandom", "fifo", "folder"])
@pytest.mark.parametrize("loader", [Scene.load, Sweep.load])
def test_only_regular_files_are_read(tmp_path, target, loader):
    if target == "fifo":
        path = tmp_path / "fifo"
        os.mkfifo(path)
    elif target == "folder":
        path = tmp_path
    else:
        path = target
    start = time.perf_counter()
    with pytest.raises(SceneError, match=rf"^{path}: the (scene|sweep) file is a "):
        loader(str(path))
    assert time.perf_counter() - start < 1.0


def test_a_sweep_base_that_is_a_device_is_refused(tmp_path):
    path = tmp_path / "sw.toml"
    path.write_text('base = "/dev/zero"\n[axes]\n"material.p" = [1.2]\n')
    with pytest.raises(SceneError, match=r"/dev/zero: the scene file is a character device"):
        Sweep.load(path)


def test_size_nesting_and_encoding_refusals_name_the_file(tmp_path):
    big = tmp_path / "big.toml"
    big.write_bytes(b"#" * (MAX_FILE_BYTES + 1))
    with pytest.raises(SceneError, match=rf"big.toml: the scene file has {MAX_FILE_BYTES + 1}"):
        Scene.load(big)
    deep = tmp_path / "deep.toml"
    deep.write_text("a = " + "[" * 500 + "]" * 500 + "\n")
    for loader in (Scene.load, Sweep.load):
        with pytest.raises(SceneError, match=r"deep.toml: .*nested 500 deep; allowed: at most"):
            loader(deep)
    # brackets inside strings and comments are not nesting
    Scene.from_toml('description = "' + "[" * 100 + '" # ' + "{" * 100 + "\n")
    bad = tmp_path / "bad.toml"
    bad.write_bytes(b"name = '\xff'\n")
    with pytest.raises(SceneError, match=r"bad.toml: not valid TOML: not UTF-8"):
        Sweep.load(bad)


def test_a_shock_time_past_a_float_is_refused_by_its_floor_first(capsys):
    """The command line refuses from the lower bound, before scipy is imported; the
    prediction refuses the same parameters in its own words."""
    assert main(["shock-time", "--p", "400", "--delta0", "0.01"]) == 2
    err = capsys.readouterr().err
    assert "`p` = 400" in err and "T_s >= 10^335.9 overflows a float" in err
    assert main(["shock-time", "--p", "40", "--delta0", "0.01"]) == 0  # 1e60: an answer
    assert "T_s = " in capsys.readouterr().out
    low = cost.log_shock_time_floor(400, 0.01, 0.01, 0.3) / math.log(10)
    assert 308 < low < 337.4  # the prediction's 10^337.4, below


def test_shock_time_is_finite_or_refused_with_its_reason():
    with pytest.raises(ValueError, match=r"`p` = 400.*overflows a float"):
        shock_time(Flux(p=400, delta0=0.01), Sech(a=0.01, b=0.3))
    # the scene's largest p, in logs: the closed form at delta0 = 0 (docs/continuum.md)
    p, a, b = 50.0, 0.01, 0.3
    h = math.sqrt(2 / (p + 1)) * ((p - 1) / (p + 1)) ** ((p - 1) / 4)
    exact = 2 / ((p - 1) * math.sqrt(p) * a ** ((p - 1) / 2) * b * h)
    got = shock_time(Flux(p=p, delta0=0.0), Sech(a=a, b=b)).time
    assert got == pytest.approx(exact, rel=1e-8)
    tiny = shock_time(Flux(p=1.5, delta0=0.01), Sech(a=1e-200, b=0.3))
    assert math.isfinite(tiny.time) and tiny.time > 0


def test_align_refuses_infinite_or_unordered_input_and_complex_arrays():
    t, n = np.array([0.0, 1.0]), np.arange(3.0)
    lat = np.ones((2, 3))
    with pytest.raises(ValueError, match="`continuum` has infinite values"):
        align_arrays(t, n, lat, np.full((2, 3), np.inf), 1.0)
    with pytest.raises(ValueError, match="`t` must be finite and strictly increasing"):
        align_arrays(t[::-1], n, lat, lat, 1.0)
    with pytest.raises(TypeError, match="`continuum` is complex"):
        align_arrays(t, n, lat, lat + 1j, 1.0)
    chain = Chain(law=Hertz(p=1.5), sites=4)
    with pytest.raises(TypeError, match="`strain` must be an array of real numbers"):
        State.from_strain(chain, np.ones(5) * (1 + 1j))


def test_cli_refusals_are_one_line_exit_2(tmp_path, capsys):
    assert main(["run", "fig1b", "--out", ""]) == 2
    assert "`--out` = '' is not allowed" in capsys.readouterr().err
    scene = tmp_path / "p50.toml"
    scene.write_text(OVER_BUDGET["p50"][0])
    assert main(["run", str(scene), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "[material] p = 50" in err[0]
    assert not (tmp_path / "out").exists()
    assert main(["run", str(scene), "--dry-run"]) == 2  # the dry run refuses it too
    capsys.readouterr()
    assert main(["run", str(scene), "--dry-run", "--max-steps", "1e40"]) == 0
    assert "cost: " in capsys.readouterr().out
    assert main(["run", "fig1b", "--dry-run", "--max-memory", "lots"]) == 2
    assert "`--max-memory` = 'lots'" in capsys.readouterr().err


def test_a_sweep_with_a_point_over_budget_is_refused_before_any_point_runs(tmp_path):
    from compare.sweeps import run_sweep

    (tmp_path / "base.toml").write_text("[chain]\nsites = 300\n[outputs]\n"
                                        "profile_times = [100]\n")
    path = tmp_path / "sw.toml"
    path.write_text('base = "base.toml"\n[axes]\n"material.p" = [1.5, 50.0]\n'
                    '"initial.a" = [10.0]\n')
    with pytest.raises(cost.BudgetError, match=r"point 1 .*lattice steps.*p = 50"):
        run_sweep(Sweep.load(path), tmp_path / "out", workers=1)
    assert not list((tmp_path / "out").rglob("*.json"))


def test_strict_json_writes_nan_as_null():
    from compare.cli import _dumps

    assert _dumps({"x": math.nan, "y": math.inf}, indent=None) == '{"x": null, "y": "inf"}'


def test_the_lock_refuses_a_second_holder_and_is_removed_after(tmp_path):
    import subprocess
    import sys

    from compare._io import FolderLocked, lock_folder, lock_path

    out = tmp_path / "out"
    code = ("import sys, time; from compare._io import lock_folder\n"
            "with lock_folder(sys.argv[1]):\n    print('held', flush=True); time.sleep(60)\n")
    holder = subprocess.Popen([sys.executable, "-c", code, str(out)], stdout=subprocess.PIPE,
                              text=True, env={**os.environ, "PYTHONPATH": os.pathsep.join(
                                  sys.path)})
    try:
        assert holder.stdout.readline().strip() == "held"
        with pytest.raises(FolderLocked, match=rf"in use by process {holder.pid} "), \
                lock_folder(out):
            pass
    finally:
        holder.kill()
        holder.wait()
        holder.stdout.close()
    assert lock_path(out).read_text().strip() == str(holder.pid)  # a killed holder's
    with lock_folder(out) as path:  # the kernel released it
        assert path.read_text().strip() == str(os.getpid())
    assert not lock_path(out).exists()


# -- refused before any numerical library is imported ------------------------------------
#: Modules no refusal of the issue's list may import (the numerical libraries).
HEAVY = ("numba", "scipy", "xarray", "matplotlib", "clawpack", "dask", "pde", "netCDF4",
         "continuum", "lattice._kernels")

_CHILD = r"""
import json, os, sys, tracemalloc
from pathlib import Path
from benchmarks.refusals import CASES, prepare
tracemalloc.start()
from compare.cli import main
import compare.cost, compare.plan, compare.scores, lattice.stability  # what refusals load
out = {"imports": tracemalloc.get_traced_memory()[1]}
for name in sys.argv[2:]:
    what, args, files = CASES[name]
    where = Path(sys.argv[1]) / name
    where.mkdir()
    prepare(where, files)
    os.chdir(where)
    tracemalloc.reset_peak()
    before = tracemalloc.get_traced_memory()[0]
    code = main(args)
    out[name] = {"exit": code, "allocated": tracemalloc.get_traced_memory()[1] - before}
out["heavy"] = sorted(m for m in sys.modules if m in HEAVY or m.split(".")[0] in HEAVY)
print(json.dumps(out))
"""


def test_the_refusals_import_no_numerical_library_and_allocate_little(tmp_path):
    """Every input of the list but ``shock-time --a 1e-200`` (an answer, scipy's), in
    one fresh process: exit code 2 and one line on stderr each; afterwards none of numba,
    scipy, xarray, matplotlib, clawpack, dask (nor the continuum, nor the compiled
    kernels) is in ``sys.modules``. Python allocates under 12 MB for the modules a
    refusal needs (the command line, numpy, the planner, the lattice's step, the
    scores' names a scene with scores checks: 8.7 MB measured) and under 2 MB for each
    refusal (1.4 MB at most measured)."""
    import json
    import subprocess
    import sys

    from benchmarks.refusals import CASES, NUMERICAL

    names = [n for n in CASES if n not in NUMERICAL]
    code = f"HEAVY = {HEAVY!r}\n" + _CHILD
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    child = subprocess.run([sys.executable, "-c", code, str(tmp_path), *names], env=env,
                           capture_output=True, text=True, timeout=120, check=False)
    assert child.returncode == 0, child.stderr
    got = json.loads(child.stdout.splitlines()[-1])
    errors = child.stderr.strip().splitlines()
    assert len(errors) == len(names)  # one line each
    for name, line in zip(names, errors, strict=True):
        assert got[name]["exit"] == 2, (name, line)
        assert got[name]["allocated"] < 2 * 2**20, (name, got[name])
    assert got["heavy"] == []
    assert got["imports"] < 12 * 2**20, got["imports"]


def test_each_refusal_names_its_key_or_file():
    from benchmarks.refusals import CASES

    named = {"p50": "[material] p = 50", "tiny_mass": "[effects] masses",
             "tiny_dt": "[solvers.lattice] dt", "long_shock_search": "[outputs] resolution",
             "billion_sites": "[chain] sites = 1000000000",
             "methods_sites": "[chain] sites = 1000000000",
             "late_profile": "[outputs] profile_times", "fine_record": "resolution = 1e-09",
             "million_times": "times.toml", "fast_striker": "[effects] striker",
             "dev_zero": "/dev/zero", "dev_urandom": "/dev/urandom", "fifo": "pipe",
             "base_zero": "/dev/zero", "base_urandom": "/dev/urandom",
             "base_fifo": "pipe2", "nesting": "deep.toml", "center": "[initial] center",
             "sites50": "[chain] sites = 50", "out_empty": "`--out`",
             "not_utf8": "bad.toml", "too_large": "large.toml", "shock_p400": "`p` = 400",
             **{name: words[0] for name, words in SIZES.items()}}
    assert set(named) == set(CASES) - {"shock_tiny_a"}  # that one is an answer
    import tempfile
    from pathlib import Path

    from benchmarks.refusals import prepare

    with tempfile.TemporaryDirectory() as tmp:
        for name, key in named.items():
            where = Path(tmp) / name
            where.mkdir()
            prepare(where, CASES[name][2])
            cwd = os.getcwd()
            os.chdir(where)
            try:
                import contextlib
                import io

                err = io.StringIO()
                with contextlib.redirect_stderr(err):
                    assert main(CASES[name][1]) == 2, name
            finally:
                os.chdir(cwd)
            lines = err.getvalue().strip().splitlines()
            assert len(lines) == 1 and key in lines[0], (name, lines)


# -- the bound is a bound ----------------------------------------------------------------
@pytest.mark.parametrize("p", [1.05, 1.5, 2.0, 3.0, 6.0])
@pytest.mark.parametrize("delta0", [0.0, 1e-3, 0.05])
@pytest.mark.parametrize("a", [1e-3, 0.01, 0.3])
def test_the_shock_time_floor_is_below_the_prediction(p, delta0, a):
    for b in (0.1, 0.3, 1.0):
        scene = Scene.from_toml(f"[material]\np = {p}\ndelta0 = {delta0}\n[initial]\n"
                                f"a = {a}\nb = {b}\n[outputs]\nshock_time = \"predicted\"\n")
        predicted = shock_time(Flux(p=p, delta0=delta0), Sech(a=a, b=b)).time
        floor = cost.shock_time_floor(scene)
        # the floor is the slope bound; at delta0 = 0 the closed form is h <= 1 times it
        assert 0 < floor <= predicted, (b, floor, predicted)


BOUND_SCENES = [
    "[outputs]\nprofile_times = [50, 100]\n",
    "[material]\np = 3\ndelta0 = 0.01\n[outputs]\nshock_time = true\n",
    "[material]\np = 1.5\ndelta0 = 0.001\n[outputs]\nshock_time = true\nspacetime = true\n"
    "profile_times = [\"0.5 Ts\", 100]\n",
    "[chain]\nsites = 400\n[effects]\nmasses = [1.0, 0.3]\n[outputs]\n"
    "profile_times = [20, 40]\n",
    "[chain]\nsites = 300\n[effects]\nstriker = { velocity = 0.5 }\n[outputs]\n"
    "profile_times = [10]\n",
    "[effects]\ndamping = 0.5\n[outputs]\nprofile_times = [30]\n",
    "[solvers.lattice]\nintegrator = \"yoshida6\"\n[outputs]\nprofile_times = [30]\n",
    "[solvers.lattice]\nintegrator = \"dop853\"\n[outputs]\nprofile_times = [30]\n",
    "[solvers.lattice]\ndt = 0.01\n[outputs]\nprofile_times = [30]\n",
    "[initial]\nprofile = \"step\"\na = 0.01\nright = 0.0\n[chain]\nsites = 300\n"
    "[outputs]\nprofile_times = [20]\n",
]


@pytest.mark.parametrize("text", BOUND_SCENES + [f"builtin:{n}" for n in
                                                 __import__("compare").builtin_scenes()])
def test_the_bound_is_below_the_estimate(text):
    """The bound's memory and steps never exceed the planner's estimate, so it refuses
    nothing the full check would accept."""
    scene = (Scene.load(text[8:]) if text.startswith("builtin:")
             else Scene.from_toml(text, source="s.toml"))
    floor = bound_plan(scene)
    full = cost.estimate(plan(scene))
    if floor is None:
        assert not full.steps or scene.outputs["shock_time"]
        return
    low = cost.estimate(floor, bound=True)
    assert low.memory_bytes <= full.memory_bytes
    assert low.steps <= full.steps * (1 + 1e-12)
    assert low.record_rows <= full.record_rows and low.beads <= full.beads


@pytest.mark.parametrize("command", [["converge", "fig1b"], ["work-precision", "fig1b"],
                                     ["sweep", "fig3a"], ["reproduce", "--quick"]])
def test_every_writer_holds_the_folder_lock(tmp_path, capsys, command):
    """A study, a sweep and reproduce refuse a folder another writer holds, before any
    work (one line naming the holder, exit 2)."""
    from compare._io import lock_folder

    out = tmp_path / "out"
    with lock_folder(out):
        start = time.perf_counter()
        assert main([*command, "--out", str(out)]) == 2
        seconds = time.perf_counter() - start
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and f"in use by process {os.getpid()}" in err[0], err
    assert seconds < 5.0 and not out.exists()


# -- every size a user can name is bounded before anything of its size is built --------
#: Inputs of ``benchmarks.refusals.CASES`` whose sizes once hung, grew to gigabytes or
#: ended in an OverflowError (``phases = 1000000`` planned a million states before its
#: cost was checked; a sweep over 1e8 phases reached 4.5 GiB) -> words of the one line.
SIZES = {
    "phases": ("[outputs] phases = 1000000", "allowed: an integer in [1, 64]"),
    "phases_2_70": (f"[outputs] phases = {2**70} is not allowed", "[1, 64]"),
    "late_ts": ('[outputs] profile_times holds "1e+308 Ts"', "overflows a float"),
    "late_float": ("[outputs] profile_times = [1e+308]", "[chain] sites = \"auto\""),
    "sweep_phases": ("point 1", "[outputs] phases = 100000000", "[1, 64]"),
    "sweep_range": ('"material.delta0" range = [0.0, 1e+308], step = 1e-308',
                    "allowed: at most 100000"),
    "sweep_log": ("point 3 (delta0=1e+154)", "[material] delta0 = 1e+154"),
}


#: Runs its arguments as a child and prints that child's peak RSS (KiB) last on stderr:
#: RUSAGE_CHILDREN of this wrapper holds its one child only.
_WRAP = ("import resource, subprocess, sys\n"
         "code = subprocess.run(sys.argv[1:]).returncode\n"
         "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, file=sys.stderr)\n"
         "sys.exit(code)\n")


def _child(args, cwd) -> tuple[int, list[str], float, float]:
    """The command line in a fresh process: exit code, stderr lines, seconds and its
    own peak RSS in MiB."""
    import subprocess
    import sys

    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    start = time.perf_counter()
    child = subprocess.run([sys.executable, "-c", _WRAP, sys.executable, "-m", "compare.cli",
                            *args], cwd=cwd, env=env, capture_output=True, text=True,
                           timeout=60, check=False)
    seconds = time.perf_counter() - start
    *lines, rss = child.stderr.strip().splitlines()
    return child.returncode, lines, seconds, int(rss) / 1024


@pytest.mark.parametrize("name", list(SIZES))
def test_a_size_past_any_budget_is_refused_in_one_line_fast_and_small(tmp_path, name):
    """From the command line: exit code 2, one line naming the key and the value
    written, in under 10 s (generous: 0.3 to 0.6 s measured on an idle machine, a few
    seconds at a load of 10 on two cores) and under 100 MB of peak RSS (numpy's import
    is 25 of them): nothing of the size is built."""
    from benchmarks.refusals import CASES, prepare

    _, args, files = CASES[name]
    prepare(tmp_path, files)
    code, lines, seconds, rss = _child(args, tmp_path)
    assert code == 2 and len(lines) == 1, lines
    assert lines[0].startswith(f"hertzshock: error: {args[1]}: "), lines[0]
    for word in SIZES[name]:
        assert word in lines[0], (word, lines[0])
    assert "Traceback" not in lines[0] and "np.float64" not in lines[0]
    assert seconds < 10.0, seconds
    assert rss < 100, rss


def _scene(text: str) -> Scene:
    return Scene.from_toml(text, source="s.toml")


def test_the_phases_runs_are_checked_against_the_budget_before_their_states():
    """64 phases of a 2-million-bead chain hold 89 GiB of states and snapshots: refused
    naming ``phases``, in well under a second, allocating nothing of that size."""
    scene = _scene("[chain]\nsites = 2000000\n[outputs]\nprofile_times = [10, 20, 30]\n"
                   "scores = [\"l2\"]\nphases = 64\n[solvers.characteristics]\n")
    plan(_scene("[chain]\nsites = 300\n[outputs]\nprofile_times = [10]\nscores = [\"l2\"]\n"
                "[solvers.characteristics]\n"))  # the imports, off the clock
    tracemalloc.start()
    start = time.perf_counter()
    with pytest.raises(cost.BudgetError, match=r"driven by \[outputs\] phases = 64 \(") as info:
        plan(scene)
    seconds = time.perf_counter() - start
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert "\n" not in str(info.value) and "allowed: fewer phases" in str(info.value)
    assert seconds < 1.0 and peak < 8 * 2**20, (seconds, peak)
    four = plan(scene.replace(**{"outputs.phases": 4, "chain.sites": 2000}))
    assert len(four.lattice_job.states) == 4  # what fits is planned as before


@pytest.mark.parametrize(("text", "words"), [
    ("[effects]\nmasses = [1e300]\n[outputs]\nprofile_times = [10]\n",
     ("[effects] masses = [1e+300]", "is over the largest allowed (1000",
      "allowed: masses up to about")),
    ("[material]\np = 1\n[outputs]\nprofile_times = [\"1 Ts\"]\n",
     ('[outputs] profile_times holds "1 Ts"', "at p = 1 the flux is linear",
      "no shock time", "allowed: absolute lattice times")),
    ("[outputs]\nprofile_times = [10]\nscores = [\"onset\"]\n"
     "score_params = { onset = { base = \"x\" } }\n[solvers.characteristics]\n",
     ("[outputs] score_params.onset.base = 'x' is not allowed", "allowed: one of l1, l2")),
    ("[outputs]\nprofile_times = [10]\nscores = [\"onset\"]\n"
     "score_params = { onset = { base = \"lead_speed\" } }\n[solvers.characteristics]\n",
     ("score_params.onset.base = 'lead_speed'", "one record per run", "linf")),
])
def test_a_refusal_names_the_key_and_the_value_written(text, words):
    """Never a key the user did not write (a resolved ``dt``), a numpy repr, or a
    Python argument clash (``resolve() got multiple values for argument 'base'``)."""
    with pytest.raises(SceneError) as info:
        plan(_scene(text))
    msg = str(info.value)
    assert msg.startswith("s.toml: ") and "\n" not in msg, msg
    for word in words:
        assert word in msg, (word, msg)
    assert "np.float64" not in msg and "resolve()" not in msg, msg


def test_onset_refuses_a_base_that_is_not_a_per_time_score_when_built():
    from compare.scores import Onset

    for base, why in (("lead_speed", "one record per run"), ("x", "not a score")):
        with pytest.raises(ValueError, match=rf"`base` must be a per-time score, got "
                                             rf"'{base}' \({why}\); allowed: one of l1,"):
            Onset(base=base)
    assert Onset(base="l2").base.name == "l2"


def test_a_byte_order_mark_is_dropped_from_scene_and_sweep_files(tmp_path):
    """Editors write a UTF-8 BOM; TOML is UTF-8, so the mark is not part of the text."""
    text = "[material]\np = 2.0\n[outputs]\nprofile_times = [1]\n"
    (tmp_path / "plain.toml").write_text(text)
    (tmp_path / "bom.toml").write_bytes(b"\xef\xbb\xbf" + text.encode())
    plain, marked = Scene.load(tmp_path / "plain.toml"), Scene.load(tmp_path / "bom.toml")
    assert dataclasses_equal(plain, marked) and marked.p == 2.0
    sweep = 'base = "bom.toml"\n[axes]\n"material.p" = [1.5, 2.5]\n'
    (tmp_path / "sw.toml").write_bytes(b"\xef\xbb\xbf" + sweep.encode())
    loaded = Sweep.load(tmp_path / "sw.toml")
    assert loaded.axes == {"material.p": (1.5, 2.5)} and loaded.base.p == 2.0


def dataclasses_equal(a: Scene, b: Scene) -> bool:
    """Two scenes equal but for where they were read from."""
    import dataclasses

    return dataclasses.replace(a, source="") == dataclasses.replace(b, source="")


def test_p_1_with_a_numerical_shock_time_carries_a_caveat():
    """At p = 1 nothing breaks (the predicted time is infinite): a detector's time on
    the chain is where its test first passed, not a shock, and the plan says so."""
    pl = plan(_scene("[material]\np = 1\n[outputs]\nshock_time = true\n"
                     "profile_times = [20]\n"))
    assert pl.t_s == math.inf
    assert any(c.startswith("p = 1: the flux is linear") and "not a shock" in c
               for c in pl.caveats), pl.caveats
    assert not any("p = 1" in c for c in plan(_scene(
        "[outputs]\nshock_time = true\nprofile_times = [20]\n")).caveats)


def test_align_names_an_argument_that_is_not_a_run_or_a_field():
    from compare import align

    with pytest.raises(TypeError, match=r"^`run` must be a lattice.LatticeRun \(with t, n, "
                                        r"strain\), got NoneType None$"):
        align(None, None, 1.0)
    run = type("Run", (), {"t": np.zeros(1), "n": np.zeros(1), "strain": np.zeros((1, 1))})()
    with pytest.raises(TypeError, match=r"^`field` must be a continuum.ContinuumField"):
        align(run, 3, 1.0)


@pytest.mark.parametrize(("manifest", "words"), [
    ([], "holds [], not an object"),
    ({"computed": "3"}, "`computed` = '3' is not allowed; allowed: an integer >= 0"),
    ({"corrupt": [1]}, "`corrupt[0]` = 1 is not allowed"),
    ({"source": ["x"]}, "`source` = ['x'] is not allowed; allowed: a string"),
    ({"interrupted": 1}, "`interrupted` = 1 is not allowed; allowed: true or false"),
    ({"seconds": -1.0}, "`seconds` = -1.0 is not allowed; allowed: a number >= 0"),
])
def test_a_sweep_manifest_of_the_wrong_shape_is_refused_naming_the_file_and_key(
        manifest, words):
    from compare.loading import LoadError, check_manifest

    with pytest.raises(LoadError) as info:
        check_manifest(manifest, "out/sweep.json")
    msg = str(info.value)
    assert msg.startswith("out/sweep.json: ") and words in msg and "\n" not in msg, msg


def test_the_manifest_a_sweep_writes_passes_its_check(tmp_path):
    import json

    from compare.loading import check_manifest
    from compare.sweeps import run_sweep

    sweep = Sweep.from_toml('base = "fig3a"\n[axes]\n"material.p" = [1.5]\n')
    run_sweep(sweep, tmp_path / "out", workers=1)
    path = tmp_path / "out" / "sweep.json"
    manifest = json.loads(path.read_text())
    assert check_manifest(manifest, path) is manifest and manifest["computed"] == 1


def test_a_scene_built_without_its_checks_is_still_bounded_in_phases():
    """``dataclasses.replace`` skips the scene's checks: the planner refuses the phases
    itself, before it makes a shift for each."""
    import dataclasses

    scene = _scene("[outputs]\nprofile_times = [10]\nscores = [\"l2\"]\n"
                   "[solvers.characteristics]\n")
    unchecked = dataclasses.replace(scene, outputs={**scene.outputs, "phases": 2**70})
    start = time.perf_counter()
    with pytest.raises(SceneError, match=rf"^s.toml: \[outputs\] phases = {2**70} is not "
                                         r"allowed; allowed: an integer in \[1, 64\]$"):
        plan(unchecked)
    assert time.perf_counter() - start < 5.0
