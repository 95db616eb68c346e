"""calibrate is strict: unknown labels and keys rejected up front, a hard evaluation cap,
the save path checked before the fit."""

from __future__ import annotations

import json

import pytest

import hiirs.cli.cmd_calibrate as cmd
from hiirs.calibration import calibrate, parameter
from hiirs.calibration.fit import current_value
from hiirs.calibration.targets import Target, target_from_json
from hiirs.cli.main import main
from hiirs.config import load_config
from hiirs.errors import ConfigError


def test_unknown_mode_label_rejected(tmp_path, capsys, monkeypatch):
    f = tmp_path / "t.json"
    f.write_text(json.dumps({"modes": {"bouncy": {"frequency_hz": 1.2}}}))
    assert main(["calibrate", "--target", str(f), "--params", "la_mean_pressure",
                 "--max-evaluations", "3"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "bouncy" in err and "a mode label of the model" in err


def test_unknown_mode_key_rejected(tmp_path):
    f = tmp_path / "t.json"
    f.write_text(json.dumps({"modes": {"bounce": {"frequency": 1.2}}}))
    with pytest.raises(ConfigError, match="modes.bounce.frequency"):
        target_from_json(f)


def test_evaluation_cap_is_hard():
    base = load_config()
    params = (parameter("la_mean_pressure"), parameter("ha_mean_pressure"))
    calls = []

    def compute(cfg):
        calls.append(1)
        return (current_value(cfg, params[0]), current_value(cfg, params[1]))

    target = Target("t", ("a", "b"), (2.1e5, 1.3e6), compute, (False, False))
    res = calibrate(target, params, base, max_evaluations=6)
    assert len(calls) <= 6 and res.n_evaluations == len(calls)


def test_bad_save_path_refused_before_the_fit(tmp_path, capsys, monkeypatch):
    (tmp_path / "afile").write_text("x")
    monkeypatch.setattr(cmd, "calibrate", lambda *a, **k: pytest.fail("fit ran"))
    assert main(["calibrate", "--save", str(tmp_path / "afile" / "fit.json")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--save" in err


@pytest.mark.parametrize("option, value", [("--tolerance", "-1"), ("--tolerance", "nan"), ("--popsize", "3"),
                                           ("--generations", "5"), ("--seed", "2")])
def test_an_option_of_the_global_search_alone_is_refused_without_it(capsys, monkeypatch, option, value):
    """The local fit took --tolerance, --popsize, --generations and --seed and ignored them (a tolerance of
    -1 or nan ran and said nothing)."""
    monkeypatch.setattr(cmd, "calibrate", lambda *a, **k: pytest.fail("fit ran"))
    assert main(["calibrate", option, value]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"hiirs calibrate: error: {option}: got ")
    assert "expected --global with it" in err
