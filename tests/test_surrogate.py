"""The statistical linearisation as a surrogate of the simulation ensemble (tests/data/physical_ensemble.json).

The leg laws ``stick-slip-remnant`` and ``relay-pulsation`` on the six roads of the
reference (``physical_hiirs``, ISO 8608 Class B and C at 36, 72 and 108 km/h; 16 seeds x
30 s of the nonlinear simulation each, tests/data/README.md): every compared quantity
within 5 % of the ensemble mean where docs/statistical-linearisation.md (Section 8) says it
is, and each documented miss where the tables put it (within one percentage point), so that
a change of the method shows here either way.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from hiirs.analysis.ensemble import student_ci95
from hiirs.config import build_model, load_config
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.speed import kmh_to_ms
from hiirs.statlin.fixedpoint import statistical_linearisation

REFERENCE = Path(__file__).parent / "data" / "physical_ensemble.json"
TOLERANCE = 0.05
#: each law's documented misses, relative difference to the ensemble mean
#: (docs/statistical-linearisation.md, Section 8)
MISSES = {
    "stick-slip-remnant": {
        ("B", 36.0): {"heave_acc_rms": -0.105, "roll_acc_rms": -0.079},
        ("B", 72.0): {"heave_acc_rms": -0.133},
        ("B", 108.0): {"heave_acc_rms": -0.152},
        ("C", 36.0): {"heave_acc_rms": -0.095, "roll_acc_rms": -0.072},
        ("C", 72.0): {"heave_acc_rms": -0.116},
        ("C", 108.0): {"heave_acc_rms": -0.130, "mean_pressure[motor_out]": -0.057},
    },
    "relay-pulsation": {
        ("B", 36.0): {},
        ("B", 72.0): {},
        ("B", 108.0): {},
        ("C", 36.0): {},
        ("C", 72.0): {},
        ("C", 108.0): {},
    },
}
ROADS = sorted(MISSES["stick-slip-remnant"])
#: how far a documented miss may move before the table is out of date
MISS_BAND = 0.01
COMPARED = ("harvested_power", "heave_acc_rms", "roll_acc_rms", "mean_pressure[motor_in]",
            "mean_pressure[motor_out]", "mean_pressure[left_upper]", "mean_pressure[left_lower]",
            "mean_pressure[right_upper]", "mean_pressure[right_lower]")


@pytest.fixture(scope="module")
def reference():
    return json.loads(REFERENCE.read_text("utf-8"))


@pytest.fixture(scope="module")
def model(reference):
    cfg = load_config(reference["configuration"], ())
    return cfg, build_model(cfg)


def test_reference_is_an_ensemble_of_at_least_eight_long_seeds(reference):
    """The stored means and intervals are those of the stored per-seed values."""
    assert reference["duration_s"] >= 30.0 and reference["method"] == "RadauIIA-numba"
    assert all({(r["road_class"], r["speed_kmh"]) for r in reference["roads"]} == set(m) for m in MISSES.values())
    for road in reference["roads"]:
        assert len(road["seeds"]) >= 8 and len(set(road["seeds"])) == len(road["seeds"])
        for key in COMPARED:
            stat = road["values"][key]
            mean, half, n = student_ci95(stat["samples"])
            assert n == len(road["seeds"]) == stat["n"]
            np.testing.assert_allclose([stat["mean"], stat["ci95"]], [mean, half], rtol=1e-12, atol=0)
            assert 0 < half < 0.01 * abs(mean)


def _surrogate(cfg, model, road_class: str, speed_kmh: float, law: str) -> dict[str, float]:
    r = statistical_linearisation(model, road_spectrum(cfg.road, road_class), coherence_model(cfg.road),
                                  kmh_to_ms(speed_kmh, "speed"), band=cfg.analysis.band, leg_law=law)
    out = {"harvested_power": r.harvested_power, "heave_acc_rms": r.heave_acc_rms, "roll_acc_rms": r.roll_acc_rms}
    out.update({f"mean_pressure[{n}]": float(p) for n, p in r.mean_pressure.items()})
    return out


@pytest.mark.parametrize("law", sorted(MISSES))
@pytest.mark.parametrize("road", ROADS, ids=lambda r: f"{r[0]}{r[1]:g}")
def test_surrogate_within_five_percent_of_the_ensemble_or_as_documented(reference, model, road, law):
    cfg, m = model
    ref = next(r for r in reference["roads"] if (r["road_class"], r["speed_kmh"]) == road)
    values = _surrogate(cfg, m, *road, law)
    for key in COMPARED:
        rel = values[key] / ref["values"][key]["mean"] - 1.0
        documented = MISSES[law][road].get(key)
        if documented is None:
            assert abs(rel) <= TOLERANCE, f"{law} {road} {key}: {100 * rel:+.1f} % against the ensemble mean"
        else:
            assert abs(rel) > TOLERANCE and abs(rel - documented) <= MISS_BAND, \
                f"{law} {road} {key}: {100 * rel:+.1f} %, documented {100 * documented:+.1f} %"
