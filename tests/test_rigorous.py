"""Rigorous (ball-arithmetic) eigenvalue count and enclosures."""

from __future__ import annotations

import math
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

flint = pytest.importorskip("flint")

from hiirs.elements import Accumulator, Fluid, MotorGenerator, Pipeline, Resistance  # noqa: E402
from hiirs.modal import DEFAULT_MODAL_REGION, Rectangle, modal_analysis  # noqa: E402
from hiirs.modal.ball_system import BallMatrices  # noqa: E402
from hiirs.modal.evaluator import SystemMatrices  # noqa: E402
from hiirs.modal.rigorous import rigorous_count  # noqa: E402
from hiirs.models import paper_system, quarter_car  # noqa: E402
from hiirs.numerics.parallel import process_context, stop_pool  # noqa: E402


def _point(z: complex):
    return flint.acb(z.real, z.imag)


@pytest.mark.parametrize("z", [-3 + 10j, -100 + 0.5j, -1 + 180j, -60 + 0.0j])
def test_ball_elements_contain_numpy_values(z):
    fluid = Fluid(870.0, 0.05, 1.4e9)
    elements = [Pipeline(0.7, 0.016, fluid, 0.002, 2e11), Resistance(5e8),
                MotorGenerator(1e-5, 5e-4, 0.25, 0.25, 10.0, 0.6, 0.95, 0.9, "drain", "paper")]
    for el in elements:
        ball = el.ball_transfer(_point(z))
        ref = el.transfer(np.array(z)).ravel()
        for b, r in zip(ball, ref):
            mid = complex(flint.acb(b).mid())
            np.testing.assert_allclose(mid, r, rtol=1e-9, atol=1e-300)
    acc = Accumulator(8e5, 4e-4, 1.77e6, 1.4, 3e8)
    np.testing.assert_allclose(complex(acc.ball_admittance(_point(z)).mid()), acc.admittance(np.array(z)),
                               rtol=1e-12, atol=0)


def test_ball_det_matches_float_determinant():
    system = paper_system()
    bm, mats = BallMatrices(system), SystemMatrices(system)
    z = -3.0 + 10.0j
    d = bm.det(_point(z))
    ld = mats.log_det(np.array([z]))[0] + mats._ref
    # the scaled determinant differs from det A by a positive constant: compare phases
    np.testing.assert_allclose(math.atan2(float(d.imag.mid()), float(d.real.mid())), ld.imag % (2 * math.pi)
                               - (2 * math.pi if ld.imag % (2 * math.pi) > math.pi else 0), rtol=0, atol=1e-9)


@pytest.fixture(scope="module")
def preset_proof():
    """As ``hiirs modes --rigorous`` proves it: the small squares on a worker process."""
    pool = ProcessPoolExecutor(2, mp_context=process_context(["hiirs.modal.rigorous"]))
    try:
        return modal_analysis(paper_system(), rigorous=True, executor=pool)
    finally:
        stop_pool(pool)


def test_preset_four_eigenvalues_proven(preset_proof):
    rg = preset_proof.rigorous
    assert rg.holds, rg.note
    assert rg.region.count == 4
    assert len(rg.enclosures) == 4
    for e, m in zip(rg.enclosures, preset_proof.modes):
        assert e.proven
        assert e.radius < 1e-8
        assert abs(e.center - m.eigenvalue) <= e.radius


def test_preset_real_eigenvalues_enclosed_or_reported(preset_proof):
    rg = preset_proof.rigorous
    assert len(rg.real_enclosures) == len(preset_proof.real_eigenvalues)
    for e in rg.real_enclosures:
        assert e.proven or e.note.startswith("not proven")
    assert "completeness on the interval not proven" in rg.note
    assert "rigorous" in preset_proof.to_dict()


def test_eigenvalue_on_contour_fails_cleanly():
    # s^2 m + s c + k with m=1 kg-equivalent: quarter car without a network; pick the contour
    # through an eigenvalue found by the solver: the proof must fail and say why
    system = quarter_car(body_mass=400.0, wheel_mass=40.0, spring_stiffness=2e4, damper=1500.0,
                         tyre_stiffness=2e5, tyre_damping=0.0, accumulator=None, chamber_area=1e-3)
    res = modal_analysis(system, real_interval=None)
    lam = res.modes[0].eigenvalue
    rect = Rectangle(-150.0, lam.real, 0.5, 200.0)  # right edge through the eigenvalue
    fl_prec = flint.ctx.prec
    count = rigorous_count(BallMatrices(system), rect)
    assert flint.ctx.prec == fl_prec
    assert not count.proven
    assert count.count is None
    assert "contour" in count.failure.reason
    assert abs(count.failure.start.real - lam.real) <= 1e-12 * abs(lam)
    lo, hi = sorted((count.failure.start.imag, count.failure.end.imag))
    assert lo - 1e-6 <= lam.imag <= hi + 1e-6


def test_quarter_car_count_proven_and_matches():
    system = quarter_car(body_mass=400.0, wheel_mass=40.0, spring_stiffness=2e4, damper=1500.0,
                         tyre_stiffness=2e5, tyre_damping=0.0,
                         accumulator=Accumulator(8e5, 4e-4, 1.77e6, 1.4, 3e8), chamber_area=1e-3)
    res = modal_analysis(system, real_interval=None, rigorous=True)
    assert res.rigorous.holds, res.rigorous.note
    assert res.rigorous.region.count == len(res.modes) + len(res.hydraulic_modes)
    assert res.rigorous.region.contour == DEFAULT_MODAL_REGION
    # the squares proven in another process while the contour is counted here: the same proof
    pool = ProcessPoolExecutor(2, mp_context=process_context(["hiirs.modal.rigorous"]))
    try:
        spread = modal_analysis(system, real_interval=None, rigorous=True, executor=pool)
    finally:
        stop_pool(pool)
    same = [{k: v for k, v in r.rigorous.to_dict().items() if k != "seconds"} for r in (res, spread)]
    assert same[0] == same[1] and same[0]["enclosures"]
