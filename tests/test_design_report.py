"""``hiirs report``: the design report of any configuration."""

from __future__ import annotations

import json

import pytest

from hiirs.cli.main import main
from hiirs.config import load_config


@pytest.fixture(scope="module")
def his_report(roll_plane_report):
    """``hiirs report --config roll_plane_his --quiet --road-class C --speed 72`` (the session's shared run)."""
    return roll_plane_report


def test_report_files_and_sections(his_report):
    for name in ("report.html", "report.md", "results.json", "modes.csv", "road.csv", "power.csv",
                 "cornering.csv", "sensitivity.csv", "frf.png", "circuit.png"):
        assert (his_report / name).stat().st_size > 0, name
    data = json.loads((his_report / "results.json").read_text("utf-8"))
    assert data["failed"] == []
    assert set(data["sections"]) == {"circuit", "modes", "frf", "road", "power", "cornering", "sensitivity"}
    circuit = data["sections"]["circuit"]["numbers"]
    cfg = load_config("roll_plane_his")
    assert (circuit["branches"], circuit["shunts"]) == (len(cfg.network.branches), len(cfg.network.shunts))
    html = (his_report / "report.html").read_text("utf-8")
    assert "hiirs design report: roll_plane_his" in html and "data:image/png;base64" in html


def test_report_shows_the_roll_plane_behaviour(his_report):
    data = json.loads((his_report / "results.json").read_text("utf-8"))
    corner = data["sections"]["cornering"]["numbers"]
    assert corner["hiirs"]["roll_gradient_deg_per_g"] < 0.5 * corner["traditional"]["roll_gradient_deg_per_g"]
    modes = data["sections"]["modes"]["numbers"]
    assert modes["hiirs"]["holds"] and modes["traditional"]["holds"]
    f = {name: {m["label"]: m["frequency_hz"] for m in modes[name]["modes"]} for name in ("hiirs", "traditional")}
    assert f["hiirs"]["heave"] == pytest.approx(f["traditional"]["heave"], rel=0.02, abs=0)
    assert f["hiirs"]["roll"] > 1.3 * f["traditional"]["roll"]


def test_report_of_the_half_car_runs(tmp_path):
    assert main(["report", "--out", str(tmp_path), "--quiet", "--road-class", "B", "--speed", "36"]) == 0
    data = json.loads((tmp_path / "results.json").read_text("utf-8"))
    assert "pitch_acc_rms" not in (tmp_path / "road.csv").read_text("utf-8")
    assert data["sections"]["power"]["numbers"]


@pytest.mark.parametrize("argv", [
    ["report", "--config", "roll_plane_his", "--out", "x", "--road-class", "Q"],
    ["report", "--config", "roll_plane_his", "--out", "x", "--speed", "-3"],
    ["report", "--config", "no_such_preset_or_file", "--out", "x"],
])
def test_report_bad_input_is_one_line_exit_2(argv, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "x").exists()
