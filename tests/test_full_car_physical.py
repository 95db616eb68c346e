"""The physical full car (``full_car_physical``): a rectifier circuit and a motor on each axle."""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.analysis.time_summary import summarize
from hiirs.config import PRESETS, build_model, load_config
from hiirs.elements import element_type
from hiirs.numerics.ode.methods import COMPILED_METHOD
from hiirs.road import RoadSpectrum
from hiirs.road.settings import coherence_model
from hiirs.road.wheels import synthesize_wheel_tracks
from hiirs.simulation.simulate import RoadInput, _bounds, simulate

NAME = "full_car_physical"


@pytest.fixture(scope="module")
def car():
    cfg = load_config(NAME)
    model = build_model(cfg)
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                     model.system.mechanics.wheel_positions, 20.0, 2.0, 1e-3, 1,
                                     band=cfg.analysis.band)
    return cfg, model, RoadInput.from_tracks(tracks)


def test_listed_and_built_with_the_nonlinear_laws(car):
    cfg, model, _ = car
    assert NAME in PRESETS and cfg.name == NAME
    assert not model.linear and model.charge_pressure == pytest.approx(1.77e6, rel=1e-12)
    net = model.system.network
    valves = [b for b in net.branches if element_type(b.element).one_way]
    motors = sorted(b.name for b in net.branches if b.name.endswith("motor"))
    assert len(valves) == 16 and motors == ["f_motor", "r_motor"]
    assert len(net.shunts) == 4 and len(model.system.mechanics.wheel_positions) == 4
    asm = model.assembly()
    assert asm.nonlinear_indices.size == 20          # 16 valves, 4 accumulators


def test_the_components_are_the_physical_half_cars(car):
    cfg = car[0]
    half = load_config("physical_hiirs")
    assert cfg.components == half.components


def test_static_operating_point(car):
    model = car[1]
    op = model.operating_point
    assert op.charge_pressure == pytest.approx(1.77e6, rel=1e-12)
    assert op.residual < 1e-6 and op.correction < 1e-2 * op.charge_pressure
    np.testing.assert_allclose(op.node_pressure, op.charge_pressure, rtol=1e-2)
    asm = model.assembly()
    rates = asm.derivative(op.state, np.zeros(2 * len(model.system.mechanics.road_names)))
    assert np.max(np.abs(rates / asm.scale)) < 1e-6


def _runs(car, span: float, rtol: float) -> tuple:
    from hiirs.numerics.ode.radau import radau
    from hiirs.simulation.split import split_assembly
    from hiirs.simulation.split_compiled import compiled_radau

    pytest.importorskip("numba", reason="numba is not installed (optional extra hiirs[fast])")
    _, model, road = car
    asm, op = model.assembly(), model.operating_point
    bounds, _ = _bounds(asm)
    t_eval = np.linspace(0.0, span, int(round(span / 1e-3)) + 1)
    kw = dict(rtol=rtol, atol=rtol * asm.scale, max_step=np.inf, bounds=bounds, progress=None)
    fast = compiled_radau(asm, road, (0.0, span), op.state, t_eval, **kw)
    assert fast is not None, "the compiled engine applies to every law of the preset"
    return asm, fast, radau(split_assembly(asm, road), None, (0.0, span), op.state, t_eval, **kw)


def _perturbed(car, asm, span: float, t_eval: np.ndarray, seeds: int = 3) -> list:
    """The numpy path at ``rtol = 1e-3`` from the operating point perturbed by 1e-15 (relative),
    one run per seed: how far rounding alone moves this run."""
    from hiirs.numerics.ode.radau import radau
    from hiirs.simulation.split import split_assembly

    _, model, road = car
    bounds, _ = _bounds(asm)
    kw = dict(rtol=1e-3, atol=1e-3 * asm.scale, max_step=np.inf, bounds=bounds, progress=None)
    runs = []
    for seed in range(seeds):
        y0 = model.operating_point.state * (1 + 1e-15 * np.random.default_rng(seed).standard_normal(asm.z0.size))
        runs.append(radau(split_assembly(asm, road), None, (0.0, span), y0, t_eval, **kw))
    return runs


def test_compiled_run_differs_from_the_numpy_path_by_its_rounding_sensitivity(car):
    """Not to 1e-9 as on the other presets: this run is that sensitive to rounding itself.

    Over 2 ms (before the step sequences part) the numpy path moves by about 1e-7 of a
    state's range when its start is perturbed by 1e-15 relative; the compiled run, with
    the same steps, Newton iterations and factorisations, differs from it by a few times that.
    """
    asm, fast, ref = _runs(car, 0.002, 1e-3)
    assert (fast.n_steps, fast.n_rejected, fast.n_lu, fast.n_rhs, fast.n_jac) == \
        (ref.n_steps, ref.n_rejected, ref.n_lu, ref.n_rhs, ref.n_jac)
    np.testing.assert_array_equal(fast.t, ref.t)
    magnitude = np.abs(ref.y).max(axis=1, keepdims=True) + asm.scale[:, None] * 1e-3
    own = max(np.max(np.abs(pert.y - ref.y) / magnitude) for pert in _perturbed(car, asm, 0.002, ref.t))
    diff = np.max(np.abs(fast.y - ref.y) / magnitude)
    assert 1e-9 < own < 1e-5, "the run is sensitive to rounding at this level"
    assert diff < 10 * own


def test_compiled_and_numpy_runs_within_their_error_of_a_tight_run(car):
    """Over 0.1 s the step sequences part, and where they part is rounding: the numpy path
    started 1e-15 (relative) apart ends between 1.1e-2 and 3.5e-2 of a range from the tight
    run (rtol = 1e-3; six starts, 2026-12-25). The compiled run must lie within that spread,
    not near one draw of it."""
    span = 0.1
    asm, fast, ref = _runs(car, span, 1e-3)
    tight = _runs(car, span, 1e-7)[2]
    magnitude = np.abs(tight.y).max(axis=1, keepdims=True) + asm.scale[:, None]

    def error(run) -> float:
        return float(np.max(np.abs(run.y - tight.y) / magnitude))

    spread = [error(ref)] + [error(run) for run in _perturbed(car, asm, span, ref.t)]
    assert max(spread) < 5e-2, "each run within its integration error (rtol = 1e-3)"
    assert error(fast) < 1.5 * max(spread)


def test_both_axles_harvest(car):
    _, model, road = car
    t_eval = np.linspace(0.0, 1.5, 1501)
    sim = simulate(model, road, (0.0, 1.5), t_eval, method=COMPILED_METHOD, rtol=1e-3, atol=1e-3)
    summ = summarize(sim, model.system, discard=0.5, linear=False)
    power = summ.harvested_power_by_motor
    assert set(power) == {"f_motor", "r_motor"} and all(p > 0 for p in power.values())
    assert summ.values["harvested_power"] == pytest.approx(sum(power.values()), rel=1e-12)
    assert sim.motor_speed.min() > -1.0                # the rectifiers turn each motor one way


def test_simulate_command_runs_the_compiled_engine(tmp_path, capsys, monkeypatch):
    import json

    import hiirs.simulation.simulate as simulate_module
    from hiirs.cli.main import main

    pytest.importorskip("numba", reason="numba is not installed (optional extra hiirs[fast])")
    ran, inner = [], simulate_module.compiled_radau

    def spy(*args, **kwargs):
        out = inner(*args, **kwargs)
        ran.append(out is not None)
        return out

    monkeypatch.setattr(simulate_module, "compiled_radau", spy)
    out = tmp_path / "run"
    code = main(["simulate", "--config", NAME, "--road-class", "C", "--duration", "0.3", "--method", COMPILED_METHOD,
                 "--no-energy", "--rtol", "1e-3", "--atol", "1e-3", "--no-progress", "--out", str(out)])
    assert code == 0, capsys.readouterr().err
    assert ran == [True], "the compiled loop ran"
    doc = json.loads((out / "summary.json").read_text("utf-8"))
    assert set(doc["harvested_power_by_motor_w"]) == {"f_motor", "r_motor"}
