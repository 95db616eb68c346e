"""Ride-comfort measures: ISO 2631-1 frequency weightings."""

from hiirs.comfort.iso2631 import WEIGHTINGS, WeightingParameters, weighted_rms, weighting, weighting_magnitude

__all__ = ["WEIGHTINGS", "WeightingParameters", "weighted_rms", "weighting", "weighting_magnitude"]
