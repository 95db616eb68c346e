"""hiirs validate-linear: the frequency model against the nonlinear simulation (short runs)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from hiirs.cli.main import main
from hiirs.config import build_model, build_system, load_config
from hiirs.energy import road_mean_power
from hiirs.errors import ConfigError, ModelError
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.analysis.validity import validate_linear

SHORT = dict(duration=0.5, warmup=0.25)


@pytest.fixture(scope="module")
def table():
    cfg = load_config("physical_hiirs")
    return validate_linear(build_model(cfg), cfg.road, cfg.analysis.band, classes=("C",), speeds_kmh=(72.0,),
                           **SHORT)


def test_frequency_side_is_the_frequency_model(table):
    cfg = load_config("physical_hiirs")
    system = build_system(cfg)
    power = road_mean_power(system, road_spectrum(cfg.road, "C"), coherence_model(cfg.road), 20.0,
                            band=cfg.analysis.band).total_harvested
    case = table.cases[0]
    assert case.comparison("harvested_power").frequency == pytest.approx(power, rel=1e-12, abs=0)
    # the assumed mean pressures are the accumulators' mean pressures (the charge)
    for node in ("motor_in", "motor_out", "left_upper", "right_lower"):
        assert case.comparison(f"pressure[{node}]").frequency == pytest.approx(1.77e6, rel=1e-12, abs=0)


def test_differences_and_physics(table):
    case = table.cases[0]
    for c in case.comparisons:
        assert c.difference == pytest.approx(c.time - c.frequency, rel=1e-12, abs=1e-12)
        assert c.relative == pytest.approx((c.time - c.frequency) / abs(c.frequency), rel=1e-12, abs=1e-12)
    # the rectifier sends the flow through the motor; the linearised bridge bypasses it
    p = case.comparison("harvested_power")
    assert p.time > 100 * p.frequency > 0
    assert not case.turns_backwards
    assert case.motor_min_speed["motor"] >= -case.reverse_allowance["motor"]
    assert case.comparison("pressure[motor_in]").time > 1.77e6 > case.comparison("pressure[motor_out]").time
    assert case.cavitation_time >= 0.0
    assert np.isfinite(case.settling) and case.settling >= 0.0


def test_json_has_units_provenance_and_differences(tmp_path, capsys):
    out = tmp_path / "v"
    assert main(["validate-linear", "--classes", "C", "--speeds", "72", "--duration", "0.5", "--warmup", "0.25",
                 "--out", str(out), "--quiet"]) == 0
    table_text = capsys.readouterr().out
    data = json.loads((out / "validity.json").read_text())
    assert data["config"] == "physical_hiirs"
    assert "provenance" in data and data["units"]["harvested_power"] == "W"
    assert data["units"]["pressure[motor_in]"] == "Pa"
    case = data["cases"][0]
    assert (case["road_class"], case["speed_kmh"]) == ("C", 72.0)
    for name, value in case["time"].items():
        assert case["difference"][name] == pytest.approx(value - case["frequency"][name], rel=1e-12, abs=1e-9)
    text = (out / "validity.txt").read_text()
    assert "harvested_power" in text and text.startswith("#")
    assert "harvested_power" in table_text


@pytest.mark.parametrize("argv, key", [
    (["--speeds", "0"], "--speed"),
    (["--rtol", "2"], "--rtol"),
    (["--duration", "-1"], "--duration"),
    (["--duration", "1e-9"], "--duration: got 1e-09, expected at least two output steps"),   # was 'summary: ...'
    (["--charge-pressure", "0.5 MPa"], "charge_pressure"),
    (["--config", "paper"], "mean_pressure"),
])
def test_bad_input_is_one_line_exit_2(argv, key, capsys):
    assert main(["validate-linear", "--classes", "C", "--speeds", "72", "--duration", "1", *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and key in err


def test_bad_charge_pressure_in_python():
    cfg = load_config("physical_hiirs")
    with pytest.raises(ConfigError, match="accumulator 'ha'"):
        build_model(cfg, charge_pressure=0.7e6)
    with pytest.raises(ModelError, match="linear"):
        validate_linear(build_model(cfg, linear=True), cfg.road, cfg.analysis.band, classes=("C",),
                        speeds_kmh=(72.0,), **SHORT)


@pytest.mark.parametrize("cached", [False, True])
def test_a_first_compiled_run_says_it_compiles(tmp_path, capsys, monkeypatch, cached):
    """Its bar over the roads stands still while the engine compiles: with progress shown, one line
    says so before the first road when no build is cached; nothing when one is."""
    from hiirs.numerics import kernel_cache
    from hiirs.numerics.ode.methods import COMPILED_METHOD

    monkeypatch.setattr(kernel_cache, "engine_cached", lambda: cached)
    assert main(["validate-linear", "--classes", "C", "--speeds", "72", "--duration", "0.2", "--warmup", "0.1",
                 "--method", COMPILED_METHOD, "--progress", "--out", str(tmp_path / "v")]) == 0
    err = capsys.readouterr().err
    lines = [ln for ln in err.replace("\r", "\n").splitlines() if "compiling" in ln]
    assert len(lines) == (0 if cached else 1)
    if not cached:
        assert lines[0].startswith(f"validate-linear: compiling the {COMPILED_METHOD} engine")
