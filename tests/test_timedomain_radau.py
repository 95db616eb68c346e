"""The simulator's Radau IIA integrator (hiirs.numerics.ode.radau): analytic cases, scipy's
Radau as the independent reference, the reduced Newton iteration against Newton's method
on the whole system written out densely, passengers, bounds and errors."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import sparse
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from hiirs.numerics.ode import radau_algebra as ra
from hiirs.numerics.ode import radau_control as rc
from hiirs.numerics.ode import radau_newton as rn
from hiirs.numerics.ode import radau_tableau as rt
from hiirs.numerics.ode.radau import Bound, Semilinear, radau


def _system(a, indices=(), nonlinear=None, forcing=None):
    """``ẏ = a y + forcing(t) + P φ(y_S)``; ``nonlinear(y_S) -> (φ, J)`` on columns."""
    a = sparse.csr_matrix(np.asarray(a, dtype=float))
    n = a.shape[0]
    indices = np.asarray(indices, dtype=np.intp)

    def none(y_s):
        return np.zeros((0, y_s.shape[1])), np.zeros((y_s.shape[1], 0, 0))

    return Semilinear(a, indices, forcing or (lambda t: np.zeros((n, np.size(t)))), nonlinear or none)


def _run(system, t_span, y0, t_eval, rtol, atol, passengers=None, max_step=np.inf, bounds=()):
    return radau(system, passengers, t_span, np.asarray(y0, dtype=float), t_eval, rtol=rtol,
                 atol=np.broadcast_to(atol, np.shape(y0)), max_step=max_step, bounds=bounds, progress=None)


def test_stiff_linear_system_against_the_matrix_exponential():
    a = np.array([[-1.0, 20.0, 0.0], [-20.0, -1.0, 0.0], [0.0, 1.0, -1e4]])   # an oscillator feeding a stiff mode
    y0 = np.array([1.0, 0.0, 0.5])
    t = np.linspace(0.0, 1.0, 41)
    run = _run(_system(a), (0.0, 1.0), y0, t, 1e-9, 1e-12)
    exact = np.stack([expm(a * tk) @ y0 for tk in t], axis=1)
    np.testing.assert_allclose(run.y, exact, rtol=0, atol=2e-8)
    np.testing.assert_array_equal(run.t, t)
    assert run.event is None and run.n_steps > 0 and run.n_rhs > run.n_steps


def _van_der_pol_chain(mu):
    """van der Pol (``mu``) on states 0-1 driving a stable linear chain: ``φ`` on two states."""
    n = 12
    a = sparse.lil_matrix((n, n))
    a[0, 1] = 1.0
    for k in range(2, n):
        a[k, k] = -10.0 * k
        a[k, k - 1] = 3.0
    a[1, n - 1] = 0.5
    a = a.toarray()

    def nonlinear(y_s):                 # φ = [0, μ (1 − y0²) y1 − y0] and its Jacobian
        phi = np.zeros_like(y_s)
        phi[1] = mu * (1.0 - y_s[0] ** 2) * y_s[1] - y_s[0]
        jac = np.zeros((y_s.shape[1], 2, 2))
        jac[:, 1, 0] = -2.0 * mu * y_s[0] * y_s[1] - 1.0
        jac[:, 1, 1] = mu * (1.0 - y_s[0] ** 2)
        return phi, jac

    y0 = np.zeros(n)
    y0[0] = 2.0
    return _system(a, [0, 1], nonlinear), y0


def _whole(system):
    """The same system with every state in the nonlinear part (no linear part)."""
    n, s = system.linear.shape[0], system.indices

    def nonlinear(y):
        out = system.rhs(np.zeros(y.shape[1]), y)
        jac = np.repeat(system.linear.toarray()[None], y.shape[1], axis=0)
        jac[np.ix_(np.arange(y.shape[1]), s, s)] += system.nonlinear(y[s])[1]
        return out, jac

    return _system(np.zeros((n, n)), np.arange(n), nonlinear)


def test_split_and_whole_systems_against_scipy():
    # van der Pol with a linear chain attached: the nonlinearity sits on two states only;
    # the same system with every state in the nonlinear part is the other form
    system, y0 = _van_der_pol_chain(50.0)
    n = y0.size
    t = np.linspace(0.0, 3.0, 61)
    runs = [_run(form, (0.0, 3.0), y0, t, 1e-6, 1e-8) for form in (system, _whole(system))]
    ref = solve_ivp(lambda tt, y: system.rhs(np.array([tt]), y[:, None])[:, 0], (0.0, 3.0), y0, method="Radau",
                    t_eval=t, rtol=1e-10, atol=1e-12,
                    jac=lambda tt, y: _whole(system).nonlinear(y[:, None])[1][0])
    # against scipy's Radau at a far tighter tolerance: the error is of the tolerance's order
    for run in runs:
        np.testing.assert_allclose(run.y, ref.y, rtol=0, atol=1e-4 * np.abs(ref.y).max())
    # φ is taken at the three stages of every iteration and at every step's start
    assert runs[0].n_jac > 3 * runs[0].n_steps
    assert n == runs[1].y.shape[0]


def test_the_reduced_iterate_is_newtons_iterate_on_the_whole_system():
    # one Newton iteration from a guess, each stage with its own Jacobian, written out in
    # full (3n × 3n) and solved densely, against the iteration on the values on S
    rng = np.random.default_rng(7)
    n, s = 20, np.array([3, 8, 17])
    a = (sparse.random(n, n, density=0.2, random_state=7) - 5.0 * sparse.eye(n)).toarray()
    m_cubic = rng.normal(size=(s.size, s.size))

    def nonlinear(y_s):                 # φ = M y_S³: a Jacobian that changes with the state
        return m_cubic @ y_s ** 3, np.einsum("ab,bm->mab", m_cubic, 3.0 * y_s ** 2)

    def forcing(t):
        return np.outer(np.linspace(1.0, 2.0, n), np.sin(3.0 * np.asarray(t)))

    system = _system(a, s, nonlinear, forcing)
    t0, h = 0.3, 0.05
    y = rng.normal(size=n)
    z0 = 0.1 * rng.normal(size=(3, n))
    step = ra.IterationMatrices(system.linear, system.indices).step(h)
    got = rn.collocation(system, t0, y, step, h, z0, np.ones(n), np.inf, 1.0, True)
    assert got.converged and got.iterations == 1
    # dense: R(W) = Λ/h W − (T⁻¹ ⊗ I) F(y + (T ⊗ I) W); W₁ = W₀ − R'(W₀)⁻¹ R(W₀)
    times = t0 + h * rt.C
    stages = y[:, None] + z0.T
    f = system.rhs(times, stages).T.ravel()
    jac = np.zeros((3 * n, 3 * n))
    for i in range(3):
        j = a.copy()
        j[np.ix_(s, s)] += nonlinear(stages[s, i:i + 1])[1][0]
        jac[i * n:(i + 1) * n, i * n:(i + 1) * n] = j
    t_big, ti_big = np.kron(rt.T, np.eye(n)), np.kron(rt.TI, np.eye(n))
    w0 = ti_big @ z0.ravel()
    residual = np.kron(rt.LAM / h, np.eye(n)) @ w0 - ti_big @ f
    w1 = w0 - np.linalg.solve(np.kron(rt.LAM / h, np.eye(n)) - ti_big @ jac @ t_big, residual)
    ref = (t_big @ w1).reshape(3, n)
    np.testing.assert_allclose(got.z, ref, rtol=0, atol=1e-11 * np.abs(ref).max())
    # the step's start: ẏ and φ's Jacobian there
    np.testing.assert_allclose(got.f_start, system.rhs(np.array([t0]), y[:, None])[:, 0], rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(got.block_start, nonlinear(y[s, None])[1][0], rtol=1e-15, atol=0)
    # iterated to convergence, the stages solve the collocation equations Z = h A F(y + Z)
    done = rn.collocation(system, t0, y, step, h, z0, np.full(n, 1e-12), 1e-3, 1.0, False)
    assert done.converged
    f_done = system.rhs(times, y[:, None] + done.z.T)
    np.testing.assert_allclose(done.z, h * rt.A_RADAU @ f_done.T, rtol=0, atol=1e-12)


def test_the_error_filter_is_the_dense_solve():
    rng = np.random.default_rng(3)
    n, s, h = 25, np.array([2, 9, 24]), 2e-3
    a = sparse.random(n, n, density=0.15, random_state=3, format="csc") - 5.0 * sparse.eye(n, format="csc")
    block = rng.normal(size=(s.size, s.size))
    matrices = ra.IterationMatrices(a, s)
    b = rng.normal(size=n)
    j0 = a.toarray()
    j0[np.ix_(s, s)] += block
    ref = np.linalg.solve(rt.MU_REAL / h * np.eye(n) - j0, b)
    np.testing.assert_allclose(matrices.step(h).start(block)(b), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    # the factorisations of one step size are kept and reused
    assert matrices.levels == 2
    matrices.step(h)
    assert matrices.levels == 2


def test_a_linear_system_takes_one_iteration_per_step():
    run = _run(_system([[-2.0, 1.0], [0.0, -30.0]]), (0.0, 1.0), [1.0, 1.0], np.array([1.0]), 1e-8, 1e-10)
    exact = expm(np.array([[-2.0, 1.0], [0.0, -30.0]])) @ np.ones(2)
    np.testing.assert_allclose(run.y[:, -1], exact, rtol=1e-7, atol=1e-10)
    assert run.n_jac == 0


def test_passengers_ride_on_the_collocation():
    # y' = −y, q' = y² (a quadrature of the state): q = (1 − e^{−2t})/2
    t = np.linspace(0.0, 2.0, 21)
    run = _run(_system([[-1.0]]), (0.0, 2.0), [1.0, 0.0], t, 1e-9, 1e-12,
               passengers=lambda tt, y: y[:1] ** 2)
    np.testing.assert_allclose(run.y[0], np.exp(-t), rtol=0, atol=1e-8)
    np.testing.assert_allclose(run.y[1], 0.5 * (1.0 - np.exp(-2.0 * t)), rtol=0, atol=1e-8)


def test_a_run_reuses_the_factorisations_of_its_step_sizes():
    # every step size lies exactly on the grid, so each size visited is factorised once
    # (real and complex), however often the limit cycle comes back to it
    system, y0 = _van_der_pol_chain(5.0)
    made = []
    original = ra.IterationMatrices.__init__

    def spy(self, *args):
        original(self, *args)
        made.append(self)

    ra.IterationMatrices.__init__ = spy
    try:
        run = _run(system, (0.0, 60.0), y0, np.linspace(0.0, 60.0, 7), 1e-6, 1e-8)
    finally:
        ra.IterationMatrices.__init__ = original
    (matrices,) = made
    sizes = np.array(sorted(matrices.cache))
    exponents = np.log2(sizes) * rc.GRID
    off_grid = np.abs(exponents - np.round(exponents)) > 1e-9
    assert off_grid.sum() <= 1                         # the last step, cut to the end of the span
    assert matrices.levels == run.n_lu == 2 * sizes.size     # each size factorised once
    assert run.n_steps > 5 * sizes.size              # a limit cycle: the sizes come back


def test_a_right_hand_side_not_finite_at_a_step_start_is_an_error():
    # finite on the stages of the first step, not at its end: the derivative at the start of
    # the second step (which comes with its first Newton iteration) is not finite
    def forcing(t):
        out = -np.ones((1, np.size(t)))
        out[:, np.asarray(t) > 0.3] = np.nan
        return out
    with pytest.raises(RuntimeError, match="not finite|step size"):
        _run(_system([[0.0]], forcing=forcing), (0.0, 1.0), [1.0], np.array([0.0, 1.0]), 1e-6, 1e-9, max_step=0.25)


def test_dense_output_between_steps():
    # y' = cos t: the steps are long, the outputs fall between them
    t = np.linspace(0.0, 10.0, 1001)
    run = _run(_system([[0.0]], forcing=lambda tt: np.cos(np.asarray(tt))[None, :]), (0.0, 10.0), [0.0], t,
               1e-8, 1e-10)
    assert run.n_steps < t.size // 2   # most outputs fall inside a step
    np.testing.assert_allclose(run.y[0], np.sin(t), rtol=0, atol=1e-7)


def test_a_bound_stops_the_run_where_it_is_reached():
    t = np.linspace(0.0, 2.0, 21)                              # y = 1 − t
    run = _run(_system([[0.0]], forcing=lambda tt: -np.ones((1, np.size(tt)))), (0.0, 2.0), [1.0], t, 1e-6, 1e-9,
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
    ({"y0": [1.0, 2.0]}, "y0"),
])
def test_bad_arguments_are_named(kw, match):
    args = {"t_span": (0.0, 1.0), "t_eval": np.array([0.0, 1.0]), "rtol": 1e-6, "y0": [1.0]}
    args.update(kw)
    with pytest.raises(ValueError, match=match):
        radau(_system([[-1.0]]), None, args["t_span"], np.asarray(args["y0"]), args["t_eval"], rtol=args["rtol"],
              atol=np.array([1e-9]), max_step=np.inf, bounds=(), progress=None)


def test_a_right_hand_side_that_blows_up_is_an_error():
    def nonlinear(y_s):                 # y' = y²: y = 1/(1 − t)
        return y_s ** 2, (2.0 * y_s.T)[:, :, None]
    with pytest.raises(RuntimeError, match="step size"):
        _run(_system([[0.0]], [0], nonlinear), (0.0, 2.0), [1.0], np.array([0.0, 2.0]), 1e-6, 1e-9)


def test_a_previous_error_of_zero_leaves_the_step_factor_to_the_present_error():
    # the predictive ratio (error_old/error)^(1/4) would be zero, and so the next step
    assert rc.predict_factor(1e-3, 2e-3, 0.5, 0.0) == pytest.approx(rc.predict_factor(1e-3, None, 0.5, None),
                                                                    rel=1e-15, abs=0)
    assert rc.predict_factor(1e-3, 2e-3, 0.5, 0.0) > 1.0
