"""The levers against harshness in the nonlinear time-domain simulation of the physical HIIRS.

A short run (0.5 s of ISO 8608 class C at 72 km/h, from the static operating point) of the
preset with each lever added: its energy goes into the balance (the bypass and the relief
valves dissipate under ``valves``, the hose stores under ``oil``) with a relative residual
of at most 1e-6; the compiled engine takes each (the orifice kernel, the hose a linear
law) and agrees with the numpy path; a flow law without a compiled kernel makes it take
the numpy path and say why. The bypass lowers the RMS heave acceleration, the relief
valves cap the chamber pressure.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest

from levers import AC_NODES, config

from hiirs.config import build_model, load_config
from hiirs.elements import BypassOrifice
from hiirs.elements.base import law_options
from hiirs.laws.memoryless import flow_law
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
def test_orifice_laws_dissipate_under_valves_on_the_compiled_engine(lever, preset):
    sim = _lever(lever)
    bal = sim.energy.balance()
    assert bal.relative_residual <= 1e-6, bal.to_dict()
    names = [f"{lever}_{n}" for n in AC_NODES]
    by_source = _by_source(sim)
    assert all(by_source[n]["valves"] > 0 for n in names)
    assert bal.dissipated["valves"] > sum(by_source[n]["valves"] for n in names)   # the check valves' too
    assert sim.engine == "RadauIIA-numba" and sim.fallback == ""
    if lever == "bypass":
        assert _heave_rms(sim) < _heave_rms(preset)
    else:
        ports = [sim.node_names.index(p) for p in ("left_upper", "right_upper")]
        assert sim.node_pressure[:, ports].max() < preset.node_pressure[:, ports].max()


@pytest.mark.parametrize("lever", ["bypass", "relief"])
def test_the_compiled_orifice_kernel_is_the_numpy_law(lever):
    fast, plain = _lever(lever), _run(config(lever), method="RadauIIA")
    assert plain.engine == "RadauIIA" and plain.fallback == ""
    for name in ("node_pressure", "acceleration"):
        a, b = getattr(fast, name), getattr(plain, name)
        np.testing.assert_allclose(a, b, rtol=0.0, atol=1e-8 * np.abs(b).max())
    da, db = fast.energy.balance().dissipated, plain.energy.balance().dissipated
    np.testing.assert_allclose([da[k] for k in db], list(db.values()), rtol=1e-8, atol=1e-12)


def test_a_law_without_a_kernel_falls_back_to_numpy_and_says_why(monkeypatch):
    """A flow law the compiled kernels do not have (the bypass's flow as a plain FlowLaw)."""
    monkeypatch.setattr(BypassOrifice, "time_domain_law",
                        lambda self, options=None, name="": flow_law(self, law_options(options).linear))
    sim = _run(config("bypass"))
    assert sim.engine == "RadauIIA" and "no compiled kernel" in sim.fallback
    assert all(f"bypass_{n} (FlowLaw)" in sim.fallback for n in AC_NODES)
    assert sim.energy.balance().relative_residual <= 1e-6
    np.testing.assert_allclose(sim.node_pressure, _lever("bypass").node_pressure, rtol=0.0,
                               atol=1e-8 * np.abs(sim.node_pressure).max())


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
