"""The real eigenvalues are counted (argument principle on thin boxes) and refined to match."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from hiirs.errors import ConfigError
from hiirs.modal.certificate import det_phase
from hiirs.modal.evaluator import SystemMatrices
from hiirs.modal.nep import solve_nep
from hiirs.modal.realaxis import find_real_eigenvalues
from hiirs.modal.realcert import certify_real_axis, real_segments, scan_roots

#: A close pair 1e-7 apart, a lone root, and a pole of B (declared, excluded) between.
PAIR = (-10.0123456789, -10.0123456789 + 1e-7)
LONE = -3.0
POLE = -20.0


def planted(s):
    """Rational 2x2 B(s): det B = (s - r1)(s - r2)(s - LONE) / (s - POLE), real on the axis."""
    s = np.asarray(s, dtype=complex).ravel()
    out = np.zeros((s.size, 2, 2), dtype=complex)
    out[:, 0, 0] = (s - PAIR[0]) * (s - PAIR[1])
    out[:, 0, 1] = 1e-3 * s
    out[:, 1, 1] = (s - LONE) / (s - POLE)
    return out


def values_of(matrix):
    return lambda x: np.real(np.linalg.det(matrix(np.asarray(x, dtype=complex))))


def test_planted_close_pair_missed_by_the_grid_found_by_the_count():
    interval = (-30.0, 0.0)
    scan = find_real_eigenvalues(planted, interval, singular_points=[POLE])
    assert scan.roots.size == 1 and scan.roots[0] == pytest.approx(LONE, abs=1e-12)   # the pair is missed
    segs = real_segments(interval, scan.excluded)
    assert len(segs) == 2 and segs[0][1] < POLE < segs[1][0]
    cert = certify_real_axis(det_phase(planted), values_of(planted), segs, scan.roots,
                             singular=[(complex(POLE), 1.0)])
    assert cert.certified and cert.expected == cert.found == 3
    np.testing.assert_allclose(cert.roots, [PAIR[0], PAIR[1], LONE], rtol=0, atol=1e-12)
    np.testing.assert_allclose(cert.added, PAIR, rtol=0, atol=1e-12)
    assert [s.expected for s in cert.segments] == [0, 3] and all(s.holds for s in cert.segments)
    d = json.loads(json.dumps(cert.to_dict()))
    assert d["certified"] is True and len(d["added"]) == 2 and "2 found by refinement" in d["note"]


def test_complex_pair_next_to_the_axis_is_counted_and_found_or_flagged():
    zc = -7.0 + 1e-3j

    def matrix(s):
        s = np.asarray(s, dtype=complex).ravel()
        return (((s - zc) * (s - np.conj(zc)) * (s - LONE)))[:, None, None]

    segs = real_segments((-12.0, 0.0))
    roots = find_real_eigenvalues(matrix, (-12.0, 0.0)).roots
    flagged = certify_real_axis(det_phase(matrix), values_of(matrix), segs, roots)   # no complex solver
    assert not flagged.certified and flagged.expected == 3 and flagged.found == 1
    assert flagged.note.startswith("NOT CERTIFIED") and "2 counted eigenvalue(s) not found" in flagged.note
    found = certify_real_axis(det_phase(matrix), values_of(matrix), segs, roots,
                              leaf=lambda box: solve_nep(matrix, box).eigenvalues)
    assert found.certified and found.found == 3
    np.testing.assert_allclose(sorted(found.near_axis, key=lambda z: z.imag), [np.conj(zc), zc], atol=1e-10)


def test_a_count_below_what_was_found_is_not_certified():
    segs = real_segments((-30.0, 0.0), [(POLE - 0.02, POLE + 0.02)])
    spurious = [LONE, -5.0]   # -5 is not a root
    cert = certify_real_axis(det_phase(planted), values_of(planted), segs, spurious)
    assert not cert.certified and "more eigenvalues found than counted" in cert.note


def test_scan_zooms_into_a_dip_where_a_close_pair_hides():
    f = values_of(planted)
    assert scan_roots(f, -15.0, -5.0, zoom=0).size == 0           # 801 samples do not see the pair
    np.testing.assert_allclose(scan_roots(f, -15.0, -5.0), PAIR, rtol=0, atol=1e-12)
    assert scan_roots(f, -15.0, 0.0, known=[LONE]).size == 2       # the known root is not found again


def test_segments_and_options():
    assert real_segments((-10.0, 0.0), [(-6.0, -5.0), (-2.0, -1.0)], zero_gap=1e-6) == (
        (-10.0, -6.0), (-5.0, -2.0), (-1.0, -1e-6))
    assert real_segments((-10.0, -4.0), [(-12.0, -9.0), (-5.0, -3.0)]) == ((-9.0, -5.0),)
    with pytest.raises(ConfigError, match="interval"):
        real_segments((0.0, -1.0))
    with pytest.raises(ConfigError, match="half_height"):
        certify_real_axis(det_phase(planted), values_of(planted), [(-1.0, 0.0)], [], half_height=0.0)


def test_modal_analysis_half_height_option():
    from hiirs.config import build_traditional, load_config
    from hiirs.modal import DEFAULT_MODAL_REGION, modal_analysis
    from hiirs.modal.region import Rectangle

    system = build_traditional(load_config())
    with pytest.raises(ConfigError, match="real_half_height"):
        modal_analysis(system, real_half_height=-1.0)
    assert modal_analysis(system, real_half_height=0.2).real_certificate.half_height == 0.2
    low = Rectangle(DEFAULT_MODAL_REGION.re_min, 0.0, 1e-3, 10.0)
    assert modal_analysis(system, low).real_certificate.half_height == 0.1


# ------------------------------------------------------------------ coupled systems
PRESETS = ("paper", "full_car_hiirs", "full_car_shared_motor", "physical_hiirs", "pitch_plane_his",
           "roll_plane_his", "full_car_physical")


@pytest.fixture(scope="module")
def analyses():
    from hiirs.config import build_system, build_traditional, load_config
    from hiirs.modal import modal_analysis

    out = {}
    for name in PRESETS:
        cfg = load_config(None if name == "paper" else name)
        out[name] = modal_analysis(build_system(cfg))
        out[name + "/traditional"] = modal_analysis(build_traditional(cfg))
    return out


@pytest.mark.parametrize("name", PRESETS + tuple(p + "/traditional" for p in PRESETS))
def test_every_preset_real_list_certified(analyses, name):
    res = analyses[name]
    rc = res.real_certificate
    assert rc.certified, rc.note
    assert res.real_certified is True
    assert rc.expected == rc.found == len(res.real_eigenvalues) + rc.near_axis.size
    s = [r.s for r in res.real_eigenvalues]
    assert s == sorted(s) and all(r.residual <= 1e-10 for r in res.real_eigenvalues)
    assert "real_certificate" in res.to_dict()


def test_full_car_close_pair_at_minus_23_875(analyses):
    res = analyses["full_car_hiirs"]
    s = np.array([r.s for r in res.real_eigenvalues])
    pair = s[np.abs(s + 23.8754) < 1e-3]
    assert pair.size == 2 and 0 < np.ptp(pair) < 1e-5
    assert np.all(np.isin(pair, res.real_certificate.added))
    # the grid scan alone (what the list was before the count) does not see it
    from hiirs.config import build_system, load_config
    from hiirs.modal.evaluator import SystemMatrices

    mats = SystemMatrices(build_system(load_config("full_car_hiirs")))
    pts = [p.s for p in res.singular_points]
    scan = find_real_eigenvalues(mats.real_count_matrix, (-150.0, 0.0), singular_points=pts, n_grid=1000)
    assert np.sum(np.abs(scan.roots + 23.8754) < 1e-3) == 0


def test_cli_says_when_the_real_list_is_not_certified(capsys, monkeypatch):
    import hiirs.cli.cmd_modes as cmd_modes
    from hiirs.cli.main import main

    real = cmd_modes.modal_analysis

    def broken(system, *a, **k):
        res = real(system, *a, **k)
        rc = dataclasses.replace(res.real_certificate, certified=False, note="NOT CERTIFIED: forced")
        return dataclasses.replace(res, real_certificate=rc)

    assert main(["modes", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["real_certificate"]["certified"] is True
    monkeypatch.setattr(cmd_modes, "modal_analysis", broken)
    assert main(["modes"]) == 1
    cap = capsys.readouterr()
    assert "real-axis count: NOT CERTIFIED: forced" in cap.out and "NOT certified complete" in cap.err
    assert main(["modes", "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["real_certificate"]["certified"] is False


def test_the_real_axis_on_an_executor_gives_the_same_analysis():
    """modal_analysis(executor=): the complex region, the real-axis scan and the segments' first
    counts run there as tasks, then the refinement of the real list (one worker: one after the
    other; two: at once); the analysis is the same, to the bit."""
    from concurrent.futures import ThreadPoolExecutor

    from hiirs.modal import modal_analysis
    from hiirs.models import paper_system

    system = paper_system()
    here = modal_analysis(system).to_dict()
    for workers in (1, 2):
        with ThreadPoolExecutor(max_workers=workers) as ex:
            assert modal_analysis(system, executor=ex).to_dict() == here


@pytest.mark.parametrize("preset", ["paper", "physical_hiirs", "roll_plane_his"])
def test_first_counts_do_not_need_the_scan(preset):
    """count_segments (no roots in the start grid, so beside the scan) gives each segment the count
    that the certificate would take itself with the scan's roots in it; given as ``counts`` the
    certificate is the same, and a None among them is counted by the certificate."""
    from hiirs.config import build_system, load_config
    from hiirs.modal.certificate import scalar_phase
    from hiirs.modal.realcert import count_segments
    from hiirs.modal.singular import singular_points

    system = build_system(load_config(preset))
    mats = SystemMatrices(system)
    sp = singular_points(system, -150.0)
    pts = [p.s for p in sp if -150.0 <= p.s <= 0.0]
    scan = find_real_eigenvalues(mats.real_count_matrix, (-150.0, 0.0), singular_points=pts, n_grid=1000)
    segs = real_segments((-150.0, 0.0), scan.excluded, zero_gap=1e-6)
    singular = [(complex(p.s), float(len(p.source.split(", ")))) for p in sp] + [(0j, 2.0)]
    phase = scalar_phase(mats.count_function)

    def values(x):
        return np.real(mats.count_function(np.asarray(x, dtype=float).astype(complex)))

    counts = count_segments(phase, segs, half_height=0.5, singular=singular)
    assert None not in counts and sum(counts) > 0
    alone = certify_real_axis(phase, values, segs, scan.roots, half_height=0.5, singular=singular)
    assert tuple(seg.expected for seg in alone.segments) == counts
    given = certify_real_axis(phase, values, segs, scan.roots, half_height=0.5, singular=singular,
                              counts=counts)
    assert given.to_dict() == alone.to_dict() and np.array_equal(given.roots, alone.roots)
    partly = certify_real_axis(phase, values, segs, scan.roots, half_height=0.5, singular=singular,
                               counts=(None,) + counts[1:])
    assert partly.to_dict() == alone.to_dict() and np.array_equal(partly.roots, alone.roots)
    with pytest.raises(ConfigError, match="counts"):
        certify_real_axis(phase, values, segs, scan.roots, counts=counts[1:])


def test_segment_counts_shared_among_tasks_are_the_counts_of_one():
    """The pooled analysis shares the segments' first counts among tasks: every segment is counted
    once, by one part, and the merged counts are those of a single task."""
    from hiirs.config import build_system, load_config
    from hiirs.modal.solver import _merged, _real_setup, _segment_counts

    system = build_system(load_config("paper"))
    mats = SystemMatrices(system)
    ax = _real_setup(system, (-150.0, 0.0), 1e-3, 0.5)
    one = _merged(_segment_counts(mats, ax))
    assert len(one) > 3
    for parts in (2, 3, 4):
        shares = [_segment_counts(mats, ax, k, parts) for k in range(parts)]
        assert _merged(*shares) == one
