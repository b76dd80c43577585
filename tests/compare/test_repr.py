"""Notebook views: a one-line repr (what, shape, method, cost) and a small HTML table."""

import re

import pytest

import compare
from compare.sweeps import Sweep, SweepResult


@pytest.fixture(scope="module")
def result(pulse_toml):
    return compare.run(compare.Scene.from_toml(pulse_toml, source="test"))


def _one_line(text: str, *parts: str) -> None:
    assert "\n" not in text and len(text) < 200, text
    for part in parts:
        assert part in text, (part, text)


def test_lattice_and_continuum_reprs_are_one_line(result):
    run = result.lattice
    _one_line(repr(run), "LatticeRun", f"{run.t.size} snapshots", f"{run.n.size} contacts",
              run.stats.integrator, f"{run.stats.steps} steps")
    field = result.continuum["godunov"]
    _one_line(repr(field), "ContinuumField godunov", f"{field.x.size} cells",
              f"{field.stats.steps} steps", "CFL")


def test_result_plan_and_sweep_reprs_are_one_line(result):
    _one_line(repr(result), "SceneResult pulse", "godunov", "score records")
    _one_line(repr(result.plan), "Plan pulse", "lattice", "godunov", "linf")
    sweep = Sweep.from_toml('name = "s"\nbase = "fig3a"\n[axes]\n"material.p" = [1.5, 2.0]\n')
    swept = SweepResult(sweep=sweep, out=None, records={}, executor="serial")
    _one_line(repr(swept), "SweepResult s", "0 of 2 points")
    assert "<table>" in swept._repr_html_() and "material.p (2)" in swept._repr_html_()


def test_html_views_are_small_tables(result):
    for obj in (result.lattice, result.continuum["godunov"], result.plan):
        page = obj._repr_html_()
        assert page.startswith("<table>") and page.count("<tr>") <= 14
    page = result._repr_html_()
    assert "headline scores" in page
    linf = [r for r in result.scores if r["score"] == "linf"][-1]
    assert re.search(rf"<td[^>]*>linf</td>.*<td[^>]*>{linf['value']:.4g}</td>", page)
