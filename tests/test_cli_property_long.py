"""Random command lines of the long-running commands: success, or a one-line error with exit
code 2; no traceback, no partial file, no hang, a FIFO among the inputs included.

``simulate``, ``validate-linear``, ``locus``, ``report``, ``export statespace``,
``export fmu`` and ``circuit`` are drawn with values good and bad; the good ones are kept small (a few
hundredths of a second of simulation, a handful of locus steps) so that a run that is
accepted finishes quickly. A FIFO given as ``--config`` or ``--csv`` must be refused before
it is opened; a SIGALRM guard turns a hang into a failure instead of a stuck suite.
"""

from __future__ import annotations

import os
import signal
import sys
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hiirs.cli.main import main

#: a command that has not returned after this long is hung (the guard only; never an assertion of speed)
HANG_GUARD_S = 600
DURATION = st.sampled_from(["0", "-1", "nan", "inf", "x", "1e9", "5000", "0.02"])
DT = st.sampled_from(["1e-12", "0", "-1", "x", "0.005", "0.001"])
SPEED = st.sampled_from(["72", "0", "-5", "nan", "x", "1e9", "400"])
CLS = st.sampled_from(["B", "C", "Q", "", "b"])
OUT = st.sampled_from(["o", "-", "afile/o", "sub/o", ""])
CONFIG = st.sampled_from([[], ["--config", "p.fifo"], ["--config", "nope"], ["--config", "afile"],
                          ["--config", "physical_hiirs"]])

COMMANDS = st.one_of(
    st.tuples(DURATION, DT, SPEED, OUT).map(
        lambda t: ["simulate", "--sine", "2 Hz", "1 cm", "--duration", t[0], "--dt", t[1], "--speed", t[2],
                   "--linear", "--no-energy", "--out", t[3]]),
    st.tuples(DURATION, DT, OUT).map(
        lambda t: ["simulate", "--csv", "p.fifo", "--duration", t[0], "--dt", t[1], "--out", t[2]]),
    st.tuples(CLS, DURATION, SPEED).map(
        lambda t: ["simulate", "--road-class", t[0], "--duration", t[1], "--speed", t[2], "--out", "o"]),
    st.tuples(CLS, SPEED, st.sampled_from(["0", "-1", "nan", "1e9", "x"]),
              st.sampled_from(["0.2", "-1", "nan", "1e9"])).map(
        lambda t: ["validate-linear", "--road-class", t[0], "--speed", t[1], "--duration", t[2], "--warmup", t[3],
                   "--json", "-"]),
    st.tuples(st.sampled_from(["1e9", "0", "-3", "x", "3"]), st.sampled_from(["components.ha.mean_pressure",
                                                                               "nope.key"]),
              st.sampled_from([["1 MPa", "2 MPa"], ["2 MPa", "1 MPa"], ["x", "1"], ["1 kg", "2 kg"]]), OUT).map(
        lambda t: ["locus", "--points", t[0], "--param", t[1], "--range", *t[2], "--out", (t[3] or "l") + ".png"]),
    st.tuples(st.sampled_from(["0", "-5", "nan", "x", "1e9"]), CLS, OUT).map(
        lambda t: ["report", "--out", t[2] or "r", "--speed", t[0], "--road-class", t[1]]),
    st.tuples(st.sampled_from(["m.npz", "m.mat", "m.json", "m.txt", "afile/m.npz", "-"]),
              st.sampled_from([[], ["--order", "0"], ["--order", "x"], ["--order", "100000"]])).map(
        lambda t: ["export", "statespace", "--out", t[0], *t[1]]),
    st.sampled_from(["c.svg", "c.png", "c.txt", "afile/c.svg", "-"]).map(lambda o: ["circuit", "--out", o]),
    st.tuples(st.sampled_from(["car.fmu", "car.txt", "afile/car.fmu", "-", "sub/car.fmu"]),
              st.sampled_from([[], ["--linear"], ["--linear", "--charge-pressure", "2 MPa"],
                               ["--charge-pressure", "x"], ["--charge-pressure", "0.1 MPa"],
                               ["--linear", "--outputs", "nope"], ["--linear", "--outputs", "heave_acc"]])).map(
        lambda t: ["export", "fmu", "--out", t[0], *t[1]]),
)


def _files(root: Path) -> set[str]:
    return {str(p.relative_to(root)) for p in root.rglob("*")}


def _hung(signum, frame):
    raise AssertionError(f"no answer within {HANG_GUARD_S} s: the command hangs")


def _run(argv: list[str], root: Path) -> int:
    old, previous = os.getcwd(), signal.signal(signal.SIGALRM, _hung)
    os.chdir(root)
    signal.alarm(HANG_GUARD_S)
    try:
        try:
            return main(argv)
        except SystemExit as exc:  # argparse usage errors
            return exc.code
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
        os.chdir(old)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(cmd=COMMANDS, config=CONFIG)
def test_random_long_command_lines(cmd, config, capsys):
    argv = cmd + config
    with tempfile.TemporaryDirectory() as d:
        root = Path(d)
        (root / "afile").write_text("x")
        os.mkfifo(root / "p.fifo")
        rc = _run(argv, root)
        out, err = capsys.readouterr()
        assert "Traceback" not in err and "Traceback" not in out, (argv, err)
        assert rc in (0, 2), (argv, rc, err)
        files = _files(root)
        assert not any(f.endswith(".tmp") or ".parts" in f for f in files), (argv, files)
        if rc == 2:
            lines = [ln for ln in err.splitlines() if ln.strip()]
            assert len(lines) == 1 and "error" in lines[0], (argv, err)
            assert files <= {"afile", "p.fifo"}, (argv, files)


def test_the_hang_guard_fails_a_hung_command(monkeypatch, tmp_path):
    """A command that never returns is turned into a failure by the guard."""
    module = sys.modules[__name__]
    monkeypatch.setattr(module, "HANG_GUARD_S", 1)
    monkeypatch.setattr(module, "main", lambda argv: signal.pause())
    with pytest.raises(AssertionError, match="hangs"):
        _run(["x"], tmp_path)
