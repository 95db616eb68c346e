"""The explorer's modes, started as soon as a first linear view of a design is computed.

The page asks for a design's two linear views (the response, the road views) at once, and for
its modes when the first of them has arrived. The certified modal analysis is the longest
computation of an update, so it starts when the server has computed that first view (worker
processes running meanwhile would slow it, docs/explore.md): a thread of the server hands each
car's analysis to two worker processes forked from the fork server
(:func:`hiirs.numerics.parallel.process_context`; the tasks of :func:`hiirs.modal.modal_analysis`
with an executor: the real-axis scan, the complex region and the real segments' counts, then the
refinement of the real list), at a lower priority (:data:`MODES_NICENESS`), so that none of it
shares the server's interpreter with the second view. The modes request then waits for that
result. The numbers are those of :func:`hiirs.explore.views.modes_view` computed in place: the
same functions on the same design.

A newer design of a page supersedes that page's analyses still under way (a dragged slider
asks for its first value, then its last): their tasks not yet running are cancelled and they
take no further one, so the workers turn to the newer design at once. The page has given up
the superseded design's answer (:class:`Superseded` if it is asked for all the same); another
page's (tab's) designs are left alone, and so is a request that names no page. A design two
pages asked for is dropped only when both have moved on.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from concurrent.futures import CancelledError, ProcessPoolExecutor, ThreadPoolExecutor
from concurrent.futures.process import BrokenProcessPool

from hiirs.config import Config
from hiirs.errors import HiirsError
from hiirs.explore.views import modes_view, systems
from hiirs.numerics.parallel import stop_pool, worker_pool

__all__ = ["ModesAhead", "KEEP", "Superseded"]

#: designs whose modes are kept (or still computed) at once; older ones are dropped
KEEP = 4

#: the workers' nice value above the server's: the modes are computed in the background of the
#: linear views, which the server's thread computes and the browser draws meanwhile
MODES_NICENESS = 10


class Superseded(HiirsError):
    """The modes of a design were dropped: a newer design was asked for meanwhile."""

    def __init__(self) -> None:
        super().__init__("modes: dropped, a newer design was asked for meanwhile (ask again)")


class _DesignTasks:
    """The worker pool as the analysis of one design sees it (``submit``), until a newer design
    drops it: the tasks not yet running are cancelled and no further one is taken."""

    def __init__(self, pool: ProcessPoolExecutor) -> None:
        self._pool = pool
        self._lock = threading.Lock()
        self._futures: list = []
        self.dropped = False

    def submit(self, fn, /, *args, **kwargs):
        with self._lock:
            if self.dropped:
                raise Superseded()
            fut = self._pool.submit(fn, *args, **kwargs)
            self._futures.append(fut)
            return fut

    def drop(self) -> None:
        with self._lock:
            self.dropped = True
            for fut in self._futures:
                fut.cancel()


class ModesAhead:
    """Modes of designs computed ahead, by design key (its assignments)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._threads = ThreadPoolExecutor(max_workers=2, thread_name_prefix="hiirs-explore-modes")
        self._pool: ProcessPoolExecutor | None = None
        self._futures: OrderedDict = OrderedDict()
        self._tasks: dict = {}            # design -> its _DesignTasks while its analysis runs
        self._pages: dict = {}            # design -> the pages that asked for it (None: a request without one)
        self._closed = False

    def _process_pool(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = worker_pool(2, ["hiirs.modal.solver"], niceness=MODES_NICENESS)
        return self._pool

    def _compute(self, key, cfg: Config) -> dict:
        """The modes of a design on cars of their own (a thread must not share the request's)."""
        with self._lock:
            tasks = self._tasks[key] = _DesignTasks(self._process_pool())
        try:
            return modes_view(systems(cfg), tasks)
        except BrokenProcessPool:   # a worker died (killed from outside): once more here, a new pool later
            if self._closed:
                raise
            with self._lock:
                self._pool = None
            return modes_view(systems(cfg))
        except CancelledError:      # a task cancelled by drop()
            raise Superseded() from None
        finally:
            with self._lock:
                if self._tasks.get(key) is tasks:
                    del self._tasks[key]

    def start(self, key, cfg: Config, page: str | None = None) -> None:
        """Start the modes of a design unless they are under way or done.

        Parameters
        ----------
        key : hashable
            The design (its assignments).
        cfg : Config
            Its configuration.
        page : str, optional
            The page asking: its other designs' analyses still under way are dropped.
        """
        with self._lock:
            if page is not None:
                for other, tasks in self._tasks.items():   # the page's newer design: its older ones give way
                    pages = self._pages.get(other)
                    if other != key and pages is not None and page in pages:
                        pages.discard(page)
                        if not pages:                      # no page (nor a request without one) waits for it
                            tasks.drop()
            self._pages.setdefault(key, set()).add(page)
            if key in self._futures:
                self._futures.move_to_end(key)
                fut = self._futures[key]
                if not fut.done() or not (fut.cancelled() or isinstance(fut.exception(), Superseded)):
                    return                                 # under way or done: not again
            self._futures[key] = self._threads.submit(self._compute, key, cfg)
            while len(self._futures) > KEEP:
                old, fut = self._futures.popitem(last=False)
                fut.cancel()
                self._pages.pop(old, None)

    def result(self, key, cfg: Config) -> dict:
        """The modes of a design: those started ahead, else computed now.

        Parameters
        ----------
        key : hashable
        cfg : Config

        Returns
        -------
        dict
            :func:`~hiirs.explore.views.modes_view` of the design.

        Raises
        ------
        Superseded
            Its analysis was dropped for a newer design's.
        """
        with self._lock:
            fut = self._futures.get(key)
        if fut is None or fut.cancelled():
            return self._compute(key, cfg)
        return fut.result()

    def close(self) -> None:
        """Drop what is queued and end the worker processes."""
        self._closed = True
        self._threads.shutdown(wait=False, cancel_futures=True)
        if self._pool is not None:
            stop_pool(self._pool)   # its workers ended and joined, its queues released
