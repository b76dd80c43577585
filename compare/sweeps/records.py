"""One record per sweep point, stored in ``DIR/records/<key>.json`` and written atomically.

A record is keyed by the content of its point's scene (:func:`~.spec.point_key`), so a
sweep run again finds what it already has, and a changed base scene misses only the
points it changed.  Each record carries a SHA-256 checksum of its own body: a truncated,
corrupt or foreign file is detected on reading and its point computed again.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

from .._io import atomic_path

__all__ = ["FORMAT", "RecordStore"]

FORMAT = "hertzshock-sweep-record/1"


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

    def read(self, key: str) -> tuple[dict | None, str | None]:
        """``(record, None)``, or ``(None, why)`` when missing (why None) or unusable."""
        path = self.path(key)
        try:
            text = path.read_text(encoding="utf-8")
        except FileNotFoundError:
            return None, None
        except OSError as exc:
            return None, f"unreadable ({exc.strerror})"
        try:
            rec = json.loads(text)
        except (json.JSONDecodeError, UnicodeDecodeError):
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
        """Write ``record`` (with its checksum) atomically; its path."""
        body = {"format": FORMAT, **{k: v for k, v in record.items() if k != "checksum"}}
        body["checksum"] = _body_hash(body)
        path = self.path(record["key"])
        with atomic_path(path) as tmp:
            tmp.write_text(json.dumps(body, indent=1, allow_nan=True) + "\n", encoding="utf-8")
        return path

    def discard(self, key: str) -> None:
        """Remove an unusable record (a new one replaces it)."""
        try:
            os.unlink(self.path(key))
        except FileNotFoundError:
            pass
