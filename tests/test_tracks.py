"""Road input PSD matrix of any number of wheels, and a road response of a three-strut body."""

from __future__ import annotations

import numpy as np

from hiirs.analysis.road_response import road_response_from_psd
from hiirs.analysis.road_transfer import road_transfer
from hiirs.models import THREE_STRUT, three_strut_vehicle
from hiirs.road import IsotropicCoherence, RoadSpectrum, input_psd_matrix
from hiirs.road.tracks import track_psd_matrix

F = np.geomspace(0.5, 50.0, 400)
SPEC = RoadSpectrum.iso8608("C")
COH = IsotropicCoherence(1.5, 1.0)
FOUR = ((1.3, 0.8), (1.3, -0.8), (-1.4, 0.8), (-1.4, -0.8))


def test_four_wheels_hermitian_psd_and_wheelbase_phase():
    u = 20.0
    s = track_psd_matrix(SPEC, COH, FOUR, u, F)
    np.testing.assert_allclose(s, np.conj(np.swapaxes(s, 1, 2)), rtol=0, atol=0)
    ev = np.linalg.eigvalsh(s)
    assert np.all(ev >= -1e-12 * ev.max(axis=1, keepdims=True))
    # front-left to rear-left: same track, delayed by L/u
    lag = -2 * np.pi * F * (1.3 + 1.4) / u
    np.testing.assert_allclose(s[:, 0, 2], s[:, 0, 0] * np.exp(1j * lag), rtol=1e-13, atol=0)
    # front-left to front-right: the two-track model exactly
    two = input_psd_matrix(SPEC, IsotropicCoherence(1.6, 1.0), u, F)
    np.testing.assert_allclose(s[:, :2, :2], two, rtol=1e-14, atol=0)


def test_three_strut_road_response_without_special_code():
    sys3 = three_strut_vehicle()
    positions = [(x, y) for _, x, y in THREE_STRUT["struts"]]
    tr = road_transfer(sys3, F)
    res = road_response_from_psd(tr, track_psd_matrix(SPEC, COH, positions, 20.0, F), speed=20.0,
                                 band=(0.5, 50.0))
    assert res.heave_acc_rms > 0 and np.isfinite(res.roll_acc_rms)
    assert {"travel[front]", "tyre_load[rear_left]"} <= set(res.rms)
    # a fully coherent, undelayed road (all wheels on one track at x = 0) excites no roll
    # (the body is symmetric); the quadratic form cancels to rounding, ~1e-16 of the
    # heave PSD, i.e. ~1e-8 of its RMS
    same = track_psd_matrix(SPEC, COH, [(0.0, 0.0)] * 3, 20.0, F)
    flat = road_response_from_psd(tr, same, speed=20.0, band=(0.5, 50.0))
    assert flat.roll_acc_rms <= 1e-7 * flat.heave_acc_rms
