"""Angular frequencies and rpm in a field in Hz are converted as such (no silent 2 pi)."""

from __future__ import annotations

import pytest
from numpy.testing import assert_allclose

from hiirs.config import load_config
from hiirs.config.units import to_si


@pytest.mark.parametrize("text, hz", [("3000 rpm", 50.0), ("314.1592653589793 rad/s", 50.0),
                                       ("18000 deg/s", 50.0), ("50 Hz", 50.0), ("0.05 kHz", 50.0),
                                       ("50 1/s", 50.0), ("3 rev/s", 3.0)])
def test_frequency_field(text, hz):
    assert_allclose(to_si("analysis.band_high", text, "Hz"), hz, rtol=1e-12, atol=0)


def test_rpm_in_the_configuration():
    cfg = load_config(None, ['analysis.band_high="3000 rpm"'])
    assert_allclose(cfg.analysis.band_high, 50.0, rtol=1e-12, atol=0)


def test_displacement_per_revolution_unchanged():
    assert_allclose(to_si("d", "10 cm^3/rev", "m**3/revolution", per_revolution=True), 1e-5, rtol=1e-12, atol=0)
