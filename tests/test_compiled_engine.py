"""The compiled engine (method ``"RadauIIA-numba"``) against the numpy path it compiles."""

from __future__ import annotations

import numpy as np
import pytest

numba = pytest.importorskip("numba", reason="numba is not installed (optional extra hiirs[fast])")

from hiirs.config import build_model, load_config  # noqa: E402
from hiirs.config.physical import model_from_options  # noqa: E402
from hiirs.laws import kernels  # noqa: E402
from hiirs.numerics.ode import compiled  # noqa: E402
from hiirs.numerics.ode.radau import radau  # noqa: E402
from hiirs.road import RoadSpectrum  # noqa: E402
from hiirs.road.settings import coherence_model  # noqa: E402
from hiirs.road.wheels import synthesize_wheel_tracks  # noqa: E402
from hiirs.simulation.simulate import RoadInput, _bounds, simulate  # noqa: E402
from hiirs.simulation.split import _LawsOnS, split_assembly  # noqa: E402
from hiirs.simulation.split_compiled import compiled_radau, packed_laws  # noqa: E402

PRESETS = ("physical_hiirs", "paper", "full_car_hiirs", "full_car_shared_motor", "pitch_plane_his",
           "roll_plane_his", "full_car_physical")


def _physical(name: str = "physical_hiirs") -> tuple:
    cfg = load_config(name)
    model = build_model(cfg)
    return cfg, model, model.operating_point, model.assembly()


@pytest.fixture(scope="module")
def physical() -> tuple:
    cfg, model, op, asm = _physical()
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                     model.system.mechanics.wheel_positions, 20.0, 4.0, 1e-3, 1,
                                     band=cfg.analysis.band)
    return model, op, asm, RoadInput.from_tracks(tracks)


def test_available_and_method_listed():
    from hiirs.numerics.ode.methods import COMPILED_METHOD, METHODS
    assert compiled.AVAILABLE and kernels.AVAILABLE
    assert COMPILED_METHOD in METHODS


def _nonlinear_assembly(name: str) -> tuple:
    """The preset's nonlinear assembly and a state: at its operating point, or (a preset
    whose accumulators disagree on the charge) about 1.77 MPa at rest."""
    try:
        _, _, op, asm = _physical(name)
        return asm, op.state
    except Exception:
        asm = build_model(load_config(name), charge_pressure=1.77e6).assembly()
        return asm, np.asarray(asm.z0)


@pytest.mark.parametrize("name", PRESETS)
def test_kernels_equal_the_numpy_laws(name):
    try:
        asm, state = _nonlinear_assembly(name)
    except Exception as exc:                       # pragma: no cover - a preset that does not build
        pytest.skip(f"{name}: no nonlinear assembly ({exc})")
    if not asm.nonlinear_indices.size:
        pytest.skip(f"{name}: no nonlinear law")
    packed = packed_laws(asm)
    assert packed is not None, "every nonlinear law of the presets has a kernel"
    laws, s = _LawsOnS(asm), asm.nonlinear_indices
    rng = np.random.default_rng(1)
    y_op = state[s]
    # the operating point and states about it, a typical magnitude away (valves open and
    # shut, accumulators charged and drawn)
    columns = [y_op] + [y_op + rng.standard_normal(s.size) * asm.scale[s] for _ in range(8)]
    ys = np.ascontiguousarray(np.column_stack(columns))
    phi, jac = laws(ys)
    phi_c, jac_c = np.empty_like(phi), np.empty((ys.shape[1], s.size, s.size))
    kernels.laws_on_s(ys, *packed, phi_c, jac_c)
    assert np.isfinite(phi).all() and np.isfinite(jac).all()
    np.testing.assert_allclose(phi_c, phi, rtol=1e-12, atol=1e-12 * np.abs(phi).max())
    np.testing.assert_allclose(jac_c, jac, rtol=1e-12, atol=1e-12 * np.abs(jac).max())


def _runs(physical, span: float, rtol: float) -> tuple:
    model, op, asm, road = physical
    bounds, _ = _bounds(asm)
    t_eval = np.linspace(0.0, span, int(round(span / 1e-3)) + 1)
    kw = dict(rtol=rtol, atol=rtol * asm.scale, max_step=np.inf, bounds=bounds, progress=None)
    fast = compiled_radau(asm, road, (0.0, span), op.state, t_eval, **kw)
    return fast, kw, t_eval


def test_whole_run_equals_the_numpy_path(physical):
    span = 1.0
    fast, kw, t_eval = _runs(physical, span, 1e-3)
    asm, road, op = physical[2], physical[3], physical[1]
    ref = radau(split_assembly(asm, road), None, (0.0, span), op.state, t_eval, **kw)
    assert (fast.n_steps, fast.n_rejected) == (ref.n_steps, ref.n_rejected), "same step sequence"
    assert (fast.n_rhs, fast.n_jac, fast.n_lu) == (ref.n_rhs, ref.n_jac, ref.n_lu)
    np.testing.assert_array_equal(fast.t, ref.t)
    magnitude = np.abs(ref.y).max(axis=1, keepdims=True) + asm.scale[:, None] * 1e-3
    assert np.max(np.abs(fast.y - ref.y) / magnitude) < 1e-9


def test_both_within_their_error_of_a_tight_run(physical):
    span = 0.3
    fast, kw, t_eval = _runs(physical, span, 1e-3)
    asm, road, op = physical[2], physical[3], physical[1]
    ref = radau(split_assembly(asm, road), None, (0.0, span), op.state, t_eval, **kw)
    tight = _runs(physical, span, 1e-8)[0]
    magnitude = np.abs(tight.y).max(axis=1, keepdims=True) + asm.scale[:, None]
    err_fast = np.max(np.abs(fast.y - tight.y) / magnitude)
    err_ref = np.max(np.abs(ref.y - tight.y) / magnitude)
    # each within its integration error (rtol = 1e-3: a global error of some ten rtol,
    # measured 1.04e-2 of one state's range, 9.6e-3 with the paper's torque efficiency),
    # and the two alike
    assert err_fast < 2e-2 and err_ref < 2e-2
    assert abs(err_fast - err_ref) < 0.1 * max(err_fast, err_ref) + 1e-12


def test_simulate_dispatches_and_falls_back(physical):
    model, op, asm, road = physical
    t_eval = np.linspace(0.0, 0.1, 101)
    args = (model, road, (0.0, 0.1), t_eval)
    kw = dict(rtol=1e-3, atol=1e-3)
    own = simulate(*args, method="RadauIIA", **kw)
    fast = simulate(*args, method="RadauIIA-numba", **kw)
    assert (fast.n_rhs, fast.n_jac) == (own.n_rhs, own.n_jac)
    np.testing.assert_allclose(fast.node_pressure, own.node_pressure, rtol=1e-9, atol=1e-3)
    # an energy run takes the compiled loop too, its quadratures as passengers
    e_own = simulate(*args, method="RadauIIA", energy=True, **kw)
    e_fast = simulate(*args, method="RadauIIA-numba", energy=True, **kw)
    assert (e_fast.n_rhs, e_fast.n_jac) == (e_own.n_rhs, e_own.n_jac)
    np.testing.assert_allclose(e_fast.node_pressure, e_own.node_pressure, rtol=1e-9, atol=1e-3)


@pytest.mark.parametrize("name", PRESETS)
def test_compiled_energy_rates_equal_the_numpy_terms(name):
    """The passengers' kernel against ``EnergyTerms.rates`` at random states about the
    operating point (every rate: tyres, dampers, linear forms, valves, accumulators)."""
    from hiirs.laws import kernels_energy
    from hiirs.simulation.energy import energy_terms
    from hiirs.simulation.energy_compiled import packed_energy
    try:
        asm, state = _nonlinear_assembly(name)
    except Exception as exc:                       # pragma: no cover - a preset that does not build
        pytest.skip(f"{name}: no nonlinear assembly ({exc})")
    terms = energy_terms(asm)
    packed = packed_energy(terms)
    assert packed is not None, "every nonlinear law of the presets has a compiled dissipation"
    assert packed[3] == len(terms.rate_names)
    rng = np.random.default_rng(3)
    r = len(terms.tyres)
    # a tenth of a typical magnitude about the operating point (valves open and shut)
    z = state[:, None] + 0.1 * rng.standard_normal((state.size, 8)) * asm.scale[:, None]
    u = 0.01 * rng.standard_normal((2 * r, 8))
    ref = terms.rates(z, u)
    out = np.zeros_like(ref)
    kernels_energy.energy_rates(np.ascontiguousarray(np.vstack([z, u])), packed[1], packed[2], out)
    assert np.isfinite(ref).all()
    np.testing.assert_allclose(out, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max(axis=1, keepdims=True).max())
    for row in range(ref.shape[0]):
        assert np.abs(out[row] - ref[row]).max() <= 1e-12 * np.abs(ref[row]).max() + 1e-300


def test_energy_run_equals_the_numpy_path(physical):
    """A whole energy run, compiled: the numpy path's steps, states and energies."""
    model, op, asm, road = physical
    span = 0.2
    args = (model, road, (0.0, span), np.linspace(0.0, span, 201))
    own = simulate(*args, method="RadauIIA", energy=True)
    fast = simulate(*args, method="RadauIIA-numba", energy=True)
    assert (fast.n_rhs, fast.n_jac) == (own.n_rhs, own.n_jac), "same step sequence"
    for field in ("displacement", "velocity", "node_pressure"):
        a, b = getattr(own, field), getattr(fast, field)
        assert np.abs(b - a).max() <= 1e-9 * np.abs(a).max()
    ca, cb = own.energy.cumulative, fast.energy.cumulative
    assert np.abs(cb - ca).max() <= 1e-9 * np.abs(ca).max()
    np.testing.assert_allclose(fast.energy.stored, own.energy.stored, rtol=0,
                               atol=1e-9 * np.abs(own.energy.stored).max())
    assert fast.energy.balance().relative_residual <= 1e-6


def test_energy_run_steps_as_the_numpy_solver(physical):
    """The compiled loop with passengers against ``radau`` with them: the same steps,
    rejections, factorisations and counts, and states equal to 1e-9 of their ranges, or
    (rtol = 1e-6 makes 1 860 steps, whose rounding the run amplifies to about that level:
    6-9e-10 on one machine) within three times the numpy run's own change when its start
    moves by 1e-15 relative."""
    from hiirs.simulation.energy import augment, energy_terms
    model, op, asm, road = physical
    terms = energy_terms(asm)
    _, _, z0, scale = augment(terms, None, None, road)
    z0 = np.concatenate([op.state, z0[asm.z0.size:]])
    span = 0.2
    bounds, _ = _bounds(asm)
    t_eval = np.linspace(0.0, span, 201)
    kw = dict(rtol=1e-6, atol=1e-6 * scale, max_step=np.inf, bounds=bounds, progress=None)
    ref = radau(split_assembly(asm, road), lambda t, zz: terms.rates(zz, road(t)), (0.0, span), z0, t_eval, **kw)
    fast = compiled_radau(asm, road, (0.0, span), z0, t_eval, **kw, energy=terms)
    assert (fast.n_steps, fast.n_rejected) == (ref.n_steps, ref.n_rejected)
    assert (fast.n_rhs, fast.n_jac, fast.n_lu) == (ref.n_rhs, ref.n_jac, ref.n_lu)
    magnitude = np.abs(ref.y).max(axis=1, keepdims=True) + np.minimum(scale, 1.0)[:, None] * 1e-3
    diff = np.max(np.abs(fast.y - ref.y) / magnitude)
    if diff >= 1e-9:
        own = 0.0
        for seed in range(2):
            z1 = z0 * (1 + 1e-15 * np.random.default_rng(seed).standard_normal(z0.size))
            pert = radau(split_assembly(asm, road), lambda t, zz: terms.rates(zz, road(t)), (0.0, span), z1,
                         t_eval, **kw)
            own = max(own, np.max(np.abs(pert.y - ref.y) / magnitude))
        assert diff < 3 * own < 1e-8, (diff, own)


def test_a_crossed_bound_stops_both_alike(physical):
    from hiirs.numerics.ode.radau import Bound
    model, op, asm, road = physical
    k = int(asm.nonlinear_indices[-1])             # an accumulator's oil volume
    span = 0.5
    t_eval = np.linspace(0.0, span, 501)
    ref_free = radau(split_assembly(asm, road), None, (0.0, span), op.state, t_eval, rtol=1e-3,
                     atol=1e-3 * asm.scale, max_step=np.inf, bounds=[], progress=None)
    # a bound the free run crosses: its volume's value midway between start and extreme
    excursion = ref_free.y[k] - op.state[k]
    j = int(np.argmax(np.abs(excursion)))
    bounds = [Bound(0, -1.0), Bound(k, float(op.state[k] + 0.5 * excursion[j]))]
    kw = dict(rtol=1e-3, atol=1e-3 * asm.scale, max_step=np.inf, bounds=bounds, progress=None)
    ref = radau(split_assembly(asm, road), None, (0.0, span), op.state, t_eval, **kw)
    seen = []
    fast = compiled_radau(asm, road, (0.0, span), op.state, t_eval, **{**kw, "progress": seen.append})
    assert ref.event == fast.event == 1
    assert abs(fast.t_event - ref.t_event) <= 1e-9 * span
    np.testing.assert_array_equal(fast.t, ref.t)
    magnitude = np.abs(ref.y).max(axis=1, keepdims=True) + asm.scale[:, None] * 1e-3
    assert np.max(np.abs(fast.y - ref.y) / magnitude) < 1e-9
    assert seen == sorted(seen) and all(0.0 < t <= fast.t_event for t in seen)


def test_without_numba_the_method_is_the_numpy_path(physical, monkeypatch):
    model, op, asm, road = physical
    t_eval = np.linspace(0.0, 0.05, 51)
    args = (model, road, (0.0, 0.05), t_eval)
    kw = dict(rtol=1e-3, atol=1e-3)
    own = simulate(*args, method="RadauIIA", **kw)
    monkeypatch.setattr(compiled, "AVAILABLE", False)
    fallback = simulate(*args, method="RadauIIA-numba", **kw)
    np.testing.assert_array_equal(fallback.node_pressure, own.node_pressure)
    assert (fallback.n_rhs, fallback.n_jac) == (own.n_rhs, own.n_jac)


def test_the_simulator_imports_without_loading_numba():
    import subprocess
    import sys
    code = "import sys, hiirs.simulation.simulate; print('numba' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize("name", ["paper", "pitch_plane_his", "full_car_hiirs"])
def test_other_presets_run_as_the_numpy_path(name):
    """The other presets with their nonlinear laws about 1.77 MPa, from rest: the same
    counts and pressures over a short run."""
    cfg = load_config(name)
    model = build_model(cfg, charge_pressure=1.77e6)
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                     model.system.mechanics.wheel_positions, 20.0, 2.0, 1e-3, 1,
                                     band=cfg.analysis.band)
    road = RoadInput.from_tracks(tracks)
    args = (model, road, (0.0, 0.1), np.linspace(0.0, 0.1, 101))
    kw = dict(rtol=1e-3, atol=1e-3, initial_state=model.assembly().z0)
    own = simulate(*args, method="RadauIIA", **kw)
    fast = simulate(*args, method="RadauIIA-numba", **kw)
    assert (fast.n_rhs, fast.n_jac) == (own.n_rhs, own.n_jac)
    np.testing.assert_allclose(fast.node_pressure, own.node_pressure, rtol=0,
                               atol=1e-9 * np.abs(own.node_pressure).max())
    np.testing.assert_allclose(fast.displacement, own.displacement, rtol=0,
                               atol=1e-9 * np.abs(own.displacement).max())


@pytest.mark.parametrize("name", ["paper", "roll_plane_his", "full_car_hiirs"])
def test_linear_laws_run_compiled_as_the_numpy_path(name):
    """Without a nonlinear part (every law linear) the compiled engine runs too: its first
    iterate is the solution, as on the numpy path; the same counts and the same outputs."""
    cfg = load_config(name)
    model = model_from_options(cfg, linear=True)
    assert not model.assembly().nonlinear_indices.size
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                     model.system.mechanics.wheel_positions, 20.0, 2.0, 1e-3, 1,
                                     band=cfg.analysis.band)
    args = (model, RoadInput.from_tracks(tracks), (0.0, 1.0), np.linspace(0.0, 1.0, 1001))
    own = simulate(*args, method="RadauIIA", rtol=1e-3, atol=1e-3)
    fast = simulate(*args, method="RadauIIA-numba", rtol=1e-3, atol=1e-3)
    assert fast.engine == "RadauIIA-numba" and fast.fallback == ""
    assert (fast.n_rhs, fast.n_jac) == (own.n_rhs, own.n_jac) and own.n_jac == 0
    for field in ("displacement", "node_pressure", "acceleration"):
        a, b = getattr(fast, field), getattr(own, field)
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-9 * np.abs(b).max(), err_msg=field)
    own, fast = (simulate(*args, method=m, rtol=1e-3, atol=1e-3, energy=True) for m in ("RadauIIA", "RadauIIA-numba"))
    assert fast.engine == "RadauIIA-numba" and fast.n_rhs == own.n_rhs
    np.testing.assert_allclose(fast.energy.balance().relative_residual, own.energy.balance().relative_residual,
                               rtol=1e-6)


def test_slots_evicted_give_the_same_run(physical, monkeypatch):
    """Two slots (every few steps a size is made again): the same steps and outputs,
    only more factorisations."""
    from hiirs.numerics.ode import compiled_slots
    monkeypatch.setattr(compiled_slots, "SLOTS", 2)
    span = 0.1
    fast, kw, t_eval = _runs(physical, span, 1e-3)
    asm, road, op = physical[2], physical[3], physical[1]
    ref = radau(split_assembly(asm, road), None, (0.0, span), op.state, t_eval, **kw)
    assert (fast.n_steps, fast.n_rejected, fast.n_rhs) == (ref.n_steps, ref.n_rejected, ref.n_rhs)
    assert fast.n_lu > ref.n_lu
    magnitude = np.abs(ref.y).max(axis=1, keepdims=True) + asm.scale[:, None] * 1e-3
    assert np.max(np.abs(fast.y - ref.y) / magnitude) < 1e-9


@pytest.mark.parametrize("name", PRESETS)
def test_sparse_lu_with_diagonal_pivots_solves_as_superlu(name):
    """The compiled factorisation of c I − A (diagonal pivots, fixed order) on every preset
    and over the step sizes' range: backward error at rounding level, solutions as
    SuperLU's (partial pivoting)."""
    from scipy import sparse
    from scipy.sparse.linalg import splu
    from hiirs.numerics.ode import compiled_sparse as cs
    from hiirs.numerics.ode.radau_tableau import MU_COMPLEX, MU_REAL
    asm = _nonlinear_assembly(name)[0]
    a = sparse.csc_matrix(asm.a)
    n = a.shape[0]
    sym = cs.analyse(a)
    rng = np.random.default_rng(2)
    for h in (1e-8, 1e-6, 1e-4, 1e-2, 1.0):
        for c in (MU_REAL / h, MU_COMPLEX / h):
            dtype = np.complex128 if isinstance(c, complex) else np.float64
            l_val, u_val = np.zeros(sym[6].size, dtype), np.zeros(sym[8].size, dtype)
            u_inv, work = np.zeros(n, dtype), np.zeros(n, dtype)
            assert cs.factor(sym, c, l_val, u_val, u_inv, work)
            assert not work.any(), "the work array is left zero"
            b = rng.standard_normal(n).astype(dtype)
            x = cs.solve(sym, l_val, u_val, u_inv, b)
            assert cs.backward_error(sym, c, x, b) < 1e-14
            ref = splu(sparse.csc_matrix(c * sparse.identity(n, dtype=dtype, format="csc") - a)).solve(b)
            assert np.abs(x - ref).max() <= 1e-8 * np.abs(ref).max()


def test_a_factorisation_failing_its_check_takes_the_numpy_path(physical, monkeypatch):
    model, op, asm, road = physical
    t_eval = np.linspace(0.0, 0.05, 51)
    args = (model, road, (0.0, 0.05), t_eval)

    def refuse(*_, **__):
        raise compiled.PivotFallback("test")

    own = simulate(*args, method="RadauIIA", rtol=1e-3, atol=1e-3)
    monkeypatch.setattr(compiled, "radau_compiled", refuse)
    fallback = simulate(*args, method="RadauIIA-numba", rtol=1e-3, atol=1e-3)
    np.testing.assert_array_equal(fallback.node_pressure, own.node_pressure)


def test_a_synthesised_road_takes_the_compiled_path(physical, monkeypatch):
    """The command line's road (SynthesisedRoad) evaluates a RoadInput record: the
    compiled engine takes it, with the numpy path's results."""
    from hiirs.simulation.inputs import SynthesisedRoad
    model, op, asm, _ = physical
    road = SynthesisedRoad.from_config(load_config("physical_hiirs"), model.system.mechanics, "C", 20.0, 2.0, 0)
    calls = []
    inner = compiled.radau_compiled
    monkeypatch.setattr(compiled, "radau_compiled", lambda *a, **k: calls.append(1) or inner(*a, **k))
    t_eval = np.linspace(0.0, 0.2, 201)
    args = (model, road, (0.0, 0.2), t_eval)
    fast = simulate(*args, method="RadauIIA-numba", rtol=1e-3, atol=1e-3)
    own = simulate(*args, method="RadauIIA", rtol=1e-3, atol=1e-3)
    assert calls, "the compiled engine ran"
    assert (fast.n_rhs, fast.n_jac) == (own.n_rhs, own.n_jac)
    np.testing.assert_allclose(fast.node_pressure, own.node_pressure, rtol=0,
                               atol=1e-9 * np.abs(own.node_pressure).max())


def _inputs(mech) -> dict:
    from hiirs.simulation.inputs import BumpInput, SineInput
    from hiirs.simulation.wheel_series import WheelSeries

    ts = np.linspace(0.0, 2.0, 201)
    rows = 0.01 * np.sin(2 * np.pi * 1.5 * ts)[:, None] * np.linspace(1.0, -0.5, len(mech.road_names))
    return {"sine": SineInput.pattern(2.0, 0.01, mech, "anti"),
            "bump": BumpInput.at_speed(0.05, 0.5, 10.0, mech, start=0.2),
            "csv": WheelSeries(ts + 0.1, rows, mech.road_names)}


@pytest.mark.parametrize("kind", ["sine", "bump", "csv"])
def test_the_compiled_road_input_is_the_inputs_own(kind):
    """Each input's compiled form gives its u = [ξ, ξ̇] at one time and at several, before,
    inside and after a CSV's span and across a bump's ends."""
    from hiirs.numerics.ode.compiled_passengers import road_input

    model = build_model(load_config("physical_hiirs"))
    inp = _inputs(model.system.mechanics)[kind]
    params, table = inp.compiled_forcing()
    frc = (None, None, np.ascontiguousarray(table), np.asarray(params, dtype=np.float64))
    t = np.concatenate(([-1.0, 0.0, 0.1, 0.2, 2.1], np.random.default_rng(3).uniform(-0.5, 3.0, 300)))
    want = inp(t)
    np.testing.assert_allclose(road_input(frc, t), want, rtol=0.0, atol=1e-14 * np.abs(want).max())
    one = np.column_stack([road_input(frc, np.array([x]))[:, 0] for x in t])
    np.testing.assert_allclose(one, want, rtol=0.0, atol=1e-14 * np.abs(want).max())


def test_sine_bump_and_csv_inputs_run_compiled_as_the_numpy_path():
    """The sine, bump and CSV inputs take the compiled engine: the sine and the CSV with the
    numpy path's steps and its numbers to 1e-9 of a range; the bump (a rounding of its
    cosine flips a step decision at its start) within its integration error of an rtol =
    1e-9 run, as the numpy path."""
    model = build_model(load_config("physical_hiirs"))
    t = np.linspace(0.0, 1.0, 501)
    for kind, inp in _inputs(model.system.mechanics).items():
        runs = {m: simulate(model, inp, (0.0, 1.0), t, rtol=1e-6, atol=1e-6, method=m, max_step=inp.max_step)
                for m in ("RadauIIA-numba", "RadauIIA")}
        fast, plain = runs["RadauIIA-numba"], runs["RadauIIA"]
        assert fast.engine == "RadauIIA-numba" and fast.fallback == "", (kind, fast.fallback)
        span = np.ptp(plain.node_pressure)
        if kind != "bump":
            assert fast.n_rhs == plain.n_rhs, kind
            np.testing.assert_allclose(fast.node_pressure, plain.node_pressure, rtol=0.0, atol=1e-9 * span)
            continue
        tight = simulate(model, inp, (0.0, 1.0), t, rtol=1e-9, atol=1e-9, method="RadauIIA-numba",
                         max_step=inp.max_step)
        for run in (fast, plain):
            assert np.abs(run.node_pressure - tight.node_pressure).max() <= 3e-6 * span


def test_a_signal_stops_a_run_without_a_progress_display_at_once(monkeypatch):
    """The compiled loop returns to Python every ``PAUSE_EVERY`` steps whether a progress display is
    given or not, so that the interpreter runs its signal handlers: a SIGINT that arrives during a run
    stops it there. (The loop used to return only for a display: ``hiirs simulate --no-progress`` or
    a library run ignored Ctrl-C and SIGTERM until the run's end, for ever on a bump a micrometre long.)

    The signal is sent from another thread once the loop has taken a step (the loop holds no GIL);
    the verdict is where the run stopped, not when.
    """
    import os
    import signal
    import threading
    import time

    from hiirs.numerics.ode.compiled_newton import F_T

    cfg = load_config("physical_hiirs")
    model = build_model(cfg)
    span = 60.0
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                     model.system.mechanics.wheel_positions, 20.0, span, 1e-3, 3,
                                     band=cfg.analysis.band)
    seen, real = [], compiled._advance

    def spy(*args):
        seen.append(args[13])                        # the run's floats: fs[F_T] is the time reached
        return real(*args)

    class Stopped(Exception):
        pass

    def stop(signum, frame):
        raise Stopped

    def send():
        while not (seen and seen[-1][F_T] > 0.0):   # inside the loop, a step taken
            time.sleep(1e-3)
        os.kill(os.getpid(), signal.SIGINT)

    monkeypatch.setattr(compiled, "_advance", spy)
    previous = signal.signal(signal.SIGINT, stop)
    sender = threading.Thread(target=send, daemon=True)
    try:
        sender.start()
        with pytest.raises(Stopped):
            simulate(model, RoadInput.from_tracks(tracks), (0.0, span), np.linspace(0.0, span, 61),
                     method="RadauIIA-numba", rtol=1e-3, atol=1e-3, energy=False)
    finally:
        sender.join()
        signal.signal(signal.SIGINT, previous)
    assert 0.0 < seen[-1][F_T] < span, seen[-1][F_T]  # stopped where the loop came back, not at the end


def test_a_borrowed_view_reads_and_writes_its_owners_memory():
    from numba import njit

    from hiirs.numerics.ode.compiled_loop import borrowed

    @njit
    def through(pair, x):
        (a, b), y = borrowed((pair, x))
        a[0] = 7.0                               # a write reaches the owner
        return a.sum() + b[1] + y[2, 1]

    a, b, x = np.arange(3.0), np.arange(4, dtype=np.int64), np.arange(6.0).reshape(3, 2)
    assert through((a, b), x) == 7.0 + 1.0 + 2.0 + 1 + 5.0
    assert a[0] == 7.0
