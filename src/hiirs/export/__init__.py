"""Exports for the engineer's toolchain: the linear model as an LTI state space (``.npz``,
``.mat``, ``.json``; :func:`load_statespace`), its balanced truncation, and the circuit
schematic."""

from hiirs.export.balanced import balanced_truncation, hankel_singular_values
from hiirs.export.files import load_statespace, read_statespace, write_statespace
from hiirs.export.statespace import Channel, LinearModel, linear_statespace, statespace_from_config

__all__ = ["Channel", "LinearModel", "linear_statespace", "statespace_from_config",
           "balanced_truncation", "hankel_singular_values", "write_statespace", "read_statespace",
           "load_statespace"]
