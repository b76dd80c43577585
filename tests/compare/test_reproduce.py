"""``hertzshock reproduce --quick``: every file written, the report opens in Chromium with
every figure displayed, a screenshot taken; the table covers every sweep point."""

import json
import re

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


def _figs34(reproduced):
    data = json.loads((reproduced / "shock_times.json").read_text())
    return data, {(r["figure"], r["delta0"] if r["figure"].startswith("fig4") else r["p"]): r
                  for r in data["table"]}


def test_reproduce_rows_name_the_detector_of_every_time(reproduced):
    data, _ = _figs34(reproduced)
    for row in data["table"]:
        assert "numerical" not in row  # a bare column would not say whose time it is
        times = [k for k in row if k.startswith("numerical_")]
        assert times == ["numerical_paper", "numerical_hump"]
        assert row["resolution"] == 1.0  # --quick: the detectors checked every 1
    assert data["detectors"]["paper"] == {"detector": "paper", "min_changes": 2,
                                          "interval": 1.0, "tol": 1e-6}
    assert data["detectors"]["hump"]["theta"] == 0.1


def test_reproduce_fig4b_paper_criterion_before_and_falling_hump_after(reproduced):
    """p = 1.5 over delta0: the paper's criterion trips before the predicted T_s and
    ever earlier as delta0 grows, as the paper reports; hump lags the prediction."""
    _, rows = _figs34(reproduced)
    fig4b = [rows[k] for k in sorted(k for k in rows if k[0] == "fig4b")]
    paper = [r["numerical_paper"] for r in fig4b]
    assert len(fig4b) == 3 and paper == sorted(paper, reverse=True) and paper[0] > paper[-1]
    assert all(r["numerical_paper"] < r["predicted"] < r["numerical_hump"] for r in fig4b)


def test_reproduce_claims_are_computed_from_the_table(reproduced):
    from compare._io import plain
    from compare.claims import check_claims

    data, _ = _figs34(reproduced)
    assert data["claims"] == json.loads(json.dumps(plain(check_claims(data["table"]))))
    verdict = {(c["claim"], c["panel"], c["detector"]): c["verdict"] for c in data["claims"]}
    for key in (("a", "fig4b"), ("b", "fig3a"), ("b", "fig3b"), ("c", "fig4a"),
                ("c", "fig4b"), ("d", "all")):
        assert verdict[(*key, "paper")] == "holds", key
    assert verdict[("d", "all", "hump")] == "does not hold"
    md = (reproduced / "report.md").read_text()
    assert "### The paper's claims about Figs 3-4" in md
    assert "| claim | panel | the paper's criterion: measured |" in md


def test_reproduce_captions_label_both_detectors_and_count_the_undefined(reproduced):
    data, _ = _figs34(reproduced)
    md = (reproduced / "report.md").read_text()
    for axis in ("p", "delta0"):
        (caption,) = re.findall(rf"\*(Shock time against {axis}, .*?)\*\n", md)
        assert "Black squares (numerical, the paper's criterion)" in caption
        assert "Blue diamonds (numerical, hump detector)" in caption
        rows = [r for r in data["table"] if r["figure"].startswith(
            "fig3" if axis == "p" else "fig4")]
        missing = sum(r["numerical_hump"] is None for r in rows)
        if missing:
            assert f"hump at {missing} of {len(rows)} points" in caption
        else:
            assert "Undefined" not in caption
    assert missing == 1  # --quick: p = 0.5, delta0 = 1e-4
    sweep_md = (reproduced / "sweeps" / "fig4a" / "report.md").read_text()
    assert "numerical, the paper's criterion" in sweep_md
