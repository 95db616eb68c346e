"""Reading the tables of a configuration tree: allowed keys, quantities with units, strings.

Every function raises :class:`~hiirs.errors.ConfigError` naming the dotted key, the
value as written and what was expected.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Mapping

from hiirs.output.provenance import unit_text
from hiirs.config.units import to_si
from hiirs.errors import ConfigError

__all__ = ["check_keys", "quantity", "si_value", "fields", "subtable", "string", "rekey", "BandError", "check_band"]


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
        raise ConfigError(key, None, "a value" + (f" in {unit_text(unit)}" if unit else "")
                          + f" (missing: add {key}, or start the file with base = \"paper\" to take "
                            "every value you do not set from the preset)")
    value = table[name]
    if unit is None:
        options = bound.split("|")
        if value not in options:
            raise ConfigError(key, value, f"one of {options}")
        return value
    return si_value(key, value, unit, bound)


def si_value(key: str, value, unit: str, bound: str) -> float:
    """A quantity in SI units within its field's bound and below :data:`ABSURD`: a configuration's
    field, or a value a sweep, a search or a locus gives one.

    Parameters
    ----------
    key : str
        Key for the error message.
    value : str or float
        ``"1 MPa"`` or a bare SI number.
    unit : str
        SI unit of the field (pint syntax).
    bound : str
        ``"positive"``, ``"nonnegative"`` or ``"fraction"``.

    Returns
    -------
    float
    """
    v = to_si(key, value, unit, per_revolution=unit.endswith("/revolution"))
    if bound == "positive" and not v > 0:
        raise ConfigError(key, value, f"a positive value in {unit_text(unit)}")
    if bound == "nonnegative" and not v >= 0:
        raise ConfigError(key, value, f"a non-negative value in {unit_text(unit)}")
    if bound == "fraction" and not 0 < v <= 1:
        raise ConfigError(key, value, "a value in (0, 1]")
    if abs(v) > ABSURD.get(unit, 1e15):
        raise ConfigError(key, value, f"a physically plausible value (at most {ABSURD.get(unit, 1e15):g} "
                                      f"{unit_text(unit)})")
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
        raise ConfigError(key, None, f"a table (missing: add [{key}], or start the file with base = \"paper\" "
                                     "to take every table you do not write from the preset)")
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


def _shown(v: float, written: object) -> str:
    """A band edge as written, with its value in Hz when it was written otherwise."""
    hz = f"{v:g} Hz"
    if written is None or isinstance(written, (int, float)) or str(written).strip() == hz:
        return hz
    return f"{written} (= {hz})"


class BandError(ConfigError):
    """A frequency band whose upper edge is not above its lower edge.

    The message names both keys (``analysis.band_low .. analysis.band_high: got 60 Hz
    .. 50 Hz, expected band_low < band_high``) and, when known, the one the user changed;
    :attr:`key` is that key, or both joined by `` .. ``.

    Parameters
    ----------
    keys : tuple of str
        Dotted keys of the lower and the upper edge.
    low, high : float
        The edges in Hz.
    written : tuple
        The edges as written (``None``: not written).
    changed : iterable of str
        The keys among ``keys`` that the user set (a ``--set`` or the user's own file
        over a preset); empty when unknown.
    """

    def __init__(self, keys: tuple[str, str], low: float, high: float, written: tuple = (None, None),
                 changed: Iterable[str] = ()) -> None:
        self.keys, self.low, self.high, self.written = tuple(keys), low, high, tuple(written)
        self.changed = tuple(k for k in keys if k in set(changed))
        both = f"{keys[0]} .. {keys[1]}"
        value = f"{_shown(low, written[0])} .. {_shown(high, written[1])}"
        expected = f"{keys[0].rsplit('.', 1)[-1]} < {keys[1].rsplit('.', 1)[-1]}"
        super().__init__(self.changed[0] if len(self.changed) == 1 else both, value, expected)
        hint = f" (you set {' and '.join(self.changed)})" if self.changed else ""
        self.args = (f"{both}: got {value}, expected {expected}{hint}",)

    def with_changed(self, changed: Iterable[str]) -> "BandError":
        """The same error, naming also ``changed`` among the keys the user set.

        Parameters
        ----------
        changed : iterable of str
            Further keys the user set.

        Returns
        -------
        BandError
        """
        return BandError(self.keys, self.low, self.high, self.written, (*self.changed, *changed))


def check_band(low: float, high: float, keys: tuple[str, str] = ("analysis.band_low", "analysis.band_high"),
               written: tuple = (None, None), changed: Iterable[str] = ()) -> None:
    """Reject a frequency band whose upper edge is not above its lower edge.

    Parameters
    ----------
    low, high : float
        Band edges in Hz.
    keys : tuple of str
        Dotted keys of the lower and the upper edge, both named in the message.
    written : tuple, optional
        The edges as written (their values in Hz when omitted).
    changed : iterable of str, optional
        The keys the user set, named in the message when known.

    Raises
    ------
    BandError
        If ``high <= low`` (or either is NaN).
    """
    if not high > low:
        raise BandError(keys, low, high, written, changed)
