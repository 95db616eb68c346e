"""Random road response: ISO 8608 input, coherence limits, exact scalings, scalar reference."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from hiirs import defaults
from hiirs.numerics.grid import FrequencyGrid, union_band
from hiirs.analysis.random_response import (RoadTransfer, kmh_to_ms, road_response, road_response_loop, road_transfer)
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.config import build_system, build_traditional, load_config
from hiirs.errors import ConfigError, ModelError
from hiirs.road import FullyCoherent, Independent, IsotropicCoherence, RoadSpectrum

BAND = (0.5, 50.0)


@pytest.fixture(scope="module")
def cfg():
    return load_config()


@pytest.fixture(scope="module")
def grid():
    return FrequencyGrid.from_band(union_band(BAND, defaults.get("road.peak_band")), 1500).f


@pytest.fixture(scope="module")
def transfers(cfg, grid):
    return {"hiirs": road_transfer(build_system(cfg), grid),
            "traditional": road_transfer(build_traditional(cfg), grid)}


def test_iso8608_class_values():
    for cls, gd in (("A", 16e-6), ("B", 64e-6), ("C", 256e-6)):
        sp = RoadSpectrum.iso8608(cls)
        np.testing.assert_allclose(sp.coefficient, gd, rtol=1e-15, atol=0)
        np.testing.assert_allclose(sp.paper_coefficient, gd * 0.01, rtol=1e-14, atol=0)
        f = np.array([0.5, 1.0, 10.0])
        u = 20.0
        np.testing.assert_allclose(sp.temporal_psd(f, u), gd * 0.01 * u / f**2, rtol=1e-14, atol=0)


def test_coherence_limits():
    coh = IsotropicCoherence(track=1.8, waviness=1.0)
    np.testing.assert_allclose(coh.coherence(np.array([0.0, 1e-13])), 1.0, rtol=0, atol=1e-15)
    np.testing.assert_allclose(coh.coherence(np.array([50.0])), 0.0, rtol=0, atol=1e-200)
    g = coh.coherence(np.geomspace(1e-3, 10, 200))
    assert np.all(np.diff(g) <= 1e-15)


def test_coherence_limits_in_response(cfg, transfers):
    """Symmetric car: roll PSD = 2 S_D |H_l|^2 (1 - gamma); bounce 2 S_D |H_l|^2 (1 + gamma)."""
    tr = transfers["traditional"]
    sp = RoadSpectrum.iso8608("B")
    u = 20.0
    coh = IsotropicCoherence(1.8, 1.0)
    r_coh = road_response(tr, sp, FullyCoherent(), u, band=BAND)
    r_ind = road_response(tr, sp, Independent(), u, band=BAND)
    r_iso = road_response(tr, sp, coh, u, band=BAND)
    scale = r_ind.roll_acc_rms
    np.testing.assert_allclose(r_coh.roll_acc_rms, 0.0, rtol=0, atol=1e-7 * scale)
    assert r_coh.roll_acc_rms < r_iso.roll_acc_rms < r_ind.roll_acc_rms
    assert r_ind.heave_acc_rms < r_iso.heave_acc_rms < r_coh.heave_acc_rms
    f = tr.f
    sd = sp.temporal_psd(f, u)
    g = coh.coherence(f / u)
    hl = tr.h[:, tr.index("roll_acc"), 0]
    np.testing.assert_allclose(r_iso.psd["roll_acc"], 2 * sd * np.abs(hl) ** 2 * (1 - g), rtol=1e-9, atol=0)
    np.testing.assert_allclose(r_ind.psd["roll_acc"], 2 * sd * np.abs(hl) ** 2, rtol=1e-9, atol=0)


@pytest.mark.parametrize("susp", ["hiirs", "traditional"])
@pytest.mark.parametrize("speed_kmh", [36.0, 72.0, 108.0])
def test_class_c_over_b_is_exactly_two(transfers, susp, speed_kmh):
    tr = transfers[susp]
    coh = IsotropicCoherence(1.8, 1.0)
    u = kmh_to_ms(speed_kmh)
    rb = road_response(tr, RoadSpectrum.iso8608("B"), coh, u, band=BAND)
    rc = road_response(tr, RoadSpectrum.iso8608("C"), coh, u, band=BAND)
    for name in rb.rms:
        np.testing.assert_allclose(rc.rms[name] / rb.rms[name], 2.0, rtol=1e-12, atol=0)
    np.testing.assert_allclose(rc.heave_acc_rms_wk / rb.heave_acc_rms_wk, 2.0, rtol=1e-12, atol=0)
    np.testing.assert_allclose(rc.roll_acc_rms_we / rb.roll_acc_rms_we, 2.0, rtol=1e-12, atol=0)
    np.testing.assert_allclose(rc.heave_acc_peak_hz, rb.heave_acc_peak_hz, rtol=1e-12, atol=0)
    np.testing.assert_allclose(rc.roll_acc_peak_hz, rb.roll_acc_peak_hz, rtol=1e-12, atol=0)


def test_coherent_rms_scales_with_sqrt_speed(transfers):
    """With speed-independent coherence S = c u / f^2, so every RMS is proportional to sqrt(u)."""
    tr = transfers["hiirs"]
    sp = RoadSpectrum.iso8608("B")
    r1 = road_response(tr, sp, FullyCoherent(), 10.0, band=BAND)
    r3 = road_response(tr, sp, FullyCoherent(), 30.0, band=BAND)
    np.testing.assert_allclose(r3.heave_acc_rms / r1.heave_acc_rms, np.sqrt(3.0), rtol=1e-12, atol=0)
    np.testing.assert_allclose(r3.heave_acc_peak_hz, r1.heave_acc_peak_hz, rtol=1e-12, atol=0)


def test_matches_scalar_reference(cfg):
    system = build_system(cfg)
    f = FrequencyGrid.from_band(union_band(BAND, defaults.get("road.peak_band")), 120).f
    kw = dict(band=(0.7, 40.0), peak_band=defaults.get("road.peak_band"), nodes=("left_upper", "a.x6"),
              branches=("a.6",), strokes={"left": 0.15})
    sp = RoadSpectrum.iso8608("C")
    coh = IsotropicCoherence(1.8, 1.0)
    fast = road_response(system, sp, coh, 25.0, f, **kw)
    slow = road_response_loop(system, sp, coh, 25.0, f, **kw)
    assert fast.psd.keys() == slow.psd.keys()
    for name in fast.psd:
        np.testing.assert_allclose(fast.psd[name], slow.psd[name], rtol=1e-9, atol=0)
        np.testing.assert_allclose(fast.rms[name], slow.rms[name], rtol=1e-10, atol=0)
    for attr in ("heave_acc_peak_hz", "roll_acc_peak_hz", "heave_acc_rms_wk", "roll_acc_rms_we"):
        np.testing.assert_allclose(getattr(fast, attr), getattr(slow, attr), rtol=1e-9, atol=0)
    assert fast.heave_acc_peak_interior == slow.heave_acc_peak_interior
    assert fast.roll_acc_peak_interior == slow.roll_acc_peak_interior
    np.testing.assert_allclose(fast.stroke_usage["left"], slow.stroke_usage["left"], rtol=1e-10, atol=0)


def test_transfer_reuse_equals_direct_call(cfg, grid, transfers):
    sp, coh = RoadSpectrum.iso8608("B"), IsotropicCoherence(1.8, 1.0)
    direct = road_response(build_traditional(cfg), sp, coh, 15.0, grid, band=BAND)
    reused = road_response(transfers["traditional"], sp, coh, 15.0, band=BAND)
    for name in direct.rms:
        np.testing.assert_allclose(direct.rms[name], reused.rms[name], rtol=1e-14, atol=0)
    with pytest.raises(ModelError):
        road_response(transfers["traditional"], sp, coh, 15.0, grid[:-1], band=BAND)


def test_tyre_load_deflection_and_stroke(cfg, transfers):
    tr = transfers["traditional"]
    sp, coh = RoadSpectrum.iso8608("B"), IsotropicCoherence(1.8, 1.0)
    r = road_response(tr, sp, coh, 20.0, band=BAND, strokes={"left": 0.15, "right": 0.15})
    kt = cfg.vehicle.left.tyre_stiffness
    s = 2j * np.pi * tr.f
    from hiirs.system import frequency_response

    h = frequency_response(build_traditional(cfg), s)
    yw = h.dof("y_wl")
    expected = kt * (np.array([1.0, 0.0]) - yw)
    np.testing.assert_allclose(tr.h[:, tr.index("tyre_load[left]")], expected, rtol=1e-12, atol=1e-9)
    b = cfg.vehicle.left.half_track
    defl = h.dof("y_wl") - h.dof("y_b") + b * h.dof("theta")
    np.testing.assert_allclose(tr.h[:, tr.index("travel[left]")], defl, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(r.stroke_usage["left"], 3 * r.rms["travel[left]"] / 0.075,
                               rtol=1e-14, atol=0)
    # symmetric car, symmetric road statistics
    np.testing.assert_allclose(r.rms["tyre_load[left]"], r.rms["tyre_load[right]"], rtol=1e-10, atol=0)


def test_result_is_frozen_and_serialisable(transfers):
    r = road_response(transfers["hiirs"], RoadSpectrum.iso8608("B"), IsotropicCoherence(1.8, 1.0),
                      20.0, band=BAND)
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.speed = 3.0  # type: ignore[misc]
    with pytest.raises(TypeError):
        r.rms["heave_acc"] = 0.0  # type: ignore[index]
    with pytest.raises(ValueError):
        r.psd["heave_acc"][0] = 0.0
    d = json.loads(json.dumps(r.to_dict()))
    np.testing.assert_allclose(d["values"]["heave_acc_rms"], r.heave_acc_rms, rtol=1e-15, atol=0)
    assert d["units"]["roll_acc_rms"] == "rad/s^2"
    assert isinstance(transfers["hiirs"], RoadTransfer)


def test_bad_inputs(cfg, transfers):
    sp, coh = RoadSpectrum.iso8608("B"), IsotropicCoherence(1.8, 1.0)
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ConfigError):
            road_response(transfers["hiirs"], sp, coh, bad, band=BAND)
    with pytest.raises(ConfigError):
        road_response(transfers["hiirs"], sp, coh, 10.0, band=(5.0, 1.0))
    with pytest.raises(ConfigError):
        road_spectrum(cfg.road, "Z")
    with pytest.raises(ConfigError):
        coherence_model(cfg.road, "partial")
    with pytest.raises(ConfigError):
        kmh_to_ms(0.0)
