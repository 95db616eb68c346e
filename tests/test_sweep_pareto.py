"""Pareto masks against a brute-force definition."""

import numpy as np
from hypothesis import given, settings, strategies as st

from hiirs.sweep.pareto import pareto_mask


def brute(a, b):
    n = len(a)
    out = np.zeros(n, dtype=bool)
    for i in range(n):
        if not (np.isfinite(a[i]) and np.isfinite(b[i])):
            continue
        out[i] = not any(np.isfinite(a[j]) and np.isfinite(b[j]) and a[j] <= a[i] and b[j] <= b[i]
                         and (a[j] < a[i] or b[j] < b[i]) for j in range(n))
    return out


vals = st.sampled_from([0.0, 1.0, 2.0, 3.0, 2.5, np.nan])


@settings(max_examples=200, deadline=None)
@given(st.lists(st.tuples(vals, vals), min_size=0, max_size=25))
def test_matches_brute_force_with_ties_and_nan(points):
    a = np.array([p[0] for p in points], dtype=float)
    b = np.array([p[1] for p in points], dtype=float)
    assert np.array_equal(pareto_mask(a, b), brute(a, b))
    assert np.array_equal(pareto_mask(a, -b, maximise_b=True), brute(a, b))


def test_trade_off_front():
    rms = np.array([1.0, 2.0, 3.0, 2.5, 1.0])
    power = np.array([1.0, 5.0, 9.0, 4.0, 0.5])
    assert pareto_mask(rms, power, maximise_b=True).tolist() == [True, True, True, False, False]
