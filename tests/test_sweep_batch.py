"""Batched metrics of many designs against the per-design scalar references."""

import numpy as np
import pytest

from hiirs.analysis.random_response import road_response
from hiirs.config import build_system, load_config, with_overrides
from hiirs.energy import road_mean_power
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.sweep.batch import build_batch, evaluate_designs, log_grid, modal_metrics
from hiirs.sweep.spec import RoadCase
from hiirs.errors import ConfigError

CFG = load_config()
BAND = CFG.analysis.band
NF = 96
METRICS = ["rms_bounce", "rms_roll", "rms_bounce_wk", "rms_roll_we", "bounce_peak_hz",
           "roll_peak_hz", "travel_left", "travel_right", "stroke_usage_left", "tyre_load_left",
           "tyre_load_right", "power", "road_power", "efficiency"]


def reference(keys, row, road: RoadCase, coherence=None):
    cfg = with_overrides(CFG, [f"{k}={float(v)!r}" for k, v in zip(keys, row)])
    system = build_system(cfg)
    f = log_grid(BAND, NF)
    coh = coherence_model(cfg.road, coherence)
    spec = road_spectrum(cfg.road, road.road_class)
    u = road.speed_kmh / 3.6
    strokes = {side: c.stroke for side, c in cfg.cylinders}
    rr = road_response(system, spec, coh, u, f, band=BAND, strokes=strokes)
    pw = road_mean_power(system, spec, coh, u, band=BAND, n_freq=NF)
    return {"rms_bounce": rr.rms["bounce_acc"], "rms_roll": rr.rms["roll_acc"],
            "rms_bounce_wk": rr.bounce_weighted_rms, "rms_roll_we": rr.roll_weighted_rms,
            "bounce_peak_hz": rr.bounce_peak_hz, "roll_peak_hz": rr.roll_peak_hz,
            "travel_left": rr.rms["deflection[left]"], "travel_right": rr.rms["deflection[right]"],
            "stroke_usage_left": rr.stroke_usage["left"],
            "tyre_load_left": rr.rms["tyre_load[left]"], "tyre_load_right": rr.rms["tyre_load[right]"],
            "power": pw.total_harvested, "road_power": pw.total_input, "efficiency": pw.efficiency}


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


def test_batched_elements_hold_arrays_not_copies_of_the_system():
    bs = build_batch(CFG, ["components.ha.mean_pressure"], np.array([[1e6], [2e6], [3e6]]))
    assert bs.n_design == 3
    assert bs.mass.shape == (1, 4, 4)
    ha = [sh.element for sh in bs.network.shunts if not hasattr(sh.element, "element")]
    assert ha and all(np.shape(e.mean_pressure) == (3,) for e in ha)
    assert len({id(e) for e in ha}) == 1  # both chains share the one swept component


def test_invalid_value_names_the_key():
    with pytest.raises(ConfigError, match="components.ha.mean_pressure"):
        build_batch(CFG, ["components.ha.mean_pressure"], np.array([[1e6], [0.5e6]]))  # < precharge


def test_modal_metrics_per_design():
    from hiirs.modal.analysis import modal_analysis
    keys = ["components.ha.mean_pressure"]
    values = np.array([[1.5e6]])
    got = modal_metrics(CFG, keys, values, ["bounce_frequency_hz", "roll_damping_ratio"])
    res = modal_analysis(build_system(with_overrides(CFG, ["components.ha.mean_pressure=1.5e6"])),
                         real_interval=None)
    bounce = next(m for m in res.modes if m.label == "bounce")
    roll = next(m for m in res.modes if m.label == "roll")
    assert got["bounce_frequency_hz"][0] == pytest.approx(bounce.frequency_hz, rel=1e-12)
    assert got["roll_damping_ratio"][0] == pytest.approx(roll.damping_ratio, rel=1e-12)


def test_swept_pipeline_fields_broadcast():
    from hiirs.sweep.batch import _Column, _PerDesign
    bs = build_batch(CFG, ["components.line.inner_diameter", "components.ha.mean_pressure"],
                     np.array([[0.012, 1e6], [0.02, 2e6]]))
    kinds = {type(b.element) for b in bs.network.branches}
    assert _PerDesign not in kinds and _Column in kinds
    assert any(not isinstance(sh.element, (_Column, _PerDesign)) for sh in bs.network.shunts)
