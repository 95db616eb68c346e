"""hiirs validate-linear on the compiled engine: the compiled loop runs, and its table is the numpy path's."""

from __future__ import annotations

import json

import pytest

numba = pytest.importorskip("numba", reason="numba is not installed (optional extra hiirs[fast])")

import hiirs.simulation.simulate as simulate_module  # noqa: E402
from hiirs.analysis.validity import validate_linear  # noqa: E402
from hiirs.cli.main import main  # noqa: E402
from hiirs.config import build_model, load_config  # noqa: E402
from hiirs.errors import ConfigError  # noqa: E402
from hiirs.numerics.ode.methods import COMPILED_METHOD  # noqa: E402

SHORT = dict(classes=("C",), speeds_kmh=(72.0,), duration=0.4, warmup=0.2)


@pytest.fixture(scope="module")
def setup():
    cfg = load_config("physical_hiirs")
    return build_model(cfg), cfg


def _spy(monkeypatch) -> list:
    """Replace the compiled engine by a wrapper that records whether each call ran it."""
    ran, inner = [], simulate_module.compiled_radau

    def spy(*args, **kwargs):
        out = inner(*args, **kwargs)
        ran.append(out is not None)
        return out

    monkeypatch.setattr(simulate_module, "compiled_radau", spy)
    return ran


def test_compiled_method_runs_the_compiled_loop_and_agrees(setup, monkeypatch):
    model, cfg = setup
    ran = _spy(monkeypatch)
    fast = validate_linear(model, cfg.road, cfg.analysis.band, method=COMPILED_METHOD, **SHORT)
    assert ran == [True], "the compiled loop ran for the one road"
    ref = validate_linear(model, cfg.road, cfg.analysis.band, **SHORT)
    assert ran == [True], "the default method does not call the compiled engine"
    for a, b in zip(fast.cases[0].comparisons, ref.cases[0].comparisons):
        assert a.name == b.name and a.frequency == b.frequency
        assert a.time == pytest.approx(b.time, rel=1e-8, abs=1e-9 * max(abs(b.time), 1.0))
    assert fast.cases[0].n_rhs == ref.cases[0].n_rhs
    assert (fast.to_dict()["integrator"], ref.to_dict()["integrator"]) == (COMPILED_METHOD, "RadauIIA")


def test_command_line_method(tmp_path, capsys, monkeypatch):
    ran = _spy(monkeypatch)
    argv = ["validate-linear", "--classes", "C", "--speeds", "72", "--duration", "0.4", "--warmup", "0.2",
            "--quiet", "--json", str(tmp_path / "v.json")]
    assert main([*argv, "--method", COMPILED_METHOD]) == 0
    assert ran == [True]
    assert json.loads((tmp_path / "v.json").read_text("utf-8"))["integrator"] == COMPILED_METHOD
    capsys.readouterr()
    with pytest.raises(SystemExit) as exit_:
        main([*argv, "--method", "Euler"])
    code, err = exit_.value.code, capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "--method" in err


def test_library_rejects_an_unknown_method(setup):
    model, cfg = setup
    with pytest.raises(ConfigError, match="--method"):
        validate_linear(model, cfg.road, cfg.analysis.band, method="Euler", **SHORT)
