"""Where sweep points run: in this process, in a local process pool, or on Dask distributed.

Every executor has ``run(tasks)``, a generator of ``(key, payload)`` in completion order,
``payload`` being what :func:`~.compute.compute` returned, or an error payload when the
infrastructure failed the point (its ``error["retry"]`` is true: a later run tries again).
Closing the generator early, or an interrupt while it waits, stops the workers: no
point keeps running after the sweep returns.

* :class:`Serial`: one point after the other, here (``workers = 1``).
* :class:`Pool`: ``concurrent.futures.ProcessPoolExecutor`` on the ``forkserver``
  context, at most ``workers`` points in flight.  A worker that dies (killed, out of
  memory) breaks the pool; the points it had in flight are run again in a new pool, up to
  :data:`MAX_ATTEMPTS` times each.
* :class:`Dask`: a ``distributed.Client`` on a scheduler address, or on a
  ``LocalCluster`` it starts (``"local"``).  Dask's scheduler reruns the tasks of a dead
  worker itself (``distributed.scheduler.allowed-failures``); a task that kills too many
  workers comes back as ``KilledWorker`` and is recorded as failed.

Workers ignore SIGINT and SIGHUP (they start with both blocked:
:func:`compare._signals.quiet_children`), which a terminal sends to its whole process
group: Ctrl-C, SIGTERM or SIGHUP reach the client, which stops them (SIGTERM, then
SIGKILL after :data:`STOP_SECONDS`) and keeps what is stored.
No orphans: while a pool or a Dask client runs, a small :func:`reaper` process kills
every process the sweep started (workers, fork server, resource tracker, Dask's workers,
also those still starting up) within a second of the sweep's death, SIGKILL included;
and every running worker watches the sweep's process itself (:func:`watch_parent`: a
pidfd, else polling, plus the kernel's parent-death signal).
"""

from __future__ import annotations

import contextlib
import ctypes
import logging
import os
import select
import signal
import threading
import time
from collections import deque
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass

from .._checks import integer, positive
from .._io import pid_alive as _alive
from .._signals import held, quiet_children
from .compute import compute

__all__ = ["DEFAULT_SCHEDULER_TIMEOUT", "MAX_ATTEMPTS", "REAP_SECONDS", "STOP_SECONDS",
           "WATCH_SECONDS", "Dask", "Pool", "Serial", "Task", "make_executor", "reaper",
           "watch_parent"]

#: How many times a point whose worker died is started before it is recorded as failed.
MAX_ATTEMPTS = 3
#: Seconds to reach a Dask scheduler address (``--scheduler-timeout``).
DEFAULT_SCHEDULER_TIMEOUT = 10.0
#: How long a stopped pool worker has to exit after SIGTERM before it is killed (seconds).
STOP_SECONDS = 0.5
#: The workers' environment: one thread each (the numerical libraries must not
#: oversubscribe the cores), and no progress bars of their own (the sweep has one).
_WORKER_ENV = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
               "MKL_NUM_THREADS": "1", "NUMBA_NUM_THREADS": "1", "TQDM_DISABLE": "1"}


#: A LocalCluster's workers run long numerical tasks: the statistical profiler (a stack
#: sample every 10 ms) and the 20 ms event-loop tick cost them 30 % of their time on
#: these machines, measured (benchmarks/sweep_bench.py); the workers inherit the settings.
#: Saturation 1: a worker holds only the task it runs, the rest wait at the scheduler,
#: so the long points at a sweep's end are not queued behind each other on one worker.
_LOCAL_DASK_CONFIG = {"distributed.worker.profile.enabled": False,
                      "distributed.admin.tick.interval": "1s",
                      "distributed.scheduler.worker-saturation": 1.0}
#: Imported once in the fork server, so every worker starts with them loaded.
_PRELOAD = ["compare.sweeps.compute", "compare.run", "compare.scene", "lattice", "continuum"]


@dataclass(frozen=True)
class Task:
    """A point to compute: its content key, its resolved scene TOML and a label."""

    key: str
    toml: str
    label: str = "sweep point"


def _infrastructure_error(kind: str, message: str) -> dict:
    return {"status": "error", "result": None, "seconds": None, "worker": None,
            "versions": None, "error": {"type": kind, "message": message, "retry": True}}


class Serial:
    """Run the points one after the other in this process."""

    workers = 1
    description = "serial (this process)"

    def __init__(self):
        self.reruns = 0

    def run(self, tasks):
        for task in tasks:
            yield task.key, compute(task.toml, task.label)


#: How often a worker without a pidfd checks that the sweep's process is alive (seconds).
WATCH_SECONDS = 0.5
_PR_SET_PDEATHSIG = 1


def watch_parent(pid: int) -> None:
    """End this process when the process ``pid`` (the sweep's) ends, however it ends.

    The kernel's parent-death signal (SIGKILL when the direct parent exits: the sweep
    itself, or the fork server) and a daemon thread that waits on a pidfd of ``pid``
    (or, without pidfds, checks it every :data:`WATCH_SECONDS`) and calls ``os._exit``.
    """
    with contextlib.suppress(OSError, AttributeError):
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0)
    if not _alive(pid):
        os._exit(1)

    def wait():
        try:
            fd = os.pidfd_open(pid)
        except (OSError, AttributeError):
            fd = None
        while True:
            if fd is not None:
                select.select([fd], [], [])  # readable once the process has exited
                os._exit(1)
            threading.Event().wait(WATCH_SECONDS)
            if not _alive(pid):
                os._exit(1)

    threading.Thread(target=wait, name="hertzshock-watch-parent", daemon=True).start()


#: The reaper: a small process that outlives the sweep's and kills what it started. It
#: scans /proc every REAP_SECONDS for the sweep's descendants (PID and start time), and
#: once the sweep's process is gone (its own parent changed) it kills the last ones seen.
REAP_SECONDS = 0.25
_REAPER = r"""
import os, signal, sys, time
parent, period = int(sys.argv[1]), float(sys.argv[2])
def table():
    rows = {}
    for e in os.listdir("/proc"):
        if e.isdigit():
            try:
                with open(f"/proc/{e}/stat") as f:
                    st = f.read()
            except OSError:
                continue
            rest = st[st.rindex(")") + 2:].split()
            rows[int(e)] = (int(rest[1]), rest[19])
    return rows
known = {}
while os.getppid() == parent:
    rows = table()
    tree, grew = {parent}, True
    while grew:
        grew = False
        for pid, (ppid, start) in rows.items():
            if ppid in tree and pid not in tree and pid != os.getpid():
                tree.add(pid)
                known[pid] = start
                grew = True
    known = {pid: start for pid, start in known.items() if pid in rows}
    time.sleep(period)
rows = table()
for pid, start in known.items():
    if pid in rows and rows[pid][1] == start:
        try:
            os.kill(pid, signal.SIGKILL)
        except OSError:
            pass
"""


@contextlib.contextmanager
def reaper():
    """Within the block, a process that kills every process this one started (pool
    workers, the fork server, the resource tracker, Dask's) if this one dies first,
    SIGKILL included; stopped at the end of the block."""
    import subprocess
    import sys

    with quiet_children():  # a Ctrl-C to the terminal's group is the sweep's, not its
        proc = subprocess.Popen([sys.executable, "-S", "-c", _REAPER, str(os.getpid()),
                                 str(REAP_SECONDS)], stdin=subprocess.DEVNULL,
                                close_fds=True, start_new_session=False)
    try:
        yield proc
    finally:
        proc.kill()
        proc.wait()


def _quiet_worker() -> None:
    """In a worker process: SIGINT and SIGHUP ignored (the sweep's to handle: blocked
    since the process started), and the progress bars' lock a thread lock.  tqdm's
    default lock is a named semaphore of multiprocessing, which a worker stopped in the
    middle of a point (the sweep ends it) cannot release: the resource tracker would
    then warn of a "leaked semaphore" on stderr at the sweep's exit."""
    import tqdm

    for name in ("SIGINT", "SIGHUP"):
        if hasattr(signal, name) and threading.current_thread() is threading.main_thread():
            signal.signal(getattr(signal, name), signal.SIG_IGN)
    tqdm.tqdm.set_lock(threading.RLock())


def _worker_init(parent: int):
    _quiet_worker()
    watch_parent(parent)


class _Env:
    """Set environment variables for the processes started inside the block."""

    def __init__(self, values):
        self.values, self.saved = values, {}

    def __enter__(self):
        self.saved = {k: os.environ.get(k) for k in self.values}
        os.environ.update({k: v for k, v in self.values.items() if k not in os.environ})

    def __exit__(self, *exc):
        for k, v in self.saved.items():
            if v is None:
                os.environ.pop(k, None)


class Pool:
    """A local pool of ``workers`` processes (default: the cores this process may use)."""

    def __init__(self, workers: int | None = None):
        self.workers = workers or len(os.sched_getaffinity(0))
        self.description = f"process pool ({self.workers} workers)"
        self.reruns = 0

    @staticmethod
    def _context():
        import multiprocessing as mp
        from multiprocessing import forkserver, resource_tracker

        ctx = mp.get_context("forkserver")
        ctx.set_forkserver_preload(_PRELOAD)
        # the workers fork from the server: its environment, and SIGINT and SIGHUP
        # blocked from its first instant (its preload takes seconds: a Ctrl-C then
        # would print its traceback), so in every worker too.  The resource tracker
        # first, on its own: starting it unblocks SIGINT in this thread when done
        with _Env(_WORKER_ENV), quiet_children():
            resource_tracker.ensure_running()
        with _Env(_WORKER_ENV), quiet_children():
            forkserver.ensure_running()
        return ctx

    @staticmethod
    def _stop(executor):
        """Stop the workers now: cancel what waits, end what runs (the records of finished
        points are already on disk)."""
        processes = list((getattr(executor, "_processes", None) or {}).values())
        executor.shutdown(wait=False, cancel_futures=True)
        terminate = getattr(executor, "terminate_workers", None)  # Python >= 3.14
        if terminate is not None:
            terminate()
        else:
            for proc in processes:
                if proc.is_alive():
                    proc.terminate()
        deadline = time.monotonic() + STOP_SECONDS
        for proc in processes:
            proc.join(timeout=max(0.0, deadline - time.monotonic()))
            if proc.is_alive():  # busy in compiled code, or not yet started up
                proc.kill()
                proc.join(timeout=STOP_SECONDS)

    def run(self, tasks):
        with reaper():
            yield from self._run(tasks)

    def _run(self, tasks):
        pending = deque(tasks)
        attempts: dict[str, int] = {}
        while pending:
            executor = ProcessPoolExecutor(self.workers, mp_context=self._context(),
                                           initializer=_worker_init,
                                           initargs=(os.getpid(),))
            running: dict = {}
            broken = False
            try:
                while pending or running:
                    while pending and len(running) < self.workers and not broken:
                        task = pending.popleft()
                        attempts[task.key] = attempts.get(task.key, 0) + 1
                        running[executor.submit(compute, task.toml, task.label)] = task
                    done, _ = wait(running, return_when=FIRST_COMPLETED)
                    for fut in done:
                        task = running.pop(fut)
                        try:
                            payload = fut.result()
                        except BrokenProcessPool:
                            broken = True
                            running[fut] = task
                            continue
                        yield task.key, payload
                    if broken:
                        break
            finally:
                self._stop(executor)
            if broken:  # a worker died: the points in flight run again in a new pool
                for task in running.values():
                    if attempts[task.key] >= MAX_ATTEMPTS:
                        yield task.key, _infrastructure_error(
                            "WorkerDied", f"the worker process died {MAX_ATTEMPTS} times "
                            "while computing this point (killed, or out of memory); run the "
                            "sweep again to retry it, with fewer workers if memory is short")
                    else:
                        self.reruns += 1
                        pending.appendleft(task)


def _watch_plugin(pid: int):
    """A Dask worker plugin running :func:`watch_parent` in every worker process (also
    those restarted later)."""
    from distributed import WorkerPlugin

    class WatchParent(WorkerPlugin):
        def setup(self, worker):
            _quiet_worker()
            watch_parent(pid)

    return WatchParent()


class Dask:
    """Dask distributed: ``scheduler`` is ``"local"`` (start a LocalCluster of ``workers``
    processes, one thread each) or the address of a running scheduler; its workers must
    have hertzshock installed.  The client writes the records: workers need no shared disk.

    ``timeout``: seconds (or a Dask duration such as ``"10s"``) to reach a scheduler
    address.  :meth:`prepare` checks the address before anything runs: a port where
    nothing listens is refused at once, an endpoint that does not answer Dask's
    handshake within ``timeout`` (an HTTP server, say) is refused then; Dask's own
    connect would retry a refused port until its timeout and wait on a silent endpoint
    for ever.
    """

    def __init__(self, scheduler: str = "local", workers: int | None = None,
                 timeout: float | str = DEFAULT_SCHEDULER_TIMEOUT):
        if not isinstance(scheduler, str) or not scheduler:
            raise ValueError(f"`scheduler` must be 'local' or an address like "
                             f"'tcp://host:8786', got {scheduler!r}")
        if isinstance(timeout, str):
            from dask.utils import parse_timedelta

            try:
                seconds = parse_timedelta(timeout, "s")
            except (ValueError, KeyError, TypeError):
                raise ValueError(f"`scheduler_timeout` = {timeout!r} is not allowed; "
                                 "allowed: seconds > 0 (e.g. 10 or '10s')") from None
        else:
            seconds = timeout
        self.scheduler = scheduler
        self.timeout = positive("scheduler_timeout", seconds)
        self.workers = workers or len(os.sched_getaffinity(0))
        where = (f"LocalCluster, {self.workers} workers" if scheduler == "local"
                 else scheduler)
        self.description = f"dask distributed ({where})"
        self.reruns = 0

    def _refuse(self, why: str) -> ValueError:
        return ValueError(f"`--scheduler` {self.scheduler!r}: cannot reach the Dask scheduler "
                          f"({why}); allowed: the address of a running Dask scheduler (start "
                          "one: `dask scheduler`), or 'local'")

    def prepare(self) -> None:
        """Refuse (``ValueError``, one line) a scheduler address that does not answer as a
        Dask scheduler within ``timeout``; nothing to check for ``"local"``."""
        if self.scheduler == "local":
            return
        from distributed.comm.addressing import parse_address, parse_host_port

        deadline = time.monotonic() + self.timeout
        try:
            scheme, loc = parse_address(self.scheduler)
        except ValueError as exc:
            raise self._refuse(f"not an address: {exc}") from None
        if scheme in ("tcp", "tls"):
            import socket

            try:
                host, port = parse_host_port(loc)
                socket.create_connection((host, port), timeout=self.timeout).close()
            except ConnectionRefusedError:
                raise self._refuse("connection refused: nothing listens there") from None
            except TimeoutError:
                raise self._refuse(f"no connection within {self.timeout:g} s") from None
            except (OSError, ValueError) as exc:
                raise self._refuse(getattr(exc, "strerror", None) or str(exc)) from None
        why = _handshake(self.scheduler, max(0.1, deadline - time.monotonic()), self.timeout)
        if why is not None:
            raise self._refuse(why)

    def _client(self):
        from distributed import Client, LocalCluster

        if self.scheduler != "local":
            try:
                return Client(self.scheduler, timeout=self.timeout), None
            except (OSError, TimeoutError) as exc:
                raise self._refuse(str(exc)) from None
        from multiprocessing import resource_tracker

        import dask

        # the resource tracker first, on its own: Dask's first queue would start it
        # from the thread that starts the workers, and starting it unblocks SIGINT in
        # that thread (for every worker started after it)
        with quiet_children():
            resource_tracker.ensure_running()
        client = cluster = None
        try:
            # a stop signal waits for the cluster to be up (seconds), so that it is
            # closed, never left half started; its worker processes (and the threads
            # that start them, restarts too) begin with SIGINT and SIGHUP blocked: a
            # Ctrl-C to the terminal's process group reaches only this process, which
            # stops them quietly
            with held(), _Env(_WORKER_ENV), dask.config.set(_LOCAL_DASK_CONFIG), \
                    quiet_children():
                # no dashboard, and its HTTP server on a free port, not on 8787:
                # concurrent clusters (parallel test runs) must not collide
                cluster = LocalCluster(n_workers=self.workers, threads_per_worker=1,
                                       processes=True, silence_logs=logging.ERROR,
                                       scheduler_kwargs={"dashboard": False,
                                                         "dashboard_address": ":0"})
                client = Client(cluster, timeout=self.timeout)
                # a LocalCluster's worker processes end with this one (SIGKILL included)
                client.register_plugin(_watch_plugin(os.getpid()),
                                       name="hertzshock-watch-parent")
        except BaseException:
            self._stop(client, cluster, (), now=True)
            raise
        return client, cluster

    def run(self, tasks):
        tasks = list(tasks)
        if not tasks:
            return
        with reaper():
            yield from self._run(tasks)

    def _run(self, tasks):
        from distributed import as_completed
        from distributed.scheduler import KilledWorker

        client, cluster = self._client()
        futures = {}
        try:
            for task in tasks:
                fut = client.submit(compute, task.toml, task.label, pure=False,
                                    key=f"hertzshock-point-{task.key[:20]}-{os.urandom(4).hex()}")
                futures[fut] = task
            for fut in as_completed(futures):
                task = futures[fut]
                try:
                    payload = fut.result()
                except KilledWorker as exc:
                    payload = _infrastructure_error(
                        "KilledWorker", f"Dask workers died while computing this point "
                        f"({exc}); run the sweep again to retry it")
                yield task.key, payload
        except BaseException:  # interrupted, or closed early: stop the workers now
            self._stop(client, cluster, futures, now=True)
            raise
        self._stop(client, cluster, futures)

    @staticmethod
    def _stop(client, cluster, futures, now: bool = False) -> None:
        """Cancel what runs, close the client and the cluster, quietly.  ``now``: first
        end a LocalCluster's worker processes (SIGKILL: their points are lost anyway, and
        Dask's graceful close waits seconds for a busy worker), their nannies told not to
        restart them."""
        quiet = logging.getLogger("distributed")
        level = quiet.level
        quiet.setLevel(logging.CRITICAL)  # a worker lost mid-task is no news here
        try:
            if now and cluster is not None:
                for nanny in list(getattr(cluster, "workers", {}).values()):
                    with contextlib.suppress(Exception):
                        nanny.close_gracefully(reason="hertzshock-stop")  # no restart
                    with contextlib.suppress(Exception):
                        if nanny.pid:
                            os.kill(nanny.pid, signal.SIGKILL)
            if client is not None:
                with contextlib.suppress(Exception):
                    client.cancel(list(futures), force=True)
                with contextlib.suppress(Exception):
                    client.close(timeout=STOP_SECONDS * 4)
            if cluster is not None:
                with contextlib.suppress(Exception):
                    cluster.close(timeout=STOP_SECONDS * 4)
        finally:
            quiet.setLevel(level)


def _handshake(address: str, timeout: float, said: float) -> str | None:
    """None if ``address`` completes Dask's handshake within ``timeout`` seconds, else
    why not (``said``: the timeout as the user gave it, for the message).  Run on a
    thread of its own with its own event loop (the caller may have one running), given
    up after ``timeout``: it never keeps the caller waiting longer."""
    import asyncio

    outcome: list[str | None] = []
    late = f"no Dask handshake within {said:g} s: not a Dask scheduler?"

    async def shake():
        from distributed.comm import connect
        from distributed.security import Security

        comm = await connect(address, timeout=timeout,
                             **Security().get_connection_args("client"))
        await comm.close()

    def attempt():
        try:
            asyncio.run(asyncio.wait_for(shake(), timeout))
            outcome.append(None)
        except TimeoutError:
            outcome.append(late)
        except Exception as exc:  # noqa: BLE001 - anything but a handshake is a refusal
            outcome.append(f"not a Dask scheduler: {type(exc).__name__}: "
                           f"{str(exc).splitlines()[0] if str(exc) else ''}".rstrip(": "))

    thread = threading.Thread(target=attempt, name="hertzshock-dask-handshake", daemon=True)
    thread.start()
    thread.join(timeout + 1.0)
    return outcome[0] if outcome else late


def make_executor(workers: int | None = None, scheduler: str | None = None, *,
                  timeout: float | str = DEFAULT_SCHEDULER_TIMEOUT):
    """The executor for ``--workers N`` and ``--scheduler ADDRESS|local``
    (``--scheduler-timeout``: ``timeout``).

    ``scheduler`` given: :class:`Dask`.  Otherwise ``workers == 1``: :class:`Serial`; any
    other ``workers`` (default: the cores): :class:`Pool`.
    """
    if workers is not None:
        workers = integer("workers", workers, 1)
    if scheduler is not None:
        return Dask(scheduler, workers, timeout=timeout)
    if workers == 1:
        return Serial()
    return Pool(workers)
