"""Parseval checks of the synthetic road and the time-domain cross-check of the spectral RMS."""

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
