"""The commands' physical options: lists and speeds parsed, each value within the bounds of
:mod:`hiirs.config.plausible` (``--speed 1e9`` is a one-line error stating the range).
"""

from __future__ import annotations

from hiirs.config.plausible import check_physical
from hiirs.config.units import to_si
from hiirs.errors import ConfigError

__all__ = ["SPEED_HELP", "distinct", "parse_list", "speeds_kmh", "speed_kmh"]


def parse_list(text: str, key: str, cast=float) -> list:
    """Split ``"36,72,108"`` into values; a bad item raises :class:`ConfigError`.

    Parameters
    ----------
    text : str
        Comma-separated values.
    key : str
        The option, for the message (``"--speed"``).
    cast : callable
        Converts one item (default :class:`float`).

    Returns
    -------
    list
    """
    out = []
    for item in text.split(","):
        item = item.strip()
        try:
            out.append(cast(item))
        except ValueError:
            raise ConfigError(key, text, f"a comma-separated list of {cast.__name__} values") from None
    return out


#: what a speed option takes, for its help and its errors
SPEED_HELP = "km/h, or with a unit ('72 km/h', '20 m/s', '45 mph')"


def _speed(item: str, key: str, expected: str, text: str) -> float:
    """One speed in km/h within the bounds: a plain number is km/h, a quantity string is converted;
    one that is neither is an error naming ``text`` and ``expected``."""
    try:
        v, given = float(item), None
    except ValueError:
        try:
            v, given = to_si(key, item, "km/h"), item
        except ConfigError:
            raise ConfigError(key, text, expected) from None
    return check_physical(key, v, "speed", given)


def speeds_kmh(text: str, key: str = "--speed") -> list[float]:
    """Comma-separated speeds in km/h (or with units), each within the speed bounds.

    Parameters
    ----------
    text : str
        ``"36,72,108"``, ``"20 m/s, 30 m/s"``.
    key : str
        The option, for the message.

    Returns
    -------
    list of float
        In km/h.
    """
    items = [item.strip() for item in text.split(",")]
    if not any(items):
        raise ConfigError(key, text, "at least one speed in km/h")
    return distinct([_speed(item, key, f"speeds in {SPEED_HELP}, comma-separated", text) for item in items], key,
                    text)


def distinct(values: list, key: str, text: str) -> list:
    """``values`` when no two are equal, else a :class:`ConfigError` (a road or speed given twice would
    be computed, and tabulated, twice).

    Parameters
    ----------
    values : list
        As parsed (``"C"``, or km/h: ``72`` and ``20 m/s`` are one speed).
    key : str
        The option, for the message.
    text : str
        The list as given.

    Returns
    -------
    list
    """
    seen = []
    for v in values:
        if v in seen:
            raise ConfigError(key, text, f"distinct values ({v:g} given twice)" if isinstance(v, float)
                              else f"distinct values ({v} given twice)")
        seen.append(v)
    return values


def speed_kmh(text: str, key: str = "--speed") -> float:
    """One speed in km/h (or with a unit), within the speed bounds.

    Parameters
    ----------
    text : str
        ``"72"``, ``"72 km/h"``, ``"20 m/s"``.
    key : str

    Returns
    -------
    float
        In km/h.
    """
    return _speed(text.strip(), key, f"a speed in {SPEED_HELP}", text)
