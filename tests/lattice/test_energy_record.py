"""Every run records its relative energy error; ``auto`` keeps it bounded in the sonic
vacuum, where contacts open all along the run (docs/lattice.md, "energy error")."""

import math

import numpy as np
import pytest

from lattice import Chain, Hertz, State, simulate
from lattice.integrators import Auto, BlanesMoan4, Verlet, starts_at_kink
from lattice.stability import omega_max

#: The bench's sonic-vacuum case (hertzshock bench auto-rule --smoothness): 100 fixed
#: beads, a sech pulse a = 0.01, b = 0.3 at bead 30, run for 1e5 Verlet steps.
STEPS = 100_000
SAMPLES = 2001


def _sonic_vacuum(p=1.5, d0=0.0, sites=100):
    chain = Chain(law=Hertz(p=p, delta0=d0), sites=sites)
    n = chain.contacts.astype(float)
    z = 0.3 * (n - 30.0)
    y0 = 0.01 / np.cosh(z)
    return chain, State.simple_wave(chain, y0, -0.3 * np.tanh(z) * y0, eps=1.0)


def _long_run(integrator, steps=STEPS):
    chain, state = _sonic_vacuum()
    h = 0.1 / omega_max(chain, state)  # Verlet's default step; others at equal cost
    dt = h * len(integrator.a)
    return simulate(chain, state, np.linspace(0.0, steps * h, SAMPLES),
                    integrator=type(integrator)(dt=dt))


def _bounded(run) -> bool:
    """The drift is within noise: the fitted slope within 3 of its (block) standard
    errors of zero, and the error's largest value over the second half of the run
    within 1.5 times that over the first (a bounded error: 1; a random walk: about
    sqrt 2 and growing; a drift: 2)."""
    s = run.stats
    e = np.abs(run.energy - run.energy[0]) / run.energy[0]
    half = e.size // 2
    return (abs(s.energy_drift) <= 3 * s.energy_drift_stderr
            and np.max(e[half:]) <= 1.5 * np.max(e[:half]))


def test_auto_keeps_the_sonic_vacuum_energy_bounded_over_1e5_steps():
    chain, state = _sonic_vacuum()
    chosen = Auto().choose(chain, state)
    assert type(chosen) is Verlet
    run = _long_run(chosen)
    s = run.stats
    assert s.steps >= STEPS
    assert s.energy_check == "conservative" and s.energy_samples == SAMPLES
    # the error itself: Verlet's h^2 bound at h omega = 0.1 (measured 1.5e-4)
    assert s.energy_error < 3e-4
    assert _bounded(run)


def test_the_drift_criterion_rejects_the_walking_4th_order_error():
    """The same run with Yoshida 4 at equal cost: its error walks (the finding the
    rule answers), so the criterion above can fail."""
    from lattice.integrators import Yoshida4

    run = _long_run(Yoshida4())
    assert run.stats.energy_error > 1e-3
    assert not _bounded(run)


def test_energy_stats_match_the_snapshots():
    chain, state = _sonic_vacuum(sites=60)
    run = simulate(chain, state, np.linspace(0.0, 50.0, 41), integrator="verlet")
    s = run.stats
    e = (run.energy - run.energy[0]) / run.energy[0]  # H0: every W >= 0 here
    assert s.energy_error == pytest.approx(np.max(np.abs(e)), rel=1e-12)
    slope = np.polyfit(run.t, e, 1)[0]
    assert s.energy_drift == pytest.approx(slope, rel=1e-9, abs=1e-18)
    assert s.energy_drift_stderr > 0 and s.energy_samples == 41


def test_a_record_adds_energy_samples():
    chain, state = _sonic_vacuum(sites=60)
    run = simulate(chain, state, [0.0, 20.0], integrator="verlet", record=0.5)
    assert run.stats.energy_samples == run.record_t.size  # 0, 0.5, ..., 20


def test_dissipation_and_pistons_are_not_checked():
    chain, state = _sonic_vacuum(sites=60)
    damped = Chain(law=chain.law, sites=60, damping=0.05)
    run = simulate(damped, state, [0.0, 10.0])
    assert run.stats.energy_check.startswith("not applicable: the dashpot")
    assert run.stats.energy_error is None and run.stats.energy_drift is None
    pushed = simulate(chain, State.piston(chain, 0.01), [0.0, 10.0])
    assert pushed.stats.energy_check.startswith("not applicable: the piston")


def test_a_chain_at_rest_has_no_energy_error():
    chain = Chain(law=Hertz(p=1.5, delta0=0.01), sites=20)
    rest = State.from_displacement(chain, np.zeros(20), np.zeros(20))
    s = simulate(chain, rest, [0.0, 5.0]).stats
    assert s.energy_error == 0.0 and s.energy_drift == 0.0


@pytest.mark.parametrize(("p", "d0", "expected"), [
    (1.5, 0.0, Verlet),            # the sonic vacuum
    (2.0, 0.0, Verlet),            # C^1 at the kink: still Verlet
    (1.5, 0.001, BlanesMoan4),     # d0 = 0.1 a: no contact at the kink at the start
    (1.5, 0.01, BlanesMoan4),      # d0 = a (the existing behaviour there)
    (2.5, 0.0, BlanesMoan4),       # C^2 at the kink: the 4th order holds
    (3.0, 0.0, BlanesMoan4),
])
def test_auto_by_the_smoothness_at_the_kink(p, d0, expected):
    chain, state = _sonic_vacuum(p=p, d0=d0)
    assert type(Auto().choose(chain, state)) is expected
    assert starts_at_kink(chain, state) == (d0 == 0.0)


def test_an_open_contact_at_the_start_is_at_the_kink():
    chain, state = _sonic_vacuum(d0=0.005)
    y = state.strain(chain)
    y[70] = -0.006  # contact 70 starts open
    opened = State.from_strain(chain, y, np.zeros_like(y))
    assert starts_at_kink(chain, opened)
    assert type(Auto().choose(chain, opened)) is Verlet


def test_laws_state_their_smoothness_at_an_opening():
    from lattice import FPUT, Linear, Toda

    assert Hertz(p=1.5).opening_regularity == 1.0
    assert Hertz(p=2.0).opening_regularity == 1.0
    assert Hertz(p=2.5).opening_regularity == 2.0
    assert Hertz(p=2.0, contact_loss=False).opening_regularity == math.inf
    for law in (Linear(), FPUT(), Toda()):
        assert not law.contact_loss and law.opening_regularity == math.inf
