"""The rectifier legs' pulsation (hiirs.statlin.pulsation): the |q| covariance, its spectra, the legs' resistance."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.config import build_model, load_config
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.speed import kmh_to_ms
from hiirs.statlin.fixedpoint import fixed_point
from hiirs.statlin.pulsation import abs_covariance, pulsation_spectra


@pytest.mark.parametrize("rho", [-0.9, -0.3, 0.0, 0.5, 0.95])
def test_abs_covariance_is_that_of_sampled_gaussian_pairs(rho):
    """Against 400 000 correlated normal pairs (fixed seed): within four standard errors."""
    sd = np.array([1.5, 0.7])
    rng = np.random.default_rng(7)
    x = rng.standard_normal((2, 400_000))
    a = sd[0] * x[0]
    b = sd[1] * (rho * x[0] + np.sqrt(1.0 - rho ** 2) * x[1])
    prod = (np.abs(a) - np.abs(a).mean()) * (np.abs(b) - np.abs(b).mean())
    expected = abs_covariance(np.array([[1.0, rho], [rho, 1.0]]), sd)
    np.testing.assert_allclose(prod.mean(), expected[0, 1], rtol=0, atol=4.0 * prod.std() / np.sqrt(prod.size))
    # on the diagonal (ρ = 1) the variance of |q|: σ² (1 − 2/π)
    np.testing.assert_allclose(np.diag(expected), sd ** 2 * (1.0 - 2.0 / np.pi), rtol=1e-14, atol=0)


def test_pulsation_spectrum_carries_the_variance_of_half_the_flow_magnitude():
    """One leg, a flat flow spectrum over 1-10 Hz: the pulsation's spectrum integrates to
    σ² (1 − 2/π)/4 (the variance of (|q| − E|q|)/2) over the frequencies it reaches."""
    band = (1.0, 10.0)
    f = np.linspace(0.05, 20.0, 4000)
    level = 3e-9                                          # (m³/s)²/Hz
    s_q = np.where((f >= band[0]) & (f <= band[1]), level, 0.0).astype(np.complex128)[:, None, None]
    var = level * (band[1] - band[0])
    s_r = pulsation_spectra(f, s_q, band)
    assert s_r.shape == (f.size, 1, 1)
    np.testing.assert_allclose(np.trapezoid(s_r[:, 0, 0].real, f), var * (1.0 - 2.0 / np.pi) / 4.0, rtol=3e-2, atol=0)
    assert np.all(s_r[:, 0, 0].real > -1e-6 * np.abs(s_r).max())


@pytest.fixture(scope="module")
def class_c():
    cfg = load_config("physical_hiirs", ())
    model = build_model(cfg)
    args = (model, road_spectrum(cfg.road, "C"), coherence_model(cfg.road), kmh_to_ms(72.0, "speed"))
    return {law: fixed_point(*args, band=cfg.analysis.band, leg_law=law) for law in ("relay", "relay-pulsation")}


def test_the_pulsation_raises_every_legs_resistance_by_a_fraction(class_c):
    """Pumping lifts the high side when the legs' flows are large: each leg's resistance grows, by 5-20 %."""
    relay, pumped = class_c["relay"], class_c["relay-pulsation"]
    assert pumped.iterations <= 10
    for _, a, b in pumped.circuit.legs:
        for k in (a, b):
            ratio = relay.solution.valves[k].gain / pumped.solution.valves[k].gain
            assert 1.05 < ratio < 1.20, ratio
    # the same mean problem: the mean pressures move only with the legs' smaller flows
    np.testing.assert_allclose(pumped.solution.pressure, relay.solution.pressure, rtol=0.05, atol=0)


def test_the_pulsation_law_is_the_relay_without_legs():
    """A circuit without rectifier legs has no pulsation: the law is then the relay, bit for bit."""
    cfg = load_config("physical_hiirs", ())
    model = build_model(cfg)
    args = (model, road_spectrum(cfg.road, "B"), coherence_model(cfg.road), kmh_to_ms(36.0, "speed"))
    plain = fixed_point(*args, band=cfg.analysis.band, leg_law="relay", bridge_legs=False)
    pumped = fixed_point(*args, band=cfg.analysis.band, leg_law="relay-pulsation", bridge_legs=False)
    assert not pumped.circuit.legs
    assert [v.gain for v in pumped.solution.valves] == [v.gain for v in plain.solution.valves]
    assert pumped.iterations == plain.iterations


def test_a_pulsation_that_would_leave_a_leg_no_conductance_is_a_model_error(monkeypatch):
    """A resistance below −1/(2 g) (not met on the presets) stops the fixed point with one line naming the leg."""
    import hiirs.statlin.fixedpoint as fpm
    from hiirs.errors import ModelError

    monkeypatch.setattr(fpm, "pulsation_resistance", lambda system, circuit, *a: np.full(len(circuit.legs), -1e15))
    cfg = load_config("physical_hiirs", ())
    with pytest.raises(ModelError, match=r"rectifier leg at node '.+': the pulsation's resistance") as err:
        fixed_point(build_model(cfg), road_spectrum(cfg.road, "C"), coherence_model(cfg.road), kmh_to_ms(72.0, "speed"),
                    band=cfg.analysis.band, leg_law="relay-pulsation")
    assert "\n" not in str(err.value)
