"""The rectifier legs' switching remnant (hiirs.statlin.remnant) and the leg law that carries it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hiirs.config import build_model, load_config
from hiirs.numerics.grid import FrequencyGrid, hz_to_s
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.speed import kmh_to_ms
from hiirs.spectra import band_integral
from hiirs.statlin.fixedpoint import fixed_point, statistical_linearisation
from hiirs.statlin.remnant import injection_response, relay_remnant

BAND = (0.5, 50.0)
F = FrequencyGrid.from_band(BAND, 600).f


def _flat(lo: float, hi: float, sigma: float) -> np.ndarray:
    """A one-sided PSD flat on [lo, hi] with variance σ² on the grid F."""
    s = np.where((F >= lo) & (F <= hi), 1.0, 0.0)
    return s * sigma ** 2 / float(band_integral(F, s, BAND))


def test_remnant_spectrum_is_the_transform_of_the_arcsine_law():
    """S_e(f) = 4 ∫₀^∞ (J/2)² (2/π) (arcsin ρ(τ) − ρ(τ)) cos(2π f τ) dτ, integrated directly for a flow flat
    on 1–2 Hz (ρ(τ) = (sin 4πτ − sin 2πτ)/(2πτ)); its total is the relay's variance (J/2)² less the
    (J/2)² 2/π its gain carries, less the harmonics above the band's 50 Hz (a few per cent)."""
    jump, sigma = 1.2e6, 2e-4
    s_q = _flat(1.0, 2.0, sigma)[:, None, None].astype(complex)
    s_e = relay_remnant(F, s_q, np.array([jump]), BAND)[:, 0, 0]
    tau = np.arange(1, 200_001) * 2.5e-4
    rho = np.concatenate([[1.0], (np.sin(4 * np.pi * tau) - np.sin(2 * np.pi * tau)) / (2 * np.pi * tau)])
    tau = np.concatenate([[0.0], tau])
    r_e = (jump / 2) ** 2 * (2 / np.pi) * (np.arcsin(rho) - rho)
    for freq in (0.7, 4.5, 7.5, 15.0):
        direct = 4.0 * np.trapezoid(r_e * np.cos(2 * np.pi * freq * tau), tau)
        np.testing.assert_allclose(np.interp(freq, F, s_e.real), direct, rtol=0.03, atol=1e-3 * s_e.real.max())
    assert np.max(np.abs(s_e.imag)) <= 1e-9 * np.max(s_e.real)
    var = float(band_integral(F, s_e.real, BAND))
    whole = (jump / 2) ** 2 * (1 - 2 / math.pi)
    assert 0.9 * whole < var < whole


def test_remnant_spectrum_against_a_sampled_square_wave():
    """The remnant of a sampled Gaussian flow (sign less its linear part) has the predicted band power."""
    rng = np.random.default_rng(7)
    jump, sigma, dt, n = 1.0e6, 1.0, 2.5e-3, 2 ** 19
    f = np.fft.rfftfreq(n, dt)
    target = np.interp(f, F, _flat(1.0, 2.0, sigma), left=0.0, right=0.0)
    spec = np.sqrt(target * n / (2 * dt)) * (rng.standard_normal(f.size) + 1j * rng.standard_normal(f.size))
    q = np.fft.irfft(spec, n)
    sd = q.std()
    e = 0.5 * jump * np.sign(q) - jump * q / (sd * math.sqrt(2 * math.pi))
    power = 2 * np.abs(np.fft.rfft(e)) ** 2 * dt / n
    # the remnant's spectrum depends on the flow's correlation function only, not on its scale
    s_e = relay_remnant(F, _flat(1.0, 2.0, sd)[:, None, None].astype(complex), np.array([jump]), BAND)[:, 0, 0].real
    for lo, hi in ((2.5, 7.0), (7.0, 12.0)):
        keep = (f >= lo) & (f <= hi)
        sampled = float(power[keep].sum() * (f[1] - f[0]))
        np.testing.assert_allclose(float(band_integral(F, s_e, (lo, hi))), sampled, rtol=0.05, atol=0)


def test_cross_remnants_follow_the_legs_correlation():
    """Two legs with the same flow: the cross-remnant is J₂/J₁ times the first's; independent flows: none."""
    sq = _flat(1.0, 3.0, 1e-4).astype(complex)
    jumps = np.array([1.0e6, 1.5e6])
    same = relay_remnant(F, np.broadcast_to(sq[:, None, None], (F.size, 2, 2)).copy(), jumps, BAND)
    np.testing.assert_allclose(same[:, 0, 1], 1.5 * same[:, 0, 0], rtol=1e-9, atol=1e-9 * abs(same).max())
    np.testing.assert_allclose(same[:, 1, 1], 2.25 * same[:, 0, 0], rtol=1e-9, atol=1e-9 * abs(same).max())
    apart = np.zeros((F.size, 2, 2), dtype=complex)
    apart[:, 0, 0] = apart[:, 1, 1] = sq
    cross = relay_remnant(F, apart, jumps, BAND)
    assert np.max(np.abs(cross[:, 0, 1])) <= 1e-9 * np.max(np.abs(cross[:, 0, 0]))


@pytest.fixture(scope="module")
def physical():
    cfg = load_config("physical_hiirs", ())
    return cfg, build_model(cfg)


def test_injection_at_the_ports_agrees_with_the_reduced_network(physical):
    """A flow injected at the chamber ports: the augmented solve against the port reduction,
    ``x = −B⁻¹ Wᵀ Z i``, ``p = Z (s W x + i)``."""
    _, model = physical
    system = model.system
    f = np.array([0.7, 3.0, 11.0, 40.0])
    s = hz_to_s(f)
    n_port = len(system.network.ports)
    inj = np.zeros((len(system.network.all_nodes), n_port))
    inj[:n_port] = np.eye(n_port)
    x, p = injection_response(system, f, inj)
    z = np.linalg.inv(system.solve_network(s).port_admittance)
    w = system.displacement_map
    b = system.dynamic_stiffness(s)
    x_ref = -np.linalg.solve(b, np.swapaxes(w, -1, -2) @ z)
    p_ref = z @ (s[:, None, None] * (w @ x_ref) + np.eye(n_port))
    np.testing.assert_allclose(x, x_ref, rtol=1e-8, atol=1e-12 * np.abs(x_ref).max())
    np.testing.assert_allclose(p[:, :n_port], p_ref, rtol=1e-8, atol=1e-10 * np.abs(p_ref).max())


def test_stick_slip_remnant_law(physical):
    """The remnant law converges, sticks like the stick-slip law and adds to the accelerations; the
    default's accelerations are its equivalent circuit's, unchanged."""
    cfg, model = physical
    spectrum, coh, speed = road_spectrum(cfg.road, "C"), coherence_model(cfg.road), kmh_to_ms(72.0, "v")
    band = cfg.analysis.band
    rem = statistical_linearisation(model, spectrum, coh, speed, band=band, leg_law="stick-slip-remnant")
    assert rem.leg_law == "stick-slip-remnant" and rem.iterations < 30
    assert set(rem.remnant_variance) == {"heave_acc", "roll_acc"}
    assert all(v > 0 for v in rem.remnant_variance.values())
    assert rem.heave_acc_rms > float(rem.response.heave_acc_rms)
    assert rem.to_dict()["heave_acc_rms"] == rem.heave_acc_rms
    legs = [v for v in rem.valves if v.name.endswith("_hp")]
    assert all(0.2 < 1 - 2 * v.open_fraction < 0.5 for v in legs)       # the stick fractions P
    stick = fixed_point(model, spectrum, coh, speed, band=band, leg_law="stick-slip")
    # the remnant's flow raises the chamber flows, so the pumped flow and the power
    assert rem.harvested_mean > sum(stick.motor_means()[1].values())
    relay = statistical_linearisation(model, spectrum, coh, speed, band=band)
    assert relay.remnant_variance == {} and relay.heave_acc_rms == float(relay.response.heave_acc_rms)


def test_without_rectifier_legs_the_remnant_law_is_the_stick_slip_law(physical):
    """Each valve on its own (no legs): there is no remnant, and the two laws give the same circuit."""
    cfg, model = physical
    args = (model, road_spectrum(cfg.road, "B"), coherence_model(cfg.road), kmh_to_ms(72.0, "v"))
    rem = statistical_linearisation(*args, band=cfg.analysis.band, leg_law="stick-slip-remnant", bridge_legs=False)
    stick = statistical_linearisation(*args, band=cfg.analysis.band, leg_law="stick-slip", bridge_legs=False)
    assert rem.remnant_variance == {}
    assert rem.harvested_power == stick.harvested_power and rem.heave_acc_rms == stick.heave_acc_rms
