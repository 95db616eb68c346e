"""SIGINT / SIGTERM to the main process alone of a 2-worker process-pool sweep.

Each try starts ``hiirs sweep --workers 2`` in a subprocess, waits until a first chunk
is finished (the workers are then busy), signals the main process only, and checks: the
exit code 130 (SIGINT) or 143 (SIGTERM), one line naming the ``--resume`` command and the
count of chunks kept, no traceback, the finished chunks kept, the sweep stopped at once
(at most the chunks then in flight are finished after the signal, far fewer than the
sweep's), and no child process left (checked in ``/proc``). The sweep runs with
``--quiet``, so that one line is all of its standard error: the semaphores of the pool's
queues used to stay registered after an interrupt, and multiprocessing's resource tracker
(which shares standard error, waited for by ``communicate``) then warned of "leaked
semaphore objects" after the line in about half the tries, more often after SIGTERM.

Nothing is decided on wall-clock time: the main process is held (SIGSTOP) while the
chunks are counted and the signal is sent, then let go (SIGCONT), so the count at the
signal is exact on any machine; the time bounds below only keep a broken run from
hanging the suite.

The count of tries: the issue asks for 20 of 20; ``HIIRS_INTERRUPT_TRIES=20`` runs them
(a try costs 3-8 s: interpreter start, two workers spawned, the first chunk). The suite
runs 4 (SIGINT and SIGTERM twice each).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from interrupted_sweep import SPEC


TRIES = int(os.environ.get("HIIRS_INTERRUPT_TRIES", "4"))
WORKERS = 2
N_CHUNKS = 30                      # 60 points in chunks of 2
HANG = 300.0                       # seconds: only against a hang, never the verdict


def _children(pid: int) -> set[int]:
    out = set()
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            out |= {int(c) for c in (task / "children").read_text().split()}
        except OSError:
            pass
    return out


def _state(pid: int) -> str | None:
    """The state letter of ``/proc/<pid>/stat`` (R, S, T, Z, ...), None for no such process."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    return stat.rsplit(")", 1)[1].split()[0]


def _alive(pid: int) -> bool:
    return _state(pid) not in (None, "Z")


@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="needs /proc")
@pytest.mark.parametrize("k", range(TRIES))
def test_signal_to_the_main_process_of_a_pool_sweep(tmp_path, k):
    sig = signal.SIGTERM if k % 2 else signal.SIGINT
    (tmp_path / "s.toml").write_text(textwrap.dedent(SPEC))
    # warnings as errors: an interrupt that lands while a temporary file is being made must
    # neither leave it behind nor abandon its file object (a ResourceWarning at collection)
    env = dict(os.environ, PYTHONWARNINGS="error")
    proc = subprocess.Popen([sys.executable, "-m", "hiirs.cli.main", "sweep", "--spec", "s.toml",
                             "--workers", "2", "--quiet"], cwd=tmp_path, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    parts = tmp_path / "out.csv.parts"
    deadline = time.monotonic() + HANG
    while not any(parts.glob("chunk-*.csv")):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, f"no chunk finished in {HANG} s"
        time.sleep(0.05)
    children = _children(proc.pid)
    assert len(children) >= WORKERS
    os.kill(proc.pid, signal.SIGSTOP)  # no chunk is written while held: the count below is the one at the signal
    try:
        held = time.monotonic() + HANG
        while _state(proc.pid) != "T":
            assert time.monotonic() < held, "the main process did not stop"
            time.sleep(0.01)
        at_signal = len(list(parts.glob("chunk-*.csv")))
        proc.send_signal(sig)
    finally:
        os.kill(proc.pid, signal.SIGCONT)
    out, err = proc.communicate(timeout=HANG)
    assert proc.returncode == (130 if sig == signal.SIGINT else 143), err
    assert "Traceback" not in err and "resource_tracker" not in err and "leaked" not in err, err
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("hiirs sweep: interrupted") and "--resume" in lines[0], err
    kept = len(list(parts.glob("chunk-*.csv")))
    assert f"; {kept} finished chunk(s) kept in " in lines[0], (kept, err)
    # stopped at once: besides those written before the signal, at most the chunks then in
    # flight (2 per worker) are written, and the sweep is far from its end
    assert 1 <= at_signal <= kept <= at_signal + 2 * WORKERS, (at_signal, kept)
    assert kept < N_CHUNKS and not (tmp_path / "out.csv").exists()
    # the workers were joined by the main process; what else it started ends with it
    grace = time.monotonic() + HANG
    while any(_alive(c) for c in children) and time.monotonic() < grace:
        time.sleep(0.05)
    assert not [c for c in children if _alive(c)], "orphaned worker processes"
