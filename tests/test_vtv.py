"""ISO 2631-1 vibration total value of several axes (hiirs.comfort.vtv)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hiirs.comfort import iso2631
from hiirs.comfort.vtv import (
    SEAT_COMFORT,
    SEAT_HEALTH,
    AxisFactor,
    axis_weighted_rms,
    vibration_total_value,
    vibration_total_value_from_psd,
)
from hiirs.errors import ConfigError

F = np.geomspace(0.1, 100.0, 2000)
BAND = (0.5, 80.0)


def test_factor_table_is_the_standard_for_a_seated_person():
    table = {axis: (fac.k, fac.weighting) for axis, fac in SEAT_COMFORT.items()}
    assert table == {"x": (1.0, "Wd"), "y": (1.0, "Wd"), "z": (1.0, "Wk"),
                     "rx": (0.63, "We"), "ry": (0.4, "We"), "rz": (0.2, "We")}
    assert {a: f.k for a, f in SEAT_HEALTH.items()} == {"x": 1.4, "y": 1.4, "z": 1.0}
    # the weightings are the module's own, not copies
    for fac in SEAT_COMFORT.values():
        assert fac.weighting in iso2631.WEIGHTINGS
    with pytest.raises(TypeError):
        SEAT_COMFORT["z"] = AxisFactor(2.0, "Wk", "m/s^2")  # type: ignore[index]


@pytest.mark.parametrize("axis", list(SEAT_COMFORT))
def test_single_axis_is_k_times_a_w(axis):
    assert_allclose(vibration_total_value({axis: 0.37}), SEAT_COMFORT[axis].k * 0.37, rtol=1e-15, atol=0)


def test_axes_combine_root_sum_square():
    a = {"x": 0.1, "y": 0.2, "z": 0.5, "rx": 0.3, "ry": 0.25, "rz": 0.05}
    expected = math.sqrt(0.1**2 + 0.2**2 + 0.5**2 + (0.63 * 0.3) ** 2 + (0.4 * 0.25) ** 2 + (0.2 * 0.05) ** 2)
    assert_allclose(vibration_total_value(a), expected, rtol=1e-15, atol=0)
    # root sum square of the parts' own totals
    parts = [vibration_total_value({"x": 0.1, "y": 0.2}), vibration_total_value({"z": 0.5, "rx": 0.3}),
             vibration_total_value({"ry": 0.25, "rz": 0.05})]
    assert_allclose(vibration_total_value(a), math.sqrt(sum(p * p for p in parts)), rtol=1e-15, atol=0)
    assert_allclose(vibration_total_value({"x": 0.3, "z": 0.4}, SEAT_HEALTH),
                    math.hypot(1.4 * 0.3, 0.4), rtol=1e-15, atol=0)
    assert vibration_total_value({"z": 0.0}) == 0.0


@pytest.mark.parametrize("axis", ["pitch", "Z", "theta_x", 3])
def test_unknown_axis_is_rejected_with_its_name(axis):
    with pytest.raises(ConfigError) as exc:
        vibration_total_value({"z": 0.5, axis: 0.1})
    assert exc.value.key == "comfort.axis" and exc.value.value == axis
    assert repr(axis) in str(exc.value)


def test_rotation_is_not_a_health_axis_and_bad_values_are_rejected():
    with pytest.raises(ConfigError, match="'rx'"):
        vibration_total_value({"rx": 0.1}, SEAT_HEALTH)
    with pytest.raises(ConfigError, match="comfort.axis"):
        vibration_total_value({})
    for bad in (-0.1, math.nan, math.inf, "0.1 m/s2"):
        with pytest.raises(ConfigError) as exc:
            vibration_total_value({"z": bad})
        assert exc.value.key == "weighted_rms[z]"
    with pytest.raises(ConfigError, match="comfort.axis"):
        axis_weighted_rms(F, np.ones_like(F), "yaw", BAND)


def test_axis_weighted_rms_uses_the_axis_weighting():
    psd = 1e-2 * (1.0 + F) ** -1.0
    for axis, fac in SEAT_COMFORT.items():
        assert_allclose(axis_weighted_rms(F, psd, axis, BAND), iso2631.weighted_rms(F, psd, fac.weighting, BAND),
                        rtol=1e-15, atol=0)
    # Wk and We differ, so the choice matters
    assert not math.isclose(axis_weighted_rms(F, psd, "z", BAND), axis_weighted_rms(F, psd, "rx", BAND),
                            rel_tol=1e-3)


def test_vtv_from_psds():
    psd = {"z": 0.02 * np.ones_like(F), "rx": 0.05 * np.ones_like(F), "ry": 0.03 * np.ones_like(F)}
    expected = math.sqrt(iso2631.weighted_rms(F, psd["z"], "Wk", BAND) ** 2
                         + (0.63 * iso2631.weighted_rms(F, psd["rx"], "We", BAND)) ** 2
                         + (0.4 * iso2631.weighted_rms(F, psd["ry"], "We", BAND)) ** 2)
    assert_allclose(vibration_total_value_from_psd(F, psd, BAND), expected, rtol=1e-14, atol=0)
    with pytest.raises(ConfigError, match="'roll'"):
        vibration_total_value_from_psd(F, {"roll": psd["rx"]}, BAND)


def test_axis_factor_validation():
    with pytest.raises(ConfigError, match="comfort.weighting"):
        AxisFactor(1.0, "Wq", "m/s^2")
    with pytest.raises(ConfigError, match="comfort.k"):
        AxisFactor(-1.0, "Wk", "m/s^2")
