"""Run a sweep into a folder: reuse the stored points, compute the missing ones, summarise.

``DIR/records/<key>.json`` holds one record per point (written atomically as each point
finishes); ``DIR/summary.csv``, ``summary.nc``, ``scores.csv``, ``figures/*.png``,
``report.md``, ``report.html``, ``sweep.toml`` and ``sweep.json`` (what was run, where,
how long, the counts and the versions) are rewritten at the end of every run, also an
interrupted one.  Running the same sweep again computes only what is missing.
"""

from __future__ import annotations

import datetime as _dt
import logging
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from .._signals import held, reason, signal_of
from .executors import DEFAULT_SCHEDULER_TIMEOUT, Task, make_executor
from .records import RecordStore
from .spec import Sweep
from .summary import figures, point_rows, score_rows, to_csv, to_dataset

__all__ = ["SweepFailed", "SweepInterrupted", "SweepResult", "run_sweep"]

log = logging.getLogger(__name__)

#: Rows of the point table in the report pages (summary.csv has them all).
_TABLE_ROWS = 500


class SweepFailed(Exception):
    """Points of a sweep that had to succeed failed (their errors are in the records)."""


class SweepInterrupted(Exception):
    """Ctrl-C (or SIGTERM, SIGHUP: compare._signals) during a sweep: the finished points
    are stored, the summaries written.

    Attributes
    ----------
    result : SweepResult
        What was stored when the sweep stopped.
    signum : int
        The signal that stopped it (SIGINT for Ctrl-C or a plain ``KeyboardInterrupt``).
    """

    def __init__(self, result: SweepResult, signum: int = signal.SIGINT):
        self.result, self.signum = result, int(signum)
        super().__init__(f"{reason(self.signum)}: {result.stored} of {result.unique} points "
                         f"stored in {result.out}; run the same command again to resume")


@dataclass(frozen=True, eq=False)
class SweepResult:
    """What a sweep run found and did.

    Attributes
    ----------
    sweep : Sweep
    out : pathlib.Path or None
        The output folder (None: nothing written).
    records : dict
        Point key -> stored record (only the points that have one).
    computed, reused, failed, reruns : int
        Points computed in this run, found stored, recorded as failed (this run or
        before), and started again after their worker died.
    corrupt : list of (key, why)
        Stored records found unusable and computed again.
    interrupted : bool
    executor : str
    seconds : float
        Wall time of this run.
    paths : list of pathlib.Path
        The summary files written.
    """

    sweep: Sweep
    out: Path | None
    records: dict
    computed: int = 0
    reused: int = 0
    failed: int = 0
    reruns: int = 0
    corrupt: list = field(default_factory=list)
    interrupted: bool = False
    executor: str = ""
    seconds: float = 0.0
    paths: list = field(default_factory=list)

    def __repr__(self) -> str:
        return (f"<SweepResult {self.sweep.name}: {self.stored} of {self.unique} points stored "
                f"({self.computed} computed, {self.reused} reused, {self.failed} failed), "
                f"{self.executor or 'no executor'}, {self.seconds:.3g} s>")

    def _repr_html_(self) -> str:
        from .._repr import table

        rows = self.rows
        keys = [k for k in (rows[0] if rows else {}) if k not in ("key", "error")]
        status = table(f"SweepResult {self.sweep.name}", [
            ("axes", ", ".join(f"{a} ({len(v)})" for a, v in self.sweep.axes.items())),
            ("points", f"{self.stored} of {self.unique} stored"),
            ("this run", f"{self.computed} computed, {self.reused} reused, {self.failed} "
                         f"failed, {self.seconds:.3g} s on {self.executor or '-'}")])
        return status + (table("points", [[r.get(k) for k in keys] for r in rows], keys)
                         if rows else "")

    @property
    def points(self):
        return self.sweep.points()

    @property
    def unique(self) -> int:
        return len({pt.key for pt in self.points})

    @property
    def stored(self) -> int:
        return len(self.records)

    @property
    def rows(self) -> list[dict]:
        """The tidy point table (what ``summary.csv`` holds)."""
        return point_rows(self.points, self.records, self.sweep.columns)

    @property
    def score_rows(self) -> list[dict]:
        """The tidy score table (what ``scores.csv`` holds)."""
        return score_rows(self.points, self.records, self.sweep.columns)

    def to_xarray(self):
        """The point table as an ``xarray.Dataset`` (what ``summary.nc`` holds), with the
        CF-style attributes of :func:`compare.netcdf.describe_summary`."""
        from ..netcdf import describe_summary

        ds = to_dataset(self.rows, list(self.sweep.columns.values()),
                        grid=self.sweep.mode == "grid", attrs=self._attrs(),
                        scores=self.score_rows)
        return describe_summary(ds)

    def manifest(self) -> dict:
        from .._io import versions

        return {"name": self.sweep.name, "description": self.sweep.description,
                "source": self.sweep.source, "mode": self.sweep.mode,
                "axes": {a: list(v) for a, v in self.sweep.axes.items()},
                "points": len(self.points), "unique": self.unique, "stored": self.stored,
                "computed": self.computed, "reused": self.reused, "failed": self.failed,
                "reruns": self.reruns, "interrupted": self.interrupted,
                "corrupt": [{"key": k, "why": w} for k, w in self.corrupt],
                "executor": self.executor, "seconds": self.seconds,
                "written": _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds"),
                "versions": versions()}

    def _attrs(self) -> dict:
        from ..netcdf import flatten, global_attrs

        m = self.manifest()
        return {**global_attrs(f"hertzshock sweep {self.sweep.name}"),
                "sweep_name": self.sweep.name, "sweep_toml": self.sweep.to_toml(),
                **flatten({k: v for k, v in m.items() if k not in ("versions", "written")},
                          "manifest"),
                **flatten(m["versions"], "version")}

    def write(self, out=None) -> list[Path]:
        """Write the summaries, figures and report into ``out`` (default: ``self.out``)."""
        import json

        from .._io import plain
        from ..document import Heading, Image, Items, Table, Text
        from ..report import _dict_table, _fmt, _png, _write_all

        out = Path(out if out is not None else self.out)
        rows, srows = self.rows, self.score_rows
        manifest = self.manifest()
        files = {"summary.csv": to_csv(rows),
                 "summary.nc": lambda path: self.to_xarray().to_netcdf(path, engine="scipy"),
                 "sweep.toml": self.sweep.to_toml(),
                 "sweep.json": json.dumps(plain(manifest), indent=2, default=str,
                                          allow_nan=False) + "\n"}
        if srows:
            files["scores.csv"] = to_csv(srows)
        images, blocks = {}, [Heading(f"hertzshock sweep: {self.sweep.name}", 1)]
        if self.sweep.description:
            blocks.append(Text(self.sweep.description))
        status = (f"{self.stored} of {self.unique} points stored ({self.computed} computed in "
                  f"this run, {self.reused} reused, {self.failed} failed"
                  + (", interrupted" if self.interrupted else "") + f"); executor: "
                  f"{self.executor}; {self.seconds:.1f} s.")
        blocks += [Text(status), Text("Tables: [summary.csv](summary.csv), "
                                      "[summary.nc](summary.nc)"
                                      + (", [scores.csv](scores.csv)" if srows else "")
                                      + "; the sweep: [sweep.toml](sweep.toml).")]
        for name, (fig, caption) in figures(rows, srows, list(self.sweep.columns.values()),
                                            title=f"sweep {self.sweep.name}").items():
            images[name] = _png(fig)
            blocks.append(Image(name, caption))
        errors = [f"point {r['point']}: {r['error']}" for r in rows if r["error"]]
        if errors:
            blocks += [Heading("Failed points"), Items(tuple(errors))]
        keys = [k for k in rows[0] if k not in ("key",)] if rows else []
        shown = rows[:_TABLE_ROWS]
        blocks += [Heading("Points"),
                   Table(tuple(keys), tuple(tuple(_fmt(r.get(k)) for k in keys)
                                            for r in shown))]
        if len(rows) > len(shown):
            blocks.append(Text(f"The first {len(shown)} of {len(rows)} points; all of them "
                               "are in summary.csv."))
        blocks += _dict_table("Versions", manifest["versions"], ("package", "version"))
        return _write_all(out, blocks, images, files, f"hertzshock sweep: {self.sweep.name}",
                          keep=("records",), kind="sweep")


def _record(point, payload) -> dict:
    return {"key": point.key, "values": point.values, "scene": point.scene.to_toml(),
            **payload}


def _cost(point) -> float:
    """The point's estimated wall time (:func:`compare.cost.estimate`), to order the work
    (longest first); 0 when the point cannot be planned (it will fail, and say why, when
    it runs).  A point over its budget refuses the whole sweep before anything runs."""
    from ..cost import BudgetError, estimate
    from ..plan import plan

    try:
        pl = plan(point.scene)
    except BudgetError as exc:
        raise BudgetError(f"point {point.index} ({point.scene.name}): {exc}") from None
    except Exception:  # noqa: BLE001 - the point's own run reports the error
        return 0.0
    return estimate(pl).seconds


def _usable(rec, retry_failed) -> bool:
    if rec["status"] == "ok":
        return True
    return not (retry_failed or (rec.get("error") or {}).get("retry"))


def run_sweep(sweep: Sweep | str, out, *, workers: int | None = None,
              scheduler: str | None = None, retry_failed: bool = False,
              progress: bool = False, on_record=None, executor=None,
              scheduler_timeout: float = DEFAULT_SCHEDULER_TIMEOUT) -> SweepResult:
    """Run ``sweep`` into the folder ``out``; the :class:`SweepResult`.

    Parameters
    ----------
    sweep : Sweep or str
        A sweep, or a sweep file / scene with ``[sweep]`` / built-in name.
    out : str or os.PathLike
        The folder: records in ``out/records``, summaries beside them.
    workers : int, optional
        Processes; 1 runs here, in this process.  Default: the cores.
    scheduler : str, optional
        ``"local"`` (a Dask LocalCluster) or a Dask scheduler address; default: a local
        process pool.
    retry_failed : bool
        Compute again the points stored as failed (a point whose worker died is always
        tried again).
    progress : bool
        A progress bar over points, with the time left, on stderr.
    on_record : callable, optional
        Called with each new record after it is stored.
    executor : Serial, Pool or Dask, optional
        An executor object instead of ``workers`` and ``scheduler``.
    scheduler_timeout : float
        Seconds to try reaching a ``scheduler`` address (default 10); an address that
        does not answer as a Dask scheduler in that time is refused (``ValueError``)
        before anything runs.

    Raises
    ------
    SweepInterrupted
        On Ctrl-C (or SIGTERM, SIGHUP under the command line), after the summaries of
        the stored points are written.
    ValueError
        A ``records`` entry that is not a folder, or a scheduler that cannot be reached.
    """
    if not isinstance(sweep, Sweep):
        sweep = Sweep.load(sweep)
    start = time.perf_counter()
    out = Path(out)
    from .._io import check_folder

    unique, records, todo, corrupt = {}, {}, [], []
    computed = reused = 0
    interrupted = bar = jobs = None
    try:  # from here on a stop (Ctrl-C, SIGTERM, SIGHUP) still writes the summaries
        with held():  # a stop waits for the records to be read: the summaries count all
            check_folder(out, "sweep", keep=("records",))  # before any record is written
            store = RecordStore(out)
            store.check()
            if executor is None:
                executor = make_executor(workers, scheduler, timeout=scheduler_timeout)
            for pt in sweep.points():
                unique.setdefault(pt.key, pt)
            records, todo, corrupt = _read_stored(store, unique, retry_failed)
            reused = len(records)
        prepare = getattr(executor, "prepare", None)
        if prepare is not None and todo:
            prepare()  # a scheduler that cannot be reached is refused before the bar

        from tqdm.auto import tqdm

        bar = tqdm(total=len(unique), initial=reused, unit="point", desc=sweep.name,
                   disable=not progress, file=sys.stderr, dynamic_ncols=True)
        with held():  # the estimates import and may compile: a stop there is not lost
            todo.sort(key=_cost, reverse=True)  # longest first: the last points end together
        jobs = executor.run([Task(pt.key, pt.scene.to_toml(), pt.scene.name) for pt in todo])
        for key, payload in jobs:
            rec = _record(unique[key], payload)
            with held():  # a stop signal waits for the record to be on disk
                store.write(rec)
                records[key] = rec
                computed += 1
            bar.update()
            if on_record is not None:
                on_record(rec)
    except KeyboardInterrupt as exc:  # Ctrl-C, or SIGTERM / SIGHUP (compare._signals)
        interrupted = exc
    finally:
        if jobs is not None:
            jobs.close()
        if bar is not None:
            bar.close()
    failed = sum(rec["status"] != "ok" for rec in records.values())
    result = SweepResult(sweep=sweep, out=out, records=records, computed=computed,
                         reused=reused, failed=failed, reruns=executor.reruns,
                         corrupt=corrupt, interrupted=interrupted is not None,
                         executor=executor.description,
                         seconds=time.perf_counter() - start)
    paths = []
    try:
        with held():  # the summaries agree with the records: a signal waits for them
            paths = result.write(out)
    except KeyboardInterrupt as exc:  # came while they were written (held: complete)
        if interrupted is None:
            interrupted = exc
    result.paths.extend(paths)
    if interrupted is not None:
        raise SweepInterrupted(result, signal_of(interrupted))
    return result


def _read_stored(store: RecordStore, unique: dict, retry_failed: bool):
    """The stored records that can be used, the points to compute, and the bad records
    found (key, why): each is computed again, its entry cleared (:meth:`RecordStore.discard`)."""
    records, todo, corrupt = {}, [], []
    for key, pt in unique.items():
        rec, why = store.read(key)
        if rec is not None and _usable(rec, retry_failed):
            records[key] = rec
            continue
        if why is not None:
            moved = store.discard(key)
            if moved is not None:
                why = f"{why}; moved aside to {moved}"
                log.warning("sweep record %s: %s; its point is computed again",
                            store.path(key), why)
            corrupt.append((key, why))
        todo.append(pt)
    return records, todo, corrupt
