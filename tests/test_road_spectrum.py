"""Tests of hiirs.road.spectrum (ISO 8608 classes, Eqs. 48-51)."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy import integrate

from hiirs.errors import ConfigError
from hiirs.road.spectrum import RoadSpectrum


@pytest.mark.parametrize("k, letter", list(enumerate("ABCDEFGH")))
def test_iso8608_class_coefficients(k, letter):
    sp = RoadSpectrum.iso8608(letter)
    assert_allclose(sp.coefficient, 16e-6 * 4**k, rtol=1e-15, atol=0.0)
    assert_allclose(sp.reference_spatial_frequency, 0.1, rtol=0.0, atol=0.0)
    assert_allclose(sp.waviness, 1.0, rtol=0.0, atol=0.0)


def test_paper_coefficients_of_classes_b_and_c():
    # NOTES.md: c = G_d(n0) n0^2 = 64e-8 (B), 256e-8 (C); Table 4 brackets them.
    assert_allclose(RoadSpectrum.iso8608("A").paper_coefficient, 16e-8, rtol=1e-14, atol=0.0)
    assert_allclose(RoadSpectrum.iso8608("B").paper_coefficient, 64e-8, rtol=1e-14, atol=0.0)
    assert_allclose(RoadSpectrum.iso8608("C").paper_coefficient, 256e-8, rtol=1e-14, atol=0.0)


@pytest.mark.parametrize("bad", ["I", "a", "", "AB", None, 3])
def test_unknown_class_rejected(bad):
    with pytest.raises(ConfigError) as exc:
        RoadSpectrum.iso8608(bad)
    assert exc.value.key == "road.class"
    assert exc.value.expected == "one of A..H"


@pytest.mark.parametrize(
    "kwargs, key",
    [
        (dict(coefficient=0.0, waviness=1.0, reference_spatial_frequency=0.1), "road.coefficient"),
        (dict(coefficient=-1e-6, waviness=1.0, reference_spatial_frequency=0.1), "road.coefficient"),
        (dict(coefficient=math.inf, waviness=1.0, reference_spatial_frequency=0.1), "road.coefficient"),
        (dict(coefficient=1e-6, waviness=0.0, reference_spatial_frequency=0.1), "road.waviness"),
        (dict(coefficient=1e-6, waviness=math.nan, reference_spatial_frequency=0.1), "road.waviness"),
        (dict(coefficient=1e-6, waviness=1.0, reference_spatial_frequency=0.0), "road.reference_spatial_frequency"),
        (dict(coefficient="1e-6", waviness=1.0, reference_spatial_frequency=0.1), "road.coefficient"),
    ],
)
def test_bad_fields_rejected(kwargs, key):
    with pytest.raises(ConfigError) as exc:
        RoadSpectrum(**kwargs)
    assert exc.value.key == key


def test_bad_frequencies_and_speed_rejected():
    sp = RoadSpectrum.iso8608("B")
    with pytest.raises(ConfigError) as exc:
        sp.spatial_psd([0.0, 0.1])
    assert exc.value.key == "n"
    with pytest.raises(ConfigError) as exc:
        sp.temporal_psd([1.0, -2.0], 10.0)
    assert exc.value.key == "f"
    with pytest.raises(ConfigError) as exc:
        sp.temporal_psd([1.0], 0.0)
    assert exc.value.key == "speed"


def test_frozen():
    sp = RoadSpectrum.iso8608("B")
    with pytest.raises(AttributeError):
        sp.coefficient = 1.0  # type: ignore[misc]


def test_w1_matches_paper_eq51():
    # Eq. (51): S(f) = c u / f^2 for w = 1.
    sp = RoadSpectrum.iso8608("B")
    f = np.geomspace(0.5, 50.0, 37)
    for u in (10.0, 20.0, 30.0):
        assert_allclose(sp.temporal_psd(f, u), 64e-8 * u / f**2, rtol=1e-13, atol=0.0)


def test_from_paper_coefficient_roundtrip():
    sp = RoadSpectrum.from_paper_coefficient(64e-8, 1.25, 0.1)
    assert_allclose(sp.paper_coefficient, 64e-8, rtol=1e-14, atol=0.0)
    n = np.geomspace(0.01, 10.0, 11)
    assert_allclose(sp.spatial_psd(n), 64e-8 * n ** (-2.5), rtol=1e-13, atol=0.0)


def test_vectorised_shapes_and_scalar_loop_reference():
    sp = RoadSpectrum(coefficient=3e-5, waviness=1.1, reference_spatial_frequency=0.2)
    n = np.geomspace(0.01, 10.0, 24).reshape(4, 6)
    got = sp.spatial_psd(n)
    assert got.shape == (4, 6)
    ref = np.array([[3e-5 * (v / 0.2) ** (-2.2) for v in row] for row in n.tolist()])
    assert_allclose(got, ref, rtol=1e-13, atol=0.0)
    f = n * 15.0
    ref_t = np.array([[3e-5 * ((v / 15.0) / 0.2) ** (-2.2) / 15.0 for v in row] for row in f.tolist()])
    assert_allclose(sp.temporal_psd(f, 15.0), ref_t, rtol=1e-13, atol=0.0)


@given(
    w=st.floats(0.6, 2.0),
    u=st.floats(1.0, 60.0),
    n1=st.floats(0.01, 1.0),
    ratio=st.floats(1.5, 100.0),
)
def test_spatial_to_temporal_preserves_variance_over_bands(w, u, n1, ratio):
    sp = RoadSpectrum(coefficient=64e-6, waviness=w, reference_spatial_frequency=0.1)
    n2 = n1 * ratio
    var_n, _ = integrate.quad(lambda n: float(sp.spatial_psd(n)), n1, n2, epsabs=0.0, epsrel=1e-11, limit=200)
    var_f, _ = integrate.quad(lambda f: float(sp.temporal_psd(f, u)), u * n1, u * n2, epsabs=0.0, epsrel=1e-11, limit=200)
    assert_allclose(var_f, var_n, rtol=1e-8, atol=0.0)
    # Analytic band variance of c n^(-2w).
    c = sp.paper_coefficient
    if abs(2 * w - 1) > 1e-6:
        exact = c * (n1 ** (1 - 2 * w) - n2 ** (1 - 2 * w)) / (2 * w - 1)
        assert_allclose(var_n, exact, rtol=1e-8, atol=0.0)
