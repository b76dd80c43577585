"""fields.nc: CF-style attributes everywhere, the aligned view, and an exact round trip."""

import math
import os
import re
import subprocess
import sys
from pathlib import Path

import cf_xarray  # noqa: F401  (registers the ``.cf`` accessor)
import numpy as np
import pytest
import xarray as xr

from compare import netcdf
from compare.citation import PAPER, git_commit, version
from compare.run import run
from compare.scene import Scene


@pytest.fixture(scope="module")
def result(pulse_toml):
    return run(Scene.from_toml(pulse_toml, source="test:pulse"))


#: The CF checker lives in its own folder beside the environment (``make setup`` puts it
#: there): its netCDF4 would otherwise change xarray's default NetCDF engine.
CFCHECKER = Path(os.environ.get("HERTZSHOCK_CFCHECKER", Path(sys.prefix) / "cfchecker"))
TABLES = Path(__file__).parent / "data" / "cf"


@pytest.fixture(scope="module")
def path(result, tmp_path_factory):
    path = tmp_path_factory.mktemp("nc") / "fields.nc"
    netcdf.fields_dataset(result, command="hertzshock run pulse --out x").to_netcdf(
        path, engine="scipy")
    return path


@pytest.fixture(scope="module")
def written(path):
    with xr.open_dataset(path, engine="scipy") as ds:
        return ds.load()


def test_the_cf_checker_finds_no_error(path):
    assert (CFCHECKER / "cfchecker").is_dir(), (
        f"the CF checker is missing from {CFCHECKER}: run `make setup`")
    done = subprocess.run(
        [sys.executable, "-c", "import sys; from cfchecker.cfchecks import main; main()",
         "-s", TABLES / "standard-names.xml", "-a", TABLES / "area-types.xml",
         "-r", TABLES / "regions.xml", path],
        capture_output=True, text=True, timeout=300, check=False,
        env={**os.environ, "PYTHONPATH": str(CFCHECKER)})
    out = done.stdout
    assert "Checking against CF Version CF-1.8" in out, out[-2000:] + done.stderr[-2000:]
    assert "ERRORS detected: 0" in out, out
    # the only warnings: the string labels `method` and `detector` are coordinate
    # variables (CF-1.8 wants numbers there) so that ds.sel({"method": ...}) works
    warnings = re.findall(r"Checking variable: (\S+)\s+-+\s+((?:WARN: .*\n)+)", out)
    assert sorted(name for name, _ in warnings) == ["detector", "method"], out
    assert all("(5): Possible incorrect declaration of a coordinate variable" in w
               for _, w in warnings)


def test_every_numeric_variable_and_coordinate_has_units_and_long_name(written):
    for name in (*written.data_vars, *written.coords):
        da = written[name]
        assert da.attrs.get("long_name"), name
        if da.dtype.kind in "fiu":
            assert da.attrs.get("units") == "1", name


def test_global_attributes_name_the_conventions_code_paper_and_command(written):
    a = written.attrs
    assert a["Conventions"] == netcdf.CONVENTIONS == "CF-1.8"
    assert a["title"] == "hertzshock fields: pulse"
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\+00:00: hertzshock run pulse "
                        r"--out x", a["history"])
    assert a["source"].startswith(f"hertzshock {version()}")
    if git_commit() is not None:  # these tests run from a checkout
        assert git_commit() in a["source"]
    for part in (*PAPER["authors"], PAPER["title"], PAPER["journal"], str(PAPER["year"])):
        assert part in a["references"]


def test_scene_parameters_are_typed_attributes_and_no_attribute_is_json(written, result):
    a = written.attrs
    assert isinstance(a["p"], float) and a["p"] == 1.5
    assert a["delta0"] == 0.01 and a["initial_a"] == 0.01 and a["initial_b"] == 0.3
    assert a["chain_boundary"] == "fixed" and a["outputs_spacetime"] == 1
    assert a["plan_sites"] == result.plan.sites and a["plan_center"] == result.plan.center
    assert a["scene_toml"] == result.scene.to_toml()
    strain = written["lattice_strain"].attrs
    assert strain["stats__integrator"] == result.lattice.stats.integrator
    assert strain["meta__integrator__dt"] == result.lattice.stats.dt
    assert written["lattice_record_strain"].attrs["integrator"] == result.lattice.stats.integrator
    for attrs in (a, *(written[v].attrs for v in written.variables)):
        for key, value in attrs.items():
            if isinstance(value, str) and not key.endswith("__json"):
                assert not value.lstrip().startswith(("{", "[{")), (key, value[:40])


def test_initial_state_is_data(written, result):
    np.testing.assert_array_equal(written["lattice_initial_strain"], result.lattice.strain[0])
    np.testing.assert_array_equal(written["lattice_initial_velocity"],
                                  result.lattice.velocity[0])
    assert written["lattice_initial_displacement"].dims == ("bead",)


def test_aligned_view_gives_each_methods_residual_on_the_lattice_points(written, result):
    assert list(written["method"].values) == ["characteristics", "godunov"]
    for method, al in result.aligned.items():
        res = written.residual.sel({"method": method})
        assert res.dims == ("t", "n")
        rows = np.isin(result.lattice.t, al.t)
        np.testing.assert_array_equal(res.values[rows], al.residual)
        assert np.isnan(res.values[~rows]).all()  # no snapshot there: NaN, not zero
        assert float(written.amplitude.sel({"method": method})) == al.amplitude
    assert (~np.isin(result.lattice.t, result.aligned["characteristics"].t)).sum() == 1


def test_cf_xarray_finds_the_axes(written):
    assert written.cf.axes == {"X": ["n"]}  # t is no CF time: nondimensional, no epoch


def _py(v):
    """numpy scalars as Python ones, containers recursively (tuples as lists)."""
    if isinstance(v, dict):
        return {k: _py(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_py(x) for x in v]
    return v.item() if isinstance(v, np.generic) else v


def _same(a, b) -> bool:
    a, b = _py(a), _py(b)
    if isinstance(a, float) and isinstance(b, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list | tuple) and isinstance(b, list | tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return type(a) is type(b) and a == b


def test_reading_back_gives_the_same_fields_records_and_shock_times(written, result):
    parts = netcdf.result_parts(written)
    run_, back = result.lattice, parts["lattice"]
    for name in ("t", "n", "strain", "velocity", "energy", "record_t", "record_strain"):
        np.testing.assert_array_equal(getattr(back, name), getattr(run_, name))
    assert back.stats == run_.stats
    assert back.meta["integrator"]["name"] == run_.meta["integrator"]["name"]
    np.testing.assert_array_equal(back.meta["initial_state"]["strain"],
                                  run_.meta["initial_state"]["strain"])
    for method, field in result.continuum.items():
        got = parts["continuum"][method]
        for name in ("t", "x", "strain"):
            np.testing.assert_array_equal(getattr(got, name), getattr(field, name))
        assert got.stats == field.stats and got.meta["grid"] == field.meta["grid"]
    assert parts["aligned"].keys() == result.aligned.keys()
    assert _same(parts["scores"], result.scores)
    assert _same(vars(parts["shock"]), vars(result.shock))
    assert parts["timings"] == result.timings and parts["versions"] == result.versions


def test_flatten_round_trips_nested_provenance():
    meta = {"a": {"b": 1, "c": [0.5, 1.5], "d": None, "e": True}, "f": "x", "g": [],
            "h": ["u", 2], "i": 2**40, "j": (1.0, 2.0)}
    back = netcdf.unflatten(netcdf.flatten(meta, "meta"), "meta")
    assert back == {**meta, "j": [1.0, 2.0]}  # tuples come back as lists


def test_table_round_trips_mixed_records():
    rows = [{"s": "l1", "v": 1.5, "n": 3, "ok": True, "p": None},
            {"s": "linf", "v": math.nan, "q": {"x": 1}}, {"s": None, "v": math.inf}]
    ds = xr.Dataset(netcdf.table_variables("rows", rows, "a row"))
    back = netcdf.read_table(ds, "rows")
    assert _same(back, rows)
