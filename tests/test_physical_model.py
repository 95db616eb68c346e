"""The physical model: one object for the system, the chambers' oil, the charge and the laws."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import hiirs
from hiirs.config import build_model, build_system, load_config
from hiirs.elements import Compliance
from hiirs.errors import ConfigError, ModelError
from hiirs.laws import LawOptions
from hiirs.network import Shunt
from hiirs.simulation.simulate import RoadInput, simulate
from hiirs.statlin.mean import mean_circuit
from hiirs.system import CoupledSystem, frequency_response
from hiirs.system.assemble import assemble
from hiirs.system.operating import operating_point
from hiirs.system.physical import PhysicalModel

pytestmark = pytest.mark.filterwarnings("error")


@pytest.fixture(scope="module")
def cfg():
    return load_config("physical_hiirs")


@pytest.fixture(scope="module")
def model(cfg):
    return build_model(cfg)


def _by_hand(cfg):
    """The recipe the model replaces: volumes and compliances from the strokes and the bulk modulus."""
    system = build_system(cfg)
    strokes = dict(cfg.cylinders)
    volumes = {ch.node: float(ch.area) * 0.5 * float(strokes[ch.cylinder].stroke) for ch in system.chambers}
    caps = {n: v / float(cfg.fluid.bulk_modulus) for n, v in volumes.items()}
    return system, volumes, caps


def test_the_top_level_names_are_the_model_api():
    assert hiirs.build_model is build_model
    assert hiirs.simulate is simulate
    assert {"build_model", "simulate"} <= set(hiirs.__all__)


def test_capacitances_are_area_times_half_stroke_over_bulk_modulus(cfg, model):
    _, volumes, caps = _by_hand(cfg)
    assert dict(model.chamber_volumes) == volumes
    assert dict(model.capacitances) == caps
    assert set(caps) == set(model.system.network.ports)
    with pytest.raises(TypeError):
        model.capacitances["left_upper"] = 0.0          # read-only


def test_the_charge_and_the_laws(cfg, model):
    assert model.charge_pressure == 1.77e6 and not model.linear
    assert model.law_options == LawOptions(linear=False, pressure=1.77e6)
    lin = model.linearised()
    assert lin.linear and lin.charge_pressure is None and lin.law_options == LawOptions()
    assert lin.operating_point is None
    np.testing.assert_array_equal(lin.initial_state, lin.assembly().z0)
    assert build_model(cfg, linear=True).law_options == LawOptions()
    other = model.with_charge(2.0e6)
    assert other.charge_pressure == 2.0e6 and other.system is model.system
    assert model.charge_pressure == 1.77e6                # the original is unchanged
    with pytest.raises(dataclasses.FrozenInstanceError):
        model.charge_pressure = 1.0e6


def test_the_assembly_and_the_operating_point_are_computed_once(model):
    assert model.assembly() is model.assembly()
    op = model.operating_point
    assert op is model.operating_point
    assert model.initial_state is op.state
    other = model.with_charge(model.charge_pressure)
    assert other.assembly() is not model.assembly()     # a new model computes its own
    np.testing.assert_array_equal(other.operating_point.state, op.state)


def test_the_assembly_and_operating_point_are_the_recipes(cfg, model):
    system, volumes, caps = _by_hand(cfg)
    asm = assemble(system, caps, LawOptions(linear=False, pressure=1.77e6))
    mine = model.assembly()
    np.testing.assert_array_equal(mine.a.toarray(), asm.a.toarray())
    for name in ("b", "c", "node_capacitance", "z0", "scale"):
        np.testing.assert_array_equal(getattr(mine, name), getattr(asm, name), err_msg=name)
    op = operating_point(asm, volumes)
    np.testing.assert_array_equal(model.operating_point.state, op.state)
    assert model.operating_point.to_dict() == op.to_dict()


def test_frequency_response_with_the_chamber_compliance(cfg, model):
    system, volumes, _ = _by_hand(cfg)
    s = 2j * np.pi * np.array([0.5, 2.0, 9.0])
    np.testing.assert_array_equal(model.frequency_response(s).displacement,
                                  frequency_response(system, s).displacement)
    beta = float(cfg.fluid.bulk_modulus)
    net = system.network
    shunts = tuple(Shunt(f"chamber[{n}]", Compliance(v, beta), n) for n, v in volumes.items())
    with_chambers = CoupledSystem(system.mechanics, dataclasses.replace(net, shunts=net.shunts + shunts),
                                  system.chambers)
    got = model.frequency_response(s, chamber_compliance=True)
    np.testing.assert_array_equal(got.displacement, frequency_response(with_chambers, s).displacement)
    assert not np.allclose(got.displacement, model.frequency_response(s).displacement, rtol=1e-9, atol=0)


def test_the_mean_problem_shares_the_operating_points_charge(model):
    circuit = mean_circuit(model)
    assert circuit.charge_pressure == model.charge_pressure
    for acc in model.operating_point.accumulators:
        assert circuit.charged_gas_volume(acc.name) == acc.gas_volume
    with pytest.raises(ModelError, match="charged model"):
        mean_circuit(model.linearised())


def test_simulate_starts_from_the_operating_point(model):
    road = RoadInput(1e-3, np.zeros((64, 2)))
    t = np.linspace(0.0, 0.01, 3)
    default = hiirs.simulate(model, road, (0.0, 0.01), t, rtol=1e-4, atol=1e-4)
    given = simulate(model, road, (0.0, 0.01), t, rtol=1e-4, atol=1e-4, initial_state=model.operating_point.state)
    np.testing.assert_array_equal(default.node_pressure, given.node_pressure)
    np.testing.assert_allclose(default.node_pressure[0], model.operating_point.node_pressure, rtol=0, atol=1e-6)


def test_errors(cfg, model):
    with pytest.raises(ConfigError, match="charge_pressure"):
        build_model(cfg, linear=True, charge_pressure=1.77e6)
    with pytest.raises(ConfigError, match="accumulator 'ha'"):
        model.with_charge(0.5e6)
    with pytest.raises(ConfigError, match="mean_pressure"):
        build_model(load_config())                     # the paper's accumulators differ: no one charge
    assert build_model(load_config(), linear=True).linear
    with pytest.raises(ConfigError, match="linear"):
        build_model(cfg, linear="yes")
    with pytest.raises(TypeError):
        build_model(cfg, charge=1.0e6)
    with pytest.raises(ModelError, match="stroke"):
        PhysicalModel(model.system, {}, 1.5e9)
    with pytest.raises(ModelError, match="bulk modulus"):
        PhysicalModel(model.system, model.strokes, -1.0)


def test_repr_is_short(model):
    text = repr(model)
    assert text.startswith("PhysicalModel('physical_hiirs', nonlinear, charge 1.77 MPa") and len(text) < 120
    assert "linear," in repr(model.linearised())
