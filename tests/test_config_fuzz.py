"""Property test: malformed configurations give ConfigError (or a valid Config), nothing else."""

from __future__ import annotations

import copy
import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hiirs.config import Config, parse_config, read_preset
from hiirs.errors import ConfigError

PRESET = read_preset("paper")

UNITS = ["m", "mm", "kg", "g", "Pa", "MPa", "bar", "psi", "N/m", "kN/m", "N*s/m", "Pa*s",
         "kg/m^3", "m^2", "cm^3/rev", "L", "ohm", "V*s/rad", "V/(rad/s)", "N*m/A", "kg*m^2",
         "Hz", "rpm", "s", "degC", "%", "dimensionless", "rad", "Pa*s/m^3", "", "furlong"]
STRUCTURAL = {"type", "from", "to", "name", "segments", "chains", "nodes", "coherence", "meta",
              "circuit", "components"}
COMPONENTS = ["line", "check_valve", "ha", "la", "motor", "nope", ""]


def _paths(node, prefix=()):
    """Every path to a value, table or array element of the tree."""
    out = []
    if isinstance(node, dict):
        for k, v in node.items():
            out.append(prefix + (k,))
            out += _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            out.append(prefix + (i,))
            out += _paths(v, prefix + (i,))
    return out


# random text without '*' and '^', whose powers of huge integers pint would evaluate for ever
TEXT = st.text(alphabet="abcdefgkmnprsLMPV0123456789 .-+/()e%_", max_size=12)
NUMBERS = st.one_of(st.integers(-10**6, 10**6), st.floats(allow_nan=True, allow_infinity=True))
QUANTITY = st.builds(lambda x, u: f"{x} {u}", NUMBERS, st.sampled_from(UNITS))
SEGMENT = st.one_of(st.sampled_from(COMPONENTS), NUMBERS,
                    st.fixed_dictionaries({"component": st.sampled_from(COMPONENTS)},
                                          optional={"mean_pressure": QUANTITY,
                                                    "length": QUANTITY, "colour": TEXT}))
LEAF = st.one_of(NUMBERS, st.booleans(), TEXT, QUANTITY, st.sampled_from(COMPONENTS),
                 st.sampled_from(["isotropic", "pipeline", "motor", "accumulator", "paper"]))
VALUE = st.recursive(LEAF, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                   st.dictionaries(TEXT, inner, max_size=3)),
                     max_leaves=6)
VALUE = st.one_of(VALUE, st.lists(SEGMENT, max_size=12))


@st.composite
def mutated_trees(draw):
    tree = copy.deepcopy(PRESET)
    for _ in range(draw(st.integers(1, 4))):
        paths = _paths(tree)
        if not paths:
            break
        # half of the mutations hit a key that selects structure (a type, a node, a name)
        keyed = [q for q in paths if q[-1] in STRUCTURAL]
        path = draw(st.sampled_from(keyed) if keyed and draw(st.booleans())
                    else st.sampled_from(paths))
        parent = tree
        for p in path[:-1]:
            parent = parent[p]
        last = path[-1]
        action = draw(st.sampled_from(["delete", "replace", "insert", "replace"]))
        if action == "delete":
            del parent[last]
        elif action == "replace":
            parent[last] = draw(VALUE)
        else:
            target = parent[last]
            if isinstance(target, dict):
                target[draw(TEXT)] = draw(VALUE)
            elif isinstance(target, list):
                target.insert(draw(st.integers(0, len(target))), draw(VALUE))
            else:
                parent[last] = draw(VALUE)
    return tree


@settings(max_examples=300, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(tree=mutated_trees())
def test_malformed_configs_only_raise_config_error(tree):
    try:
        cfg = parse_config(tree)
    except ConfigError as exc:
        msg = str(exc)
        assert exc.key and msg.startswith(f"{exc.key}: got ")
        assert "expected" in msg
        return
    assert isinstance(cfg, Config)
    assert all(math.isfinite(v) for v in (cfg.vehicle.sprung_mass, cfg.fluid.density))


@settings(max_examples=150, deadline=None, derandomize=True)
@given(segments=st.lists(SEGMENT, max_size=14), which=st.integers(0, 1))
def test_random_segment_lists(segments, which):
    tree = copy.deepcopy(PRESET)
    tree["circuit"]["chains"][which]["segments"] = segments
    try:
        parse_config(tree)
    except ConfigError as exc:
        assert exc.key.startswith("circuit")
