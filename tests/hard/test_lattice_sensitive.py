"""The sensitive lattice regime (docs/hard-lattice.md): p < 1 with contacts that open and re-close.

At p = 0.5, d0 = 0.001 (the paper's Fig. 2(b) pulse) the strain profile stops converging
pointwise under dt refinement by t = 100, while summary quantities still converge
(``benchmarks/hard_lattice.py`` measures both; numbers in docs/hard-lattice.md).  Here:
the score registry marks which scores are pointwise, the report's caveat appears exactly
in that regime, and (slow) the convergence claims themselves.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from compare.document import render_markdown, sensitive_regime, sensitivity_caveat
from compare.run import run as run_scene
from compare.scores import SCORES, robust_scores

ROOT = Path(__file__).resolve().parents[2]



# -- the registry ---------------------------------------------------------------------------
def test_scores_registry_marks_pointwise_and_robust_scores():
    assert all(isinstance(cls.pointwise, bool) for cls in SCORES.values())
    # measured at p = 0.5, d0 = 0.001, t = 100 (docs/hard-lattice.md)
    assert robust_scores() == ("front_position", "onset")
    for name in ("l1", "l2", "linf", "shape", "peak_amplitude", "oscillation_energy"):
        assert SCORES[name].pointwise


# -- the caveat -----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def fig2b():
    return run_scene("fig2b")  # p = 0.5, d0 = 0.001


@pytest.fixture(scope="module")
def fig1c():
    return run_scene("fig1c")  # p = 1.5, d0 = 0.01


def test_caveat_appears_for_softening_with_opened_contacts(fig2b):
    assert float(fig2b.scene.p) == 0.5 and float(fig2b.scene.delta0) == 0.001
    text = render_markdown(sensitivity_caveat(fig2b))
    assert text.startswith("Caveat: sensitive regime.")
    assert text.count("\n") == 1  # one paragraph
    assert "contacts opened in this lattice run" in text
    low = min(float(fig2b.lattice.strain.min()), float(fig2b.lattice.record_strain.min()))
    assert f"min d0 + y = {0.001 + low:.3g} < 0" in text
    # names which scores converge and which do not, from the registry
    assert "robust scores (front_position, onset)" in text
    pointwise = [name for name, cls in SCORES.items() if cls.pointwise]
    assert {"l1", "linf", "shape"} <= set(pointwise)
    assert f"pointwise scores ({', '.join(pointwise)})" in text
    assert "numerical shock times of the detectors (paper, hump)" in text


def test_caveat_absent_for_hardening_with_precompression(fig1c):
    assert float(fig1c.scene.p) == 1.5 and float(fig1c.scene.delta0) == 0.01
    assert sensitivity_caveat(fig1c) == []


def test_sensitive_regime_needs_both_softening_and_an_opened_contact():
    opened = np.array([[0.0, -0.002, 0.01]])
    closed = np.array([[0.0, -0.0005, 0.01]])
    assert sensitive_regime(0.5, 0.001, [opened])
    assert not sensitive_regime(0.5, 0.001, [closed])
    assert not sensitive_regime(1.5, 0.001, [opened])  # p >= 1: no unbounded stiffness
    assert sensitive_regime(0.5, 0.001, [closed, None, opened])  # the record counts too
    assert not sensitive_regime(0.5, 0.001, [None])


# -- the convergence claims (slow: ~10 s) -----------------------------------------------------
@pytest.mark.slow
def test_robust_quantities_converge_where_the_profile_does_not():
    """Verlet at dt = 0.005 ... 0.000625 on 1200 beads, p = 0.5, d0 = 0.001, t = 100.

    Second order means the differences between successive dt shrink 4-fold; the
    pointwise max difference does not shrink at all (ratio ~1), although at t = 30 the
    same runs converge."""
    from benchmarks import hard_lattice as H
    dts = (0.005, 0.0025, 0.00125, 0.000625)
    times = (30.0, 100.0)
    runs = H.refinement(d0=0.001, dts=dts, times=times, record=H.RECORD)
    field = H.continuum_field(H.P, 0.001, times)
    conv = H.convergence_of([H.summaries(r, 0.001, field) for r in runs])

    for key in ("front_position", "score_front_position_level_0.1"):
        ratios = np.array(conv[key]["ratios"])
        assert np.all((ratios > 3.0) & (ratios < 5.0)), (key, ratios)  # second order
    sums = np.array(conv["sum_strain"]["values"])
    assert np.all(np.abs(sums - sums[0]) <= 1e-14 * abs(sums[0]))
    for key in ("shock_time_paper", "shock_time_hump", "score_onset"):
        values = np.array(conv[key]["values"])
        assert np.all(np.isfinite(values)) and np.all(values == values[0]), (key, values)

    tab = H.pointwise_table(runs)  # (len(dts) - 1, len(times))
    late, early = tab[:, 1], tab[:, 0]
    biggest = float(np.max(np.abs(runs[-1].strain[-1])))
    assert np.all(late[:-1] / late[1:] < 2.0), late  # no convergence at t = 100 ...
    assert late[-1] > 0.2 * biggest  # ... and the differences are of the profile's size
    assert np.all(early[:-1] / early[1:] > 1.8), early  # t = 30 converges
    assert early[-1] < 0.01 * biggest
    # the pointwise scores do not converge either: no 4-fold shrink
    for key in ("score_l1", "score_linf", "score_shape"):
        ratios = np.array(conv[key]["ratios"])
        assert not np.all((ratios > 3.0) & (ratios < 5.0)), (key, ratios)
