"""The vehicle as data: closed forms, the half car from geometry, a three-strut body."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.config import load_config
from hiirs.elements import Accumulator, element_type
from hiirs.errors import ArgumentError, ConfigError, ModelError
from hiirs.mechanics import RigidBody, Strut, Vehicle, half_car_model, vehicle_model
from hiirs.modal.solver import modal_analysis
from hiirs.models import QUARTER_CAR, quarter_car, three_strut_vehicle
from hiirs.system import frequency_response

F = np.geomspace(0.3, 40.0, 300)
S = 2j * np.pi * F


def _quarter_closed_form(s, mb, mw, k, c, kt, ct):
    """Wheel and body displacement per unit road displacement of the 2-DOF quarter car."""
    ks, kw = k + c * s, kt + ct * s
    det = (mw * s ** 2 + ks + kw) * (mb * s ** 2 + ks) - ks ** 2
    return kw * (mb * s ** 2 + ks) / det, kw * ks / det


def test_quarter_car_matches_closed_form():
    car = quarter_car(**QUARTER_CAR, accumulator=None, chamber_area=1.0)
    h = frequency_response(car, S)
    p = QUARTER_CAR
    hw, hb = _quarter_closed_form(S, p["body_mass"], p["wheel_mass"], p["spring_stiffness"],
                                  p["damper"], p["tyre_stiffness"], p["tyre_damping"])
    np.testing.assert_allclose(h.dof("z_w")[:, 0], hw, rtol=1e-12, atol=0)
    np.testing.assert_allclose(h.dof("z_b")[:, 0], hb, rtol=1e-12, atol=0)


def test_quarter_car_with_accumulator_is_a_spring_and_damper():
    """A chamber of area A on a gas accumulator (capacitance C, valve R) adds A²/C and A²R."""
    acc = Accumulator(0.8e6, 4e-4, 1.5e6, 1.4, 3e8)
    area = 2.0e-3
    h = frequency_response(quarter_car(**QUARTER_CAR, accumulator=acc, chamber_area=area), S)
    p = QUARTER_CAR
    k = p["spring_stiffness"] + area ** 2 / acc.capacitance
    c = p["damper"] + area ** 2 * acc.valve_resistance
    hw, hb = _quarter_closed_form(S, p["body_mass"], p["wheel_mass"], k, c, p["tyre_stiffness"],
                                  p["tyre_damping"])
    np.testing.assert_allclose(h.dof("z_w")[:, 0], hw, rtol=1e-12, atol=0)
    np.testing.assert_allclose(h.dof("z_b")[:, 0], hb, rtol=1e-12, atol=0)
    # the chamber pressure: p = Z(s) * (flow out of the chamber) = s A (z_w - z_b) / Y(s)
    q = s_a = S * area * (h.dof("z_w")[:, 0] - h.dof("z_b")[:, 0])
    np.testing.assert_allclose(h.pressure("corner_upper")[:, 0], q / acc.admittance(S),
                               rtol=1e-12, atol=0)
    assert s_a.shape == (F.size,)


def test_half_car_from_geometry_equals_eq2():
    """Eq. 2 (with erratum 1) written out by hand, against the matrices built from geometry."""
    car = load_config().vehicle
    lf, rt = car.left, car.right
    bl, br = lf.half_track, rt.half_track
    gl = np.array([1.0, 0.0, -1.0, bl])
    gr = np.array([0.0, 1.0, -1.0, -br])
    k = (lf.spring_stiffness * np.outer(gl, gl) + rt.spring_stiffness * np.outer(gr, gr)
         + np.diag([lf.tyre_stiffness, rt.tyre_stiffness, 0, 0]))
    c = np.diag([lf.tyre_damping, rt.tyre_damping, 0, 0]) + 0.0 * k
    m = np.diag([lf.unsprung_mass, rt.unsprung_mass, car.sprung_mass, car.roll_inertia])
    model = half_car_model(car)
    np.testing.assert_allclose(model.mass, m, rtol=1e-12, atol=0)
    np.testing.assert_allclose(model.stiffness, k, rtol=1e-12, atol=1e-12 * np.abs(k).max())
    np.testing.assert_allclose(model.damping, c, rtol=1e-12, atol=0)
    np.testing.assert_allclose(model.cylinder("left").kinematics, gl, rtol=0, atol=0)
    np.testing.assert_allclose(model.cylinder("right").kinematics, gr, rtol=0, atol=0)
    np.testing.assert_allclose(model.road_stiffness, [[lf.tyre_stiffness, 0], [0, rt.tyre_stiffness],
                                                      [0, 0], [0, 0]], rtol=0, atol=0)
    assert model.role_index("heave") == 2 and model.role_index("roll") == 3


def test_three_strut_vehicle_frf_and_modes():
    sys3 = three_strut_vehicle()
    h = frequency_response(sys3, S)
    assert h.displacement.shape == (F.size, 6, 3)
    assert np.all(np.isfinite(h.displacement))
    # a uniform slow road rise lifts the whole car rigidly: no strut compresses
    slow = frequency_response(sys3, np.array([2j * np.pi * 1e-4]))
    rigid = slow.displacement[0].sum(axis=1)
    np.testing.assert_allclose(rigid, [1, 1, 1, 1, 0, 0], rtol=0, atol=1e-5)
    res = modal_analysis(sys3)
    assert res.holds
    assert len(res.modes) == 6
    assert len({m.label for m in res.modes}) == 6


def test_body_point_row_follows_the_convention():
    mech = three_strut_vehicle().mechanics
    row = mech.body_point_row(1.0, 0.5)
    np.testing.assert_array_equal(row, [0, 0, 0, 1.0, -0.5, -1.0])
    half = half_car_model(load_config().vehicle)
    with pytest.raises(ModelError, match="pitch"):
        half.body_point_row(1.0, 0.0)


def test_bad_vehicles_are_rejected_with_the_field_named():
    body = RigidBody(500.0, (("heave", "z"),), 0.0, 0.0)
    strut = Strut("a", "w", 0.0, 0.4, 40.0, 2e4, 0.0, 2e5, 0.0)
    with pytest.raises(ConfigError, match=r"strut a\.y"):
        Vehicle(body, (strut,), ())
    with pytest.raises(ConfigError, match="unique strut names"):
        Vehicle(RigidBody(500.0, (("heave", "z"), ("roll", "r")), 100.0, 0.0), (strut, strut), ())
    with pytest.raises(ConfigError, match="heave"):
        RigidBody(500.0, (("roll", "r"),), 100.0, 0.0)
    with pytest.raises(ConfigError, match="unsprung_mass"):
        Strut("b", "w", 0.0, 0.0, -1.0, 2e4, 0.0, 2e5, 0.0)
    with pytest.raises(ArgumentError, match="Vehicle"):
        vehicle_model("not a vehicle")
    with pytest.raises(TypeError, match="expected a hiirs element"):
        element_type(3.0)
