"""Stop signals: SIGTERM and SIGHUP stop a command the way Ctrl-C (SIGINT) does.

Batch schedulers (Slurm, Kubernetes, systemd) stop a job with SIGTERM first, a closed
terminal sends SIGHUP: the command line treats the three alike (docs/robustness.md,
"Signals"). While :func:`stopping` is active, each raises :class:`Stopped` (a
``KeyboardInterrupt``) in the main thread wherever it runs, so every ``finally`` and
every handler of an interrupt runs: finished work is kept, a sweep writes its
summaries, staging folders and locks are removed. Outside it (while the entry point
imports, and after it returns), :func:`early` makes a signal end the process at once in
one line, with the same exit code: nothing has started, or everything has ended.

Exit codes follow the shell's convention, 128 + the signal's number: 130 (SIGINT), 143
(SIGTERM), 129 (SIGHUP). A signal ignored when the process started (``SIG_IGN``
inherited: a background job of a non-interactive shell, ``nohup``) stays ignored.

:func:`held` lets a short step finish before the stop (a record on disk, the summaries
that must agree with the records). A stop raised where Python cannot propagate it (a
callback from C, a ``__del__``: "Exception ignored") is raised again at once, not lost.

:func:`quiet_children` starts helper processes (pool workers, Dask's, the reaper) with
SIGINT and SIGHUP blocked: a terminal sends those to its whole process group, and they
are the sweep's to handle (it stops its workers itself), not the workers'.

This module imports nothing but the standard library's ``os``, ``signal``, ``sys`` and
``threading``: the entry point imports it before anything else.
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading

__all__ = ["STOP_SIGNALS", "Stopped", "early", "exit_code", "finish", "held", "is_entry",
           "quiet_children", "reason", "signal_of", "stopping"]

#: The signals that stop a command (SIGHUP where the platform has it).
STOP_SIGNALS: tuple[int, ...] = tuple(
    getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name))
#: The signals a terminal sends to its whole foreground process group; helper
#: processes start with them blocked (:func:`quiet_children`).
_GROUP_SIGNALS = frozenset(s for s in STOP_SIGNALS if s != signal.SIGTERM)
#: The name of the program, in the line printed when a signal ends it.
PROG = "hertzshock"


class Stopped(KeyboardInterrupt):
    """A stop signal was received (SIGINT, SIGTERM or SIGHUP).

    A ``KeyboardInterrupt``, so that code which stops cleanly on Ctrl-C stops the same
    way on the other two.

    Parameters
    ----------
    signum : int
        The signal's number.
    """

    def __init__(self, signum: int):
        self.signum = int(signum)
        super().__init__(signal.Signals(self.signum).name)


def signal_of(exc: BaseException) -> int:
    """The signal behind an interrupt: its ``signum``, SIGINT for a plain
    ``KeyboardInterrupt`` (Python's own handler, or one raised by code)."""
    return int(getattr(exc, "signum", signal.SIGINT))


def exit_code(exc_or_signum: BaseException | int) -> int:
    """128 + the signal's number: 130 for SIGINT, 143 for SIGTERM, 129 for SIGHUP."""
    signum = (exc_or_signum if isinstance(exc_or_signum, int)
              else signal_of(exc_or_signum))
    return 128 + int(signum)


def reason(exc_or_signum: BaseException | int) -> str:
    """What stopped the command, as the one line says it: ``"interrupted"`` (SIGINT,
    the words of Ctrl-C ever since) or ``"stopped by SIGTERM"``."""
    signum = (exc_or_signum if isinstance(exc_or_signum, int)
              else signal_of(exc_or_signum))
    if signum == signal.SIGINT:
        return "interrupted"
    return f"stopped by {signal.Signals(signum).name}"


def _in_main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


def _install(handler) -> dict:
    """Put ``handler`` on every stop signal not ignored at start; the previous ones."""
    saved = {}
    if not _in_main_thread():  # signal.signal works in the main thread only
        return saved
    for signum in STOP_SIGNALS:
        previous = signal.getsignal(signum)
        if previous is signal.SIG_IGN:  # inherited ignored (or ignored by the caller)
            continue
        signal.signal(signum, handler)
        saved[signum] = previous
    return saved


def _restore(saved: dict) -> None:
    for signum, previous in saved.items():
        # None: a handler installed outside Python, which cannot be put back
        signal.signal(signum, signal.SIG_DFL if previous is None else previous)


def _raise(signum, frame):
    raise Stopped(signum)


def _exit_now(signum, frame):
    """End the process now, in one line: nothing is running that could be cleaned up."""
    with contextlib.suppress(Exception):  # what was printed before stays printed
        sys.stdout.flush()
    with contextlib.suppress(OSError):
        os.write(2, f"{PROG}: {reason(signum)}\n".encode())
    os._exit(exit_code(signum))


def is_entry(module_name: str, depth: int = 1) -> bool:
    """Whether the module ``module_name`` being imported is this program's entry point:
    run as ``python -m`` (``"__main__"``), or imported by the main program's own code
    (the module run as the main one) when that is the ``hertzshock`` console script.  Not in
    a worker process of multiprocessing, which runs the parent's program again under
    the name ``"__mp_main__"`` (and with the parent's ``sys.argv``); not for a test or a
    library importing it.  ``depth``: the frames between this call and the module's
    code."""
    if module_name == "__main__":
        return True
    if os.path.basename(sys.argv[0] if sys.argv else "") not in (PROG, f"{PROG}.exe"):
        return False
    frame = sys._getframe(depth + 1).f_back  # the module's code -> the import machinery
    while frame is not None and (frame.f_code.co_filename.startswith("<frozen ")
                                 or frame.f_globals.get("__name__", "").startswith(
                                     ("importlib", "compare"))):
        frame = frame.f_back
    return frame is not None and frame.f_globals.get("__name__") == "__main__"


def early(module_name: str) -> bool:
    """At the top of the entry point's module, before its other imports: when it is the
    program's entry (:func:`is_entry`), a stop signal ends the process at once, in one
    line and with its exit code, until :func:`stopping` takes over; True if installed.
    Any other importer (a test, a library) is left alone."""
    if not is_entry(module_name, depth=2):
        return False
    return bool(_install(_exit_now))


@contextlib.contextmanager
def stopping():
    """Within the block, SIGINT, SIGTERM and SIGHUP raise :class:`Stopped` in the main
    thread (those not ignored at start); the previous handlers are put back after it.

    A no-op outside the main thread (where Python cannot set handlers)."""
    saved = _install(_raise)
    hook = sys.unraisablehook
    if saved:
        sys.unraisablehook = _unraisable(hook)
    try:
        yield
    finally:
        if saved:
            sys.unraisablehook = hook
        _restore(saved)


def _unraisable(previous):
    """A ``sys.unraisablehook`` that does not let a stop be swallowed: an exception in a
    callback from C (a ctypes callback such as numba's compiler's), a ``__del__`` or a
    weakref callback cannot propagate, Python prints "Exception ignored" and goes on.
    A :class:`Stopped` (or KeyboardInterrupt) that met this fate is not printed but
    signalled again, so that it is raised where it can propagate."""
    import _thread

    def hook(unraisable):
        exc = unraisable.exc_value
        if isinstance(exc, KeyboardInterrupt):
            _thread.interrupt_main(signal_of(exc))  # runs the handler again, soon
            return
        previous(unraisable)

    return hook


def finish() -> None:
    """Once a stop has been handled (its line printed, or about to be), any further stop
    signal ends the process at once instead of interrupting what is left to do (the
    return, the interpreter's exit): no second line, no traceback. A no-op outside the
    main thread and where no handler of :func:`stopping` is active."""
    if not _in_main_thread():
        return
    for signum in STOP_SIGNALS:
        if signal.getsignal(signum) is _raise:
            signal.signal(signum, _exit_now)


@contextlib.contextmanager
def held():
    """Within the block, a stop signal is noted, not raised: the block completes (a
    record, a sweep's summaries: seconds at most), then :class:`Stopped` is raised for
    the first signal noted. Only the handlers that would raise are held (those of
    :func:`stopping`, and Python's own for SIGINT); a no-op outside the main thread."""
    noted: list[int] = []
    saved = {}
    if _in_main_thread():
        for signum in STOP_SIGNALS:
            previous = signal.getsignal(signum)
            if previous is _raise or previous is signal.default_int_handler:
                saved[signum] = previous
                signal.signal(signum, lambda n, frame: noted.append(n))
    try:
        yield
    finally:
        _restore(saved)
    if noted:
        raise Stopped(noted[0])


@contextlib.contextmanager
def quiet_children():
    """Within the block, this thread blocks SIGINT and SIGHUP, so that the processes (and
    threads) it starts inherit them blocked; a signal that arrives meanwhile is delivered
    when the block ends (not lost). SIGTERM stays deliverable everywhere: it is how the
    workers are stopped."""
    blocked = signal.pthread_sigmask(signal.SIG_BLOCK, _GROUP_SIGNALS)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, blocked)
