"""``hiirs simulate --start road|level`` and ``--seeds N``: the start-up state and the ensemble statistics."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from hiirs.cli.main import main
from hiirs.config import build_system, load_config

SCHEMA = Path(__file__).resolve().parents[1] / "schemas" / "simulate.schema.json"


def _doc(argv, out, capsys) -> dict:
    code = main(["simulate", *argv, "--no-progress", "--out", str(out)])
    _, err = capsys.readouterr()
    assert code == 0, err
    return json.loads((out / "summary.json").read_text("utf-8"))


def _validate(doc):
    jsonschema = pytest.importorskip("jsonschema")
    jsonschema.validate(doc, json.loads(SCHEMA.read_text("utf-8")))


def test_a_csv_that_starts_off_level_has_no_tyre_transient_from_the_road_start(tmp_path, capsys):
    w0, w1 = build_system(load_config(None, ())).mechanics.road_names
    t = np.linspace(0.0, 1.0, 201)
    rows = "\n".join(f"{x:.6f},{0.02 + 0.001 * math.sin(2 * math.pi * 2 * x):.9f},0.02" for x in t)
    (tmp_path / "w.csv").write_text(f"t [s],{w0} [m],{w1} [m]\n{rows}\n", "utf-8")
    common = ["--csv", str(tmp_path / "w.csv"), "--linear", "--discard", "0"]
    road = _doc(common, tmp_path / "road", capsys)
    level = _doc([*common, "--start", "level"], tmp_path / "level", capsys)
    assert road["run"]["start"] == "road" and level["run"]["start"] == "level"
    _validate(road)
    # from level the 2 cm step under the tyres rings the car; from the road's static state only the 1 mm sine drives it
    assert level["values"]["heave_acc_rms"] > 10.0 * road["values"]["heave_acc_rms"]
    assert road["values"]["heave_acc_rms"] < 0.1


def test_seeds_give_a_mean_with_its_student_interval(tmp_path, capsys):
    common = ["--road-class", "C", "--duration", "0.6", "--linear", "--no-energy"]
    doc = _doc([*common, "--seed", "4", "--seeds", "3"], tmp_path / "ens", capsys)
    _validate(doc)
    ens = doc["ensemble"]
    assert ens["seeds"] == [4, 5, 6] and ens["confidence"] == 0.95 and "Student t" in ens["interval"]
    heave = ens["values"]["heave_acc_rms"]
    # the first realisation is the run written beside it
    np.testing.assert_allclose(heave["samples"][0], doc["values"]["heave_acc_rms"], rtol=1e-12, atol=0)
    x = np.array(heave["samples"])
    np.testing.assert_allclose(heave["mean"], x.mean(), rtol=1e-12, atol=0)
    np.testing.assert_allclose(heave["ci95"], stats.t.ppf(0.975, 2) * x.std(ddof=1) / math.sqrt(3), rtol=1e-12,
                               atol=0)
    assert heave["n"] == 3 and ens["units"]["heave_acc_rms"] == "m/s^2"
    assert ens["units"]["travel[left]_rms"] == "m" and ens["units"]["tyre_load[left]_rms"] == "N"
    # each seed is the run of that seed alone
    alone = _doc([*common, "--seed", "5"], tmp_path / "alone", capsys)
    np.testing.assert_allclose(heave["samples"][1], alone["values"]["heave_acc_rms"], rtol=1e-12, atol=0)
    assert "ensemble" not in alone


@pytest.mark.parametrize("argv, message", [
    (["--sine", "1", "0.01", "--linear", "--seeds", "2"], "--seeds"),
    (["--road-class", "C", "--duration", "1", "--linear", "--seeds", "0"], "--seeds"),
    (["--road-class", "C", "--duration", "1", "--linear", "--start", "up"], "--start"),
])
def test_bad_seeds_and_start_are_one_line_and_exit_2(tmp_path, capsys, argv, message):
    out = tmp_path / "out"
    try:
        code = main(["simulate", *argv, "--out", str(out)])
    except SystemExit as exc:                      # argparse's own refusal of a choice
        code = exc.code
    stdout, err = capsys.readouterr()
    assert code == 2 and stdout == "" and err.strip().count("\n") <= 1 and message in err
    assert not out.exists()


def test_the_progress_bar_spans_every_seed(tmp_path, capsys, monkeypatch):
    """With --seeds N the one bar runs over the N runs' simulated time, each run after the one before."""
    from hiirs.cli import cmd_simulate

    seen = []

    class Bar:
        def __init__(self, total, **kwargs):
            seen.append(("total", total))

        def advance_to(self, done):
            seen.append(("at", done))

        def close(self):
            seen.append(("closed", None))

    monkeypatch.setattr(cmd_simulate, "Progress", Bar)
    argv = ["simulate", "--config", "physical_hiirs", "--road-class", "C", "--duration", "0.2", "--seeds", "3",
            "--no-energy", "--progress", "--out", str(tmp_path / "o")]
    assert main(argv) == 0
    capsys.readouterr()
    at = [x for k, x in seen if k == "at"]
    assert seen[0] == ("total", pytest.approx(0.6)) and seen[-1] == ("closed", None)
    assert np.all(np.diff(at) >= 0) and at[-1] <= 0.6 + 1e-9
    assert [any(lo < x <= lo + 0.2 + 1e-9 for x in at) for lo in (0.0, 0.2, 0.4)] == [True] * 3
