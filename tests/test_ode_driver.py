"""hiirs.numerics.ode.driver: hiirs's Radau IIA and solve_ivp's methods behind one driver."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import sparse
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from hiirs.numerics.ode.driver import Bound, drive, scipy_solver
from hiirs.numerics.ode.radau import RadauIIA
from hiirs.numerics.ode.semilinear import Semilinear

A = np.array([[-1.0, 20.0, 0.0], [-20.0, -1.0, 0.0], [0.0, 1.0, -1e4]])   # an oscillator feeding a stiff mode
Y0 = np.array([1.0, 0.0, 0.5])
RTOL, ATOL = 1e-8, 1e-10


def _own(t1=1.0, forcing=None):
    none = (lambda y_s: (np.zeros((0, y_s.shape[1])), np.zeros((y_s.shape[1], 0, 0))))
    system = Semilinear(sparse.csr_matrix(A), np.zeros(0, np.intp),
                        forcing or (lambda t: np.zeros((3, np.size(t)))), none)
    return RadauIIA(system, None, 0.0, Y0, t1, rtol=RTOL, atol=np.full(3, ATOL))


def _scipy(method="Radau", t1=1.0):
    return scipy_solver(method, lambda t, y: A @ y, 0.0, Y0, t1, rtol=RTOL, atol=ATOL, jac=A)


def test_the_own_and_scipy_radau_are_interchangeable():
    t = np.linspace(0.0, 1.0, 21)
    exact = np.stack([expm(A * tk) @ Y0 for tk in t], axis=1)
    runs = [drive(solver, t) for solver in (_own(), _scipy("Radau"), _scipy("BDF"))]
    for run in runs:
        np.testing.assert_array_equal(run.t, t)
        assert run.event is None and run.nfev > 0
        np.testing.assert_allclose(run.y, exact, rtol=0, atol=1e-6)
    np.testing.assert_allclose(runs[0].y, runs[1].y, rtol=0, atol=1e-7)


def test_the_driver_makes_solve_ivps_steps_and_numbers():
    t = np.linspace(0.0, 1.0, 21)
    run = drive(_scipy("Radau"), t)
    sol = solve_ivp(lambda tt, y: A @ y, (0.0, 1.0), Y0, method="Radau", t_eval=t, rtol=RTOL, atol=ATOL, jac=A)
    np.testing.assert_array_equal(run.y, sol.y)
    assert (run.nfev, run.njev, run.nlu) == (sol.nfev, sol.njev, sol.nlu)


def test_a_bound_stops_either_integrator_at_the_same_time():
    t = np.linspace(0.0, 1.0, 101)
    bounds = (Bound(0, 5.0), Bound(0, 0.0))            # y0 = e^{-t} cos 20 t first reaches 0 at pi/40
    for solver in (_own(), _scipy("Radau")):
        run = drive(solver, t, bounds)
        assert run.event == 1
        assert run.t_event == pytest.approx(np.pi / 40, abs=1e-6)
        np.testing.assert_array_equal(run.t, t[t <= run.t_event])


def test_output_times_outside_the_span_are_refused():
    with pytest.raises(ValueError, match="t_eval"):
        drive(_scipy(), np.array([0.0, 2.0]))
    with pytest.raises(ValueError, match="t_eval"):
        drive(_own(), np.array([0.5, 0.2]))


def test_bad_times_and_tolerances_of_a_simulation_name_their_argument():
    """hiirs.simulate's t_span, t_eval, rtol, atol and max_step: a ConfigError (a ValueError) naming the argument,
    on every engine."""
    import hiirs
    from hiirs.errors import ConfigError

    model = hiirs.build_model(hiirs.load_config("physical_hiirs"))
    road = hiirs.RoadInput(1e-3, np.zeros((1001, 2)))
    cases = [((1.0, 0.0), np.linspace(0.0, 1.0, 11), {}, "t_span"),
             ((0.0, 0.5), np.linspace(0.0, 1.0, 11), {}, "t_eval"),
             ((0.0, 1.0), np.array([0.5, 0.1]), {}, "t_eval"),
             ((0.0, 0.1), np.linspace(0.0, 0.1, 11), {"rtol": -1.0}, "rtol"),
             ((0.0, 0.1), np.linspace(0.0, 0.1, 11), {"rtol": 1e-20}, "rtol"),    # below 100 eps
             ((0.0, 0.1), np.linspace(0.0, 0.1, 11), {"rtol": 2.0}, "rtol"),      # accepts any step
             ((0.0, 0.1), np.linspace(0.0, 0.1, 11), {"rtol": float("nan")}, "rtol"),
             ((0.0, 0.1), np.linspace(0.0, 0.1, 11), {"atol": -1e-3}, "atol"),
             ((0.0, 0.1), np.linspace(0.0, 0.1, 11), {"atol": 0.0}, "atol"),      # a state at zero has no scale
             ((0.0, 0.1), np.linspace(0.0, 0.1, 11), {"atol": float("inf")}, "atol"),
             ((0.0, 0.1), np.array([0.0, np.nan, 0.1]), {}, "t_eval"),            # was dropped from the outputs
             ((0.0, 0.1), np.linspace(0.0, 0.1, 11), {"max_step": 0.0}, "max_step"),
             ((0.0, 0.1), np.linspace(0.0, 0.1, 11), {"max_step": -1e-3}, "max_step"),
             ((0.0, 0.1), np.linspace(0.0, 0.1, 11), {"max_step": float("nan")}, "max_step")]   # no limit at all
    # solve_ivp's Radau too: the same error, where solve_ivp would clip rtol to 100 eps with a warning
    for method in ("RadauIIA", "RadauIIA-numba", "Radau"):
        for span, t, kw, key in cases:
            with pytest.raises(ConfigError) as exc:
                hiirs.simulate(model, road, span, t, method=method, **kw)
            assert exc.value.key == key, (method, key, str(exc.value))
