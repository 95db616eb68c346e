"""What a configuration file may contain: every table, key, SI unit and bound.

A field is ``(unit, bound)``: ``unit`` is the SI unit in pint syntax (``None`` for a
string), ``bound`` one of ``"positive"``, ``"nonnegative"``, ``"fraction"`` (in (0, 1]),
or the allowed strings joined by ``|``.

The fields of the component types and of the fluid are not written here: they are read
from the element declarations (:data:`hiirs.elements.ELEMENT_TYPES`,
:data:`hiirs.elements.fluid.FLUID_FIELDS`), the one place that states them. The names
of the wheel stations and cylinders are the half car's struts
(:data:`hiirs.mechanics.halfcar.HALF_CAR_STRUTS`); the chamber ports are derived from
the cylinder names by :func:`chamber_ports`.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping

from hiirs.elements import ELEMENT_TYPES
from hiirs.elements.declaration import Field as ElementField
from hiirs.elements.fluid import FLUID_FIELDS
from hiirs.mechanics.halfcar import HALF_CAR_STRUTS

__all__ = ["FIELDS", "COMPONENT_TYPES", "CHAMBERS", "CYLINDER_NAMES", "WHEEL_NAMES",
           "CHAMBER_ENDS", "chamber_ports"]

Field = tuple[str | None, str]


def _spec(fields: Iterable[ElementField]) -> dict[str, Field]:
    """``name -> (unit, bound as a file checks it)`` of declared fields."""
    return {f.name: (f.unit, f.config_bound) for f in fields}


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
    "fluid": _spec(FLUID_FIELDS),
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

class _ComponentTypes(Mapping):
    """Component type -> its fields, read from :data:`~hiirs.elements.ELEMENT_TYPES` at each use."""

    def __getitem__(self, name: str) -> dict[str, Field]:
        return _spec(ELEMENT_TYPES[name].TYPE.fields)

    def __iter__(self) -> Iterator[str]:
        return iter(list(ELEMENT_TYPES))

    def __len__(self) -> int:
        return len(ELEMENT_TYPES)

    def __repr__(self) -> str:
        return f"COMPONENT_TYPES({sorted(self)})"


#: component type -> its fields, from the element declarations (every element type,
#: series or shunt, may be a component; a live view: a type added to ``ELEMENT_TYPES``
#: is a component type)
COMPONENT_TYPES: Mapping[str, dict[str, Field]] = _ComponentTypes()

#: ``[vehicle.<name>]`` wheel stations and ``[cylinders.<name>]`` cylinders: the half car's struts
WHEEL_NAMES: tuple[str, ...] = HALF_CAR_STRUTS
CYLINDER_NAMES: tuple[str, ...] = HALF_CAR_STRUTS

#: the two chambers of a double-acting cylinder: port suffix, area field, orientation
#: (+1: the chamber shrinks when the cylinder is compressed)
CHAMBER_ENDS: tuple[tuple[str, str, int], ...] = (("upper", "upper_area", 1),
                                                  ("lower", "lower_area", -1))


def chamber_ports(cylinders: Iterable[str]) -> dict[str, tuple[str, str, int]]:
    """The chamber ports of a set of cylinders, the one place that names them.

    Parameters
    ----------
    cylinders : iterable of str
        Cylinder names, in order (the keys of ``[cylinders]``).

    Returns
    -------
    dict
        Port name (``f"{cylinder}_upper"``, ``f"{cylinder}_lower"``) -> ``(cylinder, area
        field of the cylinder, orientation)``, orientation ``+1`` for the upper chamber
        (it shrinks under compression) and ``-1`` for the lower one; ports in cylinder
        order, upper before lower.
    """
    return {f"{cyl}_{suffix}": (cyl, area, orient)
            for cyl in cylinders for suffix, area, orient in CHAMBER_ENDS}


#: the chamber ports of the half car's cylinders (a configuration's own ports are
#: ``chamber_ports`` of its cylinder names; ``Config.chambers`` holds them)
CHAMBERS: dict[str, tuple[str, str, int]] = chamber_ports(CYLINDER_NAMES)
