"""The top-level API names an argument of the wrong type (an ArgumentError, a TypeError), instead of failing
inside on an attribute it lacks."""

from __future__ import annotations

import numpy as np
import pytest

import hiirs
from hiirs.errors import ArgumentError


@pytest.fixture(scope="module")
def objects():
    cfg = hiirs.load_config("physical_hiirs")
    return cfg, hiirs.build_model(cfg), hiirs.RoadInput(1e-3, np.zeros((100, 2)))


def test_each_entry_point_names_its_argument(objects):
    cfg, model, road = objects
    t = np.linspace(0.0, 0.05, 51)
    cases = [
        (lambda: hiirs.simulate(cfg, road, (0.0, 0.05), t), "model"),                 # was AttributeError
        (lambda: hiirs.simulate(model, np.zeros((100, 2)), (0.0, 0.05), t), "road"),
        (lambda: hiirs.simulate(model, road, 0.05, t), "t_span"),                      # was TypeError inside
        (lambda: hiirs.simulate(model, road, (0.0, 0.05), t, energy="yes"), "energy"),  # was taken as True
        (lambda: hiirs.build_model("physical_hiirs"), "cfg"),
        (lambda: hiirs.build_model(cfg, charge_pressure="1.77 MPa"), "charge_pressure"),
        (lambda: hiirs.frequency_response(cfg, np.array([1j])), "system"),
        (lambda: hiirs.modal_analysis(None), "system"),
        (lambda: hiirs.RoadInput("1 ms", np.zeros((10, 2))), "dt"),
        (lambda: hiirs.load_config(5), "path"),
        (lambda: hiirs.with_overrides(cfg, "vehicle.sprung_mass=1 kg"), "overrides"),  # was split into letters
        (lambda: hiirs.load_config("paper", "vehicle.sprung_mass=1 kg"), "overrides"),
    ]
    for call, name in cases:
        with pytest.raises(ArgumentError, match=rf"^{name}: got ") as exc:
            call()
        assert isinstance(exc.value, TypeError) and "\n" not in str(exc.value)


def test_numbers_of_numpy_types_are_numbers(objects):
    cfg, _, _ = objects
    model = hiirs.build_model(cfg, charge_pressure=np.float64(1.77e6))
    assert model.charge_pressure == 1.77e6
    assert hiirs.RoadInput(np.float32(1e-3), np.zeros((8, 2))).dt == np.float32(1e-3)
