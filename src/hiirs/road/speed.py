"""Vehicle speed: the one conversion from km/h (how roads and tables state it) to m/s."""

from __future__ import annotations

from hiirs.road.spectrum import check_positive_finite

__all__ = ["KMH_PER_MS", "kmh_to_ms", "ms_to_kmh"]

#: km/h in one m/s.
KMH_PER_MS = 3.6


def kmh_to_ms(speed_kmh: float, key: str = "speed") -> float:
    """Speed in m/s from km/h, validated (finite, > 0).

    Parameters
    ----------
    speed_kmh : float
        Speed in km/h (finite, > 0).
    key : str, optional
        Name given to the value in the error message (default ``"speed"``).

    Returns
    -------
    float
        ``speed_kmh / 3.6`` in m/s.

    Raises
    ------
    ConfigError
        If ``speed_kmh`` is not a finite positive number.
    """
    return check_positive_finite(key, speed_kmh) / KMH_PER_MS


def ms_to_kmh(speed: float) -> float:
    """Speed in km/h from m/s (no validation: for labels and summaries).

    Parameters
    ----------
    speed : float
        Speed in m/s.

    Returns
    -------
    float
        ``speed * 3.6`` in km/h.
    """
    return float(speed) * KMH_PER_MS
