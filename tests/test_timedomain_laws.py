"""Time-domain laws: their linearisation is each element's transfer / admittance."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.config import load_config
from hiirs.elements import ELEMENT_TYPES, Accumulator, CheckValve, Compliance, Fluid, MotorGenerator
from hiirs.errors import ModelError
from hiirs.network.plan import admittance_parameters
from hiirs.elements import LAWS, time_domain_law
from hiirs.laws import LawOptions, LineModel, law_admittance
from hiirs.laws.storage import BOTTOM_FRACTION

CFG = load_config()
FLUID = CFG.component("line").fluid
S = 2j * np.pi * np.geomspace(0.01, 1e3, 60)
S_COMPLEX = np.array([-3.0 + 40j, -0.5 + 2j, 10.0 + 0.3j, 250j])


def _valve(law="linear", **kw):
    base = dict(law=law, resistance=5e8, discharge_coefficient=0.7, orifice_area=2e-5,
                cracking_pressure=2e4, reverse_conductance=1e-12, regularisation=1e3,
                operating_pressure_drop=3e5, fluid=FLUID)
    base.update(kw)
    return CheckValve(**base)


def _y_of_element(el, s):
    if type(el).TYPE.kind == "shunt":
        return el.admittance(s)[..., None, None]
    y = admittance_parameters(el.transfer(s))
    return np.stack([np.stack(y[:2], -1), np.stack(y[2:], -1)], -2)


LINEAR_ELEMENTS = {
    "check_valve": CFG.component("check_valve"),
    "ha": CFG.component("ha"),
    "la": CFG.component("la"),
    "motor": CFG.component("motor"),
    "motor_outlet": MotorGenerator(1e-5, 5e-4, 0.25, 0.25, 10.0, 0.6, 0.95, 0.9, "outlet", "paper"),
    "motor_no_inertia": MotorGenerator(1e-5, 0.0, 0.25, 0.25, 10.0, 0.6, 0.95, 0.9, "drain", "paper"),
    "motor_open_circuit": MotorGenerator(1e-5, 5e-4, 0.25, 0.25, np.inf, 0.6, 0.95, 0.9, "drain", "paper"),
    "motor_physical": MotorGenerator(1e-5, 5e-4, 0.25, 0.25, 10.0, 0.6, 0.95, 0.9, "outlet", "physical"),
    "motor_physical_no_inertia": MotorGenerator(1e-5, 0.0, 0.25, 0.25, 10.0, 0.6, 0.9, 0.72, "drain", "physical"),
    "compliance": Compliance(1e-4, 1.4e9),
    "valve_open": _valve(),
    "valve_orifice": _valve("orifice"),
    "valve_at_cracking": _valve(operating_pressure_drop=2e4),
}


def test_every_element_type_has_a_law():
    assert set(LAWS) == set(ELEMENT_TYPES)


@pytest.mark.parametrize("name", sorted(LINEAR_ELEMENTS))
@pytest.mark.parametrize("linear", [True, False])
def test_linearised_law_is_the_frequency_model(name, linear):
    el = LINEAR_ELEMENTS[name]
    law = time_domain_law(el, LawOptions(linear=linear), name)
    for s in (S, S_COMPLEX):
        expected = _y_of_element(el, s)
        got = law_admittance(law, s)
        scale = np.abs(expected).max(axis=(-1, -2), keepdims=True)
        np.testing.assert_allclose(got / scale, expected / scale, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("name", ["valve_open", "valve_orifice", "valve_at_cracking", "ha", "la"])
def test_nonlinear_jacobian_is_the_derivative_of_the_law(name):
    law = time_domain_law(LINEAR_ELEMENTS[name], LawOptions(linear=False), name)
    rng = np.random.default_rng(1)
    for _ in range(5):
        p = law.p0 + rng.normal(0, 2e4, law.n_terminals)
        x = law.x0 * (1 + rng.normal(0, 1e-2, law.n_states))
        dq_dp, dq_dx, dx_dp, dx_dx = law.jacobian(p, x)
        for j in range(law.n_terminals):
            h = 1.0
            e = np.zeros(law.n_terminals)
            e[j] = h
            qp, xp = law.evaluate(p + e, x)
            qm, xm = law.evaluate(p - e, x)
            np.testing.assert_allclose((qp - qm) / (2 * h), dq_dp[:, j], rtol=1e-5, atol=1e-20)
            np.testing.assert_allclose((xp - xm) / (2 * h), dx_dp[:, j], rtol=1e-5, atol=1e-20)
        for j in range(law.n_states):
            h = 1e-9 * max(abs(x[j]), 1e-6)
            e = np.zeros(law.n_states)
            e[j] = h
            qp, xp = law.evaluate(p, x + e)
            qm, xm = law.evaluate(p, x - e)
            np.testing.assert_allclose((qp - qm) / (2 * h), dq_dx[:, j], rtol=1e-5, atol=1e-20)
            np.testing.assert_allclose((xp - xm) / (2 * h), dx_dx[:, j], rtol=1e-5, atol=1e-20)


@pytest.mark.parametrize("name", ["valve_open", "valve_orifice", "ha", "la"])
def test_nonlinear_jacobian_takes_a_trailing_axis(name):
    # the Jacobian at m points at once is the Jacobian at each point, stacked on a last axis
    law = time_domain_law(LINEAR_ELEMENTS[name], LawOptions(linear=False), name)
    rng = np.random.default_rng(4)
    m = 5
    p = law.p0[:, None] + rng.normal(0, 2e4, (law.n_terminals, m))
    x = law.x0[:, None] * (1 + rng.normal(0, 1e-2, (law.n_states, m)))
    stacked = law.jacobian(p, x)
    for k in range(m):
        for got, ref in zip(stacked, law.jacobian(p[:, k], x[:, k])):
            assert got.shape == np.shape(ref) + (m,)
            np.testing.assert_allclose(got[..., k], ref, rtol=1e-14, atol=0)


@pytest.mark.parametrize("law", ["linear", "orifice"])
def test_a_valve_batch_of_unlike_valves_is_each_valve(law):
    from hiirs.laws.valves import CheckValveLaw
    valves = (_valve(law), _valve(law, cracking_pressure=5e4, orifice_area=3e-5), _valve(law, resistance=2e8))
    laws = tuple(CheckValveLaw(v) for v in valves)
    batch = CheckValveLaw.batched(laws)
    rng = np.random.default_rng(8)
    p = rng.normal(2e6, 1e5, (2, len(valves), 4))
    q, _ = batch.evaluate(p, np.zeros((0, len(valves), 4)))
    blocks = batch.jacobian(p, np.zeros((0, len(valves), 4)))
    dissipated = batch.dissipation(p, np.zeros((0, len(valves), 4)))
    for k, single in enumerate(laws):
        q_k, _ = single.evaluate(p[:, k], np.zeros((0, 4)))
        np.testing.assert_allclose(q[:, k], q_k, rtol=1e-14, atol=0)
        np.testing.assert_allclose(dissipated[:, k], single.dissipation(p[:, k], np.zeros((0, 4))), rtol=1e-14, atol=0)
        for got, ref in zip(blocks, single.jacobian(p[:, k], np.zeros((0, 4)))):
            np.testing.assert_allclose(got[:, :, k], ref, rtol=1e-14, atol=0)


def _batches(law):
    """The simulator's two nonlinear groups, with inputs ``(p, x)`` at three samples."""
    from hiirs.laws.valves import CheckValveLaw
    rng = np.random.default_rng(9)
    valves = CheckValveLaw.batched((CheckValveLaw(_valve(law)),
                                    CheckValveLaw(_valve(law, cracking_pressure=5e4, orifice_area=3e-5))))
    yield valves, rng.normal(2e6, 1e5, (2, 2, 3)), np.zeros((0, 2, 3))
    gas = tuple(time_domain_law(LINEAR_ELEMENTS[n], LawOptions(linear=False), n) for n in ("ha", "la"))
    p0 = np.array([float(g.p0[0]) for g in gas])[None, :, None]
    x0 = np.array([float(g.x0[0]) for g in gas])[None, :, None]
    yield type(gas[0]).batched(gas), p0 + rng.normal(0.0, 1e5, (1, 2, 3)), x0 * (1 + rng.normal(0, 1e-2, (1, 2, 3)))


@pytest.mark.parametrize("law", ["linear", "orifice"])
def test_a_group_law_gives_its_terms_and_jacobian_at_once(law):
    # terms(p, x) is evaluate and jacobian in one call, value for value
    for batch, p, x in _batches(law):
        q, xd, blocks = batch.terms(p, x)
        q_ref, xd_ref = batch.evaluate(p, x)
        np.testing.assert_array_equal(q, q_ref)
        np.testing.assert_array_equal(xd, xd_ref)
        for got, ref in zip(blocks, batch.jacobian(p, x)):
            np.testing.assert_allclose(np.broadcast_to(got, np.shape(ref)), ref, rtol=1e-15, atol=0)


@pytest.mark.parametrize("law", ["linear", "orifice"])
def test_check_valve_regularisation_converges(law):
    dp = np.linspace(-2e5, 5e5, 2001)
    pc, gr, r = 2e4, 1e-12, 5e8
    k = 0.7 * 2e-5 * np.sqrt(2 / FLUID.density)
    x = np.maximum(dp - pc, 0.0)
    ideal = (x / r if law == "linear" else k * np.sqrt(x)) + gr * dp
    errors = []
    for p_reg in (1e4, 1e3, 1e2, 1e1):
        v = _valve(law, regularisation=p_reg)
        err = np.abs(v.flow(dp) - ideal).max()
        bound = p_reg / (2 * r) if law == "linear" else k * np.sqrt(p_reg / 2)
        assert err <= bound * (1 + 1e-9)
        errors.append(err)
    assert np.all(np.diff(errors) < 0)
    # one way: the reverse flow is the leakage only
    v = _valve(law, regularisation=1.0)
    bound = 1.0 / (2 * r) if law == "linear" else k * np.sqrt(0.5)
    np.testing.assert_allclose(v.flow(-1e5), -1e5 * gr, rtol=0, atol=bound)


def test_check_valve_linear_transfer_is_its_small_signal_resistance():
    v = _valve(operating_pressure_drop=4e5)
    np.testing.assert_allclose(-v.transfer(1j)[0, 1], 1 / (1 / 5e8 + 1e-12), rtol=1e-5, atol=0)
    closed = _valve(cracking_pressure=3e5, operating_pressure_drop=0.0)
    # closed: the leakage, plus the regularisation's tail (p_reg² / (4 p_c² R))
    np.testing.assert_allclose(closed.conductance(0.0), 1e-12 + 1e3 ** 2 / (4 * 3e5 ** 2 * 5e8), rtol=1e-6, atol=0)


def test_accumulator_limits_and_errors():
    ha = CFG.component("ha")
    law = time_domain_law(ha, LawOptions(linear=False), "ha")
    (lim,) = law.limits
    assert lim.low == 0.0 and lim.high == pytest.approx((1 - BOTTOM_FRACTION) * ha.precharge_volume, rel=1e-12)
    assert "'ha'" in lim.message_low and "emptied" in lim.message_low
    assert "'ha'" in lim.message_high and "bottomed" in lim.message_high
    # the operating point: oil volume after isothermal charging, gas at the mean pressure
    np.testing.assert_allclose(law.gas_pressure(law.x0[0]), ha.mean_pressure, rtol=1e-12, atol=0)
    with pytest.raises(ModelError, match="'ha'.*below its pre-charge"):
        time_domain_law(ha, LawOptions(linear=False, pressure=0.5e6), "ha")
    no_valve = Accumulator(0.8e6, 4e-4, 1.77e6, 1.4, 0.0)
    with pytest.raises(ModelError, match="'x'.*valve resistance"):
        time_domain_law(no_valve, LawOptions(), "x")


def test_line_model_accuracy_stability_passivity():
    line = CFG.component("line")
    f = np.geomspace(0.1, 50.0, 300)
    s = 2j * np.pi * f
    exact = line.transfer(s)
    for segments in (1, 2, 4):
        law = time_domain_law(line, LawOptions(line=LineModel(segments=segments)), "line")
        y = law_admittance(law, s)
        y11, y12, y21, y22 = y[:, 0, 0], y[:, 0, 1], y[:, 1, 0], y[:, 1, 1]
        model = np.stack([-y11 / y12, 1 / y12, -y21 + y22 * y11 / y12, -y22 / y12], -1).reshape(-1, 2, 2)
        assert np.abs(np.abs(model) / np.abs(exact) - 1).max() < 0.01
        assert np.degrees(np.abs(np.angle(model / exact))).max() < 1.0
        assert np.linalg.eigvals(law.a).real.max() < 0
        grid = 2j * np.pi * np.geomspace(1e-3, 1e5, 400)
        yg = law_admittance(law, grid)
        herm = 0.5 * (yg + np.conj(np.swapaxes(yg, -1, -2)))
        scale = np.abs(yg).max(axis=(-1, -2))
        assert np.all(np.linalg.eigvalsh(herm).min(-1) >= -1e-12 * scale)


def test_line_friction_poles_include_the_exact_laminar_ones():
    from scipy import special

    from hiirs.laws import friction_model

    line = CFG.component("line")
    fm = friction_model(line, LineModel())
    nu, r = line.fluid.kinematic_viscosity, line.radius
    np.testing.assert_allclose(fm.poles[:fm.n_exact], nu * special.jn_zeros(2, fm.n_exact) ** 2 / r ** 2,
                               rtol=1e-12, atol=0)
    assert np.all(fm.residues >= 0) and fm.inertance >= 0
    lossless = Fluid(870.0, 0.0, 1.4e9)
    line0 = type(line)(line.length, line.inner_diameter, lossless, line.wall_thickness, line.wall_modulus)
    law = time_domain_law(line0, LawOptions(), "line")
    y = law_admittance(law, S[:5])
    expected = _y_of_element(line0, S[:5])
    assert np.abs(y / expected - 1).max() < 1e-2


def _line_law(segments=2):
    return time_domain_law(CFG.component("line"), LawOptions(line=LineModel(segments=segments)), "line")


@pytest.mark.parametrize("name", sorted(LINEAR_ELEMENTS) + ["line"])
@pytest.mark.parametrize("linear", [True, False])
def test_absorbed_power_is_dissipation_plus_stored_energy_rate(name, linear):
    law = _line_law() if name == "line" else time_domain_law(LINEAR_ELEMENTS[name], LawOptions(linear=linear), name)
    ref = 0.0 if law.is_linear else 1.5e6
    rng = np.random.default_rng(7)
    assert len(law.dissipation_categories) == law.dissipation(law.p0, law.x0).shape[0]
    for _ in range(5):
        p = law.p0 + rng.normal(0, 2e4, law.n_terminals)
        x = law.x0 + np.asarray(law.scale) * rng.normal(0, 1e-2, law.n_states)
        q, xdot = law.evaluate(p, x)
        absorbed = float(np.sum((p - ref) * q))
        h = 1e-6
        rate = (law.stored_energy(p, x + h * xdot, ref) - law.stored_energy(p, x - h * xdot, ref)) / (2 * h)
        diss = law.dissipation(p, x)
        size = abs(absorbed) + np.abs(diss).sum() + abs(rate)
        np.testing.assert_allclose(absorbed, diss.sum() + rate, rtol=0, atol=1e-7 * size)
        el = LINEAR_ELEMENTS.get(name)
        if isinstance(el, CheckValve) and not linear:
            # passive up to the regularisation: the flow is within the stated bound of the
            # ideal one-way law, whose Δp q is never negative
            bound = (el.regularisation / (2 * el.resistance) if el.law == "linear" else
                     el.discharge_coefficient * el.orifice_area * np.sqrt(el.regularisation / el.fluid.density))
            assert diss.sum() >= -abs(p[0] - p[1]) * bound
        elif not isinstance(el, MotorGenerator):
            assert diss.sum() >= -1e-12 * size      # passive (a motor's losses are not: see motor_law)
    np.testing.assert_allclose(law.stored_energy(law.p0, law.x0, ref), 0.0, rtol=0, atol=1e-12)


def test_line_dissipation_is_its_friction_and_storage_its_inertances_and_volumes():
    law = _line_law(segments=3)
    fm = __import__("hiirs.laws", fromlist=["friction_model"]).friction_model(CFG.component("line"), LineModel())
    assert law.dissipation_categories == ("pipelines",) and law.storage_category == "lines"
    rng = np.random.default_rng(2)
    x = np.asarray(law.scale) * rng.normal(size=law.n_states)
    p = 1e5 * rng.normal(size=2)
    line = CFG.component("line")
    per = 1 + fm.poles.size
    scale = line.fluid.density * line.length / 3 / line.area
    flows = x[:3 * per].reshape(3, per)
    q, i = flows[:, 0], flows[:, 1:]
    expected = scale * (fm.resistance * np.sum(q ** 2) + np.sum(fm.residues * (q[:, None] - i) ** 2))
    np.testing.assert_allclose(law.dissipation(p, x)[0], expected, rtol=1e-10, atol=0)
    cap = line.area * line.length / 3 / (line.fluid.density * line.wave_speed ** 2)
    stored = 0.5 * scale * ((1 + fm.inertance) * np.sum(q ** 2) + np.sum(fm.residues / fm.poles * i ** 2)) \
        + 0.5 * cap * np.sum(x[3 * per:] ** 2)
    np.testing.assert_allclose(law.stored_energy(p, x), stored, rtol=1e-10, atol=0)


def test_motor_energy_parts_are_the_load_and_the_windings():
    motor = CFG.component("motor")
    law = time_domain_law(motor, LawOptions(), "motor")
    assert law.dissipation_categories == ("motor_losses", "internal_resistance", "load_resistance")
    assert law.storage_category == "motor_shaft"
    w, p = np.array([120.0]), np.array([3e5, 1e5])
    current = motor.speed_to_current * w[0]
    _, internal, load = law.dissipation(p, w)
    np.testing.assert_allclose([internal, load], [motor.internal_resistance * current ** 2,
                                                  motor.load_resistance * current ** 2], rtol=1e-12, atol=0)
    np.testing.assert_allclose(law.electrical_power(w), load, rtol=1e-12, atol=0)
    np.testing.assert_allclose(law.stored_energy(p, w), 0.5 * motor.inertia * w[0] ** 2, rtol=1e-12, atol=0)


def test_gas_work_is_the_polytropic_integral():
    from scipy import integrate

    ha = CFG.component("ha")
    for gamma in (1.0, 1.4):
        el = Accumulator(ha.precharge_pressure, ha.precharge_volume, ha.mean_pressure, gamma, ha.valve_resistance)
        law = time_domain_law(el, LawOptions(linear=False), "ha")
        v = law.x0[0] + 0.3 * law.gas_volume
        exact, _ = integrate.quad(lambda vv: float(law.gas_pressure(vv)), law.x0[0], v, epsabs=0, epsrel=1e-12)
        np.testing.assert_allclose(law.gas_work(v), exact, rtol=1e-10, atol=0)
        np.testing.assert_allclose(law.stored_energy([0.0], [v], 1e6), exact - 1e6 * (v - law.x0[0]), rtol=1e-10,
                                   atol=0)


def test_an_element_type_without_a_law_is_named():
    from dataclasses import dataclass
    from typing import ClassVar

    from hiirs.elements.declaration import ElementType

    @dataclass(frozen=True)
    class Plug:
        TYPE: ClassVar[ElementType] = ElementType("plug", "series", (), "valves", False, True)

    with pytest.raises(ModelError, match=r"element 'p1': type 'plug' has no time-domain law"):
        time_domain_law(Plug(), LawOptions(), "p1")
    # the lookup is each class's own method
    assert all(LAWS[name] is cls.time_domain_law for name, cls in ELEMENT_TYPES.items())
