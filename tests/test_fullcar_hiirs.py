"""The full-car presets: each axle of a car of dynamic index 1 is the paper's half car."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.config import build_system, load_config, load_preset
from hiirs.errors import ConfigError
from hiirs.modal.solver import modal_analysis
from hiirs.system import frequency_response

F = np.geomspace(0.5, 30.0, 160)
S = 2j * np.pi * F
M, A, B = 2800.0, 1.3, 1.5  # the preset's body: mass, distances of the axles from the centre of gravity
AXLES = {"front": (M * B / (A + B), A, [0, 1], [2, 3]), "rear": (M * A / (A + B), -B, [2, 3], [0, 1])}


@pytest.fixture(scope="module")
def full():
    car = build_system(load_preset("full_car_hiirs"))
    return car, frequency_response(car, S)


def _rel(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def test_preset_is_the_car_the_test_assumes(full):
    car, _ = full
    mech = car.mechanics
    assert mech.dof_names[-3:] == ("heave", "roll", "pitch")
    np.testing.assert_allclose(mech.mass[-1, -1], M * A * B, rtol=1e-12, atol=0)  # dynamic index 1
    np.testing.assert_allclose(mech.wheel_positions, [(A, 0.9), (A, -0.9), (-B, 0.9), (-B, -0.9)], rtol=0, atol=0)


@pytest.mark.parametrize("axle", AXLES)
def test_pitch_plane_decoupling_frf(full, axle):
    """Identical left/right inputs at one axle: that axle's body point, wheels and circuit
    respond as the paper's half car of the axle's share of the mass; the other axle not at all."""
    car, h = full
    share, x, own, other = AXLES[axle]
    half = build_system(load_config(None, [f"vehicle.sprung_mass={share}"]))
    hh = frequency_response(half, S)
    row = car.mechanics.body_point_row(x, 0.0)
    point = np.einsum("n,fn->f", row, h.displacement[:, :, own].sum(axis=2))
    assert _rel(point, hh.displacement[:, 2, :].sum(axis=1)) <= 1e-10
    for k, wheel in enumerate(own):
        assert _rel(h.displacement[:, wheel, own].sum(axis=1), hh.displacement[:, k, :].sum(axis=1)) <= 1e-10
    p_full = h.pressure(f"{axle}_a.x6")[:, own].sum(axis=1)
    assert _rel(p_full, hh.pressure("a.x6").sum(axis=1)) <= 1e-10
    cross = np.einsum("n,fn->f", row, h.displacement[:, :, other].sum(axis=2))
    assert np.max(np.abs(cross)) <= 1e-10 * np.max(np.abs(point))


def test_pure_roll_equals_the_half_car_roll(full):
    """Anti-phase inputs at both axles, no delay: the body rolls as the paper's half car."""
    car, h = full
    signs = np.array([1.0, -1.0, 1.0, -1.0])
    roll = h.displacement[:, car.mechanics.role_index("roll"), :] @ signs
    hh = frequency_response(build_system(load_config()), S)
    assert _rel(roll, hh.displacement[:, 3, :] @ np.array([1.0, -1.0])) <= 1e-10
    for role in ("heave", "pitch"):
        assert np.max(np.abs(h.displacement[:, car.mechanics.role_index(role), :] @ signs)) <= 1e-10 * np.max(np.abs(roll))


@pytest.mark.parametrize("axle", AXLES)
def test_pitch_plane_decoupling_modes(full, axle):
    """Every mode of the axle's half car is a mode of the full car (the eigenvalues to 1e-10)."""
    car, _ = full
    share = AXLES[axle][0]
    half = modal_analysis(build_system(load_config(None, [f"vehicle.sprung_mass={share}"])), real_interval=None)
    whole = modal_analysis(car, real_interval=None)
    assert whole.holds and half.holds
    for mode in half.modes:
        d = np.min(np.abs(whole.eigenvalues - mode.eigenvalue)) / abs(mode.eigenvalue)
        assert d <= 1e-10, (mode.label, d)


@pytest.mark.parametrize("preset", ["full_car_hiirs", "full_car_shared_motor", "roll_plane_his", "pitch_plane_his"])
def test_every_full_car_preset_builds_and_certifies(preset):
    car = build_system(load_preset(preset))
    res = modal_analysis(car, real_interval=None)
    assert res.holds and len(res.modes) >= 7
    assert len({m.label for m in res.modes}) == len(res.modes)


@pytest.mark.parametrize("override, match", [
    (["cylinders.spare.upper_area=1e-3"], "cylinders.spare"),
    (['vehicle.anti_roll_bars.front.struts=["front_left", "middle"]'], "anti_roll_bars.front.struts"),
    (['circuit.chains.0.from="front_centre_upper"'], "circuit.chains.0.from"),
])
def test_bad_full_car_input(override, match):
    with pytest.raises(ConfigError, match=match):
        load_preset("full_car_hiirs", override)


def test_chamber_joined_to_nothing_is_rejected():
    from hiirs.config.tree import read_preset
    from hiirs.config.loader import parse_config

    tree = read_preset("full_car_hiirs")
    tree["circuit"]["chains"] = [c for c in tree["circuit"]["chains"] if not c["name"].startswith("rear")]
    tree["assumptions"] = {k: v for k, v in tree["assumptions"].items() if not k.startswith("circuit")}
    with pytest.raises(ConfigError, match="joined to nothing"):
        parse_config(tree)


def test_full_car_sweep_equals_each_design():
    """The batched sweep of a full car (component and strut keys) equals each design alone."""
    from hiirs.analysis.road_response import road_response_from_psd
    from hiirs.analysis.road_transfer import road_transfer
    from hiirs.config import with_overrides
    from hiirs.energy import road_mean_power
    from hiirs.numerics.grid import FrequencyGrid
    from hiirs.road.settings import coherence_model, road_spectrum
    from hiirs.road.tracks import wheel_positions_psd
    from hiirs.sweep.evaluate import evaluate_designs
    from hiirs.sweep.spec import RoadCase

    cfg = load_preset("full_car_hiirs")
    keys = ("components.ha.mean_pressure", "vehicle.struts.rear_left.spring_stiffness")
    values = np.array([[1.2e6, 25e3], [2.5e6, 40e3]])
    metrics = ("heave_acc_rms", "pitch_acc_rms", "travel[rear_left]_rms", "harvested_power")
    band, n = (0.5, 50.0), 300
    got = evaluate_designs(cfg, keys, values, metrics, (RoadCase("C", 72.0),), n_freq=n, band=band)
    f = FrequencyGrid.from_band(band, n).f
    spec, coh = road_spectrum(cfg.road, "C"), coherence_model(cfg.road, None)
    for d, (p, k) in enumerate(values):
        one = build_system(with_overrides(cfg, [f"{keys[0]}={float(p)!r}", f"{keys[1]}={float(k)!r}"]))
        res = road_response_from_psd(road_transfer(one, f), wheel_positions_psd(one.mechanics, spec, coh, 20.0, f),
                                     speed=20.0, band=band)
        for m in metrics[:3]:
            np.testing.assert_allclose(got[m][d], res.rms[m.removesuffix("_rms")], rtol=1e-10, atol=0)
        power = road_mean_power(one, spec, coh, 20.0, FrequencyGrid.from_band(band, n))
        np.testing.assert_allclose(got["harvested_power"][d], np.sum(power.harvested), rtol=1e-10, atol=0)


FRONT_ONLY = '''
[[circuit.chains]]
name = "front_a"
from = "front_left_upper"
to = "front_right_lower"
segments = ["line", "check_valve", "line", "ha", "line", "motor", "line", "la", "line", "check_valve", "line"]

[[circuit.chains]]
name = "front_b"
from = "front_right_upper"
to = "front_left_lower"
segments = ["line", "check_valve", "line", "ha", "line", "motor", "line", "la", "line", "check_valve", "line"]
'''


@pytest.mark.parametrize("body, match", [
    ('[cylinders.middle]\nupper_area = "2e-3 m^2"\nlower_area = "1.6e-3 m^2"\nstroke = "0.1 m"\n'
     'leakage_resistance = "1e12 Pa*s/m^3"\n', "cylinders.middle"),
    (FRONT_ONLY, "joined to nothing"),
    (FRONT_ONLY.replace('from = "front_left_upper"', 'from = "middle_upper"'), "from"),
    ('[vehicle.anti_roll_bars.front]\nstruts = ["front_left", "boot"]\nstiffness = "1 kN/m"\n', "anti_roll_bars"),
])
def test_bad_full_car_file_is_a_one_line_error(tmp_path, capsys, body, match):
    from hiirs.cli.main import main

    path = tmp_path / "car.toml"
    path.write_text('base = "full_car_hiirs"\n' + body, "utf-8")
    assert main(["modes", "--config", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and match in err
