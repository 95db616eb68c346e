"""The simulator's Radau IIA integrator (hiirs.timedomain.radau): analytic cases, scipy's
Radau as the independent reference, the split Jacobian's Schur solve, bounds and errors."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import sparse
from scipy.integrate import solve_ivp

from hiirs.timedomain import radau as rd
from hiirs.timedomain import radau_algebra as ra
from hiirs.timedomain import radau_control as rc
from hiirs.timedomain.radau import Bound, SplitJacobian, radau


def _linear(a):
    a = np.asarray(a, dtype=float)
    return (lambda t, y: a @ y), (lambda t, y: sparse.csc_matrix(a))


def test_stiff_linear_system_against_the_matrix_exponential():
    from scipy.linalg import expm
    a = np.array([[-1.0, 20.0, 0.0], [-20.0, -1.0, 0.0], [0.0, 1.0, -1e4]])   # an oscillator feeding a stiff mode
    fun, jac = _linear(a)
    y0 = np.array([1.0, 0.0, 0.5])
    t = np.linspace(0.0, 1.0, 41)
    run = radau(fun, jac, (0.0, 1.0), y0, t, rtol=1e-9, atol=np.full(3, 1e-12),
                newton_early_stop=True)
    exact = np.stack([expm(a * tk) @ y0 for tk in t], axis=1)
    np.testing.assert_allclose(run.y, exact, rtol=0, atol=2e-8)
    np.testing.assert_array_equal(run.t, t)
    assert run.event is None and run.n_steps > 0 and run.n_rhs > run.n_steps


def test_split_and_general_forms_against_scipy():
    # van der Pol with a linear chain attached: the nonlinearity sits on two states only
    n, mu = 12, 50.0
    a = sparse.lil_matrix((n, n))
    a[0, 1] = 1.0
    for k in range(2, n):
        a[k, k] = -10.0 * k
        a[k, k - 1] = 3.0
    a[1, n - 1] = 0.5
    a = a.tocsc()
    s = np.array([0, 1])

    def fun(t, y):
        out = a @ y
        out[1] += mu * (1.0 - y[0] ** 2) * y[1] - y[0]
        return out

    def block(y):
        return np.array([[0.0, 0.0], [-2.0 * mu * y[0] * y[1] - 1.0, mu * (1.0 - y[0] ** 2)]])

    def jac(t, y):
        j = a.tolil()
        j[1, 0] += block(y)[1, 0]
        j[1, 1] += block(y)[1, 1]
        return j.tocsc()

    y0 = np.zeros(n)
    y0[0] = 2.0
    t = np.linspace(0.0, 3.0, 61)
    atol = np.full(n, 1e-8)
    split = radau(fun, SplitJacobian(a, s, block), (0.0, 3.0), y0, t, rtol=1e-6, atol=atol, newton_early_stop=True)
    general = radau(fun, jac, (0.0, 3.0), y0, t, rtol=1e-6, atol=atol, newton_early_stop=False)
    ref = solve_ivp(lambda tt, y: fun(np.array([tt]), y[:, None])[:, 0], (0.0, 3.0), y0, method="Radau",
                    t_eval=t, rtol=1e-10, atol=1e-12, jac=jac)
    # against scipy's Radau at a far tighter tolerance: the error is of the tolerance's order
    # (the split form takes a Jacobian after every step, the general one when Newton slows)
    for run in (split, general):
        np.testing.assert_allclose(run.y, ref.y, rtol=0, atol=1e-4 * np.abs(ref.y).max())
    assert split.n_jac == split.n_steps + 1 and general.n_jac < general.n_steps


def test_the_schur_solve_is_the_dense_solve():
    rng = np.random.default_rng(7)
    n, s = 30, np.array([3, 8, 17, 29])
    a = sparse.random(n, n, density=0.15, random_state=3, format="csc") - 5.0 * sparse.eye(n, format="csc")
    block = rng.normal(size=(s.size, s.size))
    algebra = ra._Split(SplitJacobian(a, s, lambda y: block), n)
    algebra.update(0.0, np.zeros(n))
    j = a.toarray()
    j[np.ix_(s, s)] += block
    for c in (3.7, rd._MU_COMPLEX / 1e-3):
        b = rng.normal(size=n) + (1j * rng.normal(size=n) if isinstance(c, complex) else 0.0)
        x = algebra.factor(c).solve(b)
        ref = np.linalg.solve(c * np.eye(n) - j, b)
        np.testing.assert_allclose(x, ref, rtol=1e-11, atol=1e-12 * np.abs(ref).max())
    # the factorisation of one step size is kept and reused
    assert algebra.levels == 2
    algebra.factor(3.7)
    assert algebra.levels == 2


def test_dense_output_between_steps():
    # y' = cos t: the steps are long, the outputs fall between them
    fun = lambda t, y: np.cos(t)[None, :] * np.ones_like(y)  # noqa: E731
    jac = lambda t, y: sparse.csc_matrix((1, 1))              # noqa: E731
    t = np.linspace(0.0, 10.0, 1001)
    run = radau(fun, jac, (0.0, 10.0), np.zeros(1), t, rtol=1e-8, atol=np.array([1e-10]), newton_early_stop=True)
    assert run.n_steps < t.size // 2   # most outputs fall inside a step
    np.testing.assert_allclose(run.y[0], np.sin(t), rtol=0, atol=1e-7)


def test_a_bound_stops_the_run_where_it_is_reached():
    fun = lambda t, y: -np.ones_like(y)                       # noqa: E731  y = 1 - t
    jac = lambda t, y: sparse.csc_matrix((1, 1))               # noqa: E731
    t = np.linspace(0.0, 2.0, 21)
    run = radau(fun, jac, (0.0, 2.0), np.ones(1), t, rtol=1e-6, atol=np.array([1e-9]), newton_early_stop=True,
                bounds=(Bound(0, 5.0), Bound(0, 0.25)))
    assert run.event == 1
    assert run.t_event == pytest.approx(0.75, rel=0, abs=1e-12)
    np.testing.assert_allclose(run.t, t[t <= 0.75], rtol=0, atol=0)


def test_step_sizes_lie_on_the_grid():
    h = np.array([1e-5, 3.3e-4, 0.0123, 1.0, 7.0])
    on = np.array([rc.on_grid(x) for x in h])
    assert np.all(on <= h) and np.all(on > h / 2 ** (1 / rc.GRID))
    np.testing.assert_allclose(np.log2(on) * rc.GRID, np.round(np.log2(on) * rc.GRID), rtol=0, atol=1e-9)


@pytest.mark.parametrize("kw, match", [
    ({"t_span": (1.0, 1.0)}, "t_span"),
    ({"t_eval": np.array([0.5, 0.2])}, "t_eval"),
    ({"t_eval": np.array([2.0])}, "t_eval"),
    ({"rtol": 1e-17}, "rtol"),
])
def test_bad_arguments_are_named(kw, match):
    fun, jac = _linear([[-1.0]])
    args = {"t_span": (0.0, 1.0), "t_eval": np.array([0.0, 1.0]), "rtol": 1e-6}
    args.update(kw)
    with pytest.raises(ValueError, match=match):
        radau(fun, jac, args["t_span"], np.ones(1), args["t_eval"], rtol=args["rtol"], atol=np.array([1e-9]),
              newton_early_stop=True)


def test_a_right_hand_side_that_blows_up_is_an_error():
    fun = lambda t, y: y ** 2                                  # noqa: E731  y = 1/(1 - t)
    jac = lambda t, y: sparse.csc_matrix(np.diag(2.0 * y))     # noqa: E731
    with pytest.raises(RuntimeError, match="step size"):
        radau(fun, jac, (0.0, 2.0), np.ones(1), np.array([0.0, 2.0]), rtol=1e-6, atol=np.array([1e-9]),
              newton_early_stop=True)
