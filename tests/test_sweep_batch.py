"""Batched metrics of many designs against the per-design scalar references."""

import numpy as np
import pytest

from hiirs.analysis.random_response import road_response
from hiirs.config import build_system, load_config, with_overrides
from hiirs.energy import road_mean_power
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.numerics.grid import FrequencyGrid
from hiirs.road.speed import kmh_to_ms
from hiirs.sweep import build_batch, evaluate_designs, modal_metrics
from hiirs.sweep.spec import RoadCase
from hiirs.errors import ConfigError

CFG = load_config()
BAND = CFG.analysis.band
NF = 96
METRICS = ["heave_acc_rms", "roll_acc_rms", "heave_acc_rms_wk", "roll_acc_rms_we", "heave_acc_peak_hz",
           "roll_acc_peak_hz", "travel[left]_rms", "travel[right]_rms", "stroke_usage[left]", "tyre_load[left]_rms",
           "tyre_load[right]_rms", "harvested_power", "road_power", "efficiency"]


def reference(keys, row, road: RoadCase, coherence=None):
    cfg = with_overrides(CFG, [f"{k}={float(v)!r}" for k, v in zip(keys, row)])
    system = build_system(cfg)
    f = FrequencyGrid.from_band(BAND, NF).f
    coh = coherence_model(cfg.road, coherence)
    spec = road_spectrum(cfg.road, road.road_class)
    u = kmh_to_ms(road.speed_kmh)
    strokes = {side: c.stroke for side, c in cfg.cylinders}
    rr = road_response(system, spec, coh, u, f, band=BAND, strokes=strokes)
    pw = road_mean_power(system, spec, coh, u, FrequencyGrid.from_band(BAND, NF))
    return {"heave_acc_rms": rr.heave_acc_rms, "roll_acc_rms": rr.roll_acc_rms,
            "heave_acc_rms_wk": rr.heave_acc_rms_wk, "roll_acc_rms_we": rr.roll_acc_rms_we,
            "heave_acc_peak_hz": rr.heave_acc_peak_hz, "roll_acc_peak_hz": rr.roll_acc_peak_hz,
            "travel[left]_rms": rr.rms["travel[left]"], "travel[right]_rms": rr.rms["travel[right]"],
            "stroke_usage[left]": rr.stroke_usage["left"],
            "tyre_load[left]_rms": rr.rms["tyre_load[left]"], "tyre_load[right]_rms": rr.rms["tyre_load[right]"],
            "harvested_power": pw.total_harvested, "road_power": pw.total_input, "efficiency": pw.efficiency}


def check(keys, values, roads=(RoadCase("B", 72.0),), coherence=None, block_points=4096):
    cols = evaluate_designs(CFG, keys, values, METRICS, roads, n_freq=NF, band=BAND,
                            coherence=coherence, block_points=block_points)
    for road in roads:
        for d, row in enumerate(values):
            ref = reference(keys, row, road, coherence)
            for m in METRICS:
                col = m if len(roads) == 1 else f"{m}@{road.label}"
                assert cols[col][d] == pytest.approx(ref[m], rel=1e-10, abs=0), (m, d, road)


def test_hydraulic_parameters_match_scalar_reference():
    keys = ["components.ha.mean_pressure", "components.la.mean_pressure",
            "components.motor.load_resistance", "components.check_valve.resistance"]
    values = np.array([[1.2e6, 0.1e6, 5.0, 2e8], [3.5e6, 0.4e6, 40.0, 9e8], [1.77e6, 0.2e6, 10.0, 5e8]])
    check(keys, values)


def test_pipeline_fluid_leakage_and_motor_fields():
    keys = ["components.line.length", "components.line.inner_diameter", "fluid.bulk_modulus", "fluid.density", "fluid.dynamic_viscosity",
            "cylinders.left.leakage_resistance", "components.motor.inertia",
            "components.motor.volumetric_efficiency"]
    values = np.array([[0.5, 0.012, 1.0e9, 850.0, 0.03, 1e10, 1e-4, 0.9], [1.1, 0.02, 1.8e9, 900.0, 0.08, 1e12, 1e-3, 1.0]])
    check(keys, values, roads=(RoadCase("C", 36.0), RoadCase("B", 90.0)))


def test_mechanical_parameters_broadcast_per_design():
    keys = ["vehicle.sprung_mass", "vehicle.left.spring_stiffness", "vehicle.right.half_track",
            "cylinders.right.upper_area", "cylinders.left.stroke", "vehicle.left.tyre_damping"]
    values = np.array([[1200.0, 25e3, 0.8, 1.8e-3, 0.12, 0.0], [1600.0, 40e3, 1.0, 2.4e-3, 0.2, 500.0]])
    check(keys, values, coherence="independent")


def test_blocks_do_not_change_results():
    keys = ["components.ha.mean_pressure"]
    values = np.geomspace(1e6, 4e6, 7)[:, None]
    a = evaluate_designs(CFG, keys, values, METRICS, (RoadCase("B", 72.0),), n_freq=NF, band=BAND,
                         block_points=NF)  # one design per block
    b = evaluate_designs(CFG, keys, values, METRICS, (RoadCase("B", 72.0),), n_freq=NF, band=BAND,
                         block_points=10 ** 7)
    for m in METRICS:
        np.testing.assert_allclose(a[m], b[m], rtol=1e-13, atol=0)


def test_a_batch_is_a_coupled_system_with_a_design_axis():
    from hiirs.system import CoupledSystem
    batch = build_batch(CFG, ["components.ha.mean_pressure"], np.array([[1e6], [2e6], [3e6]]))
    assert batch.n_design == 3 and isinstance(batch.system, CoupledSystem)
    assert batch.system.design_shape == (3,)
    assert batch.system.mechanics.mass.shape == (3, 4, 4)
    ha = [sh.element for sh in batch.system.network.shunts if np.ndim(sh.element.mean_pressure)]
    assert ha and all(np.shape(e.mean_pressure) == (3,) for e in ha)
    assert len({id(e) for e in ha}) == 1  # both chains share the one swept component
    assert not batch.values.flags.writeable and not batch.stroke("left").flags.writeable


def test_invalid_value_names_the_key():
    with pytest.raises(ConfigError, match="components.ha.mean_pressure"):
        build_batch(CFG, ["components.ha.mean_pressure"], np.array([[1e6], [0.5e6]]))  # < precharge


def test_modal_metrics_per_design():
    from hiirs.modal.solver import modal_analysis
    keys = ["components.ha.mean_pressure"]
    values = np.array([[1.5e6]])
    got = modal_metrics(CFG, keys, values, ["bounce_frequency_hz", "roll_damping_ratio"])
    res = modal_analysis(build_system(with_overrides(CFG, ["components.ha.mean_pressure=1.5e6"])),
                         real_interval=None)
    bounce = next(m for m in res.modes if m.label == "bounce")
    roll = next(m for m in res.modes if m.label == "roll")
    assert got["bounce_frequency_hz"][0] == pytest.approx(bounce.frequency_hz, rel=1e-12)
    assert got["roll_damping_ratio"][0] == pytest.approx(roll.damping_ratio, rel=1e-12)


def test_swept_pipeline_and_area_fields_are_arrays_of_the_system():
    batch = build_batch(CFG, ["components.line.inner_diameter", "cylinders.left.upper_area",
                              "cylinders.right.leakage_resistance"],
                        np.array([[0.012, 2e-3, 1e10], [0.02, 2.5e-3, 1e11]]))
    lines = [b.element for b in batch.system.network.branches if hasattr(b.element, "inner_diameter")]
    assert lines and all(np.shape(e.inner_diameter) == (2,) for e in lines)
    areas = {c.node: np.shape(c.area) for c in batch.system.chambers}
    assert sorted(n for n, sh in areas.items() if sh == (2,)) == ["left_upper"]
    assert batch.system.displacement_map.shape[0] == 2
    leak = [b for b in batch.system.network.branches if np.ndim(getattr(b.element, "resistance", 0.0))
            and type(b.element).__name__ == "Leakage"]
    assert len(leak) == 1 and {leak[0].inlet, leak[0].outlet} == {"right_upper", "right_lower"}


def test_metric_names_are_checked_against_the_car():
    from hiirs.sweep import check_metric
    for good in ("heave_acc_rms", "travel[right]_rms_wk", "pressure[left_upper]_rms", "stroke_usage[left]",
                 "efficiency", "roll_damping_ratio"):
        assert check_metric(CFG, good) == good
    for bad in ("rms_bounce", "travel[front]_rms", "pitch_acc_rms", "heave_acc", "point_acc[x]_rms",
                "stroke_usage[nope]"):
        with pytest.raises(ConfigError):
            check_metric(CFG, bad)
