"""Tests of hiirs.spectra (Eq. 55, band RMS, peak frequency)."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from hiirs.errors import ConfigError, ModelError
from hiirs.road.coherence import FullyCoherent, Independent, IsotropicCoherence, input_psd_matrix
from hiirs.road.spectrum import RoadSpectrum
from hiirs.numerics.grid import FrequencyGrid
from hiirs.spectra import band_integral, band_rms, peak_frequency, response_psd


def _random_hs(rng, nf, nout, nin=2):
    h = rng.normal(size=(nf, nout, nin)) + 1j * rng.normal(size=(nf, nout, nin))
    a = rng.normal(size=(nf, nin, nin)) + 1j * rng.normal(size=(nf, nin, nin))
    s = a @ np.conj(np.swapaxes(a, 1, 2))  # Hermitian PSD
    return h, s


def test_response_psd_against_scalar_loop():
    rng = np.random.default_rng(0)
    h, s = _random_hs(rng, 30, 4)
    got = response_psd(h, s)
    assert got.shape == (30, 4) and got.dtype == np.float64
    ref = np.empty((30, 4))
    for i in range(30):
        for o in range(4):
            row = h[i, o, :]
            ref[i, o] = (np.conj(row) @ s[i] @ row).real
    assert_allclose(got, ref, rtol=1e-12, atol=0.0)


def test_response_psd_independent_and_coherent_limits():
    sp = RoadSpectrum.iso8608("B")
    f = np.geomspace(0.5, 50.0, 20)
    rng = np.random.default_rng(1)
    h = rng.normal(size=(20, 3, 2)) + 1j * rng.normal(size=(20, 3, 2))
    s_d = sp.temporal_psd(f, 20.0)
    indep = response_psd(h, input_psd_matrix(sp, Independent(), 20.0, f))
    assert_allclose(indep, (np.abs(h[:, :, 0]) ** 2 + np.abs(h[:, :, 1]) ** 2) * s_d[:, None], rtol=1e-12, atol=0.0)
    full = response_psd(h, input_psd_matrix(sp, FullyCoherent(), 20.0, f))
    assert_allclose(full, np.abs(h[:, :, 0] + h[:, :, 1]) ** 2 * s_d[:, None], rtol=1e-12, atol=0.0)


def test_response_psd_antisymmetric_cancellation_is_zero_not_negative():
    # Roll-like output H = [1, -1] on identical tracks: exactly zero PSD.
    f = np.geomspace(0.5, 50.0, 10)
    s = input_psd_matrix(RoadSpectrum.iso8608("C"), FullyCoherent(), 15.0, f)
    h = np.zeros((10, 1, 2), dtype=complex)
    h[:, 0, 0] = 1.0 / 3.0
    h[:, 0, 1] = -1.0 / 3.0
    out = response_psd(h, s)
    assert np.all(out >= 0.0)
    assert_allclose(out, 0.0, rtol=0.0, atol=1e-25)


def test_response_psd_rejects_bad_input():
    rng = np.random.default_rng(2)
    h, s = _random_hs(rng, 5, 2)
    with pytest.raises(ModelError):
        response_psd(h[:4], s)
    with pytest.raises(ModelError):
        response_psd(h[:, :, :1], s)
    with pytest.raises(ModelError):
        response_psd(h[0], s)
    bad = s.copy()
    bad[:, 0, 1] += 1.0j * np.abs(bad[:, 0, 0])  # not Hermitian
    with pytest.raises(ModelError):
        response_psd(h, bad)
    neg = -s  # negative definite
    with pytest.raises(ModelError):
        response_psd(h, neg)


def test_band_rms_white_noise_exact_and_edge_interpolation():
    f = np.linspace(0.0, 100.0, 101)
    psd = np.full(101, 4.0)
    # Band edges off the grid: integral restricted exactly to the band.
    assert_allclose(band_rms(f, psd, (0.5, 80.25)), np.sqrt(4.0 * 79.75), rtol=1e-14, atol=0.0)
    two = np.column_stack((psd, 9.0 * psd))
    got = band_rms(f, two, (10.0, 20.0))
    assert got.shape == (2,)
    assert_allclose(got, [np.sqrt(40.0), np.sqrt(360.0)], rtol=1e-14, atol=0.0)
    assert band_rms(f, psd, (10.0, 20.0)).shape == ()


def test_band_rms_linear_psd_is_exact():
    # Trapezoid + linear interpolation integrates a linear PSD exactly.
    f = np.sort(np.random.default_rng(3).uniform(0.0, 10.0, 57))
    psd = 2.0 + 3.0 * f
    lo, hi = 1.234, 8.765
    exact = 2.0 * (hi - lo) + 1.5 * (hi**2 - lo**2)
    assert_allclose(band_rms(f, psd, (lo, hi)) ** 2, exact, rtol=1e-12, atol=0.0)


def _slow_band_rms(f, psd, lo, hi):
    """Scalar-loop reference: trapezoid over [lo, hi] with interpolated edges."""
    pts = [(lo, float(np.interp(lo, f, psd)))]
    pts += [(fi, pi) for fi, pi in zip(f, psd) if lo < fi < hi]
    pts.append((hi, float(np.interp(hi, f, psd))))
    total = 0.0
    for (x0, y0), (x1, y1) in zip(pts[:-1], pts[1:]):
        total += 0.5 * (y0 + y1) * (x1 - x0)
    return total**0.5


@given(
    lo=st.floats(0.5, 20.0),
    width=st.floats(0.01, 29.0),
    seed=st.integers(0, 2**31),
)
def test_band_rms_matches_slow_reference(lo, width, seed):
    rng = np.random.default_rng(seed)
    f = np.sort(rng.uniform(0.0, 50.0, 40))
    f = np.concatenate(([0.0], f, [50.0]))
    f = np.unique(f)
    psd = rng.uniform(0.0, 5.0, f.size)
    hi = min(lo + width, 50.0)
    assert_allclose(band_rms(f, psd, (lo, hi)), _slow_band_rms(f, psd, lo, hi), rtol=1e-12, atol=1e-300)


def test_rms_scales_exactly_with_sqrt_c():
    f = np.geomspace(0.5, 50.0, 400)
    rng = np.random.default_rng(4)
    h = rng.normal(size=(400, 2, 2)) + 1j * rng.normal(size=(400, 2, 2))
    coh = IsotropicCoherence(1.8, 1.0)
    rms_b = band_rms(f, response_psd(h, input_psd_matrix(RoadSpectrum.iso8608("B"), coh, 20.0, f)), (0.5, 50.0))
    rms_c = band_rms(f, response_psd(h, input_psd_matrix(RoadSpectrum.iso8608("C"), coh, 20.0, f)), (0.5, 50.0))
    # Class C / class B: c ratio 4, RMS ratio exactly 2 (NOTES.md erratum 7).
    assert_allclose(rms_c / rms_b, 2.0, rtol=1e-13, atol=0.0)


def test_band_rms_rejects_bad_input():
    f = np.linspace(0.0, 10.0, 11)
    with pytest.raises(ModelError):
        band_rms(f, np.ones(10), (1.0, 2.0))
    with pytest.raises(ConfigError, match="band"):  # a bad band is a ConfigError everywhere
        band_rms(f, np.ones(11), (2.0, 1.0))
    with pytest.raises(ConfigError, match="band"):  # a band outside the grid
        band_rms(f, np.ones(11), (1.0, 11.0))
    with pytest.raises(ConfigError, match="f"):  # a grid is checked by FrequencyGrid
        band_rms(f[::-1], np.ones(11), (1.0, 2.0))
    with pytest.raises(ModelError):
        band_rms(f, -np.ones(11), (1.0, 2.0))


def test_peak_frequency_exact_for_lognormal_peak():
    f = np.geomspace(0.5, 50.0, 61)
    f0 = 3.3
    psd = np.exp(-2.0 * np.log(f / f0) ** 2)
    assert_allclose(peak_frequency(f, psd, (0.5, 50.0)), f0, rtol=1e-12, atol=0.0)
    two = np.column_stack((psd, np.exp(-0.7 * np.log(f / 11.7) ** 2)))
    got = peak_frequency(f, two, (0.5, 50.0))
    assert got.shape == (2,)
    assert_allclose(got, [3.3, 11.7], rtol=1e-12, atol=0.0)


def test_peak_frequency_resonance_and_band_edges():
    f = np.geomspace(0.5, 50.0, 300)
    fn, zeta = 1.3, 0.2
    r = f / fn
    psd = 1.0 / ((1 - r**2) ** 2 + (2 * zeta * r) ** 2)
    f_peak = fn * np.sqrt(1 - 2 * zeta**2)  # exact maximum of |H|^2
    grid_step = f[1] / f[0] - 1.0
    assert_allclose(peak_frequency(f, psd, (0.5, 50.0)), f_peak, rtol=0.05 * grid_step, atol=0.0)
    # Restricted band that excludes the peak: maximum at the lower band edge point.
    band = (2.0, 10.0)
    inside = f[(f >= 2.0) & (f <= 10.0)]
    assert_allclose(peak_frequency(f, psd, band), inside[0], rtol=0.0, atol=0.0)


def test_peak_frequency_rejects_bad_input():
    f = np.linspace(0.0, 10.0, 11)
    with pytest.raises(ConfigError, match="band"):
        peak_frequency(f, np.ones(11), (0.0, 2.0))  # a band needs f_lo > 0
    assert_allclose(peak_frequency(f, np.exp(-(np.log(np.maximum(f, 1e-3) / 4.0) ** 2)), (1.0, 9.0)), 4.0, rtol=1e-12, atol=0.0)
    g = np.array([1.0, 2.0, 3.0])
    with pytest.raises(ModelError):
        peak_frequency(g, np.ones(3), (1.2, 1.8))  # no grid point in band


@given(lo=st.floats(0.5, 20.0), width=st.floats(0.01, 29.0), seed=st.integers(0, 2**31))
def test_band_integral_is_numpys_trapezoid_on_the_band_samples(lo, width, seed):
    """The cached band rule of the grid gives numpy.trapezoid's value on the samples inside the
    band plus the interpolated edges (numpy.interp), for arrays and grids and several columns."""
    rng = np.random.default_rng(seed)
    f = np.unique(np.concatenate(([0.0], rng.uniform(0.0, 50.0, 40), [50.0])))
    dens = rng.normal(size=(f.size, 3))
    hi = min(lo + width, 50.0)
    inner = (f > lo) & (f < hi)
    edges = np.array([np.interp(lo, f, c) for c in dens.T]), np.array([np.interp(hi, f, c) for c in dens.T])
    fb = np.concatenate(([lo], f[inner], [hi]))
    pb = np.concatenate((edges[0][None], dens[inner], edges[1][None]))
    grid = FrequencyGrid.from_hz(f)
    for given_f in (f, grid, grid):  # the second use of the grid takes its remembered rule
        assert_allclose(band_integral(given_f, dens, (lo, hi)), np.trapezoid(pb, fb, axis=0), rtol=1e-14,
                        atol=1e-14 * np.trapezoid(np.abs(pb), fb, axis=0).max())
