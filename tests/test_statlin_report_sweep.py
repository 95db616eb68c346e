"""``hiirs report`` and ``hiirs sweep`` with the statistical linearisation."""

from __future__ import annotations

import json
import textwrap

import numpy as np
import pytest

from hiirs.analysis.road_response import road_response_from_psd
from hiirs.analysis.road_transfer import road_transfer
from hiirs.cli.main import main
from hiirs.config import build_model, load_config, with_overrides
from hiirs.energy import road_mean_power
from hiirs.numerics.grid import FrequencyGrid
from hiirs.errors import ModelError
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.tracks import wheel_positions_psd
from hiirs.statlin.fixedpoint import fixed_point, statistical_linearisation
from hiirs.sweep.runner import read_csv

pytestmark = pytest.mark.filterwarnings("error")

SPEED = 20.0  # m/s, 72 km/h
N_FREQ = 300
SPEC = f"""
config = "physical_hiirs"

[[parameters]]
key = "components.la.precharge_pressure"
values = ["0.1 MPa", "1.5 MPa"]

[[parameters]]
key = "components.motor.load_resistance"
values = ["10 ohm", "20 ohm"]

[metrics]
names = ["heave_acc_rms", "roll_acc_rms", "harvested_power", "road_power", "efficiency", "travel[left]_rms"]
roads = [{{class = "C", speed_kmh = 72}}]
n_freq = {N_FREQ}
linearisation = "statistical"
"""


def _write(tmp_path, text):
    spec = tmp_path / "s.toml"
    spec.write_text(textwrap.dedent(text))
    return spec


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("statsweep")
    out = tmp / "o.csv"
    assert main(["sweep", "--spec", str(_write(tmp, SPEC)), "--out", str(out), "--quiet", "--workers", "1"]) == 0
    header, data, units = read_csv(out, units=True)
    return dict(zip(header, data.T)), dict(zip(header, units))


@pytest.fixture(scope="module")
def preset_point():
    cfg = load_config("physical_hiirs", ())
    spectrum, coh = road_spectrum(cfg.road, "C"), coherence_model(cfg.road)
    model = build_model(cfg)
    return (cfg, statistical_linearisation(model, spectrum, coh, SPEED, band=cfg.analysis.band),
            fixed_point(model, spectrum, coh, SPEED, band=cfg.analysis.band))


def test_sweep_columns_and_units(sweep):
    cols, units = sweep
    cfg = load_config("physical_hiirs", ())
    assert units["heave_acc_rms"] == "m/s^2" and units["harvested_power"] == "W"
    for node in cfg.network.all_nodes:
        assert units[f"mean_pressure[{node}]"] == "Pa"
    assert units["statlin_converged"] == "1" and units["statlin_iterations"] == "1"
    assert cols["design"].tolist() == [0, 1, 2, 3]


def test_a_failed_fixed_point_is_a_flagged_row(sweep):
    cols, _ = sweep
    base = load_config("physical_hiirs", ())
    failed = np.zeros(len(cols["design"]), dtype=bool)
    for d, (pp, r) in enumerate(zip(cols["components.la.precharge_pressure"], cols["components.motor.load_resistance"])):
        cfg = with_overrides(base, [f"components.la.precharge_pressure={float(pp)!r}",
                                   f"components.motor.load_resistance={float(r)!r}"])
        try:
            fixed_point(build_model(cfg), road_spectrum(cfg.road, "C"), coherence_model(cfg.road), SPEED,
                        band=cfg.analysis.band)
        except ModelError:
            failed[d] = True
    assert failed.tolist() == [False, False, True, False]    # the low-pressure accumulator runs empty
    assert len(cols["design"]) == 4                          # kept, not dropped
    np.testing.assert_array_equal(cols["statlin_converged"], np.where(failed, 0.0, 1.0))
    for name in ("heave_acc_rms", "harvested_power", "efficiency", "mean_pressure[hp]", "statlin_iterations"):
        assert np.isnan(cols[name][failed]).all(), name
        assert np.isfinite(cols[name][~failed]).all(), name
    assert ((cols["statlin_iterations"][~failed] > 1) & (cols["statlin_iterations"][~failed] < 30)).all()
    # not a linear fallback: the linear model's bypassing bridge harvests three orders of magnitude less
    assert (cols["harvested_power"][~failed] > 50.0).all()


def test_a_sweep_row_is_the_single_design_fixed_point(sweep, preset_point):
    cols, _ = sweep
    cfg, result, fp = preset_point
    row = int(np.flatnonzero((cols["components.la.precharge_pressure"] == 1e5)
                             & (cols["components.motor.load_resistance"] == 10.0))[0])
    for node, p in result.mean_pressure.items():
        np.testing.assert_allclose(cols[f"mean_pressure[{node}]"][row], p, rtol=1e-12, atol=0)
    assert cols["statlin_iterations"][row] == result.iterations
    # the StatLinResult's own statistics, on its own frequency grids
    np.testing.assert_allclose(cols["heave_acc_rms"][row], float(result.response.heave_acc_rms), rtol=5e-3, atol=0)
    np.testing.assert_allclose(cols["roll_acc_rms"][row], float(result.response.roll_acc_rms), rtol=5e-3, atol=0)
    np.testing.assert_allclose(cols["harvested_power"][row], result.harvested_power, rtol=1e-4, atol=0)
    # the same equivalent circuit, evaluated per design on the sweep's grid: equal to rounding
    band = cfg.analysis.band
    f = FrequencyGrid.from_band(band, N_FREQ).f
    spectrum, coh = road_spectrum(cfg.road, "C"), coherence_model(cfg.road)
    res = road_response_from_psd(road_transfer(fp.equivalent, f),
                                 wheel_positions_psd(fp.equivalent.mechanics, spectrum, coh, SPEED, f),
                                 speed=SPEED, band=band)
    for name in ("heave_acc_rms", "roll_acc_rms", "travel[left]_rms"):
        np.testing.assert_allclose(cols[name][row], res.rms[name.removesuffix("_rms")], rtol=1e-9, atol=0)
    p = road_mean_power(fp.equivalent, spectrum, coh, SPEED, FrequencyGrid.from_band(band, N_FREQ))
    total = p.total_harvested + result.harvested_mean
    np.testing.assert_allclose(cols["harvested_power"][row], total, rtol=1e-9, atol=0)
    np.testing.assert_allclose(cols["road_power"][row], float(np.sum(p.road_input)), rtol=1e-9, atol=0)
    np.testing.assert_allclose(cols["efficiency"][row], total / float(np.sum(p.road_input)), rtol=1e-9, atol=0)


def test_the_other_design_is_its_own_fixed_point(sweep):
    cols, _ = sweep
    row = int(np.flatnonzero((cols["components.la.precharge_pressure"] == 1e5)
                             & (cols["components.motor.load_resistance"] == 20.0))[0])
    cfg = with_overrides(load_config("physical_hiirs", ()), ["components.motor.load_resistance=20.0"])
    fp = fixed_point(build_model(cfg), road_spectrum(cfg.road, "C"), coherence_model(cfg.road), SPEED,
                     band=cfg.analysis.band)
    for node, p in fp.mean_pressure.items():
        np.testing.assert_allclose(cols[f"mean_pressure[{node}]"][row], p, rtol=1e-12, atol=0)


@pytest.mark.parametrize("edit, key", [
    (('linearisation = "statistical"', 'linearisation = "gaussian"'), "metrics.linearisation"),
    (('"travel[left]_rms"]', '"travel[left]_rms", "bounce_frequency_hz"]'), "metrics.names.6"),
    (('components.la.precharge_pressure', 'components.la.mean_pressure'), "parameters.0.key"),
    (('config = "physical_hiirs"', ''), "charge pressure"),
    (('linearisation = "statistical"', 'linearisation = "statistical"\nleg_law = "stick-slip-remnant"'),
     "metrics.leg_law"),
    (('linearisation = "statistical"', 'linearisation = "statistical"\nleg_law = "pulsation"'), "metrics.leg_law"),
    (('linearisation = "statistical"', 'linearisation = "linear"\nleg_law = "relay-pulsation"'), "metrics.leg_law"),
])
def test_bad_statistical_spec_is_one_line_exit_2(tmp_path, capsys, edit, key):
    spec = _write(tmp_path, SPEC.replace(*edit))
    assert main(["sweep", "--spec", str(spec), "--out", str(tmp_path / "o.csv"), "--quiet", "--workers", "1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and key in err and "Traceback" not in err
    assert not (tmp_path / "o.csv").exists()


def test_a_pulsation_sweep_row_is_its_single_design_fixed_point(tmp_path):
    """``metrics.leg_law = "relay-pulsation"``: each row is that law's own fixed point, not the relay's."""
    text = SPEC.replace('linearisation = "statistical"', 'linearisation = "statistical"\nleg_law = "relay-pulsation"')
    text = text.replace('values = ["0.1 MPa", "1.5 MPa"]', 'values = ["0.1 MPa"]')
    text = text.replace('values = ["10 ohm", "20 ohm"]', 'values = ["20 ohm"]')
    out = tmp_path / "o.csv"
    assert main(["sweep", "--spec", str(_write(tmp_path, text)), "--out", str(out), "--quiet", "--workers", "1"]) == 0
    header, data, _ = read_csv(out, units=True)
    cols = dict(zip(header, data.T))
    cfg = with_overrides(load_config("physical_hiirs", ()), ["components.la.precharge_pressure=1e5",
                                                              "components.motor.load_resistance=20.0"])
    args = (build_model(cfg), road_spectrum(cfg.road, "C"), coherence_model(cfg.road), SPEED)
    pumped = fixed_point(*args, band=cfg.analysis.band, leg_law="relay-pulsation")
    relay = fixed_point(*args, band=cfg.analysis.band)
    for node, p in pumped.mean_pressure.items():
        np.testing.assert_allclose(cols[f"mean_pressure[{node}]"][0], p, rtol=1e-12, atol=0)
    assert cols["statlin_iterations"][0] == pumped.iterations
    assert abs(cols["mean_pressure[motor_out]"][0] / relay.mean_pressure["motor_out"] - 1.0) > 1e-4
    # the accelerations are those of the law's own equivalent circuit, the struts' damping included
    band = cfg.analysis.band
    f = FrequencyGrid.from_band(band, N_FREQ).f
    res = road_response_from_psd(road_transfer(pumped.equivalent, f),
                                 wheel_positions_psd(pumped.equivalent.mechanics, *args[1:], f), speed=SPEED, band=band)
    for name in ("heave_acc_rms", "roll_acc_rms", "travel[left]_rms"):
        np.testing.assert_allclose(cols[name][0], res.rms[name.removesuffix("_rms")], rtol=1e-9, atol=0)
    assert not np.array_equal(pumped.equivalent.mechanics.damping, pumped.system.mechanics.damping)


def test_linear_is_the_sweep_default(tmp_path):
    text = SPEC.replace('config = "physical_hiirs"', "").replace(  # the paper preset
        "components.la.precharge_pressure", "components.motor.inertia").replace(
        '["0.1 MPa", "1.5 MPa"]', '["0.0005 kg*m^2", "0.001 kg*m^2"]')
    tables = []
    for variant in (text.replace('linearisation = "statistical"\n', ""),
                    text.replace('"statistical"', '"linear"')):
        out = tmp_path / f"o{len(tables)}.csv"
        assert main(["sweep", "--spec", str(_write(tmp_path, variant)), "--out", str(out), "--quiet",
                     "--workers", "1"]) == 0
        tables.append(read_csv(out))
    assert tables[0][0] == tables[1][0] and "statlin_converged" not in tables[0][0]
    np.testing.assert_array_equal(tables[0][1], tables[1][1])


@pytest.fixture(scope="module")
def statistical_report(tmp_path_factory):
    out = tmp_path_factory.mktemp("statreport")
    assert main(["report", "--config", "physical_hiirs", "--out", str(out), "--quiet", "--road-class", "C",
                 "--speed", "72", "--linearisation", "statistical"]) == 0
    return out


def test_statistical_report(statistical_report, preset_point):
    _, result, _ = preset_point
    data = json.loads((statistical_report / "results.json").read_text("utf-8"))
    assert data["failed"] == []
    road, power = data["sections"]["road"]["numbers"], data["sections"]["power"]["numbers"]
    assert road["linearisation"] == power["linearisation"] == "statistical"
    assert "--linearisation" in data["provenance"]["command"]
    np.testing.assert_allclose(road["hiirs/C/72"]["heave_acc_rms"], float(result.response.heave_acc_rms),
                               rtol=5e-3, atol=0)
    np.testing.assert_allclose(power["C/72"]["total_harvested_w"], result.harvested_power, rtol=1e-4, atol=0)
    for node, p in result.mean_pressure.items():
        np.testing.assert_allclose(power["C/72"]["mean_pressure_pa"][node], p, rtol=1e-12, atol=0)
    assert (statistical_report / "mean_pressure.csv").exists()
    md = (statistical_report / "report.md").read_text("utf-8")
    assert "Linearisation: statistical" in md
    assert data["sections"]["sensitivity"]["numbers"]["linearisation"] == "statistical"


def test_report_rejects_a_circuit_without_one_charge(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["road", "--road-class", "C", "--speed", "72", "--suspension", "hiirs",
                 "--linearisation", "statistical"]) == 2
    road_err = capsys.readouterr().err.split(": error: ", 1)[1]
    assert main(["report", "--out", "x", "--road-class", "C", "--speed", "72", "--linearisation", "statistical"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and err.split(": error: ", 1)[1] == road_err
    assert not (tmp_path / "x").exists()


def test_linear_is_the_report_default(tmp_path, roll_plane_report):
    """The run without --linearisation is the session's shared one (the same command line)."""
    linear = tmp_path / "r1"
    assert main(["report", "--config", "roll_plane_his", "--out", str(linear), "--quiet", "--road-class", "C",
                 "--speed", "72", "--linearisation", "linear"]) == 0
    docs = []
    for out in (roll_plane_report, linear):
        docs.append(json.loads((out / "results.json").read_text("utf-8")))
        assert not (out / "mean_pressure.csv").exists()
        assert "Linearisation" not in (out / "report.md").read_text("utf-8")
    assert docs[0]["sections"] == docs[1]["sections"]
    assert all("linearisation" not in s["numbers"] for s in docs[0]["sections"].values())


def test_the_report_takes_the_leg_law_to_its_fixed_points():
    """``hiirs report --linearisation statistical --leg-law relay-pulsation``: the road section's fixed
    points are that law's, and its numbers say so."""
    from hiirs.report.design import design_steps

    cfg = load_config("physical_hiirs", ())
    steps = dict((key, fn) for key, _, fn in design_steps(["C"], [72.0], "statistical", leg_law="relay-pulsation"))
    ctx: dict = {}
    section = steps["road"](cfg, ctx)
    fp = ctx["fixed_points"][("C", 72.0)]
    assert fp.leg_law == "relay-pulsation" and section.numbers["leg_law"] == "relay-pulsation"
    direct = fixed_point(build_model(cfg), road_spectrum(cfg.road, "C"), coherence_model(cfg.road), SPEED,
                         band=cfg.analysis.band, leg_law="relay-pulsation")
    np.testing.assert_allclose(fp.solution.pressure, direct.solution.pressure, rtol=1e-12, atol=0)


def test_the_sweep_and_command_line_leg_laws_are_the_circuit_laws():
    from pathlib import Path

    from hiirs.cli.leg_law import CIRCUIT_LEG_LAWS as cli
    from hiirs.errors import ConfigError
    from hiirs.statlin.leg_laws import CIRCUIT_LEG_LAWS, LEG_LAWS, REMNANT_LAWS
    from hiirs.sweep.spec import _leg_law

    assert cli == CIRCUIT_LEG_LAWS and set(CIRCUIT_LEG_LAWS) | set(REMNANT_LAWS) == set(LEG_LAWS)
    assert "relay-pulsation" in CIRCUIT_LEG_LAWS and "stick-slip-remnant" not in CIRCUIT_LEG_LAWS
    assert [_leg_law({"leg_law": law}, "statistical") for law in CIRCUIT_LEG_LAWS] == list(CIRCUIT_LEG_LAWS)
    for law in REMNANT_LAWS:
        with pytest.raises(ConfigError):
            _leg_law({"leg_law": law}, "statistical")
    schema = json.loads((Path(__file__).resolve().parents[1] / "schemas" / "optimise.schema.json").read_text())
    assert schema["properties"]["search"]["properties"]["leg_law"]["enum"] == list(CIRCUIT_LEG_LAWS), \
        "front.json's schema names the laws the search takes"
