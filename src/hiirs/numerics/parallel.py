"""Independent tasks on local processes: in this process, or on a pool of worker processes.

Each back end runs an iterable of tasks through a picklable top-level function and hands
every result to ``done`` in the calling process. At most ``2 × workers`` tasks are in
flight at once, so the memory of the calling process stays bounded. An interrupt (or any
error) in the calling process stops the pool at once: its workers are terminated (killed
if they do not stop within a second) and joined, so no process outlives the run. The
workers ignore SIGINT themselves: Ctrl-C in a terminal reaches the whole process group,
and only the calling process acts on it. The sweeps (:mod:`hiirs.sweep.backends`) and
``validate-linear --workers`` run on it.

The workers are forked from a fork server (where the platform has one, else spawned):
it is started once per process with this module and the task's module imported, so a pool
starts in milliseconds instead of each worker importing numpy, scipy and hiirs again. The
fork server keeps the environment and working directory it started with; tasks take paths
and options as arguments, never from either.

Importing this module lets :class:`types.MappingProxyType` (the read-only mappings of
hiirs's results and models) be pickled, as a copy, so that a model can be sent to a worker
and a result back.
"""

from __future__ import annotations

import copyreg
import multiprocessing
import os
import pickle
import sys
import threading
from multiprocessing import forkserver
import signal
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from types import MappingProxyType

__all__ = ["run_serial", "run_pool", "process_context", "worker_pool", "ignore_interrupts", "stop_pool", "Forked",
           "FORK"]

#: whether :class:`Forked` forks (Linux, where ``os.fork`` keeps the loaded libraries usable)
FORK = sys.platform.startswith("linux") and hasattr(os, "fork")


def process_context(preload=()):
    """The multiprocessing context of hiirs's worker processes.

    Parameters
    ----------
    preload : sequence of str, optional
        Modules the fork server imports when it starts (it starts once per process: later
        preloads only apply where it has not started yet); this module always.

    Returns
    -------
    multiprocessing.context.BaseContext
        ``forkserver`` (running) where the platform has it and it starts, else ``spawn``.
    """
    if "forkserver" not in multiprocessing.get_all_start_methods():
        return multiprocessing.get_context("spawn")
    ctx = multiprocessing.get_context("forkserver")
    ctx.set_forkserver_preload([__name__, *preload])
    try:
        forkserver.ensure_running()
    except OSError:   # no Unix socket or no process for it (a restricted sandbox): spawn instead
        return multiprocessing.get_context("spawn")
    return ctx


def worker_pool(workers: int, preload=(), niceness: int = 0) -> ProcessPoolExecutor:
    """A pool of ``workers`` local processes (:func:`process_context`) that leave Ctrl-C to this one.

    Parameters
    ----------
    workers : int
    preload : sequence of str, optional
        Modules the fork server imports (the tasks' modules).
    niceness : int, optional
        Added to each worker's nice value (``os.nice``): work in the background of an
        interactive process yields the cores to it. 0 (the default) leaves it.

    Returns
    -------
    concurrent.futures.ProcessPoolExecutor
        End it with :func:`stop_pool` (at once) or ``shutdown``.
    """
    return ProcessPoolExecutor(max_workers=workers, mp_context=process_context(preload),
                               initializer=ignore_interrupts, initargs=(niceness,))


def _proxy(items: dict) -> MappingProxyType:
    """A read-only mapping of ``items`` (the unpickling of a :class:`types.MappingProxyType`)."""
    return MappingProxyType(items)


copyreg.pickle(MappingProxyType, lambda m: (_proxy, (dict(m),)))


def run_serial(tasks, done: Callable, work: Callable) -> None:
    """Run every task in this process.

    Parameters
    ----------
    tasks : iterable
    done : callable
        Called with the unpacked result of ``work(task)``.
    work : callable
        A picklable top-level function of one task.
    """
    for t in tasks:
        done(*work(t))


def run_pool(tasks, done: Callable, work: Callable, workers: int) -> None:
    """Run the tasks on a pool of ``workers`` local processes (:func:`process_context`).

    Parameters
    ----------
    tasks : iterable
    done : callable
        Called with the unpacked result of each task, as they complete.
    work : callable
        A picklable top-level function of one task.
    workers : int
    """
    ex = worker_pool(workers, [work.__module__])
    try:
        inflight = set()
        it = iter(tasks)
        exhausted = False
        while True:
            while not exhausted and len(inflight) < 2 * workers:
                try:
                    inflight.add(ex.submit(work, next(it)))
                except StopIteration:
                    exhausted = True
            if not inflight:
                break
            finished, inflight = wait(inflight, return_when=FIRST_COMPLETED)
            for fut in finished:
                done(*fut.result())
    except BaseException:
        stop_pool(ex)
        raise
    ex.shutdown(wait=True)


def ignore_interrupts(niceness: int = 0) -> None:
    """A worker's initializer: it leaves SIGINT (Ctrl-C reaches the whole process group) to the
    calling process, which stops it, and adds ``niceness`` to its nice value.

    Parameters
    ----------
    niceness : int, optional
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if niceness:
        os.nice(niceness)


def stop_pool(ex: ProcessPoolExecutor, timeout: float = 1.0) -> None:
    """Terminate and join every worker of a pool, then shut it down and let its queues go.

    The pool's manager thread is joined (it closes the queues once the workers are gone),
    so that the queues' semaphores are released with the pool: otherwise the process
    ends with them registered and multiprocessing's resource tracker warns of leaked
    semaphores after the one line of the interrupt.

    Parameters
    ----------
    ex : concurrent.futures.ProcessPoolExecutor
        The pool.
    timeout : float, optional
        Seconds to wait for each worker (then it is killed) and for the manager thread;
        default 1.
    """
    thread = getattr(ex, "_executor_manager_thread", None)
    procs = list((getattr(ex, "_processes", None) or {}).values())
    for p in procs:
        if p.is_alive():
            p.terminate()
    for p in procs:
        p.join(timeout)
        if p.is_alive():  # pragma: no cover - a worker that ignores SIGTERM
            p.kill()
            p.join(timeout)
    ex.shutdown(wait=False, cancel_futures=True)
    if thread is not None:
        thread.join(timeout)


class Forked:
    """``fn()`` computed in a forked child process while the caller goes on (a context manager).

    The child inherits the caller's memory (what ``fn`` reads costs no copy) and sends the
    value back pickled through a pipe; :meth:`result` waits for it. Where there is no fork
    (:data:`FORK` False, or other Python threads running: a fork would copy their locks in
    any state), or the child fails, :meth:`result` computes ``fn()`` in the calling process
    instead, so its value and errors are those of a plain call. Leaving the block kills a
    child still running (an interrupt of the caller), and no process outlives it. The child
    writes no file and ends with ``os._exit``: none of the caller's clean-up runs twice.

    Parameters
    ----------
    fn : callable
        Without arguments; its value must be picklable.
    """

    def __init__(self, fn: Callable[[], object]) -> None:
        self._fn, self._pid, self._fd = fn, None, None
        if not FORK or threading.active_count() > 1:
            return
        r, w = os.pipe()
        try:
            pid = os.fork()
        except OSError:                               # no process to spare: compute here at result()
            os.close(r)
            os.close(w)
            return
        if pid == 0:                                  # the child: compute, send, leave at once
            code = 1
            try:
                os.close(r)
                data = pickle.dumps(fn(), protocol=pickle.HIGHEST_PROTOCOL)
                with os.fdopen(w, "wb") as fh:
                    fh.write(data)
                code = 0
            finally:
                os._exit(code)
        os.close(w)
        self._pid, self._fd = pid, r

    def result(self) -> object:
        """The value of ``fn()`` (from the child, or computed here).

        Returns
        -------
        object
        """
        if self._pid is not None:
            fd, self._fd = self._fd, None             # the file object owns it now, read or interrupted
            with os.fdopen(fd, "rb") as fh:
                data = fh.read()
            _, status = os.waitpid(self._pid, 0)
            self._pid = None
            if status == 0 and data:
                return pickle.loads(data)
        return self._fn()

    def __enter__(self) -> "Forked":
        return self

    def __exit__(self, *exc) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None
        if self._pid is not None:                     # left before the result: stop the child
            try:
                os.kill(self._pid, signal.SIGKILL)
            except ProcessLookupError:  # pragma: no cover - it had ended
                pass
            os.waitpid(self._pid, 0)
            self._pid = None
