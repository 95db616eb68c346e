"""Steady cornering: static and quasi-static stiffness, roll gradient."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hiirs.analysis.cornering import STANDARD_GRAVITY, quasi_static_stiffness, roll_gradient, static_stiffness
from hiirs.config import build_system, build_traditional, load_preset
from hiirs.errors import ModelError


def test_traditional_roll_gradient_is_the_series_spring_formula():
    """Body roll on four springs in series with their tyres: K = Σ k_s k_t/(k_s + k_t) y²."""
    cfg = load_preset("roll_plane_his")
    car = build_traditional(cfg)
    ks, kt, y, mass, h = 80e3, 300e3, 0.9, 2800.0, 0.5
    k_roll = 4 * ks * kt / (ks + kt) * y ** 2
    expected = math.degrees(mass * STANDARD_GRAVITY * h / k_roll)
    assert roll_gradient(car, h, None) == pytest.approx(expected, rel=1e-9, abs=0)
    assert roll_gradient(car, h, 5.0) == pytest.approx(expected, rel=1e-9, abs=0)


def test_static_stiffness_of_springs_is_k():
    car = build_traditional(load_preset("full_car_hiirs"))
    np.testing.assert_allclose(static_stiffness(car), car.mechanics.stiffness, rtol=1e-9, atol=1e-6)


def test_roll_plane_his_is_much_stiffer_in_roll_at_equal_heave():
    cfg = load_preset("roll_plane_his")
    his, trad = roll_gradient(build_system(cfg), 0.5, 5.0), roll_gradient(build_traditional(cfg), 0.5, 5.0)
    assert his < 0.5 * trad
    # the longer the turn, the more fluid passes the seals: the stiffness only falls
    grads = [roll_gradient(build_system(cfg), 0.5, d) for d in (1.0, 5.0, 50.0, None)]
    assert all(a <= b * (1 + 1e-12) for a, b in zip(grads, grads[1:]))


def test_bad_arguments():
    car = build_traditional(load_preset("full_car_hiirs"))
    with pytest.raises(ModelError, match="roll_arm"):
        roll_gradient(car, -0.5, None)
    with pytest.raises(ModelError, match="duration"):
        quasi_static_stiffness(car, 0.0)
