"""Acceptance tests of the lumped elements (paper Eqs. 21–37)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hiirs.elements import Accumulator, Compliance, Fluid, MotorGenerator, Pipeline, Resistance, shunt_transfer
from hiirs.errors import ConfigError

S = np.concatenate([2j * np.pi * np.geomspace(0.01, 1e3, 25), [0.0, -3.0 + 4.0j, 17.0 - 2.0j]])


def test_resistance_transfer():
    t = Resistance(5e8).transfer(S)
    assert t.shape == S.shape + (2, 2)
    assert_allclose(t, np.broadcast_to([[1.0, -5e8], [0.0, 1.0]], t.shape), rtol=0, atol=0)


def _paper_ha(**kw):
    args = dict(precharge_pressure=0.8e6, precharge_volume=4e-4, mean_pressure=1.0e6,
                polytropic_index=1.4, valve_resistance=3e8)
    args.update(kw)
    return Accumulator(**args)


def test_accumulator_capacitance_admittance_and_pole():
    acc = _paper_ha()
    c = 0.8e6 * 4e-4 / (1.4 * 1.0e6 ** 2)
    assert_allclose(acc.capacitance, c, rtol=1e-15, atol=0)
    r = 3e8
    y = acc.admittance(S)
    assert_allclose(y, S * c / (1 + S * r * c), rtol=1e-14, atol=0)
    # series connection of the valve and the gas impedance 1/(sC) = -Z_A of Eq. 22
    za = -1.4 * 1.0e6 ** 2 / (S[:-3] * 0.8e6 * 4e-4)
    assert_allclose(y[:-3], 1.0 / (r - za), rtol=1e-13, atol=0)
    assert_allclose(acc.pole, -1.0 / (r * c), rtol=1e-15, atol=0)
    # a simple pole there: Y ~ (pole/R) / (s - pole)
    for eps in (1e-3, 1e-6):
        yp = acc.admittance(np.array([acc.pole * (1 + eps)]))
        assert_allclose(abs(yp[0]) * abs(acc.pole * eps), abs(acc.pole) / r, rtol=2 * eps, atol=0)


def test_accumulator_without_valve():
    acc = _paper_ha(valve_resistance=0.0)
    assert acc.pole == -math.inf
    assert_allclose(acc.admittance(S), S * acc.capacitance, rtol=1e-15, atol=0)


def test_shunt_transfer_of_a_tee():
    y = _paper_ha().admittance(S)
    t = shunt_transfer(y)
    assert_allclose(t[..., 1, 0], -y, rtol=0, atol=0)
    assert_allclose(t[..., 0, 0], 1.0, rtol=0, atol=0)
    assert_allclose(t[..., 0, 1], 0.0, rtol=0, atol=0)


def test_compliance():
    c = Compliance(2e-5, 1.4e9)
    assert_allclose(c.admittance(S), S * 2e-5 / 1.4e9, rtol=1e-15, atol=0)


def _paper_motor(**kw):
    args = dict(displacement=10e-6, inertia=5e-4, torque_constant=0.25, speed_constant=0.25,
                load_resistance=10.0, internal_resistance=0.6, volumetric_efficiency=0.95,
                total_efficiency=0.90, leakage_path="drain",
                efficiency_model="paper")
    args.update(kw)
    return MotorGenerator(**args)


def test_motor_leakage_path():
    drain, outlet = _paper_motor(), _paper_motor(leakage_path="outlet")
    td, to = drain.transfer(S), outlet.transfer(S)
    assert_allclose(td[..., 1, 1], 0.95, rtol=0, atol=0)
    assert_allclose(to[..., 1, 1], 1.0, rtol=0, atol=0)
    assert_allclose(to[..., 0, 1], td[..., 0, 1], rtol=0, atol=0)
    assert_allclose(to[..., 0, 0] * to[..., 1, 1] - to[..., 0, 1] * to[..., 1, 0], 1.0, rtol=0, atol=0)
    with pytest.raises(ConfigError, match=r"motor.leakage_path: got 'sump', expected 'drain' or 'outlet'"):
        _paper_motor(leakage_path="sump")


def test_motor_impedance_eq36_by_hand():
    m = _paper_motor()
    qm, jm, kt, ke, re, rin, ev, em = 10e-6, 5e-4, 0.25, 0.25, 10.0, 0.6, 0.95, 0.90
    z = (4 * math.pi ** 2 * ke * kt * ev / ((re + rin) * qm ** 2 * em)
         + 4 * jm * math.pi ** 2 * ev / (qm ** 2 * em) * S)
    assert_allclose(m.impedance(S), z, rtol=1e-14, atol=0)
    # numbers: 4 pi^2 * 0.0625 * 0.95 / (10.6 * 1e-10 * 0.9) = 2.4604...e9 Pa s/m^3
    assert_allclose(m.impedance(np.array([0.0]))[0].real,
                    4 * math.pi ** 2 * 0.0625 * 0.95 / (10.6e-10 * 0.9), rtol=1e-14, atol=0)


def test_motor_transfer_eq37_volumetric_efficiency_in_flow_row():
    m = _paper_motor()
    t = m.transfer(S)
    z = m.impedance(S)
    assert_allclose(t[..., 0, 0], 1.0, rtol=0, atol=0)
    assert_allclose(t[..., 0, 1], -z, rtol=0, atol=0)
    assert_allclose(t[..., 1, 0], 0.0, rtol=0, atol=0)
    assert_allclose(t[..., 1, 1], 0.95, rtol=0, atol=0)
    # [P, Q]_out = T [P, Q]_in: outlet flow is eta_v times the inlet flow
    pin, qin = 2e5, 1e-4
    out = t[3] @ np.array([pin, qin])
    assert_allclose(out, [pin - z[3] * qin, 0.95 * qin], rtol=1e-14, atol=0)


def test_motor_open_circuit_keeps_only_inertia():
    m = _paper_motor(load_resistance=math.inf)
    z = m.impedance(S)
    assert_allclose(z, 4 * math.pi ** 2 * 5e-4 * 0.95 / (1e-10 * 0.9) * S, rtol=1e-14, atol=0)


OIL = Fluid(870.0, 0.05, 1.4e9)

BAD = [
    (lambda: Resistance(0.0), "resistance.resistance"),
    (lambda: Resistance(-1.0), "resistance.resistance"),
    (lambda: Resistance(math.nan), "resistance.resistance"),
    (lambda: Resistance(math.inf), "resistance.resistance"),
    (lambda: Resistance("abc"), "resistance.resistance"),
    (lambda: _paper_ha(mean_pressure=0.5e6), "accumulator.mean_pressure"),
    (lambda: _paper_ha(precharge_volume=0.0), "accumulator.precharge_volume"),
    (lambda: _paper_ha(precharge_pressure=-1.0), "accumulator.precharge_pressure"),
    (lambda: _paper_ha(polytropic_index=0.0), "accumulator.polytropic_index"),
    (lambda: _paper_ha(valve_resistance=-1.0), "accumulator.valve_resistance"),
    (lambda: Compliance(0.0, 1e9), "compliance.volume"),
    (lambda: Compliance(1e-5, -1e9), "compliance.bulk_modulus"),
    (lambda: _paper_motor(displacement=0.0), "motor.displacement"),
    (lambda: _paper_motor(volumetric_efficiency=1.2), "motor.volumetric_efficiency"),
    (lambda: _paper_motor(total_efficiency=0.0), "motor.total_efficiency"),
    (lambda: _paper_motor(load_resistance=0.0, internal_resistance=0.0), "motor.load_resistance"),
    (lambda: _paper_motor(inertia=-1.0), "motor.inertia"),
    (lambda: Fluid(0.0, 0.05, 1e9), "fluid.density"),
    (lambda: Fluid(870.0, -0.05, 1e9), "fluid.dynamic_viscosity"),
    (lambda: Fluid(870.0, 0.05, math.inf), "fluid.bulk_modulus"),
    (lambda: Pipeline(0.0, 0.016, OIL, 0.002, 2e11), "pipeline.length"),
    (lambda: Pipeline(1.0, -0.016, OIL, 0.002, 2e11), "pipeline.inner_diameter"),
    (lambda: Pipeline(1.0, 0.016, OIL, 0.0, 2e11), "pipeline.wall_thickness"),
    (lambda: Pipeline(1.0, 0.016, OIL, 0.002, math.nan), "pipeline.wall_modulus"),
]


@pytest.mark.parametrize("make, key", BAD, ids=[k for _, k in BAD])
def test_validation_errors_name_the_field(make, key):
    with pytest.raises(ConfigError) as info:
        make()
    assert info.value.key == key
    assert key in str(info.value)
    assert "expected" in str(info.value)


def test_mean_pressure_equal_to_precharge_is_allowed():
    acc = _paper_ha(mean_pressure=0.8e6)
    assert_allclose(acc.capacitance, 4e-4 / (1.4 * 0.8e6), rtol=1e-15, atol=0)
