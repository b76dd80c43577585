"""``hertzshock reproduce --quick``: every file written, the report opens in Chromium with
every figure displayed, a screenshot taken; the table covers every sweep point."""

import json

import pytest

from compare.cli import main
from compare.reproduce import PANELS, SWEEPS
from compare.scene import Scene

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def reproduced(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce") / "out"
    assert main(["reproduce", "--quick", "--out", str(out), "--json"]) == 0
    return out


def test_reproduce_quick_writes_every_file(reproduced):
    for name in ("report.md", "report.html", "shock_times.json"):
        assert (reproduced / name).stat().st_size > 0
    figures = {p.name for p in (reproduced / "figures").glob("*.png")}
    for panel in PANELS:
        assert {f"{panel}_profiles.png", f"{panel}_spacetime.png"} <= figures
    assert {"shock_time_vs_p.png", "shock_time_vs_delta0.png"} <= figures
    assert all((reproduced / "figures" / f).read_bytes()[:8] == PNG for f in figures)
    scenes = {p.stem for p in (reproduced / "scenes").glob("*.toml")}
    assert set(PANELS) <= scenes
    for panel in PANELS:  # the resolved scenes load again
        Scene.load(reproduced / "scenes" / f"{panel}.toml")


def test_reproduce_table_has_every_quick_sweep_point(reproduced):
    rows = json.loads((reproduced / "shock_times.json").read_text())
    rows = rows["table"] if isinstance(rows, dict) else rows
    from compare.sweeps import Sweep

    expected = sum(len(Sweep.load(s).thinned(2).points()) for s in SWEEPS)
    assert len(rows) == expected
    assert all(r["predicted"] is None or r["predicted"] > 0 for r in rows)


def test_reproduce_report_displays_every_figure_in_chromium(reproduced, browser):
    page = reproduced / "report.html"
    widths = browser.image_widths(page)
    assert len(widths) == page.read_text().count("data:image/png;base64,") >= 14
    assert all(w > 0 for w in widths), widths
    shot = browser.screenshot(page)
    assert shot[:8] == PNG and len(shot) > 50_000
