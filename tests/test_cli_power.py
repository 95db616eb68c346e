"""``hiirs power``: JSON content, agreement with the API, and bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hiirs.cli.main import main
from hiirs.config import build_system, load_config
from hiirs.energy import road_mean_power
from hiirs.numerics.grid import FrequencyGrid
from hiirs.road.settings import coherence_model, road_spectrum


def test_json_matches_the_api(capsys):
    assert main(["power", "--road-class", "C", "--speed", "36,108", "--points", "600", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["speeds_kmh"] == [36.0, 108.0]
    cfg = load_config()
    ref = road_mean_power(build_system(cfg), road_spectrum(cfg.road, "C"), coherence_model(cfg.road),
                          108 / 3.6, FrequencyGrid.from_band(cfg.analysis.band, 600))
    np.testing.assert_allclose(out["results"][1]["total_harvested_w"], ref.total_harvested, rtol=1e-12, atol=0)
    assert out["results"][0]["total_harvested_w"] < out["results"][1]["total_harvested_w"]


def test_bad_speed_and_class(capsys):
    assert main(["power", "--road-class", "C", "--speed", "36,-5"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["hiirs power: error: --speed: got -5.0, expected a vehicle speed with 0 < value <= 300 km/h"]
    with pytest.raises(SystemExit) as exc:          # argparse's line (tests/test_cli_core.py)
        main(["power", "--road-class", "Q", "--speed", "36"])
    assert exc.value.code == 2 and "argument --road-class" in capsys.readouterr().err
    assert main(["power", "--road-class", "C", "--speed", "fast"]) == 2
    assert "--speed: got 'fast'" in capsys.readouterr().err


def test_speeds_take_units(capsys):
    """A plain number is km/h; a quantity is converted (the results are those of the km/h values)."""
    assert main(["power", "--road-class", "C", "--speed", "36,72", "--points", "200", "--json"]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert main(["power", "--road-class", "C", "--speed", "10 m/s, 72 km/h", "--points", "200", "--json"]) == 0
    units = json.loads(capsys.readouterr().out)
    assert units["speeds_kmh"] == [36.0, 72.0]
    assert [r["total_harvested_w"] for r in units["results"]] == [r["total_harvested_w"] for r in plain["results"]]
    assert main(["power", "--road-class", "C", "--speed", "400 km/h"]) == 2
    assert capsys.readouterr().err.strip() == ("hiirs power: error: --speed: got '400 km/h', expected a vehicle "
                                               "speed with 0 < value <= 300 km/h")
    assert main(["power", "--road-class", "C", "--speed", "3 kg"]) == 2
    assert "--speed: got '3 kg', expected speeds in km/h, or with a unit" in capsys.readouterr().err
