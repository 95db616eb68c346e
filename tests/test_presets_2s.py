"""Every preset's fixed 2 s run against the results stored in ``tests/data/presets_2s.json``.

The harvested power, the RMS accelerations, the mean pressures and the energy balance's
relative residual to 1e-9 relative, with the same count of right-hand-side columns (the
same step sequence). ``full_car_physical`` is apart: started 1e-15 (relative) apart its
numpy path already parts from itself within 0.1 s (``tests/test_full_car_physical.py``),
so a change of rounding moves its step sequence, and its numbers move by the integration
error (6.4e-6 relative when the sparse factors began to keep their pivots' reciprocals,
2026-12-25): 1e-3 there, no count compared.
"""

from __future__ import annotations

import json

import pytest
from presets_2s import STORED, run

STORED_RESULTS = json.loads(STORED.read_text())
ROUNDING_SENSITIVE = {"full_car_physical": 1e-3}


@pytest.mark.parametrize("name", sorted(STORED_RESULTS))
def test_the_fixed_run_is_unchanged(name):
    stored, now = STORED_RESULTS[name], run(name)
    assert set(now) == set(stored)
    rtol = ROUNDING_SENSITIVE.get(name, 1e-9)
    if name not in ROUNDING_SENSITIVE:
        assert now["n_rhs"] == stored["n_rhs"]
    for key, value in stored.items():
        if key != "n_rhs":
            assert now[key] == pytest.approx(value, rel=rtol, abs=1e-12), key
