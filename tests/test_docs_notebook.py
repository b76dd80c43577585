"""docs/examples/notebook.py runs, cell by cell in one namespace, as a notebook would."""

import re
from pathlib import Path

NOTEBOOK = Path(__file__).resolve().parents[1] / "docs" / "examples" / "notebook.py"


def test_notebook_example_runs_cell_by_cell(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    cells = [c for c in re.split(r"^# %%.*$", NOTEBOOK.read_text(), flags=re.M)
             if c.strip() and not all(line.startswith("#") or not line.strip()
                                      for line in c.splitlines())]
    assert len(cells) >= 4
    namespace = {"__name__": "__notebook__"}
    for i, cell in enumerate(cells):
        exec(compile(cell, f"{NOTEBOOK.name}[{i}]", "exec"), namespace)
    for name in ("plan", "result"):  # what the cells show: a small HTML table
        assert namespace[name]._repr_html_().startswith("<table>")
    assert (tmp_path / "out" / "notebook" / "report.html").exists()
