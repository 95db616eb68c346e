"""ISO 2631-1 vibration total value of several axes (a seated person in a full car).

The overall vibration total value of weighted RMS accelerations (ISO 2631-1:1997,
clause 8.2.3 for comfort; the same form in clause 7.2.3 for health) is

``a_v = sqrt( Σ_i k_i² a_wi² )``,

``a_wi`` the frequency-weighted RMS acceleration of axis ``i`` (m/s², rad/s² for a
rotation) and ``k_i`` its multiplying factor (dimensionless, m/rad for a rotation, so
that ``k_i a_wi`` is in m/s²). The weightings are those of :mod:`hiirs.comfort.iso2631`
(``WEIGHTINGS``); this module only names, for each axis, which one applies and its
factor.

Factors for a seated person, ISO 2631-1:1997 (weightings: Table 1, principal, for
translations; Table 2, additional, for rotations):

=========  ==========================  =========  ================  =================
axis       motion, on the seat surface weighting  k, comfort 8.2.3  k, health 7.2.3
=========  ==========================  =========  ================  =================
``x``      fore-aft translation        Wd         1                 1.4
``y``      lateral translation         Wd         1                 1.4
``z``      vertical translation        Wk         1                 1
``rx``     roll                        We         0.63 m/rad        (not defined)
``ry``     pitch                       We         0.4 m/rad         (not defined)
``rz``     yaw                         We         0.2 m/rad         (not defined)
=========  ==========================  =========  ================  =================

The health assessment of clause 7.2.3 uses translations only; its factors for ``x`` and
``y`` are 1.4, not 1 (and clause 7.2.3 judges by the largest axis, the vibration total
value being an alternative when two or more axes are comparable). Seat-back and feet
factors (clause 8.2.3 as well) are not tabulated here.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike

from hiirs.comfort import iso2631
from hiirs.errors import ConfigError

__all__ = ["AxisFactor", "SEAT_COMFORT", "SEAT_HEALTH", "axis_weighted_rms", "vibration_total_value",
           "vibration_total_value_from_psd"]


@dataclass(frozen=True)
class AxisFactor:
    """Multiplying factor and frequency weighting of one axis (ISO 2631-1:1997).

    Parameters
    ----------
    k : float
        Multiplying factor: dimensionless for a translation, m/rad for a rotation.
    weighting : str
        Name of the frequency weighting in :data:`hiirs.comfort.iso2631.WEIGHTINGS`.
    quantity : str
        Unit of the weighted RMS acceleration of the axis (``"m/s^2"`` or ``"rad/s^2"``).
    """

    k: float
    weighting: str
    quantity: str

    def __post_init__(self) -> None:
        if not (isinstance(self.k, (int, float)) and math.isfinite(self.k) and self.k > 0.0):
            raise ConfigError("comfort.k", self.k, "a finite multiplying factor > 0")
        if self.weighting not in iso2631.WEIGHTINGS:
            raise ConfigError("comfort.weighting", self.weighting, "one of " + ", ".join(sorted(iso2631.WEIGHTINGS)))
        object.__setattr__(self, "k", float(self.k))


_TRANSLATION, _ROTATION = "m/s^2", "rad/s^2"

#: Seated person, seat surface, comfort: ISO 2631-1:1997 clause 8.2.3 (factors),
#: Tables 1 and 2 (weightings).
SEAT_COMFORT: Mapping[str, AxisFactor] = MappingProxyType({
    "x": AxisFactor(1.0, "Wd", _TRANSLATION),
    "y": AxisFactor(1.0, "Wd", _TRANSLATION),
    "z": AxisFactor(1.0, "Wk", _TRANSLATION),
    "rx": AxisFactor(0.63, "We", _ROTATION),
    "ry": AxisFactor(0.4, "We", _ROTATION),
    "rz": AxisFactor(0.2, "We", _ROTATION),
})

#: Seated person, seat surface, health: ISO 2631-1:1997 clause 7.2.3 (translations only).
SEAT_HEALTH: Mapping[str, AxisFactor] = MappingProxyType({
    "x": AxisFactor(1.4, "Wd", _TRANSLATION),
    "y": AxisFactor(1.4, "Wd", _TRANSLATION),
    "z": AxisFactor(1.0, "Wk", _TRANSLATION),
})


def _factor(axis: object, factors: Mapping[str, AxisFactor]) -> AxisFactor:
    if not isinstance(axis, str) or axis not in factors:
        raise ConfigError("comfort.axis", axis, "one of " + ", ".join(factors))
    return factors[axis]


def vibration_total_value(weighted_rms: Mapping[str, float],
                          factors: Mapping[str, AxisFactor] = SEAT_COMFORT) -> float:
    """Overall vibration total value ``a_v = sqrt(Σ k_i² a_wi²)`` (ISO 2631-1:1997 8.2.3).

    Parameters
    ----------
    weighted_rms : mapping of str to float
        Frequency-weighted RMS acceleration per axis name (``"x"``, ``"y"``, ``"z"`` in
        m/s², ``"rx"``, ``"ry"``, ``"rz"`` in rad/s² for :data:`SEAT_COMFORT`), each
        finite and >= 0, at least one axis. Axes left out contribute nothing.
    factors : mapping of str to AxisFactor, optional
        Multiplying factors by axis name; default :data:`SEAT_COMFORT`.

    Returns
    -------
    float
        ``a_v`` in m/s².

    Raises
    ------
    ConfigError
        ``key="comfort.axis"`` (the value is the axis) for an axis not in ``factors``
        or no axis; ``key="weighted_rms[<axis>]"`` for a negative or non-finite value.
    """
    if not isinstance(weighted_rms, Mapping) or not weighted_rms:
        raise ConfigError("comfort.axis", weighted_rms, "a mapping of at least one axis name to its weighted RMS")
    total = 0.0
    for axis, value in weighted_rms.items():
        k = _factor(axis, factors).k
        try:
            a = float(value)
        except (TypeError, ValueError):
            a = math.nan
        if isinstance(value, bool) or not math.isfinite(a) or a < 0.0:
            raise ConfigError(f"weighted_rms[{axis}]", value, "a finite weighted RMS acceleration >= 0")
        total += (k * a) ** 2
    return math.sqrt(total)


def axis_weighted_rms(f: ArrayLike, psd: ArrayLike, axis: str, band: tuple[float, float],
                      factors: Mapping[str, AxisFactor] = SEAT_COMFORT) -> float:
    """Weighted RMS of one axis's acceleration PSD with the axis's weighting (no factor k).

    Parameters
    ----------
    f : array_like, shape (nfreq,)
        Strictly increasing frequencies in Hz, >= 0.
    psd : array_like, shape (nfreq,)
        One-sided acceleration PSD of the axis per Hz ((m/s²)²/Hz; (rad/s²)²/Hz for a
        rotation).
    axis : str
        Axis name in ``factors`` (``"z"``, ``"rx"``, ...): it chooses the weighting.
    band : tuple of float
        ``(f_lo, f_hi)`` in Hz inside the grid (ISO 2631-1: 0.5-80 Hz for comfort).
    factors : mapping of str to AxisFactor, optional
        Weighting per axis; default :data:`SEAT_COMFORT`.

    Returns
    -------
    float
        ``a_w = sqrt(∫ |W(f)|² psd df)`` by :func:`hiirs.comfort.iso2631.weighted_rms`,
        in the unit of the axis.

    Raises
    ------
    ConfigError
        ``key="comfort.axis"`` for an axis not in ``factors``.
    """
    name = _factor(axis, factors).weighting
    return float(np.asarray(iso2631.weighted_rms(f, psd, name, band)))


def vibration_total_value_from_psd(f: ArrayLike, psd: Mapping[str, ArrayLike], band: tuple[float, float],
                                   factors: Mapping[str, AxisFactor] = SEAT_COMFORT) -> float:
    """Vibration total value of several axes given by their acceleration PSDs.

    Each axis is weighted by :func:`axis_weighted_rms`, then combined by
    :func:`vibration_total_value`. The axes are combined as independent (root sum of
    squares, as the standard does); cross-spectra between axes play no part.

    Parameters
    ----------
    f : array_like, shape (nfreq,)
        Strictly increasing frequencies in Hz, >= 0, common to every axis.
    psd : mapping of str to array_like
        One-sided acceleration PSD per axis name, each of shape ``(nfreq,)``.
    band : tuple of float
        ``(f_lo, f_hi)`` in Hz inside the grid.
    factors : mapping of str to AxisFactor, optional
        Factors and weightings by axis name; default :data:`SEAT_COMFORT`.

    Returns
    -------
    float
        ``a_v`` in m/s².

    Raises
    ------
    ConfigError
        ``key="comfort.axis"`` for an axis not in ``factors`` or no axis.
    """
    if not isinstance(psd, Mapping) or not psd:
        raise ConfigError("comfort.axis", psd, "a mapping of at least one axis name to its acceleration PSD")
    for axis in psd:
        _factor(axis, factors)
    return vibration_total_value({axis: axis_weighted_rms(f, p, axis, band, factors) for axis, p in psd.items()},
                                 factors)
