"""The assembled right-hand side and Jacobian (check valves evaluated together) against each law alone."""

from __future__ import annotations

import numpy as np

from hiirs.config import build_model, load_config
from hiirs.simulation.split import split_assembly


def _physical():
    model = build_model(load_config("physical_hiirs"))
    return model.assembly(), model.operating_point.state


def _reference(asm, z, u):
    """Each nonlinear law on its own, scattered into the linear part."""
    ps = asm.pressure_slice
    out = asm.a @ z + asm.b @ u + asm.c
    jac = asm.a.toarray()
    for sl in asm.nonlinear:
        pr = ps.start + sl.nodes
        xr = np.arange(sl.states.start, sl.states.stop)
        inv = 1.0 / asm.node_capacitance[sl.nodes]
        q, xd = sl.law.evaluate(z[pr], z[sl.states])
        out[pr] -= q * inv
        out[xr] += xd
        dq_dp, dq_dx, dx_dp, dx_dx = sl.law.jacobian(z[pr], z[sl.states])
        jac[np.ix_(pr, pr)] -= np.asarray(dq_dp) * inv[:, None]
        jac[np.ix_(pr, xr)] -= np.asarray(dq_dx) * inv[:, None]
        jac[np.ix_(xr, pr)] += dx_dp
        jac[np.ix_(xr, xr)] += dx_dx
    return out, jac


def _columns(asm, z0, seed: int, m: int):
    """``m`` states about ``z0`` (pressures a typical swing away: valves open and shut) and inputs."""
    rng = np.random.default_rng(seed)
    ps = asm.pressure_slice
    zs = np.repeat(np.asarray(z0, dtype=float)[:, None], m, axis=1)
    zs[ps] += rng.normal(0.0, 2e5, (ps.stop - ps.start, m))
    return zs, rng.normal(0.0, 0.01, (asm.b.shape[1], m))


def test_batched_valves_equal_each_law_on_its_own():
    asm, z0 = _physical()
    assert len(asm.nonlinear) == 10  # eight check valves (one batch) and two gas laws
    rng = np.random.default_rng(5)
    ps = asm.pressure_slice
    for _ in range(5):
        z = np.array(z0, dtype=float)
        z[ps] += rng.normal(0.0, 2e5, ps.stop - ps.start)   # valves open and shut
        u = rng.normal(0.0, 0.01, asm.b.shape[1])
        ref, ref_jac = _reference(asm, z, u)
        np.testing.assert_allclose(asm.derivative(z, u), ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
        got = asm.jacobian(z).toarray()
        np.testing.assert_allclose(got, ref_jac, rtol=1e-12, atol=1e-12 * np.abs(ref_jac).max())


def test_the_semilinear_split_is_the_assembled_system():
    # ż = a z + g(t) + P φ(z_S): the right-hand side, and J(z) = a + P ∂φ/∂z_S Pᵀ, at a
    # batch of states (the integrator's stages)
    asm, z0 = _physical()
    zs, u = _columns(asm, z0, 11, 4)
    times = np.array([0.1, 0.2, 0.3, 0.4])
    system = split_assembly(asm, lambda t: u[:, np.searchsorted(times, t)])
    s = system.indices
    np.testing.assert_array_equal(s, asm.nonlinear_indices)
    got = system.rhs(times, zs)
    ref = asm.derivative(zs, u)
    np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
    _, jac = system.nonlinear(zs[s])
    assert jac.shape == (4, s.size, s.size)
    for k in range(4):
        _, ref_jac = _reference(asm, zs[:, k], u[:, k])
        full = asm.a.toarray()
        full[np.ix_(s, s)] += jac[k]
        np.testing.assert_allclose(full, ref_jac, rtol=1e-12, atol=1e-12 * np.abs(ref_jac).max())


def test_some_rows_of_the_derivative_are_those_rows_of_the_whole():
    # the simulation's outputs ask for the accelerations' rows only: the same values to the
    # bit, with or without a sample axis, and the laws' rows (pressures) as well
    asm, z0 = _physical()
    zs, u = _columns(asm, z0, 3, 6)
    whole = asm.derivative(zs, u)
    n = asm.n_dof
    for rows in (slice(n, 2 * n), asm.pressure_slice, slice(0, zs.shape[0])):
        np.testing.assert_array_equal(asm.derivative(zs, u, rows=rows), whole[rows])
        np.testing.assert_array_equal(asm.derivative(zs[:, 2], u[:, 2], rows=rows), whole[rows, 2])
