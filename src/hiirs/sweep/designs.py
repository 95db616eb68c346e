"""Design tables: the parameter values of every design of a sweep, in SI units.

* ``grid``: the Cartesian product of every parameter's values (a range gives
  ``points`` values, default ``sampling.n``, spaced linearly or logarithmically, both
  ends included); the first parameter varies slowest.
* ``lhs``: a Latin hypercube of ``n`` points (:class:`scipy.stats.qmc.LatinHypercube`).
* ``sobol``: ``n`` points of a scrambled Sobol sequence
  (:class:`scipy.stats.qmc.Sobol`; a power of two keeps its balance properties).

For lhs and sobol a unit coordinate ``u`` maps to ``low + u (high - low)`` (linear),
``low (high/low)^u`` (log), or for explicit values to ``values[floor(u k)]``. Both are
seeded with ``sampling.seed``: the same specification gives the same table.
"""

from __future__ import annotations

import itertools
import warnings

import numpy as np

from hiirs.config import Config, build_system, with_overrides
from hiirs.numerics.lazy import lazy_module
from hiirs.sweep.spec import SweptParameter, SweepSpec

#: imported on first use: a grid sweep and the process-pool workers do not need it
qmc = lazy_module("scipy.stats.qmc")

__all__ = ["design_table", "unit_to_values", "grid_values"]


def grid_values(p: SweptParameter, default_points: int) -> np.ndarray:
    """The grid values of one parameter.

    Parameters
    ----------
    p : SweptParameter
    default_points : int
        Points of a range without its own ``points``.

    Returns
    -------
    numpy.ndarray
        Shape ``(k,)``, both ends of a range included.
    """
    if p.values:
        return np.array(p.values, dtype=float)
    k = p.points if p.points is not None else default_points
    if k == 1:
        return np.array([p.low if p.scale == "linear" else float(np.sqrt(p.low * p.high))])
    if p.scale == "log":
        v = np.geomspace(p.low, p.high, k)
    else:
        v = np.linspace(p.low, p.high, k)
    v[0], v[-1] = p.low, p.high
    return v


def unit_to_values(p: SweptParameter, u: np.ndarray) -> np.ndarray:
    """Map unit-cube coordinates to parameter values.

    Parameters
    ----------
    p : SweptParameter
    u : numpy.ndarray
        Coordinates in [0, 1).

    Returns
    -------
    numpy.ndarray
        Values, shape of ``u``.
    """
    u = np.asarray(u, dtype=float)
    if p.values:
        vals = np.array(p.values, dtype=float)
        idx = np.minimum((u * vals.size).astype(np.int64), vals.size - 1)
        return vals[idx]
    if p.scale == "log":
        return np.exp(np.log(p.low) + u * (np.log(p.high) - np.log(p.low)))
    return p.low + u * (p.high - p.low)


def design_table(spec: SweepSpec) -> np.ndarray:
    """Values of every swept parameter for every design.

    Parameters
    ----------
    spec : SweepSpec

    Returns
    -------
    numpy.ndarray
        Shape ``(n_design, n_param)``, SI units.
    """
    params = spec.parameters
    d = len(params)
    if spec.method == "grid":
        axes = [grid_values(p, spec.n) for p in params]
        rows = np.array(list(itertools.product(*axes)), dtype=float)
        return rows.reshape(-1, d)
    if spec.method == "lhs":
        u = qmc.LatinHypercube(d=d, seed=np.random.default_rng(spec.seed)).random(spec.n)
    else:
        sampler = qmc.Sobol(d=d, scramble=True, seed=np.random.default_rng(spec.seed))
        with warnings.catch_warnings():
            # a sample size that is not a power of two loses the balance properties;
            # that is the user's choice (documented), not an error
            warnings.simplefilter("ignore", UserWarning)
            u = sampler.random(spec.n)
    return np.column_stack([unit_to_values(p, u[:, k]) for k, p in enumerate(params)])


def design_system(config: Config, keys, row):
    """The scalar system of one design (via overrides).

    Parameters
    ----------
    config : Config
    keys : sequence of str
    row : sequence of float
        SI values of ``keys``.

    Returns
    -------
    CoupledSystem
    """
    cfg = with_overrides(config, [f"{k}={float(v)!r}" for k, v in zip(keys, row)])
    return build_system(cfg)
