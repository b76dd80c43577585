"""Bad parameters to the lattice's public constructors and functions, table-driven.

Each row: a call, the exception type, and a pattern that the message must match. The
style asks every message to name the parameter in backticks, the value received and the
allowed range; :func:`test_bad_input_message_names_parameter_value_and_range` checks
those three parts on every row, the row's pattern checks the wording.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from lattice import (
    DOP853,
    FPUT,
    Chain,
    Hertz,
    Linear,
    State,
    Toda,
    TooLargeError,
    Verlet,
    Yoshida4,
    get_integrator,
    simulate,
)

NAN, INF = math.nan, math.inf
CHAIN = Chain(law=Hertz(p=1.5, delta0=0.01), sites=8)
PERIODIC = Chain(law=Hertz(p=1.5, delta0=0.01), sites=8, boundary="periodic")
REST = State.from_strain(CHAIN, np.zeros(CHAIN.n_contacts))


def _row(call, error, param, value, allowed):
    """A bad call; its message must contain `param`, the value's text and ``allowed``."""
    return pytest.param(call, error, param, value, allowed, id=f"{param}={value}")


BAD = [
    # force laws
    _row(lambda: Hertz(p=0.0), ValueError, "p", "0.0", r"p > 0"),
    _row(lambda: Hertz(p=-1.5), ValueError, "p", "-1.5", r"p > 0"),
    _row(lambda: Hertz(p=NAN), ValueError, "p", "nan", r"finite"),
    _row(lambda: Hertz(p=INF), ValueError, "p", "inf", r"finite"),
    _row(lambda: Hertz(p="1.5"), TypeError, "p", "'1.5'", r"a real number"),
    _row(lambda: Hertz(p=None), TypeError, "p", "None", r"a real number"),
    _row(lambda: Hertz(p=True), TypeError, "p", "True", r"a real number"),
    _row(lambda: Hertz(p=1 + 2j), TypeError, "p", r"(1+2j)", r"a real number"),
    _row(lambda: Hertz(p=np.array([1.5, 2.0])), TypeError, "p", "array([1.5, 2. ])",
         r"a real number"),
    _row(lambda: Hertz(p=np.array([1.5])), TypeError, "p", "[1.5]", r"a real number"),
    _row(lambda: Hertz(p=1.5, delta0=-0.01), ValueError, "delta0", "-0.01", r"delta0 >= 0"),
    _row(lambda: Hertz(p=1.5, delta0=INF), ValueError, "delta0", "inf", r"finite"),
    _row(lambda: Hertz(p=1.5, contact_loss=False), ValueError, "p", "1.5", r"integer p"),
    _row(lambda: Hertz(p=2.0, contact_loss="no"), TypeError, "contact_loss", "'no'",
         r"True or False"),
    _row(lambda: Hertz(p=2.0, contact_loss=0), TypeError, "contact_loss", "0",
         r"True or False"),
    _row(lambda: Hertz(p=2.0, contact_loss=np.array([True, False])), TypeError,
         "contact_loss", "array([ True, False])", r"True or False"),
    _row(lambda: Linear(k=0.0), ValueError, "k", "0.0", r"k > 0"),
    _row(lambda: Linear(k=1.0, delta0=-1.0), ValueError, "delta0", "-1.0", r"delta0 >= 0"),
    _row(lambda: FPUT(alpha=NAN), ValueError, "alpha", "nan", r"finite"),
    _row(lambda: FPUT(alpha=1.0, beta=-1.0), ValueError, "beta", "-1.0", r"beta >= 0"),
    _row(lambda: FPUT(alpha="x"), TypeError, "alpha", "'x'", r"a real number"),
    _row(lambda: Toda(a=0.0), ValueError, "a", "0.0", r"a > 0"),
    _row(lambda: Toda(a=1.0, b=-INF), ValueError, "b", "-inf", r"finite"),
    # the chain
    _row(lambda: Chain(law="hertz", sites=8), TypeError, "law", "'hertz'", r"force law"),
    _row(lambda: Chain(law=Hertz(p=1.5), sites=2), ValueError, "sites", "2", r"sites >= 3"),
    _row(lambda: Chain(law=Hertz(p=1.5), sites=-5), ValueError, "sites", "-5", r"sites >= 3"),
    _row(lambda: Chain(law=Hertz(p=1.5), sites=8.0), TypeError, "sites", "8.0", r"integer"),
    _row(lambda: Chain(law=Hertz(p=1.5), sites=True), TypeError, "sites", "True", r"integer"),
    _row(lambda: Chain(law=Hertz(p=1.5), sites="8"), TypeError, "sites", "'8'", r"integer"),
    _row(lambda: Chain(law=Hertz(p=1.5), sites=8, boundary="open"), ValueError, "boundary",
         "'open'", r"fixed, free, periodic"),
    _row(lambda: Chain(law=Hertz(p=1.5), sites=8, boundary=None), ValueError, "boundary",
         "None", r"fixed, free, periodic"),
    _row(lambda: Chain(law=Hertz(p=1.5), sites=8, boundary=np.array(["fixed", "free"])),
         ValueError, "boundary", "array(['fixed', 'free']", r"fixed, free, periodic"),
    _row(lambda: Chain(law=Hertz(p=1.5), sites=8, damping=-0.1), ValueError, "damping",
         "-0.1", r"damping >= 0"),
    _row(lambda: Chain(law=Hertz(p=1.5), sites=8, damping=NAN), ValueError, "damping", "nan",
         r"finite"),
    _row(lambda: Chain(law=Hertz(p=1.5), sites=3, masses=[1.0, 0.0, 1.0]), ValueError,
         "masses", "0.0", r"masses > 0"),
    _row(lambda: Chain(law=Hertz(p=1.5), sites=3, masses=[1.0, NAN, 1.0]), ValueError,
         "masses", "nan", r"finite"),
    _row(lambda: Chain(law=Hertz(p=1.5), sites=3, masses=[1.0, 1.0]), ValueError, "masses",
         "(2,)", r"\(3,\)"),
    _row(lambda: Chain(law=Hertz(p=1.5), sites=3, masses=["a", "b", "c"]), TypeError,
         "masses", "'a'", r"numbers"),
    # states
    _row(lambda: State.from_strain(CHAIN, np.zeros(3)), ValueError, "strain", "(3,)",
         r"\(9,\)"),
    _row(lambda: State.from_strain(CHAIN, np.full(9, NAN)), ValueError, "strain", "nan",
         r"finite"),
    _row(lambda: State.from_strain(CHAIN, "flat"), TypeError, "strain", "'flat'", r"numbers"),
    _row(lambda: State.from_strain(CHAIN, None), TypeError, "strain", "None", r"numbers"),
    _row(lambda: State.from_strain(CHAIN, np.zeros(9), np.full(9, INF)), ValueError,
         "strain_rate", "inf", r"finite"),
    _row(lambda: State.from_displacement(CHAIN, np.zeros(8), np.zeros(9)), ValueError, "v",
         "(9,)", r"\(8,\)"),
    _row(lambda: State.from_displacement(CHAIN, np.zeros(8), np.zeros(8), walls=(0.0, NAN)),
         ValueError, "walls[1]", "nan", r"finite"),
    _row(lambda: State.from_displacement(CHAIN, np.zeros(8), np.zeros(8), walls=3), TypeError,
         "walls", "3", r"a pair \(left, right\)"),
    _row(lambda: State.from_displacement(CHAIN, np.zeros(8), np.zeros(8), walls=(1.0,)),
         TypeError, "walls", "(1.0,)", r"a pair \(left, right\)"),
    _row(lambda: State.from_displacement(CHAIN, np.zeros(8), np.zeros(8), walls="ab"),
         TypeError, "walls", "'ab'", r"a pair \(left, right\)"),
    _row(lambda: State.from_displacement(CHAIN, np.zeros(8), np.zeros(8), winding=INF),
         ValueError, "winding", "inf", r"finite"),
    _row(lambda: State.striker(CHAIN, velocity=NAN), ValueError, "velocity", "nan", r"finite"),
    _row(lambda: State.striker(CHAIN, velocity=0.1, bead=8), ValueError, "bead", "8",
         r"0 <= bead < 8"),
    _row(lambda: State.striker(CHAIN, velocity=0.1, bead=-1), ValueError, "bead", "-1",
         r"0 <= bead < 8"),
    _row(lambda: State.striker(CHAIN, velocity=0.1, bead=1.5), TypeError, "bead", "1.5",
         r"integer"),
    _row(lambda: State.striker(CHAIN, velocity=0.1, bead="0"), TypeError, "bead", "'0'",
         r"integer"),
    _row(lambda: State.piston(CHAIN, velocity=0.0), ValueError, "velocity", "0.0",
         r"velocity > 0"),
    _row(lambda: State.piston(CHAIN, velocity=-INF), ValueError, "velocity", "-inf",
         r"finite"),
    _row(lambda: State.piston(PERIODIC, velocity=0.1), ValueError, "boundary", "'periodic'",
         r"'fixed'"),
    # integrators
    _row(lambda: get_integrator("rk4"), ValueError, "integrator", "'rk4'", r"verlet, "),
    _row(lambda: get_integrator("Verlet"), ValueError, "integrator", "'Verlet'",
         r"did you mean 'verlet'"),
    _row(lambda: get_integrator(None), ValueError, "integrator", "None", r"verlet, "),
    _row(lambda: get_integrator(3), ValueError, "integrator", "3", r"verlet, "),
    _row(lambda: get_integrator(np.array([1.0, 2.0])), ValueError, "integrator",
         "array([1., 2.])", r"verlet, "),
    _row(lambda: get_integrator(["verlet"]), ValueError, "integrator", "['verlet']",
         r"verlet, "),
    _row(lambda: get_integrator("verlet", dt=0.0), ValueError, "dt", "0.0", r"dt > 0"),
    _row(lambda: get_integrator("verlet", dt=NAN), ValueError, "dt", "nan", r"finite"),
    _row(lambda: get_integrator("verlet", dt="0.1"), TypeError, "dt", "'0.1'", r"real number"),
    _row(lambda: Verlet(dt=-0.1), ValueError, "dt", "-0.1", r"dt > 0"),
    _row(lambda: Yoshida4(dt=INF), ValueError, "dt", "inf", r"finite"),
    _row(lambda: DOP853(rtol=0.0), ValueError, "rtol", "0.0", r"rtol > 0"),
    _row(lambda: DOP853(atol=NAN), ValueError, "atol", "nan", r"finite"),
    # simulate
    _row(lambda: simulate("chain", REST, [1.0]), TypeError, "chain", "'chain'", r"Chain"),
    _row(lambda: simulate(CHAIN, None, [1.0]), TypeError, "state", "None", r"State"),
    _row(lambda: simulate(CHAIN, REST, []), ValueError, "times", "(0,)", r"non-empty"),
    _row(lambda: simulate(CHAIN, REST, [[1.0, 2.0]]), ValueError, "times", "(1, 2)",
         r"1-D"),
    _row(lambda: simulate(CHAIN, REST, [0.0, NAN]), ValueError, "times", "nan", r"finite"),
    _row(lambda: simulate(CHAIN, REST, [-1.0, 1.0]), ValueError, "times", "-1.0",
         r"times >= 0"),
    _row(lambda: simulate(CHAIN, REST, [2.0, 1.0]), ValueError, "times", "1.0",
         r"strictly increasing"),
    _row(lambda: simulate(CHAIN, REST, "soon"), TypeError, "times", "'soon'", r"numbers"),
    _row(lambda: simulate(CHAIN, REST, [1.0], integrator="rk45"), ValueError, "integrator",
         "'rk45'", r"dop853"),
    _row(lambda: simulate(CHAIN, REST, [1.0], integrator="verlet", dt=-1.0), ValueError, "dt",
         "-1.0", r"dt > 0"),
    _row(lambda: simulate(CHAIN, REST, [1.0], integrator="verlet", dt=100.0), ValueError,
         "dt", "100.0", r"0 < dt <= "),
    _row(lambda: simulate(CHAIN, REST, [1.0], integrator="dop853", dt=0.1), ValueError, "dt",
         "0.1", r"adaptive"),
    _row(lambda: simulate(CHAIN, REST, [1.0], record=0.0), ValueError, "record", "0.0",
         r"record > 0"),
    _row(lambda: simulate(CHAIN, REST, [1.0], record=NAN), ValueError, "record", "nan",
         r"finite"),
    _row(lambda: simulate(CHAIN, REST, [1.0], stop=3), TypeError, "stop", "3", r"callable"),
    # sizes: counted and refused before anything of theirs is made (TooLargeError)
    _row(lambda: simulate(CHAIN, REST, [10.0], record=1e-9), TooLargeError, "record", "1e-09",
         r"record >= \S+ here, or a larger `max_memory`"),
    _row(lambda: simulate(CHAIN, REST, [10.0], record=5e-324), TooLargeError, "record",
         "5e-324", r"record >= \S+ here"),
    _row(lambda: simulate(CHAIN, REST, [1e300], record=1.0), TooLargeError, "record", "1.0",
         r"record >= \S+ here"),
    _row(lambda: simulate(CHAIN, REST, np.linspace(0.0, 10.0, 10**6), max_memory=2**20),
         TooLargeError, "times", "1000000 snapshot times", r"at most about \d+ times here"),
    _row(lambda: simulate(CHAIN, REST, [1.0], max_memory=0.0), ValueError, "max_memory", "0.0",
         r"max_memory > 0"),
]


@pytest.mark.parametrize(("call", "error", "param", "value", "allowed"), BAD)
def test_bad_input_message_names_parameter_value_and_range(call, error, param, value,
                                                           allowed):
    with pytest.raises(error) as info:
        call()
    msg = str(info.value)
    assert f"`{param}`" in msg, msg
    assert value in msg, f"value {value!r} not shown: {msg}"
    assert re.search(allowed, msg), f"allowed range {allowed!r} not shown: {msg}"
    assert len(msg.splitlines()) == 1, msg


def test_bad_input_state_of_another_chain_is_refused():
    other = Chain(law=Hertz(p=1.5), sites=5)
    with pytest.raises(ValueError, match=r"`state` has 8 beads; the chain has `sites` = 5"):
        simulate(other, REST, [1.0])


def test_bad_input_good_values_still_pass():
    # the same constructors with values on the edge of the allowed ranges
    assert Hertz(p=1.5, delta0=0.0).delta0 == 0.0
    assert Hertz(p=np.float64(2.0), contact_loss=False).p == 2.0
    assert Hertz(p=2.0, contact_loss=np.bool_(False)).contact_loss is False
    assert Chain(law=Linear(k=1.0), sites=np.int64(3)).sites == 3
    assert State.striker(CHAIN, velocity=0.1, bead=np.int64(7)).v[7] == 0.1
    run = simulate(CHAIN, REST, [0.0, 0.5], integrator="verlet", dt=0.05)
    assert run.strain.shape == (2, CHAIN.n_contacts)


def test_a_run_too_large_is_refused_before_its_arrays_exist():
    """Ten million snapshot times on a 100-bead chain (34 GiB at the end) and a record
    every 1e-9 (17 TiB): refused in well under a second, allocating next to nothing
    beyond the times given; what fits runs (a ``ValueError``: nothing ran)."""
    import time
    import tracemalloc

    chain = Chain(law=Hertz(p=1.5), sites=100)
    y = np.zeros(chain.n_contacts)
    y[50] = 0.01
    state = State.from_strain(chain, y)
    many = np.linspace(0.0, 10.0, 10**7)  # 80 MB, the caller's
    for kwargs, word in ((dict(times=many), "`times` holds 10000000"),
                         (dict(times=[10.0], record=1e-9), "`record` = 1e-09")):
        tracemalloc.start()
        start = time.perf_counter()
        with pytest.raises(TooLargeError, match=word) as info:
            simulate(chain, state, **kwargs)
        seconds = time.perf_counter() - start
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        assert isinstance(info.value, ValueError) and "\n" not in str(info.value)
        assert seconds < 5.0, seconds
        assert peak < 2 * many.nbytes, peak  # its checks' temporaries, not 34 GiB
    run = simulate(chain, state, [10.0], record=1.0, max_memory=2**20)  # 11 rows fit 1 MiB
    assert run.record_t.size == 11


def test_the_progress_bar_counts_whole_time_units(capsys):
    """Off a terminal tqdm prints ``n/total``: the total is whole units of lattice time
    (``2501`` for an end at 2500.5), never a float like ``0/2500.5``."""
    chain = Chain(law=Hertz(p=1.5), sites=20)
    y = np.zeros(chain.n_contacts)
    y[10] = 0.01
    simulate(chain, State.from_strain(chain, y), [2500.5], progress=True)
    err = capsys.readouterr().err
    assert "/2501 " in err and "2500.5" not in err, err
    assert not re.search(r"\d+\.\d+/", err) and not re.search(r"/\d+\.\d", err), err
