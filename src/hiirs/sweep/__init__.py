"""Design studies at scale: sweep specifications, batched evaluation, chunked runs, Pareto fronts.

* :mod:`hiirs.sweep.keys`: sweepable keys and swept parameters;
* :mod:`hiirs.sweep.metrics`: metric names (the output catalogue's) and modal metrics;
* :mod:`hiirs.sweep.spec`: the specification file;
* :mod:`hiirs.sweep.designs`: design tables (grid, Latin hypercube, Sobol);
* :mod:`hiirs.sweep.batch`: a batch of designs as one system with a design axis;
* :mod:`hiirs.sweep.road_metrics`, :mod:`hiirs.sweep.evaluate`: the metrics;
* :mod:`hiirs.sweep.runner` (with :mod:`~hiirs.sweep.backends`, :mod:`~hiirs.sweep.assemble`;
  progress through :mod:`hiirs.output.progress`): chunked, resumable runs;
* :mod:`hiirs.sweep.pareto`: Pareto fronts.
"""

from hiirs.sweep.batch import DesignBatch, build_batch
from hiirs.sweep.designs import design_table
from hiirs.sweep.evaluate import evaluate_designs, modal_metrics
from hiirs.sweep.metrics import MODAL_METRICS, check_metric, metric_catalogue
from hiirs.sweep.road_metrics import road_metrics
from hiirs.sweep.spec import SweptParameter, RoadCase, SweepSpec, load_spec, parse_spec

__all__ = ["DesignBatch", "build_batch", "evaluate_designs", "modal_metrics", "road_metrics",
           "design_table", "MODAL_METRICS", "check_metric", "metric_catalogue", "SweptParameter",
           "RoadCase", "SweepSpec", "load_spec", "parse_spec"]
