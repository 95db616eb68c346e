"""Acceptance tests of the configuration (TOML with units, preset, overrides, errors)."""

from __future__ import annotations

import math
import tomllib

import numpy as np
import pytest
from numpy.testing import assert_allclose

from hiirs.config import apply_override, build_system, load_config, parse_config, read_preset
from hiirs.config.units import to_si
from hiirs.errors import ConfigError
from hiirs.system import frequency_response


def test_preset_loads_with_paper_values():
    cfg = load_config()
    assert cfg.name == "paper"
    assert_allclose(cfg.vehicle.sprung_mass, 1400.0, rtol=0, atol=0)
    assert_allclose(cfg.vehicle.right.tyre_stiffness, 300e3, rtol=1e-15, atol=0)
    assert_allclose(cfg.fluid.bulk_modulus, 1.4e9, rtol=1e-15, atol=0)
    assert_allclose(cfg.component("line").inner_diameter, 0.016, rtol=1e-15, atol=0)
    assert_allclose(cfg.component("motor").displacement, 10e-6, rtol=1e-12, atol=0)
    assert_allclose(cfg.component("ha").precharge_pressure, 0.8e6, rtol=1e-15, atol=0)
    assert_allclose(cfg.component("ha").precharge_volume, 4e-4, rtol=1e-12, atol=0)
    assert cfg.network.ports == ("left_upper", "left_lower", "right_upper", "right_lower")
    assert len(cfg.network.branches) == 2 * 9 + 2 and len(cfg.network.shunts) == 4
    assert any(a.key == "components.ha.mean_pressure" for a in cfg.assumptions)


def test_config_show_round_trip():
    cfg = load_config()
    tree = tomllib.loads(cfg.toml)
    again = parse_config(tree)
    assert again.toml == cfg.toml
    assert tree == {k: v for k, v in read_preset("paper").items()}
    s = 2j * np.pi * np.array([1.0, 8.0])
    a = frequency_response(build_system(cfg), s).displacement
    b = frequency_response(build_system(again), s).displacement
    assert_allclose(a, b, rtol=0, atol=0)


@pytest.mark.parametrize("value, unit, expected", [
    ("16 mm", "m", 0.016),
    ("10 cm^3/rev", "m**3/revolution", 10e-6),
    ("0.8 MPa", "Pa", 0.8e6),
    ("0.25 V/(rad/s)", "V*s/rad", 0.25),
    ("0.4 L", "m**3", 4e-4),
    ("30 kN/m", "N/m", 30e3),
    ("625 kg*m^2", "kg*m**2", 625.0),
    ("1e12 Pa*s/m^3", "Pa*s/m**3", 1e12),
    (2.5, "m", 2.5),
    (3, "kg", 3.0),
    ("7", "kg", 7.0),
])
def test_units_convert_to_si(value, unit, expected):
    assert_allclose(to_si("k", value, unit, per_revolution=unit.endswith("/revolution")), expected,
                    rtol=1e-12, atol=0)


def test_a_string_converted_again_gives_the_same_and_errors_name_their_own_key():
    """pint parses each distinct quantity string once (a cache): the values are those of the first
    parse, and an error still names the field it is read for (errors are not cached)."""
    first = to_si("a", "0.8 MPa", "Pa")
    assert to_si("b", "0.8 MPa", "Pa") == first == 0.8e6
    for key in ("one.field", "another.field"):
        with pytest.raises(ConfigError, match=rf"^{key}: .*dimension"):
            to_si(key, "3 kg", "m")
        with pytest.raises(ConfigError, match=rf"^{key}: "):
            to_si(key, "3 furlongs per blorp", "m")
    per_rev = to_si("k", "10 cm^3", "m**3/revolution", per_revolution=True)
    assert_allclose(to_si("k", "10 cm^3", "m**3/revolution"), 2 * math.pi * per_rev, rtol=1e-12, atol=0)


def test_plain_volume_is_read_per_revolution():
    assert_allclose(to_si("k", "10 cm^3", "m**3/revolution", per_revolution=True), 10e-6,
                    rtol=1e-12, atol=0)
    assert_allclose(to_si("k", "10 cm^3/rad", "m**3/revolution", per_revolution=True),
                    10e-6 * 2 * math.pi, rtol=1e-12, atol=0)


def test_units_in_a_file(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text('base = "paper"\n[components.line]\ntype = "pipeline"\nlength = "50 cm"\n'
                 'inner_diameter = "0.5 in"\nwall_thickness = "2 mm"\nwall_modulus = "70 GPa"\n')
    cfg = load_config(f)
    line = cfg.component("line")
    assert_allclose([line.length, line.inner_diameter, line.wall_modulus],
                    [0.5, 0.0127, 70e9], rtol=1e-12, atol=0)


def test_overrides_scalars_strings_and_array_index():
    cfg = load_config(None, ["vehicle.sprung_mass=1500", "components.ha.mean_pressure=1.2 MPa",
                             'components.la.mean_pressure="0.3 MPa"', "meta.name=variant",
                             'circuit.chains.0.segments=["line", "motor", "line"]',
                             "road.coherence=coherent"])
    assert_allclose(cfg.vehicle.sprung_mass, 1500.0, rtol=0, atol=0)
    assert_allclose(cfg.component("ha").mean_pressure, 1.2e6, rtol=1e-15, atol=0)
    assert_allclose(cfg.component("la").mean_pressure, 0.3e6, rtol=1e-15, atol=0)
    assert cfg.name == "variant"
    assert cfg.road.coherence == "coherent"
    assert [b.name for b in cfg.network.branches if b.name.startswith("a.")] == ["a.1", "a.2", "a.3"]
    # an element of the array by index
    cfg2 = load_config(None, ["circuit.chains.1.segments.1=line"])
    assert cfg2.network.branches[[b.name for b in cfg2.network.branches].index("b.2")].element \
        == cfg2.component("line")


def test_apply_override_does_not_touch_the_input():
    tree = read_preset("paper")
    new = apply_override(tree, "vehicle.sprung_mass=1")
    assert tree["vehicle"]["sprung_mass"] == "1400 kg"
    assert new["vehicle"]["sprung_mass"] == 1


def test_base_overlays_the_preset(tmp_path):
    f = tmp_path / "over.toml"
    f.write_text('base = "paper"\n[meta]\nname = "light"\n[vehicle]\nsprung_mass = "1200 kg"\n'
                 '[components.ha]\nmean_pressure = "1.5 MPa"\n')
    cfg = load_config(f)
    assert cfg.name == "light"
    assert_allclose(cfg.vehicle.sprung_mass, 1200.0, rtol=0, atol=0)
    assert_allclose(cfg.vehicle.roll_inertia, 625.0, rtol=0, atol=0)  # kept from the preset
    assert_allclose(cfg.component("ha").mean_pressure, 1.5e6, rtol=1e-15, atol=0)
    assert_allclose(cfg.component("ha").precharge_pressure, 0.8e6, rtol=1e-15, atol=0)
    assert "base" not in tomllib.loads(cfg.toml)


def _tree_with(path: str, value, delete: bool = False):
    tree = read_preset("paper")
    parts = path.split(".")
    node = tree
    for p in parts[:-1]:
        node = node[int(p)] if isinstance(node, list) else node[p]
    last = parts[-1]
    if delete:
        del node[last]
    elif isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value
    return tree


# (path, value or DELETE, key named in the message, a fragment of what was expected)
class _Delete:
    """Marks a case that deletes the key (its repr is stable: test ids equal in every process)."""

    def __repr__(self) -> str:
        return "DELETE"


DELETE = _Delete()
BAD_CASES = [
    ("vehicle.colour", "red", "vehicle.colour", "no such key"),
    ("bogus", 1, "bogus", "no such key"),
    ("components.line.thickness", "2 mm", "components.line.thickness", "no such key"),
    ("vehicle.sprung_mass", DELETE, "vehicle.sprung_mass", "a value"),
    ("fluid", DELETE, "fluid", "a table"),
    ("vehicle.sprung_mass", "1400 m", "vehicle.sprung_mass", "dimension of kg"),
    ("components.line.length", "3 kg", "components.line.length", "dimension of m"),
    ("vehicle.left.spring_stiffness", "30 kN", "vehicle.left.spring_stiffness", "dimension of N/m"),
    ("vehicle.sprung_mass", "0 kg", "vehicle.sprung_mass", "positive"),
    ("vehicle.sprung_mass", -5, "vehicle.sprung_mass", "positive"),
    ("cylinders.left.upper_area", "0 m^2", "cylinders.left.upper_area", "positive"),
    ("cylinders.right.lower_area", -1e-3, "cylinders.right.lower_area", "positive"),
    ("components.ha.precharge_volume", "0 L", "components.ha.precharge_volume", "positive"),
    ("vehicle.sprung_mass", math.nan, "vehicle.sprung_mass", "finite"),
    ("vehicle.sprung_mass", math.inf, "vehicle.sprung_mass", "finite"),
    ("fluid.density", "inf kg/m^3", "fluid.density", "finite"),
    ("components.ha.mean_pressure", "0.5 MPa", "components.ha.mean_pressure", "pre-charge"),
    ("components.la.mean_pressure", "0.05 MPa", "components.la.mean_pressure", "pre-charge"),
    ("circuit.nodes", ["spare"], "circuit", "'spare' is floating"),
    ("circuit.chains.0.from", "nowhere", "circuit.chains.0.from", "a chamber or declared node"),
    ("circuit.chains.1.to", "left_middle", "circuit.chains.1.to", "a chamber or declared node"),
    ("circuit.chains.0.segments.3", "valve", "circuit.chains.0.segments.3", "a component name"),
    ("components.line.type", "hose", "components.line.type", "one of"),
    ("components.motor.volumetric_efficiency", 1.5, "components.motor.volumetric_efficiency",
     "(0, 1]"),
    ("road.coherence", "partial", "road.coherence", "one of"),
    ("vehicle.sprung_mass", True, "vehicle.sprung_mass", "a number"),
    ("vehicle.sprung_mass", "heavy", "vehicle.sprung_mass", "a quantity"),
    ("meta.name", "", "meta.name", "non-empty string"),
    ("assumptions.vehicle.nonexistent", "why", "assumptions.vehicle.nonexistent", "exists"),
    ("circuit.chains.0.segments", [], "circuit.chains.0.segments", "non-empty list"),
]


@pytest.mark.parametrize("path, value, key, expected", BAD_CASES,
                         ids=[f"{c[0]}={c[1]!r}"[:60] for c in BAD_CASES])
def test_bad_values_raise_config_error_naming_key_value_expectation(path, value, key, expected):
    if path.startswith("assumptions."):
        tree = read_preset("paper")
        tree["assumptions"][path.split(".", 1)[1]] = value
    else:
        tree = _tree_with(path, None, delete=True) if value is DELETE else _tree_with(path, value)
    with pytest.raises(ConfigError) as info:
        parse_config(tree)
    err = info.value
    msg = str(err)
    assert err.key == key
    assert msg.startswith(f"{key}: got ")
    assert expected in msg
    if value is not DELETE and key == path and not isinstance(value, float):
        shown = [repr(value)]
        if key.endswith("mean_pressure"):  # compared with the pre-charge after conversion
            shown.append(repr(to_si(key, value, "Pa")))
        assert any(x in msg for x in shown), msg
    assert "\n" not in msg


def test_missing_value_message():
    tree = _tree_with("fluid.density", None, delete=True)
    with pytest.raises(ConfigError, match=r"fluid\.density: got None, expected a value in kg/m\^3"):
        parse_config(tree)


def test_mean_pressure_below_precharge_via_override():
    with pytest.raises(ConfigError, match=r"components\.ha\.mean_pressure: got .*pre-charge"):
        load_config(None, ["components.ha.mean_pressure=0.7 MPa"])


def test_inline_segment_override_is_validated():
    with pytest.raises(ConfigError, match=r"circuit\.chains\.0\.segments\.3\.mean_pressure"):
        load_config(None, ['circuit.chains.0.segments.3={component = "ha", mean_pressure = "0.1 MPa"}'])


@pytest.mark.parametrize("assignment, key", [
    ("vehicle.sprung_mass", "--set"),
    ("=3", "--set"),
    ("circuit.chains.7.segments=[]", "circuit.chains.7.segments"),
    ("vehicle.sprung_mass.x=1", "vehicle.sprung_mass.x"),
])
def test_bad_overrides(assignment, key):
    with pytest.raises(ConfigError) as info:
        load_config(None, [assignment])
    assert info.value.key == key


def test_unreadable_and_invalid_files(tmp_path):
    with pytest.raises(ConfigError, match="--config"):
        load_config(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("vehicle = [\n")
    with pytest.raises(ConfigError, match="valid TOML"):
        load_config(bad)
    with pytest.raises(ConfigError, match="base"):
        parse_config({"base": "sports"})


# ----------------------------------------------------------- defects found by these tests


def test_component_type_of_wrong_type_is_a_config_error():
    tree = _tree_with("components.line.type", ["pipeline"])
    with pytest.raises(ConfigError, match=r"components\.line\.type"):
        parse_config(tree)


def test_huge_integer_expression_is_a_config_error():
    with pytest.raises(ConfigError, match=r"vehicle\.sprung_mass"):
        parse_config(_tree_with("vehicle.sprung_mass", "10**10**3 kg"))


def test_percent_is_a_dimensionless_fraction():
    cfg = load_config(None, ['components.motor.volumetric_efficiency="95 %"'])
    assert_allclose(cfg.component("motor").volumetric_efficiency, 0.95, rtol=1e-12, atol=0)


def test_dimensionless_ratio_is_not_a_length():
    with pytest.raises(ConfigError, match=r"components\.line\.length"):
        parse_config(_tree_with("components.line.length", "1 mm/m"))


# ----------------------------------------------------------- one declaration per concept


def test_component_types_are_the_element_declarations():
    from hiirs.config.schema import COMPONENT_TYPES, FIELDS
    from hiirs.elements import ELEMENT_TYPES
    from hiirs.elements.fluid import FLUID_FIELDS

    assert set(COMPONENT_TYPES) == set(ELEMENT_TYPES)
    for name, cls in ELEMENT_TYPES.items():
        assert COMPONENT_TYPES[name] == {f.name: (f.unit, f.config_bound) for f in cls.TYPE.fields}
    assert FIELDS["fluid"] == {f.name: (f.unit, f.config_bound) for f in FLUID_FIELDS}
    # a file never writes infinity: the motor's open circuit is not a configuration value
    assert COMPONENT_TYPES["motor"]["load_resistance"] == ("ohm", "nonnegative")


def test_chamber_ports_are_derived_from_the_cylinder_names():
    from hiirs.config import chamber_ports
    from hiirs.mechanics.halfcar import HALF_CAR_STRUTS

    assert chamber_ports(("a", "b")) == {"a_upper": ("a", "upper_area", 1), "a_lower": ("a", "lower_area", -1),
                                         "b_upper": ("b", "upper_area", 1), "b_lower": ("b", "lower_area", -1)}
    cfg = load_config()
    names = tuple(name for name, _ in cfg.cylinders)
    assert names == HALF_CAR_STRUTS
    ports = chamber_ports(names)
    assert cfg.network.ports == tuple(ports)
    assert [(c.node, c.cylinder, c.orientation) for c in cfg.chambers] == \
        [(p, cyl, o) for p, (cyl, _, o) in ports.items()]
    for c in cfg.chambers:
        assert c.area == getattr(cfg.cylinder(c.cylinder), ports[c.node][1])


def test_leakage_branches_are_named_by_one_function():
    from hiirs.config import leakage_branch_name
    from hiirs.elements import Leakage

    cfg = load_config()
    branches = {b.name: b for b in cfg.network.branches}
    for name, cyl in cfg.cylinders:
        b = branches[leakage_branch_name(name)]
        assert type(b.element) is Leakage
        assert b.element.resistance == cyl.leakage_resistance
    assert leakage_branch_name("front") == "leak_front"


def test_leakage_is_a_series_component_type():
    tree = read_preset("paper")
    tree["components"]["bypass"] = {"type": "leakage", "resistance": "1e13 Pa*s/m^3"}
    tree["circuit"]["elements"] = [{"name": "bypass", "component": "bypass",
                                    "from": "left_upper", "to": "right_upper"}]
    cfg = parse_config(tree)
    assert cfg.component("bypass").resistance == 1e13
    assert "bypass" in {b.name for b in cfg.network.branches}
    tree["circuit"]["elements"] = [{"name": "bypass", "component": "bypass", "at": "left_upper"}]
    with pytest.raises(ConfigError, match=r"circuit\.elements\.0\.at"):
        parse_config(tree)


def test_unknown_component_or_cylinder_is_a_config_error_listing_the_names():
    cfg = load_config()
    with pytest.raises(ConfigError) as info:
        cfg.component("nope")
    assert info.value.key == "components.nope"
    for name, _ in cfg.components:
        assert repr(name) in str(info.value)
    with pytest.raises(ConfigError) as info:
        cfg.cylinder("middle")
    assert info.value.key == "cylinders.middle"
    for name, _ in cfg.cylinders:
        assert repr(name) in str(info.value)


@pytest.mark.parametrize("low, high", [("10 Hz", "10 Hz"), ("10 Hz", "5 Hz")])
def test_a_bad_band_is_a_config_error(low, high):
    tree = _tree_with("analysis.band_low", low)
    tree["analysis"]["band_high"] = high
    with pytest.raises(ConfigError) as info:
        parse_config(tree)
    # a complete file: both edges were written by the user, the message names both
    assert info.value.key == "analysis.band_low .. analysis.band_high"
    assert str(info.value) == (f"analysis.band_low .. analysis.band_high: got {low} .. {high}, "
                               "expected band_low < band_high")
