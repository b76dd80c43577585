"""The paper's claims about Figs 3-4, judged on synthetic shock tables whose verdicts are
known by construction: every claim holding, every claim failing, and the cases in
between (a bracket across the agreement bound, undefined points, too few points)."""

import math

import pytest

from compare.claims import (
    AGREEMENT,
    CLAIMS,
    MIN_POINTS,
    VERDICTS,
    check_claims,
    rank_correlation,
    relative_gap,
)

P3 = (0.3, 0.5, 0.7, 0.9, 1.5, 2.5)
D4 = (0.0001, 0.001, 0.01, 0.03)


def _ts(p, d0):
    """A predicted time (any positive function: the claims read only ratios)."""
    return 10.0 + 40.0 * abs(p - 1.0) + 1000.0 * d0


def _table(gap3, gap4, resolution=0.0):
    """Fig 3 panels over P3 (delta0 0.001, 0.01) and Fig 4 panels over D4 (p 0.5, 1.5),
    the paper's criterion at ``T_s (1 + gap(p, d0))``; ``hump`` 1.3 T_s everywhere."""
    rows = []
    for fig, d0 in (("fig3a", 0.001), ("fig3b", 0.01)):
        rows += [{"figure": fig, "p": p, "delta0": d0} for p in P3]
    for fig, p in (("fig4a", 0.5), ("fig4b", 1.5)):
        rows += [{"figure": fig, "p": p, "delta0": d0} for d0 in D4]
    for r in rows:
        ts = _ts(r["p"], r["delta0"])
        gap = (gap3 if r["figure"].startswith("fig3") else gap4)(r["p"], r["delta0"])
        r.update(predicted=ts, degenerate=False, numerical_paper=ts * (1.0 + gap),
                 numerical_hump=1.3 * ts, resolution=resolution)
    return rows


def _verdicts(claims, detector="paper"):
    return {(c["claim"], c["panel"]): c["verdict"] for c in claims if c["detector"] == detector}


def test_claims_hold_when_the_numerical_time_falls_before_as_p_nears_1_and_d0_grows():
    # gap 0 .. -0.9 as |p - 1| shrinks, -0.05 at the smallest d0 growing to -0.8
    table = _table(lambda p, d0: -0.9 + abs(p - 1.0) / 2,
                   lambda p, d0: {0.0001: -0.05, 0.001: -0.3, 0.01: -0.6, 0.03: -0.8}[d0])
    claims = check_claims(table)
    assert _verdicts(claims) == {("a", "fig4b"): "holds", ("b", "fig3a"): "holds",
                                 ("b", "fig3b"): "holds", ("c", "fig4a"): "holds",
                                 ("c", "fig4b"): "holds", ("d", "all"): "holds"}
    # hump: 1.3 T_s everywhere: no agreement, no trend (constant gap), never before
    assert _verdicts(claims, "hump") == {
        ("a", "fig4b"): "does not hold", ("b", "fig3a"): "not resolved",
        ("b", "fig3b"): "not resolved", ("c", "fig4a"): "not resolved",
        ("c", "fig4b"): "not resolved", ("d", "all"): "does not hold"}
    a = next(c for c in claims if c["claim"] == "a" and c["detector"] == "paper")
    assert a["value"] == pytest.approx(-0.05) and a["holds"] is True
    assert "delta0 = 0.0001" in a["measured"] and a["statement"] == CLAIMS["a"]
    (d,) = [c for c in claims if c["claim"] == "d" and c["detector"] == "paper"]
    # 20 rows, 16 distinct (p, d0) (4 shared by Figs 3 and 4, the first row kept), 12 of
    # them parting by more than 0.2 (not p = 2.5 nor d0 = 1e-4), every one before
    assert d["value"] == 1.0 and d["points"] == 12
    assert all(c["verdict"] in VERDICTS for c in claims)


def test_claims_do_not_hold_when_the_numerical_time_lags_more_away_from_p_1():
    # gap +0.5 at the smallest d0, shrinking with d0; growing with |p - 1|; always after
    table = _table(lambda p, d0: 0.3 + abs(p - 1.0) / 2,
                   lambda p, d0: {0.0001: 0.5, 0.001: 0.4, 0.01: 0.3, 0.03: 0.25}[d0])
    claims = check_claims(table)
    assert set(_verdicts(claims).values()) == {"does not hold"}
    rho = [c["value"] for c in claims if c["claim"] in "bc" and c["detector"] == "paper"]
    assert rho == pytest.approx([1.0, 1.0, -1.0, -1.0])  # b: fig3a, fig3b; c: fig4a, fig4b
    assert all(c["holds"] is False for c in claims if c["detector"] == "paper")


def test_agreement_is_judged_over_the_resolution_bracket():
    """At (1.5, 1e-4), T_s = 30.1: agreement when the whole bracket (T_S - resolution,
    T_S] is within 0.2 of T_s, none when the whole bracket is beyond, undecided when it
    crosses the bound."""
    def verdict(gap, resolution):
        table = _table(lambda p, d0: -0.5, lambda p, d0: gap, resolution)
        return _verdicts(check_claims(table))[("a", "fig4b")]

    ts = _ts(1.5, 0.0001)  # 30.1
    assert verdict(-0.1, 0.5) == "holds"  # bracket [-0.117, -0.1]
    assert verdict(-0.1, 0.05 * ts) == "holds"  # [-0.15, -0.1]
    assert verdict(-0.1, 0.15 * ts) == "not resolved"  # [-0.25, -0.1] crosses 0.2
    assert verdict(-0.3, 0.5) == "does not hold"
    assert verdict(0.25, 0.1 * ts) == "not resolved"  # [0.15, 0.25]
    assert verdict(AGREEMENT - 1e-3, 0.0) == "holds"
    assert verdict(AGREEMENT + 1e-3, 0.0) == "does not hold"


def test_undefined_points_are_left_out_and_counted():
    table = _table(lambda p, d0: -0.9 + abs(p - 1.0) / 2,
                   lambda p, d0: {0.0001: -0.05, 0.001: -0.3, 0.01: -0.6, 0.03: -0.8}[d0])
    for r in table:
        if r["figure"] == "fig4b" and r["delta0"] <= 0.001:
            r["numerical_paper"] = math.nan  # never tripped
        if r["figure"] == "fig4a" and r["delta0"] == 0.03:
            r["numerical_paper"] = None
    claims = {(c["claim"], c["panel"]): c for c in check_claims(table, ("paper",))}
    assert claims[("a", "fig4b")]["verdict"] == "not resolved"
    assert "undefined at the smallest delta0 = 0.0001" in claims[("a", "fig4b")]["measured"]
    c4b = claims[("c", "fig4b")]  # two points left
    assert (c4b["verdict"], c4b["points"], c4b["undefined"]) == ("not resolved", 2, 2)
    assert MIN_POINTS == 3
    c4a = claims[("c", "fig4a")]
    assert (c4a["verdict"], c4a["points"], c4a["undefined"]) == ("holds", 3, 1)


def test_the_sonic_vacuum_claim_is_not_judged_where_there_is_none():
    """p < 1 has no sonic vacuum (its linear sound speed grows as d0 -> 0): a Fig 4
    panel at p = 0.5 alone gets no claim (a)."""
    table = [r for r in _table(lambda p, d0: -0.5, lambda p, d0: -0.1)
             if r["figure"] == "fig4a"]
    assert {c["claim"] for c in check_claims(table)} == {"c", "d"}


def test_relative_gap_undefined_cases():
    row = {"p": 1.5, "delta0": 0.01, "predicted": 100.0, "numerical_paper": 80.0,
           "resolution": 0.5}
    assert relative_gap(row) == {"p": 1.5, "delta0": 0.01, "t": 80.0, "predicted": 100.0,
                                 "resolution": 0.5, "gap": pytest.approx(-0.2),
                                 "gap_lo": pytest.approx(-0.205)}
    assert relative_gap({**row, "degenerate": True}) is None
    assert relative_gap({**row, "predicted": math.inf}) is None
    assert relative_gap({**row, "predicted": None}) is None
    assert relative_gap({**row, "numerical_paper": math.nan}) is None
    assert relative_gap(row, "hump") is None  # no such column


def test_rank_correlation_is_spearmans():
    from scipy.stats import spearmanr

    x, y = [1, 2, 2, 3, 5, 4], [0.1, 0.5, 0.4, 0.9, 0.3, 0.8]
    assert rank_correlation(x, y) == pytest.approx(spearmanr(x, y).statistic, abs=1e-12)
    x, y = [3, 1, 2, 2, 2, 7, 0], [1, 1, 0, 5, 5, 2, 9]  # ties in both
    assert rank_correlation(x, y) == pytest.approx(spearmanr(x, y).statistic, abs=1e-12)
    assert rank_correlation([1, 2, 3], [3, 2, 1]) == pytest.approx(-1.0)
    assert math.isnan(rank_correlation([1, 2, 3], [1, 1, 1]))
    assert math.isnan(rank_correlation([1], [2]))


@pytest.mark.parametrize(("name", "value"), [("agreement", 0.0), ("agreement", 1.0),
                                              ("rank", -0.5), ("majority", 0.5),
                                              ("majority", 1.5)])
def test_bad_thresholds_name_the_parameter(name, value):
    with pytest.raises(ValueError, match=f"`{name}` must satisfy .*got {value}"):
        check_claims([], **{name: value})


def test_before_counts_only_the_points_whose_whole_bracket_parts():
    """Three points at 0.5 T_s and two at 1.21 T_s whose bracket [1.16, 1.21] T_s reaches
    inside the agreement bound: three part, all three before."""
    rows = [{"figure": "x", "p": 1.0 + k, "delta0": 0.01 * k, "predicted": 100.0,
             "numerical_paper": t, "resolution": res}
            for k, (t, res) in enumerate([(50.0, 0.5)] * 3 + [(121.0, 5.0)] * 2, start=1)]
    (d,) = check_claims(rows, ("paper",))
    assert (d["claim"], d["verdict"], d["points"], d["value"]) == ("d", "holds", 3, 1.0)
    assert d["measured"] == "3 of 3 parting points before (100%); 3 of 5 overall"
