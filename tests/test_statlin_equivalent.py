"""Equivalent elements under a Gaussian input against Monte-Carlo sampling (10⁶ samples).

Each mean output and equivalent gain of :mod:`hiirs.statlin.equivalent` is checked against
the sample mean of the law and of its derivative over 10⁶ seeded Gaussian samples, to 1 %
(the sampling error of these means is below 0.3 % for every case here). The gain is
also checked as the derivative of the mean (Price's theorem) and as the mean-square
optimal regression slope.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hiirs.config import load_preset
from hiirs.errors import ArgumentError, ModelError
from hiirs.statlin.equivalent import (gas_equivalent, gaussian_expectation, leg_equivalent, ramp_equivalent,
                                     stick_fraction, valve_equivalent)

pytestmark = pytest.mark.filterwarnings("error")

N = 10 ** 6
RTOL = 0.01
#: (mean, standard deviation) of the pressure drop, Pa: mostly closed, at the switch, mostly open, narrow
CASES = [(-200e3, 230e3), (0.0, 40e3), (25e3, 8e3), (150e3, 60e3), (-60e3, 120e3)]


@pytest.fixture(scope="module")
def valve():
    return load_preset("physical_hiirs").component("check_valve")


def _samples(mu, sigma, seed=7):
    return mu + sigma * np.random.default_rng(seed).standard_normal(N)


@pytest.mark.parametrize("mu,sigma", CASES)
def test_ramp_closed_form_against_monte_carlo(mu, sigma):
    k, pc, gr = 2e-9, 30e3, 1e-12
    eq = ramp_equivalent(mu, sigma, gain=k, threshold=pc, leak=gr)
    x = _samples(mu, sigma)
    q = k * np.maximum(x - pc, 0.0) + gr * x
    np.testing.assert_allclose(eq.mean, q.mean(), rtol=RTOL, atol=0.0)
    np.testing.assert_allclose(eq.gain, (k * (x > pc) + gr).mean(), rtol=RTOL, atol=0.0)


def test_ramp_closed_form_of_the_issue_at_zero_mean():
    """``k [σ φ(a) − p_c Φ(−a)]``, ``a = p_c/σ``, at zero mean pressure drop."""
    from scipy.stats import norm

    k, pc, sigma = 2e-9, 30e3, 50e3
    a = pc / sigma
    eq = ramp_equivalent(0.0, sigma, gain=k, threshold=pc)
    np.testing.assert_allclose(eq.mean, k * (sigma * norm.pdf(a) - pc * norm.cdf(-a)), rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(eq.gain, k * norm.cdf(-a), rtol=1e-12, atol=0.0)


@pytest.mark.parametrize("law", ["linear", "orifice"])
@pytest.mark.parametrize("mu,sigma", CASES)
def test_valve_law_against_monte_carlo(valve, law, mu, sigma):
    v = dataclasses.replace(valve, law=law)
    eq = valve_equivalent(v, mu, sigma)
    x = _samples(mu, sigma)
    np.testing.assert_allclose(eq.mean, v.flow(x).mean(), rtol=RTOL, atol=0.0)
    np.testing.assert_allclose(eq.gain, v.conductance(x).mean(), rtol=RTOL, atol=0.0)


@pytest.mark.parametrize("law", ["linear", "orifice"])
@pytest.mark.parametrize("mu,sigma", CASES)
def test_gain_is_the_derivative_of_the_mean_and_the_least_squares_slope(valve, law, mu, sigma):
    v = dataclasses.replace(valve, law=law)
    eq = valve_equivalent(v, mu, sigma)
    h = 1e-3 * sigma
    slope = (valve_equivalent(v, mu + h, sigma).mean - valve_equivalent(v, mu - h, sigma).mean) / (2 * h)
    np.testing.assert_allclose(eq.gain, slope, rtol=1e-6, atol=0.0)
    x = _samples(mu, sigma, seed=11)
    ls = np.cov(v.flow(x), x)[0, 1] / x.var(ddof=1)
    np.testing.assert_allclose(eq.gain, ls, rtol=RTOL, atol=0.0)


def test_regularisation_converges_to_the_closed_form_and_is_not_negligible_at_10_kPa(valve):
    """The law's 10 kPa width changes the mean flow by 1-8 %: it is kept."""
    mu, sigma = -50e3, 80e3
    ideal = ramp_equivalent(mu, sigma, gain=1 / valve.resistance, threshold=valve.cracking_pressure,
                            leak=valve.reverse_conductance)
    narrow = valve_equivalent(dataclasses.replace(valve, regularisation=10.0), mu, sigma)
    np.testing.assert_allclose(narrow.mean, ideal.mean, rtol=1e-4, atol=0.0)
    np.testing.assert_allclose(narrow.gain, ideal.gain, rtol=1e-4, atol=0.0)
    wide = valve_equivalent(valve, mu, sigma)
    assert abs(wide.mean / ideal.mean - 1) > 0.05


@pytest.mark.parametrize("mu,sigma", [(1.77e6, 50e3), (1.3e6, 150e3), (1.9e6, 10e3)])
def test_gas_law_against_monte_carlo(mu, sigma):
    p0, g0, gamma = 1.77e6, 0.1e6 * 0.4e-3 / 1.77e6, 1.4
    eq = gas_equivalent(mu, sigma, charge_pressure=p0, gas_volume=g0, polytropic_index=gamma)
    p = _samples(mu, sigma)
    g = g0 * (p0 / p) ** (1 / gamma)
    np.testing.assert_allclose(eq.mean, g.mean(), rtol=RTOL, atol=0.0)
    np.testing.assert_allclose(eq.gain, (g / (gamma * p)).mean(), rtol=RTOL, atol=0.0)


@pytest.mark.parametrize("mu,sigma", [(1.3e6, 0.26e6), (1.2e6, 0.6e6), (1.77e6, 10e3)])
def test_lognormal_gas_law_against_quadrature_of_its_density(mu, sigma):
    """The closed form against scipy's quadrature of the log-normal density (an independent
    route); at σ = 0.5 μ, where the Gaussian model reaches zero pressure, it holds too."""
    from scipy import integrate

    p0, g0, gamma = 1.77e6, 0.1e6 * 0.4e-3 / 1.77e6, 1.4
    eq = gas_equivalent(mu, sigma, charge_pressure=p0, gas_volume=g0, polytropic_index=gamma, pressures="lognormal")
    s = np.sqrt(np.log1p((sigma / mu) ** 2))
    m = np.log(mu) - 0.5 * s * s

    def expect(fn):
        dens = lambda z: np.exp(-0.5 * z * z) / np.sqrt(2 * np.pi) * fn(np.exp(m + s * z))  # noqa: E731
        return integrate.quad(dens, -12.0, 12.0, epsabs=0.0, epsrel=1e-12, limit=200)[0]

    assert expect(lambda p: p) == pytest.approx(mu, rel=1e-10, abs=0.0)
    assert expect(lambda p: (p - mu) ** 2) == pytest.approx(sigma * sigma, rel=1e-9, abs=0.0)
    np.testing.assert_allclose(eq.mean, expect(lambda p: g0 * (p0 / p) ** (1 / gamma)), rtol=1e-10, atol=0.0)
    np.testing.assert_allclose(eq.gain, expect(lambda p: g0 * (p0 / p) ** (1 / gamma) / (gamma * p)), rtol=1e-10,
                               atol=0.0)


def test_the_two_gas_pressures_agree_to_second_order():
    """Gaussian and log-normal gas pressures: equal at σ = 0, apart by O((σ/μ)³) for small σ."""
    kw = {"charge_pressure": 1.77e6, "gas_volume": 2.3e-5, "polytropic_index": 1.4}
    for sigma in (0.0, 1e3):
        g, ln = gas_equivalent(1.5e6, sigma, **kw), gas_equivalent(1.5e6, sigma, pressures="lognormal", **kw)
        np.testing.assert_allclose([ln.mean, ln.gain], [g.mean, g.gain], rtol=1e-12 if sigma == 0 else 1e-9, atol=0.0)
    with pytest.raises(ModelError, match="accumulator 'la'.*positive pressure"):
        gas_equivalent(0.0, 1e3, name="la", pressures="lognormal", **kw)
    with pytest.raises(ArgumentError, match="pressures 'uniform'"):
        gas_equivalent(1.5e6, 1e3, pressures="uniform", **kw)


def test_zero_sigma_is_the_law_itself(valve):
    eq = valve_equivalent(valve, 100e3, 0.0)
    np.testing.assert_allclose(eq.mean, float(valve.flow(100e3)), rtol=1e-14, atol=0.0)
    np.testing.assert_allclose(eq.gain, float(valve.conductance(100e3)), rtol=1e-14, atol=0.0)
    r = ramp_equivalent(-1.0, 0.0, gain=1.0, leak=0.5)
    assert (r.mean, r.gain) == (-0.5, 0.5)


def test_quadrature_integrates_moments_exactly():
    m1, m2 = gaussian_expectation((lambda x: x, lambda x: x * x), 3.0, 2.0, kink=1.0, width=0.01)
    np.testing.assert_allclose([m1, m2], [3.0, 13.0], rtol=1e-12, atol=0.0)


def test_bad_inputs_are_errors(valve):
    with pytest.raises(ModelError, match="standard deviation -1.0"):
        valve_equivalent(valve, 0.0, -1.0)
    with pytest.raises(ModelError, match="mean nan"):
        ramp_equivalent(float("nan"), 1.0, gain=1.0)
    with pytest.raises(ModelError, match="accumulator 'la'.*non-positive"):
        gas_equivalent(1e5, 5e4, charge_pressure=1.77e6, gas_volume=1e-5, polytropic_index=1.4, name="la")


@pytest.mark.parametrize("law", ["linear", "orifice"])
@pytest.mark.parametrize("sigma,jump", [(6e-5, 0.7e6), (2e-5, 0.3e6), (1e-4, 0.0)])
def test_rectifier_leg_against_monte_carlo(valve, law, sigma, jump):
    """The node pressure of a leg against its chamber flow: mean valve flow and Stein's slope."""
    v = dataclasses.replace(valve, law=law)
    eq = leg_equivalent(v, sigma, jump)
    q = _samples(0.0, sigma, seed=5)
    if law == "linear":
        h = v.resistance * np.abs(q)
    else:
        h = v.fluid.density * q ** 2 / (2 * (v.discharge_coefficient * v.orifice_area) ** 2)
    p = np.sign(q) * (0.5 * jump + h)
    np.testing.assert_allclose(eq.mean, np.maximum(q, 0.0).mean(), rtol=RTOL, atol=0.0)
    r_leg = np.cov(p, q)[0, 1] / q.var(ddof=1)
    np.testing.assert_allclose(0.5 / eq.gain, r_leg, rtol=RTOL, atol=0.0)
    with pytest.raises(ModelError, match="zero standard deviation"):
        leg_equivalent(v, 0.0, jump)


@pytest.mark.parametrize("stick", [0.0, 0.15, 0.3])
@pytest.mark.parametrize("sigma,jump", [(6e-5, 0.7e6), (2e-4, 0.8e6)])
def test_sticking_leg_against_monte_carlo(valve, sigma, jump, stick):
    """A flow held at zero a fraction P of the time, Gaussian otherwise, of total σ: each valve's
    mean flow √(1 − P) σ/√(2π), the kurtosis 3/(1 − P); the gain is the relay's."""
    rng = np.random.default_rng(11)
    q = np.where(rng.random(N) < stick, 0.0, sigma / np.sqrt(1.0 - stick) * rng.standard_normal(N))
    eq = leg_equivalent(valve, sigma, jump, stick=stick)
    np.testing.assert_allclose(eq.mean, np.maximum(q, 0.0).mean(), rtol=RTOL, atol=0.0)
    np.testing.assert_allclose(q.std(), sigma, rtol=RTOL, atol=0.0)
    np.testing.assert_allclose((q ** 4).mean() / q.var() ** 2, 3.0 / (1.0 - stick), rtol=2 * RTOL, atol=0.0)
    np.testing.assert_allclose(eq.gain, leg_equivalent(valve, sigma, jump).gain, rtol=1e-15, atol=0.0)
    with pytest.raises(ModelError, match="stick fraction 1.0"):
        leg_equivalent(valve, sigma, jump, stick=1.0)


def test_stick_fraction():
    """``P = x/(1 + x)``, ``x = 2 ν⁺ J √(π/2)/σ_ṗ``; the Rayleigh mean of ``1/|slope|`` at a crossing."""
    jump, rate, stuck = 0.79e6, 8.1, 4.0e7
    x = 2.0 * rate * jump * np.sqrt(np.pi / 2.0) / stuck
    np.testing.assert_allclose(stick_fraction(jump, rate, stuck), x / (1.0 + x), rtol=1e-15, atol=0.0)
    # the slope at an up-crossing is Rayleigh (density ∝ v exp(−v²/2σ²)): E[J/v] = J √(π/2)/σ
    v = stuck * np.sqrt(-2.0 * np.log(np.random.default_rng(3).random(N)))
    np.testing.assert_allclose(jump * np.mean(1.0 / v), jump * np.sqrt(np.pi / 2.0) / stuck, rtol=RTOL, atol=0.0)
    assert stick_fraction(0.0, rate, stuck) == 0.0 and stick_fraction(jump, 0.0, stuck) == 0.0
    assert stick_fraction(2 * jump, rate, stuck) > stick_fraction(jump, rate, stuck)
    with pytest.raises(ModelError, match="stuck pressure rate 0.0"):
        stick_fraction(jump, rate, 0.0)
