"""Acceptance tests of the half car (paper Eq. 2 with erratum 1) and its traditional twin."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import scipy.signal as sig
from numpy.testing import assert_allclose

from hiirs.errors import ConfigError, ModelError
from hiirs.mechanics import (HALF_CAR_DOFS, HalfCar, MechanicalModel, WheelStation,
                             half_car_model, traditional_half_car)
from hiirs.system import CoupledSystem, frequency_response
from reference.scalar_core import paper_mck

# deliberately asymmetric so that every entry is checked
ML, MR, MB, INERTIA = 60.0, 55.0, 1400.0, 625.0
KSL, KSR, KTL, KTR = 30e3, 33e3, 300e3, 280e3
CTL, CTR, BL, BR = 150.0, 120.0, 0.9, 0.8
CAR = HalfCar(MB, INERTIA, WheelStation(ML, KSL, 0.0, KTL, CTL, BL),
              WheelStation(MR, KSR, 0.0, KTR, CTR, BR))
W = 2 * np.pi * np.geomspace(0.1, 50.0, 300)


def test_half_car_matrices_equal_eq2_by_hand():
    mech = half_car_model(CAR)
    m, c, k = paper_mck(ML, MR, MB, INERTIA, KSL, KSR, KTL, KTR, CTL, CTR, BL, BR)
    assert mech.dof_names == HALF_CAR_DOFS == ("y_wl", "y_wr", "y_b", "theta")
    assert_allclose(mech.mass, m, rtol=0, atol=0)
    assert_allclose(mech.stiffness, k, rtol=1e-15, atol=1e-9)
    assert_allclose(mech.damping, np.diag([CTL, CTR, 0.0, 0.0]), rtol=0, atol=0)
    # erratum 1: the right wheel row carries its own tyre
    assert_allclose(mech.stiffness[1, 1], KSR + KTR, rtol=1e-15, atol=0)
    assert_allclose(mech.road_stiffness, [[KTL, 0], [0, KTR], [0, 0], [0, 0]], rtol=0, atol=0)
    assert_allclose(mech.road_damping, [[CTL, 0], [0, CTR], [0, 0], [0, 0]], rtol=0, atol=0)
    assert_allclose(mech.cylinder("left").kinematics, [1, 0, -1, BL], rtol=0, atol=0)
    assert_allclose(mech.cylinder("right").kinematics, [0, 1, -1, -BR], rtol=0, atol=0)


def test_traditional_half_car_by_hand():
    mech = traditional_half_car(CAR, spring_stiffness=80e3, damper=4400.0)
    m, c, k = paper_mck(ML, MR, MB, INERTIA, 80e3, 80e3, KTL, KTR, CTL, CTR, BL, BR,
                        csl=4400.0, csr=4400.0)
    assert_allclose(mech.mass, m, rtol=0, atol=0)
    assert_allclose(mech.stiffness, k, rtol=1e-15, atol=1e-9)
    assert_allclose(mech.damping, c, rtol=1e-15, atol=1e-12)


def _hand_state_space(m, c, k, kr, cr):
    """x = [y, ẏ]; inputs ξ and ξ̇ given separately, outputs the displacements."""
    mi = np.linalg.inv(m)
    a = np.block([[np.zeros((4, 4)), np.eye(4)], [-mi @ k, -mi @ c]])
    bx = np.vstack([np.zeros((4, 2)), mi @ kr])
    bv = np.vstack([np.zeros((4, 2)), mi @ cr])
    cc = np.hstack([np.eye(4), np.zeros((4, 4))])
    return a, bx, bv, cc


def _scipy_frf(a, b_disp, b_vel, c, w):
    """H(jω) = G_ξ(jω) + jω G_ξ̇(jω) from scipy.signal.ss2tf and freqs, input by input."""
    out = np.zeros((w.size, c.shape[0], b_disp.shape[1]), dtype=complex)
    for i in range(b_disp.shape[1]):
        with warnings.catch_warnings():
            # ss2tf leaves round-off in the vanishing leading numerator coefficients, which
            # normalize() trims with a warning; the trimmed polynomials are the exact ones
            warnings.simplefilter("ignore", sig.BadCoefficients)
            num_x, den = sig.ss2tf(a, b_disp[:, [i]], c, np.zeros((c.shape[0], 1)))
            num_v, den_v = sig.ss2tf(a, b_vel[:, [i]], c, np.zeros((c.shape[0], 1)))
            for j in range(c.shape[0]):
                _, hx = sig.freqs(num_x[j], den, w)
                _, hv = sig.freqs(num_v[j], den_v, w)
                out[:, j, i] = hx + 1j * w * hv
    return out


def _assert_frf_close(got, ref, rtol):
    # relative to the size of each column (one road input): entries of a column that pass
    # through zero (cross-coupling) are compared at the column's scale
    err = np.linalg.norm(got - ref, axis=1) / np.linalg.norm(ref, axis=1)
    assert_allclose(err, 0.0, rtol=0, atol=rtol)


def test_traditional_frf_equals_scipy_state_space():
    mech = traditional_half_car(CAR, spring_stiffness=80e3, damper=4400.0)
    m, c, k = paper_mck(ML, MR, MB, INERTIA, 80e3, 80e3, KTL, KTR, CTL, CTR, BL, BR,
                        csl=4400.0, csr=4400.0)
    kr = np.array([[KTL, 0], [0, KTR], [0, 0], [0, 0]])
    cr = np.array([[CTL, 0], [0, CTR], [0, 0], [0, 0]])
    a, bx, bv, cc = _hand_state_space(m, c, k, kr, cr)
    ref = _scipy_frf(a, bx, bv, cc, W)
    resp = frequency_response(CoupledSystem(mech, None), 1j * W)
    assert resp.displacement.shape == (W.size, 4, 2)
    _assert_frf_close(resp.displacement, ref, 1e-9)
    assert_allclose(resp.displacement, ref, rtol=1e-8, atol=0)
    # and the resolvent of the hand model directly
    res = np.array([cc @ np.linalg.solve(1j * x * np.eye(8) - a, bx + 1j * x * bv) for x in W])
    _assert_frf_close(resp.displacement, res, 1e-12)
    # velocities and accelerations are s and s² times the displacement
    assert_allclose(resp.dof("y_b", "acceleration"), -(W ** 2)[:, None] * resp.displacement[:, 2],
                    rtol=1e-14, atol=0)


def test_state_space_of_the_model_agrees():
    mech = traditional_half_car(CAR, spring_stiffness=80e3, damper=4400.0)
    ss = mech.state_space()
    assert ss.a.shape == (8, 8) and ss.b.shape == (8, 2)
    assert ss.c.shape == (8, 8) and ss.d.shape == (8, 2)
    resp = frequency_response(CoupledSystem(mech, None), 1j * W)
    h = np.array([ss.c @ np.linalg.solve(1j * x * np.eye(8) - ss.a, ss.b) + ss.d for x in W])
    _assert_frf_close(h[:, :4], resp.displacement, 1e-12)
    _assert_frf_close(h[:, 4:], 1j * W[:, None, None] * resp.displacement, 1e-12)
    # with scipy.signal: D ≠ 0 here (tyre damping feeds the road velocity through)
    ref = np.zeros((W.size, 8, 2), dtype=complex)
    for i in range(2):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sig.BadCoefficients)
            num, den = sig.ss2tf(ss.a, ss.b, ss.c, ss.d, input=i)
            for j in range(8):
                ref[:, j, i] = sig.freqs(num[j], den, W)[1]
    _assert_frf_close(ref[:, :4], resp.displacement, 1e-9)
    # the HIIRS car has a singular-free state space too (no passive damper)
    ss2 = half_car_model(CAR).state_space()
    m, c, k = paper_mck(ML, MR, MB, INERTIA, KSL, KSR, KTL, KTR, CTL, CTR, BL, BR)
    assert_allclose(ss2.a[4:, :4], -np.linalg.solve(m, k), rtol=1e-14, atol=1e-12)


def test_dynamic_stiffness_and_road_forcing():
    mech = half_car_model(CAR)
    s = np.array([1j, -2.0 + 3.0j])
    m, c, k = paper_mck(ML, MR, MB, INERTIA, KSL, KSR, KTL, KTR, CTL, CTR, BL, BR)
    b = mech.dynamic_stiffness(s)
    for n, x in enumerate(s):
        assert_allclose(b[n], x * x * m + x * c + k, rtol=1e-14, atol=1e-9)
    f = mech.road_forcing(s)
    assert_allclose(f[1], [[KTL + s[1] * CTL, 0], [0, KTR + s[1] * CTR], [0, 0], [0, 0]],
                    rtol=1e-15, atol=0)


def test_bad_mechanical_values():
    with pytest.raises(ConfigError, match="unsprung_mass"):
        WheelStation(0.0, 1.0, 0.0, 1.0, 0.0, 1.0)
    with pytest.raises(ConfigError, match="sprung_mass"):
        HalfCar(-1.0, 1.0, CAR.left, CAR.right)
    with pytest.raises(ModelError, match="mass"):
        MechanicalModel(("a",), [[-1.0]], [[0.0]], [[1.0]], [[0.0]], [[0.0]], ("r",), (), (), ((0.0, 0.0),))
    with pytest.raises(ModelError, match="stiffness"):
        MechanicalModel(("a",), [[1.0]], [[0.0]], [[np.nan]], [[0.0]], [[0.0]], ("r",), (), (), ((0.0, 0.0),))
