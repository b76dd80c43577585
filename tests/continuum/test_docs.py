"""The Python examples of docs/continuum.md run and their stated numbers hold."""

import contextlib
import io
import pathlib
import re

import pytest

DOC = pathlib.Path(__file__).resolve().parents[2] / "docs" / "continuum.md"


def _blocks():
    return re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)


def test_docs_continuum_examples_run():
    blocks = _blocks()
    assert blocks, "docs/continuum.md has no python example"
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        for code in blocks:
            exec(compile(code, str(DOC), "exec"), {})
    text = out.getvalue()
    assert "T_s = 54.1553" in text and "shock rarefaction" in text


@pytest.mark.parametrize(("p", "d0", "value"), [(1.5, 0.0, 47.0673), (1.5, 0.001, 54.1553),
                                                (1.5, 0.01, 101.451), (0.5, 0.001, 6.61812),
                                                (0.5, 0.01, 22.3489)])
def test_docs_continuum_table_of_paper_cases(p, d0, value):
    from continuum import Flux, Sech, shock_time

    assert shock_time(Flux(p=p, delta0=d0), Sech()).time == pytest.approx(value, rel=1e-5)
    assert f"| {p} |" in DOC.read_text()
