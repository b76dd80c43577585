"""Installed as a user installs it: the wheel, into a fresh virtual environment.

The wheel is built from a copy of this checkout (no build isolation: the build backend of the
test environment, so nothing is downloaded), installed with pip into a new venv
without an editable install and without the repository on the path; the dependencies
come from the test environment's site-packages through a ``.pth`` line (as a plain
path entry, so its editable-install hook is not run). Then ``hertzshock run fig1b``
runs from an empty folder.
"""

import os
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import venv
import zipfile
from pathlib import Path

import pytest

from compare.citation import version

ROOT = Path(__file__).resolve().parents[1]


def _run(cmd, **kw):
    done = subprocess.run([str(c) for c in cmd], capture_output=True, text=True,
                          timeout=1200, check=False, **kw)
    assert done.returncode == 0, (cmd, done.stdout[-3000:], done.stderr[-3000:])
    return done.stdout


@pytest.mark.slow
def test_wheel_installs_and_runs_a_builtin_scene(tmp_path):
    source = tmp_path / "source"  # a copy: the build writes build/ and *.egg-info there
    shutil.copytree(ROOT, source, ignore=shutil.ignore_patterns(
        ".git", ".venv", "out", "build", "*.egg-info", "__pycache__", ".*_cache",
        ".hypothesis"))
    dist = tmp_path / "dist"
    _run([sys.executable, "-m", "build", "--wheel", "--sdist", "--no-isolation",
          "--outdir", dist, source], cwd=tmp_path)
    (wheel,) = dist.glob("hertzshock-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)
    assert "compare/scenes/fig1b.toml" in names  # the built-in scenes are package data
    assert not any(n.startswith("tests/") for n in names)
    (sdist,) = dist.glob("hertzshock-*.tar.gz")
    with tarfile.open(sdist) as tar:
        assert any(n.endswith("/LICENSE") for n in tar.getnames())

    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    python = env_dir / "bin" / "python"
    site = Path(_run([python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]
                     ).strip())
    (site / "_hertzshock_deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    _run([python, "-m", "pip", "install", "-q", "--no-deps", "--no-index", wheel], env=env)

    work = tmp_path / "user"
    work.mkdir()
    where = _run([python, "-c", "import compare, lattice, continuum, compare.citation as c; "
                                "print(compare.__file__, lattice.__file__, continuum.__file__);"
                                "print(c.source())"], cwd=work, env=env).split("\n")
    assert all(str(site) in path for path in where[0].split()), where  # not the checkout
    assert where[1] == f"hertzshock {version()}"  # no git commit outside a checkout
    _run([env_dir / "bin" / "hertzshock", "run", "fig1b", "--out", "out"], cwd=work, env=env)
    assert (work / "out" / "report.html").exists() and (work / "out" / "fields.nc").exists()
    assert "fig1b" in (work / "out" / "report.md").read_text()
