"""The chain against exact solutions (docs/science.md, section 4): the linear chain's Bessel
solution, the Toda soliton, the d0 = 0 scaling law and solitary-wave speeds, and the
fixed-step methods against the adaptive reference, with and without contact loss."""

import math

import numpy as np
import pytest
from scipy.special import jv

from lattice import INTEGRATORS, Chain, Hertz, Linear, State, Toda, simulate, stability_bound
from lattice.integrators import DOP853, Composition

COMPOSITIONS = [name for name, cls in INTEGRATORS.items() if issubclass(cls, Composition)]


# -- p = 1: Bessel ------------------------------------------------------------------------------
def _delta_state(law, amplitude=1e-3, sites=121, at=60):
    chain = Chain(law=law, sites=sites, boundary="fixed")
    y = np.zeros(chain.n_contacts)
    y[at] = amplitude
    return chain, State.from_strain(chain, y)


@pytest.mark.parametrize("law", [Linear(k=1.0), Hertz(p=1, contact_loss=False)], ids=repr)
@pytest.mark.parametrize("dt", [0.05, 0.025])
def test_linear_chain_delta_is_bessel(law, dt):
    r"""y_{n0+j}(t) = A J_{2j}(2t).  Verlet shifts a mode's frequency omega <= 2 to
    (2/h) arcsin(h omega/2) = omega (1 + h^2 omega^2/24 + ...), so at time t
    |error| <= A t h^2 omega_max^3 / 24 (1.01 for the higher terms) = A t h^2 / 3.
    J_{2j}(40) < 1e-17 for |j| > 40: the walls at 60 contacts away are not reached."""
    amplitude, t = 1e-3, 20.0
    chain, state = _delta_state(law, amplitude)
    run = simulate(chain, state, [t], integrator="verlet", dt=dt)
    exact = amplitude * jv(2 * (chain.contacts - 60), 2 * t)
    err = np.max(np.abs(run.strain[-1] - exact))
    bound = 1.01 * amplitude * t * dt**2 / 3
    print(f"bessel dt={dt}: error {err:.3e}, bound {bound:.3e}")
    assert err <= bound
    assert err > 0.05 * bound  # the bound is realistic: the test can see an O(dt) error


def test_linear_chain_delta_is_bessel_dop853():
    amplitude, t = 1e-3, 20.0
    chain, state = _delta_state(Linear(k=1.0), amplitude)
    run = simulate(chain, state, [5.0, t], integrator="dop853")
    exact = amplitude * jv(2 * (chain.contacts - 60), 2 * t)
    # rtol = 1e-10 per step over ~100 steps.
    assert np.max(np.abs(run.strain[-1] - exact)) <= 1e-7 * amplitude


# -- Toda one-soliton ---------------------------------------------------------------------------
KAPPA, N0, T_END = 1.0, 30.0, 20.0


def _toda(toda_soliton):
    chain = Chain(law=Toda(a=1.0, b=1.0), sites=120, boundary="fixed")
    n = chain.contacts
    y0, ydot0 = toda_soliton(n, 0.0, KAPPA, N0)
    exact, _ = toda_soliton(n, T_END, KAPPA, N0)
    return chain, State.from_strain(chain, y0, ydot0), exact


def test_toda_soliton_exact_dop853(toda_soliton, rel_err):
    # The soliton travels sinh(1) T = 23.5 beads; its tails exp(-2 kappa |n - n0|)
    # are below 1e-17 at the walls.
    chain, state, exact = _toda(toda_soliton)
    run = simulate(chain, state, [T_END], integrator="dop853")
    err = rel_err(run.strain[-1], exact)
    print(f"toda dop853: relative error {err:.2e}")
    assert err <= 1e-8


TODA_STEPS = {"verlet": (0.1, 0.05), "yoshida4": (0.1, 0.05), "blanes_moan4": (0.2, 0.1),
              "yoshida6": (0.2, 0.1)}


@pytest.mark.parametrize("name", COMPOSITIONS)
def test_toda_soliton_global_error_order(name, toda_soliton, rel_err):
    """Global error against the exact soliton at t = 20: observed order within 0.2 of
    the declared order (errors ~1e-2 .. 1e-7, far above the dop853-checked oracle)."""
    chain, state, exact = _toda(toda_soliton)
    errors = [rel_err(simulate(chain, state, [T_END], integrator=name, dt=dt).strain[-1],
                      exact) for dt in TODA_STEPS[name]]
    order = math.log2(errors[0] / errors[1])
    print(f"toda {name}: errors {errors}, observed order {order:.3f}")
    assert order == pytest.approx(INTEGRATORS[name].order, abs=0.2)


# -- d0 = 0 scaling -----------------------------------------------------------------------------
@pytest.mark.parametrize(("p", "lam"), [(1.5, 16.0), (2.3, 3.0), (3.0, 0.25)])
def test_sonic_vacuum_scaling_law(p, lam):
    """If y(n, t) solves the d0 = 0 chain, so does lam y(n, lam^((p-1)/2) t).  A striker
    of speed V has zero strain, so the scaled initial state is a striker of speed
    lam^((p+1)/2) V.  Verlet with dt scaled by lam^(-(p-1)/2) is conjugate to the
    first run under the scaling: the runs agree to round-off (exactly for p = 3/2,
    lam = 16, where every factor is a power of two)."""
    chain = Chain(law=Hertz(p=p, delta0=0.0), sites=150, boundary="fixed")
    s = lam ** ((p - 1) / 2)
    v1 = 0.1
    t = np.array([10.0, 30.0, 60.0])
    r1 = simulate(chain, State.striker(chain, v1), s * t, integrator="verlet", dt=0.1)
    r2 = simulate(chain, State.striker(chain, v1 * lam ** ((p + 1) / 2)), t,
                  integrator="verlet", dt=0.1 / s)
    assert r1.strain.min() < 0  # contacts opened: the clipped law was exercised
    np.testing.assert_allclose(r2.strain, lam * r1.strain, rtol=0,
                               atol=1e-12 * np.abs(r2.strain).max())


def test_sonic_vacuum_scaling_law_dop853(rel_err):
    """The same law through the adaptive reference, whose error is independent of the
    scaling: agreement within the two runs' tolerance-driven errors (~1e-6 here,
    contacts opening make the force non-smooth)."""
    p, lam = 2.3, 3.0
    chain = Chain(law=Hertz(p=p, delta0=0.0), sites=100, boundary="fixed")
    s = lam ** ((p - 1) / 2)
    t = np.array([10.0, 30.0])
    r1 = simulate(chain, State.striker(chain, 0.1), s * t, integrator="dop853")
    r2 = simulate(chain, State.striker(chain, 0.1 * lam ** ((p + 1) / 2)), t,
                  integrator="dop853")
    assert rel_err(r2.strain, lam * r1.strain) <= 1e-5


def _front(run, bead):
    """(time, value) of the peak of y_bead(t) in the record (parabola through 3 points)."""
    ts, ys = run.record_t, run.record_strain[:, bead]
    i = int(np.argmax(ys))
    y0, y1, y2 = ys[i - 1:i + 2]
    d = 0.5 * (y0 - y2) / (y0 - 2 * y1 + y2)
    return ts[i] + d * (ts[1] - ts[0]), y1 - 0.25 * (y0 - y2) * d


@pytest.mark.parametrize("p", [1.5, 2.5])
def test_solitary_wave_speed_scales_with_amplitude(p):
    """c = kappa_p A^((p-1)/2): the speed ratio of the solitary waves launched by two
    strikers equals (A1/A2)^((p-1)/2).  Both runs use the same dt and record (not the
    conjugate steps above), so this also measures the discretisation: peak times from
    a parabola through a 0.02 record, over 100 beads of travel (~1e-4 relative)."""
    chain = Chain(law=Hertz(p=p, delta0=0.0), sites=240, boundary="fixed")
    waves = []
    for v in (0.1, 1.0):
        run = simulate(chain, State.striker(chain, v), [300.0 * v ** -((p - 1) / (p + 1))],
                       integrator="verlet", dt=0.02, record=0.02)
        (t1, _), (t2, amp) = _front(run, 100), _front(run, 200)
        waves.append((100.0 / (t2 - t1), amp))
    (c1, a1), (c2, a2) = waves
    print(f"p={p}: speeds {c1:.5f} {c2:.5f}, amplitudes {a1:.5f} {a2:.5f}")
    assert a2 / a1 == pytest.approx(10 ** (2 / (p + 1)), rel=1e-3)
    assert c1 / c2 == pytest.approx((a1 / a2) ** ((p - 1) / 2), rel=1e-3)


# -- fixed step against the adaptive reference --------------------------------------------------
def test_verlet_matches_dop853_on_pulse(sech_pulse, rel_err):
    """Verlet's global error is C dt^2: |y - y_ref| / dt^2 is the same constant at
    dt and dt/2 (within 10%), and the reference's own error (rtol 1e-12) is ~1e-10."""
    chain = Chain(law=Hertz(p=1.5, delta0=0.01), sites=200, boundary="periodic")
    state = sech_pulse(chain, a=0.01, b=0.3, center=50)
    times = [10.0, 30.0]
    ref = simulate(chain, state, times, integrator=DOP853(rtol=1e-12, atol=1e-15))
    dts = (0.2, 0.1)
    consts = [rel_err(simulate(chain, state, times, integrator="verlet", dt=dt).strain,
                      ref.strain) / dt**2 for dt in dts]
    print(f"verlet vs dop853: C = {consts}")
    assert consts[1] == pytest.approx(consts[0], rel=0.1)
    assert consts[1] * dts[1] ** 2 < 1e-3


def test_contact_loss_striker_forces_and_energy(rel_err, energy_drift):
    """d0 = 0 striker: contacts open behind the wave (negative strain) while the forces
    stay >= 0; the force is C^1 at opening (p = 3/2), so Verlet's energy error stays
    second order and within the harmonic estimate: Verlet's shadow energy differs from
    H by a relative (h omega)^2/4 on a mode omega, with omega_max = 2 / (Verlet's
    stability bound).  The run matches dop853 within C dt^2."""
    law = Hertz(p=1.5, delta0=0.0)
    chain = Chain(law=law, sites=150, boundary="fixed")
    state = State.striker(chain, 0.5)
    times = np.arange(0.0, 60.5, 2.0)
    runs = [simulate(chain, state, times, integrator="verlet", dt=dt) for dt in (0.1, 0.05)]
    assert runs[1].strain.min() < -1e-3
    assert np.all(law.force(runs[1].strain) >= 0)
    e1, e2 = (energy_drift(r) for r in runs)
    print(f"contact loss: energy errors {e1:.2e} {e2:.2e}")
    assert math.log2(e1 / e2) == pytest.approx(2.0, abs=0.2)
    omega_max = 2.0 / stability_bound(chain, state, "verlet")
    assert e2 <= (0.05 * omega_max) ** 2 / 4
    ref = simulate(chain, state, times, integrator=DOP853(rtol=1e-12, atol=1e-15))
    d1, d2 = (rel_err(r.strain, ref.strain) for r in runs)
    assert math.log2(d1 / d2) == pytest.approx(2.0, abs=0.3)


CASES = {
    # name: (law, boundary, masses, damping, initial state)
    "p2.3-fixed-striker": (Hertz(p=2.3), "fixed", None, 0.0, "striker"),
    "p2.3-free-pulse": (Hertz(p=2.3, delta0=0.05), "free", None, 0.0, "pulse"),
    "p2.3-periodic-pulse": (Hertz(p=2.3, delta0=0.05), "periodic", None, 0.0, "pulse"),
    "p0.7-periodic-pulse": (Hertz(p=0.7, delta0=0.05), "periodic", None, 0.0, "pulse"),
    "p2.3-fixed-dimer-damped": (Hertz(p=2.3, delta0=0.05), "fixed", "dimer", 0.05, "pulse"),
    "p1.5-fixed-piston": (Hertz(p=1.5), "fixed", None, 0.0, "piston"),
    "p2.3-fixed-piston": (Hertz(p=2.3), "fixed", None, 0.0, "piston"),
    "p1.5-free-dimer": (Hertz(p=1.5, delta0=0.05), "free", "dimer", 0.0, "pulse"),
    "toda-periodic-damped": (Toda(a=1.0, b=1.0), "periodic", None, 0.05, "pulse"),
}


@pytest.mark.parametrize("case", CASES)
def test_verlet_matches_dop853(case, sech_pulse, rel_err):
    """Every kernel path (general p through numpy's power, half-integer p compiled;
    each boundary; masses, damping and a moving wall) against the adaptive reference:
    Verlet's difference is C dt^2 (the ratio at dt, dt/2 gives order 2 within 0.3)."""
    law, boundary, masses, damping, kind = CASES[case]
    n = 120
    chain = Chain(law=law, sites=n, boundary=boundary, damping=damping,
                  masses=None if masses is None else np.tile([1.0, 2.5], n // 2))
    state = {"striker": lambda: State.striker(chain, 0.5),
             "piston": lambda: State.piston(chain, 0.05),
             "pulse": lambda: sech_pulse(chain, a=0.02, center=40)}[kind]()
    times = [10.0, 30.0]
    ref = simulate(chain, state, times, integrator=DOP853(rtol=1e-12, atol=1e-15))
    d1, d2 = (rel_err(simulate(chain, state, times, integrator="verlet", dt=dt).strain,
                      ref.strain) for dt in (0.05, 0.025))
    print(f"{case}: verlet vs dop853 {d1:.2e} {d2:.2e}, order {math.log2(d1 / d2):.3f}")
    assert math.log2(d1 / d2) == pytest.approx(2.0, abs=0.3)
    assert d2 < 1e-3


HIGH_ORDER_STEPS = {"yoshida4": (0.2, 0.1), "blanes_moan4": (0.4, 0.2), "yoshida6": (0.4, 0.2)}


@pytest.mark.parametrize("kind", ["pulse", "piston"])
@pytest.mark.parametrize("p", [1.5, 2.3])
def test_high_order_matches_dop853(p, kind, sech_pulse, rel_err):
    """The compositions keep their order on both kernel paths (compiled p = 3/2, numpy
    power p = 2.3) and with a moving wall, whose position each stage must take at its
    own intermediate time (a stage-time error would cap the order at 1 or 2).
    Precompressed (d0 = 0.1), no contact opens: the solution is smooth."""
    chain = Chain(law=Hertz(p=p, delta0=0.1), sites=120, boundary="fixed")
    state = State.piston(chain, 0.01) if kind == "piston" else sech_pulse(chain, a=0.1,
                                                                          center=40)
    times = [10.0, 30.0]
    ref = simulate(chain, state, times, integrator=DOP853(rtol=1e-13, atol=1e-16))
    orders = {}
    for name, dts in HIGH_ORDER_STEPS.items():
        d1, d2 = (rel_err(simulate(chain, state, times, integrator=name, dt=dt).strain,
                          ref.strain) for dt in dts)
        assert d2 > 1e-11  # far above the reference's own error
        orders[name] = math.log2(d1 / d2)
    print(f"p={p} {kind}: observed orders {orders}")
    for name, order in orders.items():
        assert order == pytest.approx(INTEGRATORS[name].order, abs=0.2), name
