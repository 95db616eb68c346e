"""Plausibility bounds of the physical values given on the command line, in one place.

Configuration values have bounds in their declarations (``hiirs.config.tables``); the
options of the commands (``--speed``, ``--charge-pressure``, ``--sine`` …) are checked
here, so that ``--speed 1e9`` is a one-line error stating the range rather than a number.
"""

from __future__ import annotations

import math

from hiirs.config.units import to_si
from hiirs.errors import ConfigError

__all__ = ["BOUNDS", "SPEED_HELP", "parse_list", "check_physical", "speeds_kmh", "speed_kmh"]

#: kind -> (lowest, highest, unit, what): a value v is plausible when lowest < v <= highest
BOUNDS = {
    "speed": (0.0, 300.0, "km/h", "a vehicle speed"),
    "pressure": (0.0, 1e8, "Pa", "an absolute pressure"),
    "frequency": (0.0, 1e4, "Hz", "a frequency"),
    "amplitude": (0.0, 1.0, "m", "a road amplitude"),
    "bump_length": (0.0, 1e3, "m", "a bump length"),
    "road_length": (0.0, 1e7, "m", "a road length"),
    "spacing": (0.0, 100.0, "m", "a sample spacing"),
    "spatial_frequency": (0.0, 1e4, "cycles/m", "a spatial frequency"),
}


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


def check_physical(key: str, value: float, kind: str, given: object = None) -> float:
    """``value`` when it lies within the bounds of ``kind``, else a :class:`ConfigError`.

    Parameters
    ----------
    key : str
        The option (``"--speed"``), for the message.
    value : float
        The value in the unit of :data:`BOUNDS` (km/h for a speed, SI otherwise).
    kind : str
        A key of :data:`BOUNDS`.
    given : object, optional
        The value as written (``"1e12 Pa"``), for the message; default ``value``.

    Returns
    -------
    float

    Raises
    ------
    ConfigError
        For a non-finite value or one outside ``(lowest, highest]``; the message states both.
    """
    low, high, unit, what = BOUNDS[kind]
    v = float(value)
    if not (math.isfinite(v) and low < v <= high):
        raise ConfigError(key, value if given is None else given, f"{what} with {low:g} < value <= {high:g} {unit}")
    return v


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
    return [_speed(item, key, f"speeds in {SPEED_HELP}, comma-separated", text) for item in items]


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
