"""Ride-comfort measures: ISO 2631-1 frequency weightings and the vibration total value."""

from hiirs.comfort.iso2631 import WEIGHTINGS, WeightingParameters, weighted_rms, weighting, weighting_magnitude
from hiirs.comfort.vtv import (
    SEAT_COMFORT,
    SEAT_HEALTH,
    AxisFactor,
    axis_weighted_rms,
    vibration_total_value,
    vibration_total_value_from_psd,
)

__all__ = [
    "SEAT_COMFORT",
    "SEAT_HEALTH",
    "WEIGHTINGS",
    "AxisFactor",
    "WeightingParameters",
    "axis_weighted_rms",
    "vibration_total_value",
    "vibration_total_value_from_psd",
    "weighted_rms",
    "weighting",
    "weighting_magnitude",
]
