"""The physical HIIRS preset: topology, frequency domain, charged operating point, rectified runs."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.cli.main import main
from hiirs.config import build_model, load_config
from hiirs.elements import element_type
from hiirs.errors import ConfigError
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.wheels import synthesize_wheel_tracks
from hiirs.system.operating import GRAVITY, charge_pressure_of
from hiirs.simulation.simulate import RoadInput, simulate
from hiirs.analysis.time_summary import summarize

DT = 1e-3


def _setup(overrides=()):
    """The configuration, its system and its physical model with the linear laws (charged by the tests)."""
    cfg = load_config("physical_hiirs", overrides)
    model = build_model(cfg, linear=True)
    return cfg, model.system, model


def _run(cfg, system, model, road_class, speed_kmh, span, seed=1):
    charged = model.with_charge(charge_pressure_of(system))
    tracks = synthesize_wheel_tracks(road_spectrum(cfg.road, road_class), coherence_model(cfg.road),
                                     system.mechanics.wheel_positions, speed_kmh / 3.6, span, DT, seed,
                                     band=cfg.analysis.band)
    return simulate(charged, RoadInput.from_tracks(tracks), (0.0, span), DT * np.arange(int(round(span / DT)) + 1),
                    rtol=1e-4, atol=1e-4)


def test_topology_two_four_valve_rectifiers_and_one_motor():
    _, system, _ = _setup()
    net = system.network
    kinds = [element_type(b.element).name for b in net.branches]
    assert kinds.count("check_valve") == 8 and kinds.count("motor") == 1
    valves = [b for b in net.branches if element_type(b.element).name == "check_valve"]
    # every AC node of a bridge has one valve into hp and one from lp
    for ac in ("ra_1", "ra_4", "rb_3", "rb_2"):
        assert sorted((b.inlet, b.outlet) for b in valves if ac in (b.inlet, b.outlet)) == sorted([(ac, "hp"), ("lp", ac)])
    # anti-oppositional loops: chamber 1 with 4 (bridge a), 3 with 2 (bridge b)
    lines = {b.inlet: b.outlet for b in net.branches if element_type(b.element).name == "pipeline"}
    assert (lines["left_upper"], lines["right_lower"]) == ("ra_1", "ra_4")
    assert (lines["right_upper"], lines["left_lower"]) == ("rb_3", "rb_2")
    shunts = {s.name: s.node for s in net.shunts}
    motor = next(b for b in net.branches if element_type(b.element).name == "motor")
    assert shunts == {"ha": motor.inlet, "la": motor.outlet}


@pytest.mark.parametrize("argv", [["frf", "--points", "20", "--out", "-"], ["modes"],
                                  ["road", "--road-class", "C", "--speed", "72", "--points", "400"],
                                  ["power", "--road-class", "C", "--speed", "72", "--points", "400"]])
def test_frequency_domain_commands_run(argv, capsys):
    assert main([argv[0], "--config", "physical_hiirs", *argv[1:]]) == 0
    assert capsys.readouterr().out.strip()


def test_valves_linearised_wide_open_as_the_paper():
    _, system, _ = _setup()
    for b in system.network.branches:
        if element_type(b.element).name == "check_valve":
            g = float(b.element.conductance(b.element.operating_pressure_drop))
            assert g == pytest.approx(1.0 / b.element.resistance + b.element.reverse_conductance, rel=2e-4, abs=0)


def test_operating_point_is_static_and_charged():
    _, system, model = _setup()
    p0 = charge_pressure_of(system)
    assert p0 == pytest.approx(1.77e6, rel=1e-12, abs=0)
    charged = model.with_charge(p0)
    op = charged.operating_point
    asm = charged.assembly()
    rate = asm.derivative(np.asarray(op.state), np.zeros(4)) / asm.scale
    assert np.max(np.abs(rate)) < 1e-7
    # the refinement is a small correction of the uniform charge (the valves' regularised leakage)
    assert 0 < op.correction < 2e4
    np.testing.assert_allclose(op.node_pressure, p0, rtol=1e-2, atol=0)
    for acc in op.accumulators:
        el = next(s.element for s in system.network.shunts if s.name == acc.name)
        assert acc.gas_volume == pytest.approx(el.precharge_pressure * el.precharge_volume / p0, rel=1e-12, abs=0)
        assert acc.oil_volume + acc.gas_volume == pytest.approx(el.precharge_volume, rel=1e-12, abs=0)
    mech = system.mechanics
    w = np.asarray(system.displacement_map)
    np.testing.assert_allclose(op.preload_force, -w.T @ np.full(4, p0), rtol=1e-12, atol=1e-9)
    heave = mech.role_index("heave")
    # the static deflection solves K y = preload - M g e
    load = np.asarray(op.preload_force).copy()
    vertical = [heave, *mech.role_indices("wheel")]
    load[vertical] -= GRAVITY * (mech.mass @ np.isin(np.arange(mech.n_dof), vertical).astype(float))[vertical]
    np.testing.assert_allclose(mech.stiffness @ op.static_deflection, load, rtol=1e-9, atol=1e-6)
    assert op.to_dict()["charge_pressure_pa"] == p0


def test_at_rest_the_operating_point_stays_put():
    cfg, system, model = _setup()
    charged = model.with_charge(charge_pressure_of(system))
    op = charged.operating_point
    flat = RoadInput(DT, np.zeros((64, 2)))
    sim = simulate(charged, flat, (0.0, 0.5), np.linspace(0.0, 0.5, 11), rtol=1e-6, atol=1e-6,
                   initial_state=op.state)
    np.testing.assert_allclose(sim.node_pressure, np.broadcast_to(op.node_pressure, sim.node_pressure.shape),
                               rtol=0, atol=1.0)
    n = system.mechanics.n_dof
    np.testing.assert_allclose(sim.displacement, np.broadcast_to(op.state[:n], sim.displacement.shape),
                               rtol=0, atol=1e-9)


@pytest.mark.parametrize("charge, name", [("0.5 MPa", "ha"), ("0.8 MPa", "ha"), ("0.05 MPa", "ha")])
def test_charge_below_or_at_a_precharge_is_rejected(charge, name):
    _, system, model = _setup()
    from hiirs.config.units import to_si

    with pytest.raises(ConfigError, match=rf"charge_pressure: got .*expected above the pre-charge .* of accumulator "
                                          rf"'{name}'"):
        model.with_charge(to_si("charge", charge, "Pa"))


def test_empty_low_pressure_accumulator_is_rejected():
    _, system, model = _setup(("components.ha.precharge_pressure=0.05e6",))
    with pytest.raises(ConfigError, match="accumulator 'la'"):
        model.with_charge(0.1e6)


def test_accumulators_at_different_mean_pressures_need_a_charge_pressure():
    _, system, _ = _setup(("components.la.mean_pressure=1.0e6",))
    with pytest.raises(ConfigError, match=r"la.mean_pressure: got 1000000.0, expected the charge pressure "):
        charge_pressure_of(system)


def test_negative_cracking_pressure_is_a_one_line_error(capsys):
    code = main(["validate-linear", "--set", "components.check_valve.cracking_pressure=-1000", "--duration", "1"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and "cracking_pressure" in err and "-1000" in err


@pytest.mark.parametrize("road_class, speed", [("B", 36.0), ("C", 108.0)])
def test_rectified_motor_never_turns_backwards(road_class, speed):
    cfg, system, model = _setup()
    sim = _run(cfg, system, model, road_class, speed, 1.0)
    motor = sim.motor_names.index("motor")
    q = sim.branch_flow[:, sim.branch_names.index("motor")]
    # what the valves' reverse leakage could drive backwards at most
    leak = sum(float(b.element.reverse_conductance) for b in system.network.branches
               if element_type(b.element).name == "check_valve")
    spread = float(sim.node_pressure.max() - sim.node_pressure.min())
    assert q.min() >= -leak * spread
    to_speed = float(next(b.element for b in system.network.branches if b.name == "motor").flow_to_speed)
    assert sim.motor_speed[:, motor].min() >= -leak * spread * to_speed
    assert q.mean() > 1e-5                                     # and it does turn forwards
    summ = summarize(sim, system, discard=0.5, band=cfg.analysis.band, linear=False)
    assert summ.cavitation_time is not None and 0.0 <= summ.cavitation_time <= 0.5 + 1e-9
    # the rectifier raises the motor inlet and lowers its outlet about the charge pressure
    hp = summ.mean_pressure["pressure[motor_in]"]
    lp = summ.mean_pressure["pressure[motor_out]"]
    assert lp < 1.77e6 < hp


def test_mean_pressures_settle():
    """On a periodic input the mean pressures settle: the 4th and 5th second agree within 0.1 %.

    A 2 Hz sine of 10 mm under each wheel, the right wheel a quarter period behind (heave
    and roll together); each window is a whole number of periods. (A random road's
    means also vary with the local roughness of the record: ``validate-linear`` reports
    the change between the halves of its window.)
    """
    cfg, system, model = _setup()
    p0 = charge_pressure_of(system)
    charged = model.with_charge(p0)
    t = DT * np.arange(500)
    elevation = 0.01 * np.column_stack([np.sin(2 * np.pi * 2 * t), np.sin(2 * np.pi * 2 * t + np.pi / 2)])
    sim = simulate(charged, RoadInput(DT, elevation), (0.0, 5.0), DT * np.arange(5001), rtol=1e-4, atol=1e-4)
    fourth, fifth = (sim.t >= 3.0) & (sim.t < 4.0), sim.t >= 4.0
    for node in ("motor_in", "motor_out", "left_upper", "left_lower", "right_upper", "right_lower"):
        p = sim.node_pressure[:, sim.node_names.index(node)]
        a, b = p[fourth].mean(), p[fifth].mean()
        assert abs(b - a) / b < 1e-3, (node, a, b)
    # and they have moved away from the charge: the frequency model's assumption
    assert sim.node_pressure[fifth, sim.node_names.index("motor_out")].mean() < 0.9 * p0


@pytest.fixture(scope="module")
def preset_c72():
    """The preset on Class C at 72 km/h: 0.6 s from the operating point, rtol = atol = 1e-4, summarised after 0.3 s.

    Shared by the two tests that compare a variant against this run.
    """
    cfg, system, model = _setup()
    sim = _run(cfg, system, model, "C", 72.0, 0.6)
    return system, summarize(sim, system, discard=0.3, band=cfg.analysis.band, linear=False)


def test_regularisation_width_changes_little(preset_c72):
    """10 kPa (the preset) against 2 kPa: harvested power and mean pressures within 1 %."""
    preset, out = preset_c72[0], {"10 kPa": preset_c72[1]}
    valves = [b.element for b in preset.network.branches if element_type(b.element).one_way]
    assert valves and all(v.regularisation == 10e3 for v in valves)        # the preset's width is 10 kPa
    cfg, system, model = _setup(('components.check_valve.regularisation="2 kPa"',))
    sim = _run(cfg, system, model, "C", 72.0, 0.6)
    out["2 kPa"] = summarize(sim, system, discard=0.3, band=cfg.analysis.band, linear=False)
    a, b = out["2 kPa"], out["10 kPa"]
    assert b.values["harvested_power"] == pytest.approx(a.values["harvested_power"], rel=0.01, abs=0)
    for node in ("pressure[motor_in]", "pressure[motor_out]"):
        assert b.mean_pressure[node] == pytest.approx(a.mean_pressure[node], rel=0.01, abs=0)


def test_tolerance_1e3_is_converged(preset_c72):
    """rtol = atol = 1e-3 (the benchmark's) against 1e-4 (the shared run): power, RMS and mean pressures within 0.5 %."""
    cfg, system, model = _setup()
    charged = model.with_charge(charge_pressure_of(system))
    tracks = synthesize_wheel_tracks(road_spectrum(cfg.road, "C"), coherence_model(cfg.road),
                                     system.mechanics.wheel_positions, 20.0, 0.6, DT, 1, band=cfg.analysis.band)
    sim = simulate(charged, RoadInput.from_tracks(tracks), (0.0, 0.6), DT * np.arange(601), rtol=1e-3, atol=1e-3)
    a, b = summarize(sim, system, discard=0.3, band=cfg.analysis.band, linear=False), preset_c72[1]
    for name in ("harvested_power", "heave_acc_rms", "roll_acc_rms"):
        assert a.values[name] == pytest.approx(b.values[name], rel=5e-3, abs=0), name
    for name, value in b.mean_pressure.items():
        assert a.mean_pressure[name] == pytest.approx(value, rel=5e-3, abs=0), name
