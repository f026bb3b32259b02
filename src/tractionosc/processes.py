"""Work in other processes: a worker that ends with its parent, and a second process for a list of jobs.

:func:`end_with_parent` is the initializer of every worker we start (the sweeps' pools, the report's second
process). :class:`SecondProcess` runs jobs — ``(module, function, args)``, each a module-level function found
by name — one after the other in a spawned interpreter while the caller works on, and hands back each result
when asked for it, in any order; a job may send progress messages (:func:`send`) that the caller's ``on_message``
receives as they come (from a thread of the caller's). Its compiled code is shared with the caller through
numba's on-disk cache, not through memory (spawned, not forked: a fork of a process that runs a progress
display's thread can inherit a held lock).

Ending: the caller's Ctrl-C or SIGTERM ends the second process too (:meth:`SecondProcess.close`, called by
``with``; the process is started with SIGINT blocked, so a Ctrl-C at the terminal reaches only the caller,
which then ends it; a SIGKILL of the caller ends it by :func:`end_with_parent`). An exception in a job is
raised again by :meth:`SecondProcess.result` of that job; the process dying (killed, out of memory) is a
``RuntimeError`` naming its exit status.
"""

from __future__ import annotations

import importlib
import multiprocessing as mp
import queue as queue_mod
import signal
import threading
from typing import Any, Callable, Sequence

#: Seconds between checks that the second process is still alive while waiting for a result.
POLL = 0.25

_outbox = None  # in the second process: the queue that messages and results travel on


def end_with_parent() -> None:
    """A worker's initializer: on Linux, have the kernel kill the worker when the process that started it dies
    (``prctl(PR_SET_PDEATHSIG, SIGKILL)``), so that a SIGKILL of the parent leaves no worker computing on;
    elsewhere nothing (the pool's own shutdown ends them)."""
    import ctypes
    import os
    import sys

    if not sys.platform.startswith("linux"):
        return
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):
        return
    if os.getppid() == 1:  # the parent died before the call: end now
        os._exit(1)


def send(message: Any) -> None:
    """From a job in the second process: hand ``message`` to the caller's ``on_message``; elsewhere nothing."""
    if _outbox is not None:
        _outbox.put(("message", None, message))


def _serve(jobs: Sequence[tuple[str, str, tuple]], outbox) -> None:
    global _outbox
    end_with_parent()
    _outbox = outbox
    for key, (module, function, args) in enumerate(jobs):
        try:
            value = getattr(importlib.import_module(module), function)(*args)
        except Exception as exc:  # handed to the caller, raised there
            try:
                outbox.put(("error", key, exc))
            except Exception:  # an exception that does not pickle
                outbox.put(("error", key, RuntimeError(f"{type(exc).__name__}: {exc}")))
            return
        outbox.put(("result", key, value))


class SecondProcess:
    """Run ``jobs`` in a second, spawned process, in order; ``result(k)`` is the k-th job's value.

    A thread of the caller's reads what the process sends as it comes, so ``on_message`` is called from that
    thread (one call at a time), while the caller computes."""

    def __init__(self, jobs: Sequence[tuple[str, str, tuple]],
                 on_message: Callable[[Any], None] | None = None) -> None:
        ctx = mp.get_context("spawn")
        self._inbox = ctx.Queue()
        self._results: dict[int, Any] = {}
        self._errors: dict[int, BaseException] = {}
        self._arrived = threading.Condition()
        self._closing = False
        self._on_message = on_message
        # not a daemon: a job may start processes of its own (the design maps' pool); close() ends it
        self._process = ctx.Process(target=_serve, args=(list(jobs), self._inbox), daemon=False,
                                    name="tractionosc-second")
        blocked = hasattr(signal, "pthread_sigmask")
        if blocked:  # inherited through the spawn's exec: a terminal's Ctrl-C is the caller's to answer
            old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        try:
            self._process.start()
        finally:
            if blocked:
                signal.pthread_sigmask(signal.SIG_SETMASK, old)
        self._reader = threading.Thread(target=self._read, name="tractionosc-second-reader", daemon=True)
        self._reader.start()

    def __enter__(self) -> "SecondProcess":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _read(self) -> None:
        """The reader thread: every message handled, every result stored, until the process ends."""
        try:
            while not self._closing:
                try:
                    kind, key, value = self._inbox.get(timeout=POLL)
                except queue_mod.Empty:
                    if self._process.is_alive():
                        continue
                    try:  # what it sent just before it ended
                        kind, key, value = self._inbox.get(timeout=POLL)
                    except queue_mod.Empty:
                        break
                except (EOFError, OSError):  # the queue closed under us: closing
                    break
                if kind == "message":
                    if self._on_message is not None:
                        self._on_message(value)
                    continue
                with self._arrived:
                    (self._results if kind == "result" else self._errors)[key] = value
                    self._arrived.notify_all()
        except Exception as exc:  # the caller's on_message raised: raised again by result()
            with self._arrived:
                self._errors[-1] = exc
        finally:
            with self._arrived:
                self._closing = True
                self._arrived.notify_all()

    def result(self, key: int) -> Any:
        """The value of job ``key``, waiting for it; its exception raised again if it raised one (or the first
        exception of a job before it: the later jobs do not run)."""
        with self._arrived:
            while key not in self._results:
                if self._errors:
                    raise self._errors.get(key) or next(iter(self._errors.values()))
                if self._closing:
                    raise RuntimeError(f"the second process ended (exit status {self._process.exitcode}) before "
                                       f"job {key} returned")
                self._arrived.wait(POLL)
            return self._results.pop(key)

    def close(self) -> None:
        """End the second process (at once if it is still working), its reader and its queue."""
        if self._process.is_alive():
            self._process.terminate()
        self._process.join(timeout=10)
        if self._process.is_alive():
            self._process.kill()
            self._process.join()
        self._closing = True
        self._reader.join(timeout=10)
        self._inbox.close()
        self._inbox.cancel_join_thread()
