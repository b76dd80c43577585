"""compare.load and ``hertzshock plot``: a folder comes back as its result, and redrawing
it gives the same report without computing anything."""

import json
import sys
from pathlib import Path

import pytest
import xarray as xr

import compare.run  # noqa: F401  (loads the module patched below)
from compare import load
from compare.cli import main
from compare.loading import LoadError, redraw
from compare.report import FOOTER
from compare.result import SceneResult
from compare.sweeps import SweepResult

SWEEP = """
name = "two"
base = "fig3a"
[axes]
"material.p" = [1.5, 2.0]
"""

#: Files whose bytes a redraw must reproduce (fields.nc differs only in history and
#: date_created, the stated timestamps; sweep.json in its `written` time).
SAME = ("report.md", "report.html", "scores.json", "scene.toml", "figures/profiles.png",
        "figures/spacetime.png", "figures/scores.png")


def _no_compute(monkeypatch):
    """Any chain or continuum run from here on fails the test."""
    def refuse(*args, **kwargs):
        raise AssertionError("a redraw must not compute")

    monkeypatch.setattr("lattice.simulate", refuse)
    monkeypatch.setattr("continuum.solve", refuse)
    monkeypatch.setattr(sys.modules["compare.run"], "run", refuse)


@pytest.fixture(scope="module")
def scene_dir(tmp_path_factory, pulse_toml):
    root = tmp_path_factory.mktemp("load")
    (root / "scene.toml").write_text(pulse_toml)
    out = root / "run"
    assert main(["run", str(root / "scene.toml"), "--out", str(out)]) == 0
    return out


def test_load_returns_the_scene_result(scene_dir):
    result = load(scene_dir)
    assert isinstance(result, SceneResult)
    assert result.scene.name == "pulse" and result.scene.source.endswith("scene.toml")
    assert set(result.continuum) == {"characteristics", "godunov"} == set(result.aligned)
    assert result.lattice.record_t is not None and result.shock.numerical
    saved = json.loads((scene_dir / "scores.json").read_text())
    assert len(result.scores) == len(saved["scores"])
    assert (scene_dir / "report.md").read_text().rstrip().endswith(FOOTER)  # the paper


def test_plot_redraws_the_same_report_without_computing(scene_dir, tmp_path, monkeypatch,
                                                        capsys):
    _no_compute(monkeypatch)
    out = tmp_path / "again"
    assert main(["plot", str(scene_dir), "--out", str(out)]) == 0
    assert "redrew" in capsys.readouterr().out
    for name in SAME:
        assert (out / name).read_bytes() == (scene_dir / name).read_bytes(), name
    with xr.open_dataset(scene_dir / "fields.nc") as a, xr.open_dataset(out / "fields.nc") as b:
        first = a.attrs["history"]
        assert b.attrs["history"].startswith(first + "\n") and "plot" in b.attrs["history"]
        stamps = ("history", "date_created")
        a.attrs = {k: v for k, v in a.attrs.items() if k not in stamps}
        b.attrs = {k: v for k, v in b.attrs.items() if k not in stamps}
        xr.testing.assert_identical(a, b)
    again = tmp_path / "third"  # the redrawn folder loads and redraws as well
    redraw(out, again)
    assert (again / "report.md").read_bytes() == (scene_dir / "report.md").read_bytes()


def test_sweep_folder_loads_and_redraws(tmp_path, monkeypatch):
    (tmp_path / "two.toml").write_text(SWEEP)
    first = tmp_path / "sweep"
    assert main(["sweep", str(tmp_path / "two.toml"), "--out", str(first), "--workers", "1",
                 "--json"]) == 0
    result = load(first)
    assert isinstance(result, SweepResult) and result.stored == 2 and result.computed == 2
    with xr.open_dataset(first / "summary.nc", engine="scipy") as ds:  # CF-style too
        assert ds.attrs["Conventions"] == "CF-1.8" and "Yasuda" in ds.attrs["references"]
        assert "hertzshock sweep" in ds.attrs["history"] and ds.attrs["manifest__computed"] == 2
        assert ds.attrs["sweep_toml"] == result.sweep.to_toml()
        for name in (*ds.data_vars, *ds.coords):
            assert ds[name].attrs["long_name"], name
            if ds[name].dtype.kind in "fiu":
                assert ds[name].attrs["units"] == "1", name
        assert ds["predicted"].attrs["long_name"].startswith("predicted shock time")
    _no_compute(monkeypatch)
    out = tmp_path / "again"
    assert main(["plot", str(first), "--out", str(out)]) == 0
    for name in ("report.md", "report.html", "summary.csv", "sweep.toml"):
        assert (out / name).read_bytes() == (first / name).read_bytes(), name
    assert len(list((out / "records").glob("*.json"))) == 2
    assert load(out).stored == 2


def test_load_refuses_what_it_cannot_read(tmp_path):
    with pytest.raises(LoadError, match="not a folder"):
        load(tmp_path / "missing")
    with pytest.raises(LoadError, match="neither fields.nc"):
        load(tmp_path)
    with pytest.raises(TypeError, match="`folder`"):
        load(3)
    (tmp_path / "fields.nc").write_text("not NetCDF")
    with pytest.raises(LoadError, match="cannot be read"):
        load(tmp_path)
    assert main(["plot", str(tmp_path / "missing")]) == 2


def test_load_refuses_a_folder_planned_differently(scene_dir, tmp_path):
    with xr.open_dataset(scene_dir / "fields.nc") as ds:
        changed = ds.load()
    changed.attrs["plan_sites"] = changed.attrs["plan_sites"] + 1
    changed.to_netcdf(tmp_path / "fields.nc")
    with pytest.raises(LoadError, match="another version"):
        load(Path(tmp_path))
