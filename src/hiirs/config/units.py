"""Quantities with units at the configuration boundary (pint), converted to SI floats."""

from __future__ import annotations

import math
import re
import shutil
from functools import lru_cache

import pint

from hiirs.output.provenance import unit_text
from hiirs.errors import ConfigError

__all__ = ["to_si", "ureg"]


def _registry() -> pint.UnitRegistry:
    """pint's default registry, its parsed definitions cached on disk by pint itself.

    Parsing pint's definitions takes about 0.7 s, loading them from the cache 0.06 s; the
    cache (one folder per pint version, in the user's cache folder) is keyed by the
    definitions' content. An unwritable or damaged cache is not an error: the registry is
    then parsed as without one (and a damaged cache removed).
    """
    try:
        import platformdirs

        folder = platformdirs.user_cache_path("hiirs", appauthor=False) / f"pint-{pint.__version__}"
    except Exception:  # pragma: no cover - platformdirs is a dependency of pint
        return pint.UnitRegistry()
    try:
        return pint.UnitRegistry(cache_folder=folder)
    except Exception:
        shutil.rmtree(folder, ignore_errors=True)
        return pint.UnitRegistry()


ureg = _registry()
if "rev" not in ureg:
    ureg.define("rev = revolution")
_ANGLE_UNITS = {"radian", "revolution", "rev", "degree", "turn", "arcminute", "arcsecond", "cycle"}


#: an exponent of more than two digits, or two exponent operators in a row ("10**10**3")
_EXPONENT = re.compile(r"(\*\*|\^)\s*\(?\s*[-+]?\s*\d{3,}|(\*\*|\^)\s*\(?\s*[-+]?[\d.]+\s*\)?\s*(\*\*|\^)")


@lru_cache(maxsize=None)
def _target(unit: str) -> pint.Quantity:
    return ureg.Quantity(1.0, unit)


def _is_cycle_frequency(unit: str) -> bool:
    """Whether a field's unit is a frequency in cycles (Hz, kHz), not an angular one."""
    try:
        return _target(unit).dimensionality == _target("Hz").dimensionality and not _has_angle(_target(unit))
    except Exception:  # pragma: no cover - an unknown unit of a field is a programming error
        return False


def _has_angle(q) -> bool:
    """Whether a quantity is written with an angle (rad/s, rpm, deg/s, rev/min)."""
    return "radian" in dict(q.to_root_units().unit_items())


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

    Notes
    -----
    In a field in Hz an angular frequency is converted as one: ``"3000 rpm"`` is 50 Hz,
    ``"314.159 rad/s"`` is 50 Hz (pint alone would read both as 314 Hz).

    Raises
    ------
    ConfigError
        When the value is not a number or quantity, has the wrong dimension, or is not
        finite.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise ConfigError(key, value, f"a number or a quantity string in {unit_text(unit)}")
    if isinstance(value, (int, float)):
        v = float(value)
    else:
        if _EXPONENT.search(value) or len(value) > 200:
            raise ConfigError(key, value, f"a plain quantity in {unit_text(unit)} (no large or chained exponents)")
        try:
            v = _string_si(value, unit, per_revolution)
        except _WrongDimension:
            raise ConfigError(key, value, f"a quantity with the dimension of {unit_text(unit)}") from None
        except Exception:  # pint raises many unrelated types (and OverflowError) for bad strings
            raise ConfigError(key, value, f"a quantity in {unit_text(unit)}, e.g. '1.5 {unit_text(unit)}'") from None
    if not math.isfinite(v):
        raise ConfigError(key, value, "a finite number")
    return v


class _WrongDimension(Exception):
    """A quantity string whose dimension is not its field's."""


@lru_cache(maxsize=4096)
def _string_si(value: str, unit: str, per_revolution: bool) -> float:
    """A quantity string in the SI unit ``unit`` (pint parses each distinct string once: a
    configuration is read again for every design of a sweep or of the explorer)."""
    q = ureg.Quantity(value)
    if not isinstance(q, pint.Quantity):  # pint returned a bare number
        q = ureg.Quantity(float(q))
    target = _target(unit)
    if not dict(q.unit_items()):  # a number without any unit: already SI
        return float(q.magnitude)
    if q.dimensionality != target.dimensionality:
        raise _WrongDimension(value)
    if _is_cycle_frequency(unit) and _has_angle(q):
        # pint takes rad/s and Hz both as 1/s: an angular frequency (rad/s, rpm,
        # deg/s) in a field in Hz is converted through revolutions per second
        return float(ureg.Quantity(q.to("revolution/second").magnitude, "Hz").to(unit).magnitude)
    if per_revolution and not any(u in _ANGLE_UNITS for u, _ in q.unit_items()):
        q = q / ureg.revolution
    return float(q.to(unit).magnitude)
