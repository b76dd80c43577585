"""Atomic outputs: a file is written beside its target and renamed into place; a folder
is built aside and swapped in whole.

* :func:`atomic_path`: one file; an interrupted write leaves the previous file or none.
* :func:`write_folder`: a whole output folder (a report, a study, a sweep's summaries).
  The new folder is built complete in a hidden staging folder beside ``out``, then the
  two are exchanged by one ``renameat2(RENAME_EXCHANGE)`` (Linux); the previous folder,
  now under the staging name, is deleted after the swap.  A SIGKILL at any instant
  therefore leaves either the complete old folder or the complete new one at ``out``,
  never a mix, and the next write into ``out`` removes the staging folders that killed
  runs left behind.
* :func:`check_folder`: the rule of every writer. A folder is replaced only if it is
  empty or holds an earlier output of the same command, as its manifest
  (:data:`MANIFEST`, written last) lists it; with ``--force`` (:data:`FORCE`) files this
  program did not write are kept, never deleted.
* :func:`lock_folder`: one writer per output folder, an advisory ``flock`` on a lock
  file beside it.
"""

from __future__ import annotations

import contextlib
import contextvars
import ctypes
import errno
import fcntl
import logging
import os
import re
import shutil
import stat
import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

__all__ = ["COMMAND", "FORCE", "MANIFEST", "FolderLocked", "FolderNotOurs", "Holdings",
           "atomic_path", "check_file", "check_folder", "clean_staging", "holdings", "lock_folder",
           "lock_path", "pid_alive", "plain", "versions", "write_folder"]

log = logging.getLogger(__name__)

#: The command line being served, for the ``history`` of fields.nc (set by the
#: ``hertzshock`` entry point; unset, ``sys.argv`` is used). Here, not in
#: ``compare.netcdf``, so that the entry point imports no numerical library.
COMMAND: contextvars.ContextVar[str | None] = contextvars.ContextVar("command", default=None)

#: ``renameat2`` flag: exchange the two names atomically (Linux >= 3.15).
_RENAME_EXCHANGE = 2
_AT_FDCWD = -100


class FolderLocked(ValueError):
    """Another process holds the lock of an output folder (the message names its PID)."""


@contextlib.contextmanager
def atomic_path(target: str | os.PathLike):
    """Yield a temporary path in the target's folder; rename it onto ``target`` on success."""
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix,
                               dir=target.parent)
    os.close(fd)
    os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the file a normal mode
    try:
        yield Path(tmp)
        with open(tmp, "rb") as fh:  # on disk before the name points at it
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _umask() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return umask


def pid_alive(pid: int) -> bool:
    """Whether a process ``pid`` exists (another user's included)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _staging_prefix(out: Path) -> str:
    return f".{out.name}.staging-"


def _staging_pattern(out: Path) -> re.Pattern:
    """The exact names of ``out``'s staging folders: ``.<name>.staging-<pid>-<suffix>``,
    the suffix as :func:`tempfile.mkdtemp` makes it (letters, digits, ``_``). Nothing
    longer matches: ``.a.staging-5.staging-<pid>-x`` is a staging folder of ``a.staging-5``,
    not of ``a``."""
    return re.compile(re.escape(_staging_prefix(out)) + r"(\d+)-[A-Za-z0-9_]+")


def clean_staging(out: str | os.PathLike) -> list[Path]:
    """Remove the staging folders of ``out`` left by writers that died (their PID, in
    the folder's name, is no longer running); the paths removed.

    A staging folder holds either a new folder not yet swapped in or, after the swap, the
    previous one: neither is ``out``'s content. Files of the previous one that this
    program did not write and that were not carried into ``out`` (a killed writer's last
    instant) are moved into ``out`` (:func:`_rescue`), never deleted.
    """
    out = Path(out).resolve()
    removed = []
    pattern = _staging_pattern(out)
    with contextlib.suppress(FileNotFoundError):
        for entry in out.parent.iterdir():
            match = pattern.fullmatch(entry.name)
            if match is None:
                continue
            pid = int(match.group(1))
            if pid_alive(pid) and pid != os.getpid():
                continue
            if entry.is_dir() and not entry.is_symlink():
                if out.is_dir():
                    _rescue(entry, out, linked=None)
                shutil.rmtree(entry, ignore_errors=True)
            else:
                with contextlib.suppress(FileNotFoundError):
                    entry.unlink()
            removed.append(entry)
    return removed


def _exchange(a: Path, b: Path) -> None:
    """Swap the names ``a`` and ``b`` in one step (``renameat2(RENAME_EXCHANGE)``)."""
    libc = ctypes.CDLL(None, use_errno=True)
    fn = getattr(libc, "renameat2", None)
    if fn is None:
        raise OSError(errno.ENOSYS, "renameat2 is not available (glibc >= 2.28 needed)",
                      str(b))
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p,
                   ctypes.c_uint]
    if fn(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE) != 0:
        err = ctypes.get_errno()
        raise OSError(err, f"cannot swap the new folder in ({os.strerror(err)})", str(b))


def _swap(stage: Path, out: Path) -> None:
    """Put ``stage`` at ``out``; the previous ``out`` (if any) ends up at ``stage``."""
    try:
        os.rename(stage, out)  # no previous folder: one rename (fails if out exists)
        return
    except OSError as exc:
        if exc.errno not in (errno.EEXIST, errno.ENOTEMPTY):
            raise
    _exchange(stage, out)


def _link(src: Path, dst: Path) -> None:
    """``dst`` a hard link of ``src`` itself (a symlink stays a symlink; a copy where
    links fail)."""
    dst.parent.mkdir(parents=True, exist_ok=True)
    try:
        os.link(src, dst, follow_symlinks=False)
    except OSError:
        if src.is_symlink():
            os.symlink(os.readlink(src), dst)
        else:
            shutil.copy2(src, dst)


#: The temporary names of :func:`atomic_path` (``.<name>.<8 random characters><suffix>``,
#: :func:`tempfile.mkstemp`'s): a file being written, or one a killed writer left.
_TEMPORARY = re.compile(r"\..+\.[a-z0-9_]{8}(\.[^.]+)?")


def _link_tree(src: Path, dst: Path) -> None:
    """``dst`` a copy of the tree ``src`` made of hard links (a copy where links fail)."""
    if not src.is_dir() or src.is_symlink():
        _link(src, dst)
        return
    for folder, dirs, names in os.walk(src):
        rel = Path(folder).relative_to(src)
        (dst / rel).mkdir(parents=True, exist_ok=True)
        for name in names + [d for d in dirs if (Path(folder) / d).is_symlink()]:
            if _TEMPORARY.fullmatch(name):  # a file being written: not part of the set
                continue
            _link(Path(folder) / name, dst / rel / name)


# --- what a folder holds: this program's files (its manifest) and everybody else's -------

#: The manifest of an output folder: every file this program wrote there (relative
#: path -> size and modification time), the command and the kind of output. Written
#: last, inside the folder; hidden, so that it does not clutter a listing.
MANIFEST = ".hertzshock.json"

#: Whether writers may replace a folder holding files this program did not write (they
#: are then kept) or another command's output (then replaced). Set by ``--force``.
FORCE: contextvars.ContextVar[bool] = contextvars.ContextVar("force", default=False)

#: Hidden entries other writers of this program make beside their folders while they run
#: (a lock file, a staging folder): never a reason to refuse. A file of such a name is
#: carried over like any file of others (it may be a user's, and a live lock's inode
#: must stay); a staging folder is another writer's, left to it.
_TRANSIENT = re.compile(r"\..+\.lock")
_STAGING = re.compile(r"\..+\.staging-\d+-[A-Za-z0-9_]+")


class FolderNotOurs(ValueError):
    """An output folder holds files this program did not write (or another command's
    output) and ``--force`` was not given; the message names what is in the way."""


@dataclass(frozen=True)
class Holdings:
    """What an existing output folder holds, against its manifest.

    Attributes
    ----------
    ours : frozenset of str
        Relative paths of files the manifest lists, unchanged since written.
    foreign : tuple of str
        Every other entry (files, links, empty folders; a listed file changed since is
        foreign too: somebody edited it), relative paths, sorted; ``keep`` trees and
        other writers' staging folders excluded.
    kind : str or None
        The kind of output the manifest records (``"run"``, ``"sweep"``, ...), None
        without a manifest.
    command : str or None
        The command line that wrote it.
    written : str or None
        When (ISO 8601, UTC).
    """

    ours: frozenset = frozenset()
    foreign: tuple = ()
    kind: str | None = None
    command: str | None = None
    written: str | None = None

    @property
    def empty(self) -> bool:
        return not self.ours and not self.foreign and self.kind is None

    @property
    def in_the_way(self) -> tuple:
        """The entries of others that refuse a write without ``--force``: the foreign
        ones but another writer's lock file beside its folder (carried over all the
        same)."""
        return tuple(rel for rel in self.foreign
                     if "/" in rel or not _TRANSIENT.fullmatch(rel))


def _read_manifest(out: Path) -> dict:
    """``out``'s manifest, or {} (none, unreadable, not a regular file, over 16 MiB)."""
    import json

    path = out / MANIFEST
    try:
        st = path.lstat()
        if not stat.S_ISREG(st.st_mode) or st.st_size > 16 << 20:
            return {}
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict) or not isinstance(data.get("files"), dict):
        return {}
    return data


def _leaves(out: Path, skip: set[str]):
    """Relative paths of every leaf under ``out``: files, symlinks, special files and
    empty folders; top-level entries in ``skip`` and other writers' staging folders
    left out."""
    for folder, dirs, names in os.walk(out):
        here = Path(folder)
        rel = here.relative_to(out)
        top = rel == Path(".")
        if top:
            dirs[:] = [d for d in dirs if d not in skip and not _STAGING.fullmatch(d)]
            names = [n for n in names if n not in skip and not _STAGING.fullmatch(n)]
        for d in list(dirs):
            if (here / d).is_symlink():  # os.walk does not follow it: a leaf
                dirs.remove(d)
                names.append(d)
        if not top and not dirs and not names:
            yield rel.as_posix()
        for name in names:
            yield (rel / name).as_posix()


def holdings(out: str | os.PathLike, keep: Sequence[str] = ()) -> Holdings:
    """What ``out`` holds: this program's unchanged files, per its manifest, and every
    other entry (:class:`Holdings`). A missing folder holds nothing."""
    out = Path(out)
    if not out.is_dir():
        return Holdings()
    manifest = _read_manifest(out)
    listed = manifest.get("files", {})
    skip = {MANIFEST, *(Path(k).parts[0] for k in keep),
            *(Path(k).parts[0] for k in manifest.get("keep", []) if isinstance(k, str))}
    ours, foreign = set(), []
    for rel in _leaves(out, skip):
        entry = listed.get(rel)
        if isinstance(entry, list) and len(entry) == 2 and _stamp(out / rel) == tuple(entry):
            ours.add(rel)
        else:
            foreign.append(rel)
    return Holdings(ours=frozenset(ours), foreign=tuple(sorted(foreign)),
                    kind=manifest.get("kind") if manifest else None,
                    command=manifest.get("command"), written=manifest.get("written"))


def _stamp(path: Path) -> tuple[int, int] | None:
    """A file's size and modification time (ns): what says it is unchanged."""
    try:
        st = path.lstat()
    except OSError:
        return None
    if not stat.S_ISREG(st.st_mode):
        return None
    return (st.st_size, st.st_mtime_ns)


def _names(paths: Sequence[str], limit: int = 3) -> str:
    shown = ", ".join(repr(p) for p in paths[:limit])
    return shown + (f" and {len(paths) - limit} more" if len(paths) > limit else "")


def check_folder(out: str | os.PathLike, kind: str, keep: Sequence[str] = (),
                 force: bool | None = None) -> Holdings:
    """Refuse an output folder this writer may not replace; what it holds.

    The rule of every writer: ``out`` may be replaced if it is missing, empty, or holds
    exactly an earlier output of the same ``kind`` (its manifest's files, unchanged, and
    the ``keep`` trees). Anything else is refused (:class:`FolderNotOurs`, naming what is
    in the way) unless ``force`` (default: :data:`FORCE`, set by ``--force``): then
    another command's output is replaced and files this program did not write are kept
    (:func:`write_folder`). The root folder, a file, and a folder holding the current
    one are always refused.
    """
    out = Path(out).resolve()
    if force is None:
        force = FORCE.get()
    if out.exists() and not out.is_dir():
        raise FolderNotOurs(f"`out` = {str(out)!r} is a file; allowed: a folder (created if "
                            "missing)")
    if out.parent == out:
        raise FolderNotOurs(f"`out` = {str(out)!r} is the root folder; allowed: a folder "
                            "below it")
    cwd = Path.cwd().resolve()
    if cwd == out or out in cwd.parents:
        raise FolderNotOurs(f"`out` = {str(out)!r} holds the current folder; allowed: a "
                            "folder outside it")
    held = holdings(out, keep)
    if force:
        return held
    if held.in_the_way:
        way = held.in_the_way
        raise FolderNotOurs(
            f"`out` = {str(out)!r} holds {len(way)} entr"
            f"{'y' if len(way) == 1 else 'ies'} hertzshock did not write "
            f"({_names(way)}); they would be in the way; allowed: an empty folder, "
            "an earlier output of the same command, or --force (keeps them, replaces the "
            "rest)")
    if held.kind is not None and held.kind != kind and held.ours:
        raise FolderNotOurs(
            f"`out` = {str(out)!r} holds the output of `{held.command or held.kind}`"
            f"{f' ({held.written})' if held.written else ''}, not of a {kind}; allowed: an "
            f"empty folder, an earlier {kind} output, or --force to replace it")
    return held


def _rescue(old: Path, out: Path, linked: set | None, keep: Sequence[str] = (),
            kept: str | None = None) -> list[str]:
    """Move into ``out`` every entry of ``old`` (a folder just swapped out, or a dead
    writer's staging folder) that this program did not write and that ``out`` does not
    already hold: files that arrived after they were carried over. ``linked``: the
    inodes already carried over (None: any file with another link counts as carried);
    ``keep``: trees carried over whole.
    Where the name is taken in ``out`` it goes into the kept folder ``kept`` (default: a
    new :func:`_kept_name`). The relative paths moved."""
    moved = []
    if not _read_manifest(old) and linked is None:
        return moved  # a new folder never swapped in: only this program's files
    held = holdings(old, keep)
    for rel in held.foreign:
        src = old / rel
        try:
            st = src.lstat()
        except OSError:
            continue
        if (st.st_ino in linked) if linked is not None else (
                st.st_nlink > 1 and not stat.S_ISDIR(st.st_mode)):
            continue
        dst = out / rel
        if dst.exists() or dst.is_symlink() or _blocked(out, rel):
            kept = kept or _kept_name()
            dst = out / kept / rel
        try:
            dst.parent.mkdir(parents=True, exist_ok=True)
            os.rename(src, dst)
            moved.append(rel)
        except OSError as exc:
            log.warning("could not move %s back into %s: %s", src, out, exc)
    return moved


def _blocked(out: Path, rel: str) -> bool:
    """Whether a parent of ``out / rel`` inside ``out`` is something other than a folder."""
    probe = out
    for part in Path(rel).parts[:-1]:
        probe = probe / part
        if probe.exists() and not probe.is_dir():
            return True
    return False


def _kept_name() -> str:
    """The folder files in the way of new ones go into: ``hertzshock-kept-<UTC time>``
    (one name for a whole write, inside the staging folder and the output alike)."""
    import time

    return time.strftime("hertzshock-kept-%Y%m%d-%H%M%S", time.gmtime())


def check_file(path: str | os.PathLike, ours: Callable[[bytes], bool],
               force: bool | None = None) -> None:
    """The rule of :func:`check_folder` for a writer of single files: an existing
    ``path`` that ``ours(content)`` does not recognise as this program's is refused
    (:class:`FolderNotOurs`) unless ``force`` (default :data:`FORCE`); then it is renamed
    aside, ``<name>.hertzshock-kept-<UTC time>`` beside it (a warning says so), never
    overwritten. Files over 64 MiB and anything but a regular file are never ours."""
    import time

    path = Path(path)
    try:
        st = path.lstat()
    except FileNotFoundError:
        return
    mine = False
    if stat.S_ISREG(st.st_mode) and st.st_size <= 64 << 20:
        try:
            mine = bool(ours(path.read_bytes()))
        except (OSError, ValueError):
            mine = False
    if mine:
        return
    if not (FORCE.get() if force is None else force):
        raise FolderNotOurs(f"`--out` = {str(path)!r} exists and was not written by "
                            "hertzshock; allowed: a new file name, or --force (moves it "
                            "aside, never overwrites it)")
    aside = path.with_name(path.name + time.strftime(".hertzshock-kept-%Y%m%d-%H%M%S",
                                                     time.gmtime()))
    os.rename(path, aside)
    log.warning("moved %s, which hertzshock did not write, aside to %s", path, aside)


def write_folder(out: str | os.PathLike,
                 files: Mapping[str, str | bytes | Callable[[Path], object]],
                 last: Sequence[str] = (), keep: Sequence[str] = (), *,
                 kind: str = "output", force: bool | None = None) -> list[Path]:
    """Make the folder ``out`` hold ``files`` (relative path -> text, bytes or a writer
    ``f(path)``), the entries ``keep`` of its previous content and every file of it this
    program did not write, all or nothing.

    The new folder is built in a hidden staging folder beside ``out``
    (``.<name>.staging-<pid>-*``): every file written, the ``keep`` entries (folders or
    files, e.g. a sweep's ``records``) and the files of others linked in from the
    previous folder, the manifest (:data:`MANIFEST`) last.  Only when it is complete is it
    swapped with ``out`` in one atomic exchange of names; the previous folder is then
    deleted, after anything of others that arrived meanwhile has been moved over.  If
    anything fails or is interrupted (SIGKILL included), ``out`` is untouched: the
    complete previous folder, or none.  Staging folders that killed writers left are
    removed first (:func:`clean_staging`).

    Which folders may be replaced is :func:`check_folder`'s rule (``kind``, ``force``):
    an earlier output of the same kind is replaced; with ``force``, another kind's output
    is replaced too and files this program did not write are kept where they are, or,
    where a new file takes their name, moved into ``out/hertzshock-kept-<time>/`` (a
    warning names them and that folder).

    Returns
    -------
    list of pathlib.Path
        The files written, ``last`` at the end (the pages, listed last).
    """
    import json
    import time

    out = Path(out).resolve()
    held = check_folder(out, kind, keep, force)
    out.parent.mkdir(parents=True, exist_ok=True)
    clean_staging(out)
    order = sorted(files, key=lambda r: last.index(r) if r in last else -1)
    stage = Path(tempfile.mkdtemp(prefix=f"{_staging_prefix(out)}{os.getpid()}-",
                                  dir=out.parent))
    aside = _kept_name()
    linked: set[int] = set()
    kept, moved = [], []
    try:
        os.chmod(stage, 0o777 & ~_umask())
        for rel in keep:
            if (out / rel).exists():
                _link_tree(out / rel, stage / rel)
        for rel in order:
            try:
                with atomic_path(stage / rel) as tmp:  # complete on disk before the swap
                    data = files[rel]
                    if isinstance(data, str):
                        tmp.write_text(data, encoding="utf-8")
                    elif isinstance(data, bytes):
                        tmp.write_bytes(data)
                    else:
                        data(tmp)
            except OSError as exc:
                if exc.filename is not None or exc.errno is None:
                    raise
                raise OSError(exc.errno, exc.strerror, str(out / rel)) from exc
        stamps = {rel: list(_stamp(stage / rel)) for rel in order}
        for rel in held.foreign:  # the files of others, where they were or kept aside
            src = out / rel
            try:
                st = src.lstat()
            except FileNotFoundError:
                continue
            in_way = rel in stamps or (stage / rel).exists() or _blocked(stage, rel)
            dst = (stage / aside if in_way else stage) / rel
            if stat.S_ISDIR(st.st_mode):  # an empty folder
                if (stage / rel).is_dir():
                    continue  # the new output has a folder of that name: nothing to keep
                dst.mkdir(parents=True, exist_ok=True)
            else:
                _link(src, dst)
                linked.add(st.st_ino)
            if rel in held.in_the_way or in_way:
                (moved if in_way else kept).append(rel)
        manifest = {"program": "hertzshock", "kind": kind, "command": _command(),
                    "written": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
                    "keep": list(keep), "files": stamps}
        with atomic_path(stage / MANIFEST) as tmp:
            tmp.write_text(json.dumps(manifest, indent=1) + "\n", encoding="utf-8")
        _swap(stage, out)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise
    try:  # the previous folder, now at the staging name: what arrived late goes over
        late = _rescue(stage, out, linked, keep, aside) if stage.exists() else []
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    if kept:
        log.warning("kept %d entr%s in %s that hertzshock did not write: %s", len(kept),
                    "y" if len(kept) == 1 else "ies", out, _names(kept))
    if moved:
        log.warning("moved %d entr%s hertzshock did not write out of the way of new files, "
                    "into %s: %s", len(moved), "y" if len(moved) == 1 else "ies",
                    out / aside, _names(moved))
    if late:
        log.warning("kept %d entr%s that appeared in %s while it was written: %s",
                    len(late), "y" if len(late) == 1 else "ies", out, _names(late))
    return [out / rel for rel in order]


def _command() -> str:
    import shlex
    import sys

    return COMMAND.get() or shlex.join(sys.argv)


def lock_path(out: str | os.PathLike) -> Path:
    """The lock file of the output folder ``out``: ``.<name>.lock`` beside it (beside,
    not inside: the folder itself is swapped whole by :func:`write_folder`)."""
    out = Path(out).resolve()
    return out.parent / f".{out.name}.lock"


@contextlib.contextmanager
def lock_folder(out: str | os.PathLike, wait: bool = False):
    """Hold the advisory lock of ``out`` for the block: one writer per folder.

    An exclusive ``flock`` on :func:`lock_path` (released by the kernel when the process
    ends, however it ends), the holder's PID written in the file, the file removed when
    the block ends (a killed holder's file stays until the next holder's end).  Held by
    another process: :class:`FolderLocked` naming that PID, or, with ``wait``, block
    until it is released (one line on stderr says whom it waits for).
    """
    path = lock_path(out)
    path.parent.mkdir(parents=True, exist_ok=True)
    told = False
    while True:
        fd = os.open(path, os.O_RDWR | os.O_CREAT | getattr(os, "O_CLOEXEC", 0), 0o666)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode("ascii", "replace").strip() or "unknown"
            if not wait:
                os.close(fd)
                raise FolderLocked(
                    f"`--out` {str(out)!r} is in use by process {holder} (lock "
                    f"{str(path)!r}); allowed: one writer per folder: wait for it, pass "
                    "--wait, or choose another --out") from None
            if not told:
                log.warning("waiting for process %s, which writes %r", holder, str(out))
                told = True
            fcntl.flock(fd, fcntl.LOCK_EX)
        try:  # the file may have been removed by the previous holder meanwhile: retry
            same = os.stat(path).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if same:
            break
        os.close(fd)
    try:
        os.ftruncate(fd, 0)
        os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield path
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(path)  # still held: a newcomer opening it now retries (above)
        os.close(fd)


def versions() -> dict:
    """Versions of Python and every dependency, for the provenance of an output."""
    import importlib.metadata as md
    import platform

    out = {"python": platform.python_version()}
    for dist in ("hertzshock", "numpy", "scipy", "numba", "matplotlib", "xarray", "py-pde",
                 "clawpack", "tqdm", "dask"):
        try:
            out[dist] = md.version(dist)
        except md.PackageNotFoundError:
            out[dist] = None
    return out


def plain(obj, keep_nonfinite: bool = False):
    """A JSON-ready copy: dataclasses as dicts, numpy scalars and arrays as Python.

    Non-finite floats become None (NaN) and ``"inf"`` / ``"-inf"`` for strict JSON; with
    ``keep_nonfinite`` they stay floats (Python's json writes and reads them back exactly:
    the sweep records, compared bit for bit).
    """
    import dataclasses
    import math

    import numpy as np

    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        obj = dataclasses.asdict(obj)
    if isinstance(obj, dict):
        return {str(k): plain(v, keep_nonfinite) for k, v in obj.items()}
    if isinstance(obj, list | tuple | np.ndarray):
        return [plain(v, keep_nonfinite) for v in obj]
    if isinstance(obj, np.generic):
        obj = obj.item()
    if isinstance(obj, float) and not keep_nonfinite and not math.isfinite(obj):
        return None if math.isnan(obj) else ("inf" if obj > 0 else "-inf")
    return obj
