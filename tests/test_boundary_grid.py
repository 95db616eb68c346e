"""The graded initial grid of the argument-principle count (hiirs.modal.certificate.boundary_grid)."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.config import build_system, load_preset
from hiirs.errors import ConfigError
from hiirs.modal.certificate import (WINDING_MAX_PHASE_STEP, UpperHalf, boundary_grid, mirrored_winding,
                                     rectangle_winding, scalar_phase, winding_number)
from hiirs.modal.evaluator import SystemMatrices
from hiirs.modal.region import DEFAULT_MODAL_REGION, Rectangle
from hiirs.modal.singular import count_singularities


def test_spacing_follows_the_distance_to_each_point():
    box = Rectangle(-150.0, 0.0, 0.5, 190.0)
    pts = [(-5.0 + 0j, 12.0), (-80.0 + 0j, 4.0)]
    t = boundary_grid(box, pts, 256)
    assert t[0] == 0.0 and t[-1] == 1.0 and np.all(np.diff(t) > 0)
    mid = box.boundary(0.5 * (t[1:] + t[:-1]))
    h = np.diff(t) * box.perimeter                     # arc length of each interval
    limit = np.full(h.size, box.perimeter / 256)
    for z, m in pts:
        limit = np.minimum(limit, WINDING_MAX_PHASE_STEP / 2 * np.abs(mid - z) / m)
    assert np.all(h <= 1.05 * limit)                   # 5 %: the density is integrated on a grid
    np.testing.assert_array_equal(boundary_grid(box, (), 64), np.linspace(0.0, 1.0, 65))


def test_a_high_order_point_below_the_edge_is_counted_right_from_the_graded_grid():
    box = Rectangle(-150.0, 0.0, 0.5, 190.0)
    lam = -3.0 + 20.0j                                  # the one zero inside

    def f(s):
        return (s - lam) * (s - (-37.3 + 0j)) ** 24 / (s - (-61.0 + 0j)) ** 24

    pts = [(-37.3 + 0j, 24.0), (-61.0 + 0j, 24.0)]
    w = winding_number(scalar_phase(f), box.boundary, t_initial=boundary_grid(box, pts))
    assert w.resolved and w.winding == 1
    t0 = boundary_grid(box, pts)
    assert w.n_points == 2 * t0.size - 1               # resolved from the start: one verification pass


@pytest.mark.parametrize("preset", ["paper", "full_car_hiirs", "roll_plane_his"])
def test_presets_count_alike_with_fewer_points(preset):
    system = build_system(load_preset(preset))
    phase = scalar_phase(SystemMatrices(system).count_function)
    uniform = rectangle_winding(phase, DEFAULT_MODAL_REGION)
    graded = rectangle_winding(phase, DEFAULT_MODAL_REGION, count_singularities(system, DEFAULT_MODAL_REGION))
    assert uniform.resolved and graded.resolved
    assert graded.winding == uniform.winding
    assert graded.n_points < uniform.n_points


def test_the_upper_half_path_runs_from_the_right_end_over_the_top_to_the_left_end():
    box = Rectangle(-10.0, -2.0, -0.5, 0.5)
    path = UpperHalf(box)
    assert path.perimeter == pytest.approx(9.0, rel=0, abs=1e-15)
    z = path.boundary(np.array([0.0, 0.5 / 9.0, 4.5 / 9.0, 8.5 / 9.0, 1.0]))
    np.testing.assert_allclose(z, [-2.0, -2.0 + 0.5j, -6.0 + 0.5j, -10.0 + 0.5j, -10.0], rtol=0, atol=1e-14)
    np.testing.assert_allclose(path.distance_to_boundary(np.array([-6.0 + 0j, -1.0 + 0j, -6.0 - 0.3j])),
                               [0.5, 1.0, 0.8], rtol=0, atol=1e-14)
    with pytest.raises(ConfigError, match="box.im_min"):
        UpperHalf(Rectangle(-10.0, -2.0, -0.5, 0.6))


@pytest.mark.parametrize("lo, hi", [(-10.0, -2.0), (-6.5, -3.5), (-4.2, -3.9), (-1.0, 1.0)])
def test_the_mirrored_count_is_the_whole_boundary_s(lo, hi):
    """A real function: the winding number from the upper half equals the whole boundary's."""
    zeros = np.array([-9.0, -4.0 + 0.2j, -4.0 - 0.2j, -4.05, -3.0, 0.5 + 0.1j, 0.5 - 0.1j])
    poles = np.array([-7.0, -12.0])

    def f(s):
        s = np.asarray(s, dtype=complex)
        return np.prod(s[:, None] - zeros[None, :], axis=1) / np.prod(s[:, None] - poles[None, :], axis=1) ** 3

    box = Rectangle(lo, hi, -0.5, 0.5)
    near = [(complex(p), 3.0) for p in poles]
    whole = winding_number(scalar_phase(f), box.boundary, t_initial=boundary_grid(box, near))
    half = mirrored_winding(scalar_phase(f), box, near)
    inside = int(np.sum((zeros.real > lo) & (zeros.real < hi))) - 3 * int(np.sum((poles > lo) & (poles < hi)))
    assert whole.resolved and half.resolved
    assert half.winding == whole.winding == inside
    assert half.n_points < whole.n_points


def test_the_mirrored_count_refuses_a_function_not_real_on_the_axis():
    """One zero without its conjugate: f is not real on the real axis, the mirror does not hold;
    the count is unresolved at the point where the path meets the axis, not a wrong number."""
    def f(s):
        return np.asarray(s, dtype=complex) - (-4.0 + 0.2j)

    box = Rectangle(-10.0, -2.0, -0.5, 0.5)
    assert winding_number(scalar_phase(f), box.boundary).winding == 1
    half = mirrored_winding(scalar_phase(f), box)
    assert not half.resolved and half.trouble in (-2.0 + 0j, -10.0 + 0j)
