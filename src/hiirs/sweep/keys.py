"""Sweepable keys of a configuration, their units and bounds, and swept parameters.

``components.<name>.<field>`` for every numeric field the component's element type
declares (:data:`hiirs.elements.ELEMENT_TYPES`), ``cylinders.<cyl>.<field>`` for every
cylinder of the configuration, ``vehicle.<field>`` and ``vehicle.<strut>.<field>`` for the
half car's struts (:data:`hiirs.mechanics.halfcar.HALF_CAR_STRUTS`), and
``fluid.<field>``. Values go through :func:`hiirs.config.units.to_si` with the unit of
the field, so ``"1 MPa"``, ``"10 cm^3/rev"`` or a bare SI number are all accepted.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from hiirs.output.provenance import unit_text
from hiirs.config import Config
from hiirs.config.schema import FIELDS
from hiirs.config.tables import si_value
from hiirs.elements import element_type
from hiirs.errors import ConfigError
from hiirs.config.vehicle import BODY_FIELDS, STRUT_FIELDS
from hiirs.mechanics import Vehicle
from hiirs.mechanics.halfcar import HALF_CAR_STRUTS
from hiirs.numerics.arrays import check_count

__all__ = ["SweptParameter", "sweepable_fields", "si_value", "parse_parameter", "check_keys", "int_value"]


@dataclass(frozen=True)
class SweptParameter:
    """One swept parameter, values in SI units.

    Attributes
    ----------
    key : str
        Configuration key (``"components.ha.mean_pressure"``).
    unit : str
        SI unit of the field (pint syntax).
    low, high : float or None
        Range (for grid, lhs and sobol sampling); ``None`` with explicit ``values``.
    scale : str
        ``"linear"`` or ``"log"`` (spacing of the range).
    values : tuple of float
        Explicit values (empty with a range).
    points : int or None
        Grid points of a range (grid sampling only; default ``sampling.n``).
    """

    key: str
    unit: str
    low: float | None
    high: float | None
    scale: str
    values: tuple[float, ...]
    points: int | None



def check_keys(table: Mapping, prefix: str, allowed) -> None:
    """Reject any key of ``table`` outside ``allowed``.

    Parameters
    ----------
    table : Mapping
    prefix : str
        Dotted prefix of the table (``""`` at the top).
    allowed : collection of str

    Raises
    ------
    ConfigError
        Naming the first unknown key.
    """
    for k in table:
        if k not in allowed:
            raise ConfigError(f"{prefix}.{k}" if prefix else k, table[k],
                              f"no such key; allowed: {sorted(allowed)}")


def int_value(table: Mapping, prefix: str, name: str, default: int | None, minimum: int) -> int:
    """An integer entry of a table, with a default and a minimum.

    Parameters
    ----------
    table : Mapping
    prefix : str
        Dotted prefix of the table.
    name : str
        Key in the table.
    default : int or None
        Value when absent (None: required).
    minimum : int

    Returns
    -------
    int

    Raises
    ------
    ConfigError
        For a missing required value, a non-integer or a value below ``minimum``.
    """
    key = f"{prefix}.{name}"
    if name not in table:
        if default is None:
            raise ConfigError(key, None, f"an integer >= {minimum}")
        return default
    return check_count(key, table[name], minimum)


def sweepable_fields(config: Config) -> dict[str, tuple[str, str]]:
    """Every key a sweep may vary in ``config``, with its SI unit and bound.

    Parameters
    ----------
    config : Config

    Returns
    -------
    dict
        Key -> ``(unit, bound)``: every numeric field of every component (as its element
        type declares it), of every cylinder, of the body and of every strut, and of
        the fluid.
    """
    out: dict[str, tuple[str, str]] = {}
    for name, element in config.components:
        for fld in element_type(element).fields:
            if fld.unit is not None:
                out[f"components.{name}.{fld.name}"] = (fld.unit, fld.config_bound)
    for cyl, _ in config.cylinders:
        for fld, ub in FIELDS["cylinder"].items():
            out[f"cylinders.{cyl}.{fld}"] = ub
    if isinstance(config.vehicle, Vehicle):
        roles = {r for r, _ in config.vehicle.body.dofs}
        for fld, ub in BODY_FIELDS.items():
            if fld == "sprung_mass" or fld.removesuffix("_inertia") in roles:
                out[f"vehicle.{fld}"] = ub
        for strut in config.vehicle.struts:
            for fld, ub in STRUT_FIELDS.items():
                if fld not in ("x", "y"):  # positions move the wheels on the road: not swept
                    out[f"vehicle.struts.{strut.name}.{fld}"] = ub
    else:
        for fld, ub in FIELDS["vehicle"].items():
            out[f"vehicle.{fld}"] = ub
        for strut in HALF_CAR_STRUTS:
            for fld, ub in FIELDS["wheel"].items():
                out[f"vehicle.{strut}.{fld}"] = ub
    for fld, ub in FIELDS["fluid"].items():
        out[f"fluid.{fld}"] = ub
    return out


def parse_parameter(k: int, table, fields: dict[str, tuple[str, str]], method: str) -> SweptParameter:
    """One ``[[parameters]]`` table, validated.

    Parameters
    ----------
    k : int
        Its position (for the keys of errors, ``parameters.<k>``).
    table : Mapping
        As read.
    fields : dict
        :func:`sweepable_fields` of the configuration.
    method : str
        Sampling method (``points`` only with ``grid``).

    Returns
    -------
    SweptParameter
    """
    prefix = f"parameters.{k}"
    if not isinstance(table, Mapping):
        raise ConfigError(prefix, table, "a table [[parameters]]")
    check_keys(table, prefix, {"key", "low", "high", "scale", "values", "points"})
    key = table.get("key")
    if not isinstance(key, str) or key not in fields:
        raise ConfigError(f"{prefix}.key", key, "a sweepable configuration key, one of "
                          + ", ".join(sorted(fields)))
    unit, bound = fields[key]
    has_range = "low" in table or "high" in table
    if "values" in table:
        if has_range or "scale" in table or "points" in table:
            raise ConfigError(f"{prefix}.values", table["values"],
                              "either values or low/high (with scale, points), not both")
        vals = table["values"]
        if not isinstance(vals, list) or not vals:
            raise ConfigError(f"{prefix}.values", vals, "a non-empty list of values")
        values = tuple(si_value(f"{prefix}.values.{j}", v, unit, bound) for j, v in enumerate(vals))
        return SweptParameter(key, unit, None, None, "linear", values, None)
    for end in ("low", "high"):
        if end not in table:
            raise ConfigError(f"{prefix}.{end}", None, f"a value in {unit_text(unit)} (or give values = [...])")
    low = si_value(f"{prefix}.low", table["low"], unit, bound)
    high = si_value(f"{prefix}.high", table["high"], unit, bound)
    if not high > low:
        raise ConfigError(f"{prefix}.high", table["high"], f"a value above low ({low!r} {unit_text(unit)})")
    scale = table.get("scale", "linear")
    if scale not in ("linear", "log"):
        raise ConfigError(f"{prefix}.scale", scale, "'linear' or 'log'")
    if scale == "log" and not low > 0:
        raise ConfigError(f"{prefix}.low", table["low"], "a positive value for scale = 'log'")
    points = None
    if "points" in table:
        if method != "grid":
            raise ConfigError(f"{prefix}.points", table["points"], "no points unless sampling.method = 'grid'")
        points = int_value(table, prefix, "points", None, 1)
    return SweptParameter(key, unit, low, high, scale, (), points)
