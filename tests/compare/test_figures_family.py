"""Plotting lives in one module family; the study CLI passes --methods to every part."""

import ast
import math
from pathlib import Path

import compare
from compare import figures
from compare.cli import main

ROOT = Path(compare.__file__).parent


def _modules():
    for path in sorted(ROOT.rglob("*.py")):
        yield path.relative_to(ROOT).as_posix(), ast.parse(path.read_text())


def test_no_pyplot_and_every_figure_built_in_the_figures_family():
    builders = set()
    for name, tree in _modules():
        for node in ast.walk(tree):
            if isinstance(node, ast.Import | ast.ImportFrom):
                mods = ([a.name for a in node.names] if isinstance(node, ast.Import)
                        else [node.module or ""])
                assert not any(m.startswith("matplotlib.pyplot") for m in mods), name
                if any(m.startswith("matplotlib.figure") for m in mods):
                    builders.add(name)
    assert builders and all(b.startswith("figures/") for b in builders), builders


def test_shock_time_vs_draws_and_names_only_what_it_has():
    """A sweep asking for the predicted time only: no 'numerical' line, no such caption."""
    rows = [{"p": p, "delta0": 0.01, "predicted": 100 / p, "numerical": math.nan}
            for p in (1.5, 2.0, 3.0)]
    fig = figures.shock_time_vs(rows, "p")
    (ax,) = [a for a in fig.axes if a.get_visible()]
    assert ax.get_legend_handles_labels()[1] == ["predicted"]
    figs = figures.summary_figures([{**r, "status": "ok"} for r in rows], [], ["p"])
    assert figs["shock_time_vs_p.png"][1] == "shock time against p: predicted (red circles)"


def test_work_precision_shock_part_runs_exactly_the_methods_asked(tmp_path, monkeypatch):
    import compare.studies as studies

    seen = {}

    def spy(scene, **kw):
        seen.update(kw)
        return [{"family": "prediction", "method": "characteristics", "resolution": None,
                 "estimate": 1.0, "exact": 1.0, "error": 0.0, "seconds": 1e-6,
                 "status": "ok"}]

    monkeypatch.setattr(studies, "shock_time_costs", spy)
    assert main(["work-precision", "fig2b", "--methods", "godunov", "clawpack", "verlet",
                 "--levels", "2", "--repeats", "1", "--out", str(tmp_path / "wp")]) == 0
    assert seen == {"methods": ("godunov", "clawpack"), "integrators": ("verlet",),
                    "lattice": True}
    text = (tmp_path / "wp" / "work_precision.md").read_text()
    assert "# work-precision study: fig2b: p = 0.5" in text


def test_scores_vs_draws_the_phase_range_only_when_there_is_one():
    def rows(phases):
        return [{"point": i, "p": p, "score": "linf", "method": "godunov", "t": 2 * 100 / p,
                 "value": 0.1 * p, "min": 0.09 * p, "max": 0.12 * p, "phases": phases,
                 "time_index": 0, "t_over_ts": 2.0, "predicted": 100 / p}
                for i, p in enumerate((1.5, 2.0, 3.0))]

    (ax,) = [a for a in figures.scores_vs(rows(4), "p").axes if a.get_visible()]
    assert ax.get_title() == "linf at t = 2 $T_s$" and len(ax.collections) == 1
    assert "[min, max] over 4 phases" in ax.get_legend_handles_labels()[1]
    (ax,) = [a for a in figures.scores_vs(rows(1), "p").axes if a.get_visible()]
    assert len(ax.collections) == 0 and ax.get_legend_handles_labels()[1] == ["godunov"]
