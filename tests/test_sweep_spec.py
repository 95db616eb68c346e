"""Sweep specifications: validation, units, design tables."""

import textwrap

import numpy as np
import pytest

from hiirs.config import load_config
from hiirs.errors import ConfigError
from hiirs.sweep.designs import design_table
from hiirs.sweep.spec import load_spec, parse_spec, sweepable_fields

CFG = load_config()


def base(**changes):
    tree = {
        "parameters": [{"key": "components.ha.mean_pressure", "low": "1 MPa", "high": "4 MPa",
                        "scale": "log"}],
        "sampling": {"method": "grid", "n": 4},
        "metrics": {"names": ["heave_acc_rms", "harvested_power"], "roads": [{"class": "B", "speed_kmh": 72}]},
    }
    tree.update(changes)
    return tree


def test_units_and_grid():
    spec = parse_spec(base(parameters=[
        {"key": "components.ha.mean_pressure", "low": "1 MPa", "high": "4 MPa", "scale": "log"},
        {"key": "components.motor.displacement", "values": ["8 cm^3/rev", "12 cm^3"]},
        {"key": "cylinders.left.leakage_resistance", "values": [1e11]}]), config=CFG)
    t = design_table(spec)
    assert t.shape == (8, 3)
    np.testing.assert_allclose(np.unique(t[:, 0]), [1e6, 1.5874010519681994e6, 2.519842099789746e6, 4e6])
    np.testing.assert_allclose(np.unique(t[:, 1]), [8e-6, 12e-6])
    assert t[0, 0] == t[1, 0] and t[0, 1] != t[1, 1]  # first parameter slowest


@pytest.mark.parametrize("method", ["lhs", "sobol"])
def test_seeded_samplers_are_reproducible_and_in_range(method):
    tree = base(sampling={"method": method, "n": 64, "seed": 7}, parameters=[
        {"key": "components.ha.mean_pressure", "low": "1 MPa", "high": "4 MPa", "scale": "log"},
        {"key": "vehicle.sprung_mass", "low": 1200, "high": 1600}])
    a = design_table(parse_spec(tree, config=CFG))
    b = design_table(parse_spec(tree, config=CFG))
    assert a.shape == (64, 2) and np.array_equal(a, b)
    assert a[:, 0].min() >= 1e6 and a[:, 0].max() <= 4e6
    assert a[:, 1].min() >= 1200 and a[:, 1].max() <= 1600
    c = design_table(parse_spec(base(sampling={"method": method, "n": 64, "seed": 8},
                                     parameters=tree["parameters"]), config=CFG))
    assert not np.array_equal(a, c)


@pytest.mark.parametrize("change, key", [
    ({"bogus": 1}, "bogus"),
    ({"sampling": {"method": "random"}}, "sampling.method"),
    ({"sampling": {"method": "lhs"}}, "sampling.n"),
    ({"parameters": [{"key": "components.nope.x", "low": 1, "high": 2}]}, "parameters.0.key"),
    ({"parameters": [{"key": "components.ha.mean_pressure", "low": "1 m", "high": "4 MPa"}]},
     "parameters.0.low"),
    ({"parameters": [{"key": "components.ha.mean_pressure", "low": "4 MPa", "high": "1 MPa"}]},
     "parameters.0.high"),
    # the configuration's own magnitude bound: 1024 designs ran up to 9e305 Pa
    ({"parameters": [{"key": "components.ha.mean_pressure", "low": "1 MPa", "high": "1e300 MPa"}]},
     "parameters.0.high"),
    ({"parameters": [{"key": "vehicle.sprung_mass", "values": [1200, 1e9]}]}, "parameters.0.values.1"),
    ({"parameters": [{"key": "components.ha.mean_pressure", "low": 1, "high": 2, "scale": "exp"}]},
     "parameters.0.scale"),
    ({"parameters": [{"key": "components.ha.mean_pressure", "low": 1, "high": 2, "colour": 3}]},
     "parameters.0.colour"),
    ({"parameters": [{"key": "components.motor.volumetric_efficiency", "values": [0.9, 1.2]}]},
     "parameters.0.values.1"),
    ({"metrics": {"names": ["heave_acc_rms", "comfort"], "roads": []}}, "metrics.names.1"),
    ({"metrics": {"names": ["heave_acc_rms"]}}, "metrics.roads"),
    ({"metrics": {"names": ["heave_acc_rms"], "roads": [{"class": "Z", "speed_kmh": 72}]}},
     "metrics.roads.0.class"),
    ({"metrics": {"names": ["heave_acc_rms"], "roads": [{"class": "B", "speed_kmh": 1e9}]}},   # the commands' bounds
     "metrics.roads.0.speed_kmh"),
    ({"output": {"chunk_size": 0}}, "output.chunk_size"),
    ({"pareto": {"comfort": "roll_acc_rms"}}, "pareto.comfort"),
])
def test_errors_name_the_key(change, key):
    with pytest.raises(ConfigError) as exc:
        parse_spec(base(**change), config=CFG)
    assert exc.value.key == key


def test_sweepable_fields_cover_every_component_field():
    fields = sweepable_fields(CFG)
    for name in ("line", "check_valve", "ha", "la", "motor"):
        assert any(k.startswith(f"components.{name}.") for k in fields)
    assert "components.motor.load_resistance" in fields
    assert "cylinders.right.leakage_resistance" in fields
    assert "vehicle.left.tyre_stiffness" in fields


def test_columns_with_several_roads_and_modal_metrics():
    spec = parse_spec(base(metrics={"names": ["heave_acc_rms", "bounce_frequency_hz", "harvested_power"],
                                    "roads": [{"class": "B", "speed_kmh": 72},
                                              {"class": "C", "speed_kmh": 36}]}), config=CFG)
    assert spec.metric_columns() == ("heave_acc_rms@B_72kmh", "heave_acc_rms@C_36kmh", "harvested_power@B_72kmh",
                                     "harvested_power@C_36kmh", "bounce_frequency_hz", "modal_certified")
    assert spec.pareto_comfort == "heave_acc_rms@B_72kmh" and spec.pareto_power == "harvested_power@B_72kmh"


def test_load_spec_reads_the_example(tmp_path):
    import pathlib
    ex = pathlib.Path(__file__).parent.parent / "examples" / "sweep_accumulators.toml"
    spec = load_spec(ex)
    assert spec.method == "sobol" and spec.n == 1024 and len(spec.parameters) == 3
    bad = tmp_path / "bad.toml"
    bad.write_text(textwrap.dedent("""
        config = "missing.toml"
        [[parameters]]
        key = "components.ha.mean_pressure"
        values = [1e6]
        [metrics]
        names = ["heave_acc_rms"]
        roads = [{class = "B", speed_kmh = 72}]
    """))
    with pytest.raises(ConfigError) as exc:
        load_spec(bad)
    assert exc.value.key == "config"
