"""The averaged comparison past breaking: compare.scores.local_mean, the mean_* norms and
the caveat of a smearing method ranked first by a pointwise norm (docs/scores.md,
"Averaged scores")."""

import math

import numpy as np
import pytest

from compare.align import align_arrays
from compare.run import run
from compare.scene import Scene
from compare.scores import (
    MEAN_NORMS,
    MEAN_WINDOW,
    SCORES,
    get_score,
    local_mean,
    smearing_caveats,
)

N = np.arange(400.0)


def transfer(window: int, period: float) -> float:
    """Exact gain of the triangular mean (the w-point box twice) on a sinusoid."""
    box = math.sin(math.pi * window / period) / (window * math.sin(math.pi / period))
    return box * box


# -- the local mean ------------------------------------------------------------------------
@pytest.mark.parametrize(("window", "period"), [(16, 8.0), (16, 16.0), (12, 4.0), (15, 5.0)])
def test_mean_of_an_oscillation_whose_period_divides_the_window_is_its_mean(window, period):
    y = 0.3 + np.sin(2 * np.pi * N / period + 0.4)
    inner = slice(window - 1, N.size - window + 1)
    np.testing.assert_allclose(local_mean(y, window)[inner], 0.3, atol=1e-13)


@pytest.mark.parametrize(("window", "period"), [(16, 11.0), (8, 5.5), (16, 40.0)])
def test_mean_of_any_sinusoid_is_the_exact_transfer_function(window, period):
    wave = np.sin(2 * np.pi * N / period + 0.4)
    inner = slice(window - 1, N.size - window + 1)
    np.testing.assert_allclose(local_mean(0.3 + wave, window)[inner],
                               0.3 + transfer(window, period) * wave[inner], atol=1e-13)
    # shorter waves leak through at most 5.3 % for window 8, 4.8 % for 16 (a box: 23 %, 22 %)
    assert abs(transfer(window, period)) < (0.053 if window == 8 else 0.049) or period > window


def test_linear_profile_kept_everywhere_and_ends_are_their_own_mean():
    lin = np.vstack([2.0 + 0.1 * N, -1.0 + 0.03 * N])
    np.testing.assert_allclose(local_mean(lin, 7), lin, rtol=0, atol=1e-12)
    y = np.random.default_rng(3).normal(size=(2, N.size))
    m = local_mean(y, 9)
    np.testing.assert_array_equal(m[:, [0, -1]], y[:, [0, -1]])
    # one contact in: the half-width-2 triangle, weights (1, 2, 1) / 4
    np.testing.assert_allclose(m[:, 1], (y[:, 0] + 2 * y[:, 1] + y[:, 2]) / 4, atol=1e-15)
    assert local_mean(y[0], 9).shape == (N.size,)
    np.testing.assert_array_equal(local_mean(y, 1), y)


def test_nan_spreads_exactly_window_minus_one_contacts():
    y = np.ones(N.size)
    y[200] = np.nan
    bad = np.flatnonzero(np.isnan(local_mean(y, 6)))
    np.testing.assert_array_equal(bad, np.arange(195, 206))


# -- validation ----------------------------------------------------------------------------
@pytest.mark.parametrize("name", MEAN_NORMS)
@pytest.mark.parametrize("bad", [0, -3, 2.5, 16.0, True, "16", None])
def test_bad_window_names_the_parameter_and_value(name, bad):
    with pytest.raises(ValueError, match=r"`window` must be an integer >= 1") as err:
        get_score(name, window=bad)
    assert repr(bad) in str(err.value)


def test_window_too_wide_for_the_rows_names_the_limit():
    al = align_arrays([0.0], np.arange(30), np.ones((1, 30)), np.ones((1, 30)), 1.0)
    with pytest.raises(ValueError, match=r"`window` = 16 needs 2 window - 1 = 31 contacts, "
                                         r"the rows hold 30; allowed: 1 <= window <= 15"):
        get_score("mean_l1")(al)
    get_score("mean_l1", window=15)(al)  # the widest that fits
    with pytest.raises(ValueError, match="`window`"):
        local_mean(np.ones(30), 16)


def test_registered_with_default_window_and_pointwise():
    for name in MEAN_NORMS:
        assert SCORES[name]().describe() == {"region_tol": 1e-3, "window": MEAN_WINDOW}
        assert SCORES[name].pointwise  # not measured to converge in the sensitive regime


# -- the scores ----------------------------------------------------------------------------
def pulse_pair():
    t = np.array([0.0, 1.0])
    Y = np.vstack([0.01 / np.cosh(0.1 * (N - 200.0 - s)) ** 2 for s in (0.0, 3.0)])
    y = Y + 0.002 * np.sin(2 * np.pi * N / 8)[None, :] * (np.abs(N - 200) < 40)
    return align_arrays(t, N, y, Y, 1.0, amplitude=0.01)


def test_window_one_is_the_pointwise_norm():
    al = pulse_pair()
    for mean, point in zip(MEAN_NORMS, ("l1", "l2", "linf"), strict=True):
        got = [r.value for r in get_score(mean, window=1)(al)]
        want = [r.value for r in get_score(point)(al)]
        np.testing.assert_allclose(got, want, rtol=1e-14)


def test_mean_score_forgives_a_zero_mean_train_the_pointwise_one_does_not():
    # a train of period 8 over 79 contacts (about 10 periods) on the pulse: pointwise linf is
    # its amplitude 0.2 A; averaged over 16 only its two ends remain, below a third of it
    al = pulse_pair()
    point, mean = (get_score(s)(al)[0] for s in ("linf", "mean_linf"))
    assert point.value == pytest.approx(0.2, rel=1e-3)
    assert mean.value < point.value / 3
    # inside the train (away from its ends by a window) the averaged residual vanishes
    y, Y = local_mean(al.lattice, 16), local_mean(al.continuum, 16)
    inner = (N > 160 + 15) & (N < 240 - 16)
    np.testing.assert_allclose((y - Y)[0, inner], 0.0, atol=1e-15)


def test_nan_in_the_region_gives_nan():
    al = pulse_pair()
    con = np.array(al.continuum)
    con[:, 205] = np.nan
    bad = align_arrays(al.t, al.n, al.lattice, con, 1.0, amplitude=0.01)
    assert all(math.isnan(r.value) for r in get_score("mean_l2")(bad))


# -- the caveat ----------------------------------------------------------------------------
def recs(values: dict, t=10.0, score="linf", **extra):
    return [{"score": score, "method": m, "t": t, "value": v, **extra}
            for m, v in values.items()]


def test_caveat_when_a_first_order_method_ranks_best_past_breaking():
    rows = (recs({"godunov": 0.4, "lax_oleinik": 0.6}) + recs({"godunov": 0.01,
            "lax_oleinik": 0.02}, score="l1")
            + recs({"godunov": 0.004, "lax_oleinik": 0.002}, score="mean_l1", window=16))
    (text,) = smearing_caveats(rows, 5.0)
    assert text.startswith("past the predicted breaking (t > T_s = 5) l1 and linf rank "
                           "godunov (first order) closest to the lattice, ahead of "
                           "lax_oleinik (exact), at t = 10.")
    assert "rewards numerical diffusion" in text and "half-width 16 contacts" in text
    assert text.endswith("on them lax_oleinik ranks first (mean_l1)")
    (text,) = smearing_caveats(rows[:2], 5.0)  # no averaged scores: say where they are
    assert text.endswith("list them in [outputs] scores to see them")


@pytest.mark.parametrize(("values", "t_s"), [
    ({"godunov": 0.4, "lax_oleinik": 0.6}, 20.0),        # before breaking
    ({"godunov": 0.4, "lax_oleinik": 0.6}, None),        # no predicted shock time
    ({"godunov": 0.4, "lax_oleinik": 0.6}, math.nan),
    ({"godunov": 0.6, "lax_oleinik": 0.4}, 5.0),         # the exact method ranks first
    ({"muscl": 0.4, "godunov": 0.6}, 5.0),               # ahead of a lower order only
    ({"longwave_pypde": 0.4, "lax_oleinik": 0.6}, 5.0),  # dispersive model: physics
    ({"godunov": 0.4}, 5.0),                             # nothing to rank
    ({"godunov": 0.4, "lax_oleinik": math.nan}, 5.0),
])
def test_no_caveat(values, t_s):
    assert smearing_caveats(recs(values), t_s) == []


def test_second_order_scheme_ahead_of_exact_is_flagged():
    (text,) = smearing_caveats(recs({"muscl": 0.4, "lax_oleinik": 0.6, "godunov": 0.7}), 5.0)
    assert "linf ranks muscl (second order) closest to the lattice, ahead of lax_oleinik " \
           "(exact), at t = 10" in text


# -- past breaking, on the chain -----------------------------------------------------------
#: p = 1.5, d0 = 0.05, the sech pulse a = 0.01 widened to b = 0.075 (its train has a few
#: oscillations of about 10 contacts at 1.5 T_s), against the exact Lax-Oleinik solution
#: and the first-order Godunov scheme. About 10 s of CPU.
PAST = """
name = "past_breaking"
[material]
p = 1.5
delta0 = 0.05
[initial]
profile = "sech"
a = 0.01
b = {b}
[solvers.lax_oleinik]
{more}
[outputs]
profile_times = [0.0, "1.5 Ts"]
phases = 4
scores = {scores}
score_params = {params}
"""


def past(b, scores, more="", params="{}"):
    toml = PAST.format(b=b, more=more, scores=str(list(scores)).replace("'", '"'),
                       params=params)
    res = run(Scene.from_toml(toml))
    last = max(r["t"] for r in res.scores)
    return res, {(r["score"], r["method"]): r for r in res.scores if r["t"] == last}


@pytest.mark.parametrize("sample", ["centers", "averages"])
def test_averaged_scores_rank_lax_oleinik_first_past_breaking(sample, tmp_path):
    # measured (docs/scores.md), lax_oleinik sampled at the contacts (the default) / as
    # cell averages, against godunov: linf 0.583 / 0.523 against 0.482, l1 0.0204 /
    # 0.0198 against 0.0189; mean_l1 0.00157 / 0.00106 against 0.00404
    res, at = past(0.075, ["linf", "l1", *MEAN_NORMS],
                   more=f'sample = "{sample}"\n[solvers.godunov]')
    lo, fv = "lax_oleinik", "godunov"
    for score in ("linf", "l1"):  # pointwise: the smearing scheme first
        assert at[(score, fv)]["value"] < at[(score, lo)]["value"], score
        if sample == "centers":  # and at every phase
            assert at[(score, fv)]["max"] < at[(score, lo)]["min"], score
    for score in MEAN_NORMS:  # averaged: the exact weak solution first, at every phase
        assert at[(score, lo)]["max"] < at[(score, fv)]["min"], score
    assert at[("mean_l1", lo)]["value"] < 0.5 * at[("mean_l1", fv)]["value"]
    (caveat,) = [c for c in res.caveats if c.startswith("past the predicted breaking")]
    assert "l1 and linf rank godunov (first order) closest to the lattice, ahead of " \
           "lax_oleinik (exact)" in caveat
    assert caveat.endswith("on them lax_oleinik ranks first (mean_l1, mean_l2, mean_linf)")
    if sample == "centers":  # the report states both (one write is enough)
        res.write(tmp_path / "out")
        report = (tmp_path / "out" / "report.md").read_text()
        assert "Caveat: past the predicted breaking" in report
        assert "mean_l1, mean_l2, mean_linf: the l1, l2 and linf norms of the locally " \
               "averaged residual" in report


def test_averaged_discrepancy_converges_to_a_nonzero_limit_as_the_pulse_widens():
    """b halved twice (sites and times scaled by the scene), at 1.5 T_s, the window fixed
    in the pulse's units (w = 1.2 / b contacts): the median mean_l1 over four phases falls
    0.00717, 0.00157, 0.00090 and its differences contract (ratio 0.12); their Aitken
    limit, 0.00081, is most of the last value: the discrepancy tends to a limit that is
    not zero (measured further: 0.00086 at b = 0.01875, four phases; 0.00087 at
    b = 0.009375, one phase): the chain's Whitham mean is not the entropy shock
    (docs/scores.md)."""
    values = []
    for b, w in ((0.15, 8), (0.075, 16), (0.0375, 32)):
        _, at = past(b, ["mean_l1"], params=f"{{ mean_l1 = {{ window = {w} }} }}")
        values.append(at[("mean_l1", "lax_oleinik")]["value"])
    v1, v2, v3 = values
    assert v1 > v2 > v3 > 0
    d1, d2 = v2 - v1, v3 - v2
    assert abs(d2) < 0.25 * abs(d1)  # converging: each halving moves it far less
    limit = v3 - d2 * d2 / (d2 - d1)
    assert 0.5 * v3 < limit < v3  # not to zero: the weak limit of the train
