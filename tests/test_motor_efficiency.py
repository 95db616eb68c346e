"""The motor's efficiencies: volumetric in the speed, torque efficiency per ``efficiency_model``."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hiirs.config import load_config
from hiirs.elements import MotorGenerator
from hiirs.errors import ConfigError
from hiirs.laws import LawOptions
from hiirs.elements import time_domain_law

ARGS = dict(displacement=1e-5, inertia=0.0, torque_constant=0.25, speed_constant=0.25,
            load_resistance=10.0, internal_resistance=0.6, volumetric_efficiency=0.9,
            total_efficiency=0.72, leakage_path="outlet")


def _shaft_power_per_hydraulic_power(motor):
    """Shaft power ``T ω`` over ``Δp Q_M``: torque per Δp times speed per flow."""
    return motor.torque_efficiency * motor.displacement / (2 * math.pi) * motor.flow_to_speed


@pytest.mark.parametrize(("model", "expected"), [("paper", 0.9 * 0.72), ("physical", 0.72)])
def test_shaft_power_is_the_stated_efficiency(model, expected):
    motor = MotorGenerator(**ARGS, efficiency_model=model)
    assert motor.hydromechanical_efficiency == pytest.approx(0.8, rel=1e-15)
    assert _shaft_power_per_hydraulic_power(motor) == pytest.approx(expected, rel=1e-14)


@pytest.mark.parametrize("model", ["paper", "physical"])
def test_law_without_inertia_is_the_element_conductance(model):
    motor = MotorGenerator(**ARGS, efficiency_model=model)
    law = time_domain_law(motor, LawOptions(), "motor")
    g = 1.0 / motor.impedance(np.array([0.0]))[0].real
    np.testing.assert_allclose(law.d, [[g, -g], [-g, g]], rtol=1e-12, atol=0)


def test_physical_impedance_is_the_paper_one_over_eta_v():
    paper = MotorGenerator(**{**ARGS, "inertia": 5e-4}, efficiency_model="paper")
    physical = MotorGenerator(**{**ARGS, "inertia": 5e-4}, efficiency_model="physical")
    s = np.array([0.0, 3.0j, -1.0 + 20.0j])
    np.testing.assert_allclose(physical.impedance(s), 0.9 * paper.impedance(s), rtol=1e-14, atol=0)


def test_presets_state_their_model():
    paper = load_config("paper").component("motor")
    assert (paper.efficiency_model, paper.torque_efficiency) == ("paper", 0.9)
    physical = load_config("physical_hiirs").component("motor")
    assert physical.efficiency_model == "physical"
    assert physical.torque_efficiency == pytest.approx(0.9 / 0.95, rel=1e-15)


@pytest.mark.parametrize(("key", "value", "expected"), [
    ("total_efficiency", 0.0, "a value in (0, 1]"),
    ("total_efficiency", 1.2, "a value in (0, 1]"),
    ("volumetric_efficiency", -0.1, "a value in (0, 1]"),
    ("volumetric_efficiency", 1.5, "a value in (0, 1]"),
    ("efficiency_model", '"exact"', "one of ['paper', 'physical']"),
    ("hydromechanical_efficiency", 0.9, "no such key"),
])
def test_bad_values_are_one_line_errors(key, value, expected):
    with pytest.raises(ConfigError) as err:
        load_config("physical_hiirs", [f"components.motor.{key}={value}"])
    msg = str(err.value)
    assert "\n" not in msg and msg.startswith(f"components.motor.{key}: got ") and expected in msg


def test_physical_total_above_volumetric_is_an_error():
    with pytest.raises(ConfigError) as err:
        load_config("physical_hiirs", ["components.motor.total_efficiency=0.97"])
    msg = str(err.value)
    assert "\n" not in msg
    assert msg.startswith("components.motor.total_efficiency: got 0.97, expected at most volumetric_efficiency")
    # the paper's Eq. 30 has no such bound: its sensitivity study takes η_m up to 1 at η_v = 0.95
    assert load_config("paper", ["components.motor.total_efficiency=1.0"]).component("motor").torque_efficiency == 1.0
