"""Parseval checks of the synthetic road, the time-domain cross-check of the spectral RMS, and
the convergence of the time-domain simulator with its tolerance."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.analysis.random_response import road_response
from hiirs.analysis.timedomain import expected_periodic_rms, time_domain_rms
from hiirs.config import build_system, build_traditional, load_config
from hiirs.errors import ModelError
from hiirs.road import FullyCoherent, IsotropicCoherence, RoadSpectrum, synthesize_two_track
from hiirs.spectra import band_rms

BAND = (0.5, 50.0)
SPEED = 20.0


@pytest.fixture(scope="module")
def cfg():
    return load_config()


@pytest.fixture(scope="module")
def spectral(cfg):
    f = np.geomspace(BAND[0], BAND[1], 4000)
    return road_response(build_traditional(cfg), RoadSpectrum.iso8608("B"),
                         IsotropicCoherence(1.8, 1.0), SPEED, f, band=BAND)


def test_parseval_synthetic_road_vs_spectrum():
    sp = RoadSpectrum.iso8608("B")
    length, dx = 8000.0, 0.04
    n_band = (BAND[0] / SPEED, BAND[1] / SPEED)
    road = synthesize_two_track(sp, IsotropicCoherence(1.8, 1.0), length, dx, seed=3, n_band=n_band)
    k = np.arange(1, int(round(length / dx)) // 2)
    nk = k / length
    nk = nk[(nk >= n_band[0]) & (nk <= n_band[1])]
    discrete = np.sum(sp.spatial_psd(nk)) / length
    np.testing.assert_allclose(np.mean(road.left**2), discrete, rtol=1e-10, atol=0)
    # continuous band integral: spatial (c (1/n_lo - 1/n_hi)) and temporal (Eq. 48) forms agree
    c = sp.paper_coefficient
    spatial = c * (1 / n_band[0] - 1 / n_band[1])
    f = np.geomspace(BAND[0], BAND[1], 20001)
    temporal = band_rms(f, sp.temporal_psd(f, SPEED), BAND) ** 2
    np.testing.assert_allclose(temporal, spatial, rtol=1e-6, atol=0)
    np.testing.assert_allclose(np.mean(road.left**2), spatial, rtol=5e-3, atol=0)
    np.testing.assert_allclose(np.mean(road.right**2), spatial, rtol=5e-2, atol=0)


def test_time_domain_matches_spectral_rms_within_3_percent(cfg, spectral):
    td = time_domain_rms(build_traditional(cfg), RoadSpectrum.iso8608("B"),
                         IsotropicCoherence(1.8, 1.0), SPEED, band=BAND, duration=400.0,
                         dt=2e-3, seed=0)
    np.testing.assert_allclose(td.heave_acc_rms, spectral.heave_acc_rms, rtol=0.03, atol=0)
    np.testing.assert_allclose(td.roll_acc_rms, spectral.roll_acc_rms, rtol=0.03, atol=0)


def test_time_domain_coherent_road_is_deterministic(cfg):
    """Identical tracks: deterministic amplitudes, so the periodic RMS is exact up to integration error."""
    trad = build_traditional(cfg)
    sp = RoadSpectrum.iso8608("C")
    td = time_domain_rms(trad, sp, FullyCoherent(), SPEED, band=BAND, duration=100.0, dt=1e-3,
                         seed=5, warmup=5.0)
    b_exp, r_exp = expected_periodic_rms(trad, sp, FullyCoherent(), SPEED, band=BAND, duration=100.0)
    np.testing.assert_allclose(td.heave_acc_rms, b_exp, rtol=5e-3, atol=0)
    np.testing.assert_allclose(td.roll_acc_rms, 0.0, rtol=0, atol=1e-9 * b_exp)
    assert r_exp <= 1e-7 * b_exp


def test_time_domain_rejects_hydraulic_system(cfg):
    with pytest.raises(ModelError):
        time_domain_rms(build_system(cfg), RoadSpectrum.iso8608("B"), FullyCoherent(), SPEED,
                        band=BAND, duration=10.0, dt=1e-2)


def test_simulation_converges_with_the_tolerance():
    """Tightening rtol and atol tenfold moves every RMS and the mean power by < 0.5 %."""
    from hiirs.road.settings import coherence_model
    from hiirs.road.wheels import synthesize_wheel_tracks
    from hiirs.config import build_model
    from hiirs.simulation.simulate import RoadInput, simulate

    # the paper preset's circuit with both accumulators at the charge pressure, the
    # nonlinear laws about it (as bench/bench_timedomain.py)
    cfg = load_config(None, ("components.la.mean_pressure=1.77 MPa",))
    model = build_model(cfg, charge_pressure=1.77e6)
    system = model.system
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                     system.mechanics.wheel_positions, SPEED, 4.0, 1e-3, 3, band=BAND)
    t = np.linspace(0.0, 1.0, 1001)
    results = []
    for tol in (1e-5, 1e-6):
        sim = simulate(model, RoadInput.from_tracks(tracks), (0.0, 1.0), t, rtol=tol, atol=tol, energy=True,
                       initial_state=model.assembly().z0)
        rms = {name: np.sqrt(np.mean((a - a.mean(axis=0)) ** 2, axis=0))
               for name, a in (("acceleration", sim.acceleration), ("node_pressure", sim.node_pressure),
                               ("branch_flow", sim.branch_flow), ("shunt_flow", sim.shunt_flow),
                               ("motor_speed", sim.motor_speed))}
        rms["mean_power"] = sim.electrical_power.mean(axis=0)
        rms["dissipated"] = np.array(list(sim.energy.balance().mean_power.values()))
        results.append(rms)
    coarse, fine = results
    for name in fine:
        assert np.all(fine[name] > 0) or name == "dissipated"
        np.testing.assert_allclose(coarse[name], fine[name], rtol=5e-3, atol=1e-12 * np.abs(fine[name]).max(),
                                   err_msg=name)
