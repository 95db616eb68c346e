"""``hiirs road`` and ``hiirs power`` with ``--linearisation statistical``."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hiirs.analysis.random_response import road_response, road_transfer
from hiirs import defaults
from hiirs.numerics.grid import FrequencyGrid, union_band
from hiirs.cli.main import main
from hiirs.config import build_model, load_config
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.statlin.fixedpoint import statistical_linearisation

pytestmark = pytest.mark.filterwarnings("error")

PHYS = ["--config", "physical_hiirs"]


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


@pytest.fixture(scope="module")
def fixed_point():
    cfg = load_config("physical_hiirs", ())
    return cfg, statistical_linearisation(build_model(cfg), road_spectrum(cfg.road, "C"), coherence_model(cfg.road),
                                          20.0, band=cfg.analysis.band)


def test_road_statistical_json_is_the_api(capsys, fixed_point):
    cfg, fp = fixed_point
    data = _json(capsys, ["road", *PHYS, "--road-class", "C", "--speed", "72", "--points", "600",
                          "--linearisation", "statistical", "--json"])
    assert data["linearisation"] == "statistical"
    f = FrequencyGrid.from_band(union_band(cfg.analysis.band, defaults.get("road.peak_band")), 600).f
    ref = road_response(road_transfer(fp.system, f), road_spectrum(cfg.road, "C"), coherence_model(cfg.road), 20.0,
                        band=cfg.analysis.band)
    h = data["suspensions"]["hiirs"]["values"]
    np.testing.assert_allclose(h["heave_acc_rms"], float(ref.heave_acc_rms), rtol=1e-9, atol=0)
    np.testing.assert_allclose(h["roll_acc_rms"], float(ref.roll_acc_rms), rtol=1e-9, atol=0)
    sl = data["statistical_linearisation"]
    assert sl["iterations"] == fp.iterations < 30
    for node in ("motor_in", "motor_out", "left_upper"):
        np.testing.assert_allclose(sl["mean_pressure"][node], fp.mean_pressure[node], rtol=1e-12, atol=0)
    np.testing.assert_allclose(sl["harvested_power"], fp.harvested_power, rtol=1e-12, atol=0)
    # the traditional car has no circuit: the same as with the linear model
    lin = _json(capsys, ["road", *PHYS, "--road-class", "C", "--speed", "72", "--points", "600", "--json"])
    assert lin["linearisation"] == "linear"
    assert data["suspensions"]["traditional"] == lin["suspensions"]["traditional"]
    assert h["heave_acc_rms"] > 1.3 * lin["suspensions"]["hiirs"]["values"]["heave_acc_rms"]


def _content(doc):
    """The document without its provenance (which records the command line)."""
    return {k: v for k, v in doc.items() if k != "provenance"}


def test_linear_is_the_default(capsys):
    argv = ["road", "--road-class", "B", "--speed", "36", "--points", "200", "--json"]
    a = _json(capsys, argv)
    b = _json(capsys, argv + ["--linearisation", "linear"])
    assert _content(a) == _content(b) and a["linearisation"] == "linear"
    argv = ["power", *PHYS, "--road-class", "B", "--speed", "36", "--points", "200", "--json"]
    assert _content(_json(capsys, argv)) == _content(_json(capsys, argv + ["--linearisation", "linear"]))


def test_power_statistical(capsys, fixed_point):
    _, fp = fixed_point
    data = _json(capsys, ["power", *PHYS, "--road-class", "C", "--speed", "72", "--points", "600",
                          "--linearisation", "statistical", "--json"])
    r = data["results"][0]
    np.testing.assert_allclose(r["total_harvested_w"], fp.harvested_power, rtol=1e-12, atol=0)
    np.testing.assert_allclose(r["mean_flow_harvested_w"] + r["fluctuation"]["total_harvested_w"],
                               r["total_harvested_w"], rtol=1e-12, atol=0)
    # the rectifier: the linear model's bypassing bridge harvests three orders of magnitude less
    lin = _json(capsys, ["power", *PHYS, "--road-class", "C", "--speed", "72", "--points", "600", "--json"])
    assert r["total_harvested_w"] > 1000 * lin["results"][0]["total_harvested_w"]
    assert main(["power", *PHYS, "--road-class", "C", "--speed", "72", "--points", "600",
                 "--linearisation", "statistical"]) == 0
    out = capsys.readouterr().out
    assert "statistical linearisation" in out and "72.0" in out


def test_bad_input_is_one_line(capsys):
    assert main(["road", "--road-class", "C", "--speed", "72", "--linearisation", "statistical",
                 "--suspension", "hiirs"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "charge pressure" in err[0]
    with pytest.raises(SystemExit) as exc:
        main(["power", "--road-class", "C", "--speed", "72", "--linearisation", "gaussian"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--linearisation" in err[0]


def test_the_leg_law_is_chosen_on_the_command_line(capsys):
    """``--leg-law relay-pulsation``: the law's own fixed point in ``hiirs road`` and ``hiirs power``."""
    cfg = load_config("physical_hiirs", ())
    fp = statistical_linearisation(build_model(cfg), road_spectrum(cfg.road, "C"), coherence_model(cfg.road), 20.0,
                                   band=cfg.analysis.band, leg_law="relay-pulsation")
    road = _json(capsys, ["road", *PHYS, "--road-class", "C", "--speed", "72", "--points", "600",
                          "--linearisation", "statistical", "--leg-law", "relay-pulsation", "--json"])
    doc = road["statistical_linearisation"]
    assert doc["leg_law"] == "relay-pulsation" and doc["iterations"] == fp.iterations
    np.testing.assert_allclose(doc["mean_pressure"]["motor_out"], fp.mean_pressure["motor_out"], rtol=1e-12, atol=0)
    power = _json(capsys, ["power", *PHYS, "--road-class", "C", "--speed", "72", "--points", "600",
                           "--linearisation", "statistical", "--leg-law", "relay-pulsation", "--json"])
    np.testing.assert_allclose(power["results"][0]["total_harvested_w"], fp.harvested_power, rtol=1e-12, atol=0)
    assert power["results"][0]["statistical_linearisation"]["leg_law"] == "relay-pulsation"


@pytest.mark.parametrize("argv, word", [
    (["road", *PHYS, "--road-class", "C", "--speed", "72", "--leg-law", "relay-pulsation"], "--leg-law"),
    (["power", *PHYS, "--road-class", "C", "--speed", "72", "--linearisation", "linear", "--leg-law", "stick-slip"],
     "--leg-law"),
])
def test_a_leg_law_without_the_statistical_linearisation_is_one_line(capsys, argv, word):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and word in err[0] and "--linearisation statistical" in err[0]


def test_the_remnant_law_is_not_a_command_line_choice(capsys):
    """Its accelerations' variance lies partly outside the equivalent circuit the commands tabulate."""
    with pytest.raises(SystemExit) as exc:
        main(["road", *PHYS, "--road-class", "C", "--speed", "72", "--linearisation", "statistical",
              "--leg-law", "stick-slip-remnant"])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert "--leg-law" in err[-1]


@pytest.mark.parametrize("command", ["road", "power"])
def test_a_speed_that_moves_nothing_is_named_as_the_speed_given(capsys, command):
    """At 1e-300 km/h the road moves no strut: the fixed point has no leg flow to linearise, and the
    line names --speed with the value as written, not the leg's zero standard deviation."""
    code = main([command, "--config", "physical_hiirs", "--road-class", "C", "--speed", "1e-300",
                 "--linearisation", "statistical"])
    assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"hiirs {command}: error: --speed: got 1e-300, expected a speed at which the road moves the "
                   "struts (the rectifier legs' flows have no variance in the band)"]
