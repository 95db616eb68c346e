"""``hiirs road`` and ``hiirs road-profile``: output, JSON content and exit codes."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hiirs.cli.main import main
from hiirs.road import RoadProfile


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_road_json_both(capsys):
    data = _json(capsys, ["road", "--road-class", "B", "--speed", "72", "--json", "--points", "600"])
    assert data["road_class"] == "B" and data["coherence"] == "isotropic"
    assert set(data["suspensions"]) == {"hiirs", "traditional"}
    h = data["suspensions"]["hiirs"]
    np.testing.assert_allclose(h["speed_m_s"], 20.0, rtol=1e-14, atol=0)
    for key in ("heave_acc_rms", "roll_acc_rms", "travel[left]_rms", "tyre_load[right]_rms", "heave_acc_rms_wk"):
        assert h["values"][key] > 0.0
    assert {"stroke_usage[left]", "stroke_usage[right]"} <= set(h["values"])
    assert h["units"]["heave_acc_rms_wk"] == "m/s^2" and h["units"]["stroke_usage[left]"] == "1"
    np.testing.assert_allclose(h["band_hz"], [0.5, 50.0], rtol=1e-14, atol=0)


def test_road_class_scaling_through_cli(capsys):
    argv = ["road", "--speed", "36", "--json", "--points", "400", "--suspension", "traditional"]
    b = _json(capsys, argv + ["--road-class", "B"])["suspensions"]["traditional"]
    c = _json(capsys, argv + ["--road-class", "C"])["suspensions"]["traditional"]
    np.testing.assert_allclose(c["values"]["heave_acc_rms"] / b["values"]["heave_acc_rms"], 2.0, rtol=1e-12, atol=0)


def test_road_coherent_has_no_roll(capsys):
    data = _json(capsys, ["road", "--road-class", "C", "--speed", "50", "--json", "--points", "400",
                          "--coherence", "coherent", "--suspension", "traditional"])
    r = data["suspensions"]["traditional"]["values"]
    np.testing.assert_allclose(r["roll_acc_rms"], 0.0, rtol=0, atol=1e-7 * r["heave_acc_rms"])


def test_road_table(capsys):
    assert main(["road", "--road-class", "B", "--speed", "108", "--points", "400"]) == 0
    out = capsys.readouterr().out
    assert "heave_acc_rms" in out and "traditional" in out and "tyre_load[left]_rms" in out


@pytest.mark.parametrize("argv", [        # an unknown class: tests/test_cli_core.py (argparse's line)
    ["road", "--road-class", "B", "--speed", "0"],
    ["road", "--road-class", "B", "--speed", "-10"],
    ["road", "--road-class", "B", "--speed", "nan"],
    ["road-profile", "--road-class", "B", "--length", "10.01", "--dx", "0.05", "--out", "never.csv"],
    ["road-profile", "--road-class", "B", "--length", "-5", "--out", "never.csv"],
])
def test_bad_input_exit_2(capsys, argv, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "error:" in err and "Traceback" not in err
    assert not (tmp_path / "never.csv").exists()


def test_road_profile(tmp_path, capsys):
    out = tmp_path / "road.csv"
    argv = ["road-profile", "--road-class", "B", "--length", "200", "--dx", "0.05", "--seed", "1",
            "--out", str(out)]
    assert main(argv) == 0
    assert "wrote" in capsys.readouterr().out
    prof = RoadProfile.from_csv(out)
    assert prof.x.size == 4000
    np.testing.assert_allclose(prof.x[1] - prof.x[0], 0.05, rtol=1e-12, atol=0)
    first = out.read_bytes()
    assert main(argv) == 0
    assert out.read_bytes() == first  # seeded


def test_one_name_per_quantity_across_commands(capsys, tmp_path):
    """road --json, the sweep CSV and the catalogue spell the weighted heave RMS alike."""
    from hiirs import outputs

    road = _json(capsys, ["road", "--road-class", "B", "--speed", "72", "--json", "--points", "200",
                          "--suspension", "hiirs"])["suspensions"]["hiirs"]["values"]
    for name in road:
        outputs.split_name(name)  # every key is a catalogue name
    spec = tmp_path / "s.toml"
    spec.write_text('''[[parameters]]
key = "components.ha.mean_pressure"
values = ["1.5 MPa", "2 MPa"]

[sampling]
method = "grid"

[metrics]
names = ["heave_acc_rms_wk", "travel[left]_rms"]
roads = [{class = "B", speed_kmh = 72}]
n_freq = 64
''', "utf-8")
    assert main(["sweep", "--spec", str(spec), "--out", str(tmp_path / "s.csv")]) == 0
    header = [ln for ln in (tmp_path / "s.csv").read_text("utf-8").splitlines() if not ln.startswith("#")][0]
    assert "heave_acc_rms_wk [m/s^2]" in header and "heave_acc_rms_wk" in road


def test_a_length_that_is_no_whole_number_of_steps_is_named_by_its_option(capsys, tmp_path, monkeypatch):
    """The synthesis names the length ``road.length`` (the library's key); the command names ``--length``."""
    monkeypatch.chdir(tmp_path)
    assert main(["road-profile", "--road-class", "B", "--length", "10.01", "--dx", "0.05", "--out", "never.csv"]) == 2
    err = capsys.readouterr().err
    assert err == ("hiirs road-profile: error: --length: got 10.01, expected an integer multiple (>= 4) of "
                   "--dx = 0.05\n")
    assert list(tmp_path.iterdir()) == []
