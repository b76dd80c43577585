"""Integrators: the registry, the composition tables' invariants (consistency,
symmetry, stability limits), the order conditions checked numerically on a
nonlinear oscillator, and the observed energy-error order on the chain."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lattice import (
    DOP853,
    INTEGRATORS,
    Auto,
    BlanesMoan4,
    Chain,
    Hertz,
    Linear,
    Verlet,
    Yoshida4,
    Yoshida6,
    get_integrator,
    simulate,
    stability_bound,
)
from lattice.integrators import Composition

COMPOSITIONS = [name for name, cls in INTEGRATORS.items() if issubclass(cls, Composition)]


def _one_step_matrix(method, theta):
    """The one-step map of the method on q'' = -q, h = theta, in (q, p)."""
    m = np.eye(2)
    for i, bi in enumerate(method.b):
        m = np.array([[1.0, 0.0], [-bi * theta, 1.0]]) @ m
        if i < len(method.a):
            m = np.array([[1.0, method.a[i] * theta], [0.0, 1.0]]) @ m
    return m


def _kick_drift(method, h, q, p, force):
    for i, bi in enumerate(method.b):
        p = p + bi * h * force(q)
        if i < len(method.a):
            q = q + method.a[i] * h * p
    return q, p


def test_integrators_registry_lists_every_method():
    assert list(INTEGRATORS) == ["verlet", "yoshida4", "blanes_moan4", "yoshida6", "dop853",
                                 "auto"]
    assert COMPOSITIONS == ["verlet", "yoshida4", "blanes_moan4", "yoshida6"]
    for name, cls in INTEGRATORS.items():
        assert cls.name == name


@pytest.mark.parametrize("name", COMPOSITIONS)
def test_composition_tables_are_consistent(name):
    method = INTEGRATORS[name]()
    assert len(method.b) == len(method.a) + 1
    assert method.stages == len(method.a)
    assert sum(method.a) == pytest.approx(1.0, rel=1e-14)
    assert sum(method.b) == pytest.approx(1.0, rel=1e-14)


@pytest.mark.parametrize("name", COMPOSITIONS)
def test_composition_tables_are_palindromic(name):
    # Symmetric compositions are time-reversible (and of even order).
    method = INTEGRATORS[name]()
    np.testing.assert_allclose(method.a, method.a[::-1], rtol=1e-14)
    np.testing.assert_allclose(method.b, method.b[::-1], rtol=1e-14)


def test_verlet_stability_limit_is_two():
    assert Verlet().stability == pytest.approx(2.0, rel=1e-9)


@pytest.mark.parametrize("name", COMPOSITIONS)
def test_composition_stability_limit_bounds_the_stable_interval(name):
    # |tr M| < 2 (rotation-like, stable) on all of (0, limit); >= 2 just past it.
    method = INTEGRATORS[name]()
    limit = method.stability
    thetas = np.linspace(1e-3, limit * (1 - 1e-6), 4001)
    traces = np.array([abs(np.trace(_one_step_matrix(method, t))) for t in thetas])
    assert np.all(traces < 2.0)
    assert abs(np.trace(_one_step_matrix(method, limit * (1 + 1e-6)))) >= 2.0


def test_composition_stability_limits_known_values():
    # The Forest-Ruth triple jump is stable for h*omega < 1.5734 (published value).
    assert Yoshida4().stability == pytest.approx(1.5734, rel=1e-4)
    assert BlanesMoan4().stability > Yoshida4().stability


@pytest.mark.parametrize("name", COMPOSITIONS)
def test_composition_one_step_error_order(name):
    """Order conditions, checked numerically: on the pendulum q'' = -sin q the local
    error of one step scales as h^(order+1)."""
    method = INTEGRATORS[name]()
    q0, p0 = 2.0, 1.5
    hs = np.array([0.2, 0.1, 0.05])
    errors = []
    for h in hs:
        ref = solve_ivp(lambda t, z: [z[1], -np.sin(z[0])], (0.0, h), [q0, p0],
                        method="DOP853", rtol=1e-13, atol=1e-16).y[:, -1]
        q, p = _kick_drift(method, h, q0, p0, lambda q: -np.sin(q))
        errors.append(np.hypot(q - ref[0], p - ref[1]))
    rates = np.log2(np.array(errors[:-1]) / errors[1:])
    print(f"{name}: one-step errors {errors}, rates {rates}")
    assert rates[-1] == pytest.approx(method.order + 1, abs=0.2)


@pytest.mark.parametrize("name", COMPOSITIONS)
def test_composition_one_step_map_is_symplectic(name):
    method = INTEGRATORS[name]()
    assert np.linalg.det(_one_step_matrix(method, 0.7)) == pytest.approx(1.0, rel=1e-14)


ENERGY_STEPS = {  # dt halving, 3 levels, all in the asymptotic regime (see the test)
    "verlet": [0.25, 0.125, 0.0625],
    "yoshida4": [0.5, 0.25, 0.125],
    "blanes_moan4": [0.5, 0.25, 0.125],
    "yoshida6": [0.5, 0.25, 0.125],
}


@pytest.mark.parametrize("name", COMPOSITIONS)
def test_composition_energy_error_order(name, sech_pulse, energy_drift, observed_order):
    """max_t |H(t) - H(0)| of a symplectic method is O(dt^order): measure the order on a
    smooth precompressed pulse (Hertz p = 1.5, d0 = 0.05, amplitude 0.2) of a
    200-bead periodic chain.  Snapshots every 1.0, so every dt divides the spacing
    exactly; the errors run from ~1e-4 to ~1e-10, far above round-off (~1e-14)."""
    chain = Chain(law=Hertz(p=1.5, delta0=0.05), sites=200, boundary="periodic")
    state = sech_pulse(chain, a=0.2, b=0.3, center=60)
    times = np.arange(0.0, 40.5, 1.0)
    dts = ENERGY_STEPS[name]
    errors = [energy_drift(simulate(chain, state, times, integrator=name, dt=dt))
              for dt in dts]
    order = observed_order(dts, errors)
    print(f"{name}: energy errors {errors}, observed order {order:.3f}")
    assert min(errors) > 1e-12
    assert order == pytest.approx(INTEGRATORS[name].order, abs=0.2)


# -- registry and selection ---------------------------------------------------------------
def test_get_integrator_accepts_name_class_instance():
    assert isinstance(get_integrator("yoshida6"), Yoshida6)
    assert get_integrator(Verlet, dt=0.1) == Verlet(dt=0.1)
    inst = BlanesMoan4(dt=0.2)
    assert get_integrator(inst) is inst


def test_get_integrator_rejects_unknown_name_with_suggestion():
    with pytest.raises(ValueError, match=r"`integrator` = 'yoshda4' is unknown; allowed: "
                                         r"verlet, .*; did you mean 'yoshida4'\?"):
        get_integrator("yoshda4")


def test_get_integrator_rejects_dt_for_dop853():
    with pytest.raises(ValueError, match=r"`dt` = 0.1 is not an option of 'dop853'"):
        get_integrator("dop853", dt=0.1)


def test_get_integrator_rejects_dt_given_twice():
    with pytest.raises(ValueError, match=r"`dt` is given twice"):
        get_integrator(Verlet(dt=0.1), dt=0.1)


@pytest.mark.parametrize("dt", [0.0, -0.1])
def test_composition_rejects_nonpositive_dt(dt):
    with pytest.raises(ValueError, match=r"`dt` = .* is out of range; allowed: dt > 0"):
        Verlet(dt=dt)


@pytest.mark.parametrize("key", ["rtol", "atol"])
def test_dop853_rejects_nonpositive_tolerance(key):
    with pytest.raises(ValueError, match=rf"`{key}` = 0.0 is out of range; allowed: {key} > 0"):
        DOP853(**{key: 0.0})


@pytest.mark.parametrize(("law", "damping", "expected"), [
    (Hertz(p=1.5, delta0=0.1), 0.0, BlanesMoan4),
    (Hertz(p=1.5, delta0=0.0), 0.0, Verlet),
    (Hertz(p=0.5, delta0=0.1), 0.0, Verlet),
    (Hertz(p=1.5, delta0=0.1), 0.1, Verlet),
    (Linear(k=1.0), 0.0, BlanesMoan4),
])
def test_auto_chooses_by_smoothness(law, damping, expected):
    chain = Chain(law=law, sites=10, damping=damping)
    chosen = Auto(dt=0.05).choose(chain)
    assert type(chosen) is expected
    assert chosen.dt == 0.05


def test_stability_bound_scales_with_integrator_limit(sech_pulse):
    chain = Chain(law=Hertz(p=1.5, delta0=0.05), sites=100)
    state = sech_pulse(chain)
    bound = stability_bound(chain, state, "verlet")
    assert stability_bound(chain, state, "yoshida6") == pytest.approx(
        bound * Yoshida6().stability / 2.0, rel=1e-9)
    assert stability_bound(chain, state, "dop853") == np.inf


# -- auto by need: smoothness from the state ---------------------------------------------
def _pulse(p, d0, a, b=0.2, sites=600):
    from lattice import State

    chain = Chain(law=Hertz(p=p, delta0=d0), sites=sites)
    n = chain.contacts.astype(float)
    z = b * (n - sites / 4)
    y0 = a / np.cosh(z)
    return chain, State.simple_wave(chain, y0, -b * np.tanh(z) * y0, eps=1.0)


@pytest.mark.parametrize(("p", "d0", "a", "expected"), [
    (0.7, 0.02, 0.005, BlanesMoan4),   # smooth p < 1 chain: no contact can open
    (0.5, 0.01, 1.0, Verlet),          # contacts open at p < SINGULAR_P
    (0.2, 1e-3, 1.0, Verlet),
    (1.5, 1e-6, 1.0, BlanesMoan4),     # contacts open, p >= SINGULAR_P, none at the kink
    (1.5, 0.0, 0.01, Verlet),          # the sonic vacuum
    (0.5, 0.0, 0.01, Verlet),
    (1.5, 0.01, 0.01, BlanesMoan4),    # contacts may open, but none starts at the kink
    (2.5, 0.0, 0.01, BlanesMoan4),     # the sonic vacuum with a force C^2 at the kink
])
def test_auto_chooses_by_the_state(p, d0, a, expected):
    chain, state = _pulse(p, d0, a)
    assert type(Auto().choose(chain, state)) is expected


def test_auto_margin_counts_the_kinetic_reach():
    """A struck bead: no strain at all, yet its kinetic energy can open a contact."""
    from lattice import State
    from lattice.integrators import stays_smooth

    chain = Chain(law=Hertz(p=1.5, delta0=0.01), sites=50)
    calm = State.from_displacement(chain, np.zeros(50), np.zeros(50))
    assert stays_smooth(chain, calm)
    v = np.zeros(50)
    v[25] = 1.0  # far more than W(-d0) = d0^2.5 * 0.6 in kinetic energy
    assert not stays_smooth(chain, State.from_displacement(chain, np.zeros(50), v))
    v[25] = 1e-6
    assert stays_smooth(chain, State.from_displacement(chain, np.zeros(50), v))


def test_simulate_auto_uses_the_state(sech_pulse):
    chain, state = _pulse(0.7, 0.02, 0.005, sites=120)
    from lattice import simulate

    run = simulate(chain, state, [1.0])
    assert run.stats.integrator == "blanes_moan4"
