"""SIGINT / SIGTERM to the main process alone of a 2-worker process-pool sweep.

Each try starts ``hiirs sweep --workers 2`` in a subprocess, waits until a first chunk
is finished (the workers are then busy), signals the main process only, and checks: the
exit within 5 s with code 130 (SIGINT) or 143 (SIGTERM), one line naming the
``--resume`` command, no traceback, the finished chunks kept, and no child process left
(checked in ``/proc``).

The count of tries: the issue asks for 20 of 20; ``HIIRS_INTERRUPT_TRIES=20`` runs them
(a try costs 3-8 s: interpreter start, two workers spawned, the first chunk). The suite
runs 5 (SIGINT and SIGTERM both), so that a machine under load does not make CI depend on
twenty timings of 5 s in a row.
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

SPEC = """
[[parameters]]
key = "components.la.mean_pressure"
low = "0.1 MPa"
high = "0.4 MPa"
points = 60

[metrics]
names = ["heave_acc_rms", "bounce_frequency_hz"]
roads = [{class = "C", speed_kmh = 54}]
n_freq = 400

[output]
path = "out.csv"
chunk_size = 2
"""

TRIES = int(os.environ.get("HIIRS_INTERRUPT_TRIES", "5"))


def _children(pid: int) -> set[int]:
    out = set()
    for task in Path(f"/proc/{pid}/task").glob("*"):
        try:
            out |= {int(c) for c in (task / "children").read_text().split()}
        except OSError:
            pass
    return out


def _alive(pid: int) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] != "Z"


@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="needs /proc")
@pytest.mark.parametrize("k", range(TRIES))
def test_signal_to_the_main_process_of_a_pool_sweep(tmp_path, k):
    sig = signal.SIGTERM if k % 3 == 2 else signal.SIGINT
    (tmp_path / "s.toml").write_text(textwrap.dedent(SPEC))
    env = dict(os.environ, PYTHONWARNINGS="error")
    proc = subprocess.Popen([sys.executable, "-m", "hiirs.cli.main", "sweep", "--spec", "s.toml",
                             "--workers", "2"], cwd=tmp_path, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    parts = tmp_path / "out.csv.parts"
    deadline = time.monotonic() + 120
    while not any(parts.glob("chunk-*.csv")):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "no chunk finished in 120 s"
        time.sleep(0.05)
    children = _children(proc.pid)
    assert len(children) >= 2
    t0 = time.monotonic()
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=60)
    elapsed = time.monotonic() - t0
    assert elapsed < 5.0, elapsed
    assert proc.returncode == (130 if sig == signal.SIGINT else 143), err
    assert "Traceback" not in err, err
    lines = [ln for ln in err.splitlines() if ln.startswith("hiirs")]
    assert len(lines) == 1 and "--resume" in lines[0] and "interrupted" in lines[0], err
    assert any(parts.glob("chunk-*.csv")) and not (tmp_path / "out.csv").exists()
    grace = time.monotonic() + 2.0
    while any(_alive(c) for c in children) and time.monotonic() < grace:
        time.sleep(0.05)
    assert not [c for c in children if _alive(c)], "orphaned worker processes"
