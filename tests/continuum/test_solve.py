"""solve() and SOLVERS: one entry for every method, exact averages, the result object."""

import math

import numpy as np
import pytest

from continuum import (
    SOLVERS,
    BreakingError,
    ContinuumField,
    FieldStats,
    Flux,
    Godunov,
    Grid,
    Muscl,
    Sech,
    Solver,
    Step,
    characteristic_profile,
    get_solver,
    lax_oleinik,
    shock_time,
    solve,
)

FLUX = Flux(p=1.5, delta0=0.01)
PROFILE = Sech(a=0.01, b=0.3)
T_S = shock_time(FLUX, PROFILE).time
GRID = Grid(x_min=-60.0, x_max=90.0, cells=300)
#: The methods without optional imports (ours); the comparators are tested on their own.
OWN = [name for name, cls in SOLVERS.items() if not cls.requires]


def test_solvers_registry_lists_every_method_with_its_attributes():
    assert OWN == ["characteristics", "lax_oleinik", "godunov", "muscl", "wave_propagation",
                   "psystem_fv"]
    for name, cls in SOLVERS.items():
        assert cls.name == name and issubclass(cls, Solver)
        assert cls.order >= 1 and isinstance(cls.requires, tuple)
    assert SOLVERS["godunov"].order == 1 and SOLVERS["muscl"].order == 2
    assert math.isinf(SOLVERS["lax_oleinik"].order)


@pytest.mark.parametrize("method", OWN)
def test_solve_returns_a_field_for_every_method(method):
    times = [0.0, 0.5 * T_S]
    field = solve(FLUX, PROFILE, GRID, times, method=method)
    assert isinstance(field, ContinuumField) and isinstance(field.stats, FieldStats)
    assert field.strain.shape == (2, GRID.cells) and field.x.shape == (GRID.cells,)
    np.testing.assert_array_equal(field.t, times)
    np.testing.assert_allclose(field.strain[0], GRID.averages(PROFILE), rtol=0, atol=1e-17)
    assert field.meta["method"] == method and field.meta["grid"] == GRID.to_dict()
    assert field.meta["flux"] == {"p": 1.5, "delta0": 0.01, "direction": 1}
    assert field.meta["values"] == "averages"
    assert field.stats.cells == GRID.cells and field.stats.wall_seconds > 0
    assert not field.strain.flags.writeable


def test_solve_unknown_method_lists_names_and_suggests_the_closest():
    with pytest.raises(ValueError, match=r"`method` must be one of \('characteristics'.*"
                                         r"did you mean 'lax_oleinik'"):
        solve(FLUX, PROFILE, GRID, [1.0], method="lax_olenik")
    with pytest.raises(ValueError, match="`method`"):
        solve(FLUX, PROFILE, GRID, [1.0], method=42)


def test_solve_unknown_option_names_the_allowed_ones():
    with pytest.raises(TypeError, match=r"no option\(s\) \['limiter'\]; allowed"):
        solve(FLUX, PROFILE, GRID, [1.0], method="godunov", limiter="mc")


def test_solve_accepts_a_class_or_a_configured_instance():
    a = solve(FLUX, PROFILE, GRID, [10.0], method=Muscl, limiter="van_leer")
    b = solve(FLUX, PROFILE, GRID, [10.0], method=Muscl(limiter="van_leer"))
    np.testing.assert_array_equal(a.strain, b.strain)
    assert a.meta["options"]["limiter"] == "van_leer"
    assert get_solver("godunov", cfl=0.5) == Godunov(cfl=0.5)
    with pytest.raises(TypeError, match="configured"):
        solve(FLUX, PROFILE, GRID, [10.0], method=Godunov(), cfl=0.5)


@pytest.mark.parametrize(
    ("times", "match"),
    [([], "`times`"), ([1.0, 1.0], "strictly increasing"), ([-1.0], "`times`"),
     ([np.inf], "`times`"), ([[1.0, 2.0]], "`times`")],
)
def test_solve_rejects_bad_times(times, match):
    with pytest.raises(ValueError, match=match):
        solve(FLUX, PROFILE, GRID, times, method="godunov")


def test_solve_rejects_bad_problem_types():
    with pytest.raises(TypeError, match="`flux`"):
        solve("flux", PROFILE, GRID, [1.0])
    with pytest.raises(TypeError, match="`profile`"):
        solve(FLUX, lambda x: x, GRID, [1.0])
    with pytest.raises(TypeError, match="`grid`"):
        solve(FLUX, PROFILE, (0, 1, 10), [1.0])


def test_solve_characteristics_refuses_past_the_shock_before_any_work():
    with pytest.raises(BreakingError, match="past the breaking time") as info:
        solve(FLUX, PROFILE, GRID, [0.5 * T_S, 1.01 * T_S], method="characteristics")
    assert info.value.shock_time == pytest.approx(T_S)


@pytest.mark.parametrize("direction", [1, -1])
def test_solve_characteristics_averages_are_exact(direction):
    """Closed-form averages equal a Gauss-Legendre quadrature of the point values."""
    flux = Flux(p=1.5, delta0=0.01, direction=direction)
    grid = Grid(x_min=-100.0, x_max=100.0, cells=800)
    t = 0.9 * T_S
    avg = solve(flux, PROFILE, grid, [t], method="characteristics").strain[0]
    nodes, weights = np.polynomial.legendre.leggauss(20)
    e = grid.edges
    pts = 0.5 * (e[:-1, None] + e[1:, None]) + 0.5 * grid.dx * nodes[None, :]
    quad = characteristic_profile(flux, PROFILE, pts, t) @ weights / 2.0
    np.testing.assert_allclose(avg, quad, rtol=0, atol=1e-11 * PROFILE.a)


def test_solve_lax_oleinik_averages_conserve_mass_past_the_shock():
    grid = Grid(x_min=-150.0, x_max=300.0, cells=450)
    field = solve(FLUX, PROFILE, grid, [2.0 * T_S, 3.0 * T_S], method="lax_oleinik")
    np.testing.assert_allclose(field.mass(), PROFILE.mass(), rtol=1e-12)
    before = solve(FLUX, PROFILE, grid, [0.7 * T_S], method="lax_oleinik").strain
    chars = solve(FLUX, PROFILE, grid, [0.7 * T_S], method="characteristics").strain
    np.testing.assert_allclose(before, chars, rtol=0, atol=1e-12 * PROFILE.a)


def test_solve_exact_averages_with_theta_conserve_mass_of_the_capped_law():
    flux, theta = Flux(p=0.5, delta0=0.0), 0.1
    t_s = shock_time(flux, PROFILE, theta=theta).time
    grid = Grid(x_min=-100.0, x_max=200.0, cells=600)
    for method, t in (("characteristics", 0.8 * t_s), ("lax_oleinik", 3.0 * t_s)):
        field = solve(flux, PROFILE, grid, [t], method=method, theta=theta)
        assert field.mass()[0] == pytest.approx(PROFILE.mass(), rel=1e-10)


def test_solve_lax_oleinik_averages_riemann_data():
    """A fan and a shock from jumps: the averages follow from the same potential."""
    grid = Grid(x_min=-10.0, x_max=30.0, cells=40)
    for left, right in ((0.01, 0.0), (0.0, 0.01)):
        prof = Step(left=left, right=right)
        field = solve(FLUX, prof, grid, [20.0], method="lax_oleinik")
        nodes, weights = np.polynomial.legendre.leggauss(40)
        e = grid.edges
        pts = 0.5 * (e[:-1, None] + e[1:, None]) + 0.5 * grid.dx * nodes[None, :]
        quad = lax_oleinik(FLUX, prof, pts, 20.0) @ weights / 2.0
        # quadrature is low order across the shock or a fan corner: not in those cells
        ok = np.abs(field.strain[0] - quad) < 1e-12 * 0.01
        assert np.count_nonzero(~ok) <= 2


@pytest.mark.parametrize("method", ["characteristics", "lax_oleinik"])
def test_solve_exact_methods_sample_cell_centres_on_request(method):
    t = 0.5 * T_S
    field = solve(FLUX, PROFILE, GRID, [t], method=method, sample="centers")
    np.testing.assert_allclose(field.strain[0], characteristic_profile(FLUX, PROFILE,
                               GRID.centers, t), rtol=0, atol=1e-12 * PROFILE.a)
    assert field.meta["values"] == "centers"
    with pytest.raises(ValueError, match="`sample`"):
        solve(FLUX, PROFILE, GRID, [t], method=method, sample="points")
    with pytest.raises(ValueError, match="`theta`"):
        solve(FLUX, PROFILE, GRID, [t], method=method, theta=1.5)


def test_field_to_xarray_has_dims_t_x_units_and_typed_provenance():
    field = solve(FLUX, PROFILE, GRID, [0.0, 5.0, 10.0], method="muscl", limiter="mc")
    ds = field.to_xarray()
    assert ds["strain"].dims == ("t", "x")
    np.testing.assert_array_equal(ds["t"].values, field.t)
    np.testing.assert_array_equal(ds["x"].values, GRID.centers)
    for name in (*ds.data_vars, *ds.coords):
        assert ds[name].attrs["units"] == "1" and ds[name].attrs["long_name"]
    assert ds.attrs["options_limiter"] == "mc" and ds.attrs["method"] == "muscl"
    assert ds.attrs["flux_p"] == FLUX.p and ds.attrs["grid_cells"] == GRID.cells
    assert ds.attrs["stats_steps"] == field.stats.steps > 0
    assert ds.attrs["stats_cells"] == GRID.cells
    assert 0 < field.stats.max_cfl <= 0.45 * (1 + 1e-12)
    assert field.stats.rhs_evaluations == 2 * field.stats.steps
    assert field.stats.cell_updates_per_second > 0


def test_field_validates_its_shapes():
    stats = FieldStats(steps=0, cells=3, max_cfl=None, wall_seconds=0.0)
    with pytest.raises(ValueError, match="`strain`"):
        ContinuumField(t=np.zeros(2), x=np.zeros(3), strain=np.zeros((3, 2)), stats=stats,
                       meta={})
    with pytest.raises(TypeError, match="`stats`"):
        ContinuumField(t=np.zeros(1), x=np.zeros(3), strain=np.zeros((1, 3)), stats={},
                       meta={})
    assert math.isnan(stats.cell_updates_per_second)


@pytest.mark.parametrize("module", ["continuum.solve", "continuum.fv.grid"])
def test_solve_docstring_examples_run(module):
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(module))
    assert result.attempted > 0 and result.failed == 0
