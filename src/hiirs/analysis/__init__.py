"""Analyses built on the system model (random road response, comparisons, cross-checks)."""

from hiirs.analysis.random_response import RoadResponse, RoadTransfer, road_response, road_transfer
from hiirs.analysis.timedomain import TimeDomainCheck, time_domain_rms

__all__ = ["RoadResponse", "RoadTransfer", "TimeDomainCheck", "road_response", "road_transfer", "time_domain_rms"]
