"""Tests of hiirs.comfort.iso2631 against tabulated ISO 2631-1 weighting factors."""

import csv
import math
from pathlib import Path

import mpmath
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy import integrate

from hiirs.comfort.iso2631 import WEIGHTINGS, weighted_rms, weighting, weighting_magnitude
from hiirs.errors import ConfigError, ModelError

DATA = Path(__file__).parent / "data" / "iso2631_weights.csv"


def _table():
    """(name, frequency, value/1000, half unit of the last printed digit/1000) rows."""
    rows = []
    with DATA.open(newline="") as fh:
        for rec in csv.DictReader(fh):
            f = float(rec["frequency_hz"])
            for name in ("Wk", "Wd", "Wf", "Wc", "We", "Wj"):
                text = rec[name].strip()
                if not text:
                    continue
                decimals = len(text.split(".")[1]) if "." in text else 0
                rows.append((name, f, float(text) / 1000.0, 0.5 * 10.0**-decimals / 1000.0))
    return rows


TABLE = _table()


def test_table_has_all_weightings():
    names = {r[0] for r in TABLE}
    assert names == {"Wk", "Wd", "Wf", "Wc", "We", "Wj"}
    assert len(TABLE) >= 170


@pytest.mark.parametrize("name, f, value, half_unit", TABLE, ids=[f"{r[0]}@{r[1]}" for r in TABLE])
def test_against_tabulated_factors(name, f, value, half_unit):
    # The standard prints 3 significant figures at the nominal band centre;
    # allow half a unit of the last printed digit plus 0.2 % for the nominal
    # (rounded) centre frequency used in the table.
    assert_allclose(weighting_magnitude(f, name), value, rtol=2e-3, atol=half_unit)


def _mp_weighting(f, prm):
    """Independent mpmath evaluation of the Annex A product in p = j 2 pi f."""
    with mpmath.workdps(40):
        p = 2j * mpmath.pi * mpmath.mpf(f)
        w = lambda fi: 2 * mpmath.pi * mpmath.mpf(fi)  # noqa: E731
        h = 1 / (1 + mpmath.sqrt(2) * w(prm.f1) / p + (w(prm.f1) / p) ** 2)
        h *= 1 / (1 + mpmath.sqrt(2) * p / w(prm.f2) + (p / w(prm.f2)) ** 2)
        if math.isfinite(prm.f4):
            num = 1 + p / w(prm.f3) if math.isfinite(prm.f3) else 1
            h *= num / (1 + p / (prm.q4 * w(prm.f4)) + (p / w(prm.f4)) ** 2)
        if math.isfinite(prm.f5):
            h *= (1 + p / (prm.q5 * w(prm.f5)) + (p / w(prm.f5)) ** 2) / (1 + p / (prm.q6 * w(prm.f6)) + (p / w(prm.f6)) ** 2)
            h *= (w(prm.f5) / w(prm.f6)) ** 2
        return complex(h)


@pytest.mark.parametrize("name", sorted(WEIGHTINGS))
def test_against_mpmath_reference(name):
    f = np.geomspace(0.01, 1000.0, 41)
    got = weighting(f, name)
    assert got.dtype == np.complex128 and got.shape == (41,)
    ref = np.array([_mp_weighting(fi, WEIGHTINGS[name]) for fi in f])
    assert_allclose(got, ref, rtol=1e-12, atol=0.0)


def test_zero_frequency_and_shapes():
    f = np.array([[0.0, 1.0], [2.0, 4.0]])
    for name in WEIGHTINGS:
        w = weighting(f, name)
        assert w.shape == (2, 2)
        assert_allclose(w[0, 0], 0.0, rtol=0.0, atol=0.0)


def test_unknown_weighting_and_bad_frequency():
    with pytest.raises(ConfigError) as exc:
        weighting([1.0], "Wz")
    assert exc.value.key == "comfort.weighting"
    with pytest.raises(ConfigError):
        weighting([-1.0], "Wk")


def test_weighted_rms_white_noise_against_quad():
    f = np.linspace(0.0, 100.0, 20001)
    psd = np.full_like(f, 0.01)
    got = weighted_rms(f, psd, "Wk", (0.5, 80.0))
    ref, _ = integrate.quad(lambda x: 0.01 * float(weighting_magnitude(x, "Wk")) ** 2, 0.5, 80.0, epsabs=0.0, epsrel=1e-10, limit=200)
    assert_allclose(got, math.sqrt(ref), rtol=1e-6, atol=0.0)


@given(scale=st.floats(1e-6, 1e6))
def test_weighted_rms_scales_with_sqrt_of_psd(scale):
    f = np.geomspace(0.1, 100.0, 200)
    psd = 1.0 / (1.0 + f**2)
    two = np.column_stack((psd, scale * psd))
    got = weighted_rms(f, two, "We", (0.5, 80.0))
    assert got.shape == (2,)
    assert_allclose(got[1] / got[0], math.sqrt(scale), rtol=1e-12, atol=0.0)


def test_weighted_rms_bad_shapes():
    with pytest.raises(ModelError):
        weighted_rms(np.linspace(0.0, 1.0, 5), np.ones(4), "Wk", (0.1, 0.5))
