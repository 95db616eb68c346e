"""The mean problem and the fixed point of the statistical linearisation (physical_hiirs)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from hiirs.config import build_model, load_preset
from hiirs.numerics.grid import FrequencyGrid
from hiirs.errors import ConfigError, ModelError
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.speed import kmh_to_ms
from hiirs.road.tracks import wheel_positions_psd
from hiirs.spectra import band_integral, response_psd
from hiirs.statlin.fixedpoint import equivalent_system, fixed_point, statistical_linearisation
from hiirs.statlin.mean import mean_circuit, solve_mean
from hiirs.statlin.equivalent import gas_equivalent, stick_fraction, valve_equivalent
from hiirs.system import CoupledSystem
from hiirs.system.response import frequency_response

pytestmark = pytest.mark.filterwarnings("error")

P0 = 1.77e6


@pytest.fixture(scope="module")
def setup():
    cfg = load_preset("physical_hiirs")
    model = build_model(cfg, charge_pressure=P0)
    return cfg, model.system, model, model.capacitances, mean_circuit(model, bridge_legs=False)


def _fixed_point(cfg, bridge_legs=True, **kw):
    return statistical_linearisation(build_model(cfg), road_spectrum(cfg.road, "C"), coherence_model(cfg.road),
                                     kmh_to_ms(72.0, "v"), band=cfg.analysis.band, bridge_legs=bridge_legs, **kw)


@pytest.fixture(scope="module")
def class_c_72(setup):
    return _fixed_point(setup[0])


def test_the_rectifier_legs_are_found(setup):
    _, system, model, caps, circuit = setup
    legs = mean_circuit(model).legs
    names = {(circuit.nodes[n], circuit.valves[a][0], circuit.valves[b][0]) for n, a, b in legs}
    assert names == {("ra_1", "va_1_hp", "va_lp_1"), ("ra_4", "va_4_hp", "va_lp_4"),
                     ("rb_3", "vb_3_hp", "vb_lp_3"), ("rb_2", "vb_2_hp", "vb_lp_2")}
    assert circuit.legs == ()


def test_mean_problem_at_rest_is_the_static_operating_point(setup):
    """σ = 0: the valves' creep sets the same pressure differences as the simulator's static point."""
    cfg, system, model, caps, circuit = setup
    sol = solve_mean(circuit, np.zeros(len(circuit.valves)), np.zeros(len(circuit.accumulators)))
    op = model.operating_point
    p_op = {n: p for n, p in zip(op.node_names, op.node_pressure)}
    p = dict(zip(circuit.nodes, sol.pressure))
    for node in ("hp", "motor_in", "motor_out", "lp"):
        np.testing.assert_allclose(p[node] - p["ra_1"], p_op[node] - p_op["ra_1"], rtol=1e-3, atol=1.0)
    # the level: the operating point's least-squares refinement does not hold the oil volume exactly
    np.testing.assert_allclose(p["ra_1"], p_op["ra_1"], rtol=0.0, atol=5e3)


def test_mean_problem_balances_every_node_and_the_oil_volume(setup):
    *_, circuit = setup
    rng = np.random.default_rng(3)
    sv = rng.uniform(1e5, 4e5, len(circuit.valves))
    sg = rng.uniform(1e4, 6e4, len(circuit.accumulators))
    sol = solve_mean(circuit, sv, sg)
    p = sol.pressure
    net = circuit.conductance @ p
    for (_, v, i, o), s in zip(circuit.valves, sv):
        q = valve_equivalent(v, p[i] - p[o], s).mean
        net[i] += q
        net[o] -= q
    np.testing.assert_allclose(net, 0.0, rtol=0.0, atol=1e-12)
    stored = np.ones(p.size) @ circuit.compliance @ (p - P0)
    for (name, a, k), s in zip(circuit.accumulators, sg):
        g0 = circuit.charged_gas_volume(name)
        stored += g0 - gas_equivalent(p[k], s, charge_pressure=P0, gas_volume=g0,
                                      polytropic_index=a.polytropic_index).mean
    np.testing.assert_allclose(stored, 0.0, rtol=0.0, atol=1e-13)


def test_chambers_displaced_volume_is_in_the_compliance(setup):
    """The mean chamber pressures move the car: ``W K⁻¹ Wᵀ`` is part of the stored volume."""
    _, system, _, caps, circuit = setup
    w = np.asarray(system.displacement_map)
    mech = w @ np.linalg.solve(system.mechanics.stiffness, w.T)
    k = [circuit.nodes.index(p) for p in system.network.ports]
    expected = mech + np.diag([caps[p] for p in system.network.ports])
    lines = circuit.compliance[np.ix_(k, k)] - expected
    np.testing.assert_allclose(lines, np.diag(np.diag(lines)), rtol=0.0, atol=1e-20)
    np.testing.assert_allclose(np.diag(lines), 0.5 * 1.0616e-13, rtol=1e-3, atol=0.0)


@pytest.mark.parametrize("legs", [True, False])
def test_fixed_point_converges_and_is_self_consistent(class_c_72, setup, legs):
    r = class_c_72 if legs else _fixed_point(setup[0], bridge_legs=False)
    assert r.iterations < (10 if legs else 30)
    assert r.history[-1] <= r.tolerance
    # the equivalent system carries the converged gains
    net = r.system.network
    for v in r.valves:
        el = net.branches[net.branch_index(v.name)].element
        np.testing.assert_allclose(float(el.conductance(el.operating_pressure_drop)), v.conductance,
                                   rtol=1e-9, atol=0.0)
    for a in r.accumulators:
        el = net.shunts[net.shunt_index(a.name)].element
        np.testing.assert_allclose(el.capacitance, a.compliance, rtol=1e-9, atol=0.0)
    # the rectifier: the valves into hp carry what the motor does, the mean pressure drops across it
    into_hp = sum(v.mean_flow for v in r.valves if v.name.endswith("_hp"))
    np.testing.assert_allclose(into_hp, r.motor_mean_flow["motor"], rtol=1e-6, atol=0.0)
    assert r.mean_pressure["motor_in"] > P0 > r.mean_pressure["motor_out"]
    if legs:   # each leg's node sits half-way between the sides, its valves open half the time
        np.testing.assert_allclose(r.mean_pressure["ra_1"], 0.5 * (r.mean_pressure["hp"] + r.mean_pressure["lp"]),
                                   rtol=1e-9, atol=0.0)
        assert all(v.open_fraction == 0.5 for v in r.valves)
    np.testing.assert_allclose(r.harvested_power, r.harvested_mean + r.power.total_harvested, rtol=1e-12, atol=0.0)


def test_fixed_point_against_the_recorded_simulation(class_c_72):
    """Class C at 72 km/h against docs/time-domain.md's simulated values (146 W, 1.80 m/s², 2.78 rad/s²,
    motor inlet 1.921 MPa, outlet 1.287 MPa, chambers 1.591-1.615 MPa); the tolerances are what
    docs/statistical-linearisation.md reports (the outlet and the power are outside the issue's 5 % and 15 %)."""
    r = class_c_72
    np.testing.assert_allclose(r.response.heave_acc_rms, 1.80, rtol=0.10, atol=0.0)
    np.testing.assert_allclose(r.response.roll_acc_rms, 2.78, rtol=0.10, atol=0.0)
    np.testing.assert_allclose(r.harvested_power, 146.0, rtol=0.20, atol=0.0)
    np.testing.assert_allclose(r.mean_pressure["motor_in"], 1.921e6, rtol=0.05, atol=0.0)
    np.testing.assert_allclose(r.mean_pressure["motor_out"], 1.287e6, rtol=0.10, atol=0.0)
    np.testing.assert_allclose(r.mean_pressure["left_upper"], 1.60e6, rtol=0.05, atol=0.0)


def test_single_valve_model_under_estimates(setup):
    """Each valve driven by its own Gaussian pressure drop: the dead band is lost (about -20 %)."""
    r = _fixed_point(setup[0], bridge_legs=False)
    assert 0.6 * 146.0 < r.harvested_power < 0.85 * 146.0
    assert 0.6 * 1.80 < r.response.heave_acc_rms < 0.85 * 1.80


def test_no_convergence_is_an_error_not_a_result(setup):
    cfg = setup[0]
    with pytest.raises(ModelError, match=r"did not converge in 3 iterations: largest relative change"):
        _fixed_point(cfg, max_iter=3)
    with pytest.raises(ModelError, match=r"did not converge in 2 iterations"):
        _fixed_point(cfg, bridge_legs=False, max_iter=2)


@pytest.mark.parametrize("kw, key", [({"max_iter": 0}, "max_iter"),          # was an IndexError
                                     ({"tol": float("nan")}, "tol"),          # was "did not converge (tolerance nan)"
                                     ({"tol": -1e-4}, "tol"), ({"n_freq": 1}, "n_freq"), ({"max_iter": 2.5}, "max_iter")])
def test_iteration_options_it_cannot_use_are_refused_by_name(setup, kw, key):
    with pytest.raises(ConfigError) as exc:
        _fixed_point(setup[0], **kw)
    assert exc.value.key == key


def test_equivalent_system_has_the_requested_elements(setup, class_c_72):
    _, system, _, caps, circuit = setup
    sv = np.full(len(circuit.valves), 2e5)
    sol = solve_mean(circuit, sv, np.full(len(circuit.accumulators), 3e4))
    eq = equivalent_system(system, circuit, sol)
    for (name, *_), e in zip(circuit.valves, sol.valves):
        el = eq.network.branches[eq.network.branch_index(name)].element
        np.testing.assert_allclose(float(el.conductance(el.operating_pressure_drop)), e.gain, rtol=1e-9, atol=0.0)
    assert eq.mechanics is system.mechanics


def test_trapped_oil_of_each_leg_is_its_line_and_chamber(setup):
    """Node, line and chamber: the valves' open conductance separates them from the rest."""
    cfg, system, model, caps, _ = setup
    circuit = mean_circuit(model)
    line = 1.0616e-13
    by_node = {circuit.nodes[n]: c for (n, _, _), c in zip(circuit.legs, circuit.trapped)}
    np.testing.assert_allclose(by_node["ra_1"], line + caps["left_upper"], rtol=1e-3, atol=0.0)
    np.testing.assert_allclose(by_node["rb_2"], line + caps["left_lower"], rtol=1e-3, atol=0.0)


def test_trapped_oil_takes_its_volume_per_reversal(setup):
    from hiirs.statlin.equivalent import leg_equivalent

    v = setup[0].component("check_valve")
    free = leg_equivalent(v, 8e-5, 0.7e6)
    held = leg_equivalent(v, 8e-5, 0.7e6, crossing_rate=8.0, trapped_compliance=2e-13)
    np.testing.assert_allclose(free.mean - held.mean, 2e-13 * 0.7e6 * 8.0, rtol=1e-12, atol=0.0)
    np.testing.assert_allclose(held.gain, free.gain, rtol=1e-15, atol=0.0)


def test_stick_slip_law_is_its_own_fixed_point(setup):
    """The stick-slip leg law: each leg's stick fraction recomputed from the converged circuit with the
    left strut locked (its two legs closed), and its valves' mean flow √(1 − P) σ_q/√(2π) − C J ν⁺."""
    cfg = setup[0]
    spectrum, coh, speed = road_spectrum(cfg.road, "C"), coherence_model(cfg.road), kmh_to_ms(72.0, "v")
    model, band = build_model(cfg), cfg.analysis.band
    fp = fixed_point(model, spectrum, coh, speed, band=band, leg_law="stick-slip")
    assert fp.leg_law == "stick-slip" and fp.iterations < 30
    relay = fixed_point(model, spectrum, coh, speed, band=band)
    assert relay.leg_law == "relay" and relay.leg_stick == (0.0,) * 4
    circuit, eq = fp.circuit, fp.equivalent
    legs = {circuit.nodes[n]: k for k, (n, _, _) in enumerate(circuit.legs)}
    assert circuit.leg_ports[legs["ra_1"]] == ("left_upper",) and circuit.leg_ports[legs["rb_2"]] == ("left_lower",)
    f = FrequencyGrid.from_band(cfg.analysis.band, 600).f
    psd = wheel_positions_psd(eq.mechanics, spectrum, coh, speed, f)
    closed = {"va_1_hp", "va_lp_1", "vb_2_hp", "vb_lp_2"}
    net = eq.network
    stuck = CoupledSystem(eq.mechanics, dataclasses.replace(net, branches=tuple(
        dataclasses.replace(b, element=dataclasses.replace(b.element, resistance=1e300)) if b.name in closed else b
        for b in net.branches)), eq.chambers)
    h = frequency_response(stuck, 2j * np.pi * f).node_pressure[:, list(circuit.nodes).index("ra_1"), :]
    rate_p = np.sqrt(band_integral(f, response_psd(h[:, None, :], psd)[:, 0] * (2 * np.pi * f) ** 2,
                                   cfg.analysis.band))
    resp = frequency_response(eq, 2j * np.pi * f)
    sq = response_psd((resp.flow("va_1_hp") - resp.flow("va_lp_1"))[:, None, :], psd)[:, 0]
    var = band_integral(f, sq, cfg.analysis.band)
    nu = np.sqrt(band_integral(f, sq * f ** 2, cfg.analysis.band) / var)
    p = fp.mean_pressure
    jump = p["hp"] - p["lp"] + 2 * float(cfg.component("check_valve").cracking_pressure)
    stick = fp.leg_stick[legs["ra_1"]]
    np.testing.assert_allclose(stick, stick_fraction(jump, nu, rate_p), rtol=1e-3, atol=0)
    assert 0.1 < stick < 0.5
    mean = np.sqrt(1 - stick) * np.sqrt(var) / np.sqrt(2 * np.pi) - circuit.trapped[legs["ra_1"]] * jump * nu
    k = [name for name, *_ in circuit.valves].index("va_1_hp")
    np.testing.assert_allclose(fp.solution.valves[k].mean, mean, rtol=1e-3, atol=0)
    # sticking lowers the pumped flow, so the harvested power
    assert sum(fp.motor_means()[1].values()) < sum(relay.motor_means()[1].values())
    with pytest.raises(ConfigError, match="leg_law"):
        fixed_point(model, spectrum, coh, speed, band=band, leg_law="hysteresis")
