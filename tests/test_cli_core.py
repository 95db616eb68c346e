"""Acceptance tests of ``hiirs config`` and ``hiirs frf``."""

from __future__ import annotations

import argparse
import csv
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hiirs.output import split_column

from hiirs.cli.main import main
from hiirs.config import build_system, load_config
from hiirs.config.units import to_si
from hiirs.system import frequency_response

HIIRS = Path(sys.executable).with_name("hiirs")


def _one_line_error(err: str, *fragments: str) -> None:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for f in fragments:
        assert f in lines[0], (f, lines[0])


def test_config_show_prints_toml_that_parses_back(capsys):
    assert main(["config", "show"]) == 0
    out = capsys.readouterr().out
    tree = tomllib.loads(out)
    assert tree == tomllib.loads(load_config().toml)
    assert tree["components"]["line"]["inner_diameter"] == "16 mm"


def test_config_show_with_overrides(capsys):
    assert main(["config", "show", "--set", "vehicle.sprung_mass=1500 kg"]) == 0
    tree = tomllib.loads(capsys.readouterr().out)
    assert tree["vehicle"]["sprung_mass"] == "1500 kg"


def test_config_assumptions(capsys):
    assert main(["config", "assumptions"]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    cfg = load_config()
    for a in cfg.assumptions:
        k = lines.index(f"{a.key} = {a.value}")
        assert lines[k + 1].strip() == a.reason
    row = next(x for x in lines if x.startswith("components.ha.mean_pressure = "))
    value = to_si("v", row.split(" = ", 1)[1], "Pa")
    assert_allclose(value, cfg.component("ha").mean_pressure, rtol=1e-12, atol=0)


@pytest.mark.parametrize("argv, fragments", [
    (["config", "show", "--set", "vehicle.sprung_mass=-1 kg"],
     ["vehicle.sprung_mass", "'-1 kg'", "expected a positive value"]),
    (["config", "show", "--set", "vehicle.colour=red"],
     ["vehicle.colour", "'red'", "no such key"]),
    (["frf", "--out", "never.csv", "--set", "components.line.length=3 kg"],
     ["components.line.length", "'3 kg'", "dimension of m"]),
    (["frf", "--out", "never.csv", "--set", "components.ha.mean_pressure=0.5 MPa"],
     ["components.ha.mean_pressure", "0.5 MPa", "pre-charge"]),
    (["frf", "--out", "never.csv", "--f-min", "-1"], ["--f-min", "-1.0", "positive"]),
    # a value beyond the model's arithmetic wrote a CSV of NaN rows
    (["frf", "--out", "never.csv", "--set", "components.line.length=1e-300 m"],
     ["the frequency response is not finite at 0.1 Hz"]),
    # ... and numpy's warnings, then 'H and S must be finite' or 'psd must be finite'
    (["road", "--road-class", "C", "--speed", "72", "--set", "components.line.length=1e-300 m"],
     ["hiirs road: error: the frequency response is not finite at 0.5 Hz"]),
    (["power", "--road-class", "C", "--speed", "72", "--set", "components.line.length=1e-300 m"],
     ["hiirs power: error: the frequency response is not finite at 0.5 Hz"]),
    (["road", "--road-class", "C", "--speed", "72", "--points", "3"], ["--points: got 3, expected an integer >= 16"]),
    (["power", "--road-class", "C", "--speed", "72", "--points", "2"], ["--points: got 2, expected an integer >= 16"]),
    # a road or a speed given twice was computed, and tabulated, twice
    (["road", "--road-class", "C", "--speed", "72,20 m/s"], ["--speed: got '72,20 m/s'", "72 given twice"]),
    (["report", "--out", "r", "--road-class", "C,c", "--quiet"], ["--road-class: got 'C,c'", "C given twice"]),
    (["validate-linear", "--classes", "B,B"], ["--road-class: got 'B,B'", "B given twice"]),
    # an empty item was "given twice" (an empty name in the message), an unknown class named road.class
    (["report", "--out", "r", "--road-class", "B,,C", "--quiet"],
     ["--road-class: got 'B,,C'", "ISO 8608 road classes A..H"]),
    (["validate-linear", "--classes", "B,Z"], ["--road-class: got 'B,Z'", "ISO 8608 road classes A..H"]),
])
def test_bad_input_exit_code_2_one_line(argv, fragments, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    cap = capsys.readouterr()
    _one_line_error(cap.err, *fragments)
    assert cap.out == ""
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("argv", [["road", "--speed", "72"], ["power", "--speed", "72"],
                                  ["road-profile", "--out", "never.csv"],
                                  ["simulate", "--config", "physical_hiirs", "--out", "never"]])
@pytest.mark.parametrize("given", ["Z", "AB", ""])
def test_every_road_class_option_refuses_a_class_by_its_name(argv, given, capsys, tmp_path, monkeypatch):
    """A letter that is no ISO 8608 class is argparse's line naming --road-class (it was the
    configuration's ``road.class``, from the spectrum, after the configuration was read)."""
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exc:
        main([*argv, "--road-class", given])
    assert exc.value.code == 2
    _one_line_error(capsys.readouterr().err, "argument --road-class", "ISO 8608 road class A..H", repr(given))
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("argv", [["simulate", "--config", "physical_hiirs", "--road-class", "C", "--out", "never"],
                                  ["validate-linear"], ["road-profile", "--road-class", "C", "--out", "never.csv"],
                                  ["calibrate", "--global"]])
def test_every_seed_option_refuses_a_negative_seed_by_name(argv, capsys, tmp_path, monkeypatch):
    """A seed is numpy.random.default_rng's: each command's --seed says so in argparse's one line (it said
    ``seed: got -1`` from deep in the road synthesis, or took a negative optimiser seed)."""
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exc:
        main([*argv, "--seed", "-1"])
    assert exc.value.code == 2
    _one_line_error(capsys.readouterr().err, "argument --seed", "a whole number >= 0", "'-1'")
    assert list(tmp_path.iterdir()) == []


def test_bad_config_file(capsys, tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text('base = "paper"\n[fluid]\ndensity = "870 m"\n')
    assert main(["config", "show", "--config", str(f)]) == 2
    _one_line_error(capsys.readouterr().err, "fluid.density", "'870 m'", "expected")


def test_frf_writes_csv_and_png_atomically(capsys, tmp_path):
    csv_path, png_path = tmp_path / "x.csv", tmp_path / "x.png"
    assert main(["frf", "--out", str(csv_path), "--png", str(png_path), "--points", "40",
                 "--f-min", "0.5", "--f-max", "20"]) == 0
    assert "wrote" in capsys.readouterr().out
    assert sorted(p.name for p in tmp_path.iterdir()) == ["x.csv", "x.png"]  # no temp files
    assert png_path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with open(csv_path, newline="") as fh:
        rows = [r for r in csv.reader(fh) if not r[0].startswith("#")]
    header, data = [split_column(h)[0] for h in rows[0]], np.array(rows[1:], dtype=float)
    assert data.shape[0] == 40
    f = np.geomspace(0.5, 20, 40)
    assert_allclose(data[:, 0], f, rtol=1e-11, atol=0)
    ref = frequency_response(build_system(load_config()), 2j * np.pi * f)
    col = header.index("y_b/left_abs")
    assert_allclose(data[:, col], np.abs(ref.dof("y_b")[:, 0]), rtol=1e-11, atol=0)
    assert "pressure[left_upper]/right_abs" in header


def test_frf_traditional_acceleration(tmp_path):
    out = tmp_path / "t.csv"
    assert main(["frf", "--out", str(out), "--suspension", "traditional", "--points", "5",
                 "--kind", "acceleration", "--spacing", "lin"]) == 0
    lines = [x for x in out.read_text().splitlines() if not x.startswith("#")]
    header = lines[0].split(",")
    assert "y_b_acc/left_abs [m/m/s^2]" in header
    assert not any(h.startswith("pressure[") for h in header)


@pytest.mark.skipif(not HIIRS.exists(), reason="console script not installed next to python")
def test_console_script_bad_config_and_show(tmp_path):
    env = dict(os.environ, PYTHONWARNINGS="error")
    # the two commands run side by side (each is mostly interpreter start); the timeout only avoids a hang
    procs = [subprocess.Popen([str(HIIRS), "config", "show", *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              text=True, cwd=tmp_path, env=env) for extra in (["--set", "fluid.density=0"], [])]
    try:
        (bad_out, bad_err), (ok_out, ok_err) = (p.communicate(timeout=300) for p in procs)
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
                p.communicate()
    assert procs[0].returncode == 2
    _one_line_error(bad_err, "fluid.density", "0", "expected a positive value")
    assert procs[1].returncode == 0, ok_err
    assert tomllib.loads(ok_out)["meta"]["name"] == "paper"


def test_frf_png_of_the_traditional_car_labels_rotations_by_role(tmp_path, monkeypatch):
    import hiirs.output.plotting as plotting

    seen = {}
    real = plotting.plot_frf

    def spy(response, path, *, kind="displacement", outputs=None, title="", rotations=()):
        seen["rotations"] = rotations
        real(response, path, kind=kind, outputs=outputs, title=title, rotations=rotations)

    import hiirs.cli.cmd_frf as cmd_frf

    monkeypatch.setattr(cmd_frf, "plot_frf", spy)
    png = tmp_path / "t.png"
    assert main(["frf", "--suspension", "traditional", "--out", str(tmp_path / "t.csv"), "--png", str(png),
                 "--points", "20"]) == 0
    mech = build_system(load_config()).mechanics
    assert seen["rotations"] == (mech.dof_names[mech.role_index("roll")],)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_value_that_starts_with_a_minus_and_a_digit_is_a_value():
    """``--region -120,-0.05,1,160`` as ``--region=-120,-0.05,1,160`` (argparse alone takes it for an
    option and says "expected one argument"); a lone "-x" is still no value."""
    from hiirs.cli.main import build_parser

    argv = ["modes", "--region", "-120,-0.05,1,160"]
    spaced = build_parser(argv).parse_args(argv)
    joined = build_parser(argv).parse_args(["modes", "--region=-120,-0.05,1,160"])
    assert spaced.region == joined.region and spaced.region.re_min == -120.0
    argv = ["simulate", "--sine", "1", "-0.01", "--out", "o"]
    assert build_parser(argv).parse_args(argv).sine == ["1", "-0.01"]
    with pytest.raises(SystemExit) as exc:
        build_parser(["frf"]).parse_args(["frf", "--out", "-x"])
    assert exc.value.code == 2


@pytest.mark.parametrize("argv, word", [(["frf", "--out", "never.csv", "--foo", "1"], "--foo 1"),
                                        (["modes", "--real-interval=-1,0"], "--real-interval=-1,0"),
                                        (["road", "--road-class", "C", "--speed", "72", "extra"], "extra"),
                                        (["export", "statespace", "--out", "m.json", "--format", "x"], "--format x")])
def test_an_unknown_word_is_named_by_the_command_it_was_given_to(argv, word, capsys, tmp_path, monkeypatch):
    """argparse reports a subcommand's leftover words from the top-level parser ("hiirs: error: ...
    (see hiirs -h)"); the line names the command, whose help lists its options."""
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err
    command = " ".join(argv[:2] if argv[0] == "export" else argv[:1])      # export has kinds of its own
    assert err == f"hiirs {command}: error: unrecognized arguments: {word} (see hiirs {command} -h)\n"
    assert list(tmp_path.iterdir()) == []


def test_the_arguments_a_command_sees_carry_no_parser():
    """The innermost parser is recorded while parsing, for the message above, and taken out after."""
    from hiirs.cli.main import build_parser

    args = build_parser(["export"]).parse_args(["export", "statespace", "--out", "m.json"])
    assert not any(isinstance(v, argparse.ArgumentParser) for v in vars(args).values())
    assert args.command == "export"


@pytest.mark.filterwarnings("ignore::RuntimeWarning")      # numpy's, on the way to the failure
@pytest.mark.parametrize("argv, code, fragment", [
    (["road", "--config", "physical_hiirs", "--road-class", "C", "--speed", "72", "--linearisation", "statistical"],
     1, "a linear solve of the analysis failed"),
    # the static point's Newton refuses a state that is not finite (LAPACK printed its own line first)
    (["simulate", "--config", "physical_hiirs", "--road-class", "C", "--duration", "0.1", "--out", "never"],
     2, "operating point: ż or its Jacobian is not finite"),
])
def test_a_value_beyond_the_arithmetic_is_one_line(argv, code, fragment, capsys, tmp_path, monkeypatch):
    """A configuration value beyond the model's arithmetic (a line of 1e-300 m) made numpy's
    LinAlgError a traceback (the statistical linearisation, the static operating point)."""
    monkeypatch.chdir(tmp_path)
    assert main([*argv, "--set", "components.line.length=1e-300 m"]) == code
    cap = capsys.readouterr()
    _one_line_error(cap.err, fragment, "beyond the range")
    assert list(tmp_path.iterdir()) == []
