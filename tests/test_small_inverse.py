"""Explicit inverses of small matrix stacks (hiirs.numerics.small) against LAPACK."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.numerics.small import small_inverse, small_inverse_entries


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
def test_equals_lapack_on_random_stacks(n):
    rng = np.random.default_rng(n)
    m = rng.standard_normal((300, n, n)) + 1j * rng.standard_normal((300, n, n)) + 3 * np.eye(n)
    np.testing.assert_allclose(small_inverse(m), np.linalg.inv(m), rtol=1e-12, atol=1e-13)


def test_a_singular_leading_block_falls_back_to_lapack():
    m = np.tile(np.array([[0, 0, 1, 0], [0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0]], dtype=complex), (80, 1, 1))
    m[::2] += 1e-3 * np.eye(4)
    got = small_inverse(m)
    assert np.all(np.isfinite(got))
    np.testing.assert_allclose(got, np.linalg.inv(m), rtol=1e-12, atol=1e-12)


def test_a_singular_matrix_raises_like_lapack():
    m = np.zeros((70, 2, 2), dtype=complex)
    m[:] = np.eye(2)
    m[5] = [[1, 2], [2, 4]]
    with pytest.raises(np.linalg.LinAlgError):
        small_inverse(m)


def test_port_impedance_map_equals_the_solve_on_a_long_stack():
    from hiirs.config import build_system, load_preset

    car = build_system(load_preset("full_car_hiirs"))
    s = 2j * np.pi * np.geomspace(0.1, 100.0, 500)
    sol = car.solve_network(s)
    ref = np.linalg.solve(sol.port_admittance, np.broadcast_to(car.displacement_map, (s.size, 8, 7)))
    np.testing.assert_allclose(car.port_impedance_map(s, sol), ref, rtol=1e-11, atol=1e-11 * np.abs(ref).max())


def _entries(m):
    n = m.shape[-1]
    return [[m[..., i, j] for j in range(n)] for i in range(n)]


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
def test_entries_with_the_stack_last_give_the_same_inverse(n):
    rng = np.random.default_rng(10 + n)
    m = rng.standard_normal((300, n, n)) + 1j * rng.standard_normal((300, n, n)) + 3 * np.eye(n)
    got = np.moveaxis(small_inverse_entries(_entries(m), (300,)), (0, 1), (-2, -1))
    if n in (1, 2, 4):
        np.testing.assert_array_equal(got, small_inverse(m))  # the same formulas
    np.testing.assert_allclose(got, np.linalg.inv(m), rtol=1e-12, atol=1e-13)


def test_entries_constant_over_the_stack_and_a_weak_block():
    m = np.tile(np.array([[0, 0, 1, 0], [0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0]], dtype=complex), (80, 1, 1))
    m[::2] += 1e-3 * np.eye(4)
    e = _entries(m)
    e[0][1] = e[1][0] = 0j  # structurally zero entries given as numbers
    got = np.moveaxis(small_inverse_entries(e, (80,)), (0, 1), (-2, -1))
    assert np.all(np.isfinite(got))
    np.testing.assert_allclose(got, np.linalg.inv(m), rtol=1e-12, atol=1e-12)
