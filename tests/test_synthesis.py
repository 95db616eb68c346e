"""Tests of hiirs.road.synthesis (seeded spectral synthesis)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy import signal

from hiirs.errors import ConfigError, ModelError
from hiirs.road.coherence import FullyCoherent, Independent, IsotropicCoherence
from hiirs.road.spectrum import RoadSpectrum
from hiirs.road.synthesis import RoadProfile, synthesize_from_psd, synthesize_two_track

SPEC = RoadSpectrum.iso8608("C")
COH = IsotropicCoherence(1.8, 1.0)


@pytest.fixture(scope="module")
def long_profile():
    return synthesize_two_track(SPEC, COH, 8000.0, 0.1, seed=20240501, n_band=(0.01, 4.0))


def test_grid_and_readonly(long_profile):
    p = long_profile
    assert p.x.shape == p.left.shape == p.right.shape == (80000,)
    assert_allclose(p.x[:3], [0.0, 0.1, 0.2], rtol=1e-15, atol=0.0)
    for arr in (p.x, p.left, p.right):
        assert not arr.flags.writeable
        with pytest.raises(ValueError):
            arr[0] = 1.0
    with pytest.raises(AttributeError):
        p.left = p.right  # type: ignore[misc]


def test_parseval_left_track_exact_and_vs_band_integral(long_profile):
    p = long_profile
    dn = 1.0 / 8000.0
    n_k = np.arange(1, 40000) * dn
    n_k = n_k[(n_k >= 0.01) & (n_k <= 4.0)]
    riemann = np.sum(SPEC.spatial_psd(n_k)) * dn
    var_left = np.mean(p.left**2)
    assert_allclose(var_left, riemann, rtol=1e-10, atol=0.0)
    c = SPEC.paper_coefficient
    integral = c * (1.0 / 0.01 - 1.0 / 4.0)  # int c n^-2 dn over the band
    assert_allclose(var_left, integral, rtol=0.03, atol=0.0)
    # Right track: equal in expectation (random phases of the second factor).
    assert_allclose(np.mean(p.right**2), integral, rtol=0.10, atol=0.0)
    assert_allclose(np.mean(p.left), 0.0, rtol=0.0, atol=1e-12)


def test_realised_coherence_matches_model(long_profile):
    p = long_profile
    fr, msc = signal.coherence(p.left, p.right, fs=10.0, nperseg=1024)
    band = (fr > 0.03) & (fr < 1.0)
    expected = COH.coherence(fr[band]) ** 2  # MSC = gamma^2
    err = msc[band] - expected
    assert_allclose(np.sqrt(np.mean(err**2)), 0.0, rtol=0.0, atol=0.04)
    assert_allclose(msc[band], expected, rtol=0.0, atol=0.12)


def test_realised_psd_matches_spectrum(long_profile):
    p = long_profile
    fr, pxx = signal.welch(p.left, fs=10.0, nperseg=2048)  # one-sided, per cycle/m
    band = (fr > 0.05) & (fr < 2.0)
    ratio = pxx[band] / SPEC.spatial_psd(fr[band])
    assert_allclose(np.median(ratio), 1.0, rtol=0.1, atol=0.0)


def test_seed_reproducibility():
    kw = dict(n_band=(0.05, 2.0))
    a = synthesize_two_track(SPEC, COH, 200.0, 0.25, seed=7, **kw)
    b = synthesize_two_track(SPEC, COH, 200.0, 0.25, seed=7, **kw)
    c = synthesize_two_track(SPEC, COH, 200.0, 0.25, seed=8, **kw)
    assert_allclose(a.left, b.left, rtol=0.0, atol=0.0)
    assert_allclose(a.right, b.right, rtol=0.0, atol=0.0)
    assert np.max(np.abs(a.left - c.left)) > 1e-3 * np.std(a.left)


def test_coherence_limits():
    full = synthesize_two_track(SPEC, FullyCoherent(), 500.0, 0.5, seed=1, n_band=(0.02, 0.9))
    assert_allclose(full.right, full.left, rtol=0.0, atol=1e-15)
    ind = synthesize_two_track(SPEC, Independent(), 4000.0, 0.5, seed=1, n_band=(0.2, 0.9))
    rho = np.mean(ind.left * ind.right) / np.sqrt(np.mean(ind.left**2) * np.mean(ind.right**2))
    assert_allclose(rho, 0.0, rtol=0.0, atol=0.05)


def test_rms_scales_with_sqrt_coefficient():
    a = synthesize_two_track(RoadSpectrum.iso8608("B"), COH, 300.0, 0.5, seed=3, n_band=(0.02, 0.9))
    b = synthesize_two_track(RoadSpectrum.iso8608("C"), COH, 300.0, 0.5, seed=3, n_band=(0.02, 0.9))
    assert_allclose(b.left, 2.0 * a.left, rtol=1e-12, atol=1e-18)
    assert_allclose(b.right, 2.0 * a.right, rtol=1e-12, atol=1e-18)


def test_csv_roundtrip_and_atomic_write(tmp_path):
    p = synthesize_two_track(SPEC, COH, 50.0, 0.5, seed=11, n_band=(0.05, 0.9))
    target = tmp_path / "road.csv"
    target.write_text("old content\n")
    assert p.to_csv(target) == target
    assert [q.name for q in tmp_path.iterdir()] == ["road.csv"]  # no temporary left behind
    assert target.read_text().splitlines()[0] == "x [m],left [m],right [m]"  # no provenance outside a command
    back = RoadProfile.from_csv(target)
    assert_allclose(back.x, p.x, rtol=0.0, atol=0.0)
    assert_allclose(back.left, p.left, rtol=0.0, atol=0.0)
    assert_allclose(back.right, p.right, rtol=0.0, atol=0.0)


def test_bad_input_rejected():
    with pytest.raises(ConfigError) as exc:
        synthesize_two_track(SPEC, COH, 10.3, 0.25, seed=1, n_band=(0.1, 1.0))
    assert exc.value.key == "road.length"
    with pytest.raises(ConfigError) as exc:
        synthesize_two_track(SPEC, COH, 10.0, 0.25, seed=-1, n_band=(0.1, 1.0))
    assert exc.value.key == "seed"
    with pytest.raises(ConfigError) as exc:
        synthesize_two_track(SPEC, COH, 10.0, 0.25, seed=1, n_band=(1.0, 0.1))
    assert exc.value.key == "road.n_band"
    with pytest.raises(ConfigError) as exc:  # band above Nyquist (2 cycles/m)
        synthesize_two_track(SPEC, COH, 10.0, 0.25, seed=1, n_band=(2.5, 3.0))
    assert exc.value.key == "road.n_band"
    with pytest.raises(ModelError):
        RoadProfile(x=[0.0, 1.0], left=[0.0], right=[0.0, 1.0])


def test_from_psd_scalar_variance_exact():
    f = np.array([0.0, 2.0, 10.0, 20.0])
    psd = np.array([0.0, 1.0, 1.0, 0.5])
    t, z = synthesize_from_psd(f, psd, duration=20.0, dt=0.01, seed=5)
    assert t.shape == z.shape == (2000,)
    assert not z.flags.writeable and not t.flags.writeable
    fk = np.arange(1, 1000) / 20.0
    expected = np.sum(np.interp(fk, f, psd, right=0.0)) / 20.0
    assert_allclose(np.mean(z**2), expected, rtol=1e-10, atol=0.0)


@settings(max_examples=25)
@given(seed=st.integers(0, 2**32 - 1), level=st.floats(1e-6, 1e3))
def test_from_psd_variance_property(seed, level):
    f = np.array([1.0, 30.0])
    t, z = synthesize_from_psd(f, np.array([level, level]), duration=4.0, dt=0.01, seed=seed)
    fk = np.arange(1, 200) / 4.0
    n_in = np.count_nonzero((fk >= 1.0) & (fk <= 30.0))
    assert_allclose(np.mean(z**2), level * n_in / 4.0, rtol=1e-10, atol=0.0)


def test_from_psd_matrix_cross_spectrum_convention():
    # Complex cross-spectrum: the realisation must reproduce S_01 including
    # its phase, in the convention of scipy.signal.csd(z0, z1).
    f = np.array([0.5, 40.0])
    s01 = 0.6 * np.exp(0.8j)
    s = np.array([[[1.0, s01], [np.conj(s01), 2.0]]] * 2)
    t, z = synthesize_from_psd(f, s, duration=400.0, dt=0.01, seed=9)
    assert z.shape == (40000, 2)
    fr, pxy = signal.csd(z[:, 0], z[:, 1], fs=100.0, nperseg=1024)
    _, pxx = signal.welch(z[:, 0], fs=100.0, nperseg=1024)
    _, pyy = signal.welch(z[:, 1], fs=100.0, nperseg=1024)
    band = (fr > 2.0) & (fr < 35.0)
    assert_allclose(np.mean(pxy[band]), s01, rtol=0.05, atol=0.0)
    assert_allclose(np.mean(pxx[band]), 1.0, rtol=0.05, atol=0.0)
    assert_allclose(np.mean(pyy[band]), 2.0, rtol=0.05, atol=0.0)


def test_from_psd_singular_matrix_and_rejections():
    f = np.array([1.0, 10.0])
    ones = np.ones((2, 2, 2), dtype=complex)  # fully coherent, singular
    _, z = synthesize_from_psd(f, ones, duration=10.0, dt=0.05, seed=2)
    assert_allclose(z[:, 0], z[:, 1], rtol=0.0, atol=1e-12)
    not_psd = np.array([[[1.0, 2.0], [2.0, 1.0]]] * 2)
    with pytest.raises(ModelError):
        synthesize_from_psd(f, not_psd, duration=10.0, dt=0.05, seed=2)
    not_herm = np.array([[[1.0, 0.5j], [0.5j, 1.0]]] * 2)
    with pytest.raises(ModelError):
        synthesize_from_psd(f, not_herm, duration=10.0, dt=0.05, seed=2)
    with pytest.raises(ModelError):
        synthesize_from_psd(f, np.ones(3), duration=10.0, dt=0.05, seed=2)
    with pytest.raises(ConfigError):
        synthesize_from_psd(f, np.ones(2), duration=10.01, dt=0.05, seed=2)


def test_a_profile_file_that_is_not_one_is_refused_naming_it(tmp_path):
    """RoadProfile.from_csv read a FIFO forever and raised numpy's ValueError on a cell that is not a number."""
    import os

    os.mkfifo(tmp_path / "fifo.csv")
    (tmp_path / "words.csv").write_text("x,left,right\n0,0,0\nx,y,z\n", "utf-8")
    for name, words in (("fifo.csv", "a FIFO"), ("words.csv", "a road profile CSV of numbers"),
                        ("missing.csv", "a readable file")):
        with pytest.raises(ConfigError) as exc:
            RoadProfile.from_csv(tmp_path / name)
        assert exc.value.key == "path" and words in str(exc.value)
