"""The energy balance in the time domain: closure, and the spectral balance in the linear limit."""

from __future__ import annotations

import json

import numpy as np
import pytest
from scipy import integrate

from hiirs.config import build_model, load_config
from hiirs.energy import power_spectra
from hiirs.errors import ModelError
from hiirs.road import RoadSpectrum
from hiirs.road.settings import coherence_model
from hiirs.road.wheels import synthesize_wheel_tracks
from hiirs.simulation.energy import DISSIPATION_ORDER, STORAGE_CATEGORIES, energy_terms
from hiirs.simulation.simulate import RoadInput, simulate

DT = 1e-3
CHARGE = 1.77e6
NONLINEAR = ("components.la.mean_pressure=1.77 MPa",)


def _setup(overrides=()):
    """The configuration, its system and its physical model with the linear laws."""
    cfg = load_config(None, overrides)
    model = build_model(cfg, linear=True)
    return cfg, model.system, model


def _tracks(cfg, system, duration, seed=3):
    return synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                   system.mechanics.wheel_positions, 20.0, duration, DT, seed, band=(0.5, 50.0))


def _check_closure(sim):
    rec = sim.energy
    bal = rec.balance()
    assert bal.road_work > 0
    assert bal.relative_residual < 1e-3, bal.to_dict()
    # every term matters: the residual is a tenth of the smallest term that is not zero,
    # so that leaving any one out would be seen
    terms = [abs(v) for v in list(bal.dissipated.values()) + list(bal.stored_change.values()) if v != 0]
    assert abs(bal.residual) < 0.1 * min(terms), (bal.residual, min(terms))
    # a window inside the run closes as well
    assert rec.balance(rec.t[10], rec.t[-5]).relative_residual < 1e-3
    assert list(bal.dissipated) == [c for c in DISSIPATION_ORDER if c in bal.dissipated]
    assert set(bal.stored_change) <= set(STORAGE_CATEGORIES)
    # the energy in the loads is the integral of the simulated electrical power
    load = integrate.simpson(sim.electrical_power.sum(axis=1), x=sim.t)
    np.testing.assert_allclose(bal.dissipated["load_resistance"], load, rtol=1e-4, atol=0)
    by_element = sum(sum(v.values()) for v in bal.dissipated_by_element.values())
    np.testing.assert_allclose(by_element, bal.total_dissipated, rtol=1e-12, atol=0)
    d = json.loads(json.dumps(bal.to_dict()))
    np.testing.assert_allclose(d["relative_residual"], bal.relative_residual, rtol=1e-12, atol=0)
    return bal


def test_the_balance_closes_with_the_linear_laws():
    cfg, system, model = _setup()
    road = RoadInput.from_tracks(_tracks(cfg, system, 4.0))
    t = np.linspace(0.0, 1.0, 1001)
    sim = simulate(model, road, (0.0, 1.0), t, rtol=1e-5, atol=1e-5, energy=True)
    bal = _check_closure(sim)
    assert {"pipelines", "valves", "leakage", "accumulator_valves", "motor_losses", "internal_resistance",
            "load_resistance"} <= {k for k, v in bal.dissipated.items() if v > 0}
    assert {"kinetic", "springs", "tyres", "oil", "gas", "lines", "motor_shaft"} == set(bal.stored_change)
    # the default run carries no energy record, and the states are the same
    plain = simulate(model, road, (0.0, 1.0), t, rtol=1e-5, atol=1e-5)
    assert plain.energy is None
    heave = system.mechanics.role_index("heave")
    np.testing.assert_allclose(sim.acceleration[:, heave], plain.acceleration[:, heave], rtol=0,
                               atol=1e-3 * np.abs(plain.acceleration[:, heave]).max())


def test_the_balance_closes_with_the_nonlinear_laws():
    cfg, system, model = _setup(NONLINEAR)
    charged = model.with_charge(CHARGE)
    road = RoadInput.from_tracks(_tracks(cfg, system, 4.0))
    # from the uniform charge (not the refined operating point)
    sim = simulate(charged, road, (0.0, 1.0), np.linspace(0.0, 1.0, 1001), rtol=1e-5, atol=1e-5, energy=True,
                   initial_state=charged.assembly().z0)
    bal = _check_closure(sim)
    assert bal.stored_change["gas"] != 0 and bal.dissipated["accumulator_valves"] > 0


def test_stacked_rates_equal_each_law_one_by_one():
    cfg, system, model = _setup(NONLINEAR)
    for m in (model, model.with_charge(CHARGE)):
        asm = m.assembly()
        terms = energy_terms(asm)
        rng = np.random.default_rng(4)
        z = asm.z0 + 1e-2 * asm.scale * rng.normal(size=asm.z0.size)
        u = 1e-2 * rng.normal(size=2 * len(system.mechanics.road_names))
        fast = terms.rates(z, u)
        row = 2 * len(terms.tyres) + 1
        for sl in asm.slots:
            p, x, _ = terms._law_inputs(sl, z)
            one = sl.law.dissipation(p, x)
            np.testing.assert_allclose(fast[row:row + one.size], one, rtol=1e-10,
                                       atol=1e-12 * np.abs(fast).max())
            row += one.size
        assert row == fast.size
        # a trailing sample axis gives the same
        np.testing.assert_allclose(terms.rates(np.stack([z, z], 1), np.stack([u, u], 1))[:, 1], fast,
                                   rtol=1e-12, atol=0)


def test_grouped_rates_of_the_rectifier_equal_each_law_one_by_one():
    # the eight check valves' dissipation is one call of their batch
    model = build_model(load_config("physical_hiirs"))
    system = model.system
    asm = model.assembly()
    terms = energy_terms(asm)
    rng = np.random.default_rng(6)
    z = asm.z0 + asm.scale * rng.normal(size=asm.z0.size)       # valves open and shut
    fast = terms.rates(z, np.zeros(2 * len(system.mechanics.road_names)))
    row = 2 * len(terms.tyres) + 1
    for sl in asm.slots:
        p, x, _ = terms._law_inputs(sl, z)
        one = sl.law.dissipation(p, x)
        np.testing.assert_allclose(fast[row:row + one.size], one, rtol=1e-12, atol=1e-12 * np.abs(fast).max())
        row += one.size
    assert row == fast.size


def _line_spectrum_power(system, elevation, dt):
    """Mean power by category of the frequency model for a periodic record (its harmonics)."""
    n = elevation.shape[0]
    spec = np.fft.rfft(elevation, axis=0)
    k = np.arange(1, (n + 1) // 2)
    k = k[np.any(np.abs(spec[k]) > 1e-14 * np.abs(spec).max(), axis=1)]
    amp = 2.0 * spec[k] / n                              # ξ(t) = Σ Re(amp_k e^{jω_k t})
    lines = 0.5 * np.conj(amp)[:, :, None] * amp[:, None, :]   # mean of products per line
    sp = power_spectra(system, k / (n * dt), lines)
    cats = {"road_work": sp.road_input.sum(), "tyre_damping": sp.tyre_damping.sum(),
            "suspension_damping": sp.suspension_damping.sum(), "motor_losses": sp.motor_loss.sum(),
            "internal_resistance": sp.internal.sum(), "load_resistance": sp.harvested.sum()}
    for name in ("pipelines", "valves", "leakage", "accumulator_valves"):
        cats[name] = (sum(sp.branch[:, i].sum() for i, c in enumerate(sp.branch_categories) if c == name)
                      + sum(sp.shunt[:, i].sum() for i, c in enumerate(sp.shunt_categories) if c == name))
    return cats


def test_mean_dissipation_equals_the_spectral_balance_in_the_linear_limit():
    period = 2.0
    cfg, system, model = _setup()
    tracks = _tracks(cfg, system, period)
    # one period of warm-up, then one period of the periodic steady state
    sim = simulate(model, RoadInput.from_tracks(tracks), (0.0, 2 * period), np.linspace(period, 2 * period, 201),
                   rtol=1e-5, atol=1e-5, energy=True)
    bal = sim.energy.balance()
    assert bal.relative_residual < 1e-3
    # the frequency model with the chamber compliances the simulator has (docs/time-domain.md, section 4)
    spectral = _line_spectrum_power(model.compliant_system(), tracks.elevation, DT)
    td = dict(bal.mean_power, road_work=bal.road_work / period)
    # 1e-3: the simulation reproduces the frequency model to ~5e-5 in amplitude (section 4),
    # so powers to ~1e-4; the lines to their model's accuracy (|T12| within 0.12 %: 2.5e-3)
    for name, expected in spectral.items():
        tol = 2.5e-3 if name == "pipelines" else 1e-3
        np.testing.assert_allclose(td.get(name, 0.0), expected, rtol=tol, atol=1e-9 * spectral["road_work"],
                                   err_msg=name)
    assert spectral["load_resistance"] > 1e-2 * spectral["road_work"]


def test_an_energy_window_must_be_an_output_time():
    cfg, system, model = _setup()
    road = RoadInput.from_tracks(_tracks(cfg, system, 1.0))
    sim = simulate(model, road, (0.0, 0.05), np.linspace(0.0, 0.05, 6), rtol=1e-4, atol=1e-4, energy=True)
    with pytest.raises(ModelError, match=r"time 0\.013 s is not an output time"):
        sim.energy.balance(0.013, 0.05)


def test_the_balance_closes_on_the_physical_rectifier():
    cfg = load_config("physical_hiirs")
    model = build_model(cfg)                       # charged: from its static operating point
    road = RoadInput.from_tracks(_tracks(cfg, model.system, 4.0))
    sim = simulate(model, road, (0.0, 0.25), np.linspace(0.0, 0.25, 251), rtol=1e-5, atol=1e-5, energy=True)
    bal = _check_closure(sim)
    # the one-way valves are nonlinear laws: their dissipation is Δp q(Δp)
    valves = [n for n, v in bal.dissipated_by_element.items() if "valves" in v]
    assert len(valves) >= 8 and bal.dissipated["valves"] > 0


def test_the_relative_residual_is_over_the_energy_moved_not_the_road_work_alone():
    """At rest the road does no work: a balance closed to 2e-14 J used to read 2e-14 / 1e-308."""
    from hiirs.simulation.energy_result import TimeEnergyBalance

    def balance(road_work, dissipated, stored):
        return TimeEnergyBalance(0.0, 1.0, road_work, {"left": road_work}, dissipated,
                                 {f"e{k}": {c: v} for k, (c, v) in enumerate(dissipated.items())}, stored,
                                 {f"s{k}": {c: v} for k, (c, v) in enumerate(stored.items())})

    at_rest = balance(0.0, {"valves": -0.05, "load_resistance": 0.05}, {"gas": 2e-14})
    assert at_rest.residual == pytest.approx(-2e-14, rel=1e-12, abs=0.0)
    assert at_rest.relative_residual == pytest.approx(2e-14 / (0.1 + 2e-14), rel=1e-12, abs=0.0)
    on_a_road = balance(100.0, {"tyre_damping": 60.0, "valves": 39.0}, {"gas": 0.9})
    assert on_a_road.relative_residual == pytest.approx(0.1 / 100.0, rel=1e-9, abs=0.0)   # the road work, as before
