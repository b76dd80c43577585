"""Sweep records are read as the inputs are: a bad entry in a record's place is a point
computed again, never a hang, never a refusal of the sweep.

Each case runs the command line in a child process under a timeout and an address-space
limit (a record read without its cap from ``/dev/zero`` would grow until the limit, not
until the machine's memory is gone), after a first run stored every record.
"""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import pytest

from compare._checks import FileKindError, read_regular
from compare.sweeps.records import MAX_RECORD_BYTES, RecordStore

ROOT = Path(__file__).resolve().parents[2]
SWEEP = 'name = "two"\nbase = "fig3a"\n[axes]\n"material.p" = [1.5, 2.0]\n'
#: Seconds a sweep of two stored points (one recomputed) may take here, start-up included.
TIMEOUT = 240
#: The child's address space (bytes): a record read without its cap fails, not the host.
ADDRESS_SPACE = 6 << 30


def _limit():
    resource.setrlimit(resource.RLIMIT_AS, (ADDRESS_SPACE, ADDRESS_SPACE))


def _sweep(tmp: Path, out: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "TQDM_DISABLE": "1"}
    return subprocess.run([sys.executable, "-m", "compare.cli", "sweep", "sw.toml", "--out",
                           str(out), "--workers", "1", "-q"], cwd=tmp, env=env,
                          capture_output=True, text=True, timeout=TIMEOUT, preexec_fn=_limit)


@pytest.fixture(scope="module")
def stored(tmp_path_factory):
    """A folder holding the two points' records and summaries: (tmp, out, keys, texts)."""
    tmp = tmp_path_factory.mktemp("records")
    (tmp / "sw.toml").write_text(SWEEP)
    out = tmp / "out"
    done = _sweep(tmp, out)
    assert done.returncode == 0, done.stderr
    paths = sorted((out / "records").glob("*.json"))
    assert len(paths) == 2
    return tmp, out, [p.stem for p in paths], {p.stem: p.read_text() for p in paths}


@pytest.fixture
def fresh(stored, tmp_path):
    """A copy of the stored folder to spoil: (tmp, out, key of the spoiled record)."""
    src_tmp, src, keys, texts = stored
    (tmp_path / "sw.toml").write_text(SWEEP)
    out = tmp_path / "out"
    (out / "records").mkdir(parents=True)
    for key, text in texts.items():
        (out / "records" / f"{key}.json").write_text(text)
    return tmp_path, out, keys[0], texts


def _recomputed(tmp: Path, out: Path, key: str, texts: dict) -> dict:
    """Run the sweep; it succeeds, computes ``key`` again (and only it) and stores a
    valid record of it; the summaries agree with the records.  The manifest."""
    start = time.monotonic()
    done = _sweep(tmp, out)
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    manifest = json.loads((out / "sweep.json").read_text())
    assert (manifest["computed"], manifest["reused"], manifest["stored"]) == (1, 1, 2)
    assert [c["key"] for c in manifest["corrupt"]] == [key]
    path = out / "records" / f"{key}.json"
    assert path.is_file() and not path.is_symlink()
    rec, why = RecordStore(out).read(key)
    assert why is None and rec["status"] == "ok"
    assert json.loads(texts[key])["result"] == rec["result"]  # the same point, bit for bit
    rows = (out / "summary.csv").read_text().splitlines()[1:]
    assert len(rows) == 2 and all(",ok," in row for row in rows)
    assert time.monotonic() - start < TIMEOUT
    return manifest


def test_a_named_pipe_in_a_records_place_is_recomputed_not_waited_on(fresh):
    tmp, out, key, texts = fresh
    path = out / "records" / f"{key}.json"
    path.unlink()
    os.mkfifo(path)
    manifest = _recomputed(tmp, out, key, texts)
    assert "a named pipe" in manifest["corrupt"][0]["why"]


def test_a_symlink_to_dev_zero_is_recomputed_not_read(fresh):
    tmp, out, key, texts = fresh
    path = out / "records" / f"{key}.json"
    path.unlink()
    path.symlink_to("/dev/zero")
    manifest = _recomputed(tmp, out, key, texts)
    assert "a symbolic link" in manifest["corrupt"][0]["why"]


def test_a_symlink_out_of_the_folder_is_recomputed_and_its_target_untouched(fresh):
    tmp, out, key, texts = fresh
    path = out / "records" / f"{key}.json"
    outside = tmp / "elsewhere.json"
    outside.write_text(texts[key])  # a valid record, but not in the folder
    path.unlink()
    path.symlink_to(outside)
    manifest = _recomputed(tmp, out, key, texts)
    assert "a symbolic link" in manifest["corrupt"][0]["why"]
    assert outside.read_text() == texts[key]


def test_a_folder_in_a_records_place_is_moved_aside_whole_and_recomputed(fresh):
    tmp, out, key, texts = fresh
    path = out / "records" / f"{key}.json"
    path.unlink()
    path.mkdir()
    (path / "notes.txt").write_text("mine")
    manifest = _recomputed(tmp, out, key, texts)
    assert "a folder" in manifest["corrupt"][0]["why"] and "moved aside" in (
        manifest["corrupt"][0]["why"])
    aside = out / "records" / f"{key}.json.aside"
    assert (aside / "notes.txt").read_text() == "mine"  # nothing of it deleted


def test_an_oversize_record_is_recomputed_unread(fresh):
    tmp, out, key, texts = fresh
    path = out / "records" / f"{key}.json"
    with open(path, "wb") as fh:  # sparse: no disk used
        fh.truncate(MAX_RECORD_BYTES + 1)
    manifest = _recomputed(tmp, out, key, texts)
    assert "too large" in manifest["corrupt"][0]["why"]


def test_records_that_is_not_a_folder_refuses_in_one_line(fresh):
    tmp, out, _, _ = fresh
    elsewhere = tmp / "shared"
    (out / "records").rename(elsewhere)
    (out / "records").symlink_to(elsewhere)
    done = _sweep(tmp, out)
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "is a symbolic link" in lines[0] and "records" in lines[0]


# -- the reader itself ---------------------------------------------------------------------

def test_read_regular_refuses_what_is_not_a_small_regular_file(tmp_path):
    regular = tmp_path / "r.json"
    regular.write_bytes(b"{}")
    assert read_regular(regular, 2, follow_symlinks=False) == b"{}"
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    link = tmp_path / "link"
    link.symlink_to(regular)
    zero = tmp_path / "zero"
    zero.symlink_to("/dev/zero")
    cases = {fifo: "a named pipe", tmp_path: "a folder", link: "a symbolic link",
             zero: "a symbolic link"}
    for path, kind in cases.items():
        start = time.monotonic()
        with pytest.raises(FileKindError) as err:
            read_regular(path, 100, what="record", follow_symlinks=False)
        assert err.value.kind == kind and str(path) in str(err.value)
        assert time.monotonic() - start < 1.0  # refused, never waited on
    with pytest.raises(FileKindError, match="a character device"):
        read_regular(zero, 100)  # followed: /dev/zero itself, refused unread
    with pytest.raises(FileKindError, match=r"too large \(3 bytes\).*at most 2 bytes"):
        regular.write_bytes(b"{ }")
        read_regular(regular, 2)
    with pytest.raises(FileNotFoundError):
        read_regular(tmp_path / "missing", 2, follow_symlinks=False)


def test_an_oversize_record_is_stored_as_the_points_error(tmp_path, monkeypatch):
    """A record that could not be read back is not written as one: it would be computed
    again on every run; its point is recorded as failed, saying why."""
    import compare.sweeps.records as records

    monkeypatch.setattr(records, "MAX_RECORD_BYTES", 1000)
    store = RecordStore(tmp_path)
    path = store.write({"key": "k", "values": {}, "scene": "", "status": "ok",
                        "result": {"scores": ["x" * 2000]}})
    rec, why = store.read("k")
    assert why is None and rec["status"] == "error" and path.stat().st_size <= 1000
    assert rec["error"]["type"] == "RecordTooLarge" and "allowed: at most 1000" in (
        rec["error"]["message"])


def test_a_symlink_or_pipe_in_a_records_place_is_moved_aside_not_deleted(fresh):
    tmp, out, key, texts = fresh
    path = out / "records" / f"{key}.json"
    path.unlink()
    path.symlink_to(tmp / "elsewhere.json")
    _recomputed(tmp, out, key, texts)
    aside = out / "records" / f"{key}.json.aside"
    assert aside.is_symlink() and os.readlink(aside) == str(tmp / "elsewhere.json")
