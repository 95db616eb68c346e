"""Time-domain road input of four wheels (hiirs.road.wheels): exact delays, the model's spectra."""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
from scipy import signal

from hiirs.errors import ConfigError
from hiirs.road import FullyCoherent, IsotropicCoherence, RoadSpectrum
from hiirs.road.tracks import track_psd_matrix
from hiirs.road.wheels import WheelTracks, lateral_tracks, synthesize_wheel_tracks

SPEC = RoadSpectrum.iso8608("C")
COH = IsotropicCoherence(1.6, 1.0)
#: front left, front right, rear left, rear right: wheelbase 2.7 m, track 1.6 m
FOUR = ((1.3, 0.8), (1.3, -0.8), (-1.4, 0.8), (-1.4, -0.8))
U = 20.0
TAU = 2.7 / U  # 0.135 s: 13.5 steps of 0.01 s, 27 steps of 0.005 s
BAND = (0.5, 40.0)


def _tracks(dt=0.01, duration=800.0, seed=3, positions=FOUR, coherence=COH):
    return synthesize_wheel_tracks(SPEC, coherence, positions, U, duration, dt, seed, band=BAND)


# --------------------------------------------------------------------- exact delay

def test_rear_wheel_is_the_front_wheel_delayed_by_whole_steps():
    r = _tracks(dt=0.005, duration=200.0)
    m = 27
    assert r.track_of.tolist() == [0, 1, 0, 1]
    np.testing.assert_allclose(r.delays, [0.0, 0.0, TAU, TAU], rtol=0, atol=1e-15)
    scale = np.max(np.abs(r.elevation))
    for front, rear in ((0, 2), (1, 3)):
        # rear(t) = front(t - L/u); the record is periodic, so the shift is circular
        np.testing.assert_allclose(r.elevation[m:, rear], r.elevation[:-m, front], rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(r.elevation[:m, rear], r.elevation[-m:, front], rtol=0, atol=1e-12 * scale)
    np.testing.assert_array_equal(r.elevation[:, :2], r.track_elevation)


def test_rear_wheel_is_the_front_wheel_delayed_by_half_steps():
    """At dt = 0.01 s the delay is 13.5 steps. The same seed at dt/2 synthesises the same
    harmonics (the band ends below both Nyquist frequencies), so the fine record holds the
    coarse one at even samples and the exact delayed front wheel at 27 fine steps."""
    coarse = _tracks(dt=0.01, duration=200.0)
    fine = _tracks(dt=0.005, duration=200.0)
    scale = np.max(np.abs(fine.elevation))
    np.testing.assert_allclose(coarse.elevation[:, 0], fine.elevation[::2, 0], rtol=0, atol=1e-12 * scale)
    expected_rear = np.roll(fine.elevation[:, 0], 27)[::2]
    np.testing.assert_allclose(coarse.elevation[:, 2], expected_rear, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(coarse.elevation[:, 3], np.roll(fine.elevation[:, 1], 27)[::2],
                               rtol=0, atol=1e-12 * scale)


def test_one_track_and_one_wheel():
    # three wheels in one lateral track (a single-track vehicle with a trailer wheel)
    line = ((2.0, 0.0), (0.0, 0.0), (-1.0, 0.0))
    r = _tracks(dt=0.005, duration=100.0, positions=line)
    assert r.track_y.tolist() == [0.0] and r.track_elevation.shape == (20000, 1)
    # 2 m / 20 m/s = 20 steps, 3 m / 20 m/s = 30 steps
    np.testing.assert_allclose(r.elevation[:, 1], np.roll(r.elevation[:, 0], 20), rtol=0, atol=0)
    np.testing.assert_allclose(r.elevation[:, 2], np.roll(r.elevation[:, 0], 30), rtol=0, atol=0)
    single = _tracks(duration=50.0, positions=[(0.3, 0.1)])
    assert single.elevation.shape == (5000, 1) and single.delays.tolist() == [0.0]


def test_fully_coherent_road_gives_one_profile_for_every_track():
    r = _tracks(duration=100.0, coherence=FullyCoherent())
    scale = np.max(np.abs(r.elevation))
    np.testing.assert_allclose(r.elevation[:, 1], r.elevation[:, 0], rtol=0, atol=1e-12 * scale)


def test_lateral_tracks_groups_equal_y():
    y, of = lateral_tracks([(1.0, 0.8), (1.0, -0.8), (-1.0, 0.8 + 1e-12), (0.0, 0.0)])
    assert y.tolist() == [0.8, -0.8, 0.0] and of.tolist() == [0, 1, 0, 2]


# --------------------------------------------------------------------- statistics
#
# Welch estimates (Hann, nperseg = 1024 at fs = 100 Hz: 0.098 Hz bins, 50 % overlap) of an
# 800 s record average K = 155 segments. For a Gaussian process one bin's auto-spectrum has
# the relative standard error sqrt(1.056 / K) = 0.083 (Hann at 50 % overlap); a band of B
# bins, whose neighbours are correlated by the window (about B / 1.9 independent values),
# has 0.083 / sqrt(B / 1.9): 0.040 for the narrowest band below (8 bins), 0.01 for the
# widest. 15 % is therefore 3.7 standard errors of the worst band. The synthesis draws only
# random phases (deterministic amplitudes), so its scatter is smaller still: over 40 seeds
# of a 400 s record the band errors had standard deviations of 0.010-0.028. The Welch bias
# of the f^-2 spectrum (curvature times the window's spectral width) is below 1 % above
# 1 Hz; bands start at 1 Hz, twice the synthesis band's lower edge, clear of its edge.
#
# Coherence and cross-spectral phase: the real part of the delay-compensated normalised
# cross-spectrum estimates gamma with a Gaussian standard error of about
# (1 - gamma^2) / sqrt(K B / (1.056 * 1.9)) <= 0.025 in the bands below (gamma from 0.87 to
# 0.2); 0.08 is more than 3 of them (observed scatter over 40 seeds: 0.006). A front and a
# rear wheel in one track are an exact delay: their estimated coherence is 1 up to the
# window's loss at the lag L/u (0.135 s of a 10.24 s segment, about 1 %), so the phase is
# free of random error and only the leakage bias of the sloped spectrum remains (observed
# 0.6 degrees); 2 degrees is the tolerance.

NPERSEG = 1024
AUTO_RTOL = 0.15
COHERENCE_ATOL = 0.08
PHASE_ATOL_DEG = 2.0


@lru_cache(maxsize=None)
def _welch():
    r = _tracks()
    z = r.elevation
    f, s = signal.csd(z[:, :, None], z[:, None, :], fs=1.0 / r.dt, nperseg=NPERSEG, axis=0)
    f, s = f[1:], s[1:]
    return r, f, s, track_psd_matrix(SPEC, COH, FOUR, U, f)


def test_auto_spectra_match_the_model_in_bands():
    _, f, s, model = _welch()
    edges = np.geomspace(1.0, 30.0, 7)
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (f >= lo) & (f < hi)
        assert m.sum() >= 8
        for i in range(len(FOUR)):
            est, ref = np.mean(s[m, i, i].real), np.mean(model[m, i, i].real)
            np.testing.assert_allclose(est, ref, rtol=AUTO_RTOL, atol=0,
                                       err_msg=f"wheel {i}, band {lo:.2f}-{hi:.2f} Hz")


def test_front_rear_cross_spectrum_phase_is_the_wheelbase_delay():
    r, f, s, _ = _welch()
    sel = (f >= 1.0) & (f <= 30.0)
    for front, rear in ((0, 2), (1, 3)):
        msc = np.abs(s[sel, front, rear]) ** 2 / (s[sel, front, front].real * s[sel, rear, rear].real)
        assert np.all(msc >= 0.95)
        # S_jk = S_D exp(-j w L/u): remove the model's phase, what is left is the error
        residual = np.angle(s[sel, front, rear] * np.exp(2j * np.pi * f[sel] * TAU), deg=True)
        np.testing.assert_allclose(residual, 0.0, rtol=0, atol=PHASE_ATOL_DEG)


def test_lateral_coherence_of_every_pair_is_the_model():
    r, f, s, model = _welch()
    edges = np.geomspace(0.8, 8.0, 5)
    gamma_checked = []
    for j in range(4):
        for k in range(j + 1, 4):
            dtau = r.delays[k] - r.delays[j]
            norm = np.sqrt(s[:, j, j].real * s[:, k, k].real)
            est = (s[:, j, k] * np.exp(2j * np.pi * f * dtau)).real / norm
            ref = (model[:, j, k] * np.exp(2j * np.pi * f * dtau)).real / model[:, j, j].real
            for lo, hi in zip(edges[:-1], edges[1:]):
                m = (f >= lo) & (f < hi)
                gamma_checked.append(np.mean(ref[m]))
                np.testing.assert_allclose(np.mean(est[m]), np.mean(ref[m]), rtol=0, atol=COHERENCE_ATOL,
                                           err_msg=f"pair {j},{k}, band {lo:.2f}-{hi:.2f} Hz")
    # the check spans partial coherence, not only gamma = 1 and 0
    assert min(gamma_checked) < 0.3 and 0.5 < np.median(gamma_checked) < 1.0


# --------------------------------------------------------------------- seeds, result, errors

def test_seeds_reproduce_and_differ():
    a, b, c = _tracks(duration=50.0, seed=7), _tracks(duration=50.0, seed=7), _tracks(duration=50.0, seed=8)
    np.testing.assert_array_equal(a.elevation, b.elevation)
    assert not np.allclose(a.elevation, c.elevation, rtol=0, atol=1e-6 * np.max(np.abs(a.elevation)))
    assert (a.seed, a.speed, a.band, a.dt, a.duration) == (7, U, BAND, 0.01, 50.0)


def test_result_is_frozen_with_read_only_arrays():
    r = _tracks(duration=20.0)
    assert isinstance(r, WheelTracks)
    np.testing.assert_array_equal(r.positions, np.array(FOUR))
    for name in ("t", "elevation", "positions", "delays", "track_y", "track_of", "track_elevation"):
        arr = getattr(r, name)
        assert arr.flags.writeable is False, name
        with pytest.raises(ValueError):
            arr.flat[0] = arr.flat[0]
    with pytest.raises(AttributeError):
        r.speed = 1.0


@pytest.mark.parametrize("kwargs, key", [
    ({"positions": []}, "positions"),
    ({"positions": [(1.0, np.nan)]}, "positions"),
    ({"positions": [(np.inf, 0.8)]}, "positions"),
    ({"positions": [(1.0, 0.8, 0.0)]}, "positions"),
    ({"positions": "front"}, "positions"),
    ({"speed": 0.0}, "speed"),
    ({"speed": -20.0}, "speed"),
    ({"speed": np.nan}, "speed"),
    ({"duration": 10.005}, "duration"),
    ({"dt": 0.0}, "dt"),
    ({"seed": -1}, "seed"),
    ({"seed": 1.5}, "seed"),
    ({"band": (40.0, 0.5)}, "band"),
    ({"band": (60.0, 70.0)}, "band"),
    ({"duration": 0.04}, "duration"),           # one harmonic (25 Hz) in the band: at least 0.05 s
])
def test_bad_input_names_the_field(kwargs, key):
    args = {"positions": FOUR, "speed": U, "duration": 10.0, "dt": 0.01, "seed": 1, "band": BAND} | kwargs
    with pytest.raises(ConfigError) as exc:
        synthesize_wheel_tracks(SPEC, COH, args["positions"], args["speed"], args["duration"], args["dt"],
                                args["seed"], band=args["band"])
    assert exc.value.key == key
    assert key in str(exc.value)
    if kwargs == {"duration": 0.04}:
        assert "at least 0.05 s" in str(exc.value)


def test_a_model_s_wheel_positions_drive_the_synthesis():
    """The road inputs of a model, in its order, from ``MechanicalModel.wheel_positions``."""
    from hiirs.models import three_strut_vehicle

    mech = three_strut_vehicle().mechanics
    r = synthesize_wheel_tracks(SPEC, COH, mech.wheel_positions, U, 20.0, 0.01, 1, band=BAND)
    assert r.elevation.shape == (2000, len(mech.road_names))
    assert r.track_y.tolist() == [y for _, y in mech.wheel_positions]  # three distinct tracks
    x = np.array([p[0] for p in mech.wheel_positions])
    np.testing.assert_allclose(r.delays, (x.max() - x) / U, rtol=0, atol=1e-15)
