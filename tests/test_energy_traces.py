"""Time traces: their time average converges to the exact mean power."""

from __future__ import annotations


import numpy as np
import pytest

from hiirs.config import build_system, build_traditional, load_config, with_overrides
from hiirs.energy import road_mean_power
from hiirs.energy.traces import power_trace
from hiirs.errors import ConfigError
from hiirs.road import IsotropicCoherence, RoadSpectrum

ROAD = RoadSpectrum.iso8608("C")
COH = IsotropicCoherence(1.8, 1.0)


def build(*overrides):
    """The preset's HIIRS car and its traditional counterpart, with configuration overrides."""
    cfg = with_overrides(load_config(), list(overrides))
    return build_system(cfg), build_traditional(cfg)


def test_trace_mean_converges_to_exact_mean():
    hiirs, _ = build()
    exact = road_mean_power(hiirs, ROAD, COH, 20.0, band=(0.5, 50.0))
    tr = power_trace(hiirs, ROAD, COH, 20.0, duration=400.0, dt=0.005, seed=7)
    assert tr.power.shape == (80000, 2)
    np.testing.assert_allclose(tr.mean_power, exact.harvested, rtol=0.05, atol=0)
    assert np.all(tr.power >= 0.0)
    # reproducible with the seed, different otherwise
    tr2 = power_trace(hiirs, ROAD, COH, 20.0, duration=20.0, dt=0.005, seed=7)
    tr3 = power_trace(hiirs, ROAD, COH, 20.0, duration=20.0, dt=0.005, seed=7)
    tr4 = power_trace(hiirs, ROAD, COH, 20.0, duration=20.0, dt=0.005, seed=8)
    np.testing.assert_array_equal(tr2.power, tr3.power)
    assert not np.allclose(tr2.power, tr4.power, rtol=1e-3, atol=0)
    # I and Q_M are proportional (Eq. 56)
    el = hiirs.network.branches[hiirs.network.branch_index("a.6")].element
    np.testing.assert_allclose(tr2.current[:, 0], el.flow_to_speed * el.speed_to_current
                               * tr2.flow[:, 0], rtol=1e-9, atol=1e-15)


def test_trace_errors():
    hiirs, _ = build()
    with pytest.raises(ConfigError):
        power_trace(hiirs, ROAD, COH, 20.0, duration=10.0, dt=0.02, seed=1)  # Nyquist 25 Hz
    with pytest.raises(ConfigError):
        power_trace(hiirs, ROAD, COH, 20.0, duration=10.0, dt=0.005, seed=1, band=(3.0, 1.0))
