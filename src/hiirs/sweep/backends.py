"""Back ends of a sweep: in this process, a local process pool, or a Dask cluster.

Each runs an iterable of tasks through a function (``evaluate_chunk``) and hands every
result to ``done(index, text)`` in the calling process. The first two are
:mod:`hiirs.numerics.parallel`'s (an interrupt stops the pool at once, no process outlives
the sweep); a Dask cluster is reached through ``distributed``.
"""

from __future__ import annotations

from collections.abc import Callable

from hiirs.errors import ConfigError
from hiirs.numerics.parallel import run_pool, run_serial

__all__ = ["run_serial", "run_pool", "run_dask"]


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
        except (OSError, TimeoutError, ValueError) as exc:     # ValueError: no address (``bogus``)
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
