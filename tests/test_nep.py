"""Certified nonlinear eigenvalue solver on problems with known answers."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose
from scipy.special import lambertw

from hiirs.errors import ConfigError, ModelError
from hiirs.modal import (
    DEFAULT_MODAL_REGION,
    Rectangle,
    find_real_eigenvalues,
    solve_nep,
    winding_number,
)
from hiirs.elements.pipeline import bessel_zero_points
from hiirs.modal.certificate import det_phase

# ----------------------------------------------------------------- helpers


def half_car(c_damper: float = 4400.0):
    """Traditional 4-DOF half car (y_wl, y_wr, y_b, theta) as (M, C, K)."""
    m_w, m_b, inertia, k_t, k_s, b = 60.0, 1400.0, 625.0, 300e3, 80e3, 0.9

    def coupling(k: float) -> np.ndarray:
        return np.array(
            [
                [k, 0.0, -k, b * k],
                [0.0, k, -k, -b * k],
                [-k, -k, 2 * k, 0.0],
                [b * k, -b * k, 0.0, 2 * b * b * k],
            ]
        )

    mass = np.diag([m_w, m_w, m_b, inertia])
    return mass, coupling(c_damper), coupling(k_s) + np.diag([k_t, k_t, 0.0, 0.0])


def quadratic(mass, damping, stiffness):
    def matrix(s: np.ndarray) -> np.ndarray:
        s = s[:, None, None]
        return s * s * mass + s * damping + stiffness

    return matrix


def companion_eigenvalues(mass, damping, stiffness) -> np.ndarray:
    n = mass.shape[0]
    a = np.block(
        [
            [np.zeros((n, n)), np.eye(n)],
            [-np.linalg.solve(mass, stiffness), -np.linalg.solve(mass, damping)],
        ]
    )
    return np.linalg.eigvals(a)


def diagonal(*funcs):
    def matrix(s: np.ndarray) -> np.ndarray:
        out = np.zeros((s.size, len(funcs), len(funcs)), dtype=complex)
        for i, f in enumerate(funcs):
            out[:, i, i] = f(s)
        return out

    return matrix


def rotated(matrix, n: int, seed: int):
    """``Q B(s) Q^T`` with a fixed random orthogonal Q (same eigenvalues, full matrix)."""
    q, _ = np.linalg.qr(np.random.default_rng(seed).standard_normal((n, n)))
    return lambda s: q @ matrix(s) @ q.T


def sort_c(z) -> np.ndarray:
    z = np.asarray(z, dtype=complex)
    return z[np.lexsort((np.round(z.imag, 6), np.round(z.real, 6)))]


def assert_certified(result) -> None:
    c = result.certificate
    assert c.holds, c.note
    assert c.found == c.expected
    assert np.all(result.residuals <= result.tol)


# ----------------------------------------------------------------- region


def test_rectangle_validation_names_field():
    with pytest.raises(ConfigError, match="region.re_max"):
        Rectangle(1.0, 0.0, 0.0, 1.0)
    with pytest.raises(ConfigError, match="region.im_min"):
        Rectangle(0.0, 1.0, float("nan"), 1.0)
    r = Rectangle(-1.0, 1.0, 0.0, 2.0)
    assert r.contains(0.5 + 1.0j) and not r.contains(0.5 + 2.5j)
    assert r.shifted(0.5) == Rectangle(-1.5, 1.5, -0.5, 2.5)
    with pytest.raises(ConfigError, match="delta"):
        r.shifted(-1.0)
    t = np.linspace(0.0, 1.0, 9)
    assert_allclose(r.boundary(t)[[0, -1]], [-1.0 + 0.0j, -1.0 + 0.0j], rtol=0, atol=1e-15)
    nodes, weights = r.quadrature(32)
    assert_allclose(np.sum(weights / (nodes - 0.1 - 1.0j)), 2j * np.pi, rtol=1e-12, atol=0)


def test_winding_counts_zeros_minus_poles():
    f = lambda s: (s - 0.2) ** 3 * (s + 0.1j) / (s - 0.5j)  # noqa: E731
    w = winding_number(lambda z: np.angle(f(z)), Rectangle(-1, 1, -1, 1).boundary)
    assert w.resolved and w.winding == 3


# ----------------------------------------------------------------- linear problems


def test_half_car_matches_companion_matrix():
    mass, damping, stiffness = half_car()
    result = solve_nep(quadratic(mass, damping, stiffness), DEFAULT_MODAL_REGION)
    ref = companion_eigenvalues(mass, damping, stiffness)
    ref = ref[DEFAULT_MODAL_REGION.contains(ref)]
    assert_certified(result)
    assert not result.certificate.moved
    assert result.certificate.expected == 4
    assert_allclose(sort_c(result.eigenvalues), sort_c(ref), rtol=1e-9, atol=0)
    assert_allclose(result.multiplicities, np.ones(4), rtol=0, atol=0)
    # eigenvectors: B(lambda) v ~ 0 relative to the size of the terms
    b = quadratic(mass, damping, stiffness)(result.eigenvalues)
    rv = np.linalg.norm(np.einsum("kij,kj->ki", b, result.eigenvectors), axis=1)
    scale = np.abs(result.eigenvalues) ** 2 * 1400.0 + 1e6
    assert_allclose(rv / scale, np.zeros(4), rtol=0, atol=1e-12)
    assert not result.eigenvalues.flags.writeable
    json.dumps(result.to_dict())


@settings(max_examples=12, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**31 - 1), n=st.integers(2, 6))
def test_random_spd_quadratic_matches_companion(seed, n):
    rng = np.random.default_rng(seed)

    def spd(scale):
        a = rng.standard_normal((n, n))
        return scale * (a @ a.T + n * np.eye(n))

    mass, damping, stiffness = spd(1.0), spd(0.05), spd(1.0)
    ref = companion_eigenvalues(mass, damping, stiffness)
    upper = ref[ref.imag > 0]
    region = Rectangle(upper.real.min() - 1.0, 0.5, 0.5 * upper.imag.min(), upper.imag.max() + 1.0)
    result = solve_nep(quadratic(mass, damping, stiffness), region)
    assert_certified(result)
    ref_in = ref[result.certificate.contour.contains(ref)]
    assert_allclose(sort_c(result.eigenvalues), sort_c(ref_in), rtol=1e-9, atol=0)


# ----------------------------------------------------------------- rational problems


def test_rational_with_known_poles_and_zeros():
    z1, p1, z2, p2, z3 = 0.5 + 0.5j, -0.3 + 0.1j, -1.0 + 1.0j, 1.2 - 0.7j, 0.9 - 1.4j
    matrix = rotated(
        diagonal(lambda s: (s - z1) / (s - p1), lambda s: (s - z2) * (s - z3) / (s - p2) ** 2, lambda s: s + 3.0),
        3,
        seed=1,
    )
    region = Rectangle(-2.0, 2.0, -2.0, 2.0)
    result = solve_nep(matrix, region, poles=[p1, p2, p2])
    assert_certified(result)
    assert result.certificate.winding == 0  # three zeros, three poles
    assert result.certificate.poles_inside == 3
    assert_allclose(sort_c(result.eigenvalues), sort_c([z1, z2, z3]), rtol=1e-12, atol=1e-13)
    # without the poles the argument principle alone sees nothing: the count is honest about it
    blind = solve_nep(matrix, region)
    assert blind.certificate.expected == 0


def test_pole_next_to_eigenvalue():
    z, p = 0.4 + 0.3j, 0.4 + 0.3j + 1e-3

    def matrix(s):
        out = np.empty((s.size, 2, 2), dtype=complex)
        out[:, 0, 0] = (s - z) / (s - p)
        out[:, 0, 1] = 0.5
        out[:, 1, 0] = 0.2
        out[:, 1, 1] = s + 1.5
        return out

    # det = 0  <=>  (s - z)(s + 1.5) - 0.1 (s - p) = 0
    ref = np.roots([1.0, 1.5 - z - 0.1, -1.5 * z + 0.1 * p])
    result = solve_nep(matrix, Rectangle(-2.0, 2.0, -2.0, 2.0), poles=[p])
    assert_certified(result)
    assert result.certificate.winding == 1 and result.certificate.poles_inside == 1
    assert_allclose(sort_c(result.eigenvalues), sort_c(ref), rtol=1e-12, atol=1e-14)
    assert np.min(np.abs(result.eigenvalues - p)) < 2e-3  # the root hugging the pole was found


# ----------------------------------------------------------------- multiplicity


def test_double_eigenvalue_counts_twice():
    a = 0.3 + 0.2j
    matrix = rotated(diagonal(lambda s: (s - a) ** 2, lambda s: s - 1.5j, lambda s: np.exp(s)), 3, seed=2)
    result = solve_nep(matrix, Rectangle(-2.0, 2.0, -2.0, 2.0))
    assert_certified(result)
    assert result.certificate.expected == 3
    assert_allclose(sort_c(result.eigenvalues), sort_c([a, 1.5j]), rtol=0, atol=1e-7)
    double = int(np.argmin(np.abs(result.eigenvalues - a)))
    assert result.multiplicities[double] == 2
    assert result.geometric_multiplicities[double] == 1  # Jordan block


def test_semisimple_double_eigenvalue_from_identical_blocks():
    mass, damping, stiffness = half_car()
    block = np.zeros((8, 8))
    big = lambda m: np.block([[m, block[:4, :4]], [block[:4, :4], m]])  # noqa: E731
    result = solve_nep(quadratic(big(mass), big(damping), big(stiffness)), DEFAULT_MODAL_REGION)
    assert_certified(result)
    assert result.certificate.expected == 8
    ref = companion_eigenvalues(mass, damping, stiffness)
    assert_allclose(sort_c(result.eigenvalues), sort_c(ref[ref.imag > 0]), rtol=1e-9, atol=0)
    assert_allclose(result.multiplicities, 2 * np.ones(4), rtol=0, atol=0)
    assert_allclose(result.geometric_multiplicities, 2 * np.ones(4), rtol=0, atol=0)


# ----------------------------------------------------------------- transcendental


def test_transcendental_lambert_w_and_cosh():
    # s + exp(-s) = 0  <=>  s = W_k(-1);  cosh(s/2) = 0  <=>  s = i pi (2k + 1)
    matrix = rotated(diagonal(lambda s: s + np.exp(-s), lambda s: np.cosh(s / 2.0), lambda s: 2.0 + s * 0), 3, seed=3)
    region = Rectangle(-4.0, 1.0, 0.5, 30.0)
    w = np.array([complex(lambertw(-1.0, k)) for k in range(-8, 9)])
    c = 1j * np.pi * (2 * np.arange(0, 10) + 1)
    ref = np.concatenate([w, c])
    ref = ref[region.contains(ref)]
    result = solve_nep(matrix, region)
    assert_certified(result)
    assert result.certificate.expected == ref.size == 10
    assert_allclose(sort_c(result.eigenvalues), sort_c(ref), rtol=1e-12, atol=0)


# ----------------------------------------------------------------- contour moves


def test_contour_moves_when_eigenvalue_on_boundary():
    mass, damping, stiffness = half_car()
    ref = companion_eigenvalues(mass, damping, stiffness)
    bounce = ref[np.argmin(np.where(ref.imag > 0, np.abs(ref), np.inf))]
    region = Rectangle(-150.0, bounce.real, 0.5, 2 * math.pi * 30)  # bounce eigenvalue on the right edge
    result = solve_nep(quadratic(mass, damping, stiffness), region)
    cert = result.certificate
    assert_certified(result)
    assert cert.moved and cert.contour != region
    assert "boundary" in cert.note
    ref_in = ref[cert.contour.contains(ref)]
    assert_allclose(sort_c(result.eigenvalues), sort_c(ref_in), rtol=1e-9, atol=0)


def test_contour_moves_when_pole_on_boundary():
    p = 1.0 + 0.25j
    matrix = diagonal(lambda s: (s - 0.1j) / (s - p), lambda s: s + 0.5)
    result = solve_nep(matrix, Rectangle(-1.0, 1.0, -1.0, 1.0), poles=[p])
    assert_certified(result)
    assert result.certificate.moved and "pole" in result.certificate.note
    assert_allclose(sort_c(result.eigenvalues), sort_c([-0.5, 0.1j]), rtol=0, atol=1e-13)


# ----------------------------------------------------------------- real axis


def test_real_axis_roots_and_excluded_accumulation_point():
    s0 = -3.0

    def matrix(s):
        out = np.zeros((s.size, 2, 2), dtype=complex)
        out[:, 0, 0] = (s - 1.0) * (s - 2.0) / (s + 0.5)
        out[:, 0, 1] = 0.3
        out[:, 1, 1] = np.sin(1.0 / (s - s0))
        return out

    exclusion = 0.01  # half-width 0.03 around s0
    res = find_real_eigenvalues(matrix, (-4.0, 3.0), singular_points=[s0, 50.0], exclusion=exclusion)
    k = np.arange(1, 200)
    acc = np.concatenate([s0 + 1.0 / (np.pi * k), s0 - 1.0 / (np.pi * k)])
    acc = acc[(np.abs(acc - s0) > exclusion * abs(s0)) & (acc > -4.0)]
    ref = np.sort(np.concatenate([acc, [1.0, 2.0]]))
    assert res.roots.size == ref.size == 22
    assert_allclose(res.roots, ref, rtol=1e-12, atol=1e-13)
    assert_allclose(res.residuals, np.zeros(ref.size), rtol=0, atol=1e-10)
    assert_allclose(res.poles, [-0.5], rtol=1e-10, atol=0)  # sign change through infinity
    assert_allclose(res.singular_points, [s0], rtol=0, atol=0)  # 50 lies outside the interval
    assert_allclose(res.excluded, [[s0 - 0.03, s0 + 0.03]], rtol=1e-14, atol=0)
    assert not np.any(np.abs(res.roots - s0) < 0.03)
    json.dumps(res.to_dict())


def test_real_axis_rejects_complex_matrix():
    with pytest.raises(ModelError, match="not real"):
        find_real_eigenvalues(lambda s: (s * (1 + 1j))[:, None, None], (-1.0, 1.0))


def test_pipeline_singular_points():
    pts = bessel_zero_points(2, 0.05 / 870.0, 0.008, -130.0)
    assert_allclose(pts, [-23.7, -63.6, -121.0], rtol=5e-3, atol=0)
    with pytest.raises(ConfigError, match="radius"):
        bessel_zero_points(2, 1e-5, -0.008, -130.0)


def test_solver_rejects_bad_input():
    with pytest.raises(ConfigError, match="tol"):
        solve_nep(diagonal(lambda s: s), Rectangle(-1, 1, -1, 1), tol=-1.0)
    with pytest.raises(ModelError, match="shape"):
        solve_nep(lambda s: s, Rectangle(-1, 1, -1, 1))


def test_det_phase_marks_singular_points():
    ph = det_phase(diagonal(lambda s: s))(np.array([0.0, 1.0j]))
    assert np.isnan(ph[0])
    assert_allclose(ph[1], np.pi / 2, rtol=1e-15, atol=0)
