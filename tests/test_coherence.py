"""Tests of hiirs.road.coherence (Eqs. 52-54)."""

import math

import mpmath
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from hiirs.errors import ConfigError, ModelError
from hiirs.road.coherence import FullyCoherent, Independent, IsotropicCoherence, input_psd_matrix
from hiirs.road.spectrum import RoadSpectrum


def mp_coherence(track: float, w: float, n: float) -> float:
    """Independent slow reference: (2/Gamma(w)) (x/2)^w K_w(x) in 40 digits."""
    if n == 0.0:
        return 1.0
    with mpmath.workdps(40):
        x = 2 * mpmath.pi * mpmath.mpf(track) * mpmath.mpf(n)
        return float(2 / mpmath.gamma(w) * (x / 2) ** w * mpmath.besselk(w, x))


def test_ratio_of_paper_eq54_to_eq53():
    # The coherence must equal S_X / S_D as printed in the paper (with J_w = K_w).
    c, L, u, w = 64e-8, 1.8, 20.0, 1.0
    n = np.geomspace(0.01, 10.0, 25)
    s_d = c * n ** (-2 * w) / u
    s_x = np.array([float(2 * c * (mpmath.pi * L / v) ** w / mpmath.gamma(w) * mpmath.besselk(w, 2 * mpmath.pi * L * v)) for v in n]) / u
    assert_allclose(IsotropicCoherence(L, w).coherence(n), s_x / s_d, rtol=1e-12, atol=0.0)


def test_w1_is_x_k1():
    n = np.geomspace(1e-4, 20.0, 50)
    x = 2 * np.pi * 1.8 * n
    from scipy.special import k1

    assert_allclose(IsotropicCoherence(1.8, 1.0).coherence(n), x * k1(x), rtol=1e-12, atol=1e-300)


@pytest.mark.parametrize("w", [0.1, 0.5, 0.999, 1.0, 1.001, 1.25, 2.0, 4.5, 10.0])
def test_against_mpmath_over_full_range(w):
    n = np.array([0.0, 1e-300, 1e-150, 1e-60, 1e-20, 1e-12, 1e-11, 1e-10, 1e-8, 1e-5, 1e-3, 0.05, 0.3, 1.0, 5.0, 30.0, 150.0])
    got = IsotropicCoherence(0.9, w).coherence(n)
    ref = np.array([mp_coherence(0.9, w, v) for v in n])
    assert_allclose(got, ref, rtol=1e-12, atol=1e-300)


@pytest.mark.parametrize("w", [0.3, 1.0, 1.25, 3.0])
def test_limits_and_stability(w):
    coh = IsotropicCoherence(1.8, w)
    n = np.array([0.0, 1e-30, 1e3, 1e6, 1e300, np.finfo(float).max])
    g = coh.coherence(n)
    assert np.all(np.isfinite(g))
    assert_allclose(g[:2], 1.0, rtol=0.0, atol=1e-15)
    assert_allclose(g[2:], 0.0, rtol=0.0, atol=1e-300)


@given(w=st.floats(0.05, 10.0), L=st.floats(0.1, 5.0), n=st.lists(st.floats(0.0, 1e4), min_size=1, max_size=20))
def test_property_bounded_and_monotone(w, L, n):
    n_arr = np.sort(np.asarray(n))
    g = IsotropicCoherence(L, w).coherence(n_arr)
    assert g.shape == n_arr.shape
    assert np.all(g >= 0.0) and np.all(g <= 1.0)
    # Non-increasing in n (x^w K_w(x) is decreasing); allow rounding.
    assert np.all(np.diff(g) <= 1e-13)


def test_shape_preserved_and_frozen():
    coh = IsotropicCoherence(1.8, 1.0)
    n = np.linspace(0.0, 2.0, 12).reshape(3, 4)
    assert coh.coherence(n).shape == (3, 4)
    assert_allclose(FullyCoherent().coherence(n), np.ones((3, 4)), rtol=0.0, atol=0.0)
    assert_allclose(Independent().coherence(n), np.zeros((3, 4)), rtol=0.0, atol=0.0)
    with pytest.raises(AttributeError):
        coh.track = 2.0  # type: ignore[misc]


@pytest.mark.parametrize(
    "track, w, key",
    [(0.0, 1.0, "road.track"), (-1.0, 1.0, "road.track"), (1.8, 0.0, "road.waviness"), (1.8, 11.0, "road.waviness"), (1.8, math.inf, "road.waviness")],
)
def test_bad_parameters(track, w, key):
    with pytest.raises(ConfigError) as exc:
        IsotropicCoherence(track, w)
    assert exc.value.key == key


def test_negative_or_nan_frequency_rejected():
    with pytest.raises(ConfigError):
        IsotropicCoherence(1.8, 1.0).coherence([-0.1])
    with pytest.raises(ConfigError):
        FullyCoherent().coherence([np.nan])


def test_input_psd_matrix_structure():
    sp = RoadSpectrum.iso8608("B")
    coh = IsotropicCoherence(1.8, 1.0)
    u = 20.0
    f = np.geomspace(0.5, 50.0, 40)
    s = input_psd_matrix(sp, coh, u, f)
    assert s.shape == (40, 2, 2) and s.dtype == np.complex128
    s_d = 64e-8 * u / f**2
    assert_allclose(s[:, 0, 0].real, s_d, rtol=1e-13, atol=0.0)
    assert_allclose(s[:, 1, 1].real, s_d, rtol=1e-13, atol=0.0)
    # Slow reference for the off-diagonal term, frequency by frequency.
    ref_x = np.array([mp_coherence(1.8, 1.0, fi / u) * 64e-8 * u / fi**2 for fi in f])
    assert_allclose(s[:, 0, 1].real, ref_x, rtol=1e-12, atol=0.0)
    assert_allclose(s[:, 1, 0], s[:, 0, 1], rtol=0.0, atol=0.0)
    assert_allclose(s.imag, 0.0, rtol=0.0, atol=0.0)
    # Positive semidefinite at every frequency.
    eig = np.linalg.eigvalsh(s)
    assert np.all(eig >= -1e-15 * np.max(eig, axis=1, keepdims=True))


def test_input_psd_matrix_limits():
    sp = RoadSpectrum.iso8608("C")
    f = np.array([1.0, 2.0])
    full = input_psd_matrix(sp, FullyCoherent(), 10.0, f)
    indep = input_psd_matrix(sp, Independent(), 10.0, f)
    assert_allclose(full[:, 0, 1], full[:, 0, 0], rtol=0.0, atol=0.0)
    assert_allclose(indep[:, 0, 1], 0.0, rtol=0.0, atol=0.0)


def test_input_psd_matrix_rejects_bad_shape_and_coherence():
    sp = RoadSpectrum.iso8608("B")
    with pytest.raises(ModelError):
        input_psd_matrix(sp, FullyCoherent(), 10.0, np.ones((2, 2)))

    class Bad:
        def coherence(self, n):
            return 2.0 * np.ones_like(np.asarray(n, dtype=float))

    with pytest.raises(ModelError):
        input_psd_matrix(sp, Bad(), 10.0, np.array([1.0, 2.0]))
