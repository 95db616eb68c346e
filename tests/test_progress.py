"""The one progress display (hiirs.output.progress): a bar on a terminal, plain lines elsewhere, off by default."""

from __future__ import annotations

import argparse
import io

import pytest

from hiirs.cli.common import add_progress_option, progress_for, show_progress
from hiirs.output.progress import Progress, wanted


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_notes_stay_above_the_bar_on_a_terminal():
    s = io.StringIO()
    p = Progress(2, label="report", unit="steps", stream=s, tty=True, min_interval=0.0)
    p.update(1)
    p.note("1/2 Modes: ok (0.10 s)")
    p.update(1)
    p.close()
    lines = s.getvalue().split("\n")
    assert lines[0].startswith("\rreport [") and "1/2 Modes: ok (0.10 s)" in lines[0]
    assert "2/2 steps 100.0%" in lines[1] and lines[2] == ""


def test_amounts_with_decimals_and_a_step_name():
    s = io.StringIO()
    p = Progress(30.0, label="simulate", unit="s", digits=2, stream=s, tty=False)
    p.step = "road C"
    p.advance_to(12.5)
    p.advance_to(3.0)  # never backwards
    assert p.done == 12.5
    p.close()
    assert "12.50/30.00 s  41.7%" in s.getvalue() and s.getvalue().rstrip().endswith("road C")


def test_disabled_writes_nothing():
    s = io.StringIO()
    p = Progress(3, stream=s, enabled=False, tty=True)
    p.update(3)
    p.note("x")
    p.close()
    assert s.getvalue() == ""


def test_shown_on_a_terminal_or_when_asked(monkeypatch):
    monkeypatch.delenv("PYTEST_CURRENT_TEST", raising=False)
    assert wanted(None, _Tty()) and not wanted(None, io.StringIO())
    assert wanted(True, io.StringIO()) and not wanted(False, _Tty())
    monkeypatch.setenv("PYTEST_CURRENT_TEST", "x")
    assert not wanted(None, _Tty())


@pytest.mark.parametrize("argv, shown", [([], False), (["--progress"], True), (["--no-progress"], False),
                                         (["--progress", "--quiet"], False)])
def test_command_options(argv, shown):
    p = argparse.ArgumentParser()
    add_progress_option(p)
    p.add_argument("--quiet", action="store_true")
    args = p.parse_args(argv)
    assert show_progress(args) is shown
    assert progress_for(args, 4, label="calibrate", unit="evaluations").enabled is shown


def test_calibrate_reports_each_evaluation(capsys):
    from hiirs.cli.main import main

    assert main(["calibrate", "--params", "line_length", "--max-evaluations", "3", "--progress"]) == 0
    err = capsys.readouterr().err
    assert "calibrate [" in err and "/3 evaluations" in err and "\r" not in err


def test_locus_reports_its_steps(capsys, tmp_path):
    from hiirs.cli.main import main

    out = tmp_path / "l.png"
    assert main(["locus", "--param", "components.ha.mean_pressure", "--range", "1 MPa", "2 MPa", "--points", "3",
                 "--out", str(out), "--progress"]) == 0
    err = capsys.readouterr().err
    assert "locus [" in err and "3/3 steps" in err
    assert main(["locus", "--param", "components.ha.mean_pressure", "--range", "1 MPa", "2 MPa", "--points", "3",
                 "--out", str(out)]) == 0
    assert "locus [" not in capsys.readouterr().err      # not a terminal, not asked
