"""Road input: roughness spectra, left/right coherence and profile synthesis."""

from hiirs.road.coherence import (
    CoherenceModel,
    FullyCoherent,
    Independent,
    IsotropicCoherence,
    input_psd_matrix,
)
from hiirs.road.spectrum import RoadSpectrum
from hiirs.road.synthesis import RoadProfile, synthesize_from_psd, synthesize_two_track

__all__ = [
    "CoherenceModel",
    "FullyCoherent",
    "Independent",
    "IsotropicCoherence",
    "RoadProfile",
    "RoadSpectrum",
    "input_psd_matrix",
    "synthesize_from_psd",
    "synthesize_two_track",
]
