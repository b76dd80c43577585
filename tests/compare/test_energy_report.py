"""The lattice run's energy error reaches the result, scores.json, fields.nc and the
report; a run beyond the stated level is a caveat, a conserving one is not."""

import importlib
import json

import numpy as np
import pytest
import xarray as xr

from compare.run import ENERGY_TOLERANCE, energy_caveats, run
from compare.scene import Scene

TINY = """
name = "tiny"
[material]
p = 1.5
delta0 = 0.0
[initial]
profile = "sech"
a = 0.01
b = 0.3
[solvers.characteristics]
[outputs]
profile_times = [0.0, "0.5 Ts", "1 Ts"]
spacetime = true
scores = ["linf"]
"""

run_module = importlib.import_module("compare.run")  # the module (compare.run is the function)
KEYS = ("energy_error", "energy_drift", "energy_drift_stderr", "energy_samples",
        "energy_check")


@pytest.fixture(scope="module")
def tiny():
    return run(Scene.from_toml(TINY))


def test_the_energy_fields_reach_every_output(tiny, tmp_path):
    stats = tiny.lattice_stats()
    assert stats["integrator"] == "verlet"  # the sonic vacuum
    assert stats["energy_check"] == "conservative"
    assert 0.0 < stats["energy_error"] < ENERGY_TOLERANCE
    # every snapshot and record time (fewer than ENERGY_SAMPLES), t = 0 once
    assert stats["energy_samples"] == np.union1d(tiny.lattice.t, tiny.lattice.record_t).size
    tiny.write(tmp_path)
    scores = json.loads((tmp_path / "scores.json").read_text())
    for key in KEYS:
        assert scores["lattice"][key] == pytest.approx(stats[key])
    with xr.open_dataset(tmp_path / "fields.nc", engine="scipy") as ds:
        assert ds["lattice_strain"].attrs["stats__energy_error"] == pytest.approx(
            stats["energy_error"])
        assert ds["lattice_energy"].attrs["energy_drift"] == pytest.approx(
            stats["energy_drift"])
        assert ds["lattice_energy"].attrs["energy_check"] == "conservative"
    report = (tmp_path / "report.md").read_text()
    assert "## Lattice run" in report
    assert "energy error" in report and "energy drift" in report
    assert "energy error reached" not in report  # no caveat for a conserving run


def test_a_run_beyond_the_level_is_a_caveat_of_the_report(monkeypatch, tmp_path):
    """The same scene with the level below its error (3e-6 measured): the caveat is
    in the result, the report's first lines and scores.json."""
    monkeypatch.setattr(run_module, "ENERGY_TOLERANCE", 1e-9)
    result = run(Scene.from_toml(TINY))
    assert any("energy error reached" in c for c in result.caveats)
    result.write(tmp_path)
    assert any("energy error reached" in c
               for c in json.loads((tmp_path / "scores.json").read_text())["caveats"])
    assert "Caveat: the lattice run's relative energy error reached" in (
        tmp_path / "report.md").read_text()


def _sonic_runs():
    """The sonic-vacuum chain of the auto-rule bench, 1e5 Verlet steps long, with Verlet
    and with Yoshida 4 at equal cost (docs/lattice.md: 1.5e-4 against 1.4e-3)."""
    from lattice import Chain, Hertz, State, simulate
    from lattice.integrators import Verlet, Yoshida4
    from lattice.stability import omega_max

    chain = Chain(law=Hertz(p=1.5, delta0=0.0), sites=100)
    n = chain.contacts.astype(float)
    y0 = 0.01 / np.cosh(0.3 * (n - 30.0))
    state = State.simple_wave(chain, y0, -0.3 * np.tanh(0.3 * (n - 30.0)) * y0, eps=1.0)
    h = 0.1 / omega_max(chain, state)
    times = np.linspace(0.0, 1e5 * h, 2001)
    return [simulate(chain, state, times, integrator=cls(dt=h * len(cls.a)))
            for cls in (Verlet, Yoshida4)]


def test_the_caveat_names_a_drifting_run_and_spares_a_conserving_one():
    verlet, yoshida = _sonic_runs()
    assert energy_caveats([verlet]) == []
    (caveat,) = energy_caveats([yoshida])
    assert "yoshida4" in caveat and f"{yoshida.stats.energy_error:.2g}" in caveat
    (caveat,) = energy_caveats([verlet, yoshida])  # over the phases: the worst
    assert "the largest over the 2 phases" in caveat


def test_no_caveat_where_the_check_does_not_apply():
    from lattice import Chain, Hertz, State, simulate

    chain = Chain(law=Hertz(p=1.5, delta0=0.0), sites=40, damping=0.5)
    state = State.striker(chain, 0.1)
    damped = simulate(chain, state, [0.0, 20.0])
    assert damped.stats.energy_check.startswith("not applicable")
    assert energy_caveats([damped], tolerance=0.0) == []
