"""Modes of two cars compared like with like: by shape (MAC), not by label (docs/full-car.md)."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.errors import ModelError
from hiirs.modal.modes import match_modes, modal_assurance


def test_mac_is_one_for_the_same_shape_and_zero_for_orthogonal_ones():
    a = [np.array([1.0, 1.0j, 0.0]), np.array([0.0, 0.0, 2.0])]
    b = [np.array([0.0, 0.0, -1.0j]), (3 - 1j) * a[0]]
    mac = modal_assurance(a, b)
    np.testing.assert_allclose(mac, [[0.0, 1.0], [1.0, 0.0]], atol=1e-15)
    assert match_modes(a, b) == ((0, 1, pytest.approx(1.0)), (1, 0, pytest.approx(1.0)))
    w = np.diag([1.0, 4.0, 1.0])
    assert modal_assurance([np.array([1.0, 1.0, 0])], [np.array([1.0, 0, 0])], w)[0, 0] == pytest.approx(0.2)
    assert match_modes([np.array([1.0, 0, 0])], [np.array([0, 1.0, 0])]) == ()
    with pytest.raises(ModelError, match="b"):
        modal_assurance(a, [np.ones(2)])
    with pytest.raises(ModelError, match="weight"):
        modal_assurance(a, b, np.eye(2))


def test_roll_plane_his_against_the_traditional_car_mode_for_mode():
    from hiirs.config import build_system, build_traditional, load_config
    from hiirs.modal import modal_analysis

    cfg = load_config("roll_plane_his")
    his, trad = build_system(cfg), build_traditional(cfg)
    a = modal_analysis(trad, real_interval=None).modes
    b = modal_analysis(his, real_interval=None).modes
    pairs = {a[i].label: (b[j], mac) for i, j, mac in match_modes(a, b, his.mechanics.mass)}
    # the traditional car's "heave" (front-axle bounce) is the HIS's "pitch", and the other way round
    assert pairs["heave"][0].label == "pitch" and pairs["pitch"][0].label == "heave"
    assert pairs["roll"][0].label == "roll"
    ratio = {k: pairs[k][0].frequency_hz / next(m for m in a if m.label == k).frequency_hz - 1
             for k in ("heave", "pitch", "roll")}
    assert ratio["heave"] == pytest.approx(-0.071, abs=1e-3) and ratio["pitch"] == pytest.approx(-0.073, abs=1e-3)
    assert ratio["roll"] == pytest.approx(0.506, abs=1e-3)
    assert min(mac for _, mac in pairs.values()) > 0.97
    # the same-label comparison (1.49 Hz for both "heave") pairs two different shapes
    same = modal_assurance([next(m for m in a if m.label == "heave")], [next(m for m in b if m.label == "heave")],
                           his.mechanics.mass)[0, 0]
    assert same < 0.05
