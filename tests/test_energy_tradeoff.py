"""Trade-off studies, plots and the Table 7 helper."""

from __future__ import annotations


import numpy as np
import pytest

from hiirs import paperdata
from hiirs.config import build_system, build_traditional, load_config, with_overrides
from hiirs.energy import (plot_power_vs_comfort, plot_power_vs_load, road_mean_power, table7,
                          tradeoff_study, with_design)
from hiirs.energy.motor import motor_branches
from hiirs.errors import ConfigError, ModelError
from hiirs.numerics.grid import FrequencyGrid
from hiirs.road import IsotropicCoherence, RoadSpectrum

ROAD = RoadSpectrum.iso8608("C")
COH = IsotropicCoherence(1.8, 1.0)


def build(*overrides):
    """The preset's HIIRS car and its traditional counterpart, with configuration overrides."""
    cfg = with_overrides(load_config(), list(overrides))
    return build_system(cfg), build_traditional(cfg)


def test_with_design_matches_direct_build():
    hiirs, _ = build()
    cfg = load_config()
    direct, _ = build("components.motor.load_resistance=3.0",
                      f"components.ha.mean_pressure={dict(cfg.components)['ha'].mean_pressure * 1.2!r}",
                      f"components.la.mean_pressure={dict(cfg.components)['la'].mean_pressure * 1.2!r}")
    changed = with_design(with_design(hiirs, "load_resistance", 3.0),
                          "accumulator_pressure_scale", 1.2)
    a = road_mean_power(changed, ROAD, COH, 20.0, FrequencyGrid.log(0.5, 50.0, 400))
    b = road_mean_power(direct, ROAD, COH, 20.0, FrequencyGrid.log(0.5, 50.0, 400))
    assert a.total_harvested == pytest.approx(b.total_harvested, rel=1e-12, abs=0.0)
    motors = [m for _, m in motor_branches(changed)]
    assert [m.load_resistance for m in motors] == [3.0, 3.0]
    with pytest.raises(ConfigError):
        with_design(hiirs, "colour", 1.0)
    with pytest.raises(ConfigError):  # below the pre-charge pressure
        with_design(hiirs, "accumulator_pressure_scale", 0.5)
    _, trad = build()
    with pytest.raises(ModelError):
        with_design(trad, "load_resistance", 1.0)


def test_load_sweep_optimum_and_plots(tmp_path):
    hiirs, _ = build()
    r = tradeoff_study(hiirs, "load_resistance", np.geomspace(0.3, 300.0, 7), ROAD, COH, 20.0,
                       FrequencyGrid.log(0.5, 50.0, 400))
    v, p = r.optimum
    assert p == pytest.approx(float(np.max(r.harvested)), rel=0, abs=0)
    assert r.harvested[0] < p and r.harvested[-1] < p
    np.testing.assert_array_less(r.efficiency, 1.0)
    assert np.all(r.heave_acc_rms > 0) and np.all(r.roll_acc_rms > 0)
    r2 = tradeoff_study(hiirs, "displacement", [5e-6, 1e-5, 2e-5], ROAD, COH, 20.0, FrequencyGrid.log(0.5, 50.0, 300))
    k = 1  # the preset's displacement, 10 cm³/rev
    exact = road_mean_power(hiirs, ROAD, COH, 20.0, FrequencyGrid.log(0.5, 50.0, 300)).total_harvested
    assert r2.harvested[k] == pytest.approx(exact, rel=1e-12, abs=0.0)
    plot_power_vs_load(r, tmp_path / "load.png")
    plot_power_vs_comfort([r, r2], tmp_path / "comfort.png")
    for name in ("load.png", "comfort.png"):
        data = (tmp_path / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(tmp_path.glob(".*.tmp"))


def test_table7_helper():
    hiirs, _ = build()
    t = table7(hiirs, FrequencyGrid.log(0.5, 50.0, 800))
    assert t.paper_w == paperdata.TABLE7_POWER_W
    np.testing.assert_allclose(t.relative_difference, t.computed_w / np.array(paperdata.TABLE7_POWER_W) - 1,
                               rtol=1e-12, atol=0)
    np.testing.assert_allclose(t.paper_inconsistency, [0.0, 416.40 / 417.39 - 1, 656.90 / 655.90 - 1],
                               rtol=1e-12, atol=1e-15)
    # a linear model: power grows with speed
    assert np.all(np.diff(t.computed_w) > 0)
    d = t.to_dict()
    assert d["table7_w"] == [186.93, 417.39, 655.90]
