"""The simulator's Radau IIA integrator (hiirs.timedomain.radau): analytic cases, scipy's
Radau as the independent reference, the split Jacobian's Woodbury solve, bounds and errors."""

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


def _van_der_pol_chain(mu):
    """van der Pol (``mu``) on states 0-1 driving a stable linear chain: the split form."""
    n = 12
    a = sparse.lil_matrix((n, n))
    a[0, 1] = 1.0
    for k in range(2, n):
        a[k, k] = -10.0 * k
        a[k, k - 1] = 3.0
    a[1, n - 1] = 0.5
    a = a.tocsc()

    def fun(t, y):
        out = a @ y
        out[1] += mu * (1.0 - y[0] ** 2) * y[1] - y[0]
        return out

    def block(y):
        return np.array([[0.0, 0.0], [-2.0 * mu * y[0] * y[1] - 1.0, mu * (1.0 - y[0] ** 2)]])

    y0 = np.zeros(n)
    y0[0] = 2.0
    return fun, SplitJacobian(a, np.array([0, 1]), block), y0


def test_split_and_general_forms_against_scipy():
    # van der Pol with a linear chain attached: the nonlinearity sits on two states only
    fun, split_jac, y0 = _van_der_pol_chain(50.0)
    a, s, block = split_jac.constant, split_jac.indices, split_jac.block
    n = y0.size

    def jac(t, y):
        j = a.tolil()
        j[1, 0] += block(y)[1, 0]
        j[1, 1] += block(y)[1, 1]
        return j.tocsc()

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


def test_the_woodbury_solve_is_the_dense_solve():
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


def test_a_split_jacobian_without_a_block_is_its_constant_part():
    n = 6
    a = sparse.diags([-np.arange(1.0, n + 1.0), np.ones(n - 1)], [0, 1], format="csc")
    algebra = ra._Split(SplitJacobian(a, np.zeros(0, dtype=int), lambda y: np.zeros((0, 0))), n)
    algebra.update(0.0, np.zeros(n))
    b = np.arange(1.0, n + 1.0)
    np.testing.assert_allclose(algebra.factor(2.5).solve(b), np.linalg.solve(2.5 * np.eye(n) - a.toarray(), b),
                               rtol=1e-13, atol=0)


def test_a_run_reuses_the_factorisations_of_its_step_sizes():
    # every step size lies exactly on the grid, so each size visited is factorised once
    # (real and complex), however often the limit cycle comes back to it
    fun, split, y0 = _van_der_pol_chain(5.0)
    made = []
    original = ra._Split.__init__

    def spy(self, *args):
        original(self, *args)
        made.append(self)

    ra._Split.__init__ = spy
    try:
        run = radau(fun, split, (0.0, 60.0), y0, np.linspace(0.0, 60.0, 7), rtol=1e-6,
                    atol=np.full(y0.size, 1e-8), newton_early_stop=True)
    finally:
        ra._Split.__init__ = original
    (algebra,) = made
    sizes = {float(f"{(rd._MU_COMPLEX / c).real if isinstance(c, complex) else rd._MU_REAL / c:.12g}")
             for c in algebra.cache}
    exponents = np.log2(np.array(sorted(sizes))) * rc.GRID
    off_grid = np.abs(exponents - np.round(exponents)) > 1e-9
    assert off_grid.sum() <= 1                         # the last step, cut to the end of the span
    assert algebra.levels == len(algebra.cache) == 2 * len(sizes)     # each size factorised once
    assert run.n_steps > 5 * len(sizes)              # a limit cycle: the sizes come back


def test_a_right_hand_side_not_finite_at_a_step_start_is_an_error():
    # finite on the stages of the first step, not at its end: the derivative at the start of
    # the second step (which comes with its first Newton iteration) is not finite
    def fun(t, y):
        out = -np.ones_like(y)
        out[:, t > 0.3] = np.nan
        return out
    jac = lambda t, y: sparse.csc_matrix((1, 1))               # noqa: E731
    with pytest.raises(RuntimeError, match="not finite|step size"):
        radau(fun, jac, (0.0, 1.0), np.ones(1), np.array([0.0, 1.0]), rtol=1e-6, atol=np.array([1e-9]),
              newton_early_stop=True, max_step=0.25)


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
