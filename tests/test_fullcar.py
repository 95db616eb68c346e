"""The full car built from geometry: invariants and an independent state-space model."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from hiirs.errors import ConfigError
from hiirs.mechanics import vehicle_model
from hiirs.mechanics.fullcar import Corner, FullCar, full_car_vehicle
from hiirs.system import CoupledSystem, frequency_response

CORNER = Corner(40.0, 25e3, 1800.0, 220e3, 80.0)
CAR = FullCar(1400.0, 500.0, 2100.0, 1.2, 1.5, 0.78, 0.76, (CORNER,) * 4, 9e3, 4e3)
F = np.geomspace(0.3, 30.0, 120)


def _independent_state_space(car: FullCar):
    """M, C, K of the full car written out corner by corner (not through Vehicle)."""
    a, b, tf, tr = car.front_distance, car.rear_distance, car.front_half_track, car.rear_half_track
    pos = [(a, tf), (a, -tf), (-b, tr), (-b, -tr)]
    n = 7
    m = np.diag([c.unsprung_mass for c in car.corners] + [car.sprung_mass, car.roll_inertia, car.pitch_inertia])
    k = np.zeros((n, n))
    c = np.zeros((n, n))
    g = []
    for i, ((x, y), cor) in enumerate(zip(pos, car.corners)):
        row = np.zeros(n)
        row[i] = 1.0
        row[4], row[5], row[6] = -1.0, y, x  # compression = z_w - (z - y*roll - x*pitch)
        g.append(row)
        k += cor.spring_stiffness * np.outer(row, row)
        c += cor.damper * np.outer(row, row)
        k[i, i] += cor.tyre_stiffness
        c[i, i] += cor.tyre_damping
    for (i, j), kb in (((0, 1), car.front_anti_roll), ((2, 3), car.rear_anti_roll)):
        d = g[i] - g[j]
        k += kb * np.outer(d, d)
    kr = np.zeros((n, 4))
    cr = np.zeros((n, 4))
    for i, cor in enumerate(car.corners):
        kr[i, i], cr[i, i] = cor.tyre_stiffness, cor.tyre_damping
    minv = np.linalg.inv(m)
    # x = [y, y'], input = [xi, xi'] -> A, B; output y
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-minv @ k, -minv @ c]])
    B = np.block([[np.zeros((n, 4)), np.zeros((n, 4))], [minv @ kr, minv @ cr]])
    return A, B


def test_traditional_full_car_frf_equals_state_space():
    mech = vehicle_model(full_car_vehicle(CAR))
    h = frequency_response(CoupledSystem(mech, None, ()), 2j * np.pi * F)
    A, B = _independent_state_space(CAR)
    sys = signal.StateSpace(A, B, np.hstack([np.eye(7), np.zeros((7, 7))]), np.zeros((7, 8)))
    for k, s in enumerate(2j * np.pi * F):
        # first-order resolvent C (sI - A)^-1 B; the input xi_j enters with xi_j' = s xi_j
        g = sys.C @ np.linalg.solve(s * np.eye(14) - sys.A, sys.B)
        ref = g[:, :4] + s * g[:, 4:]
        np.testing.assert_allclose(h.displacement[k], ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())


def test_traditional_full_car_modes_equal_state_matrix_eigenvalues():
    from hiirs.modal.solver import modal_analysis

    mech = vehicle_model(full_car_vehicle(CAR))
    res = modal_analysis(CoupledSystem(mech, None, ()))
    A, _ = _independent_state_space(CAR)
    ev = np.linalg.eigvals(A)
    ev = ev[(ev.imag > 0.5) & (ev.imag < 2 * np.pi * 30)]
    got = np.sort_complex(res.eigenvalues)
    np.testing.assert_allclose(got, np.sort_complex(ev), rtol=1e-9, atol=0)
    assert res.holds and len(got) == 7


def test_dynamic_index_one_decouples_front_and_rear():
    """With I_pitch = M a b, a front-only bump does not move the rear body point."""
    car = FullCar(1400.0, 500.0, 1400.0 * 1.2 * 1.5, 1.2, 1.5, 0.78, 0.76, (CORNER,) * 4, 0.0, 0.0)
    assert car.dynamic_index == pytest.approx(1.0, rel=1e-15, abs=0)
    mech = vehicle_model(full_car_vehicle(car))
    h = frequency_response(CoupledSystem(mech, None, ()), 2j * np.pi * F)
    front_in = h.displacement[:, :, 0] + h.displacement[:, :, 1]
    rear_point = mech.body_point_row(-car.rear_distance, 0.0) @ front_in.T
    front_point = mech.body_point_row(car.front_distance, 0.0) @ front_in.T
    assert np.max(np.abs(rear_point)) <= 1e-12 * np.max(np.abs(front_point))


def test_bad_full_car():
    with pytest.raises(ConfigError, match="corners"):
        FullCar(1400.0, 500.0, 2100.0, 1.2, 1.5, 0.78, 0.76, (CORNER,) * 3, 0.0, 0.0)
    with pytest.raises(ConfigError, match="front_distance"):
        FullCar(1400.0, 500.0, 2100.0, -1.2, 1.5, 0.78, 0.76, (CORNER,) * 4, 0.0, 0.0)
