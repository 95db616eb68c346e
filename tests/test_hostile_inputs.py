"""Hostile inputs and outputs: FIFOs, sizes, half-written reports, bounds, messages."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from hiirs.cli.main import main

SRC = Path(__file__).resolve().parents[1] / "src"


def _hiirs(*argv: str, timeout: float = 120.0) -> subprocess.CompletedProcess:
    """The command line in a subprocess; the timeout is only a safety net against a hang."""
    env = dict(os.environ, PYTHONPATH=str(SRC), MPLBACKEND="Agg")
    return subprocess.run([sys.executable, "-m", "hiirs.cli.main", *argv], capture_output=True, text=True,
                          timeout=timeout, env=env)


def _one_line_error(capsys, argv, *words) -> str:
    assert main(list(argv)) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for w in words:
        assert w in err, err
    return err


# ----------------------------------------------------------------------------- item 4: FIFOs


@pytest.mark.parametrize("argv, key", [
    (["modes", "--config", "{fifo}"], "--config"),
    (["sweep", "--spec", "{fifo}"], "--spec"),
    (["calibrate", "--target", "{fifo}"], "--target"),
    (["simulate", "--csv", "{fifo}", "--out", "{tmp}/sim"], "--csv"),
])
def test_a_fifo_input_is_refused_before_it_is_opened(tmp_path, argv, key):
    fifo = tmp_path / "in.fifo"
    os.mkfifo(fifo)
    argv = [a.format(fifo=fifo, tmp=tmp_path) for a in argv]
    res = _hiirs(*argv)
    assert res.returncode == 2, res.stderr
    assert res.stderr.count("\n") == 1 and key in res.stderr and "FIFO" in res.stderr, res.stderr
    assert not (tmp_path / "sim").exists()


def test_a_fifo_input_is_refused_in_process(tmp_path, capsys):
    fifo = tmp_path / "c.fifo"
    os.mkfifo(fifo)
    _one_line_error(capsys, ["config", "show", "--config", str(fifo)], "--config", "FIFO")
    _one_line_error(capsys, ["modes", "--config", str(tmp_path)], "--config", "folder")


# ----------------------------------------------------------------------------- item 9: messages


def test_an_unknown_preset_lists_the_presets(capsys):
    _one_line_error(capsys, ["config", "show", "--config", "physical_hirs"], "--config", "physical_hiirs",
                    "full_car_hiirs")


def test_an_unknown_target_lists_the_builtin_targets(capsys):
    _one_line_error(capsys, ["calibrate", "--target", "tabel3"], "--target", "table3", "table7")


def test_a_file_without_base_gets_the_base_hint(tmp_path, capsys):
    cfg = tmp_path / "partial.toml"
    cfg.write_text('[vehicle]\nsprung_mass = "1500 kg"\n', "utf-8")
    _one_line_error(capsys, ["config", "show", "--config", str(cfg)], 'base = "paper"')
