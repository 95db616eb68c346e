"""Acceptance tests of the dissipative pipeline (paper Eqs. 19–20, erratum 3)."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import minimize_scalar
from scipy.signal import find_peaks

from hiirs.elements import Fluid, Pipeline
from hiirs.laws.viscous import viscous_factor
from reference.scalar_core import lossless_transfer, pipeline_transfer_mp

OIL = Fluid(870.0, 0.05, 1.4e9)
PAPER_LINE = Pipeline(1.0, 0.016, OIL, 0.002, 2e11)


def _line(viscosity: float, length: float = 1.0, wall_modulus: float = 2e11) -> Pipeline:
    return Pipeline(length, 0.016, Fluid(870.0, viscosity, 1.4e9), 0.002, wall_modulus)


@pytest.mark.parametrize("viscosity", [0.0, 1e-12])
def test_tends_to_lossless_line(viscosity):
    p = _line(viscosity)
    z0 = p.fluid.density * p.wave_speed / p.area
    omega = 2 * np.pi * np.geomspace(0.01, 1e4, 60)
    t = p.transfer(1j * omega)
    ref = np.array([lossless_transfer(w, p.length, p.wave_speed, z0) for w in omega])
    # entries compared relative to their own scale (Z0 ~ 1e7, 1/Z0 ~ 1e-7)
    scale = np.array([[1.0, z0], [1.0 / z0, 1.0]])
    # exact for ν = 0; for ν = 1e-12 Pa·s the boundary-layer term ~ sqrt(ν/ω)/r is below 1e-5
    tol = 1e-12 if viscosity == 0.0 else 1e-5
    assert_allclose(t / scale, ref / scale, rtol=0, atol=tol)


def test_lossless_limit_converges_with_viscosity():
    omega = 2 * np.pi * np.array([3.0, 30.0, 300.0])
    exact = _line(0.0).transfer(1j * omega)
    errs = []
    for mu in (1e-4, 1e-6, 1e-8):
        p = _line(mu)
        z0 = p.fluid.density * p.wave_speed / p.area
        scale = np.array([[1.0, z0], [1.0 / z0, 1.0]])
        errs.append(np.max(np.abs((p.transfer(1j * omega) - exact) / scale)))
    # the boundary-layer correction scales like sqrt(nu): a factor 10 per factor 100
    assert errs[0] > errs[1] > errs[2]
    assert_allclose(np.array(errs[:2]) / np.array(errs[1:]), [10.0, 10.0], rtol=0.05, atol=0)


def _blocked_end_peaks(p: Pipeline, n_peaks: int) -> np.ndarray:
    """Frequencies (Hz) of the input-admittance peaks of a line with a closed far end."""
    def mag(f):
        t = p.transfer(2j * np.pi * np.atleast_1d(f))
        return np.abs(t[:, 1, 0] / t[:, 1, 1])  # Q_out = 0: Y_in = -T21/T22

    f = np.linspace(1.0, (2 * n_peaks + 0.5) * p.wave_speed / (4 * p.length), 20_001)
    coarse, _ = find_peaks(mag(f))
    out = []
    for k in coarse[:n_peaks]:
        res = minimize_scalar(lambda x: -mag(x)[0], bracket=(f[k - 1], f[k], f[k + 1]),
                              method="brent", tol=1e-12)
        out.append(res.x)
    return np.array(out)


@pytest.mark.parametrize("viscosity, rtol", [(1e-8, 2e-5), (1e-6, 2e-4)])
def test_blocked_end_resonances(viscosity, rtol):
    p = _line(viscosity)
    n = np.arange(1, 5)
    expected = (2 * n - 1) * p.wave_speed / (4 * p.length)
    assert_allclose(_blocked_end_peaks(p, 4), expected, rtol=rtol, atol=0)


def test_blocked_end_resonances_approach_limit_as_viscosity_falls():
    expected = _line(0.0).wave_speed / 4.0
    errs = [abs(_blocked_end_peaks(_line(mu), 1)[0] / expected - 1) for mu in (1e-4, 1e-6, 1e-8)]
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 1e-5


def test_low_frequency_series_resistance_is_hagen_poiseuille():
    p = PAPER_LINE
    r = p.radius
    hp = 8 * OIL.dynamic_viscosity * p.length / (math.pi * r ** 4)
    assert_allclose(p.laminar_resistance, hp, rtol=1e-14, atol=0)
    s = 1j * np.array([1e-9, 1e-7, 1e-5])
    t = p.transfer(s)
    assert_allclose(-t[:, 0, 1].real, hp, rtol=1e-6, atol=0)
    assert_allclose(p.transfer(np.array([0.0]))[0], [[1.0, -hp], [0.0, 1.0]], rtol=1e-13, atol=1e-30)


def test_reciprocity_det_one():
    rng = np.random.default_rng(7)
    s = np.concatenate([2j * np.pi * np.geomspace(1e-3, 1e5, 200),
                        rng.uniform(-150, 150, 200) + 1j * rng.uniform(-2e4, 2e4, 200)])
    t = PAPER_LINE.transfer(s)
    det = np.linalg.det(t)
    # det = cosh² − sinh²; the two terms are of size |cosh Γ|², so relative to that
    size = np.abs(t[:, 0, 0]) ** 2 + np.abs(t[:, 0, 1] * t[:, 1, 0])
    assert_allclose((det - 1) / size, 0.0, rtol=0, atol=1e-13)


@pytest.mark.parametrize("viscosity", [0.05, 1e-3, 1e-12, 0.0])
def test_no_overflow_nan_or_warning(viscosity):
    p = _line(viscosity)
    jw = 1j * np.concatenate([[0.0], 2 * np.pi * np.geomspace(1e-6, 1e5, 3000)])
    re = np.linspace(-150.0, 150.0, 61)
    im = np.concatenate([-np.geomspace(2 * np.pi * 1e5, 1e-3, 120), [0.0],
                         np.geomspace(1e-3, 2 * np.pi * 1e5, 120)])
    grid = re[:, None] + 1j * im[None, :]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for s in (jw, grid):
            t = p.transfer(s)
            assert t.shape == s.shape + (2, 2)
            assert np.all(np.isfinite(t))


def _mp_points():
    rng = np.random.default_rng(2021)
    pts = list(2j * np.pi * np.geomspace(0.05, 2e4, 12))
    pts += list(rng.uniform(-150, 150, 10) + 1j * rng.uniform(-5e3, 5e3, 10))
    scale = OIL.kinematic_viscosity / PAPER_LINE.radius ** 2  # |x| = 4 at |s| = 16 scale
    pts += [16 * scale * (1 + e) * np.exp(1j * th) for th in (0.2, 1.5, 2.8) for e in (-1e-6, 1e-6)]
    pts += [-10.0 + 0j, 40.0 + 0j]
    return np.array(pts)


def test_vectorised_transfer_matches_mpmath_eq19():
    s = _mp_points()
    assert s.size >= 30
    t = PAPER_LINE.transfer(s)
    for k, sk in enumerate(s):
        ref = pipeline_transfer_mp(sk, PAPER_LINE)
        assert_allclose(t[k], ref, rtol=1e-10, atol=0, err_msg=f"s = {sk}")


@pytest.mark.parametrize("s", [2j * np.pi * 5.0, 30.0 - 200j, -20.0 + 1.0j])
def test_mpmath_reference_is_branch_independent(s):
    a = pipeline_transfer_mp(s, PAPER_LINE)
    b = pipeline_transfer_mp(s, PAPER_LINE, flip=True)
    assert_allclose(a, b, rtol=1e-30, atol=0)


def test_viscous_factor_continuous_across_series_switch():
    nu, r = OIL.kinematic_viscosity, PAPER_LINE.radius
    scale = nu / r ** 2
    theta = np.linspace(-np.pi + 1e-3, np.pi - 1e-3, 41)
    eps = 1e-12
    inside = viscous_factor(16 * scale * (1 - eps) * np.exp(1j * theta), r, nu)
    outside = viscous_factor(16 * scale * (1 + eps) * np.exp(1j * theta), r, nu)
    assert_allclose(inside, outside, rtol=1e-11, atol=0)
    # and both agree with the full matrix of the mpmath reference on the circle
    p = PAPER_LINE
    for th in theta[::8]:
        s = 16 * scale * np.exp(1j * th)
        for side in (1 - eps, 1 + eps):
            assert_allclose(p.transfer(np.array([s * side]))[0], pipeline_transfer_mp(s * side, p),
                            rtol=1e-10, atol=0)


def test_viscous_factor_on_the_real_axis_is_the_bessel_ratio():
    """Real ``s`` (the real-axis search of the modes) takes real Bessel functions: the same
    values as ``s I0(x)/I2(x)`` in mpmath, on both sides of 0, away from the poles (zeros of J2)."""
    import mpmath

    nu, r = OIL.kinematic_viscosity, PAPER_LINE.radius
    scale = nu / r ** 2
    s = scale * np.concatenate([-np.geomspace(16.0, 2500.0, 301), np.geomspace(16.0, 2500.0, 301)])
    poles = -scale * np.array([float(mpmath.besseljzero(2, k)) ** 2 for k in range(1, 20)])
    s = s[np.min(np.abs(s[:, None] / poles[None, :] - 1.0), axis=1) > 1e-2]
    got = viscous_factor(s.astype(complex), r, nu)
    ref = []
    with mpmath.workdps(40):
        for v in s:
            x = mpmath.sqrt(mpmath.mpf(v) / scale + 0j)
            ref.append(complex(mpmath.mpf(v) * mpmath.besseli(0, x) / mpmath.besseli(2, x)))
    assert np.all(got.imag == 0.0)
    assert_allclose(got, ref, rtol=1e-12, atol=0)


@pytest.mark.parametrize("lo, hi", [(4.0, 16.0), (16.0, 60.0)])
def test_viscous_factor_off_the_real_axis_is_the_bessel_ratio(lo, hi):
    """Complex ``s``: the continued fraction (``|x| <= 16``) and the scaled Bessel functions
    beyond both give ``s I0(x)/I2(x)`` of mpmath, close to the imaginary axis of ``x`` too."""
    import mpmath

    nu, r = OIL.kinematic_viscosity, PAPER_LINE.radius
    scale = nu / r ** 2
    rng = np.random.default_rng(3)
    radius = rng.uniform(lo, hi, 400)
    angle = np.concatenate([rng.uniform(-np.pi / 2, np.pi / 2, 300), np.pi / 2 - rng.uniform(1e-6, 1e-3, 100)])
    x = radius * np.exp(1j * angle)
    s = scale * x ** 2
    got = viscous_factor(s, r, nu)
    with mpmath.workdps(40):
        ref = np.array([complex(mpmath.mpc(v) * mpmath.besseli(0, complex(xv)) / mpmath.besseli(2, complex(xv)))
                        for v, xv in zip(s, x)])
        near_pole = np.array([float(abs(mpmath.besseli(2, complex(xv)) / mpmath.besseli(0, complex(xv))))
                              for xv in x]) < 1e-2
    assert_allclose(got[~near_pole], ref[~near_pole], rtol=1e-12, atol=0)


def test_viscous_factor_limits():
    nu, r = OIL.kinematic_viscosity, PAPER_LINE.radius
    assert_allclose(viscous_factor(np.array([0.0]), r, nu), [8 * nu / r ** 2], rtol=1e-14, atol=0)
    s = np.array([1j, 10 + 5j])
    assert_allclose(viscous_factor(s, r, 0.0), s, rtol=0, atol=0)


def test_rigid_wall_wave_speed_and_eq20():
    p = _line(0.05, wall_modulus=math.inf)
    assert_allclose(p.wave_speed, math.sqrt(1.4e9 / 870.0), rtol=1e-15, atol=0)
    a0 = math.sqrt(1.4e9 / 870.0)
    a = a0 / math.sqrt(1 + 2 * 0.008 * a0 ** 2 * 870.0 / (0.002 * 2e11))
    assert_allclose(PAPER_LINE.wave_speed, a, rtol=1e-14, atol=0)


def test_shapes_broadcast():
    s = (1j * np.arange(1, 7.0)).reshape(2, 3)
    t = PAPER_LINE.transfer(s)
    assert t.shape == (2, 3, 2, 2)
    assert_allclose(t[1, 2], PAPER_LINE.transfer(6j), rtol=1e-15, atol=0)


def test_array_parameters_broadcast_as_a_design_axis():
    """Radius and viscosity given as arrays equal one evaluation per design (incl. lossless)."""
    from hiirs.elements import Fluid, Pipeline

    s = 2j * np.pi * np.geomspace(0.01, 1e5, 40)[:, None] - 3.0
    diam = np.array([0.012, 0.016, 0.02, 0.016])
    mu = np.array([0.02, 0.05, 0.1, 0.0])
    batch = Pipeline(0.7, diam, Fluid(870.0, mu, 1.4e9), 0.002, 2e11).transfer(s)
    assert batch.shape == (40, 4, 2, 2)
    for k in range(4):
        one = Pipeline(0.7, float(diam[k]), Fluid(870.0, float(mu[k]), 1.4e9), 0.002, 2e11).transfer(s[:, 0])
        np.testing.assert_allclose(batch[:, k], one, rtol=1e-14, atol=0)


def test_the_remembered_factor_is_the_computed_one_and_a_copy_of_its_own(monkeypatch):
    """viscous_factor remembers grids of at least MEMO_MIN_POINTS points: the value is the one
    computed without the memo, each call gets its own writable copy, and the memo keeps no
    more than MEMO_BYTES (least recently used forgotten)."""
    import hiirs.laws.viscous as viscous

    s = 1j * np.geomspace(1.0, 1e4, 500) - 3.0
    plain = viscous._factor(viscous.as_s(s), np.float64(0.005), np.float64(4e-5))
    first = viscous_factor(s, 0.005, 4e-5)
    again = viscous_factor(s, 0.005, 4e-5)
    assert np.array_equal(first, plain) and np.array_equal(again, plain)
    first[:] = 0.0
    assert np.array_equal(viscous_factor(s, 0.005, 4e-5), plain)
    assert not np.array_equal(viscous_factor(s, 0.006, 4e-5), plain)  # the radius is in the key
    monkeypatch.setattr(viscous, "MEMO_BYTES", 3 * plain.nbytes)
    for k in range(6):
        viscous_factor(s + k, 0.005, 4e-5)
    assert viscous._memo_size[0] <= 3 * plain.nbytes
    assert viscous._memo_size[0] == sum(v.nbytes for v in viscous._memo.values())
