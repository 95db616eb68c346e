"""Calibration recovers known parameters; targets and parameters are validated."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from hiirs.calibration import calibrate, parameter, parameter_overrides
from hiirs.calibration.fit import current_value
from hiirs.calibration.targets import builtin_target, modes_target, target_from_json
from hiirs.config import load_config, with_overrides
from hiirs.errors import ConfigError
from hiirs.modal.solver import modal_analysis
from hiirs.config import build_system


def _modes_of(cfg):
    return {m.label: {"frequency_hz": float(m.frequency_hz), "damping_ratio": float(m.damping_ratio)}
            for m in modal_analysis(build_system(cfg), real_interval=None).modes}


def test_recovers_a_known_line_length():
    base = load_config()
    p = parameter("line_length")
    truth = 1.3
    synthetic = _modes_of(with_overrides(base, parameter_overrides((p,), (truth,))))
    target = modes_target("synthetic", synthetic)
    res = calibrate(target, (p,), base, max_evaluations=25)
    assert res.success
    np.testing.assert_allclose(res.values[0], truth, rtol=1e-4, atol=0)
    np.testing.assert_allclose(res.residuals, 0.0, rtol=0, atol=1e-6)
    assert res.initial[0] == pytest.approx(current_value(base, p), rel=1e-12, abs=0)


def test_at_bound_and_overrides():
    base = load_config()
    p = parameter("la_mean_pressure")
    res = calibrate(builtin_target("table3"), (p,), base, max_evaluations=6)
    assert len(res.overrides) == 1 and res.overrides[0].startswith("components.la.mean_pressure=")
    d = res.to_dict()
    json.dumps(d)
    assert d["parameters"][0]["range"] == [p.low, p.high]
    assert res.at_bound[0] == (math.isnan(res.stderr[0]) or res.at_bound[0])


def test_unknown_parameter_and_bad_target(tmp_path):
    with pytest.raises(ConfigError, match=r"--params: got 'nope', expected one of"):
        parameter("nope")
    with pytest.raises(ConfigError, match="table3, table7 or a JSON file"):
        builtin_target("table9")
    bad = tmp_path / "t.json"
    bad.write_text(json.dumps({"modes": {"bounce": {"frequency_hz": -1}}}))
    with pytest.raises(ConfigError, match=r"modes.bounce.frequency_hz: got -1, expected a positive number"):
        target_from_json(bad)
    bad.write_text("{not json")
    with pytest.raises(ConfigError, match="a readable JSON file"):
        target_from_json(bad)


def test_json_target_combines_modes_and_power(tmp_path):
    f = tmp_path / "t.json"
    f.write_text(json.dumps({"modes": {"roll": {"frequency_hz": 2.2}},
                             "power": [{"road_class": "C", "speed_kmh": 72, "watts": 10.0}]}))
    t = target_from_json(f)
    assert t.labels == ("roll frequency_hz", "power Class C 72 km/h")
    assert t.log == (False, True)
    r = t.residuals(load_config())
    assert r.shape == (2,) and np.all(np.isfinite(r))


def test_parameter_overrides_length_mismatch():
    with pytest.raises(ConfigError, match=r"parameters: got \(1.0, 2.0\), expected one value per parameter \(1\)"):
        parameter_overrides((parameter("line_length"),), (1.0, 2.0))


# ----------------------------------------------------------------------------- tornado chart

def _sensitivity_result():
    from hiirs.calibration.parameters import PARAMETERS
    from hiirs.calibration.sensitivity import METRICS, SensitivityResult

    base = {k: 1.0 + i for i, k in enumerate(METRICS)}
    base["roll_damping_ratio"] = None  # a mode not found at the base configuration
    params = PARAMETERS[:3]
    low = tuple({k: (None if v is None else v * (1 - 0.1 * (j + 1))) for k, v in base.items()} for j in range(3))
    high = tuple({k: (None if v is None else v * (1 + 0.05 * (j + 1))) for k, v in base.items()}
                 for j in range(3))
    low[0]["bounce_frequency_hz"] = None  # the bounce mode lost at one end
    return SensitivityResult(base, params, low, high)


def test_tornado_panels_have_unit_labels_and_no_mode_text_on_power():
    import sys

    from matplotlib.text import Text

    from hiirs.calibration.sensitivity import METRICS, MODE_METRICS, tornado_figure

    fig = tornado_figure(_sensitivity_result())
    axes = fig.axes
    assert len(axes) == len(METRICS)
    for ax, (k, (label, unit)) in zip(axes, METRICS.items()):
        xlabel = ax.get_xlabel()
        assert label in xlabel and (f"[{unit}]" in xlabel)
        texts = " ".join(t.get_text() for t in ax.findobj(Text))
        if k in MODE_METRICS:
            assert "mode not found" in ax.get_title()
        else:
            assert "mode not found" not in texts
    power = axes[list(METRICS).index("harvested_power")]
    assert power.get_xlabel() == "change of harvested power, C 108 km/h from base [W]"
    assert "base 7 W" in power.get_title()
    bars = [p.get_width() for p in power.patches]
    np.testing.assert_allclose(sorted(bars), sorted([-0.7, -1.4, -2.1, 0.35, 0.7, 1.05]), rtol=1e-12, atol=1e-12)
    assert "not found" in axes[list(METRICS).index("roll_damping_ratio")].get_title()
    pyplot = sys.modules.get("matplotlib.pyplot")
    assert pyplot is None or pyplot.get_fignums() == []
    assert fig.canvas.manager is None  # not a pyplot figure


def test_tornado_png_is_a_png():
    from hiirs.calibration.sensitivity import tornado_png

    assert tornado_png(_sensitivity_result()).startswith(b"\x89PNG\r\n\x1a\n")
