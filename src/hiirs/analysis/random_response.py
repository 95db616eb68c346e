"""Response of a car to a random road (paper section 3.2.2, Eqs. 48-55): the entry points.

The implementation is split by concept:

* :mod:`hiirs.analysis.road_transfer`: the outputs' transfer functions, evaluated once
  per system (:func:`road_transfer`, :class:`RoadTransfer`) on a
  :class:`~hiirs.numerics.grid.FrequencyGrid`;
* :mod:`hiirs.analysis.road_response`: PSDs, RMS values, peak frequencies, weighted RMS
  and stroke usage for a road (:func:`road_response`, :class:`RoadResponse`);
* :mod:`hiirs.analysis.road_response_loop`: the slow per-frequency reference
  (:func:`road_response_loop`).

Outputs and statistics carry the names of the catalogue :mod:`hiirs.outputs`
(``heave_acc``, ``roll_acc``, ``travel[<strut>]``, ``tyre_load[<strut>]``,
``pressure[<node>]``, ``flow[<branch>]``; ``heave_acc_rms_wk``, ``roll_acc_peak_hz`` …).
:func:`kmh_to_ms` lives in :mod:`hiirs.road.speed` and is re-exported here.
"""

from hiirs.analysis.road_response import (HEAVE_WEIGHTING, ROLL_WEIGHTING, RoadResponse,
                                          road_response, road_response_from_psd)
from hiirs.analysis.road_response_loop import road_response_loop
from hiirs.analysis.road_transfer import RoadTransfer, road_transfer
from hiirs.road.speed import kmh_to_ms

__all__ = [
    "HEAVE_WEIGHTING",
    "ROLL_WEIGHTING",
    "RoadTransfer",
    "RoadResponse",
    "road_transfer",
    "road_response",
    "road_response_from_psd",
    "road_response_loop",
    "kmh_to_ms",
]
