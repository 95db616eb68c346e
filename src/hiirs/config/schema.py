"""What a configuration file may contain: every table, key, SI unit and bound.

A field is ``(unit, bound)``: ``unit`` is the SI unit in pint syntax (``None`` for a
string), ``bound`` one of ``"positive"``, ``"nonnegative"``, ``"fraction"`` (in (0, 1]),
``"any"``.
"""

from __future__ import annotations

__all__ = ["FIELDS", "COMPONENT_TYPES", "CHAMBERS"]

Field = tuple[str | None, str]

FIELDS: dict[str, dict[str, Field]] = {
    "vehicle": {
        "sprung_mass": ("kg", "positive"),
        "roll_inertia": ("kg*m**2", "positive"),
    },
    "wheel": {
        "unsprung_mass": ("kg", "positive"),
        "spring_stiffness": ("N/m", "nonnegative"),
        "tyre_stiffness": ("N/m", "positive"),
        "tyre_damping": ("N*s/m", "nonnegative"),
        "half_track": ("m", "positive"),
    },
    "traditional": {
        "spring_stiffness": ("N/m", "positive"),
        "damper": ("N*s/m", "positive"),
    },
    "fluid": {
        "density": ("kg/m**3", "positive"),
        "dynamic_viscosity": ("Pa*s", "nonnegative"),
        "bulk_modulus": ("Pa", "positive"),
    },
    "cylinder": {
        "upper_area": ("m**2", "positive"),
        "lower_area": ("m**2", "positive"),
        "stroke": ("m", "positive"),
        "leakage_resistance": ("Pa*s/m**3", "positive"),
    },
    "road": {
        "waviness": ("dimensionless", "positive"),
        "coherence": (None, "isotropic|coherent|independent"),
        "track": ("m", "positive"),
    },
    "analysis": {
        "band_low": ("Hz", "positive"),
        "band_high": ("Hz", "positive"),
    },
}

#: component type -> its fields
COMPONENT_TYPES: dict[str, dict[str, Field]] = {
    "pipeline": {
        "length": ("m", "positive"),
        "inner_diameter": ("m", "positive"),
        "wall_thickness": ("m", "positive"),
        "wall_modulus": ("Pa", "positive"),
    },
    "resistance": {
        "resistance": ("Pa*s/m**3", "positive"),
    },
    "accumulator": {
        "precharge_pressure": ("Pa", "positive"),
        "precharge_volume": ("m**3", "positive"),
        "mean_pressure": ("Pa", "positive"),
        "polytropic_index": ("dimensionless", "positive"),
        "valve_resistance": ("Pa*s/m**3", "nonnegative"),
    },
    "compliance": {
        "volume": ("m**3", "positive"),
        "bulk_modulus": ("Pa", "positive"),
    },
    "motor": {
        "displacement": ("m**3/revolution", "positive"),
        "inertia": ("kg*m**2", "nonnegative"),
        "torque_constant": ("N*m/A", "positive"),
        "speed_constant": ("V*s/rad", "positive"),
        "load_resistance": ("ohm", "nonnegative"),
        "internal_resistance": ("ohm", "nonnegative"),
        "volumetric_efficiency": ("dimensionless", "fraction"),
        "total_efficiency": ("dimensionless", "fraction"),
        "leakage_path": (None, "drain|outlet"),
    },
}

#: chamber port names, their cylinder and orientation (+1 shrinks under compression)
CHAMBERS: dict[str, tuple[str, str, int]] = {
    "left_upper": ("left", "upper_area", 1),
    "left_lower": ("left", "lower_area", -1),
    "right_upper": ("right", "upper_area", 1),
    "right_lower": ("right", "lower_area", -1),
}
