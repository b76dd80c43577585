"""Figs 3-4 draw every detector as its own labelled series, the paper's criterion first,
and draw and count the points where a series is undefined (read off the matplotlib
artists and legends, not pixels)."""

import math

import numpy as np

from compare import figures

D4 = (0.0001, 0.0003, 0.001, 0.003)


def _table():
    """Fig 4 rows: hump never trips at p = 0.5, d0 <= 3e-4 (2 of the 8 points)."""
    rows = []
    for fig, p in (("fig4a", 0.5), ("fig4b", 1.5)):
        for d0 in D4:
            ts = 50.0 + 1e4 * d0
            hump = math.nan if (p < 1 and d0 <= 3e-4) else 1.3 * ts
            rows.append({"figure": fig, "p": p, "delta0": d0, "predicted": ts,
                         "degenerate": False, "numerical_paper": 0.8 * ts,
                         "numerical_hump": hump, "resolution": 0.5})
    return rows


def _legend(ax):
    return [t.get_text() for t in ax.get_legend().get_texts()]


def test_both_detectors_are_labelled_series_the_paper_criterion_first():
    fig = figures.shock_time_vs(_table(), "delta0", log=True)
    axes = [a for a in fig.axes if a.get_visible()]
    assert len(axes) == 2
    for ax in axes:
        paper, hump, predicted = ax.lines[:3]
        assert paper.get_label() == "numerical, the paper's criterion"
        assert (paper.get_marker(), paper.get_color()) == ("s", "k")
        assert hump.get_label() == "numerical, hump detector"
        assert (hump.get_marker(), hump.get_color()) == ("D", "tab:blue")
        assert (predicted.get_label(), predicted.get_marker()) == ("predicted", "o")
        np.testing.assert_allclose(paper.get_ydata(), 0.8 * predicted.get_ydata())
        assert _legend(ax)[:3] == [paper.get_label(), hump.get_label(), "predicted"]


def test_undefined_points_are_drawn_on_the_top_edge_and_counted():
    fig = figures.shock_time_vs(_table(), "delta0", log=True)
    p05, p15 = [a for a in fig.axes if a.get_visible()]
    assert len(p15.lines) == 3 and "undefined" not in " ".join(_legend(p15))
    (marks,) = p05.lines[3:]
    assert marks.get_label() == "hump: undefined at 2 of 4"
    assert marks.get_label() in _legend(p05)
    np.testing.assert_array_equal(marks.get_xdata(), [0.0001, 0.0003])
    assert marks.get_marker() == "^" and marks.get_markerfacecolor() == "none"
    # y in axes fraction (on the edge whatever the scale), x in data
    assert marks.get_transform() == p05.get_xaxis_transform()
    assert all(0.9 < y <= 1.0 for y in marks.get_ydata())
    hump = p05.lines[1]
    assert int(np.isfinite(hump.get_ydata()).sum()) == 2  # the defined ones, as a line


def test_captions_say_which_detector_each_series_is_and_count_the_undefined():
    figs = figures.sweep_figures(_table())
    (name,) = figs
    fig, caption = figs[name]
    assert name == "shock_time_vs_delta0"
    assert "Black squares (numerical, the paper's criterion): the first time the " \
           "differences of adjacent strains" in caption
    assert "Blue diamonds (numerical, hump detector): the same count" in caption
    assert "y > 0.1 max y" in caption and "1e-06 max|y|" in caption
    assert "Red circles (predicted): T_s = -1 / min phi(Y0)'" in caption
    assert "checked every 0.5" in caption
    assert ("Undefined (open triangles on the top edge): hump at 2 of 8 points "
            "(p = 0.5: delta0 <= 0.0003): it did not trip within the run.") in caption


def test_a_series_with_no_value_anywhere_is_named_not_drawn_and_failed_runs_said():
    rows = _table()
    for r in rows:
        r["numerical_hump"] = math.nan
    rows[-1].update(status="error", numerical_paper=math.nan)
    figs = figures.summary_figures(rows, [], ["delta0", "p"])
    fig, caption = figs["shock_time_vs_delta0.png"]
    for ax in fig.axes:
        if ax.get_visible():
            assert not any("hump" in t for t in _legend(ax))
    assert "No value at any point (not drawn): hump." in caption
    assert ("paper's criterion at 1 of 8 points (p = 1.5: delta0 >= 0.003): 1 failed "
            "run(s)") in caption


def test_rows_off_a_log_axis_are_counted():
    rows = _table() + [{"figure": "fig4b", "p": 1.5, "delta0": 0.0, "predicted": 47.0,
                        "numerical_paper": 45.0, "numerical_hump": 58.0}]
    fig, caption = figures.sweep_figures(rows)["shock_time_vs_delta0"]
    assert "1 point(s) with delta0 <= 0 left off the log axis." in caption


def test_one_unnamed_numerical_column_keeps_its_caption_and_counts_the_undefined():
    rows = [{"p": p, "delta0": 0.01, "predicted": 100 / p,
             "numerical": math.nan if p == 3.0 else 90 / p} for p in (1.5, 2.0, 3.0)]
    fig = figures.shock_time_vs(rows, "p")
    (ax,) = [a for a in fig.axes if a.get_visible()]
    assert _legend(ax) == ["numerical", "predicted", "numerical: undefined at 1 of 3"]
    caption = figures.sweep_figures([{**r, "figure": "f"} for r in rows])["shock_time_vs_p"][1]
    assert caption == ("shock time against p: numerical (black squares) and predicted (red "
                       "circles). Undefined (open triangles on the top edge): numerical at 1 "
                       "of 3 points (delta0 = 0.01: p >= 3): it did not trip within the run.")
