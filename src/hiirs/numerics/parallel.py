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
from multiprocessing import forkserver
import signal
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from types import MappingProxyType

__all__ = ["run_serial", "run_pool", "process_context", "worker_pool", "ignore_interrupts", "stop_pool"]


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


