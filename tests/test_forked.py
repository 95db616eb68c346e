"""``hiirs.numerics.parallel.Forked``: a value computed in a forked child, or here where it cannot be."""

from __future__ import annotations

import os
import threading
import time

import numpy as np
import pytest

from hiirs.numerics import parallel
from hiirs.numerics.parallel import Forked

pytestmark = pytest.mark.skipif(not parallel.FORK, reason="no fork on this platform")


@pytest.fixture
def alone(monkeypatch):
    """As if no other thread ran: an idle thread another test left in this process would keep
    the value here (the child is made only where the caller is the one thread)."""
    monkeypatch.setattr(parallel.threading, "active_count", lambda: 1)


def test_the_value_comes_from_a_child(alone):
    data = np.arange(10.0)
    with Forked(lambda: {"pid": os.getpid(), "sum": float(data.sum()), "bytes": b"\x89PNG"}) as job:
        got = job.result()
    assert got["pid"] != os.getpid() and got["sum"] == 45.0 and got["bytes"] == b"\x89PNG"


def test_the_traces_drawn_in_a_child_are_those_drawn_here(alone):
    from hiirs.analysis.time_traces import trace_figures
    from hiirs.config import load_config
    from hiirs.config.physical import model_from_options
    from hiirs.simulation.inputs import SineInput
    from hiirs.simulation.simulate import simulate

    model = model_from_options(load_config("paper"), linear=True)
    t = np.linspace(0.0, 0.2, 201)
    road = SineInput.pattern(2.0, 0.01, model.system.mechanics)
    sim = simulate(model, road, (0.0, 0.2), t, rtol=1e-4, atol=1e-4)
    here = trace_figures(sim, model.system, title="paper: sine")
    with Forked(lambda: trace_figures(sim, model.system, title="paper: sine")) as job:
        assert job._pid is not None
        there = job.result()
    assert set(there) == set(here) and all(there[k] == here[k] for k in here)


def test_a_failing_child_is_computed_here_with_its_error(alone):
    calls = []

    def fn():
        calls.append(os.getpid())
        raise ValueError("bad value")

    with Forked(fn) as job, pytest.raises(ValueError, match="bad value"):
        job.result()
    assert calls == [os.getpid()]          # the child's call is in its own memory; this one raised here


def test_without_fork_or_beside_threads_it_is_a_plain_call(monkeypatch):
    monkeypatch.setattr(parallel, "FORK", False)
    with Forked(os.getpid) as job:
        assert job.result() == os.getpid()
    monkeypatch.undo()
    stop = threading.Event()
    other = threading.Thread(target=stop.wait, daemon=True)
    other.start()
    try:
        with Forked(os.getpid) as job:
            assert job.result() == os.getpid()
    finally:
        stop.set()
        other.join()


def test_leaving_before_the_result_stops_the_child(tmp_path, alone):
    flag = tmp_path / "child-finished"

    def slow():
        time.sleep(30.0)
        flag.write_text("done")

    with Forked(slow) as job:
        pid = job._pid
        assert pid is not None
    with pytest.raises(ChildProcessError):
        os.waitpid(pid, os.WNOHANG)       # reaped: no process of that number is left to this one
    assert not flag.exists()


def test_an_interrupt_while_waiting_leaves_no_descriptor_and_no_child(alone, monkeypatch):
    def interrupted(fd, mode):
        os.close(fd)                      # the file object's close, then the interrupt in its read
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        with Forked(lambda: time.sleep(30.0)) as job:
            pid = job._pid
            monkeypatch.setattr(os, "fdopen", interrupted)
            job.result()
    monkeypatch.undo()
    assert job._fd is None and job._pid is None
    with pytest.raises(ChildProcessError):
        os.waitpid(pid, os.WNOHANG)
