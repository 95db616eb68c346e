"""The levers against harshness in the nonlinear time-domain simulation of the physical HIIRS.

A short run (0.5 s of ISO 8608 class C at 72 km/h, from the static operating point) of the
preset with each lever added: its energy goes into the balance (the bypass and the relief
valves dissipate under ``valves``, the hose stores under ``oil``) with a relative residual
of at most 1e-6; asked for the compiled engine, the run takes it (the hose: a linear
law) or takes the numpy path and says why (the flow laws have no compiled kernel), and
the numbers are then those of the numpy path. The bypass lowers the RMS heave
acceleration, the relief valves cap the chamber pressure.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest

from levers import AC_NODES, config

from hiirs.config import build_model, load_config
from hiirs.road import RoadSpectrum
from hiirs.road.settings import coherence_model
from hiirs.road.wheels import synthesize_wheel_tracks
from hiirs.simulation.simulate import RoadInput, simulate

pytestmark = pytest.mark.filterwarnings("error")

SPAN = 0.5
DT = 2e-3


def _run(cfg, method="RadauIIA-numba"):
    model = build_model(cfg)
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                     model.system.mechanics.wheel_positions, 20.0, 2.0, DT, 7, band=(0.5, 50.0))
    t = np.linspace(0.0, SPAN, int(round(SPAN / DT)) + 1)
    return simulate(model, RoadInput.from_tracks(tracks), (0.0, SPAN), t, rtol=1e-6, atol=1e-6, energy=True,
                    method=method)


@lru_cache(maxsize=None)
def _lever(lever: str):
    """The compiled engine asked for, on the preset with ``lever`` at every AC node (run once)."""
    return _run(config(lever))


@pytest.fixture(scope="module")
def preset():
    return _run(load_config("physical_hiirs"))


def _heave_rms(sim) -> float:
    return float(np.sqrt(np.mean(sim.acceleration[:, sim.dof_names.index("y_b")] ** 2)))


def _by_source(sim) -> dict:
    return sim.energy.balance().dissipated_by_element


@pytest.mark.parametrize("lever", ["bypass", "relief"])
def test_flow_laws_dissipate_under_valves_and_fall_back_to_numpy(lever, preset):
    sim = _lever(lever)
    bal = sim.energy.balance()
    assert bal.relative_residual <= 1e-6, bal.to_dict()
    names = [f"{lever}_{n}" for n in AC_NODES]
    by_source = _by_source(sim)
    assert all(by_source[n]["valves"] > 0 for n in names)
    assert bal.dissipated["valves"] > sum(by_source[n]["valves"] for n in names)   # the check valves' too
    assert sim.engine == "RadauIIA" and "no compiled kernel" in sim.fallback
    assert all(n in sim.fallback for n in names)
    if lever == "bypass":
        assert _heave_rms(sim) < _heave_rms(preset)
    else:
        ports = [sim.node_names.index(p) for p in ("left_upper", "right_upper")]
        assert sim.node_pressure[:, ports].max() < preset.node_pressure[:, ports].max()


def test_the_fallback_is_the_numpy_path(preset):
    fast, plain = _lever("bypass"), _run(config("bypass"), method="RadauIIA")
    assert plain.fallback == "" and plain.engine == "RadauIIA"
    np.testing.assert_array_equal(fast.node_pressure, plain.node_pressure)


def test_hose_stores_as_oil_on_the_compiled_engine(preset):
    sim = _lever("hose")
    assert sim.engine == "RadauIIA-numba" and sim.fallback == ""
    bal = sim.energy.balance()
    assert bal.relative_residual <= 1e-6, bal.to_dict()
    assert preset.engine == "RadauIIA-numba"
    assert preset.energy.balance().relative_residual <= 1e-6
    # its oil is stored at its node: the AC nodes hold more oil energy than without it
    stored = sim.energy.stored[:, [sim.energy.stored_names.index(("oil", n)) for n in AC_NODES]]
    plain = preset.energy.stored[:, [preset.energy.stored_names.index(("oil", n)) for n in AC_NODES]]
    assert stored.max() > 1.5 * plain.max()
