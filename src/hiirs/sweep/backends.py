"""Back ends of a sweep: in this process, a local process pool, or a Dask cluster.

Each runs an iterable of tasks through a function (``evaluate_chunk``) and hands every
result to ``done(index, text)`` in the calling process. At most ``2 × workers`` tasks are
in flight at once, so the memory of the calling process stays bounded.

An interrupt (or any error) in the calling process stops a local pool at once: its
workers are terminated (killed if they do not stop within a second) and joined, so no
process outlives the sweep. The workers ignore SIGINT themselves: Ctrl-C in a terminal
reaches the whole process group, and only the calling process acts on it.
"""

from __future__ import annotations

import signal
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

from hiirs.errors import ConfigError

__all__ = ["run_serial", "run_pool", "run_dask"]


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
    """Run the tasks on a pool of ``workers`` local processes (``spawn``).

    Parameters
    ----------
    tasks : iterable
    done : callable
        Called with the unpacked result of each task, as they complete.
    work : callable
        A picklable top-level function of one task.
    workers : int
    """
    import multiprocessing

    ex = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"),
                             initializer=_worker_init)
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
        _stop_pool(ex)
        raise
    ex.shutdown(wait=True)


def _worker_init() -> None:
    """Workers leave SIGINT to the calling process (which stops them)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _stop_pool(ex: ProcessPoolExecutor, timeout: float = 1.0) -> None:
    """Terminate and join every worker of a pool, then shut it down and let its queues go.

    The pool's manager thread is joined (it closes the queues once the workers are gone),
    so that the queues' semaphores are released with the pool: otherwise the process
    ends with them registered and multiprocessing's resource tracker warns of leaked
    semaphores after the one line of the interrupt.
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


def run_dask(tasks, done: Callable, work: Callable, scheduler) -> int:
    """Run the tasks on a Dask cluster.

    Parameters
    ----------
    tasks : iterable
    done : callable
        Called with the unpacked result of each task, as they complete.
    work : callable
        A picklable top-level function of one task.
    scheduler : str or distributed.Client
        ``"tcp://host:port"`` or a client.

    Returns
    -------
    int
        Number of workers of the cluster.
    """
    try:
        from distributed import Client, as_completed
    except ImportError:  # pragma: no cover - depends on the installation
        raise ConfigError("--scheduler", scheduler,
                          "dask.distributed installed (pip install 'hiirs[sweep]')") from None
    own = not isinstance(scheduler, Client)
    if own:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError) as exc:
            raise ConfigError("--scheduler", scheduler, f"a reachable Dask scheduler ({exc})") from None
    else:
        client = scheduler
    try:
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        it = iter(tasks)
        futures = []
        for t in it:
            futures.append(client.submit(work, t, pure=False))
            if len(futures) >= 2 * n_workers:
                break
        if not futures:
            return n_workers
        ac = as_completed(futures)
        for fut in ac:
            done(*fut.result())
            fut.release()
            nxt = next(it, None)
            if nxt is not None:
                ac.add(client.submit(work, nxt, pure=False))
        return n_workers
    except BaseException:
        if own:
            client.close()
            own = False
        raise
    finally:
        if own:
            client.close()
