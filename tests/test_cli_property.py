"""Random command lines: success, or a one-line error with exit code 2; no traceback, no
partial file, no ``.parts`` debris.

Commands and options are drawn from every command with values good and bad (the
expensive ones, sweep, report and reproduce, only with arguments they reject before
computing); each example runs in its own empty folder.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hiirs.cli.main import main

NUM = st.sampled_from(["0", "-1", "nan", "inf", "1e8", "1e300", "x", "", "3", "16", "64", "2.5", "1e-9"])
CLS = st.sampled_from(["B", "b", "Q", "", "C", "h"])
SPEED = st.sampled_from(["72", "36,72", "0", "-5", "nan", "x", "72,", "1e9"])
SET = st.sampled_from(["vehicle.sprung_mass=1500", "vehicle.sprung_mass=1e300", "nope=1", "=", "vehicle.x=1",
                       'analysis.band_high="3000 rpm"', 'analysis.band_low="9 Hz"', "fluid.density=0",
                       "circuit.chains.99.to=x"])
OUT = st.sampled_from(["o.csv", "-", "afile/o.csv", "sub/o.csv", "", "dir/"])

COMMANDS = st.one_of(
    st.tuples(st.just(["config"]), st.sampled_from(["show", "diff", "assumptions", "bad"])).map(
        lambda t: t[0] + [t[1]]),
    st.tuples(NUM, OUT, st.sampled_from(["", "y_b", "pressure[*]", "nope", "*"])).map(
        lambda t: ["frf", "--points", t[0], "--out", t[1]] + (["--outputs", t[2]] if t[2] else [])),
    st.tuples(CLS, SPEED, NUM).map(lambda t: ["road", "--road-class", t[0], "--speed", t[1], "--points", t[2],
                                              "--json"]),
    st.tuples(CLS, SPEED, NUM).map(lambda t: ["power", "--road-class", t[0], "--speed", t[1], "--points", t[2]]),
    st.tuples(CLS, NUM, NUM, OUT).map(lambda t: ["road-profile", "--road-class", t[0], "--length", t[1],
                                                 "--dx", t[2], "--out", t[3]]),
    st.tuples(st.sampled_from(["table9", "x.json", "table3"]), st.sampled_from(["nope", ""]), OUT).map(
        lambda t: ["calibrate", "--target", t[0], "--params", t[1], "--save", t[2], "--max-evaluations", "1"]),
    st.sampled_from(["-120,-0.05,1,160", "1,2,3", "x", "0,-1,1,2", "-150,0,0.5,nan"]).map(
        lambda r: ["modes", "--json", f"--region={r}"]),
    st.tuples(st.sampled_from(["nope.toml", "afile"]), OUT).map(lambda t: ["sweep", "--spec", t[0], "--out", t[1]]),
    # the design report and the reproduction only with arguments they reject up front (a run takes seconds)
    st.tuples(st.sampled_from(["0", "-5", "nan", "x", "72,"]), CLS, OUT).map(
        lambda t: ["report", "--out", t[2] or "r", "--speed", t[0], "--road-class", t[1]]),
    st.just(["reproduce", "--out", "afile/x"]),
)


def _files(root: Path) -> set[str]:
    return {str(p.relative_to(root)) for p in root.rglob("*")}


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(cmd=COMMANDS, sets=st.lists(SET, max_size=2))
def test_random_command_lines(cmd, sets, capsys):
    argv = cmd + [x for s in sets for x in ("--set", s)]
    with tempfile.TemporaryDirectory() as d:
        root = Path(d)
        (root / "afile").write_text("x")
        old = os.getcwd()
        os.chdir(root)
        try:
            try:
                rc = main(argv)
            except SystemExit as exc:  # argparse usage errors
                rc = exc.code
        finally:
            os.chdir(old)
        out, err = capsys.readouterr()
        assert "Traceback" not in err and "Traceback" not in out, (argv, err)
        assert rc in (0, 2), (argv, rc, err)
        files = _files(root)
        assert not any(f.endswith(".tmp") or ".parts" in f for f in files), (argv, files)
        if rc == 2:
            lines = [ln for ln in err.splitlines() if ln.strip()]
            assert len(lines) == 1 and "error" in lines[0], (argv, err)
            assert files <= {"afile"}, (argv, files)
