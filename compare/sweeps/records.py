"""One record per sweep point, stored in ``DIR/records/<key>.json`` and written atomically.

A record is keyed by the content of its point's scene (:func:`~.spec.point_key`), so a
sweep run again finds what it already has, and a changed base scene misses only the
points it changed.  Each record carries a SHA-256 checksum of its own body: a truncated,
corrupt or foreign file is detected on reading and its point computed again.

Records are read as the inputs are (:func:`compare._checks.read_regular`): only a
regular file of at most :data:`MAX_RECORD_BYTES`, never through a symbolic link, never
a named pipe, a device or a folder, opened without blocking.  Anything else in a
record's place is a bad record: its point is computed again, never a refusal of the
sweep, never a hang (:meth:`RecordStore.discard` says what becomes of the entry).
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from .._checks import FileKindError, file_kind, read_regular
from .._io import atomic_path

__all__ = ["FORMAT", "MAX_RECORD_BYTES", "RecordStore"]

FORMAT = "hertzshock-sweep-record/1"
#: Largest record read or written, in bytes.  A record holds its point's resolved scene
#: and one entry of about 250 bytes per score value: 1.5 KB for a shock-time point of
#: ``fig3a``, 4.3 KB for a point of ``fig1b`` (9 score values); 16 MiB is some 60 000
#: score values, thousands of times the built-in scenes' records.
MAX_RECORD_BYTES = 16 << 20


def _body_hash(body: dict) -> str:
    text = json.dumps(body, sort_keys=True, separators=(",", ":"), allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()


class RecordStore:
    """The folder of point records of one output directory.

    Parameters
    ----------
    out : str or os.PathLike
        The sweep's output directory; records go to ``out/records``.
    """

    def __init__(self, out):
        self.folder = Path(out) / "records"

    def path(self, key: str) -> Path:
        return self.folder / f"{key}.json"

    def check(self) -> None:
        """Refuse (``ValueError``) a ``records`` entry that is not a folder of its own: a
        symbolic link (the records would be read from, and written to, elsewhere), a
        file, a pipe.  Missing is fine: the first record creates it."""
        try:
            mode = os.lstat(self.folder).st_mode
        except FileNotFoundError:
            return
        kind = file_kind(mode)
        if kind != "a folder":
            raise ValueError(f"`out` = {str(self.folder.parent)!r}: its {self.folder.name!r} "
                             f"is {kind}; allowed: a folder of sweep records (or none)")

    def read(self, key: str) -> tuple[dict | None, str | None]:
        """``(record, None)``, or ``(None, why)`` when missing (why None) or unusable."""
        path = self.path(key)
        try:
            data = read_regular(path, MAX_RECORD_BYTES, what="record", follow_symlinks=False)
        except FileNotFoundError:
            return None, None
        except FileKindError as exc:
            return None, f"not a record file: {exc.kind}"
        except OSError as exc:
            return None, f"unreadable ({exc.strerror})"
        try:
            rec = json.loads(data.decode("utf-8"))
        except (json.JSONDecodeError, UnicodeDecodeError, RecursionError):
            return None, "not valid JSON (truncated or corrupt)"
        if not isinstance(rec, dict) or rec.get("format") != FORMAT:
            return None, f"not a {FORMAT} record"
        body = {k: v for k, v in rec.items() if k != "checksum"}
        if rec.get("checksum") != _body_hash(body):
            return None, "checksum mismatch (corrupt)"
        if rec.get("key") != key:
            return None, "stored under the wrong key"
        return rec, None

    def write(self, record: dict) -> Path:
        """Write ``record`` (with its checksum) atomically; its path.

        A record over :data:`MAX_RECORD_BYTES` is stored as the point's error (it could
        not be read back: its point would be computed again on every run)."""
        body = {"format": FORMAT, **{k: v for k, v in record.items() if k != "checksum"}}
        body["checksum"] = _body_hash(body)
        text = json.dumps(body, indent=1, allow_nan=True) + "\n"
        if len(text.encode("utf-8")) > MAX_RECORD_BYTES:
            body = {"format": FORMAT, **{k: record.get(k) for k in ("key", "values", "scene")},
                    "status": "error", "result": None,
                    "error": {"type": "RecordTooLarge", "retry": False, "message":
                              f"the point's record has {len(text.encode('utf-8'))} bytes; "
                              f"allowed: at most {MAX_RECORD_BYTES} bytes (fewer profile "
                              "times, methods or scores)"},
                    **{k: record.get(k) for k in ("seconds", "worker", "versions")}}
            body["checksum"] = _body_hash(body)
            text = json.dumps(body, indent=1, allow_nan=True) + "\n"
        path = self.path(record["key"])
        self._clear_folder(path)
        with atomic_path(path) as tmp:
            tmp.write_text(text, encoding="utf-8")
        return path

    def _clear_folder(self, path: Path) -> None:
        """A folder still in the record's place (made after the sweep read it) is moved
        aside: a rename cannot replace a folder by a file."""
        try:
            mode = os.lstat(path).st_mode
        except FileNotFoundError:
            return
        if file_kind(mode) == "a folder":
            self._aside(path)

    def discard(self, key: str) -> str | None:
        """Make way for a new record of ``key`` after it was found unusable; where the
        entry went, if it was moved (None otherwise).

        A regular file stays until the new record replaces it (one atomic rename);
        anything else (a folder, a symbolic link, a named pipe, a device, a socket) is
        moved aside, whole, to ``<key>.json.aside`` (``.aside-2``, ... if taken) beside
        it: nothing in the output folder is deleted that hertzshock did not write (a
        link's target is untouched, a folder keeps its files)."""
        path = self.path(key)
        try:
            mode = os.lstat(path).st_mode
        except FileNotFoundError:
            return None
        if file_kind(mode) == "a regular file":
            return None
        return str(self._aside(path))

    @staticmethod
    def _aside(path: Path) -> Path:
        """Rename ``path`` to the first free ``<name>.aside``, ``<name>.aside-2``, ...
        (the sweep holds the output folder's lock: no other writer races it here)."""
        n = 1
        while os.path.lexists(target := path.with_name(
                f"{path.name}.aside" + (f"-{n}" if n > 1 else ""))):
            n += 1
        os.rename(path, target)
        return target
