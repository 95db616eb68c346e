"""Acceptance tests of the coupled system (paper Eqs. 8–10 and 41–43, erratum 5)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hiirs.config import build_system, load_config
from hiirs.errors import ModelError
from hiirs.network import Network
from hiirs.system import Chamber, CoupledSystem, frequency_response
from reference.scalar_core import (SIGMA, dense_node_pressures, dense_port_admittance, paper_d1,
                                   paper_d2, paper_dynamic_stiffness, paper_leakage, paper_mck)

CHAMBER_ORDER = ("left_upper", "left_lower", "right_upper", "right_lower")  # paper 1..4
S_POINTS = np.concatenate([2j * np.pi * np.array([0.3, 1.49, 2.18, 5.0, 8.4, 20.0, 50.0]),
                           [-3.8 + 8.6j, -25.0 + 48.0j, 4.0 - 30.0j]])


@pytest.fixture(scope="module")
def cfg():
    return load_config()


@pytest.fixture(scope="module")
def system(cfg):
    return build_system(cfg)


def _paper_matrices(cfg):
    car = cfg.vehicle
    lf, rt = car.left, car.right
    m, c, k = paper_mck(lf.unsprung_mass, rt.unsprung_mass, car.sprung_mass, car.roll_inertia,
                        lf.spring_stiffness, rt.spring_stiffness, lf.tyre_stiffness,
                        rt.tyre_stiffness, lf.tyre_damping, rt.tyre_damping,
                        lf.half_track, rt.half_track)
    areas = [cfg.cylinder("left").upper_area, cfg.cylinder("left").lower_area,
             cfg.cylinder("right").upper_area, cfg.cylinder("right").lower_area]
    return m, c, k, areas, lf.half_track, rt.half_track


def _port_admittance_in_chamber_order(network, s):
    y = dense_port_admittance(network, s)
    idx = [network.ports.index(p) for p in CHAMBER_ORDER]
    return y[np.ix_(idx, idx)]


def _rel(a, b):
    return np.linalg.norm(a - b) / np.linalg.norm(b)


def test_erratum5_d1_from_d2():
    d1, d2 = paper_d1(0.9, 0.8), paper_d2(0.9, 0.8)
    assert_allclose(d1.T, np.diag([-1.0, 1.0, -1.0, 1.0]) @ d2, rtol=0, atol=0)


def test_displacement_map_is_sigma_a_d2(cfg, system):
    m, c, k, areas, bl, br = _paper_matrices(cfg)
    w = system.displacement_map
    idx = [cfg.network.ports.index(p) for p in CHAMBER_ORDER]
    assert_allclose(w[idx], SIGMA @ np.diag(areas) @ paper_d2(bl, br), rtol=1e-15, atol=0)


def test_dynamic_stiffness_equals_scalar_eq10(cfg, system):
    m, c, k, areas, bl, br = _paper_matrices(cfg)
    b = system.dynamic_stiffness(S_POINTS)
    for n, s in enumerate(S_POINTS):
        ref = paper_dynamic_stiffness(s, m, c, k, areas, bl, br,
                                      _port_admittance_in_chamber_order(cfg.network, s))
        assert _rel(b[n], ref) <= 1e-10, (s, _rel(b[n], ref))


def test_dynamic_stiffness_with_leakage_as_eq6_matrix(cfg, system):
    """The circuit without the piston-leak branches plus the R of Eq. 6, E = (Z⁻¹ − R)⁻¹."""
    net = cfg.network
    tight = Network(net.ports, net.nodes,
                    tuple(b for b in net.branches if not b.name.startswith("leak_")),
                    net.shunts, net.aliases)
    assert len(tight.branches) == len(net.branches) - 2
    m, c, k, areas, bl, br = _paper_matrices(cfg)
    r = paper_leakage(cfg.cylinder("left").leakage_resistance,
                      cfg.cylinder("right").leakage_resistance)
    b = system.dynamic_stiffness(S_POINTS)
    for n, s in enumerate(S_POINTS):
        ref = paper_dynamic_stiffness(s, m, c, k, areas, bl, br,
                                      _port_admittance_in_chamber_order(tight, s), leakage=r)
        assert _rel(b[n], ref) <= 1e-10, (s, _rel(b[n], ref))


def test_augmented_determinant(cfg, system):
    n = system.mechanics.n_dof
    aug = system.augmented_matrix(S_POINTS)
    b = system.dynamic_stiffness(S_POINTS)
    npt = len(cfg.network.ports)
    for k, s in enumerate(S_POINTS):
        sa, la = np.linalg.slogdet(aug[k])
        sh, lh = np.linalg.slogdet(aug[k, n:, n:])  # the hydraulic (nodal) block
        sb, lb = np.linalg.slogdet(b[k])
        ratio = sa / (sh * sb) * np.exp(la - lh - lb)
        assert_allclose(ratio, 1.0, rtol=1e-9, atol=0)
        # the nodal block factors into the internal block and the port admittance
        si, li = np.linalg.slogdet(aug[k, n + npt:, n + npt:])
        yp = dense_port_admittance(cfg.network, s)
        sp, lp = np.linalg.slogdet(yp)
        assert_allclose(sh / (si * sp) * np.exp(lh - li - lp), 1.0, rtol=1e-9, atol=0)


def test_frequency_response_equals_scalar_loop(cfg, system):
    m, c, k, areas, bl, br = _paper_matrices(cfg)
    lf, rt = cfg.vehicle.left, cfg.vehicle.right
    resp = frequency_response(system, S_POINTS)
    idx = [cfg.network.ports.index(p) for p in CHAMBER_ORDER]
    for n, s in enumerate(S_POINTS):
        y = _port_admittance_in_chamber_order(cfg.network, s)
        bmat = paper_dynamic_stiffness(s, m, c, k, areas, bl, br, y)
        f = np.zeros((4, 2), dtype=complex)
        f[0, 0] = lf.tyre_stiffness + s * lf.tyre_damping
        f[1, 1] = rt.tyre_stiffness + s * rt.tyre_damping
        h = np.linalg.solve(bmat, f)  # Eq. 43
        assert _rel(resp.displacement[n], h) <= 1e-10
        # Eq. 8: P = s E A D2 Y, E = Z (no separate leakage: it is inside the circuit)
        e = np.linalg.inv(SIGMA @ y)
        p = s * e @ np.diag(areas) @ paper_d2(bl, br) @ h
        for j, port in enumerate(CHAMBER_ORDER):
            assert _rel(resp.pressure(port)[n], p[j]) <= 1e-9
            assert_allclose(resp.node_pressure[n, idx[j]], resp.pressure(port)[n], rtol=0, atol=0)
        # every internal node from a dense solve given the chamber pressures
        p_ports = np.zeros((4, 2), dtype=complex)
        p_ports[idx] = p
        for road in range(2):
            ref = dense_node_pressures(cfg.network, s, p_ports[:, road])
            assert_allclose(resp.node_pressure[n, :, road], ref, rtol=0,
                            atol=1e-9 * np.abs(ref).max())


def test_chamber_flows_balance_at_ports(cfg, system):
    """The flow a chamber pushes out, σ A s (g·y), leaves through the branches at its port."""
    resp = frequency_response(system, S_POINTS)
    w = system.displacement_map
    injected = S_POINTS[:, None, None] * (w @ resp.displacement)
    net = cfg.network
    out = np.zeros_like(injected)
    for kb, br in enumerate(net.branches):
        if br.inlet in net.ports:
            out[:, net.ports.index(br.inlet)] += resp.branch_inlet_flow[:, kb]
        if br.outlet in net.ports:
            out[:, net.ports.index(br.outlet)] -= resp.branch_outlet_flow[:, kb]
    for ks, sh in enumerate(net.shunts):
        if sh.node in net.ports:
            out[:, net.ports.index(sh.node)] += resp.shunt_flow[:, ks]
    scale = np.abs(injected).max(axis=1, keepdims=True)
    assert_allclose(out / scale, injected / scale, rtol=0, atol=1e-9)


def test_vectorised_response_equals_one_frequency_at_a_time(system):
    s = 2j * np.pi * np.geomspace(0.2, 60.0, 25)
    full = frequency_response(system, s)
    for n, x in enumerate(s):
        one = frequency_response(system, x)
        assert_allclose(one.displacement[0], full.displacement[n], rtol=1e-12, atol=0)
        assert_allclose(one.node_pressure[0], full.node_pressure[n], rtol=1e-12,
                        atol=1e-12 * np.abs(full.node_pressure[n]).max())


def test_traditional_system_has_no_hydraulics(cfg):
    from hiirs.config import build_traditional
    trad = build_traditional(cfg)
    r = frequency_response(trad, S_POINTS)
    assert r.node_pressure.shape == (S_POINTS.size, 0, 2)
    assert_allclose(trad.hydraulic_damping(S_POINTS), 0.0, rtol=0, atol=0)


def test_coupled_system_validation(cfg, system):
    with pytest.raises(ModelError, match="ports"):
        CoupledSystem(system.mechanics, cfg.network, cfg.chambers[:3])
    with pytest.raises(ModelError, match="without a network"):
        CoupledSystem(system.mechanics, None, cfg.chambers)
    with pytest.raises(ModelError, match="area"):
        Chamber("left_upper", "left", 0.0, 1)
    with pytest.raises(ModelError, match="orientation"):
        Chamber("left_upper", "left", 1e-3, 0)


@pytest.mark.parametrize("bad", [np.nan, np.inf, complex(0.0, np.nan)])
def test_frequencies_that_are_not_finite_are_refused(system, bad):
    s = 2j * np.pi * np.array([1.0, 2.0, 3.0], dtype=complex)
    s[1] = bad
    with pytest.raises(ModelError, match=r"^s: .*expected finite complex frequencies"):
        frequency_response(system, s)
    with pytest.raises(ModelError, match="s: shape"):
        frequency_response(system, s.reshape(1, 3))
