"""The coupled system in the time domain: the linear limit, and the nonlinear laws."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.config import build_model, load_config
from hiirs.elements import element_type
from hiirs.errors import ModelError
from hiirs.road import RoadSpectrum
from hiirs.road.settings import coherence_model
from hiirs.road.wheels import synthesize_wheel_tracks
from hiirs.laws import LawOptions
from hiirs.system.assemble import assemble
from hiirs.analysis.linear_limit import periodic_response, relative_rms_error
from hiirs.simulation.simulate import RoadInput, simulate

PERIOD, DT = 4.0, 1e-3


def _setup(overrides=()):
    """The configuration, its system and its physical model with the linear laws."""
    cfg = load_config(None, overrides)
    model = build_model(cfg, linear=True)
    return cfg, model.system, model


def _tracks(cfg, system, duration, seed=3):
    return synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                   system.mechanics.wheel_positions, 20.0, duration, DT, seed, band=(0.5, 50.0))


def _motor_branch(system):
    return next(k for k, b in enumerate(system.network.branches) if element_type(b.element).name == "motor")


@pytest.mark.parametrize("method", ["RadauIIA", "Radau"])
def test_linear_limit_equals_the_frequency_model(method):
    cfg, system, model = _setup()
    tracks = _tracks(cfg, system, PERIOD)
    ref = periodic_response(system, tracks.elevation, DT)
    # one period of warm-up (the record is periodic), then one period compared
    sim = simulate(model, RoadInput.from_tracks(tracks), (0.0, 2 * PERIOD), PERIOD + ref.t,
                   method=method, rtol=1e-5, atol=1e-5)
    mech, net = system.mechanics, system.network
    heave, roll = mech.role_index("heave"), mech.role_index("roll")
    port = net.node_index(net.ports[0])
    motor = _motor_branch(system)
    errors = {
        "heave_acc": relative_rms_error(sim.acceleration[:, heave], ref.acceleration[:, heave]),
        "roll_acc": relative_rms_error(sim.acceleration[:, roll], ref.acceleration[:, roll]),
        "chamber_pressure": relative_rms_error(sim.node_pressure[:, port], ref.node_pressure[:, port]),
        "motor_flow": relative_rms_error(sim.branch_flow[:, motor], ref.branch_flow[:, motor]),
    }
    assert max(errors.values()) < 0.01, errors
    # the difference is the chamber compliance the frequency model lacks: with it (a
    # Compliance shunt at each port) the two agree to the line model's accuracy
    ref2 = periodic_response(model.compliant_system(), tracks.elevation, DT)
    assert relative_rms_error(sim.acceleration[:, heave], ref2.acceleration[:, heave]) < 1e-3
    assert relative_rms_error(sim.node_pressure[:, port], ref2.node_pressure[:, port]) < 1e-3
    assert relative_rms_error(sim.branch_flow[:, motor], ref2.branch_flow[:, motor]) < 1e-3
    assert sim.electrical_power.shape == (ref.t.size, 2) and np.all(sim.electrical_power >= 0)
    assert not sim.acceleration.flags.writeable


def test_nonlinear_laws_at_small_amplitude_are_the_linear_ones():
    p_bar = 1.77e6
    cfg, system, model = _setup(("components.la.mean_pressure=1.77 MPa",))
    tracks = _tracks(cfg, system, 1.0)
    road = RoadInput(DT, 1e-3 * tracks.elevation)
    t = np.linspace(0.0, 1.0, 201)
    lin = simulate(model, road, (0.0, 1.0), t, rtol=1e-7, atol=1e-9)
    charged = model.with_charge(p_bar)
    non = simulate(charged, road, (0.0, 1.0), t, rtol=1e-7, atol=1e-9, initial_state=charged.assembly().z0)
    heave = system.mechanics.role_index("heave")
    np.testing.assert_allclose(non.acceleration[:, heave], lin.acceleration[:, heave], rtol=0,
                               atol=1e-3 * np.abs(lin.acceleration[:, heave]).max())
    np.testing.assert_allclose(non.node_pressure - p_bar, lin.node_pressure, rtol=0,
                               atol=1e-3 * np.abs(lin.node_pressure).max())


def test_an_accumulator_that_bottoms_is_named():
    cfg, system, model = _setup(("components.la.mean_pressure=1.77 MPa", "components.ha.precharge_volume=0.002 L",
                                 "components.la.precharge_volume=0.002 L"))
    tracks = _tracks(cfg, system, 1.0)
    charged = model.with_charge(1.77e6)
    with pytest.raises(ModelError, match=r"accumulator '[^']+' (bottomed|emptied) .* at t = "):
        simulate(charged, RoadInput(DT, 20 * tracks.elevation), (0.0, 1.0), np.linspace(0, 1, 11), rtol=1e-5,
                 atol=1e-5, initial_state=charged.assembly().z0)


def test_nonlinear_laws_need_a_charge_pressure():
    cfg, system, model = _setup()
    with pytest.raises(ModelError, match="charge pressure"):
        assemble(system, model.capacitances, LawOptions(linear=False))
