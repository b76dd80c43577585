"""The dependency rule: ``lattice`` and ``continuum`` never import each other or
``compare`` (``compare`` builds on both). The power kernel they share is therefore one
source kept in two byte-identical copies (``docs/kernels.md``, tested in
``tests/lattice/test_power.py``)."""

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FORBIDDEN = {"lattice": {"continuum", "compare"}, "continuum": {"lattice", "compare"}}


def _imported_packages(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), filename=str(path))
    names = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names |= {alias.name.split(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split(".")[0])
    return names


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_package_imports_keep_the_dependency_rule(package):
    bad = {}
    for path in sorted((ROOT / package).rglob("*.py")):
        hit = _imported_packages(path) & FORBIDDEN[package]
        if hit:
            bad[str(path.relative_to(ROOT))] = sorted(hit)
    assert not bad, f"{package} imports what it may not: {bad}"
