"""The chain converges to its continuum as the pulse widens: second order before
breaking with contact n at X = eps n, about first order with a half-bead offset, and
the local average past breaking converging where the raw strain does not."""

import json
import time

import numpy as np
import pytest

from compare.cli import main
from compare.scene import Scene
from compare.studies import continuum_limit, moving_average
from compare.study_report import write_continuum_limit


def _scene():
    """p = 1.5, d0 = 0.05, the pulse a = 0.01, b = 0.2 (levels: b eps = 0.2, 0.1, 0.05)."""
    return Scene.load("fig1b").replace(**{"material.delta0": 0.05, "initial.b": 0.2})


@pytest.fixture(scope="module")
def limit():
    return continuum_limit(_scene(), levels=3)


def test_the_levels_solve_one_continuum_problem(limit):
    before = [r for r in limit.records if r["when"] == "before" and r["offset"] == 0.0]
    assert [r["eps"] for r in before] == [1.0, 0.5, 0.25]
    assert [r["b_per_bead"] for r in before] == pytest.approx([0.2, 0.1, 0.05])
    assert len({r["T"] for r in before}) == 1  # the same continuum time
    assert [r["t"] for r in before] == pytest.approx([before[0]["T"] / e
                                                      for e in (1.0, 0.5, 0.25)])
    assert before[0]["fraction"] == pytest.approx(0.5)
    sites = [r["sites"] for r in before]
    assert sites[1] / sites[0] == pytest.approx(2, rel=0.01)


def test_before_breaking_the_l1_order_is_two(limit):
    """The long-wave expansion's first neglected term is O(eps^2): order 2 +- 0.15 for
    l1 (fitted 1.88, pairwise 1.80 then 1.96 here) and, pre-asymptotic, l2 below it."""
    o = limit.order("before", "l1")
    print("l1", o, "l2", limit.order("before", "l2"), "linf", limit.order("before", "linf"))
    assert o.fitted == pytest.approx(2.0, abs=0.15)
    assert o.pairwise[-1] == pytest.approx(2.0, abs=0.15)
    assert o.pairwise[-1] > o.pairwise[0]  # rising towards 2, not falling from it
    assert limit.order("before", "l2").pairwise[-1] == pytest.approx(2.0, abs=0.2)


@pytest.mark.parametrize("offset", [0.5, -0.5])
def test_a_half_bead_offset_drops_the_order_to_about_one(limit, offset):
    o = limit.order("before", "l1", offset=offset)
    assert o.fitted == pytest.approx(1.0, abs=0.3)
    right = [r["l1"] for r in limit.records if r["when"] == "before"
             and r["offset"] == 0.0]
    wrong = [r["l1"] for r in limit.records if r["when"] == "before"
             and r["offset"] == offset]
    assert all(w > r for w, r in zip(wrong, right, strict=True))


def test_past_breaking_the_average_converges_where_the_raw_strain_does_not(limit):
    """Over these three levels the 9-bead average's L1 score halves per level (order
    0.99: the window smears the jump over O(eps)); the raw strain's largest residual,
    the wave train's peaks against a jump, does not converge at all."""
    avg = limit.order("after", "l1", comparison="averaged")
    raw = limit.order("after", "linf", comparison="pointwise")
    print("averaged l1", avg, "pointwise linf", raw)
    assert avg.fitted == pytest.approx(1.0, abs=0.15)
    assert all(q > 0.8 for q in avg.pairwise)
    assert abs(raw.fitted) < 0.2
    after = [r for r in limit.records if r["when"] == "after" and r["offset"] == 0.0]
    by = {(r["level"], r["comparison"]): r["l1"] for r in after}
    assert all(by[(k, "averaged")] < by[(k, "pointwise")] for k in range(3))


def test_moving_average_keeps_lines_and_refuses_even_windows():
    y = np.arange(20.0)
    m = moving_average(y, 5)
    assert m[2:-2] == pytest.approx(y[2:-2])  # a line is its own centred mean
    assert m[0] == pytest.approx((0 + 1 + 2) / 5)  # zero strain beyond the end
    assert moving_average(np.ones((2, 7)), 3)[:, 1:-1] == pytest.approx(np.ones((2, 5)))
    with pytest.raises(ValueError, match="`window` must be an odd number of beads, got 4"):
        moving_average(y, 4)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"levels": 1}, "`levels`"), ({"before": 1.2}, "`before`"), ({"after": 0.5}, "`after`"),
    ({"window": 8}, "odd"), ({"offsets": (2.0,)}, "`offsets`"), ({"offsets": ()}, "`offsets`"),
])
def test_continuum_limit_validates_before_running(kwargs, match):
    t = time.perf_counter()
    with pytest.raises(ValueError, match=match):
        continuum_limit(_scene(), **kwargs)
    assert time.perf_counter() - t < 1.0


def test_a_scene_without_a_sech_pulse_is_refused():
    with pytest.raises(ValueError, match="sech"):
        continuum_limit("dsw")


def test_writer_and_cli(limit, tmp_path):
    paths = write_continuum_limit(limit, tmp_path / "w")
    assert {p.name for p in paths} == {"continuum_limit.md", "continuum_limit.csv",
                                       "continuum_limit.png", "study.json"}
    text = (tmp_path / "w" / "continuum_limit.md").read_text()
    assert "Contact `n` sits at `X = eps n`" in text
    assert f"| pointwise | X = eps n | 2 | **{limit.order('before', 'l1').fitted:.2f}**" in text
    meta = json.loads((tmp_path / "w" / "study.json").read_text())
    assert meta["window_beads"] == 9 and meta["orders"]["before"]["pointwise"]["+0"]
    scene = tmp_path / "limit.toml"
    scene.write_text(_scene().to_toml())
    out = tmp_path / "cli"
    assert main(["converge", str(scene), "--continuum-limit", "--levels", "2", "--window",
                 "5", "--out", str(out)]) == 0
    assert "averaged over 5 beads" in (out / "continuum_limit.md").read_text()


def test_cli_refuses_methods_and_even_windows_with_the_limit(tmp_path, capsys):
    assert main(["converge", "fig1b", "--continuum-limit", "--methods", "verlet", "--out",
                 str(tmp_path / "a")]) == 2
    assert "`--methods` does not apply with --continuum-limit" in capsys.readouterr().err
    assert main(["converge", "fig1b", "--continuum-limit", "--window", "4", "--out",
                 str(tmp_path / "b")]) == 2
    assert "`window` must be an odd number of beads, got 4" in capsys.readouterr().err


def test_a_left_moving_pulse_is_the_mirror_image(limit):
    """direction = -1: the chain built from the other end, the same scores to 1 %."""
    left = continuum_limit(_scene().replace(**{"initial.direction": -1}), levels=2,
                           offsets=(0.0,))
    for r in left.records:
        right = next(x for x in limit.records if (x["level"], x["when"], x["comparison"],
                                                  x["offset"]) == (r["level"], r["when"],
                                                                   r["comparison"], 0.0))
        assert r["l1"] == pytest.approx(right["l1"], rel=0.01), r
