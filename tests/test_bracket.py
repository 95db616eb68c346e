"""numerics.bracket.multisect: sign changes narrowed many points a round, against scipy's brentq."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from hiirs.numerics.bracket import multisect


def _to_rounding(lo, hi):
    return ~((hi - lo) > 4.0 * np.finfo(float).eps * np.maximum(np.abs(lo), 1.0))


@pytest.mark.parametrize("points", [1, 7, 15, 16])
def test_roots_of_several_brackets_at_once_are_brentq_s(points):
    f = np.cos
    lo, hi = np.array([1.0, 4.0, 7.5]), np.array([2.0, 5.0, 8.0])
    a, b, exact = multisect(f, lo, hi, f(lo), points=points, rounds=200, narrow=_to_rounding)
    ref = [brentq(f, x, y, xtol=1e-15, rtol=4 * np.finfo(float).eps) for x, y in zip(lo, hi)]
    np.testing.assert_allclose(0.5 * (a + b), ref, rtol=1e-15, atol=0)
    assert np.all(a <= b) and not exact.any()
    assert np.array_equal(lo, [1.0, 4.0, 7.5]) and np.array_equal(hi, [2.0, 5.0, 8.0])   # not changed


def test_an_exact_zero_on_a_sample_is_the_sign_change():
    f = lambda x: np.asarray(x) - 0.25    # 0.25 is a sample of the first round (15 points: k/16)
    a, b, exact = multisect(f, np.array([0.0]), np.array([1.0]), np.array([-1.0]), points=15, rounds=64,
                            narrow=_to_rounding)
    assert exact[0] and a[0] == b[0] == 0.25


def test_a_non_finite_sample_ends_the_part_and_fixed_rounds_narrow_by_their_factor():
    # a pole at 0.5 (NaN there, sign change through it): the bracket closes in on it
    def f(x):
        x = np.asarray(x)
        out = np.full(x.shape, np.nan)
        out[x != 0.5] = 1.0 / (0.5 - x[x != 0.5])
        return out

    a, b, exact = multisect(f, np.array([0.0]), np.array([1.0]), np.array([1.0]), points=15, rounds=64,
                            narrow=_to_rounding)
    assert a[0] <= 0.5 <= b[0] and b[0] - a[0] <= 4 * np.finfo(float).eps and not exact[0]
    a, b, _ = multisect(np.sin, np.array([3.0]), np.array([3.5]), np.array([1.0]), points=16, rounds=2)
    assert a[0] <= np.pi <= b[0] and b[0] - a[0] == pytest.approx(0.5 / 17 ** 2, rel=1e-12, abs=0)
