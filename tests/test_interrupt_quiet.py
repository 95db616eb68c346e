"""An interrupted pool sweep prints its one line and nothing else (no resource-tracker warning).

The semaphores of the pool's queues used to stay registered when the process ended after
an interrupt, and multiprocessing's resource tracker then warned of "leaked semaphore
objects" after the one line in about half the tries (more often after SIGTERM).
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

SRC = Path(__file__).resolve().parents[1] / "src"


@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="needs /proc")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT, signal.SIGTERM, signal.SIGINT])
def test_an_interrupted_sweep_prints_one_line_and_nothing_else(tmp_path, sig):
    (tmp_path / "s.toml").write_text(textwrap.dedent(SPEC))
    env = dict(os.environ, PYTHONPATH=str(SRC))
    proc = subprocess.Popen([sys.executable, "-m", "hiirs.cli.main", "sweep", "--spec", "s.toml", "--workers", "2",
                             "--quiet"], cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    parts = tmp_path / "out.csv.parts"
    deadline = time.monotonic() + 120
    while not any(parts.glob("chunk-*.csv")):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "no chunk finished in 120 s"
        time.sleep(0.05)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=60)   # also waits for the resource tracker, which shares stderr
    assert proc.returncode == (130 if sig == signal.SIGINT else 143), err
    lines = err.splitlines()
    assert len(lines) == 1 and lines[0].startswith("hiirs sweep: interrupted"), err
    assert "resource_tracker" not in err and "leaked" not in err
