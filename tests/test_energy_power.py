"""Mean powers: Lyapunov reference, energy balance, scalar reference, motor outputs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate, linalg, special

from hiirs.energy import (
    cross_density,
    energy_balance,
    mean_power,
    motor_response,
    power_spectra,
    road_mean_power,
)
from hiirs.config import build_system, build_traditional, load_config, with_overrides
from hiirs.errors import ConfigError, ModelError
from hiirs.numerics.grid import FrequencyGrid
from hiirs.road import FullyCoherent, Independent, IsotropicCoherence, RoadSpectrum, input_psd_matrix
from hiirs.system import frequency_response

SPEED = 20.0
ROAD = RoadSpectrum.iso8608("C")
#: An ideal motor-generator (no volumetric or mechanical loss).
IDEAL_MOTOR = ("components.motor.volumetric_efficiency=1.0", "components.motor.total_efficiency=1.0")
#: A lossy motor, leaky pistons and damped tyres.
LOSSY = ("components.motor.volumetric_efficiency=0.9", "components.motor.total_efficiency=0.765",
         "cylinders.left.leakage_resistance=5e10", "cylinders.right.leakage_resistance=5e10",
         "vehicle.left.tyre_damping=300.0", "vehicle.right.tyre_damping=300.0")

#: The motor's torque carries the hydro-mechanical efficiency (not the paper's Eq. 30).
PHYSICAL_MOTOR = ("components.motor.efficiency_model=physical",)


def build(*overrides):
    """The preset's HIIRS car and its traditional counterpart, with configuration overrides."""
    cfg = with_overrides(load_config(), list(overrides))
    return build_system(cfg), build_traditional(cfg)


def _lyapunov_damper_power(system, c_road: float, speed: float, sigma: np.ndarray) -> float:
    """Damper power of a traditional car driven by white-noise road velocity.

    Relative coordinates ``y_rel = y − G ξ`` with ``G = K⁻¹ K_r`` (static response) and the
    absolute velocity ``ẏ`` as state: ``ẏ_rel = ẏ − G v``, ``M ÿ = −K y_rel − C ẏ + C_r v``,
    so the state matrix is that of ``state_space()`` and the road velocity ``v`` enters
    through ``B_v = [−G; M⁻¹ C_r]``. The one-sided road-velocity PSD is the constant
    ``(2πf)² c u / f² = 4π² c u`` per Hz; its two-sided intensity (``E[v(t) v(t+τ)] = q δ(τ)``)
    is half of it.
    """
    mech = system.mechanics
    n = mech.n_dof
    a = mech.state_space().a
    g = np.linalg.solve(mech.stiffness, mech.road_stiffness)
    b = np.vstack([-g, np.linalg.solve(mech.mass, mech.road_damping)])
    q = 0.5 * 4.0 * math.pi ** 2 * c_road * speed * sigma
    x = linalg.solve_continuous_lyapunov(a, -b @ q @ b.T)
    c_s = np.array(mech.damping)
    for j in range(len(mech.road_names)):
        d = int(np.flatnonzero(mech.road_stiffness[:, j])[0])
        c_s[d, d] -= mech.road_damping[d, j]
    return float(np.trace(c_s @ x[n:, n:]))


@pytest.mark.parametrize("coherence, sigma", [(FullyCoherent(), np.ones((2, 2))),
                                              (Independent(), np.eye(2))])
def test_traditional_damper_power_matches_lyapunov(coherence, sigma):
    _, trad = build()
    c_road = ROAD.paper_coefficient
    expected = _lyapunov_damper_power(trad, c_road, SPEED, sigma)

    def density(x: float) -> float:  # integrand in x = ln f
        f = np.array([math.exp(x)])
        sp = power_spectra(trad, f, input_psd_matrix(ROAD, coherence, SPEED, f))
        return float(sp.suspension_damping[0]) * f[0]

    pts = [math.log(v) for v in (0.5, 1.0, 2.0, 5.0, 10.0, 20.0)]
    val, err = integrate.quad(density, math.log(1e-5), math.log(1e5), points=pts, limit=400,
                              epsabs=0.0, epsrel=1e-11)
    # tails: the density falls like f^4 below and f^-3 above (checked at the ends)
    lo = density(math.log(1e-5))
    hi = density(math.log(1e5))
    assert lo / val < 1e-12 and hi / val < 1e-9
    assert val == pytest.approx(expected, rel=1e-6, abs=0.0)
    # and the total road input equals the damper power (no other dissipation)
    f = FrequencyGrid.from_band((1e-3, 1e3), 20000).f
    res = mean_power(power_spectra(trad, f, input_psd_matrix(ROAD, coherence, SPEED, f)),
                     (1e-3, 1e3))
    assert res.total_input == pytest.approx(res.suspension_damping, rel=1e-9, abs=0.0)
    assert res.suspension_damping == pytest.approx(expected, rel=1e-3, abs=0.0)


@pytest.mark.parametrize("overrides", [IDEAL_MOTOR, LOSSY, LOSSY + PHYSICAL_MOTOR],
                         ids=["ideal_motor", "lossy", "lossy_physical_motor"])
def test_hiirs_energy_balance(overrides):
    hiirs, _ = build(*overrides)
    band = (0.5, 50.0)
    f = FrequencyGrid.from_band(band, 1500).f
    psd = input_psd_matrix(ROAD, IsotropicCoherence(1.8, 1.0), SPEED, f)
    sp = power_spectra(hiirs, f, psd)
    bal = energy_balance(sp, band)
    assert np.max(bal.relative_error) < 1e-6
    scale = np.abs(bal.input_density)
    np.testing.assert_allclose(bal.mechanical_residual / scale, 0.0, rtol=0, atol=1e-8)
    np.testing.assert_allclose(bal.hydraulic_residual / scale, 0.0, rtol=0, atol=1e-8)
    assert bal.total_dissipated == pytest.approx(bal.total_input, rel=1e-6, abs=0.0)
    res = mean_power(sp, band)
    cats = res.categories
    assert res.total_dissipated == pytest.approx(res.total_input, rel=1e-6, abs=0.0)
    assert sum(cats.values()) == pytest.approx(
        cats["tyre_damping"] + cats["suspension_damping"] + cats["pipelines"] + cats["valves"]
        + cats["leakage"] + cats["accumulator_valves"] + cats["motor_losses"]
        + cats["internal_resistance"] + cats["load_resistance"], rel=1e-12, abs=0.0)
    for key in ("valves", "pipelines", "accumulator_valves", "leakage", "load_resistance",
                "internal_resistance"):
        assert cats[key] > 0.0
    assert res.efficiency == pytest.approx(res.total_harvested / res.total_input, rel=1e-12,
                                           abs=0.0)
    d = res.to_dict()
    assert d["total_harvested_w"] == pytest.approx(res.total_harvested, rel=0, abs=0)
    if overrides == IDEAL_MOTOR:
        # ideal motor (η_v = η_m = 1, k_t = k_e): absorbed hydraulic power = (R_e + R_in) I²
        np.testing.assert_allclose(res.motor_loss, 0.0, rtol=0, atol=1e-9 * res.total_harvested)
        assert cats["tyre_damping"] == 0.0


def test_accumulator_shunt_power_is_valve_dissipation():
    hiirs, _ = build()
    f = FrequencyGrid.from_band((0.5, 50.0), 400).f
    psd = input_psd_matrix(ROAD, IsotropicCoherence(1.8, 1.0), SPEED, f)
    resp = frequency_response(hiirs, 2j * np.pi * f)
    sp = power_spectra(hiirs, f, psd, resp)
    for k, sh in enumerate(hiirs.network.shunts):
        q = resp.shunt_flow[:, k, :]
        r_q2 = sh.element.valve_resistance * np.einsum("fj,fjk,fk->f", q.conj(), psd, q).real
        np.testing.assert_allclose(sp.shunt[:, k], r_q2, rtol=1e-9, atol=0)


def test_harvested_power_against_scalar_reference():
    """Per-frequency loop: dense solve of the augmented system, hand-built 2x2 PSD."""
    hiirs, _ = build()
    band = (0.5, 50.0)
    f = FrequencyGrid.from_band(band, 300).f
    res = mean_power(power_spectra(hiirs, f, input_psd_matrix(
        ROAD, IsotropicCoherence(1.8, 1.0), SPEED, f)), band)
    net = hiirs.network
    mech = hiirs.mechanics
    n = mech.n_dof
    c_road = 256e-8  # class C, m
    track = 1.8
    dens = np.zeros((f.size, 2))
    motors = [(k, b) for k, b in enumerate(net.branches) if b.element.TYPE.energy_category == "motor_hydraulic"]
    assert len(motors) == 2
    for i, fi in enumerate(f):
        s = 2j * math.pi * fi
        a = hiirs.augmented_matrix(np.array(s))
        rhs = np.zeros((a.shape[0], 2), dtype=complex)
        rhs[:n] = mech.road_stiffness + s * mech.road_damping
        x = np.linalg.solve(a, rhs)
        s_d = c_road * SPEED / fi ** 2
        xx = 2 * math.pi * track * fi / SPEED
        s_x = xx * special.k1(xx) * s_d
        for m, (k, b) in enumerate(motors):
            t = b.element.transfer(np.array(s))
            p_in = x[n + net.node_index(b.inlet)]
            p_out = x[n + net.node_index(b.outlet)]
            q = (p_out - t[0, 0] * p_in) / t[0, 1]
            quad = 0.0
            for j in range(2):
                for l in range(2):
                    sjl = s_d if j == l else s_x
                    quad += (np.conj(q[j]) * sjl * q[l]).real
            el = b.element
            gain = 2 * math.pi * el.volumetric_efficiency / el.displacement * el.speed_constant / (
                el.load_resistance + el.internal_resistance)
            dens[i, m] = el.load_resistance * gain ** 2 * quad
    ref = np.trapezoid(dens, f, axis=0)
    np.testing.assert_allclose(res.harvested, ref, rtol=1e-9, atol=0)


def test_motor_response_relations():
    hiirs, _ = build("components.motor.volumetric_efficiency=0.9", "components.motor.total_efficiency=0.72")
    f = np.geomspace(0.5, 50, 50)
    s = 2j * np.pi * f
    resp = frequency_response(hiirs, s)
    mr = motor_response(hiirs, resp)
    assert mr.flow.shape == (50, 2, 2)
    assert mr.names == ("a.6", "b.6")
    el = mr.motors[0]
    z = el.impedance(s)[:, None, None]
    np.testing.assert_allclose(mr.pressure_drop, z * mr.flow, rtol=1e-9, atol=0)
    np.testing.assert_allclose(mr.outlet_flow, 0.9 * mr.flow, rtol=1e-9, atol=0)
    np.testing.assert_allclose(mr.current, el.speed_to_current * mr.speed, rtol=1e-12, atol=0)
    np.testing.assert_allclose(mr.emf, mr.current * (el.load_resistance + el.internal_resistance),
                               rtol=1e-12, atol=0)
    np.testing.assert_allclose(mr.torque, 0.25 * mr.current, rtol=1e-12, atol=0)
    assert not mr.flow.flags.writeable
    # anti-roll layout: the two motors see mirror-image inputs
    np.testing.assert_allclose(mr.flow[:, 0, 0], mr.flow[:, 1, 1], rtol=1e-9, atol=0)


def test_errors():
    hiirs, trad = build()
    with pytest.raises(ModelError):
        motor_response(trad, frequency_response(trad, 2j * np.pi * np.array([1.0])))
    with pytest.raises(ConfigError):
        road_mean_power(hiirs, ROAD, Independent(), SPEED, band=(5.0, 1.0))
    f = FrequencyGrid.from_band((1.0, 10.0), 10).f
    with pytest.raises(ConfigError, match="band"):  # a band outside the grid
        mean_power(power_spectra(hiirs, f, input_psd_matrix(ROAD, Independent(), SPEED, f)),
                   (0.5, 10.0))


def test_power_result_mappings_are_read_only():
    from hiirs.config import build_system, load_config
    from hiirs.energy import road_mean_power
    from hiirs.road import IsotropicCoherence, RoadSpectrum

    r = road_mean_power(build_system(load_config()), RoadSpectrum.iso8608("C"),
                        IsotropicCoherence(1.8, 1.0), 20.0, FrequencyGrid.log(0.5, 50.0, 200))
    for mapping in (r.branch, r.shunt, r.categories):
        with pytest.raises(TypeError):
            mapping["x"] = 1.0


def test_batched_system_matches_each_design():
    """A design axis (two tyre dampings) gives, design by design, the one-design powers."""
    import dataclasses

    from hiirs.system.coupled import CoupledSystem

    one, _ = build()
    two, _ = build("vehicle.left.tyre_damping=300.0", "vehicle.right.tyre_damping=200.0")
    fields = ("mass", "damping", "stiffness", "road_stiffness", "road_damping")
    mech = dataclasses.replace(one.mechanics, **{k: np.stack([getattr(one.mechanics, k),
                                                               getattr(two.mechanics, k)]) for k in fields})
    batch = CoupledSystem(mech, one.network, one.chambers)
    f = FrequencyGrid.from_band((0.5, 50.0), 300).f
    psd = input_psd_matrix(ROAD, IsotropicCoherence(1.8, 1.0), SPEED, f)
    sp = power_spectra(batch, f, psd)
    assert sp.design_shape == (2,) and sp.branch.shape == (300, 2, len(one.network.branches))
    res = mean_power(sp)
    assert res.harvested.shape == (2, 2) and res.total_harvested.shape == (2,)
    for k, system in enumerate((one, two)):
        ref = mean_power(power_spectra(system, f, psd))
        np.testing.assert_allclose(res.harvested[k], ref.harvested, rtol=1e-10, atol=0)
        for name, value in ref.categories.items():
            assert res.categories[name][k] == pytest.approx(value, rel=1e-10, abs=1e-12 * ref.total_input)
    bal = energy_balance(sp)
    assert np.all(bal.integrated_relative_error < 1e-6)


def test_several_speeds_share_one_response_and_equal_each_speed_alone():
    """road_mean_powers: the results of road_mean_power at each speed, bit for bit."""
    from hiirs.energy import road_mean_powers

    system = build_system(load_config("paper"))
    spec = RoadSpectrum.iso8608("C")
    coh = IsotropicCoherence(1.5, spec.waviness)
    grid = FrequencyGrid.from_band((0.5, 50.0), 200)
    speeds = [10.0, 20.0, 30.0]
    together = [r.to_dict() for r in road_mean_powers(system, spec, coh, speeds, grid)]
    alone = [road_mean_power(system, spec, coh, v, grid).to_dict() for v in speeds]
    assert together == alone
    assert together[0]["total_harvested_w"] != together[2]["total_harvested_w"]


@pytest.mark.parametrize("shape", [(30, 2), (30, 4, 2), (30, 5, 3, 4), (1, 6, 2)])
def test_cross_density_is_the_quadratic_form(shape):
    """The batched product equals Re Σ_jk conj(a_j) S_jk b_k summed by loops, with the
    transfer functions broadcast against each other and against the frequencies."""
    rng = np.random.default_rng(len(shape))
    r = shape[-1]
    ha = rng.normal(size=shape) + 1j * rng.normal(size=shape)
    hb = rng.normal(size=shape[-1:]) + 1j * rng.normal(size=shape[-1:])  # broadcast
    s = rng.normal(size=(30, r, r)) + 1j * rng.normal(size=(30, r, r))
    s = s @ np.conj(np.swapaxes(s, -1, -2))
    got = cross_density(ha, hb, s)
    a, b = np.broadcast_arrays(ha, hb)
    a, b = np.broadcast_to(a, (30,) + a.shape[1:]), np.broadcast_to(b, (30,) + b.shape[1:])
    want = np.zeros(a.shape[:-1])
    for j in range(r):
        for k in range(r):
            want += (np.conj(a[..., j]) * s.reshape((30,) + (1,) * (a.ndim - 2) + (r, r))[..., j, k] * b[..., k]).real
    np.testing.assert_allclose(got, want, rtol=1e-13, atol=1e-13 * np.abs(want).max())
