"""Quantities with units at the configuration boundary (pint), converted to SI floats."""

from __future__ import annotations

import math
from functools import lru_cache

import pint

from hiirs.errors import ConfigError

__all__ = ["to_si", "ureg"]

ureg = pint.UnitRegistry()
if "rev" not in ureg:
    ureg.define("rev = revolution")
_ANGLE_UNITS = {"radian", "revolution", "rev", "degree", "turn", "arcminute", "arcsecond", "cycle"}


@lru_cache(maxsize=None)
def _target(unit: str) -> pint.Quantity:
    return ureg.Quantity(1.0, unit)


def to_si(key: str, value: object, unit: str, *, per_revolution: bool = False) -> float:
    """Convert a configuration value to a float in the SI unit ``unit``.

    Parameters
    ----------
    key : str
        Dotted configuration key, used in error messages.
    value : str, int or float
        A number (taken to be in ``unit`` already) or a string with a unit such as
        ``"16 mm"``, ``"0.8 MPa"``, ``"10 cm^3/rev"``.
    unit : str
        SI unit of the field, in pint syntax (``"Pa*s/m**3"``).
    per_revolution : bool
        For displacements per revolution: a plain volume (``"10 cm^3"``) is read as per
        revolution (pint treats angles as dimensionless, so the angle must not be guessed).

    Returns
    -------
    float

    Raises
    ------
    ConfigError
        When the value is not a number or quantity, has the wrong dimension, or is not
        finite.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ConfigError(key, value, f"a number or a quantity string in {unit}")
    if isinstance(value, (int, float)):
        v = float(value)
    else:
        try:
            q = ureg.Quantity(value)
        except Exception:  # pint raises several unrelated types for bad strings
            raise ConfigError(key, value, f"a quantity in {unit}, e.g. '1.5 {unit}'") from None
        if not isinstance(q, pint.Quantity) or q.unitless:  # a bare number in a string
            q = ureg.Quantity(float(q.magnitude if isinstance(q, pint.Quantity) else q), unit)
        target = _target(unit)
        if q.dimensionality != target.dimensionality:
            raise ConfigError(key, value, f"a quantity with the dimension of {unit}")
        if per_revolution and not any(u in _ANGLE_UNITS for u, _ in q.unit_items()):
            q = q / ureg.revolution
        try:
            v = float(q.to(unit).magnitude)
        except Exception:
            raise ConfigError(key, value, f"a quantity convertible to {unit}") from None
    if not math.isfinite(v):
        raise ConfigError(key, value, "a finite number")
    return v
