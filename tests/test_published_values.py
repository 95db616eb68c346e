"""Third tier: quantities the model computes against published numbers (tests/data)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from hiirs.analysis.comparison import undamped_body_frequencies
from hiirs.config import build_traditional, load_config
from hiirs.elements.pipeline import bessel_zero_points
from hiirs.road import RoadSpectrum

DATA = Path(__file__).parent / "data" / "published_values.csv"
with DATA.open(newline="") as fh:
    ROWS = {r["quantity"]: r for r in csv.DictReader(fh)}


def _computed(quantity: str) -> float:
    cfg = load_config()
    if quantity == "traditional_roll_one_mass_frequency":
        car, k = cfg.vehicle, cfg.traditional.spring_stiffness
        k_eq = k * car.left.tyre_stiffness / (k + car.left.tyre_stiffness)
        return float(np.sqrt(2 * car.left.half_track ** 2 * k_eq / car.roll_inertia) / (2 * np.pi))
    if quantity.startswith("traditional_"):
        f = undamped_body_frequencies(build_traditional(cfg).mechanics)
        return f["roll" if "roll" in quantity else "bounce"]
    if quantity.startswith("pipeline_singular_point_"):
        line = cfg.component("line")
        pts = bessel_zero_points(2, line.fluid.kinematic_viscosity, line.radius, -200.0)
        return float(sorted(pts, reverse=True)[int(quantity[-1]) - 1])
    if quantity.startswith("iso8608_class_"):
        spec = RoadSpectrum.iso8608(quantity[-1])
        return float(spec.spatial_psd(np.array([0.1]))[0])
    if quantity.startswith("paper_coefficient_class_"):
        return RoadSpectrum.iso8608(quantity[-1]).paper_coefficient
    raise KeyError(quantity)


@pytest.mark.parametrize("quantity", sorted(ROWS))
def test_published_value(quantity):
    row = ROWS[quantity]
    np.testing.assert_allclose(_computed(quantity), float(row["value"]), rtol=float(row["rtol"]), atol=0)
