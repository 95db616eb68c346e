"""The comfort–energy front of a circuit: a multi-objective search over its design on a fast
surrogate (the statistical linearisation), every front point verified by a simulation
ensemble (docs/optimise.md)."""

from hiirs.optimise.spec import Constraint, OptimiseSpec, load_optimise_spec, parse_optimise_spec

__all__ = ["Constraint", "OptimiseSpec", "load_optimise_spec", "parse_optimise_spec"]
