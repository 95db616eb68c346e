"""Reading the tables of a configuration tree: allowed keys, quantities with units, strings.

Every function raises :class:`~hiirs.errors.ConfigError` naming the dotted key, the
value as written and what was expected.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Mapping

from hiirs.config.units import to_si
from hiirs.errors import ConfigError

__all__ = ["check_keys", "quantity", "fields", "subtable", "string", "rekey", "check_band"]


#: magnitudes beyond which a value in this SI unit is taken for a typing error
ABSURD = {"kg": 1e6, "kg*m**2": 1e7, "m/s": 1e5, "m": 1e4, "N/m": 1e10, "N*s/m": 1e8, "Hz": 1e6,
          "Pa": 1e13, "kg/m**3": 1e5}


def check_keys(table: Mapping, prefix: str, allowed: Iterable[str]) -> None:
    """Reject every key of ``table`` that is not in ``allowed``.

    Parameters
    ----------
    table : mapping
        The table as written.
    prefix : str
        Its dotted key (``""`` for the root).
    allowed : iterable of str
        The keys it may contain.
    """
    allowed = set(allowed)
    for k in table:
        if k not in allowed:
            close = difflib.get_close_matches(str(k), sorted(allowed), n=3, cutoff=0.6)
            hint = (f"did you mean {' or '.join(repr(c) for c in close)}?" if close else
                    f"allowed: {sorted(allowed)}" if len(allowed) <= 12 else
                    f"one of {len(allowed)} keys (hiirs config show lists them)")
            raise ConfigError(f"{prefix}.{k}" if prefix else k, table[k], f"no such key; {hint}")


def quantity(table: Mapping, prefix: str, name: str, unit: str | None, bound: str) -> float | str:
    """One field of a table, in SI units (or a string of a choice field), bound checked.

    Parameters
    ----------
    table : mapping
        The table as written.
    prefix : str
        Its dotted key.
    name : str
        The field.
    unit : str or None
        SI unit in pint syntax; ``None`` for a choice among strings.
    bound : str
        ``"positive"``, ``"nonnegative"``, ``"fraction"``, or the choices joined by ``|``.

    Returns
    -------
    float or str
    """
    key = f"{prefix}.{name}"
    if name not in table:
        raise ConfigError(key, None, "a value" + (f" in {unit}" if unit else "")
                          + f" (missing: add {key}, or start the file with base = \"paper\" to take "
                            "every value you do not set from the preset)")
    value = table[name]
    if unit is None:
        options = bound.split("|")
        if value not in options:
            raise ConfigError(key, value, f"one of {options}")
        return value
    v = to_si(key, value, unit, per_revolution=unit.endswith("/revolution"))
    if bound == "positive" and not v > 0:
        raise ConfigError(key, value, "a positive value")
    if bound == "nonnegative" and not v >= 0:
        raise ConfigError(key, value, "a non-negative value")
    if bound == "fraction" and not 0 < v <= 1:
        raise ConfigError(key, value, "a value in (0, 1]")
    if abs(v) > ABSURD.get(unit, 1e15):
        raise ConfigError(key, value, f"a physically plausible value (at most {ABSURD.get(unit, 1e15):g} {unit})")
    return v


def fields(table: Mapping, prefix: str, spec: Mapping[str, tuple], extra: Iterable[str] = ()) -> dict:
    """Every field of ``spec`` read from a table that may contain nothing else but ``extra``.

    Parameters
    ----------
    table : mapping
        The table as written.
    prefix : str
        Its dotted key.
    spec : mapping
        Field name -> ``(unit, bound)`` (:mod:`hiirs.config.schema`).
    extra : iterable of str
        Further keys allowed in the table (read elsewhere).

    Returns
    -------
    dict
        Field name -> value in SI units.
    """
    if not isinstance(table, Mapping):
        raise ConfigError(prefix, table, "a table")
    check_keys(table, prefix, list(spec) + list(extra))
    return {name: quantity(table, prefix, name, unit, bound) for name, (unit, bound) in spec.items()}


def subtable(tree: Mapping, prefix: str, name: str) -> Mapping:
    """The table ``name`` inside ``tree``, which must exist.

    Parameters
    ----------
    tree : mapping
        The enclosing table.
    prefix : str
        Its dotted key (``""`` for the root).
    name : str
        The key of the sub-table.

    Returns
    -------
    mapping
    """
    key = f"{prefix}.{name}" if prefix else name
    if name not in tree:
        raise ConfigError(key, None, "a table")
    v = tree[name]
    if not isinstance(v, Mapping):
        raise ConfigError(key, v, "a table")
    return v


def string(table: Mapping, key: str, name: str) -> str:
    """A non-empty string field.

    Parameters
    ----------
    table : mapping
        The table as written.
    key : str
        Its dotted key.
    name : str
        The field.

    Returns
    -------
    str
    """
    if name not in table:
        raise ConfigError(f"{key}.{name}", None, "a string")
    v = table[name]
    if not isinstance(v, str) or not v:
        raise ConfigError(f"{key}.{name}", v, "a non-empty string")
    return v


def rekey(exc: ConfigError, prefix: str, written: Mapping) -> ConfigError:
    """An element's error (keyed ``<type>.<field>``) re-keyed to the configuration.

    Parameters
    ----------
    exc : ConfigError
        As raised by the element.
    prefix : str
        Dotted key of the table the element was built from.
    written : mapping
        That table as written (its value replaces the SI value in the message).

    Returns
    -------
    ConfigError
    """
    field = exc.key.split(".", 1)[-1]
    return ConfigError(f"{prefix}.{field}", written.get(field, exc.value), exc.expected)


def check_band(low: float, high: float, key: str, written: object = None) -> None:
    """Reject a frequency band whose upper edge is not above its lower edge.

    Parameters
    ----------
    low, high : float
        Band edges in Hz.
    key : str
        Dotted key of the upper edge, for the message (``"analysis.band_high"``).
    written : object, optional
        The upper edge as written (``high`` when omitted).

    Raises
    ------
    ConfigError
        If ``high <= low`` (or either is NaN).
    """
    if not high > low:
        raise ConfigError(key, high if written is None else written,
                          f"a frequency above the lower band edge ({low:g} Hz)")
