"""The simulation summary against analytic signals."""

from __future__ import annotations

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from hiirs.comfort import weighting
from hiirs.config import build_system, load_config
from hiirs.elements import CheckValve, Fluid, Resistance
from hiirs.errors import ModelError
from hiirs.network import Branch, Network
from hiirs.simulation.simulate import Simulation
from hiirs.analysis.time_summary import DEFAULT_VAPOUR_PRESSURE, band_rms, summarize

DT, T_END, DISCARD = 1e-3, 6.0, 2.0
P_C = 30e3


@pytest.fixture(scope="module")
def mech():
    return build_system(load_config(None, ())).mechanics


def _network():
    valve = CheckValve("linear", 5e8, 0.7, 30e-6, P_C, 1e-12, 2e3, 130e3, Fluid(870.0, 0.05, 1.4e9))
    return Network(("a", "b"), ("c",), (Branch("cv", valve, "a", "b"), Branch("r", Resistance(1e9), "b", "c")))


def _sim(mech, t, acc, pressure, power, speed):
    n = mech.n_dof
    zeros = np.zeros((t.size, n))
    return Simulation(t, mech.dof_names, ("a", "b", "c"), ("cv", "r"), (), ("motor",), zeros, zeros, acc, pressure,
                      np.zeros((t.size, 2)), np.zeros((t.size, 0)), power[:, None], speed[:, None], 0, 0, 0.0)


def _signals(mech):
    t = DT * np.arange(round(T_END / DT))
    w = 2 * np.pi * t
    acc = np.zeros((t.size, mech.n_dof))
    heave, roll = mech.role_index("heave"), mech.role_index("roll")
    acc[:, heave] = 0.8 * np.sin(w * 2.0) + 0.3 * np.cos(w * 75.0)        # 75 Hz: outside a 0.5-50 Hz band
    acc[:, roll] = 0.5 * np.sin(w * 1.25 + 0.3)
    acc[t < DISCARD] = 1e3                                                  # a start-up transient to discard
    p_atm = 1.77e6 + 2.0e6 * np.sin(w * 0.5)                                # absolute, below 1 kPa part of the time
    # Δp of the valve from a to b: p_c + 5e4 sin(2π 3 t + 0.1)
    pressure = np.column_stack([1e6 + P_C + 5e4 * np.sin(w * 3.0 + 0.1), np.full(t.size, 1e6), p_atm])
    power = 12.0 + 4.0 * np.sin(w * 7.0)
    speed = 20.0 + 40.0 * np.sin(w * 1.0)
    return t, acc, pressure, power, speed


def test_rms_weighted_rms_and_band(mech):
    t, acc, pressure, power, speed = _signals(mech)
    system = SimpleNamespace(mechanics=mech, network=_network())
    sim = _sim(mech, t, acc, pressure, power, speed)
    s = summarize(sim, system, discard=DISCARD, band=(0.5, 50.0), linear=False)
    assert s.window == pytest.approx((DISCARD, T_END - DT), rel=1e-12, abs=0)
    v = s.values
    np.testing.assert_allclose(v["heave_acc_rms"], 0.8 / math.sqrt(2), rtol=1e-9, atol=0)
    np.testing.assert_allclose(v["heave_acc_rms_wk"], 0.8 / math.sqrt(2) * abs(weighting(2.0, "Wk")), rtol=1e-9, atol=0)
    np.testing.assert_allclose(v["roll_acc_rms"], 0.5 / math.sqrt(2), rtol=1e-9, atol=0)
    np.testing.assert_allclose(v["roll_acc_rms_we"], 0.5 / math.sqrt(2) * abs(weighting(1.25, "We")), rtol=1e-9, atol=0)
    assert "pitch_acc_rms" not in v
    # without a band: every harmonic, the RMS about the mean (Parseval)
    whole = summarize(sim, system, discard=DISCARD, linear=False)
    np.testing.assert_allclose(whole.values["heave_acc_rms"], math.sqrt(0.8 ** 2 / 2 + 0.3 ** 2 / 2), rtol=1e-9, atol=0)
    x = acc[t >= DISCARD, mech.role_index("heave")]
    np.testing.assert_allclose(band_rms(x, DT), np.std(x), rtol=1e-12, atol=0)


def test_powers_pressures_valves_cavitation_and_reverse_rotation(mech):
    t, acc, pressure, power, speed = _signals(mech)
    system = SimpleNamespace(mechanics=mech, network=_network())
    s = summarize(_sim(mech, t, acc, pressure, power, speed), system, discard=DISCARD, band=(0.5, 50.0), linear=False)
    np.testing.assert_allclose(s.harvested_power_by_motor["motor"], 12.0, rtol=1e-9, atol=0)
    np.testing.assert_allclose(s.values["harvested_power"], 12.0, rtol=1e-9, atol=0)
    np.testing.assert_allclose(s.mean_pressure["pressure[c]"], 1.77e6, rtol=1e-9, atol=0)
    np.testing.assert_allclose(s.mean_pressure["pressure[a]"], 1e6 + P_C, rtol=1e-9, atol=0)
    # Δp = p_c + 5e4 sin(2π 3 t + 0.1) crosses p_c twice per period: 4 s x 3 Hz x 2
    assert s.valve_switches == {"cv": 24}
    # node c below 1 kPa while sin(π t) < (1e3 - 1.77e6)/2e6 (2 whole periods of 2 s); a and b never
    frac = math.acos((1.77e6 - DEFAULT_VAPOUR_PRESSURE) / 2.0e6) / math.pi
    np.testing.assert_allclose(s.cavitation_time, 4.0 * frac, rtol=0, atol=2 * DT)
    np.testing.assert_allclose(s.cavitation_time_by_node["c"], s.cavitation_time, rtol=0, atol=0)
    assert s.cavitation_time_by_node["a"] == 0 and s.cavitation_time_by_node["b"] == 0
    # speed 20 + 40 sin: negative for a fraction (π − 2 asin(1/2)) / (2π) of the time... of 4 s
    np.testing.assert_allclose(s.reverse_rotation_time["motor"], 4.0 * (1 / 2 - math.asin(0.5) / math.pi),
                               rtol=0, atol=2 * DT)
    d = s.to_dict()
    json.dumps(d)
    assert d["units"]["heave_acc_rms_wk"] == "m/s^2" and d["units"]["pressure[a]"] == "Pa"
    assert d["units"]["harvested_power"] == "W" and d["pressures"] == "absolute" and d["energy"] is None


def test_linear_runs_add_the_operating_pressure_drop_and_report_no_cavitation(mech):
    t, acc, pressure, power, speed = _signals(mech)
    system = SimpleNamespace(mechanics=mech, network=_network())
    # deviations: Δp' = −100 kPa + 5e4 sin → Δp = 130 kPa − 100 kPa + ... crosses p_c = 30 kPa as before
    dev = pressure.copy()
    dev[:, 0] -= 100e3
    s = summarize(_sim(mech, t, acc, dev, power, speed), system, discard=DISCARD, linear=True)
    assert s.valve_switches == {"cv": 24}
    assert s.cavitation_time is None and s.to_dict()["cavitation_time_s"] is None


def test_energy_balance_is_carried_and_bad_windows_are_refused(mech):
    t, acc, pressure, power, speed = _signals(mech)
    system = SimpleNamespace(mechanics=mech, network=_network())
    sim = _sim(mech, t, acc, pressure, power, speed)
    energy = SimpleNamespace(to_dict=lambda: {"road_work_j": 1.5})
    assert summarize(sim, system, discard=0.0, energy=energy).to_dict()["energy"] == {"road_work_j": 1.5}
    with pytest.raises(ModelError, match="at least 2"):
        summarize(sim, system, discard=T_END)
    with pytest.raises(ModelError, match="discard"):
        summarize(sim, system, discard=-1.0)
    t2 = t.copy()
    t2[-1] += 0.5 * DT
    with pytest.raises(ModelError, match="uniformly spaced"):
        summarize(_sim(mech, t2, acc, pressure, power, speed), system, discard=0.0)
