"""Bad parameters to the continuum's public constructors and functions, table-driven.

Each row: a call, the exception type, the parameter, the text of the value and a pattern
for the allowed range; the message must contain all three (the style's rule), on one line.
For an argument of the wrong class (a string where a Flux goes) the value shown is the
class name.
"""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from continuum import (
    Flux,
    IncompleteRunError,
    Sech,
    Step,
    TooLargeError,
    characteristic_profile,
    get_solver,
    lax_oleinik,
    shock_time,
    solve,
)
from continuum.fv import Grid

NAN, INF = math.nan, math.inf
FLUX = Flux(p=1.5, delta0=0.01)
PULSE = Sech(a=0.01, b=0.3)
GRID = Grid(x_min=-20.0, x_max=20.0, cells=40)
X = np.linspace(-5.0, 5.0, 11)


def _row(call, error, param, value, allowed):
    return pytest.param(call, error, param, value, allowed, id=f"{param}={value}")


BAD = [
    # the flux
    _row(lambda: Flux(p=0.0, delta0=0.0), ValueError, "p", "0.0", r"0 < p < inf"),
    _row(lambda: Flux(p=-1.0, delta0=0.0), ValueError, "p", "-1.0", r"0 < p < inf"),
    _row(lambda: Flux(p=NAN, delta0=0.0), ValueError, "p", "nan", r"0 < p < inf"),
    _row(lambda: Flux(p=INF, delta0=0.0), ValueError, "p", "inf", r"0 < p < inf"),
    _row(lambda: Flux(p="1.5", delta0=0.0), TypeError, "p", "'1.5'", r"real number"),
    _row(lambda: Flux(p=None, delta0=0.0), TypeError, "p", "None", r"real number"),
    _row(lambda: Flux(p=True, delta0=0.0), TypeError, "p", "True", r"real number"),
    _row(lambda: Flux(p=1.5, delta0=-0.1), ValueError, "delta0", "-0.1", r"0 <= delta0"),
    _row(lambda: Flux(p=1.5, delta0=INF), ValueError, "delta0", "inf", r"0 <= delta0 < inf"),
    _row(lambda: Flux(p=1.5, delta0=0.0, direction=0), ValueError, "direction", "0",
         r"\(1, -1\)"),
    _row(lambda: Flux(p=1.5, delta0=0.0, direction=True), ValueError, "direction", "True",
         r"\(1, -1\)"),
    _row(lambda: Flux(p=1.5, delta0=0.0, direction="right"), ValueError, "direction",
         "'right'", r"\(1, -1\)"),
    _row(lambda: Flux(p=1.5, delta0=0.0, direction=1.5), ValueError, "direction", "1.5",
         r"\(1, -1\)"),
    _row(lambda: Flux(p=1.5, delta0=0.0, direction=np.array([1, -1])), ValueError,
         "direction", "array([ 1, -1])", r"\(1, -1\)"),
    _row(lambda: Flux(p=1.5, delta0=0.0, direction=[1]), ValueError, "direction", "[1]",
         r"\(1, -1\)"),
    _row(lambda: get_solver("characteristics", sample=["averages"]), ValueError, "sample",
         "['averages']", r"'averages', 'centers'"),
    # profiles
    _row(lambda: Sech(a=0.0), ValueError, "a", "0.0", r"0 < a < inf"),
    _row(lambda: Sech(a=-0.01), ValueError, "a", "-0.01", r"0 < a < inf"),
    _row(lambda: Sech(b=NAN), ValueError, "b", "nan", r"0 < b < inf"),
    _row(lambda: Sech(b=INF), ValueError, "b", "inf", r"0 < b < inf"),
    _row(lambda: Sech(center=INF), ValueError, "center", "inf", r"-inf < center < inf"),
    _row(lambda: Sech(a="big"), TypeError, "a", "'big'", r"real number"),
    _row(lambda: Step(left=NAN, right=0.0), ValueError, "left", "nan", r"-inf < left < inf"),
    _row(lambda: Step(left=0.0, right=-INF), ValueError, "right", "-inf", r"< right <"),
    _row(lambda: Step(left=0.0, right=1.0, at=NAN), ValueError, "at", "nan", r"< at <"),
    _row(lambda: Step(left=[1.0], right=0.0), TypeError, "left", "[1.0]", r"real number"),
    # the grid
    _row(lambda: Grid(x_min=NAN, x_max=1.0, cells=4), ValueError, "x_min", "nan", r"finite|inf"),
    _row(lambda: Grid(x_min=0.0, x_max=INF, cells=4), ValueError, "x_max", "inf", r"inf"),
    _row(lambda: Grid(x_min=1.0, x_max=0.0, cells=4), ValueError, "x_max", "0.0",
         r"x_min < x_max"),
    _row(lambda: Grid(x_min=0.0, x_max=1.0, cells=0), ValueError, "cells", "0", r"1 <= cells"),
    _row(lambda: Grid(x_min=0.0, x_max=1.0, cells=2.5), ValueError, "cells", "2.5",
         r"1 <= cells"),
    _row(lambda: Grid(x_min=0.0, x_max=1.0, cells="4"), ValueError, "cells", "'4'",
         r"1 <= cells"),
    _row(lambda: Grid(x_min="a", x_max=1.0, cells=4), TypeError, "x_min", "'a'", r"real"),
    # shock_time
    _row(lambda: shock_time("flux", PULSE), TypeError, "flux", "str", r"Flux"),
    _row(lambda: shock_time(FLUX, None), TypeError, "profile", "None", r"Profile"),
    _row(lambda: shock_time(FLUX, PULSE, theta=0.0), ValueError, "theta", "0.0",
         r"0 < theta < 1"),
    _row(lambda: shock_time(FLUX, PULSE, theta=1.0), ValueError, "theta", "1.0",
         r"0 < theta < 1"),
    _row(lambda: shock_time(FLUX, PULSE, theta=NAN), ValueError, "theta", "nan",
         r"0 < theta < 1"),
    _row(lambda: shock_time(FLUX, PULSE, theta="half"), TypeError, "theta", "'half'",
         r"real number"),
    _row(lambda: shock_time(FLUX, PULSE, domain=(1.0, 0.0)), ValueError, "domain",
         "(1.0, 0.0)", r"lo < hi"),
    _row(lambda: shock_time(FLUX, PULSE, domain=(0.0, INF)), ValueError, "domain",
         "(0.0, inf)", r"lo < hi < inf"),
    _row(lambda: shock_time(FLUX, PULSE, domain=3.0), ValueError, "domain", "3.0",
         r"a pair \(lo, hi\)"),
    # characteristics and Lax-Oleinik
    *[r for fn in (characteristic_profile, lax_oleinik) for r in [
        _row(lambda fn=fn: fn(FLUX, PULSE, X, -1.0), ValueError, "t", "-1.0", r"0 <= t"),
        _row(lambda fn=fn: fn(FLUX, PULSE, X, NAN), ValueError, "t", "nan", r"0 <= t < inf"),
        _row(lambda fn=fn: fn(FLUX, PULSE, X, "1"), TypeError, "t", "'1'", r"real number"),
        _row(lambda fn=fn: fn(FLUX, PULSE, [], 1.0), ValueError, "x", "empty",
             r"at least one point"),
        _row(lambda fn=fn: fn(FLUX, PULSE, [0.0, NAN], 1.0), ValueError, "x", "nan",
             r"finite"),
        _row(lambda fn=fn: fn(FLUX, PULSE, ["a"], 1.0), TypeError, "x", "'a'", r"numbers"),
        _row(lambda fn=fn: fn(FLUX, PULSE, X, 1.0, theta=2.0), ValueError, "theta", "2.0",
             r"0 < theta < 1"),
        _row(lambda fn=fn: fn(1.5, PULSE, X, 1.0), TypeError, "flux", "float", r"Flux"),
        _row(lambda fn=fn: fn(FLUX, "sech", X, 1.0), TypeError, "profile", "str",
             r"Profile"),
    ]],
    # solvers by name, with options
    _row(lambda: get_solver("muscle"), ValueError, "method", "'muscle'", r"'muscl'"),
    _row(lambda: get_solver(None), ValueError, "method", "None", r"'godunov'"),
    _row(lambda: get_solver("muscl", limiter="vanleer"), ValueError, "limiter", "'vanleer'",
         r"'van_leer'"),
    _row(lambda: get_solver("muscl", limiter=3), ValueError, "limiter", "3", r"'minmod'"),
    _row(lambda: get_solver("muscl", time_stepping="rk4"), ValueError, "time_stepping",
         "'rk4'", r"'ssp_rk3'"),
    _row(lambda: get_solver("godunov", cfl=0.0), ValueError, "cfl", "0.0", r"0 < cfl"),
    _row(lambda: get_solver("godunov", cfl=2.0), ValueError, "cfl", "2.0", r"0 < cfl <= 1"),
    _row(lambda: get_solver("godunov", cfl=NAN), ValueError, "cfl", "nan", r"0 < cfl"),
    _row(lambda: get_solver("godunov", boundary="wall"), ValueError, "boundary", "'wall'",
         r"'outflow'"),
    _row(lambda: get_solver("godunov", boundary="inflow"), ValueError, "inflow", "None",
         r"boundary='inflow'"),
    _row(lambda: get_solver("godunov", boundary="inflow", inflow=NAN), ValueError, "inflow",
         "nan", r"inf < inflow < inf"),
    _row(lambda: get_solver("godunov", max_steps=0), ValueError, "max_steps", "0",
         r"1 <= max_steps"),
    _row(lambda: get_solver("godunov", max_steps=1.5), ValueError, "max_steps", "1.5",
         r"1 <= max_steps"),
    _row(lambda: get_solver("godunov", theta=1.5), ValueError, "theta", "1.5",
         r"0 < theta < 1"),
    _row(lambda: get_solver("godunov", width=2), TypeError, "width", "width",
         r"allowed: \['boundary', 'cfl'"),
    _row(lambda: get_solver("characteristics", sample="points"), ValueError, "sample",
         "'points'", r"'averages', 'centers'"),
    _row(lambda: get_solver("lax_oleinik", theta=-0.5), ValueError, "theta", "-0.5",
         r"0 < theta < 1"),
    # solve
    _row(lambda: solve(FLUX, PULSE, GRID, [0.0, 1.0], method="rk4"), ValueError, "method",
         "'rk4'", r"'godunov'"),
    _row(lambda: solve(FLUX, PULSE, "grid", [0.0, 1.0]), TypeError, "grid", "str",
         r"Grid"),
    _row(lambda: solve(None, PULSE, GRID, [0.0, 1.0]), TypeError, "flux", "None", r"Flux"),
    _row(lambda: solve(FLUX, 0.01, GRID, [0.0, 1.0]), TypeError, "profile", "float",
         r"Profile"),
    _row(lambda: solve(FLUX, PULSE, GRID, []), ValueError, "times", "(0,)", r"non-empty"),
    _row(lambda: solve(FLUX, PULSE, GRID, [0.0, NAN]), ValueError, "times", "nan",
         r"0 <= T < inf"),
    _row(lambda: solve(FLUX, PULSE, GRID, [-1.0]), ValueError, "times", "-1.0",
         r"0 <= T < inf"),
    _row(lambda: solve(FLUX, PULSE, GRID, [1.0, 0.5]), ValueError, "times", "[1.0, 0.5]",
         r"strictly increasing"),
    _row(lambda: solve(FLUX, PULSE, GRID, [0.0, 1.0], method="muscl", cfl=-1.0), ValueError,
         "cfl", "-1.0", r"0 < cfl"),
    _row(lambda: solve(FLUX, PULSE, GRID, [0.0, 1.0], method="muscl", limiter="none"),
         ValueError, "limiter", "'none'", r"'minmod'"),
    # sizes: counted before anything is allocated (TooLargeError, a ValueError)
    _row(lambda: Grid(x_min=0.0, x_max=1.0, cells=10**9), TooLargeError, "cells",
         "1000000000", r"1 <= cells <= 134217728"),
    _row(lambda: Grid(x_min=0.0, x_max=1.0, cells=10, max_memory=-1.0), ValueError,
         "max_memory", "-1.0", r"0 < max_memory"),
    _row(lambda: solve(FLUX, PULSE, GRID, np.arange(10.0**4), method="godunov",
                       max_memory=2**20), TooLargeError, "times", "10000 times",
         r"at most \d+ times on this grid"),
    _row(lambda: solve(FLUX, PULSE, GRID, [0.0, 1e300], method="godunov"), IncompleteRunError,
         "max_steps", "1000000", r"raise `max_steps`"),
    _row(lambda: solve(FLUX, PULSE, GRID, [0.0, 1e300], method="muscl"), IncompleteRunError,
         "max_steps", "1000000", r"raise `max_steps`"),
]


@pytest.mark.parametrize(("call", "error", "param", "value", "allowed"), BAD)
def test_bad_input_message_names_parameter_value_and_range(call, error, param, value,
                                                           allowed):
    with pytest.raises(error) as info:
        call()
    msg = str(info.value)
    assert f"`{param}`" in msg or f"'{param}'" in msg, msg
    assert value in msg, f"value {value!r} not shown: {msg}"
    assert re.search(allowed, msg), f"allowed range {allowed!r} not shown: {msg}"
    assert len(msg.splitlines()) == 1, msg


@pytest.mark.parametrize("times", ["soon", None, {"t": 1.0}, [1j]])
def test_bad_input_times_that_are_not_numbers_name_times(times):
    with pytest.raises(TypeError, match=r"^`times` must be a sequence of numbers T >= 0, got "):
        solve(FLUX, PULSE, GRID, times)


def test_bad_input_good_values_on_the_edges_still_pass():
    assert Flux(p=np.float64(1.5), delta0=0, direction=-1).direction == -1
    assert Grid(x_min=0, x_max=1, cells=np.int64(2)).cells == 2
    assert shock_time(FLUX, PULSE, theta=0.5).time > 0
    field = solve(FLUX, PULSE, GRID, [0.0, 1.0], method="godunov", cfl=1.0)
    assert field.strain.shape == (2, 40)


def test_bad_input_sizes_are_refused_at_once_allocating_nothing():
    """``Grid(cells=10**9)`` (30 GiB of its own arrays) and ``godunov`` to ``T = 1e300``
    (about 1e300 steps) are refused before any work: in well under a second, the grid
    without allocating its size; the cap is a keyword, and the grid's is the solve's."""
    import time
    import tracemalloc

    tracemalloc.start()
    start = time.perf_counter()
    with pytest.raises(TooLargeError, match=r"`cells` = 1000000000 needs at least 29.8 GiB"):
        Grid(x_min=0.0, x_max=1.0, cells=10**9)
    assert tracemalloc.get_traced_memory()[1] < 2**20
    tracemalloc.stop()
    with pytest.raises(IncompleteRunError, match=r"godunov: needs at least .*e\+299 steps"):
        solve(FLUX, PULSE, GRID, [0.0, 1e300], method="godunov")
    assert time.perf_counter() - start < 5.0
    big = Grid(x_min=0.0, x_max=1.0, cells=10**9, max_memory=64 * 2**30)  # geometry only
    assert big.cells == 10**9 and big == Grid(x_min=0.0, x_max=1.0, cells=10**9,
                                               max_memory=2**40)
    small = Grid(x_min=-20.0, x_max=20.0, cells=40, max_memory=2**11)  # the solve's cap
    with pytest.raises(TooLargeError, match=r"over `max_memory` = 2 KiB"):
        solve(FLUX, PULSE, small, [0.0, 1.0], method="godunov")
    assert solve(FLUX, PULSE, small, [0.0, 1.0], method="godunov",
                 max_memory=2**20).strain.shape == (2, 40)
