"""Certified modal analysis of the coupled HIIRS half car (paper Tables 2-3, Figure 6)."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

import hiirs.modal.solver as analysis_mod
from hiirs.config import build_system, build_traditional, load_config
from hiirs.errors import ConfigError
from hiirs.modal import (DEFAULT_MODAL_REGION, Rectangle, SystemMatrices, modal_analysis, plot_determinant_map,
                         winding_number)
from hiirs.modal.certificate import det_phase
from hiirs.network.solve import nodal_admittance

LABELS = {"bounce", "roll", "wheel hop synchronous", "wheel hop oppositional"}


@pytest.fixture(scope="module")
def system():
    return build_system(load_config())


@pytest.fixture(scope="module")
def result(system):
    return modal_analysis(system)


def test_preset_four_certified_modes(result):
    assert result.certificate.holds
    assert result.certificate.expected == 4 and result.certificate.found == 4
    assert {m.label for m in result.modes} == LABELS
    assert len(result.modes) == 4 and not result.hydraulic_modes
    assert np.all(result.residuals <= 1e-10)
    assert result.method == "stiffness"
    for m in result.modes:
        assert 0 < m.damping_ratio < 1 and 0.5 < m.frequency_hz < 30
        assert np.max(np.abs(m.shape)) == pytest.approx(1.0, abs=0, rel=1e-15)
        assert m.shape[int(np.argmax(np.abs(m.shape)))] == 1.0
    # symmetric car: the heave/roll modes are decoupled
    assert abs(result.mode("bounce").shape[3]) < 1e-6
    assert abs(result.mode("roll").shape[2]) < 1e-6


def test_every_eigenvalue_is_a_root_of_det_b(system, result):
    for m in result.modes:
        s = np.array([m.eigenvalue])
        b = system.dynamic_stiffness(s)[0]  # independent implementation of B(s)
        hadamard = np.prod(np.linalg.norm(b, axis=1))
        assert abs(np.linalg.det(b)) <= 1e-8 * hadamard
        v = m.shape
        assert np.linalg.norm(b @ v) <= 1e-9 * np.linalg.norm(b, 2) * np.linalg.norm(v)


def test_modes_invariant_to_moving_region(system, result):
    r = DEFAULT_MODAL_REGION
    for box in (Rectangle(r.re_min - 1.3, r.re_max + 0.7, r.im_min + 0.2, r.im_max + 3.1),
                Rectangle(r.re_min + 2.1, r.re_max - 0.4, r.im_min - 0.3, r.im_max - 2.3)):
        other = modal_analysis(system, box, real_interval=None)
        assert other.certificate.holds
        np.testing.assert_allclose(np.sort_complex(other.eigenvalues), np.sort_complex(result.eigenvalues),
                                   rtol=1e-9, atol=0)
        assert [m.label for m in other.modes] == [m.label for m in result.modes]


def test_fallback_on_augmented_matrix_gives_same_modes(system, result, monkeypatch):
    real_solve = analysis_mod.solve_nep
    calls = []

    def failing_first(*args, **kwargs):
        out = real_solve(*args, **kwargs)
        calls.append(out)
        if len(calls) == 1:
            cert = dataclasses.replace(out.certificate, holds=False, note="forced failure")
            out = dataclasses.replace(out, certificate=cert)
        return out

    monkeypatch.setattr(analysis_mod, "solve_nep", failing_first)
    res = modal_analysis(system, real_interval=None)
    assert res.method == "augmented" and res.certificate.holds and len(calls) == 2
    np.testing.assert_allclose(np.sort_complex(res.eigenvalues), np.sort_complex(result.eigenvalues),
                               rtol=1e-9, atol=0)
    assert np.all(res.mechanical_fractions > 0.9)


def test_not_certified_is_reported(system, monkeypatch):
    real_solve = analysis_mod.solve_nep

    def never(*args, **kwargs):
        out = real_solve(*args, **kwargs)
        return dataclasses.replace(out, certificate=dataclasses.replace(out.certificate, holds=False,
                                                                        note="forced failure"))

    monkeypatch.setattr(analysis_mod, "solve_nep", never)
    res = modal_analysis(system, real_interval=None)
    assert not res.holds
    d = res.to_dict()
    assert d["certificate"]["holds"] is False
    assert any("DOES NOT HOLD" in n for n in d["notes"])


def test_traditional_matches_state_space_eig():
    trad = build_traditional(load_config())
    res = modal_analysis(trad)
    assert res.method == "polynomial" and res.certificate.holds
    lam = np.linalg.eig(trad.mechanics.state_space().a).eigenvalues
    inside = lam[DEFAULT_MODAL_REGION.contains(lam)]
    got = np.sort_complex(res.eigenvalues)
    want = np.sort_complex(inside)
    assert got.size == want.size == 4
    np.testing.assert_allclose(got, want, rtol=1e-9, atol=0)
    assert {m.label for m in res.modes} == LABELS
    real = np.sort(lam[np.abs(lam.imag) == 0].real)
    real = real[(real >= -150) & (real <= 0)]
    np.testing.assert_allclose(np.sort([r.s for r in res.real_eigenvalues]), real, rtol=1e-9)


def test_count_function_is_the_augmented_determinant(system):
    mats = SystemMatrices(system)
    rng = np.random.default_rng(3)
    s = rng.uniform(-150, 0, 300) + 1j * rng.uniform(0.5, 190, 300)
    ld = mats.log_det(s)
    sign, la = np.linalg.slogdet(system.augmented_matrix(s))
    diff = ld - (la + 1j * np.angle(sign))
    assert np.ptp(diff.real) < 1e-9
    assert np.max(np.abs(np.angle(np.exp(1j * (diff.imag - diff.imag[0]))))) < 1e-9
    np.testing.assert_allclose(mats.dynamic_stiffness(s), system.dynamic_stiffness(s), rtol=1e-12,
                               atol=1e-12 * np.abs(system.dynamic_stiffness(s)).max())
    # det A = det Y_nodal * det B (the docstring identity, checked numerically)
    dy = np.linalg.det(nodal_admittance(system.network, s))
    db = np.linalg.det(system.dynamic_stiffness(s))
    da = np.linalg.det(system.augmented_matrix(s))
    np.testing.assert_allclose(da, dy * db, rtol=1e-9)


def test_augmented_matrix_analytic_in_region_but_b_is_not(system):
    """Entries of A are bounded over the region; det B alone would miscount (poles of B)."""
    re, im = np.meshgrid(np.linspace(-150, 0, 121), np.linspace(0.5, 190, 121))
    s = (re + 1j * im).ravel()
    y = nodal_admittance(system.network, s)
    assert np.all(np.isfinite(y)) and np.abs(y).max() < 1e3 * np.median(np.abs(y).max(axis=(1, 2)))
    mats = SystemMatrices(system)
    wa = winding_number(lambda z: np.angle(mats.count_function(z)), DEFAULT_MODAL_REGION.boundary)
    wy = winding_number(det_phase(lambda z: nodal_admittance(system.network, z)), DEFAULT_MODAL_REGION.boundary)
    wb = winding_number(det_phase(system.dynamic_stiffness), DEFAULT_MODAL_REGION.boundary)
    assert wa.resolved and wy.resolved and wb.resolved
    assert wa.winding == 4 == wb.winding + wy.winding


def test_real_axis_eigenvalues_and_singular_points(system, result):
    kinds = {p.kind for p in result.singular_points}
    assert kinds == {"pipeline essential singularity", "pipeline impedance zero", "accumulator pole",
                     "motor impedance zero"}
    nu = 0.05 / 870
    r = 0.008
    ess = sorted(p.s for p in result.singular_points if p.kind == "pipeline essential singularity")
    assert ess[-1] == pytest.approx(-nu * 5.135622301840683 ** 2 / r ** 2, rel=1e-12)
    motor = [p.s for p in result.singular_points if p.kind == "motor impedance zero"]
    assert motor == [pytest.approx(-0.25 * 0.25 / (10.6 * 5e-4), rel=1e-12)]
    assert result.real_eigenvalues
    for ev in result.real_eigenvalues:
        assert -150 <= ev.s < 0 and ev.residual <= 1e-10
        assert not any(lo <= ev.s <= hi for lo, hi in result.excluded)
    assert any("s = 0" in n for n in result.notes)


def test_to_dict_is_json_ready(result):
    d = json.loads(json.dumps(result.to_dict()))
    assert {m["label"] for m in d["modes"]} == LABELS
    m = d["modes"][0]
    assert set(m) >= {"label", "eigenvalue", "frequency_hz", "damping_ratio", "shape"}
    assert set(m["eigenvalue"]) == {"re", "im"}
    assert set(m["shape"]) == {"y_wl", "y_wr", "y_b", "theta"}
    assert m["frequency_hz"] == pytest.approx(math.hypot(m["eigenvalue"]["re"], m["eigenvalue"]["im"]) / (2 * math.pi), rel=1e-12, abs=0)
    assert set(d["certificate"]) >= {"expected", "found", "holds", "moved", "note"}


def test_determinant_map_png(system, result, tmp_path):
    path = tmp_path / "fig6.png"
    out = plot_determinant_map(system, path, analysis=result, points=60)
    assert out is result
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_options():
    sy = build_traditional(load_config())
    with pytest.raises(ConfigError):
        modal_analysis(sy, region=(0, 1, 0, 1))
    with pytest.raises(ConfigError):
        modal_analysis(sy, real_interval=(0, -1))
    with pytest.raises(ConfigError):
        modal_analysis(sy, hydraulic_threshold=2.0)
    for grid in (0, 15, 64.5, True):          # named as the argument (was n_grid, after the region's solve)
        with pytest.raises(ConfigError) as exc:
            modal_analysis(sy, real_grid=grid)
        assert exc.value.key == "real_grid"


def test_scaled_augmented_matrix_is_the_systems_scaled_by_rho_and_sigma(system):
    mats = SystemMatrices(system)
    s = np.array([-10.0 + 50.0j, -3.0 + 120.0j, -80.0 + 7.0j])
    a = system.augmented_matrix(s)
    n = system.mechanics.n_dof
    d_rows = np.r_[np.ones(n), np.full(mats.n_nodes, mats.rho)]
    d_cols = np.r_[np.ones(n), np.full(mats.n_nodes, mats.sigma)]
    want = d_rows[:, None] * a * d_cols[None, :]
    np.testing.assert_allclose(mats.augmented_matrix(s), want, rtol=1e-14, atol=1e-14 * np.abs(want).max())
    assert mats.size == n + mats.n_nodes == a.shape[-1]
    np.testing.assert_array_equal(mats.nodal_admittance(s), system.plan.nodal_admittance(s))


def test_singular_points_are_what_the_elements_declare(system, result):
    net = system.network
    declared = {(float(p.s), p.kind, name)
                for name, el in [(b.name, b.element) for b in net.branches] + [(h.name, h.element) for h in net.shunts]
                for p in el.singular_points(-150.0)}
    listed = {(p.s, p.kind, name) for p in result.singular_points for name in p.source.split(", ")}
    assert listed == declared
    assert [p.s for p in result.singular_points] == sorted((p.s for p in result.singular_points), reverse=True)
    assert analysis_mod.singular_points(build_traditional(load_config()), -150.0) == ()
    with pytest.raises(ConfigError):
        analysis_mod.singular_points(system, 0.0)


def test_labels_follow_the_dof_roles_not_the_names(system, result):
    other = modal_analysis(system, real_interval=None, dof_names=("a", "b", "c", "d"))
    assert [m.label for m in other.modes] == [m.label for m in result.modes]
    assert other.modes[0].dof_names == ("a", "b", "c", "d")
    np.testing.assert_array_equal(other.eigenvalues, result.eigenvalues)
