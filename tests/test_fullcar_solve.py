"""The long-stack frequency response (hiirs.numerics.stacked) against LAPACK and the per-frequency path."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.config import build_system, load_config, load_preset
from hiirs.errors import ModelError
from hiirs.system import frequency_response
from hiirs.system.response import _short_stack
from hiirs.numerics.stacked import PIVOT_THRESHOLD, eliminate, nonzero_entries, real_product, solve_last


def _last(a):
    return np.ascontiguousarray(np.moveaxis(a, (-2, -1), (0, 1)))


def _first(a):
    return np.moveaxis(a, (0, 1), (-2, -1))


def _random(rng, shape):
    return rng.standard_normal(shape) + 1j * rng.standard_normal(shape)


@pytest.mark.parametrize("n", [1, 2, 4, 7])
def test_diagonally_dominant_stacks_are_eliminated_without_lapack(n):
    rng = np.random.default_rng(n)
    a = _random(rng, (500, n, n)) + 3 * n * np.eye(n)
    b = _random(rng, (500, n, 3))
    aug = np.concatenate([_last(a), _last(b)], axis=1)
    x, rejected = eliminate(aug, n)
    assert not rejected.any()
    np.testing.assert_allclose(_first(x), np.linalg.solve(a, b), rtol=1e-12, atol=0)


def test_well_conditioned_random_stacks_equal_lapack_with_a_design_axis():
    rng = np.random.default_rng(7)
    a = _random(rng, (200, 3, 7, 7)) + 4 * np.eye(7)          # (nfreq, n_design) stacks
    b = _random(rng, (200, 3, 7, 4))
    assert np.linalg.cond(a).max() < 1e3
    aug = np.concatenate([_last(a), _last(b)], axis=1)
    _, rejected = eliminate(aug, 7)
    assert rejected.any() and not rejected.all()              # both paths are exercised
    np.testing.assert_allclose(_first(solve_last(_last(a), _last(b))), np.linalg.solve(a, b),
                               rtol=1e-12, atol=1e-12 * np.abs(np.linalg.solve(a, b)).max())


def test_a_pivot_below_the_threshold_is_rejected_and_solved_by_lapack():
    a = np.tile(np.eye(3, dtype=complex), (80, 1, 1))
    a[::3, 0, 0] = 1.2 * PIVOT_THRESHOLD      # above the threshold times the entry below: kept
    a[::3, 1, 0] = 1.0
    a[1::3, 0, 0] = 1e-20                     # far below it: needs a row exchange
    a[1::3, 2, 0] = 1.0
    b = np.ones((80, 3, 1), dtype=complex)
    aug = np.concatenate([_last(a), _last(b)], axis=1)
    _, rejected = eliminate(aug, 3)
    np.testing.assert_array_equal(rejected, np.arange(80) % 3 == 1)
    np.testing.assert_allclose(_first(solve_last(_last(a), _last(b))), np.linalg.solve(a, b), rtol=1e-12, atol=1e-12)


def test_a_singular_matrix_raises_like_lapack():
    a = np.tile(np.eye(3, dtype=complex), (70, 1, 1))
    a[5] = [[1, 2, 3], [2, 4, 6], [0, 0, 1]]
    with pytest.raises(np.linalg.LinAlgError):
        solve_last(_last(a), _last(np.ones((70, 3, 1), dtype=complex)))


def test_real_product_and_nonzero_entries():
    rng = np.random.default_rng(3)
    a, z = rng.standard_normal((5, 3)), _random(rng, (3, 2, 9000))   # more columns than one chunk
    out = np.empty((5, 2, 9000), dtype=complex)
    real_product(a, z, out)
    np.testing.assert_allclose(out, np.einsum("ik,k...->i...", a, z), rtol=1e-14, atol=1e-14)
    with pytest.raises(ModelError, match="contiguous rows"):
        real_product(a, z, np.empty((5, 9000, 2), dtype=complex).transpose(0, 2, 1))
    m = np.array([[[1.0, 0.0], [0.0, 2.0]], [[3.0, 0.0], [0.0, 0.0]]])     # a design axis of 2
    c = np.array([[0.0, 5.0], [0.0, 0.0]])
    index, (vm, vc) = nonzero_entries(2, m, c)
    np.testing.assert_array_equal(index, [0, 1, 3])
    assert vm.shape == (3, 1, 2)
    np.testing.assert_array_equal(vm[:, 0], [[1.0, 3.0], [0.0, 0.0], [2.0, 0.0]])
    np.testing.assert_array_equal(vc[:, 0], [[0.0, 0.0], [5.0, 5.0], [0.0, 0.0]])


def _relative(a, b):
    """Largest difference per frequency against the largest entry there."""
    axes = tuple(range(1, a.ndim))
    return np.max(np.abs(a - b), axis=axes) / np.max(np.abs(b), axis=axes)


@pytest.mark.parametrize("preset", ["full_car_hiirs", "paper", "roll_plane_his"])
def test_long_stack_equals_the_per_frequency_path(preset):
    system = build_system(load_preset(preset))
    s = 2j * np.pi * np.geomspace(0.1, 100.0, 1500)
    got = frequency_response(system, s)
    h, p = _short_stack(system, s, system.solve_network(s))
    assert np.max(_relative(got.displacement, h)) < 1e-12
    assert np.max(_relative(got.port_pressure, p)) < 1e-12
    one = frequency_response(system, s[700])
    np.testing.assert_allclose(one.displacement[0], got.displacement[700], rtol=1e-12,
                               atol=1e-12 * np.abs(one.displacement).max())


def test_rejected_frequencies_are_the_per_frequency_path_exactly():
    system = build_system(load_preset("full_car_hiirs"))
    s = 2j * np.pi * np.geomspace(0.01, 1000.0, 2000)
    n, r = system.mechanics.n_dof, len(system.mechanics.road_names)
    sol = system.solve_network(s)
    aug = np.empty((n, n + r) + s.shape, dtype=complex)
    system.stacked_matrices(s, sol, out=aug[:, :n])
    aug[:, n:] = _last(system.mechanics.road_forcing(s))
    _, rejected = eliminate(aug, n)
    assert 0 < rejected.sum() < s.size / 10
    got = frequency_response(system, s)
    h, p = _short_stack(system, s[rejected], system.solve_network(s[rejected]))
    np.testing.assert_array_equal(got.displacement[rejected], h)
    np.testing.assert_array_equal(got.port_pressure[rejected], p)
    ref, _ = _short_stack(system, s, sol)
    assert np.max(_relative(got.displacement, ref)) < 1e-12


def test_stacked_matrices_equal_the_dynamic_stiffness():
    system = build_system(load_preset("full_car_hiirs"))
    s = 2j * np.pi * np.geomspace(0.1, 100.0, 300) - 1.5
    sol = system.solve_network(s)
    b, zw = system.stacked_matrices(s, sol)
    np.testing.assert_allclose(_first(zw), system.port_impedance_map(s, sol), rtol=1e-13,
                               atol=1e-13 * np.abs(zw).max())
    ref = system.dynamic_stiffness(s, sol)
    assert np.max(_relative(_first(b), ref)) < 1e-13


def test_a_design_batch_takes_the_long_stack_unless_the_areas_vary():
    from hiirs.sweep import build_batch

    cfg = load_config()
    s = 2j * np.pi * np.geomspace(0.5, 30.0, 200)
    for key, values in (("vehicle.sprung_mass", [[1200.0], [1500.0], [1800.0]]),
                        ("cylinders.right.upper_area", [[1.8e-3], [2.4e-3]])):
        system = build_batch(cfg, [key], np.array(values)).system
        got = frequency_response(system, s)
        sd = np.broadcast_to(s[:, None], s.shape + system.design_shape)
        h, p = _short_stack(system, sd, system.solve_network(sd))
        assert np.max(_relative(got.displacement, h)) < 1e-12, key
        assert np.max(_relative(got.port_pressure, p)) < 1e-12, key
    with pytest.raises(ModelError, match="one displacement map"):
        system.stacked_matrices(sd, system.solve_network(sd))
