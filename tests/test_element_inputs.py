"""Every element type keeps its own read-only copy of array inputs, and names a bad field.

Driven by the declarations (:data:`hiirs.elements.ELEMENT_TYPES`): a new element type is
covered without editing this file.
"""

from __future__ import annotations

import numpy as np
import pytest

from hiirs.elements import ELEMENT_TYPES, Fluid
from hiirs.elements.fluid import FLUID_FIELDS
from hiirs.errors import ConfigError

#: a valid value per bound, and a second one (for a two-design axis)
_SAMPLES = {"positive": (2.0, 3.0), "nonnegative": (0.5, 0.0), "fraction": (0.9, 0.95),
            "positive_or_inf": (2.0, 3.0), "nonnegative_or_inf": (0.5, np.inf)}
#: a value outside each bound
_BAD = {"positive": 0.0, "nonnegative": -1.0, "fraction": 1.5, "positive_or_inf": -2.0,
        "nonnegative_or_inf": -1.0}
FLUID = Fluid(density=870.0, dynamic_viscosity=0.04, bulk_modulus=1.5e9)
TYPES = sorted(ELEMENT_TYPES)


def _scalar_kwargs(cls) -> dict:
    kw = {f.name: (f.choices[0] if f.unit is None else _SAMPLES[f.bound][0]) for f in cls.TYPE.fields}
    if cls.TYPE.uses_fluid:
        kw["fluid"] = FLUID
    return kw


def _array_kwargs(cls) -> dict:
    kw = _scalar_kwargs(cls)
    for f in cls.TYPE.fields:
        if f.unit is not None:
            kw[f.name] = np.array(_SAMPLES[f.bound], dtype=np.float64)
    return kw


def _numeric_fields(cls):
    return [f for f in cls.TYPE.fields if f.unit is not None]


def test_every_element_type_is_covered():
    assert {"pipeline", "resistance", "leakage", "accumulator", "compliance", "motor"} <= set(TYPES)
    for name in TYPES:
        assert _numeric_fields(ELEMENT_TYPES[name]), name


@pytest.mark.parametrize("type_name", TYPES)
def test_array_inputs_are_copied_and_read_only(type_name):
    cls = ELEMENT_TYPES[type_name]
    kw = _array_kwargs(cls)
    element = cls(**kw)
    for f in _numeric_fields(cls):
        given = kw[f.name]
        expected = given.copy()
        given[:] = -7.0  # the caller changes its own array afterwards
        stored = getattr(element, f.name)
        assert isinstance(stored, np.ndarray), f"{type_name}.{f.name}"
        assert stored is not given
        np.testing.assert_array_equal(stored, expected, err_msg=f"{type_name}.{f.name}")
        assert stored.flags.writeable is False, f"{type_name}.{f.name} is writeable"
        with pytest.raises(ValueError):
            stored[0] = 1.0


@pytest.mark.parametrize("type_name", TYPES)
def test_a_read_only_input_array_is_still_copied(type_name):
    cls = ELEMENT_TYPES[type_name]
    kw = _array_kwargs(cls)
    for f in _numeric_fields(cls):
        kw[f.name].setflags(write=False)
    element = cls(**kw)
    for f in _numeric_fields(cls):
        assert not np.shares_memory(getattr(element, f.name), kw[f.name]), f"{type_name}.{f.name}"


@pytest.mark.parametrize("type_name, field", [(t, f.name) for t in TYPES for f in ELEMENT_TYPES[t].TYPE.fields])
def test_a_bad_value_names_type_and_field(type_name, field):
    cls = ELEMENT_TYPES[type_name]
    decl = cls.TYPE.field(field)
    kw = _scalar_kwargs(cls)
    kw[field] = "not a choice" if decl.unit is None else _BAD[decl.bound]
    with pytest.raises(ConfigError) as info:
        cls(**kw)
    assert info.value.key == f"{type_name}.{field}"
    assert f"{type_name}.{field}" in str(info.value)


@pytest.mark.parametrize("type_name, field", [(t, f.name) for t in TYPES for f in _numeric_fields(ELEMENT_TYPES[t])])
def test_a_bad_entry_of_an_array_names_type_and_field(type_name, field):
    cls = ELEMENT_TYPES[type_name]
    kw = _array_kwargs(cls)
    kw[field] = np.array([kw[field][0], _BAD[cls.TYPE.field(field).bound]])
    with pytest.raises(ConfigError) as info:
        cls(**kw)
    assert info.value.key == f"{type_name}.{field}"


def test_fluid_array_inputs_are_copied_and_read_only():
    given = {f.name: np.array(_SAMPLES[f.bound], dtype=np.float64) for f in FLUID_FIELDS}
    expected = {k: v.copy() for k, v in given.items()}
    fluid = Fluid(**given)
    for name, arr in given.items():
        arr[:] = -7.0
        stored = getattr(fluid, name)
        np.testing.assert_array_equal(stored, expected[name])
        assert stored.flags.writeable is False
        with pytest.raises(ValueError):
            stored[0] = 1.0


@pytest.mark.parametrize("field", [f.name for f in FLUID_FIELDS])
def test_a_bad_fluid_value_names_the_field(field):
    kw = {f.name: _SAMPLES[f.bound][0] for f in FLUID_FIELDS}
    kw[field] = _BAD[next(f.bound for f in FLUID_FIELDS if f.name == field)]
    with pytest.raises(ConfigError) as info:
        Fluid(**kw)
    assert info.value.key == f"fluid.{field}"
