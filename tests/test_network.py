"""Acceptance tests of the network solver (Kron reduction, erratum 4)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from hiirs.elements import Accumulator, Fluid, MotorGenerator, Pipeline, Resistance, shunt_transfer
from hiirs.errors import NetworkError
from hiirs.network import Branch, Network, Shunt, admittance_parameters, chain, solve_network
from hiirs.network.solve import nodal_admittance
from reference.scalar_core import (dense_node_pressures, dense_nodal, dense_port_admittance,
                                   product_y_parameters_mp, y_parameters)

OIL = Fluid(870.0, 0.05, 1.4e9)
LINE = Pipeline(1.0, 0.016, OIL, 0.002, 2e11)
VALVE = Resistance(5e8)
HA = Accumulator(0.8e6, 4e-4, 1.0e6, 1.4, 3e8)
LA = Accumulator(0.1e6, 4e-4, 0.2e6, 1.4, 3e8)


def motor(eta_v=0.95, eta_m=0.9):
    return MotorGenerator(10e-6, 5e-4, 0.25, 0.25, 10.0, 0.6, eta_v, eta_m, "drain", "paper")


def paper_segments(eta_v=0.95):
    return [LINE, VALVE, LINE, HA, LINE, motor(eta_v), LINE, LA, LINE, VALVE, LINE]


JW = 2j * np.pi * np.geomspace(0.05, 200.0, 120)


def test_one_resistor_between_two_chambers():
    r = 5e8
    net = Network(("c1", "c2"), (), (Branch("v", Resistance(r), "c1", "c2"),))
    sol = solve_network(net, JW)
    assert_allclose(sol.port_admittance,
                    np.broadcast_to([[1 / r, -1 / r], [-1 / r, 1 / r]], JW.shape + (2, 2)),
                    rtol=1e-14, atol=0)
    p = np.broadcast_to(np.array([3e5, 1e5]), JW.shape + (2,))
    q_in, q_out = sol.branch_flows(sol.node_pressures(p))
    assert_allclose(q_in[:, 0], (3e5 - 1e5) / r, rtol=1e-14, atol=0)
    assert_allclose(q_out[:, 0], (3e5 - 1e5) / r, rtol=1e-14, atol=0)
    injected = np.einsum("...ij,...j->...i", sol.port_admittance, p)
    assert_allclose(injected, np.broadcast_to([2e5 / r, -2e5 / r], p.shape), rtol=1e-14, atol=0)


def test_admittance_parameters_of_resistor_and_motor():
    yii, yio, yoi, yoo = admittance_parameters(Resistance(2.0).transfer(1j))
    assert_allclose([yii, yio, yoi, yoo], [0.5, -0.5, -0.5, 0.5], rtol=1e-15, atol=0)
    m = motor()
    t = m.transfer(JW)
    z = m.impedance(JW)
    got = np.array(admittance_parameters(t))
    assert_allclose(got, np.array([1 / z, -1 / z, -0.95 / z, 0.95 / z]), rtol=1e-14, atol=0)


def _chain_network(segments):
    nodes, branches, shunts, aliases = chain("a", "in", "out", segments)
    return Network(("in", "out"), nodes, branches, shunts, aliases)


def _segment_matrices(segments, s):
    return [seg.transfer(s) if hasattr(seg, "transfer") else shunt_transfer(seg.admittance(s))
            for seg in segments]


@pytest.mark.parametrize("eta_v", [0.95, 1.0])
def test_chain_equals_product_of_transfer_matrices(eta_v):
    segs = paper_segments(eta_v)
    assert len(segs) == 11
    net = _chain_network(segs)
    s = np.concatenate([JW, [-2.0 + 30j, 5.0 - 80j]])
    yp = solve_network(net, s).port_admittance
    mats = _segment_matrices(segs, s)
    for k in range(s.size):
        ref = product_y_parameters_mp([m[k] for m in mats])
        err = np.linalg.norm(yp[k] - ref) / np.linalg.norm(ref)
        assert err <= 1e-12, (s[k], err)
    # the double-precision product agrees to the digits it keeps
    t = np.broadcast_to(np.eye(2, dtype=complex), s.shape + (2, 2))
    for m in mats:
        t = m @ t
    for k in range(s.size):
        ref = y_parameters(t[k])
        assert np.linalg.norm(yp[k] - ref) / np.linalg.norm(ref) <= 1e-10


def test_chain_node_names_follow_the_paper():
    nodes, branches, shunts, aliases = chain("a", "in", "out", paper_segments())
    assert [b.name for b in branches] == ["a.1", "a.2", "a.3", "a.5", "a.6", "a.7", "a.9",
                                          "a.10", "a.11"]
    assert [(sh.name, sh.node) for sh in shunts] == [("a.4", "a.x4"), ("a.8", "a.x8")]
    assert dict(aliases)["a.x5"] == "a.x4"
    assert dict(aliases)["a.x9"] == "a.x8"
    assert branches[4].inlet == "a.x6"  # the motor inlet is node X6 (Eq. 57)
    assert branches[-1].outlet == "out"


def _paper_network(eta_v=1.0):
    na, ba, sa, aa = chain("a", "c1", "c4", paper_segments(eta_v))
    nb, bb, sb, ab = chain("b", "c3", "c2", paper_segments(eta_v))
    leak = (Branch("leak_left", Resistance(1e12), "c1", "c2"),
            Branch("leak_right", Resistance(1e12), "c3", "c4"))
    return Network(("c1", "c2", "c3", "c4"), na + nb, ba + bb + leak, sa + sb, aa + ab)


def test_passive_network_has_positive_semidefinite_hermitian_part():
    net = _paper_network(eta_v=1.0)
    s = 2j * np.pi * np.geomspace(1e-3, 1e3, 400)
    yp = solve_network(net, s).port_admittance
    herm = 0.5 * (yp + np.conj(np.swapaxes(yp, -1, -2)))
    eig = np.linalg.eigvalsh(herm)
    norms = np.linalg.norm(yp, axis=(-2, -1), ord=2)
    assert np.all(eig >= -1e-12 * norms[:, None])


def test_node_pressures_and_branch_flows_conserve_flow():
    net = _paper_network(eta_v=0.95)
    s = np.concatenate([JW[::6], [-3.0 + 20j]])
    sol = solve_network(net, s)
    rng = np.random.default_rng(3)
    pp = rng.normal(size=s.shape + (4, 3)) + 1j * rng.normal(size=s.shape + (4, 3))
    p = sol.node_pressures(pp)
    assert p.shape == s.shape + (len(net.all_nodes), 3)
    assert_allclose(p[..., :4, :], pp, rtol=0, atol=0)
    q_in, q_out = sol.branch_flows(p)
    q_sh = sol.shunt_flows(p)
    idx = {n: k for k, n in enumerate(net.all_nodes)}
    balance = np.zeros(p.shape, dtype=complex)  # net flow into each node from the elements
    scale = np.zeros(p.shape)
    for k, b in enumerate(net.branches):
        balance[..., net.node_index(b.inlet), :] -= q_in[..., k, :]
        balance[..., net.node_index(b.outlet), :] += q_out[..., k, :]
        scale[..., net.node_index(b.inlet), :] += abs(q_in[..., k, :])
        scale[..., net.node_index(b.outlet), :] += abs(q_out[..., k, :])
    for k, sh in enumerate(net.shunts):
        balance[..., net.node_index(sh.node), :] -= q_sh[..., k, :]
        scale[..., net.node_index(sh.node), :] += abs(q_sh[..., k, :])
    internal = [idx[n] for n in net.nodes]
    assert_allclose(balance[..., internal, :] / scale[..., internal, :], 0.0, rtol=0, atol=1e-12)
    # at the ports the elements take exactly the injection Y_port p
    inj = sol.port_admittance @ pp
    assert_allclose(-balance[..., :4, :], inj, rtol=1e-9, atol=1e-12 * np.abs(inj).max())
    # against a dense solve of the full nodal admittance, injections only at the ports
    ynod = nodal_admittance(net, s)
    for k in range(s.size):
        rhs = np.zeros((len(net.all_nodes), 3), dtype=complex)
        rhs[:4] = inj[k]
        dense = np.linalg.solve(ynod[k], rhs)
        assert_allclose(p[k], dense, rtol=1e-9, atol=1e-9 * np.abs(dense).max())
        ref = dense_node_pressures(net, s[k], pp[k, :, 0])
        assert_allclose(p[k, :, 0], ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())
        assert_allclose(ynod[k], dense_nodal(net, s[k]), rtol=1e-13, atol=0)


def test_node_pressures_single_excitation_shape():
    net = _paper_network()
    sol = solve_network(net, JW[:5])
    p = sol.node_pressures(np.ones((5, 4)))
    assert p.shape == (5, len(net.all_nodes))
    assert sol.branch_flows(p)[0].shape == (5, len(net.branches))
    assert sol.shunt_flows(p).shape == (5, len(net.shunts))


R = Resistance(1e8)


@pytest.mark.parametrize("make, name", [
    (lambda: Network(("p",), ("x", "y"), (Branch("r", R, "p", "x"),)), "'y'"),
    (lambda: Network(("p",), ("x",), (Branch("r", R, "p", "q"),)), "'q'"),
    (lambda: Network(("p",), ("x",), (Branch("r", R, "p", "x"),), (Shunt("h", HA, "z"),)), "'z'"),
    (lambda: Network(("p",), ("x",), (Branch("r", R, "p", "x"), Branch("loop", R, "x", "x"))),
     "'loop'"),
    (lambda: Network(("p",), ("x",), (Branch("r", R, "p", "x"), Branch("r", R, "x", "p"))), "'r'"),
    (lambda: Network(("p",), ("p",), (Branch("r", R, "p", "p"),)), "'p'"),
    (lambda: Network(("p", "q"), ("x", "y"), (Branch("r", R, "p", "q"), Branch("s", R, "x", "y"))),
     "'x'"),
    (lambda: Network(("p",), ("x",), (Branch("r", R, "p", "x"),), (Shunt("r", HA, "x"),)), "'r'"),
    (lambda: Network(("p",), ("x",), (Branch("r", HA, "p", "x"),)), "'r'"),
], ids=["floating", "unknown-node", "unknown-shunt-node", "self-loop", "duplicate-branch",
        "duplicate-node", "island", "duplicate-element", "shunt-as-branch"])
def test_bad_networks_raise_network_error_naming_it(make, name):
    with pytest.raises(NetworkError, match=name):
        make()


def test_floating_node_with_only_a_shunt():
    with pytest.raises(NetworkError, match="'x'.*floating"):
        Network(("p", "q"), ("x",), (Branch("r", R, "p", "q"),), (Shunt("h", HA, "x"),))


# ------------------------------------------------------------------ random networks


@st.composite
def random_networks(draw):
    n_ports = draw(st.integers(1, 3))
    n_int = draw(st.integers(0, 5))
    names = [f"p{k}" for k in range(n_ports)] + [f"n{k}" for k in range(n_int)]
    resist = st.floats(1e6, 1e10).map(Resistance)
    branches = []
    # a random spanning tree joins every node to the ports
    for k in range(1, len(names)):
        j = draw(st.integers(0, k - 1))
        a, b = (names[j], names[k]) if draw(st.booleans()) else (names[k], names[j])
        branches.append(Branch(f"t{k}", draw(resist), a, b))
    for k in range(draw(st.integers(0 if len(names) > 1 else 1, 5))):
        i = draw(st.integers(0, len(names) - 1))
        j = draw(st.integers(0, len(names) - 1).filter(lambda x: x != i))
        el = draw(st.one_of(resist, st.just(motor()), st.just(LINE)))
        branches.append(Branch(f"e{k}", el, names[i], names[j]))
    if len(names) == 1:
        return None
    shunts = []
    for k in range(draw(st.integers(0, 3))):
        acc = Accumulator(draw(st.floats(1e5, 1e6)), draw(st.floats(1e-4, 1e-3)),
                          1.5e6, 1.4, draw(st.floats(0.0, 1e9)))
        shunts.append(Shunt(f"a{k}", acc, draw(st.sampled_from(names))))
    return Network(tuple(names[:n_ports]), tuple(names[n_ports:]), tuple(branches), tuple(shunts))


@settings(max_examples=150, deadline=None, derandomize=True)
@given(net=random_networks())
def test_solve_network_matches_dense_schur_complement(net):
    if net is None:
        return
    s = np.array([2j * np.pi * 0.7, 2j * np.pi * 13.0, -1.0 + 9.0j, 4.0 - 50j])
    sol = solve_network(net, s)
    pp = np.arange(1, len(net.ports) + 1) * (1.0 + 0.5j)
    p = sol.node_pressures(np.broadcast_to(pp, s.shape + pp.shape))
    for k, sk in enumerate(s):
        ref = dense_port_admittance(net, sk)
        # relative, with a floor for a port admittance that vanishes (a dead-end node)
        floor = 1e-13 * np.linalg.norm(dense_nodal(net, sk))
        err = np.linalg.norm(sol.port_admittance[k] - ref)
        assert err <= 1e-9 * np.linalg.norm(ref) + floor, err
        pref = dense_node_pressures(net, sk, pp)
        assert_allclose(p[k], pref, rtol=1e-8, atol=1e-8 * np.abs(pref).max())


def test_motor_leaking_to_its_outlet_keeps_the_network_passive():
    """With the leakage returned to the outlet (η_v < 1) the circuit stays passive and reciprocal."""
    from dataclasses import replace as _replace

    segs = [(_replace(x, leakage_path="outlet") if isinstance(x, MotorGenerator) else x)
            for x in paper_segments(eta_v=0.8)]
    na, ba, sa, aa = chain("a", "c1", "c4", segs)
    net = Network(("c1", "c4"), na, ba, sa, aa)
    s = 2j * np.pi * np.geomspace(1e-3, 1e3, 400)
    yp = solve_network(net, s).port_admittance
    norms = np.linalg.norm(yp, axis=(-2, -1), ord=2)
    eig = np.linalg.eigvalsh(0.5 * (yp + np.conj(np.swapaxes(yp, -1, -2))))
    assert np.all(eig >= -1e-12 * norms[:, None])
    assert_allclose(yp[:, 0, 1], yp[:, 1, 0], rtol=1e-9, atol=0)


def test_identical_circuits_are_reduced_once_with_bitwise_equal_results():
    import dataclasses

    from hiirs.config import build_system, load_preset

    s = 2j * np.pi * np.geomspace(0.1, 100.0, 300)
    for preset in ("paper", "full_car_hiirs"):
        plan = build_system(load_preset(preset)).plan
        assert sum(1 for x in plan.shared if x >= 0) > 0      # mirror chains, the other axle
        plain = dataclasses.replace(plan, shared=tuple(-1 for _ in plan.shared),
                                    kept=tuple(False for _ in plan.kept))
        a, b = plan.run(s), plain.run(s)
        np.testing.assert_array_equal(a.port_admittance, b.port_admittance)
        np.testing.assert_array_equal(a.log_pivots, b.log_pivots)
        np.testing.assert_array_equal(a.node_pressures(np.ones(s.shape + (plan.n_ports,))),
                                      b.node_pressures(np.ones(s.shape + (plan.n_ports,))))
