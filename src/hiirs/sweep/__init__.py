"""Design studies at scale: sweep specifications, batched evaluation, chunked runs, Pareto fronts."""

from hiirs.sweep.batch import BatchSystem, build_batch, evaluate_designs, road_metrics
from hiirs.sweep.designs import design_table
from hiirs.sweep.spec import METRICS, Parameter, RoadCase, SweepSpec, load_spec, parse_spec

__all__ = ["BatchSystem", "build_batch", "evaluate_designs", "road_metrics", "design_table",
           "METRICS", "Parameter", "RoadCase", "SweepSpec", "load_spec", "parse_spec"]
