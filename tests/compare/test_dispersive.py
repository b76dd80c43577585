"""Dispersive shocks: the KdV / Whitham predictions against a piston-driven lattice.

A piston at speed V = int_0^D phi into a chain precompressed by d0 = 0.01 with
D / d0 = 0.1: the chain forms a dispersive shock whose leading soliton must move at the
KdV leading-edge speed c0 [1 + (p - 1) D / (3 d0)] within 1 % (the stated bound; the
expansion's own error is O((D/d0)^2) = 1 % of the correction), and whose amplitude grows
towards 2 D.  The strain left behind is the Riemann invariant's D.
"""

import math

import numpy as np
import pytest

from compare.dispersive import (
    dsw_fronts,
    kdv_prediction,
    leading_peaks,
    piston_strain,
    piston_velocity,
)
from lattice import Chain, Hertz, State, simulate

D0 = 0.01


@pytest.fixture(scope="module", params=[1.5, 3.0])
def piston_run(request):
    """The wave runs 2000 sites (time 2000 / c0: 5.2e3 for p = 1.5, 1.2e5 for p = 3);
    the front never reaches the far wall (2300 sites)."""
    p = request.param
    D = 0.1 * D0
    chain = Chain(law=Hertz(p=p, delta0=D0), sites=2300, boundary="fixed")
    end = 2000 / kdv_prediction(p, D0, D).c0
    run = simulate(chain, State.piston(chain, piston_velocity(p, D0, D)),
                   times=np.linspace(0.0, end, 21))
    return p, D, run


def test_kdv_numbers():
    pred = kdv_prediction(1.5, 0.01, 0.001)
    c0 = math.sqrt(1.5 * 0.01 ** 0.5)
    assert pred.c0 == pytest.approx(c0, rel=1e-15)
    assert pred.leading == pytest.approx(c0 * (1 + 0.5 * 0.1 / 3), rel=1e-15)
    assert pred.trailing == pytest.approx(c0 * (1 - 0.5 * 0.1 / 2), rel=1e-15)
    assert pred.lead_amplitude == 0.002 and pred.ratio == pytest.approx(0.1)


@pytest.mark.parametrize("p", [1.5, 2.0, 3.0, 5.0])
def test_piston_strain_inverts_piston_velocity(p):
    for D in (1e-5, 1e-3, 0.05):
        assert piston_strain(p, D0, piston_velocity(p, D0, D)) == pytest.approx(D, rel=1e-12)
    # weak: V ~ c0 D (linear acoustics)
    V = piston_velocity(p, D0, 1e-7)
    assert V / 1e-7 == pytest.approx(math.sqrt(p * D0 ** (p - 1)), rel=1e-4)


@pytest.mark.parametrize("call, words", [
    (lambda: kdv_prediction(0.5, 0.01, 1e-3), "`p` must be > 1"),
    (lambda: kdv_prediction(1.5, 0.0, 1e-3), "`delta0` must be > 0"),
    (lambda: kdv_prediction(1.5, 0.01, -1e-3), "`D` must be > 0"),
    (lambda: piston_strain(1.5, 0.01, 0.0), "`velocity` must be > 0"),
    (lambda: dsw_fronts([0.0], [0.0, 1.0, 2.0], [[0, 1, 0]], 1.0, level=3), "0 < level < 2"),
])
def test_bad_input_names_the_parameter(call, words):
    with pytest.raises(ValueError, match=words):
        call()


def test_leading_peaks_refines_to_the_vertex():
    n = np.arange(40.0)
    y = np.exp(-0.5 * ((n - 30.3) / 2.0) ** 2) + 0.8 * np.exp(-0.5 * ((n - 20.0) / 2.0) ** 2)
    pos, amp, gap = leading_peaks(y[None], n, 0.5)
    assert abs(pos[0] - 30.3) < 0.05 and abs(amp[0] - 1.0) < 0.01 and gap[0] == 10.0
    pos, _, _ = leading_peaks(y[None], n, 2.0)
    assert np.isnan(pos[0])


def test_lattice_dsw_leading_speed_matches_kdv_within_one_percent(piston_run):
    p, D, run = piston_run
    pred = kdv_prediction(p, D0, D)
    fronts = dsw_fronts(run.t, run.n, run.strain, D, fit_from=0.3 * run.t[-1])
    assert fronts.lead_speed == pytest.approx(pred.leading, rel=0.01)
    # and it is the dispersive correction that matters: the sound speed is 1.7-6.7 % off
    assert abs(fronts.lead_speed / pred.c0 - 1) > 0.5 * (pred.leading / pred.c0 - 1)


def test_lattice_dsw_amplitude_grows_towards_twice_the_jump(piston_run):
    p, D, run = piston_run
    fronts = dsw_fronts(run.t, run.n, run.strain, D)
    # the envelope (the amplitude breathes by ~2 % between samples for p = 3)
    envelope = np.maximum.accumulate(fronts.amplitude[run.t >= 0.1 * run.t[-1]] / D)
    assert envelope[-1] > envelope[0] + 0.1  # still growing ...
    assert 1.8 < envelope[-1] < 2.0  # ... towards 2 D, from below


def test_strain_behind_is_the_riemann_invariants(piston_run):
    p, D, run = piston_run
    pred = kdv_prediction(p, D0, D)
    t = run.t[-1]
    behind = run.n < 0.8 * pred.trailing * t  # between the piston and the trailing edge
    assert np.mean(run.strain[-1, behind]) == pytest.approx(D, rel=0.02)


# --- a front scene: the lattice's DSW against KdV and a model without dispersion ---------

FRONT = """
name = "front"
[material]
p = 1.5
delta0 = 0.01
[initial]
profile = "front"
a = 0.001
b = 0.3
[solvers.lattice]
[solvers.wave_propagation]
[outputs]
profile_times = [0.0, "1 Ts", "2 Ts", "4 Ts"]
shock_time = "predicted"
scores = ["lead_speed", "lead_amplitude"]
"""


@pytest.fixture(scope="module")
def front_result():
    from compare.run import run
    from compare.scene import Scene

    return run(Scene.from_toml(FRONT, source="front.toml"))


def test_front_scene_starts_as_the_pistons_simple_wave(front_result):
    res = front_result
    state = res.plan.state
    # the wall moves with the compressed part: V = int_0^a phi, to the sum's O(b^2) error
    assert state.piston_velocity == pytest.approx(piston_velocity(1.5, D0, 0.001), rel=1e-3)
    assert state.v[-1] == 0.0 and state.v[0] == pytest.approx(state.piston_velocity)


def test_front_scene_dsw_table_and_report(front_result, tmp_path):
    from compare.dispersive import dsw_table

    rows = {r["source"]: r for r in dsw_table(front_result)}
    kdv = kdv_prediction(1.5, D0, 0.001)
    assert rows["KdV / Whitham"]["lead_speed"] == kdv.leading
    assert rows["lattice"]["lead_speed"] == pytest.approx(kdv.leading, rel=0.01)
    assert 1.3 < rows["lattice"]["lead_amplitude_over_D"] < 2.0
    assert math.isnan(rows["wave_propagation"]["lead_speed"])  # no dispersion, no train
    front_result.write(tmp_path)
    text = (tmp_path / "report.md").read_text()
    assert "## Dispersive shock" in text and "KdV / Whitham" in text


def test_front_scene_refuses_what_it_cannot_set_up():
    from compare.scene import Scene, SceneError

    for change, words in (("direction = -1", "direction = 1"),
                          ('boundary = "periodic"', "boundary = 'fixed'")):
        text = FRONT.replace("b = 0.3", f"b = 0.3\n{change}") if "direction" in change \
            else FRONT + f"[chain]\n{change}\n"
        with pytest.raises(SceneError, match=words):
            Scene.from_toml(text, source="front.toml")


# --- the built-in scene dsw: where each continuum model stops agreeing -----------------

def _dsw_rows(scene):
    from compare.dispersive import dsw_table
    from compare.run import run

    return {r["source"]: r for r in dsw_table(run(scene))}


def test_dispersive_model_sees_the_oscillations_the_first_order_ones_miss():
    """A shortened ``dsw`` (to 2 T_s): the regularized long-wave model's lead moves with
    the lattice's (1 %); the p-system and the Burgers reduction have no oscillation."""
    from compare.scene import Scene

    # one phase: the fronts are read off the stated centre's run, the scores' spread
    # over sub-bead phases (three more long-wave runs) is not what this test checks
    scene = Scene.load("dsw").replace(**{"outputs.profile_times": [0.0, "1 Ts", "2 Ts"],
                                         "outputs.spacetime": False, "outputs.phases": 1})
    rows = _dsw_rows(scene)
    lattice, model = rows["lattice"], rows["longwave_pypde"]
    assert model["lead_speed"] == pytest.approx(lattice["lead_speed"], rel=0.01)
    assert model["lead_amplitude_over_D"] == pytest.approx(lattice["lead_amplitude_over_D"],
                                                           rel=0.05)
    for first_order in ("psystem_fv", "lax_oleinik"):
        assert math.isnan(rows[first_order]["lead_speed"])


@pytest.mark.slow
def test_builtin_dsw_scene_to_six_shock_times():
    rows = _dsw_rows("dsw")
    kdv = rows["KdV / Whitham"]["lead_speed"]
    assert rows["lattice"]["lead_speed"] == pytest.approx(kdv, rel=0.01)
    assert rows["longwave_pypde"]["lead_speed"] == pytest.approx(
        rows["lattice"]["lead_speed"], rel=0.005)
    assert rows["longwave_pypde"]["wavelength"] == pytest.approx(
        rows["lattice"]["wavelength"], abs=2.0)
