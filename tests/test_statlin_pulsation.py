"""The rectifier legs' pulsation (hiirs.statlin.pulsation): the |q| covariance, its spectra, the legs' resistance."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hiirs.config import build_model, load_config
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.speed import kmh_to_ms
from hiirs.statlin.fixedpoint import fixed_point
from hiirs.system import CoupledSystem
from hiirs.modal import modal_analysis
from hiirs.numerics.grid import FrequencyGrid, hz_to_s
from hiirs.road.tracks import wheel_positions_psd
from hiirs.spectra import band_integral, response_psd
from hiirs.statlin.fluctuation import leg_flows
from hiirs.statlin.pulsation import (abs_covariance, joint_moment, leg_flow_spectra, pulsation_gains,
                                     pulsation_spectra, pumping_response, strut_damping)
from hiirs.statlin.remnant import RemnantLoop
from hiirs.system.response import frequency_response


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

    monkeypatch.setattr(fpm, "pulsation_gains", lambda system, circuit, *a: (np.full(len(circuit.legs), -1e15),
                                                                           np.zeros((len(circuit.legs),) * 2)))
    cfg = load_config("physical_hiirs", ())
    with pytest.raises(ModelError, match=r"rectifier leg at node '.+': the pulsation's resistance") as err:
        fixed_point(build_model(cfg), road_spectrum(cfg.road, "C"), coherence_model(cfg.road), kmh_to_ms(72.0, "speed"),
                    band=cfg.analysis.band, leg_law="relay-pulsation")
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("rho", [(0.3, -0.5, 0.2), (-0.8, 0.6, -0.7), (0.95, 0.9, 0.93), (0.0, 0.4, 0.0)])
def test_joint_moment_is_that_of_sampled_gaussian_triples(rho):
    """E[(|x| − E|x|) sgn(y) w] against 400 000 correlated normal triples (fixed seed): within four
    standard errors; and its limit where x = y, E[(|y| − E|y|) sgn(y) w] = ρ_yw (1 − 2/π)."""
    rxy, rxw, ryw = rho
    cov = np.array([[1.0, rxy, rxw], [rxy, 1.0, ryw], [rxw, ryw, 1.0]])
    x, y, w = np.linalg.cholesky(cov) @ np.random.default_rng(11).standard_normal((3, 400_000))
    prod = (np.abs(x) - np.sqrt(2.0 / np.pi)) * np.sign(y) * w
    np.testing.assert_allclose(prod.mean(), joint_moment(rxy, rxw, ryw), rtol=0,
                               atol=4.0 * prod.std() / np.sqrt(prod.size))
    np.testing.assert_allclose(joint_moment(1.0, ryw, ryw), ryw * (1.0 - 2.0 / np.pi), rtol=1e-14, atol=1e-16)
    np.testing.assert_allclose(joint_moment(1.0 - 1e-7, ryw, ryw), ryw * (1.0 - 2.0 / np.pi), rtol=0, atol=1e-3)


@pytest.fixture(scope="module")
def class_c_spectra(class_c):
    fp = class_c["relay-pulsation"]
    cfg = load_config("physical_hiirs", ())
    band = cfg.analysis.band
    f = FrequencyGrid.from_band(band, 600).f
    psd = wheel_positions_psd(fp.system.mechanics, road_spectrum(cfg.road, "C"), coherence_model(cfg.road),
                              kmh_to_ms(72.0, "speed"), f)
    return fp, f, psd, band


def test_the_joint_gain_keeps_each_legs_own_resistance_on_its_diagonal_moment(class_c_spectra):
    """``M_jj = ΔR_j σ_j²``: the three-variable moment with ``w = y`` is the pulsations' covariance,
    here against ``Σ_k ∫ Re(Z_jk conj(S_r,kj)) df / σ_j²`` formed from :func:`pulsation_spectra`."""
    fp, f, psd, band = class_c_spectra
    eq, circuit = fp.equivalent, fp.circuit
    resistance, gain = pulsation_gains(eq, circuit, f, psd, band)
    s_q = leg_flow_spectra(eq, circuit, f, psd)
    s_r = pulsation_spectra(f, s_q, band)
    _, pressure = pumping_response(eq, circuit, f)
    var = np.asarray(band_integral(f, np.real(np.diagonal(s_q, axis1=1, axis2=2)), band))
    expected = [float(band_integral(f, np.real(np.einsum("fk,fk->f", pressure[:, circuit.valves[a][3], :]
                                                         - pressure[:, circuit.valves[b][2], :],
                                                         np.conj(s_r[:, :, j]))), band)) / var[j]
                for j, (_, a, b) in enumerate(circuit.legs)]
    np.testing.assert_allclose(resistance, expected, rtol=1e-9, atol=0)
    assert gain.shape == (len(circuit.legs),) * 2 and np.all(np.isfinite(gain))


def _accelerations(displacement, mech, f, psd, band):
    s2 = hz_to_s(f) ** 2
    rows = np.stack([displacement[:, mech.role_index(n), :] * s2[:, None] for n in ("heave", "roll")], axis=1)
    return np.sqrt(np.asarray(band_integral(f, response_psd(rows, psd), band)))


def test_the_strut_damping_is_the_legs_pressure_fed_back_through_the_circuit(class_c_spectra):
    """The equivalent with the struts' damping against the same leg pressures ``(K − diag ΔR) q`` closed
    around the circuit without it (its response to a pressure in each leg, as the remnant's): heave
    and roll within 0.1 %. The joint pulsation damps heave more and roll less than the legs' own
    resistances do."""
    fp, f, psd, band = class_c_spectra
    circuit, system = fp.circuit, fp.system
    with_struts = fp.equivalent
    extra = with_struts.mechanics.damping - system.mechanics.damping
    resistance, gain = pulsation_gains(with_struts, circuit, f, psd, band)   # at the fixed point: its own
    k = gain - np.diag(resistance)
    np.testing.assert_allclose(strut_damping(system, circuit, k), extra, rtol=0, atol=1e-2 * np.abs(extra).max())
    np.testing.assert_allclose(extra, extra.T, rtol=0, atol=1e-9 * np.abs(extra).max())
    mech = system.mechanics
    assert extra[mech.role_index("heave"), mech.role_index("heave")] > 0.0
    assert extra[mech.role_index("roll"), mech.role_index("roll")] < 0.0
    plain = CoupledSystem(mech, with_struts.network, with_struts.chambers)
    resp = frequency_response(plain, hz_to_s(f))
    hq = np.stack(leg_flows(resp, circuit), axis=1)
    loop = RemnantLoop(plain, circuit, [fp.solution.valves[a].gain for _, a, _ in circuit.legs], f, band)
    q = np.linalg.solve(np.eye(len(circuit.legs))[None] - loop.flow @ k[None], hq)
    closed = resp.displacement + loop.displacement @ (k[None] @ q)
    damped = frequency_response(CoupledSystem(dataclasses.replace(mech, damping=mech.damping + strut_damping(
        system, circuit, k)), with_struts.network, with_struts.chambers), hz_to_s(f)).displacement
    np.testing.assert_allclose(_accelerations(damped, mech, f, psd, band),
                               _accelerations(closed, mech, f, psd, band), rtol=1e-3, atol=0)
    assert not np.allclose(_accelerations(resp.displacement, mech, f, psd, band),
                           _accelerations(closed, mech, f, psd, band), rtol=1e-2, atol=0)
    # the damping matrix is indefinite (it takes damping from roll), the whole system stays stable
    assert np.linalg.eigvalsh(0.5 * (extra + extra.T)).min() < 0.0
    modes = modal_analysis(with_struts)
    assert modes.certificate.holds
    assert max(e.real for e in [*modes.eigenvalues, *(r.s for r in modes.real_eigenvalues)]) < 0.0


def test_the_pumped_flow_leaves_the_high_side_through_the_motor_not_back_through_the_legs(class_c):
    """A unit pulsation pumped into the high side returns to the low side through the motor (the
    legs closed): at 0.02 Hz, where the accumulators store next to nothing, the motor carries all of
    it. Through the equivalent circuit's open legs (the law's earlier response) half of it went back."""
    from hiirs.elements import element_type
    from hiirs.network.plan import admittance_parameters
    from hiirs.statlin.remnant import injection_response

    fp = class_c["relay-pulsation"]
    eq, circuit, f = fp.equivalent, fp.circuit, np.array([0.02])
    net = eq.network
    motor = next(b for b in net.branches if element_type(b.element).harvests)
    y = admittance_parameters(motor.element.transfer(hz_to_s(f)))

    def motor_flow(pressure):
        return y[0][:, None] * pressure[:, net.node_index(motor.inlet), :] \
            + y[1][:, None] * pressure[:, net.node_index(motor.outlet), :]

    _, closed = pumping_response(eq, circuit, f)
    np.testing.assert_allclose(motor_flow(closed).real, 1.0, rtol=0, atol=2e-2)
    inj = np.zeros_like(closed[0].real)
    for k, (_, a, b) in enumerate(circuit.legs):
        inj[circuit.valves[a][3], k] += 1.0
        inj[circuit.valves[b][2], k] -= 1.0
    _, open_legs = injection_response(eq, f, inj)
    assert np.all(np.abs(motor_flow(open_legs)) < 0.6)
