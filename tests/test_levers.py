"""The levers against harshness: bypass orifice, relief valve, hose compliance.

Each new element type's linear transfer (what the frequency model uses) is the derivative
of its nonlinear law at the operating point; its time-domain law linearised is that
transfer; it runs through the frequency response, the modes, the power balance and the
statistical linearisation of the physical HIIRS; bad values are one-line errors naming the
field. The simulations are in ``test_levers_simulation.py``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from levers import AC_NODES, COMPONENTS, config

from hiirs.config import build_model, build_system
from hiirs.config.loader import load_config
from hiirs.elements import (ELEMENT_TYPES, BypassOrifice, HoseCompliance, ReliefValve, element_type,
                            statistical_equivalent, time_domain_law)
from hiirs.energy.mean import road_mean_power
from hiirs.errors import ConfigError
from hiirs.export.circuit import write_circuit
from hiirs.laws import LawOptions, law_admittance
from hiirs.modal import modal_analysis
from hiirs.network.plan import admittance_parameters
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.statlin.fixedpoint import statistical_linearisation
from hiirs.statlin.mean import mean_circuit
from hiirs.sweep.evaluate import evaluate_designs
from hiirs.sweep.spec import RoadCase
from hiirs.system.response import frequency_response

pytestmark = pytest.mark.filterwarnings("error")

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "levers.toml"

S = 2j * np.pi * np.array([0.3, 3.0, 30.0])


def _derivative(f, x: float, h: float) -> float:
    """Richardson-extrapolated central difference (error O(h⁴))."""
    d = lambda step: (f(x + step) - f(x - step)) / (2.0 * step)  # noqa: E731
    return float((4.0 * d(0.5 * h) - d(h)) / 3.0)


def _element(lever: str, **fields):
    table = {**COMPONENTS[lever], **fields}
    return config(lever, component=table).component(lever)


def _series_admittance(el) -> np.ndarray:
    return np.moveaxis(np.array(admittance_parameters(el.transfer(S))), 0, -1).reshape(S.shape + (2, 2))


@pytest.mark.parametrize(("lever", "drop"), [
    ("bypass", "0 Pa"), ("bypass", "5 kPa"), ("bypass", "20 kPa"), ("bypass", "0.4 MPa"),
    ("relief", "0 Pa"), ("relief", "0.45 MPa"), ("relief", "0.5 MPa"), ("relief", "0.6 MPa"), ("relief", "0.7 MPa"),
    ("relief", "1 MPa"),
])
def test_transfer_is_the_derivative_of_the_law(lever, drop):
    el = _element(lever, operating_pressure_drop=drop)
    dp = float(el.operating_pressure_drop)
    width = float(getattr(el, "transition_pressure", getattr(el, "regularisation", 0.0)))
    g = _derivative(el.flow, dp, 0.05 * width)
    y = _series_admittance(el)
    np.testing.assert_allclose(y[..., 0, 0].real, g, rtol=1e-6, atol=0.0)
    block = float(el.conductance(dp)) * np.array([[1.0, -1.0], [-1.0, 1.0]])
    np.testing.assert_allclose(y, np.broadcast_to(block, y.shape), rtol=1e-12, atol=0.0)
    for linear in (True, False):          # the time-domain law, linearised at its operating point
        law = time_domain_law(el, LawOptions(linear=linear, pressure=1.77e6))
        np.testing.assert_allclose(law_admittance(law, S), y, rtol=1e-12, atol=0.0)


def test_closed_relief_valve_is_its_leakage():
    el = _element("relief", operating_pressure_drop="0 Pa")
    np.testing.assert_allclose(el.conductance(0.0), el.reverse_conductance, rtol=1e-9, atol=0.0)
    np.testing.assert_allclose(el.flow(-1e6), -1e6 * el.reverse_conductance, rtol=1e-3, atol=0.0)
    # full open it is the orifice of its area, q = C_d A √(2Δp/ρ)
    q_open = el.discharge_coefficient * el.orifice_area * math.sqrt(2.0 * 2e6 / el.fluid.density)
    np.testing.assert_allclose(el.flow(2e6) - 2e6 * el.reverse_conductance, q_open, rtol=1e-3, atol=0.0)
    # half-way between cracking and full open: half the area
    mid = 0.5 * (el.cracking_pressure + el.full_open_pressure)
    q_half = 0.5 * el.discharge_coefficient * el.orifice_area * math.sqrt(2.0 * mid / el.fluid.density)
    np.testing.assert_allclose(el.flow(mid) - mid * el.reverse_conductance, q_half, rtol=1e-3, atol=0.0)


def test_bypass_orifice_is_turbulent_above_and_laminar_below_its_transition():
    el = _element("bypass")
    k = el.discharge_coefficient * el.area * math.sqrt(2.0 / el.fluid.density)
    p_t = el.transition_pressure
    np.testing.assert_allclose(el.flow([-100 * p_t, 100 * p_t]), [-k * math.sqrt(100 * p_t), k * math.sqrt(100 * p_t)],
                               rtol=1e-4, atol=0.0)
    np.testing.assert_allclose(el.conductance(0.0), k / math.sqrt(p_t), rtol=1e-12, atol=0.0)
    assert np.all(np.isfinite(el.conductance(np.linspace(-1e6, 1e6, 101))))


def test_hose_compliance_is_its_oil_and_its_wall():
    el = _element("hose")
    d, length = 16e-3, 0.5
    c = math.pi * d ** 2 / 4 * length * (1.0 / 1.4e9 + d / (200e9 * 2e-3) + 1.5e-9)
    np.testing.assert_allclose(el.capacitance, c, rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(el.admittance(S), S * c, rtol=1e-12, atol=0.0)
    law = time_domain_law(el)
    np.testing.assert_allclose(law_admittance(law, S)[..., 0, 0], S * c, rtol=1e-12, atol=0.0)
    # the oil the hose stores (at the density of its operating point) against a pressure rise δp:
    # its wall swells, V₀ (1 + (D/(E t) + κ) δp), and its oil compresses, exp(δp/β_oil)
    v0 = math.pi * d ** 2 / 4 * length

    def stored(dp):
        return v0 * (1.0 + (d / (200e9 * 2e-3) + 1.5e-9) * dp) * math.exp(dp / 1.4e9) - v0

    np.testing.assert_allclose(_derivative(stored, 0.0, 1e3), el.capacitance, rtol=1e-6, atol=0.0)


def test_registered_with_their_declarations():
    for cls in (BypassOrifice, ReliefValve, HoseCompliance):
        assert ELEMENT_TYPES[cls.TYPE.name] is cls
    assert ReliefValve.TYPE.one_way and not BypassOrifice.TYPE.one_way
    assert (BypassOrifice.TYPE.symbol, ReliefValve.TYPE.symbol, HoseCompliance.TYPE.symbol) == \
        ("orifice", "check", "capacity")


@pytest.mark.parametrize("lever", ["bypass", "relief", "hose"])
def test_frequency_response_modes_and_power(lever):
    cfg = config(lever)
    system = build_system(cfg)
    resp = frequency_response(system, 2j * np.pi * np.logspace(-0.3, 1.7, 30))
    assert np.all(np.isfinite(resp.displacement))
    modes = modal_analysis(system, real_interval=None).modes
    assert len(modes) >= 4
    power = road_mean_power(system, road_spectrum(cfg.road, "C"), coherence_model(cfg.road), 20.0,
                            band=cfg.analysis.band)
    names = [f"{lever}_{n}" for n in AC_NODES]
    if lever == "hose":                  # stores, dissipates nothing: its category is the compliances'
        assert set(power.shunt) >= set(names)
        assert max(abs(power.shunt[n]) for n in names) < 1e-12 * power.categories["valves"]
    else:                                # dissipates under "valves", with the check valves
        assert all(power.branch[n] > 0 for n in names)
        assert power.categories["valves"] >= sum(power.branch[n] for n in names)
        assert all(element_type(b.element).energy_category == "valves"
                   for b in system.network.branches if b.name in names)


def test_bypass_between_the_chambers():
    cfg = config("bypass", between=("left_upper", "left_lower"))
    resp = frequency_response(build_system(cfg), 2j * np.pi * np.array([1.0, 10.0]))
    assert np.all(np.abs(resp.flow("bypass_0")) > 0)


@pytest.mark.parametrize("lever", ["bypass", "relief", "hose"])
def test_statistical_linearisation_runs(lever):
    cfg = config(lever)
    result = statistical_linearisation(build_model(cfg), road_spectrum(cfg.road, "C"), coherence_model(cfg.road),
                                       20.0, band=cfg.analysis.band)
    assert result.harvested_power > 0 and math.isfinite(result.harvested_power)
    states = {v.name: v for v in result.valves}
    if lever != "hose":
        assert all(abs(states[f"{lever}_{n}"].mean_flow) > 0 for n in AC_NODES)
        eq = statistical_equivalent(cfg.component(lever))
        assert eq.nonlinear


def test_hose_compliance_softens_the_closed_chamber():
    """The oil a closed rectifier leg traps (its chamber, line and node) gains the hose's compliance."""
    plain = mean_circuit(build_model(load_config("physical_hiirs")))
    hosed = mean_circuit(build_model(config("hose")))
    c_hose = config("hose").component("hose").capacitance
    assert len(plain.trapped) == len(hosed.trapped) == 4
    np.testing.assert_allclose(np.array(hosed.trapped) - np.array(plain.trapped), c_hose, rtol=1e-9, atol=0.0)


@pytest.mark.parametrize(("lever", "field", "value", "expected"), [
    ("bypass", "area", "-1 mm^2", "a positive value"),
    ("bypass", "area", "nan mm^2", "a finite number"),
    ("bypass", "discharge_coefficient", 1.5, "a value in (0, 1]"),
    ("bypass", "transition_pressure", "0 Pa", "a positive value"),
    ("relief", "cracking_pressure", "-1 kPa", "a non-negative value"),
    ("relief", "full_open_pressure", "0.4 MPa", "more than the cracking pressure"),
    ("relief", "orifice_area", "0 m^2", "a positive value"),
    ("relief", "regularisation", "nan Pa", "a finite number"),
    ("hose", "length", "-0.5 m", "a positive value"),
    ("hose", "inner_diameter", "nan mm", "a finite number"),
    ("hose", "expansion_coefficient", "-1e-9 1/Pa", "a non-negative value"),
    ("hose", "wall_modulus", "3 m", "Pa"),
])
def test_bad_values_are_one_line_errors_naming_the_field(lever, field, value, expected):
    with pytest.raises(ConfigError) as info:
        config(lever, component={**COMPONENTS[lever], field: value})
    message = str(info.value)
    assert "\n" not in message
    assert f"components.{lever}.{field}" in message and expected in message


def test_the_example_has_every_lever_and_is_drawn(tmp_path):
    cfg = load_config(EXAMPLE)
    types = {element_type(b.element).name for b in cfg.network.branches}
    types |= {element_type(sh.element).name for sh in cfg.network.shunts}
    assert {"bypass_orifice", "relief_valve", "hose_compliance"} <= types
    out = tmp_path / "levers.svg"
    write_circuit(cfg, out)
    text = out.read_text("utf-8")
    assert all(f"{lever}_{n}" in text for lever in ("bypass", "relief", "hose") for n in AC_NODES)


def test_a_statistical_sweep_stacks_the_levers_equivalents():
    """The statistical sweep takes a circuit with the levers: a bypass orifice's equivalent is a
    resistance, stacked over the designs; each design's metrics equal its own evaluation."""
    cfg = load_config(str(EXAMPLE))
    keys, values = ("components.bypass.area",), np.array([[2e-7], [1e-6]])
    metrics, roads = ("heave_acc_rms", "harvested_power"), (RoadCase("C", 72.0),)
    both = evaluate_designs(cfg, keys, values, metrics, roads, n_freq=128, band=cfg.analysis.band,
                            linearisation="statistical")
    for d in range(2):
        alone = evaluate_designs(cfg, keys, values[d:d + 1], metrics, roads, n_freq=128, band=cfg.analysis.band,
                                 linearisation="statistical")
        for m in metrics:
            assert math.isfinite(both[m][d])
            np.testing.assert_allclose(both[m][d], alone[m][0], rtol=1e-12, atol=0)
    assert both["harvested_power"][0] != both["harvested_power"][1]
