"""hiirs.numerics.newton: Newton's method on T(s) x = 0 from many starts, and the residual."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.numerics.newton import cauchy_derivative, forward_derivative, newton_eigenpairs, residuals


def _oscillator(s):
    """``diag(s² + 1, s + 2)``: eigenvalues ±i and −2."""
    s = np.asarray(s, dtype=complex)
    out = np.zeros(s.shape + (2, 2), dtype=complex)
    out[..., 0, 0] = s * s + 1.0
    out[..., 1, 1] = s + 2.0
    return out


@pytest.mark.parametrize("derivative", [lambda s: cauchy_derivative(_oscillator, s),
                                        lambda s: forward_derivative(_oscillator, s)])
def test_a_known_root_from_starts_nearby(derivative):
    s0 = np.array([0.1 + 1.2j, -0.2 - 0.9j, -1.7 + 0.1j])
    v0 = np.array([[1.0, 0.1], [1.0, -0.2], [0.1, 1.0]], dtype=complex)
    s, v, res = newton_eigenpairs(derivative, s0, v0, max_iter=30)
    np.testing.assert_allclose(s, [1j, -1j, -2.0], rtol=0, atol=1e-12)
    assert np.all(res < 1e-12)
    np.testing.assert_allclose(np.abs(v), [[1, 0], [1, 0], [0, 1]], rtol=0, atol=1e-10)


def test_the_cauchy_derivative_is_the_derivative():
    s = np.array([0.3 + 0.4j, -2.0 + 5.0j])
    _, db = cauchy_derivative(_oscillator, s)
    np.testing.assert_allclose(db[:, 0, 0], 2 * s, rtol=1e-10)
    np.testing.assert_allclose(db[:, 1, 1], 1.0, rtol=1e-10)


def test_a_vector_of_designs_at_once():
    # design d: s² + 2 ζ_d ω_d s + ω_d² and s + c_d, each design at its own points
    omega = np.array([1.0, 3.0, 10.0, 30.0])
    zeta = np.array([0.05, 0.2, 0.5, 0.9])
    c = np.array([1.0, 2.0, 5.0, 7.0])

    def matrix(s):                      # s (k, nd) -> (k, nd, 2, 2)
        out = np.zeros(s.shape + (2, 2), dtype=complex)
        out[..., 0, 0] = s * s + 2 * zeta * omega * s + omega ** 2
        out[..., 1, 1] = s + c
        out[..., 0, 1] = 0.1 * s
        return out

    exact = -zeta * omega + 1j * omega * np.sqrt(1 - zeta ** 2)
    s0 = np.stack([exact * (1 + 0.05j), -c * 1.05 + 0.01j])          # (2 modes, 4 designs)
    v0 = np.zeros((2, 4, 2), dtype=complex)
    v0[0, :, 0] = 1.0
    v0[1, :, 1] = 1.0
    v0[1, :, 0] = 0.1 * -c / (c ** 2 - 2 * zeta * omega * c + omega ** 2)
    s, v, res = newton_eigenpairs(lambda x: forward_derivative(matrix, x), s0, v0, max_iter=20, each=False)
    np.testing.assert_allclose(s[0], exact, rtol=1e-12)
    np.testing.assert_allclose(s[1], -c, rtol=1e-12)
    assert s.shape == (2, 4) and v.shape == (2, 4, 2) and np.all(res < 1e-12)
    np.testing.assert_allclose(np.abs(np.einsum("mdij,mdj->mdi", matrix(s), v)), 0.0, atol=1e-9)


def test_the_residual_is_relative_and_not_finite_matrices_are_left_out():
    s = np.array([0.5, 1j])
    b, db = cauchy_derivative(_oscillator, s)
    res, vec = residuals(b, db, s)
    assert res[1] < 1e-12 and res[0] > 0.1
    sv = np.linalg.svd(b[0], compute_uv=False)
    assert res[0] == pytest.approx(sv[-1] / (sv[0] + 1.0 * np.linalg.norm(db[0], 2)), rel=1e-12)

    def nan_matrix(z):
        out = _oscillator(z)
        out[np.real(z) > 5] = np.nan
        return out
    s, v, res = newton_eigenpairs(lambda z: cauchy_derivative(nan_matrix, z), np.array([10.0 + 0j, 0.9j]),
                                  np.array([[1.0, 0.0], [1.0, 0.0]], complex), max_iter=20)
    assert res[0] == np.inf and np.all(v[0] == 0) and abs(s[1] - 1j) < 1e-12
