"""Plausibility bounds of the physical values a command or the explorer is given, in one place.

Configuration values have bounds in their declarations (``hiirs.config.tables``); the values
a user states beside a configuration (``hiirs simulate --speed``, ``--charge-pressure``,
``--sine`` …, and the explorer's speeds) are checked here, so that a speed of ``1e9`` is a
one-line error stating the range rather than a number.
"""

from __future__ import annotations

import math
import numbers

from hiirs.errors import ConfigError

__all__ = ["BOUNDS", "check_physical"]

#: kind -> (lowest, highest, unit, what): a value v is plausible when lowest < v <= highest
BOUNDS = {
    "speed": (0.0, 300.0, "km/h", "a vehicle speed"),
    "pressure": (0.0, 1e8, "Pa", "an absolute pressure"),
    "frequency": (0.0, 1e4, "Hz", "a frequency"),
    "amplitude": (0.0, 1.0, "m", "a road amplitude"),
    # shorter than a millimetre a bump is below a point-contact tyre's resolution, and the step
    # limit that resolves it (an eighth of its crossing time) would ask for millions of steps
    "bump_length": (1e-3, 1e3, "m", "a bump length"),
    "road_length": (0.0, 1e7, "m", "a road length"),
    "spacing": (0.0, 100.0, "m", "a sample spacing"),
    "spatial_frequency": (0.0, 1e4, "cycles/m", "a spatial frequency"),
}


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
        For a value that is not a real number (a bool, a string, None), a non-finite one or one
        outside ``(lowest, highest]``; the message states the bounds.
    """
    low, high, unit, what = BOUNDS[kind]
    shown = value if given is None else given
    if isinstance(value, bool) or not isinstance(value, numbers.Real):      # a request's or a spec's value
        raise ConfigError(key, shown, f"{what} in {unit}")
    v = float(value)
    if not (math.isfinite(v) and low < v <= high):
        raise ConfigError(key, shown, f"{what} with {low:g} < value <= {high:g} {unit}")
    return v
