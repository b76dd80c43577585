"""Every lattice path that switched to the power kernel against the same computation with
``np.power``: the compiled step loop over 10^4 steps, and ``dop853``'s accelerations."""

from __future__ import annotations

import numpy as np
import pytest

from lattice import Chain, Hertz, simulate
from lattice import _power as P
from lattice.integrators import Verlet
from lattice.simulate import _System

#: The two powers differ by at most this relative amount per force evaluation: the
#: kernel's bound plus np.power's own (at most 1 ulp), in units of eps.
EPS = (P.BOUND_ULP + 1.0) * np.finfo(float).eps
STEPS = 10_000


def _numpy_verlet(chain, state, h, n):
    """Velocity Verlet on a fixed-wall, unit-mass Hertz chain with ``np.power`` forces,
    the operations in the order of the compiled loop."""
    d0, p = chain.law.delta0, chain.law.p
    u, v = state.u.copy(), state.v.copy()
    wl, wr = state.walls
    y = np.empty(u.size + 1)

    def forces():
        y[1:-1] = u[:-1] - u[1:]
        y[0], y[-1] = wl - u[0], u[-1] - wr
        return np.power(np.maximum(d0 + y, 0.0), p)

    f = forces()
    for _ in range(n):
        v += 0.5 * h * (f[:-1] - f[1:])
        u += h * v
        f = forces()
        v += 0.5 * h * (f[:-1] - f[1:])
    return u, v


@pytest.mark.parametrize(("p", "d0"), [(1.37, 0.01), (0.7, 0.02), (2.7, 0.0)])
def test_general_p_run_agrees_with_np_power_to_the_propagated_bound(p, d0, sech_pulse):
    r"""The propagated bound, errors added and none amplified: each half kick changes a
    velocity by at most :math:`(h/2)\,2\,\epsilon F_{max}`, so after time ``T``
    :math:`|\delta v| \le 2 \epsilon F_{max} T` and the drifts give
    :math:`|\delta y| \le 2 \epsilon F_{max} T^2` (``epsilon`` = EPS, ``F_max`` the largest
    force of the run).  Over 10^4 steps of this pulse the velocity differences are
    0.14, 0.03 and 0.49 of their bound (measured), the strains' far less: no
    amplification beyond rounding on this time scale."""
    chain = Chain(law=Hertz(p=p, delta0=d0), sites=192, boundary="fixed")
    state = sech_pulse(chain, a=0.01, b=0.3, center=60)
    h = 0.05
    end = STEPS * h
    run = simulate(chain, state, [end], integrator=Verlet(dt=h))
    assert run.stats.steps == STEPS
    u_ref, v_ref = _numpy_verlet(chain, state, end / STEPS, STEPS)
    y_ref = chain.strain(u_ref, state.walls, state.winding)
    f_max = (d0 + max(np.abs(y_ref).max(), np.abs(state.strain(chain)).max())) ** p
    dv = np.abs(run.velocity[-1] - v_ref).max()
    dy = np.abs(run.strain[-1] - y_ref).max()
    assert dv <= 2 * EPS * f_max * end
    assert dy <= 2 * EPS * f_max * end**2
    assert dv + dy > 0.0  # the two powers do differ: the comparison is not vacuous


@pytest.mark.parametrize(("p", "d0"), [(1.37, 0.0), (0.7, 0.02)])
def test_dop853_accelerations_agree_with_np_power(p, d0, sech_pulse):
    chain = Chain(law=Hertz(p=p, delta0=d0), sites=64, boundary="fixed")
    state = sech_pulse(chain, a=0.01, b=0.3, center=20)
    sys = _System(chain, state)
    z = np.concatenate([state.u, state.v])
    acc = sys.rhs(0.0, z)[chain.sites:]
    y = state.strain(chain)
    f = np.power(np.maximum(d0 + y, 0.0), p)
    expected = f[:-1] - f[1:]
    scale = np.abs(f).max()
    np.testing.assert_allclose(acc, expected, rtol=0, atol=2 * EPS * scale)
