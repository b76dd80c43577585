"""The cost estimate is an upper bound that holds: each built-in scene, sweep and
``reproduce --quick`` run in a fresh child process, its peak RSS and wall time from
``os.wait4``, against :func:`compare.cost.estimate` (docs/robustness.md).

The memory band ``[estimate / 3, estimate]`` is asserted as it is (the memory budget
refuses against the estimate, so it must hold). The wall time's bound is the idle
machine's: on a shared machine a process gets about ``cores / load`` of a core, so the
upper bound is asserted on the wall time over ``max(1, load / cores)``, with 1.5 more
for the load's drift during the run. The CPU time (user + system), which the run queue
does not stretch, still grows with the load (shared caches: ``fig1b`` took 4.4 s at a
load of 1.4 and 6.7 s at 14 on this 2-core machine), so it is asserted under the
estimate with the same 1.5. The wall's lower bound is asserted as it is in the slow
test (load only makes a run slower).
"""

from __future__ import annotations

import os

import pytest

from benchmarks import cost_bound
from compare import builtin_scenes
from compare.cost import BASE, FIGURES, LIBRARIES, Cost, estimate, total
from compare.plan import plan
from compare.scene import Scene

#: The scenes of the fast suite: every built-in but the heavy ones (each a few seconds).
QUICK = [n for n in builtin_scenes() if n not in cost_bound.HEAVY]
#: The load's drift while a run lasts, beyond the share of a core it measured.
DRIFT = 1.5


def _stretch() -> float:
    """How much slower than on an idle machine a process runs now: load per core."""
    return max(1.0, os.getloadavg()[0] / len(os.sched_getaffinity(0)))


def _measured(tmp_path, name):
    command, cost = cost_bound.cases([name])[name]
    stretch_before = _stretch()
    run = cost_bound.run_case(command, tmp_path / "case", timeout=1800)
    stretch = max(stretch_before, _stretch())
    assert run["exit"] == 0, run["stderr"]
    return cost, run, stretch


def _memory_band(cost, run):
    estimate_mib = cost.memory_bytes / 2**20
    assert estimate_mib / cost_bound.BAND <= run["rss_mib"] <= estimate_mib, (
        run["rss_mib"], estimate_mib, cost.parts)


@pytest.mark.parametrize("name", QUICK)
def test_a_quick_scene_stays_within_its_estimate(tmp_path, name):
    cost, run, stretch = _measured(tmp_path, name)
    _memory_band(cost, run)
    assert run["cpu"] <= cost.seconds * DRIFT, (run["cpu"], cost.seconds)
    assert run["seconds"] <= cost.seconds * stretch * DRIFT, (run["seconds"], cost.seconds,
                                                               stretch)


@pytest.mark.slow
@pytest.mark.parametrize("name", cost_bound.HEAVY)
def test_a_heavy_command_stays_within_its_estimate(tmp_path, name):
    cost, run, stretch = _measured(tmp_path, name)
    _memory_band(cost, run)
    assert run["cpu"] <= cost.seconds * DRIFT, (run["cpu"], cost.seconds)
    assert cost.seconds / cost_bound.BAND <= run["seconds"], (run["seconds"], cost.seconds)
    assert run["seconds"] <= cost.seconds * stretch * DRIFT, (run["seconds"], cost.seconds,
                                                               stretch)


def test_the_estimate_is_the_sum_of_its_parts():
    cost = estimate(plan(Scene.load("dsw")))
    assert cost.memory_bytes == pytest.approx(sum(m for m, _ in cost.parts.values()))
    assert cost.seconds == pytest.approx(sum(s for _, s in cost.parts.values()))
    assert cost.parts[LIBRARIES] == (BASE["memory"], BASE["seconds"])
    # four phases of each method, py-pde's steppers compiled once per interval and phase
    longwave = next(k for k in cost.parts if k.startswith("continuum longwave_pypde"))
    assert "x 4 phases, 12 compiled steppers" in longwave


def test_dry_run_names_the_part_that_dominates(capsys):
    from compare.cli import main

    assert main(["run", "dsw", "--dry-run"]) == 0
    line = capsys.readouterr().out.strip().splitlines()[-1]
    assert "memory <= 2.2" in line and f"(dominated by {FIGURES}" in line
    assert "(dominated by continuum longwave_pypde" in line
    assert main(["run", "fig1b", "--dry-run"]) == 0
    line = capsys.readouterr().out.strip().splitlines()[-1]
    assert f"(dominated by {LIBRARIES}: 450 MiB)" in line


def test_total_takes_the_libraries_once_and_the_largest_run():
    one = Cost(memory_bytes=BASE["memory"] + 10.0, seconds=BASE["seconds"] + 2.0,
               parts={LIBRARIES: (BASE["memory"], BASE["seconds"]), "run": (10.0, 1.0),
                      f"{FIGURES} (1)": (0.0, 1.0)})
    two = Cost(memory_bytes=BASE["memory"] + 30.0, seconds=BASE["seconds"] + 3.0,
               parts={LIBRARIES: (BASE["memory"], BASE["seconds"]), "run": (30.0, 3.0)})
    bookkeeping = 2 * BASE["run_seconds"]
    swept = total([one, two])  # a sweep's points draw no figure; the sweep draws one
    assert swept.memory_bytes == BASE["memory"] + 30.0
    assert swept.seconds == pytest.approx(BASE["seconds"] + 4.0 + bookkeeping
                                          + BASE["figure_seconds"])
    kept = total([one, two], keep=True, report=True, figures=0)
    assert kept.memory_bytes == BASE["memory"] + 40.0
    assert kept.seconds == pytest.approx(BASE["seconds"] + 5.0 + bookkeeping)


def test_the_budget_refuses_what_the_libraries_alone_exceed():
    from compare.cost import BudgetError

    scene = Scene.load("fig1b").replace(**{"limits.max_memory": "300 MiB"})
    with pytest.raises(BudgetError, match=r"driven by the libraries every run loads"):
        plan(scene)
