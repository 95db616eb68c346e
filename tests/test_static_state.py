"""The static state over a road offset (``PhysicalModel.static_state``) and runs that start from it."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.config import build_model, load_config
from hiirs.errors import ModelError
from hiirs.simulation.simulate import RoadInput, simulate


@pytest.fixture(scope="module")
def paper():
    return build_model(load_config(None, ()), linear=True)


@pytest.fixture(scope="module")
def physical():
    return build_model(load_config("physical_hiirs", ()))


def _rates(model, z, xi0):
    asm = model.assembly()
    u = np.concatenate([xi0, np.zeros_like(xi0)])
    return np.abs(asm.derivative(z, u) / asm.scale)


@pytest.mark.parametrize("which", ["paper", "physical"])
def test_the_same_offset_under_every_wheel_lifts_the_car_bodily(which, request):
    model = request.getfixturevalue(which)
    asm, mech = model.assembly(), model.system.mechanics
    xi0 = np.full(len(mech.road_names), 0.02)
    z = model.static_state(xi0)
    assert np.max(_rates(model, z, xi0)) < 1e-7
    vertical = [*mech.role_indices("wheel"), *mech.role_indices("heave")]
    np.testing.assert_allclose(z[vertical] - model.initial_state[vertical], 0.02, rtol=1e-9, atol=0)
    np.testing.assert_allclose(z[[mech.role_index("roll")]], 0.0, rtol=0, atol=1e-8)
    ps = asm.pressure_slice
    # the chambers see no net displacement: the pressures stay the level road's
    np.testing.assert_allclose(z[ps], model.initial_state[ps], rtol=0, atol=0.05)     # Pa, of 0.1 MPa scales
    np.testing.assert_allclose(z[asm.n_dof:2 * asm.n_dof], 0.0, rtol=0, atol=1e-9)


def test_a_side_to_side_offset_tilts_the_car_and_keeps_the_oil(paper):
    mech = paper.system.mechanics
    xi0 = np.array([0.02, -0.01])
    z = paper.static_state(xi0)
    assert np.max(_rates(paper, z, xi0)) < 1e-7
    track = abs(mech.wheel_positions[0][1] - mech.wheel_positions[1][1])
    np.testing.assert_allclose(abs(z[mech.role_index("roll")]), 0.03 / track, rtol=1e-6, atol=0)
    # the dynamics conserve the oil (left null vector of the Jacobian): unchanged by the offset
    asm = paper.assembly()
    jac = asm.jacobian(paper.initial_state).toarray()
    left, sv, _ = np.linalg.svd(jac * asm.scale[None, :] / asm.scale[:, None])
    c = left[:, sv < 1e-12 * sv[0]].T / asm.scale
    np.testing.assert_allclose(c @ z, c @ paper.initial_state, rtol=0, atol=1e-9 * np.abs(c).max())


def test_no_offset_is_the_initial_state_and_bad_offsets_are_refused(paper, physical):
    assert np.array_equal(paper.static_state([0.0, 0.0]), paper.initial_state)
    assert np.array_equal(physical.static_state(np.zeros(2)), physical.initial_state)
    for bad in ([0.01], [0.01, np.nan], [[0.01, 0.02, 0.03]]):
        with pytest.raises(ModelError, match="static state: road offset"):
            paper.static_state(bad)


def test_a_run_over_a_still_offset_road_starts_at_rest_only_from_the_static_state(paper):
    road = RoadInput(1e-3, np.full((8, 2), 0.01))        # the road sits 1 cm up and stays there
    t = np.linspace(0.0, 0.2, 201)
    level = simulate(paper, road, (0.0, 0.2), t, rtol=1e-6, atol=1e-6)
    still = simulate(paper, road, (0.0, 0.2), t, rtol=1e-6, atol=1e-6,
                     initial_state=paper.static_state(road(0.0)[:2]))
    wheel = paper.system.mechanics.role_indices("wheel")[0]
    assert np.max(np.abs(level.acceleration[:, wheel])) > 10.0      # the tyre transient of a level start
    np.testing.assert_allclose(still.acceleration, 0.0, rtol=0, atol=1e-6)
    np.testing.assert_allclose(still.displacement[:, wheel], 0.01, rtol=1e-9, atol=0)
