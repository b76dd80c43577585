"""The demo writes its figure and its NetCDF record, atomically and with provenance."""

import json

import xarray as xr

from compare import _io, demo


def test_demo_writes_figure_and_record(tmp_path):
    paths = demo.run(tmp_path, sites=120, t_end=20.0, record=2.0)
    png, nc = paths
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with xr.open_dataset(nc) as ds:
        assert ds.sizes["delta0"] == len(demo.PRECOMPRESSIONS)
        assert ds.sizes["t_record"] == 11  # 0, 2, ..., 20
        assert json.loads(ds.attrs["versions"])["numpy"]
    left = [p for p in tmp_path.iterdir() if p.name.startswith(".") and p.name != _io.MANIFEST]
    assert not left  # no temporary file left
