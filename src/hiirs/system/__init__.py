"""The coupled mechanical–hydraulic system and its frequency response."""

from hiirs.system.coupled import Chamber, CoupledSystem
from hiirs.system.response import FrequencyResponse, frequency_response

__all__ = ["Chamber", "CoupledSystem", "FrequencyResponse", "frequency_response"]
