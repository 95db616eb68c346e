"""The explorer's modes, started as soon as a design's linear views are asked for.

The page asks for the linear views of a design and for its modes at once. The certified
modal analysis is the longest computation of an update, so it starts with the first of the
two requests: a thread of the server hands each car's analysis to two worker processes forked
from the fork server (:func:`hiirs.numerics.parallel.process_context`; the tasks of
:func:`hiirs.modal.modal_analysis` with an executor: the real-axis scan, the complex region
and the real segments' counts, then the refinement of the real list), so that none of it
shares the server's interpreter with the linear views. The modes request then waits for that
result. The numbers are those of :func:`hiirs.explore.views.modes_view` computed in place: the
same functions on the same design.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor
from concurrent.futures.process import BrokenProcessPool

from hiirs.config import Config
from hiirs.explore.views import modes_view, systems
from hiirs.numerics.parallel import stop_pool, worker_pool

__all__ = ["ModesAhead", "KEEP"]

#: designs whose modes are kept (or still computed) at once; older ones are dropped
KEEP = 4


class ModesAhead:
    """Modes of designs computed ahead, by design key (its assignments)."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._threads = ThreadPoolExecutor(max_workers=2, thread_name_prefix="hiirs-explore-modes")
        self._pool: ProcessPoolExecutor | None = None
        self._futures: OrderedDict = OrderedDict()
        self._closed = False

    def _process_pool(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = worker_pool(2, ["hiirs.modal.solver"])
        return self._pool

    def _compute(self, cfg: Config) -> dict:
        """The modes of a design on cars of their own (a thread must not share the request's)."""
        try:
            return modes_view(systems(cfg), self._process_pool())
        except BrokenProcessPool:   # a worker died (killed from outside): once more here, a new pool later
            if self._closed:
                raise
            with self._lock:
                self._pool = None
            return modes_view(systems(cfg))

    def start(self, key, cfg: Config) -> None:
        """Start the modes of a design unless they are under way or done.

        Parameters
        ----------
        key : hashable
            The design (its assignments).
        cfg : Config
            Its configuration.
        """
        with self._lock:
            if key in self._futures:
                self._futures.move_to_end(key)
                return
            self._futures[key] = self._threads.submit(self._compute, cfg)
            while len(self._futures) > KEEP:
                self._futures.popitem(last=False)[1].cancel()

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
        """
        with self._lock:
            fut = self._futures.get(key)
        if fut is None or fut.cancelled():
            return self._compute(cfg)
        return fut.result()

    def close(self) -> None:
        """Drop what is queued and end the worker processes."""
        self._closed = True
        self._threads.shutdown(wait=False, cancel_futures=True)
        if self._pool is not None:
            stop_pool(self._pool)   # its workers ended and joined, its queues released
