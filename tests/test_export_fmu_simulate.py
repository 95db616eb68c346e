"""The FMU of ``hiirs export fmu`` simulated by fmpy (CVode) against ``hiirs simulate`` over
the same ISO 8608 class C road at 72 km/h: harvested power and RMS accelerations within
1 %, time series correlated to at least 0.999.

fmpy holds a Model Exchange FMU's inputs constant between its output points (its CVode
right-hand side sets the time, not the inputs), so the road is fed, and the outputs
sampled, every 0.25 ms: a hold of 0.125 ms on average, well below the road's content."""

from __future__ import annotations

import os

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy", reason="fmpy is not installed (extra hiirs[test])")

import hiirs  # noqa: E402
from hiirs.export.fmu import export_fmu, physical_model  # noqa: E402
from hiirs.road import RoadSpectrum  # noqa: E402
from hiirs.road.settings import coherence_model  # noqa: E402
from hiirs.road.wheels import synthesize_wheel_tracks  # noqa: E402
from hiirs.simulation.simulate import RoadInput, simulate  # noqa: E402

pytestmark = pytest.mark.skipif(not any(os.access(os.path.join(d, "gcc"), os.X_OK)
                                        for d in os.environ.get("PATH", "").split(os.pathsep)),
                                reason="no gcc on PATH")

DURATION, DT, HOLD, SPEED = 1.0, 1e-3, 2.5e-4, 20.0


def _road(cfg, model) -> RoadInput:
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                     model.system.mechanics.wheel_positions, SPEED, DURATION + 1.0, DT, 1,
                                     band=cfg.analysis.band)
    return RoadInput.from_tracks(tracks)


def _signals(road: RoadInput, names) -> np.ndarray:
    t = np.arange(0.0, DURATION + HOLD / 2, HOLD)
    u = road(t)
    r = len(names)
    sig = np.zeros(t.size, dtype=[("time", float)] + [(f"road[{w}]", float) for w in names]
                   + [(f"road_rate[{w}]", float) for w in names])
    sig["time"] = t
    for j, w in enumerate(names):
        sig[f"road[{w}]"], sig[f"road_rate[{w}]"] = u[j], u[r + j]
    return sig


@pytest.mark.parametrize("name, linear", [("physical_hiirs", False), ("paper", True)])
def test_fmu_simulated_by_fmpy_matches_hiirs_simulate(tmp_path, name, linear):
    cfg = hiirs.load_config(name)
    model = physical_model(cfg, linear=linear)
    road = _road(cfg, model)
    mech = model.system.mechanics
    sim = simulate(model, road, (0.0, DURATION), np.arange(0.0, DURATION + DT / 2, DT), method="RadauIIA-numba")
    path = tmp_path / "car.fmu"
    export_fmu(model, path)
    roles = [r for r in ("heave", "roll", "pitch") if mech.has_role(r)]
    res = fmpy.simulate_fmu(str(path), start_time=0.0, stop_time=DURATION, input=_signals(road, mech.road_names),
                            output_interval=HOLD, relative_tolerance=1e-6,
                            output=[f"{r}_acc" for r in roles] + ["harvested_power"])
    # the FMU's samples at the simulation's output times
    at = np.searchsorted(res["time"], sim.t - HOLD / 4)
    assert np.allclose(res["time"][at], sim.t, atol=1e-9)
    for role in roles:
        ref, got = sim.acceleration[:, mech.role_index(role)], res[f"{role}_acc"][at]
        assert np.sqrt(np.mean(got ** 2)) == pytest.approx(np.sqrt(np.mean(ref ** 2)), rel=0.01), role
        assert np.corrcoef(got, ref)[0, 1] >= 0.999, role
    power, got = sim.electrical_power.sum(axis=1), res["harvested_power"][at]
    assert got.mean() == pytest.approx(power.mean(), rel=0.01)
    assert np.corrcoef(got, power)[0, 1] >= 0.999
