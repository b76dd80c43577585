"""Output integrity: every file is written atomically and a report or study folder all or
nothing. An interruption (KeyboardInterrupt) or a failing writer at any point leaves the
previous complete output, or nothing, and no temporary file.

Also a static check: every writer call in lattice/, continuum/, compare/ and benchmarks/
(``write_text``, ``savefig``, ``to_netcdf``, ``np.save*``, ``open(..., "w")`` ...) writes
to a temporary path from :func:`compare._io.atomic_path` (or a local helper of that
name), to a path the same function then renames into place, to a writer's own path
argument (the ``f(path)`` writers of :func:`compare._io.write_folder`) or to memory.
"""

from __future__ import annotations

import ast
import os
import shutil
import stat
from pathlib import Path

import pytest
import xarray as xr
from matplotlib.figure import Figure

from compare import _io, report
from compare.cli import main
from compare.run import run
from compare.scene import Scene

ROOT = Path(__file__).resolve().parents[2]
SCENE = """name = "integrity"
[material]
p = 1.5
delta0 = 0.01
[chain]
sites = 200
[solvers.characteristics]
[outputs]
profile_times = [0.0, "0.5 Ts"]
spacetime = true
shock_time = "predicted"
scores = ["l1"]
"""


def snapshot(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` (relative path -> content), the manifest left out; {}
    if it does not exist."""
    if not folder.exists():
        return {}
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file() and p.name != _io.MANIFEST}


def leftovers(folder: Path) -> list[str]:
    """Hidden (temporary or staging) entries anywhere under ``folder``; the outputs'
    manifests are not left over."""
    return [str(p.relative_to(folder)) for p in folder.rglob(".*") if p.name != _io.MANIFEST]


# -- atomic_path -------------------------------------------------------------------------
def test_atomic_path_interrupted_keeps_the_previous_file_and_no_temporary(tmp_path):
    target = tmp_path / "data.json"
    target.write_text("previous")
    with pytest.raises(KeyboardInterrupt), _io.atomic_path(target) as tmp:
        tmp.write_text("half a new fi")
        raise KeyboardInterrupt
    assert target.read_text() == "previous"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data.json"]


def test_atomic_path_new_file_has_the_normal_mode(tmp_path):
    umask = os.umask(0o022)
    try:
        with _io.atomic_path(tmp_path / "sub" / "new.txt") as tmp:
            tmp.write_text("complete")
    finally:
        os.umask(umask)
    path = tmp_path / "sub" / "new.txt"
    assert path.read_text() == "complete"
    assert stat.S_IMODE(path.stat().st_mode) == 0o644


# -- write_folder ------------------------------------------------------------------------
PREVIOUS = {"a.txt": b"old a", "figures/f.png": b"old png", "only_old.txt": b"kept"}


def _previous(out: Path) -> dict[str, bytes]:
    """An earlier output in ``out``, as write_folder wrote it (its manifest lists it)."""
    _io.write_folder(out, PREVIOUS)
    return snapshot(out)


NEW = {"a.txt": "new a", "figures/f.png": b"new png", "figures/g.png": b"new g",
       "scenes/s.toml": "x = 1\n", "report.md": "# done\n"}


def test_write_folder_writes_every_file_pages_last(tmp_path):
    out = tmp_path / "out"
    paths = _io.write_folder(out, NEW, last=("report.md",))
    assert [p.relative_to(out.resolve()).as_posix() for p in paths][-1] == "report.md"
    assert snapshot(out) == {k: v.encode() if isinstance(v, str) else v for k, v in NEW.items()}
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize("error", [KeyboardInterrupt, RuntimeError])
@pytest.mark.parametrize("previous", [False, True])
def test_write_folder_writer_failing_halfway_changes_nothing(tmp_path, error, previous):
    out = tmp_path / "out"
    before = _previous(out) if previous else {}

    def half(path):
        path.write_bytes(b"\x89HDF half")
        raise error("writer failed")

    with pytest.raises(error):
        _io.write_folder(out, {**NEW, "fields.nc": half}, last=("report.md",))
    assert snapshot(out) == before
    assert out.exists() == previous
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize("stage", ["writing", "linking", "swapping"])
@pytest.mark.parametrize("previous", [False, True])
def test_write_folder_interrupted_before_the_swap_keeps_the_previous(tmp_path, monkeypatch,
                                                                     stage, previous):
    out = tmp_path / "out"
    before = _previous(out) if previous else {}
    (out / "records").mkdir(parents=True, exist_ok=True)
    (out / "records" / "r.json").write_text("{}")
    before = snapshot(out)

    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt(f"interrupted while {stage}")

    target = {"writing": (Path, "write_bytes"), "linking": (_io, "_link_tree"),
              "swapping": (_io, "_swap")}[stage]
    monkeypatch.setattr(*target, interrupt)
    with pytest.raises(KeyboardInterrupt):
        _io.write_folder(out, NEW, last=("report.md",), keep=("records",))
    assert snapshot(out) == before
    assert leftovers(tmp_path) == []


def test_write_folder_replaces_the_previous_contents_and_keeps_what_is_asked(tmp_path):
    out = tmp_path / "out"
    _previous(out)
    (out / "records").mkdir()
    (out / "records" / "r.json").write_text("{}")
    _io.write_folder(out, NEW, last=("report.md",), keep=("records",))
    expected = {k: v.encode() if isinstance(v, str) else v for k, v in NEW.items()}
    assert snapshot(out) == {**expected, "records/r.json": b"{}"}  # only_old.txt is gone
    assert leftovers(tmp_path) == []


def test_write_folder_removes_the_staging_folders_of_dead_writers(tmp_path):
    out = tmp_path / "out"
    dead = tmp_path / ".out.staging-999999999-abc"  # no such PID
    (dead / "figures").mkdir(parents=True)
    (dead / "report.md").write_text("half")
    _io.write_folder(out, NEW, last=("report.md",))
    assert leftovers(tmp_path) == []


def test_write_folder_refuses_a_folder_it_did_not_write(tmp_path):
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "thesis.tex").write_text("precious")
    with pytest.raises(ValueError, match=r"`out` = .*thesis\.tex"):
        _io.write_folder(tmp_path / "mine", NEW)
    assert (tmp_path / "mine" / "thesis.tex").read_text() == "precious"


# -- write_report and the CLI -------------------------------------------------------------
@pytest.fixture(scope="module")
def result():
    return run(Scene.from_toml(SCENE, source="integrity.toml"))


@pytest.fixture(scope="module")
def complete(result, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("complete") / "out"
    paths = report.write_report(result, out)
    assert {"report.md", "report.html", "fields.nc", "scores.json", "scene.toml"} <= {
        p.name for p in paths}
    assert any(p.parent.name == "figures" for p in paths)
    return out


def _copy(complete: Path, tmp_path: Path, previous: bool) -> tuple[Path, dict]:
    out = tmp_path / "out"
    if previous:
        shutil.copytree(complete, out)
    return out, snapshot(out)


def _half_netcdf(error):
    def to_netcdf(self, path=None, *args, **kwargs):
        Path(path).write_bytes(b"\x89HDF\r\n\x1a\n" + b"\0" * 100)  # a header, no data
        raise error("NetCDF writer interrupted")
    return to_netcdf


@pytest.mark.parametrize("error", [KeyboardInterrupt, RuntimeError])
@pytest.mark.parametrize("previous", [False, True])
def test_report_netcdf_writer_interrupted_leaves_previous_or_nothing(
        result, complete, tmp_path, monkeypatch, error, previous):
    out, before = _copy(complete, tmp_path, previous)
    monkeypatch.setattr(xr.Dataset, "to_netcdf", _half_netcdf(error))
    with pytest.raises(error, match="NetCDF writer interrupted"):
        report.write_report(result, out)
    assert snapshot(out) == before
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize("previous", [False, True])
def test_report_figure_interrupted_on_the_second_figure(result, complete, tmp_path,
                                                        monkeypatch, previous):
    out, before = _copy(complete, tmp_path, previous)
    real, calls = Figure.savefig, []

    def savefig(self, *args, **kwargs):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(self, *args, **kwargs)

    monkeypatch.setattr(Figure, "savefig", savefig)
    with pytest.raises(KeyboardInterrupt):
        report.write_report(result, out)
    assert len(calls) == 2
    assert snapshot(out) == before
    assert leftovers(tmp_path) == []


def test_report_interrupted_while_swapping_keeps_the_previous(result, complete, tmp_path,
                                                              monkeypatch):
    out, before = _copy(complete, tmp_path, True)

    def interrupt(stage, target):
        raise KeyboardInterrupt("interrupted while swapping")

    monkeypatch.setattr(_io, "_swap", interrupt)
    with pytest.raises(KeyboardInterrupt):
        report.write_report(result, out)
    assert snapshot(out) == before
    assert leftovers(tmp_path) == []


def test_cli_run_interrupted_exits_130_and_keeps_the_previous_report(tmp_path, monkeypatch,
                                                                     capsys):
    scene = tmp_path / "scene.toml"
    scene.write_text(SCENE)
    out = tmp_path / "out"
    assert main(["run", str(scene), "--out", str(out)]) == 0
    before = snapshot(out)
    assert "report.md" in before and "fields.nc" in before
    capsys.readouterr()
    monkeypatch.setattr(xr.Dataset, "to_netcdf", _half_netcdf(KeyboardInterrupt))
    assert main(["run", str(scene), "--out", str(out)]) == 130
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["hertzshock: interrupted"]
    assert snapshot(out) == before
    assert leftovers(tmp_path) == []


def test_cli_run_writer_bug_propagates_and_writes_nothing(tmp_path, monkeypatch):
    scene = tmp_path / "scene.toml"
    scene.write_text(SCENE)
    monkeypatch.setattr(xr.Dataset, "to_netcdf", _half_netcdf(RuntimeError))
    with pytest.raises(RuntimeError, match="NetCDF writer interrupted"):
        main(["run", str(scene), "--out", str(tmp_path / "out")])
    assert not (tmp_path / "out").exists()
    assert leftovers(tmp_path) == []


# -- studies -----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def study():
    from compare.studies import converge, toda_case

    return converge(toda_case(time=5.0), methods=["verlet"], levels=2, dt=0.1)


@pytest.mark.parametrize("writer", ["write_convergence", "write_work_precision"])
def test_study_interrupted_by_its_figure_leaves_previous_or_nothing(study, tmp_path,
                                                                   monkeypatch, writer):
    from compare import study_report

    write = getattr(study_report, writer)
    complete = tmp_path / "complete"
    names = {p.name for p in write(study, complete)}
    assert names and leftovers(tmp_path) == []
    for previous in (False, True):
        out = tmp_path / f"out-{previous}"
        if previous:
            shutil.copytree(complete, out)
        before = snapshot(out)
        with monkeypatch.context() as m:
            m.setattr(study_report, "_save", lambda fig, path: (
                Path(path).write_bytes(b"\x89PNG half"), _raise(KeyboardInterrupt)))
            with pytest.raises(KeyboardInterrupt):
                write(study, out)
        assert snapshot(out) == before
        assert leftovers(tmp_path) == []


def _raise(error):
    raise error


# -- every writer in the code is atomic ---------------------------------------------------
WRITERS = {"write_text", "write_bytes", "savefig", "to_netcdf", "to_csv", "to_json",
           "save", "savez", "savez_compressed", "savetxt", "tofile", "dump", "to_zarr"}
WRITE_MODES = ("w", "a", "x", "+")


def _renamed(name: str, scope: ast.AST) -> bool:
    """``scope`` renames ``name`` into place: ``os.replace(name, ...)`` or
    ``name.replace(...)`` / ``name.rename(...)`` (a write-then-rename by hand, for the
    packages that cannot import compare)."""
    for node in ast.walk(scope):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) and \
                node.func.attr in ("replace", "rename"):
            owner = node.func.value
            if isinstance(owner, ast.Name) and owner.id == name:
                return True
            if (isinstance(owner, ast.Name) and owner.id == "os" and node.args
                    and isinstance(node.args[0], ast.Name) and node.args[0].id == name):
                return True
    return False


def _bound_safely(name: str, scopes: list[ast.AST]) -> bool:
    """``name`` comes from ``with atomic_path(...) as name`` (any helper of that name),
    is renamed into place in the same function, is a writer's parameter (``lambda path:
    ...``, called by write_folder with a temporary path) or is an in-memory buffer."""
    if scopes and _renamed(name, scopes[0]):
        return True
    for scope in scopes:
        for node in ast.walk(scope):
            if isinstance(node, ast.With):
                for item in node.items:
                    call = item.context_expr
                    fn = getattr(call, "func", None)
                    fname = getattr(fn, "id", getattr(fn, "attr", None))
                    if (isinstance(item.optional_vars, ast.Name)
                            and item.optional_vars.id == name
                            and fname in ("atomic_path", "open")):
                        if fname == "atomic_path":
                            return True
                        # open(tmp, "w") inside the same with: its first argument decides
                        arg = call.args[0] if call.args else None
                        return isinstance(arg, ast.Name) and _bound_safely(arg.id, scopes)
            if isinstance(node, ast.Assign) and any(
                    isinstance(t, ast.Name) and t.id == name for t in node.targets):
                fn = getattr(node.value, "func", None)
                if getattr(fn, "attr", getattr(fn, "id", None)) in ("BytesIO", "StringIO"):
                    return True
        if isinstance(scope, ast.Lambda) and name in {a.arg for a in scope.args.args}:
            return True  # a writer ``lambda path: ...``: its caller gives a temporary path
    return False


def _violations(path: Path) -> list[str]:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    parents = {child: node for node in ast.walk(tree) for child in ast.iter_child_nodes(node)}
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        fn = node.func
        target = None
        if isinstance(fn, ast.Name) and fn.id == "open":
            mode = node.args[1] if len(node.args) > 1 else next(
                (k.value for k in node.keywords if k.arg == "mode"), None)
            if not (isinstance(mode, ast.Constant) and any(c in str(mode.value)
                                                           for c in WRITE_MODES)):
                continue
            target = node.args[0] if node.args else None
        elif isinstance(fn, ast.Attribute) and fn.attr in WRITERS:
            if fn.attr in ("write_text", "write_bytes"):
                target = fn.value
            elif fn.attr == "dump":  # json.dump(obj, fh): fh from an open() checked above
                continue
            elif fn.attr == "save" and not (isinstance(fn.value, ast.Name)
                                            and fn.value.id in ("np", "numpy")):
                continue
            else:
                target = node.args[0] if node.args else next(
                    (k.value for k in node.keywords if k.arg in ("path", "fname", "file")),
                    None)
        else:
            continue
        scopes, up = [], node
        while up in parents:
            up = parents[up]
            if isinstance(up, ast.Lambda | ast.FunctionDef | ast.AsyncFunctionDef | ast.Module):
                scopes.append(up)
        if isinstance(target, ast.Name) and _bound_safely(target.id, scopes):
            continue
        where = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path.name
        found.append(f"{where}:{node.lineno}: {ast.unparse(node)[:80]}")
    return found


def test_every_writer_in_the_code_goes_through_atomic_path():
    files = [p for folder in ("lattice", "continuum", "compare", "benchmarks")
             for p in sorted((ROOT / folder).rglob("*.py"))]
    assert len(files) > 30
    bad = [v for p in files for v in _violations(p)]
    assert bad == [], "non-atomic writers:\n" + "\n".join(bad)


def test_the_writer_check_finds_a_plain_write(tmp_path):
    probe = tmp_path / "probe.py"
    sample = ("from pathlib import Path\nimport numpy as np\n\n"
              "def write(out, fig, ds):\n"
              "    Path(out).write_text('x')\n"
              "    fig.savefig(out)\n"
              "    ds.to_netcdf(out)\n"
              "    np.savez(out, a=1)\n"
              "    with open(out, 'w') as fh:\n"
              "        fh.write('x')\n"
              "    with atomic_path(out) as tmp:\n"
              "        fig.savefig(tmp)\n"
              "    part = out + '.part'\n"
              "    with open(part, 'w') as fh:\n"
              "        fh.write('x')\n"
              "    os.replace(part, out)\n"
              "    return lambda path: ds.to_netcdf(path)\n")
    probe.write_text(sample)
    found = _violations(probe)
    assert [int(v.split(":")[1]) for v in found] == [5, 6, 7, 8, 9], found
