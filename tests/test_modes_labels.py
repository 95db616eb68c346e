"""Modal quantities (paper Eq. 40) and automatic mode labels."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hiirs.errors import ConfigError, ModelError
from hiirs.modal import (
    DEFAULT_MODAL_REGION,
    component_roles,
    label_mode,
    modal_quantities,
    modes_from_result,
    normalise_shape,
    solve_nep,
)

#: DOFs of the half car and the role each plays (what the labels are derived from)
NAMES = ("y_wl", "y_wr", "y_b", "theta")
ROLES = ("wheel", "wheel", "heave", "roll")


def half_car_matrix():
    m_w, m_b, inertia, k_t, k_s, c, b = 60.0, 1400.0, 625.0, 300e3, 80e3, 4400.0, 0.9

    def coupling(k):
        return np.array(
            [[k, 0, -k, b * k], [0, k, -k, -b * k], [-k, -k, 2 * k, 0], [b * k, -b * k, 0, 2 * b * b * k]], dtype=float
        )

    mass = np.diag([m_w, m_w, m_b, inertia])
    damping, stiffness = coupling(c), coupling(k_s) + np.diag([k_t, k_t, 0, 0])
    return lambda s: s[:, None, None] ** 2 * mass + s[:, None, None] * damping + stiffness


def test_eq40_frequency_and_damping():
    f, z = modal_quantities(-3.0 + 4.0j)
    assert_allclose([f, z], [5.0 / (2 * math.pi), 0.6], rtol=1e-15, atol=0)
    f, z = modal_quantities(1.0 + 0.0j)  # growing real mode
    assert_allclose([f, z], [1.0 / (2 * math.pi), -1.0], rtol=1e-15, atol=0)


def test_normalise_shape_makes_dominant_component_exactly_one():
    v = normalise_shape(np.array([0.1 + 0.2j, -3.0j, 1.0]))
    assert v[1] == 1.0 + 0.0j
    assert_allclose(v, [(0.1 + 0.2j) / -3.0j, 1.0, 1.0 / -3.0j], rtol=1e-15, atol=0)
    with pytest.raises(ModelError, match="shape"):
        normalise_shape(np.zeros(3))


def test_half_car_labels_in_order():
    result = solve_nep(half_car_matrix(), DEFAULT_MODAL_REGION)
    modes = modes_from_result(result, [0, 1, 2, 3], NAMES, ROLES)
    labels = [m.label for m in modes]
    assert labels[:2] == ["bounce", "roll"]
    assert sorted(labels[2:]) == ["wheel hop oppositional", "wheel hop synchronous"]
    for m in modes:
        assert np.max(np.abs(m.shape)) == 1.0
        assert 1.0 + 0.0j in list(m.shape)
        assert not m.shape.flags.writeable
        f, z = modal_quantities(m.eigenvalue)
        assert_allclose([m.frequency_hz, m.damping_ratio], [f, z], rtol=0, atol=0)
    # body modes of the traditional suspension: bounce ~1.5 Hz, roll ~2.1 Hz (damped)
    assert_allclose([modes[0].frequency_hz, modes[1].frequency_hz], [1.55, 2.13], rtol=2e-2, atol=0)
    sync = next(m for m in modes if m.label == "wheel hop synchronous")
    assert sync.shape[0] == 1.0 and sync.shape[1].real > 0
    d = json.loads(json.dumps(modes[0].to_dict()))
    assert set(d["eigenvalue"]) == {"re", "im"} and d["label"] == "bounce"


def test_labels_from_shape_and_generic_roles():
    roles = ROLES
    assert label_mode(np.array([0.2, 0.2, 1.0, 0.0]), roles, 1) == "bounce"
    assert label_mode(np.array([-0.3, 0.3, 0.0, 1.0]), roles, 2) == "roll"
    assert label_mode(np.array([1.0, 0.9, -0.02, 0.0]), roles, 3) == "wheel hop synchronous"
    assert label_mode(np.array([1.0, -1.0, 0.0, 0.1j]), roles, 4) == "wheel hop oppositional"
    # any order of the DOFs
    assert label_mode(np.array([1.0, 0.2, 0.2, 0.0]), ("heave", "wheel", "wheel", "roll"), 1) == "bounce"
    assert label_mode(np.array([1.0, 0.5]), (None, None), 7) == "mode 7"
    # other role sets: one wheel, a pitch DOF
    assert label_mode(np.array([1.0, 0.1]), ("wheel", "heave"), 1) == "wheel hop"
    assert label_mode(np.array([0.1, 0.2, 1.0]), ("wheel", "heave", "pitch"), 1) == "pitch"
    with pytest.raises(ModelError, match="roles"):
        label_mode(np.array([1.0, 0.5]), ("heave",), 1)
    with pytest.raises(ModelError, match="roles"):
        label_mode(np.array([1.0, 0.5]), ("heave", "yaw"), 1)


def test_roles_come_from_the_mechanical_model_not_from_names():
    from hiirs.config import build_system, build_traditional, load_config

    cfg = load_config()
    for system in (build_system(cfg), build_traditional(cfg)):
        mech = system.mechanics
        assert component_roles(mech) == tuple(dict((d, r) for r, d in mech.dof_roles)[n] for n in mech.dof_names)
        assert component_roles(mech, [2, 0]) == (component_roles(mech)[2], component_roles(mech)[0])
    assert component_roles(build_system(cfg).mechanics) == ROLES


class _Augmented:
    """Eigen-solution whose vectors carry extra (hydraulic) unknowns."""

    eigenvalues = np.array([-1.0 + 10.0j, -2.0 + 20.0j])
    eigenvectors = np.array([[5e4, 0.1, 0.1, 1.0, 0.0], [-3e5, 1.0, -1.0, 0.0, 0.05]], dtype=complex)
    multiplicities = np.array([1, 2])


def test_modes_from_augmented_vector_uses_mechanical_part():
    modes = modes_from_result(_Augmented(), [1, 2, 3, 4], NAMES, ROLES)
    assert [m.label for m in modes] == ["bounce", "wheel hop oppositional"]
    assert modes[1].multiplicity == 2
    assert_allclose(modes[1].shape, [1.0, -1.0, 0.0, 0.05], rtol=0, atol=1e-15)
    generic = modes_from_result(_Augmented(), [0, 1], ("p1", "x"))
    assert [m.label for m in generic] == ["mode 1", "mode 2"]
    with pytest.raises(ConfigError, match="dof_indices"):
        modes_from_result(_Augmented(), [0, 9], ("a", "b"))
    with pytest.raises(ConfigError, match="dof_names"):
        modes_from_result(_Augmented(), [0, 1], ("a",))
    with pytest.raises(ConfigError, match="roles"):
        modes_from_result(_Augmented(), [0, 1], ("a", "b"), ("heave",))
    # names do not label: the half-car names without roles give generic labels
    assert [m.label for m in modes_from_result(_Augmented(), [1, 2, 3, 4], NAMES)] == ["mode 1", "mode 2"]


def test_labels_are_per_mode_and_repeats_are_numbered_by_frequency():
    from hiirs.modal.modes import assign_labels

    mass = np.diag([60.0, 60.0, 1400.0, 625.0])
    shapes = [np.array([1, 1, 0.85 - 0.22j, 0]),      # bounce with strong wheel participation
              np.array([-0.85, 0.85, 0, 1]),           # roll
              np.array([-1, 1, 0, -0.1 - 0.05j]),      # wheel hop oppositional
              np.array([1, 1, -0.05, 0]),              # wheel hop synchronous
              np.array([1, 0.9, 0.01, 0])]             # a fifth, synchronous again
    lam = np.array([10j, 14j, 50j, 60j, 55j])
    labels = assign_labels(shapes, ROLES, mass=mass, eigenvalues=lam)
    # the two synchronous modes share the base label, numbered by frequency (55j before 60j)
    assert labels == ("bounce", "roll", "wheel hop oppositional", "wheel hop synchronous (2)",
                      "wheel hop synchronous (1)")
    # a mode's label does not depend on the other modes
    for shape, lab in zip(shapes, labels):
        assert assign_labels([shape], ROLES, mass=mass) == (lab.split(" (")[0],)
    # without masses the components are compared in their own units: the first is a wheel mode
    assert assign_labels(shapes[:1], ROLES) == ("wheel hop synchronous",)
    assert assign_labels(shapes[:2], (None, None, None, None)) == ("mode 1", "mode 2")


def test_a_mode_whose_participation_sits_in_the_circuit_is_hydraulic():
    from hiirs.modal.labels import HYDRAULIC_SHARE, assign_labels

    roll = np.array([-0.1, 0.1, 0, 1])
    assert label_mode(roll, ROLES, 1, hydraulic_share=HYDRAULIC_SHARE) == "hydraulic roll"
    assert label_mode(roll, ROLES, 1, hydraulic_share=0.66) == "roll"
    # a hydraulic roll beside the roll: neither is renamed because of the other
    assert assign_labels([roll, roll], ROLES, hydraulic_shares=[0.8, 0.1]) == ("hydraulic roll", "roll")


def test_four_wheel_characters_by_axle_energy_and_phase():
    from hiirs.modal.labels import assign_labels

    roles = ("heave", "pitch", "roll", "wheel", "wheel", "wheel", "wheel")
    positions = (None, None, None, (1.3, 0.9), (1.3, -0.9), (-1.5, 0.9), (-1.5, -0.9))
    cases = {
        "front wheel hop in-phase": [1, 1, 0.1, 0.1], "front wheel hop anti-phase": [1, -1, 0.2, -0.2],
        "rear wheel hop in-phase": [0, 0, 1, 1], "rear wheel hop anti-phase": [0.3, -0.3, -1, 1],
        "wheel hop in-phase": [1, 1, 0.9, 0.9], "wheel hop in-phase, axles opposed": [1, 1, -0.84, -0.84],
        "wheel hop anti-phase": [1, -1, 1, -1], "warp": [1, -1, -1, 1],
    }
    for want, wheels in cases.items():
        shape = np.array([0.01, 0.0, 0.0] + wheels, dtype=complex)
        assert assign_labels([shape], roles, positions) == (want,), want


@pytest.fixture(scope="module")
def preset_modes():
    from hiirs.config import build_system, load_config
    from hiirs.modal import modal_analysis

    out = {}
    for name, sets in (("paper", []), ("full_car_hiirs", []), ("full_car_shared_motor", []),
                       ("roll_plane_his", []), ("pitch_plane_his", []), ("physical_hiirs", []),
                       ("fifth", ["components.la.mean_pressure=0.45 MPa", "components.ha.mean_pressure=2.4 MPa"])):
        cfg = load_config(None if name in ("paper", "fifth") else name, sets)
        out[name] = modal_analysis(build_system(cfg), real_interval=None).modes
    return out


def test_preset_labels(preset_modes):
    def labels(name):
        return [m.label for m in preset_modes[name]]

    assert labels("paper") == ["bounce", "roll", "wheel hop oppositional", "wheel hop synchronous"]
    assert labels("full_car_hiirs") == ["hydraulic warp", "heave", "pitch", "roll", "wheel hop anti-phase",
                                        "rear wheel hop in-phase", "front wheel hop in-phase", "warp"]
    assert labels("full_car_shared_motor") == ["pitch", "roll", "heave", "wheel hop anti-phase",
                                               "wheel hop in-phase, axles opposed", "warp", "wheel hop in-phase"]
    assert labels("roll_plane_his") == ["pitch", "heave", "roll", "wheel hop in-phase, axles opposed",
                                        "wheel hop in-phase", "warp", "wheel hop anti-phase"]
    assert labels("pitch_plane_his") == ["heave", "roll", "pitch", "wheel hop anti-phase", "wheel hop in-phase",
                                         "wheel hop in-phase, axles opposed", "warp"]
    assert labels("physical_hiirs") == ["bounce", "roll", "wheel hop oppositional", "wheel hop synchronous",
                                        "hydraulic wheel hop synchronous"]


def test_full_car_slow_warp_is_hydraulic_and_the_wheel_warp_keeps_its_name(preset_modes):
    modes = {m.label: m for m in preset_modes["full_car_hiirs"]}
    slow, fast = modes["hydraulic warp"], modes["warp"]
    assert slow.frequency_hz == pytest.approx(1.19, abs=0.01) and slow.damping_ratio > 0.9
    assert fast.frequency_hz == pytest.approx(9.50, abs=0.01)
    w = slow.shape[:4]
    np.testing.assert_allclose(np.abs(w), 1.0, atol=1e-3)
    np.testing.assert_allclose((w / w[0]).real, [1, -1, -1, 1], atol=1e-2)
    assert np.max(np.abs(slow.shape[4:])) < 1e-2           # the body at rest
    # the mode moving both axles anti-phase is not named after the front axle
    both = modes["wheel hop anti-phase"].shape[:4]
    assert np.min(np.abs(both)) > 0.9


def test_fifth_nearly_hydraulic_half_car_mode_does_not_take_roll(preset_modes):
    modes = preset_modes["fifth"]
    assert [m.label for m in modes] == ["hydraulic roll", "bounce", "roll", "wheel hop oppositional",
                                        "wheel hop synchronous"]
    hyd = modes[0]
    assert hyd.frequency_hz == pytest.approx(1.47, abs=0.01) and hyd.damping_ratio > 0.7
    assert modes[2].frequency_hz == pytest.approx(2.75, abs=0.01)


def test_label_inputs_without_a_network_have_no_hydraulic_share():
    from hiirs.config import build_traditional, load_config
    from hiirs.modal.labels import label_inputs

    system = build_traditional(load_config())
    mass, shares = label_inputs(system, np.array([-3 + 10j, -20 + 50j]), np.ones((2, 4), complex))
    assert mass.shape == (4, 4) and np.all(shares == 0.0)


def test_tied_wheel_hop_scores_do_not_follow_rounding():
    from hiirs.modal.labels import assign_labels

    roles = ("heave", "pitch", "roll", "wheel", "wheel", "wheel", "wheel")
    positions = (None, None, None, (1.2, 0.8), (1.2, -0.8), (-1.4, 0.8), (-1.4, -0.8))
    roll_hop = np.array([0, 0, 0.01, 1, -1, 1, -1], dtype=complex)   # both axles anti-phase, alike
    warp = np.array([0, 0, 0, 1, -1, -1, 1], dtype=complex)
    front_in = np.array([0.02, 0.01, 0, 1, 1, 0, 0], dtype=complex)
    ref = assign_labels([roll_hop, warp, front_in], roles, positions)
    assert ref[1] == "warp" and len(set(ref)) == 3
    rng = np.random.default_rng(3)
    for _ in range(20):  # perturbations far below any physical meaning, and any complex scale
        shapes = [(x + 1e-13 * (rng.standard_normal(7) + 1j * rng.standard_normal(7)))
                  * np.exp(1j * rng.uniform(0, 2 * np.pi)) * rng.choice([-1.0, 1.0]) for x in
                  (roll_hop, warp, front_in)]
        assert assign_labels(shapes, roles, positions) == ref


def test_normalise_shape_ties_within_rounding_go_to_the_first_component():
    from hiirs.modal.modes import normalise_shape

    a = normalise_shape(np.array([0.3, 1.0, -(1.0 - 3e-15), 0.2j]))
    b = normalise_shape(np.array([0.3, 1.0 - 3e-15, -1.0, 0.2j]))
    for x in (a, b):
        assert x[1] == 1.0 + 0.0j and np.max(np.abs(x)) == 1.0
    np.testing.assert_allclose(a, b, rtol=0.0, atol=1e-14)
    c = normalise_shape(np.array([0.5, -2.0, 1.0]))   # no tie: the largest
    assert c[1] == 1.0 and c[0] == pytest.approx(-0.25, rel=1e-15, abs=0.0)
