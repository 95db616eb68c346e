"""Sweep specification files (TOML): parameters, sampling, metrics, roads and output.

A specification names the base configuration (``config``, default the built-in paper
preset, plus optional ``overrides``), the parameters to vary (``[[parameters]]``, see
:mod:`hiirs.sweep.keys`), how to sample them (``[sampling]``), what to compute
(``[metrics]``, catalogue names, see :mod:`hiirs.sweep.metrics`), where to write it
(``[output]``) and which columns span the Pareto fronts (``[pareto]``). Every unknown
key is rejected; every error is a :class:`~hiirs.errors.ConfigError` naming the key.

``metrics.linearisation = "statistical"`` computes the road metrics of each design at
the fixed point of its statistical linearisation (:mod:`hiirs.sweep.statistical`), with
the mean pressures and a convergence flag as extra columns; ``"simulation"`` runs the
nonlinear simulation of each design on each road and seed of a ``[simulation]`` table
(:mod:`hiirs.sweep.simulated`: a simulation campaign). With ``"statistical"``,
``metrics.leg_law`` names the rectifier legs' law of the fixed points (default ``"relay"``;
one of :data:`hiirs.statlin.leg_laws.CIRCUIT_LEG_LAWS`).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

from hiirs import defaults
from hiirs.config import Config, load_config
from hiirs.config.loader import read_toml
from hiirs.config.plausible import check_physical
from hiirs.config.tables import check_band
from hiirs.errors import ConfigError, renamed
from hiirs.statlin.leg_laws import CIRCUIT_LEG_LAWS
from hiirs.sweep.keys import SweptParameter, check_keys, int_value, parse_parameter, si_value, sweepable_fields
from hiirs.sweep.metrics import MODAL_CERTIFIED, check_metric, is_modal, is_peak

__all__ = ["SAMPLING_METHODS", "LINEARISATIONS", "SweptParameter", "RoadCase", "SweepSpec", "load_spec", "parse_spec",
           "sweepable_fields", "PARETO_DEFAULTS"]

SAMPLING_METHODS = ("grid", "lhs", "sobol")
#: ``metrics.linearisation``: the configured linear model, the statistical fixed point per design, or the
#: nonlinear simulation (a campaign, with a ``[simulation]`` table).
LINEARISATIONS = ("linear", "statistical", "simulation")
_COHERENCES = ("isotropic", "coherent", "independent")
_ROAD_CLASSES = tuple("ABCDEFGH")
#: Default columns of the Pareto fronts, first present wins.
PARETO_DEFAULTS = (("comfort", ("heave_acc_rms_wk", "heave_acc_rms", "heave_acc_rms_wk_mean", "heave_acc_rms_mean")),
                   ("power", ("harvested_power", "harvested_power_mean")),
                   ("roll", ("roll_acc_rms_we", "roll_acc_rms", "roll_acc_rms_we_mean", "roll_acc_rms_mean")),
                   ("bounce", ("heave_acc_rms_wk", "heave_acc_rms", "heave_acc_rms_wk_mean", "heave_acc_rms_mean")))


def _table(tree: Mapping, name: str, required: bool = False) -> Mapping:
    if name not in tree:
        if required:
            raise ConfigError(name, None, "a table")
        return {}
    v = tree[name]
    if not isinstance(v, Mapping):
        raise ConfigError(name, v, "a table")
    return v


@dataclass(frozen=True)
class RoadCase:
    """An ISO 8608 road class driven at a speed (km/h)."""

    road_class: str
    speed_kmh: float

    @property
    def label(self) -> str:
        """``"B_72kmh"``: the column suffix when a sweep has several roads."""
        return f"{self.road_class}_{self.speed_kmh:g}kmh"


@dataclass(frozen=True, eq=False)
class SweepSpec:
    """A validated sweep specification.

    Attributes
    ----------
    parameters : tuple of SweptParameter
    method : str
        ``"grid"``, ``"lhs"`` or ``"sobol"``.
    n : int
        Number of samples (lhs, sobol) or default grid points per range (grid).
    seed : int
        Seed of the lhs / sobol generators (scipy.stats.qmc).
    metrics : tuple of str
        Catalogue metric names (:mod:`hiirs.sweep.metrics`).
    roads : tuple of RoadCase
        At least one when a road metric is asked for.
    coherence : str or None
        Left/right coherence; ``None`` takes the configuration's ``road.coherence``.
    n_freq : int
        Log-spaced frequencies over the band (both ends included).
    band : tuple of float
        RMS and power band in Hz (default the configuration's ``analysis.band``).
    output : Path
        CSV file written at the end.
    chunk_size : int
        Designs per chunk (the unit of work, of checkpointing and of resuming).
    pareto_comfort, pareto_power, pareto_roll, pareto_bounce : str or None
        Columns of the two Pareto fronts (comfort vs power, roll vs bounce).
    config_path : str or None
        Base configuration file (``None``: the paper preset).
    overrides : tuple of str
        ``key=value`` assignments applied to the base configuration.
    config : Config
        The loaded base configuration.
    source : Mapping
        The specification as read (for fingerprints), read-only.
    linearisation : str
        ``metrics.linearisation``, one of :data:`LINEARISATIONS` (default ``"linear"``).
    simulation : RunSettings or None
        The ``[simulation]`` table of a campaign (:func:`hiirs.sweep.simulated.parse_simulation`).
    leg_law : str
        ``metrics.leg_law``: the rectifier legs' law of the statistical fixed points (default ``"relay"``).
    """

    parameters: tuple[SweptParameter, ...]
    method: str
    n: int
    seed: int
    metrics: tuple[str, ...]
    roads: tuple[RoadCase, ...]
    coherence: str | None
    n_freq: int
    band: tuple[float, float]
    output: Path
    chunk_size: int
    pareto_comfort: str | None
    pareto_power: str | None
    pareto_roll: str | None
    pareto_bounce: str | None
    config_path: str | None
    overrides: tuple[str, ...]
    config: Config
    source: Mapping = field(repr=False)
    linearisation: str = "linear"
    simulation: object = None
    leg_law: str = "relay"

    @property
    def keys(self) -> tuple[str, ...]:
        """The swept configuration keys, in order."""
        return tuple(p.key for p in self.parameters)

    @property
    def road_metrics(self) -> tuple[str, ...]:
        """The metrics computed from the road response, in order."""
        return tuple(m for m in self.metrics if not is_modal(m))

    @property
    def modal_metrics(self) -> tuple[str, ...]:
        """The modal metrics, in order."""
        return tuple(m for m in self.metrics if is_modal(m))

    def metric_columns(self) -> tuple[str, ...]:
        """Output columns of the metrics: road metrics once per road (suffixed
        ``@<class>_<speed>kmh`` when there are several roads), then modal metrics and,
        with them, ``modal_certified`` (1 where the design's mode count was established,
        0 where the design is flagged). With ``linearisation = "statistical"`` the road
        metrics are followed by each node's ``mean_pressure[<node>]``, ``statlin_converged``
        and ``statlin_iterations``, once per road."""
        return _all_columns(self.metrics, self.roads, self.config, self.linearisation)

    def fingerprint(self) -> str:
        """SHA-256 of everything that determines the rows (spec and configuration)."""
        payload = {k: v for k, v in self.source.items() if k != "output"}
        out = dict(self.source.get("output", {}))
        out.pop("path", None)
        payload["output"] = out
        text = json.dumps(payload, sort_keys=True, default=str) + "\n" + self.config.toml
        if self.simulation is not None:           # with the defaults resolved (the method depends on numba)
            text += "\n" + repr(self.simulation)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _road(k: int, item) -> RoadCase:
    prefix = f"metrics.roads.{k}"
    if not isinstance(item, Mapping):
        raise ConfigError(prefix, item, "a table {class = 'B', speed_kmh = 72}")
    check_keys(item, prefix, {"class", "speed_kmh"})
    cls = item.get("class")
    if cls not in _ROAD_CLASSES:
        raise ConfigError(f"{prefix}.class", cls, f"an ISO 8608 class, one of {list(_ROAD_CLASSES)}")
    return RoadCase(cls, check_physical(f"{prefix}.speed_kmh", item.get("speed_kmh"), "speed"))


def parse_spec(tree: Mapping, *, base_dir: str | Path = ".", config: Config | None = None) -> SweepSpec:
    """Validate a specification tree (as read from TOML).

    Parameters
    ----------
    tree : mapping
    base_dir : path
        Folder against which relative ``config`` and ``output.path`` are resolved.
    config : Config, optional
        Use this base configuration instead of loading ``tree["config"]``.

    Returns
    -------
    SweepSpec
    """
    if not isinstance(tree, Mapping):
        raise ConfigError("<spec>", tree, "a table")
    base = Path(base_dir)
    check_keys(tree, "", {"config", "overrides", "parameters", "sampling", "metrics", "output",
                           "pareto", "simulation"})
    cfg_path, overrides, config = _base_config(tree, base, config)
    method, n, seed = _sampling(tree)
    parameters = _parameters(tree, config, method)
    met = _table(tree, "metrics", required=True)
    check_keys(met, "metrics", {"names", "roads", "coherence", "n_freq", "band_low", "band_high",
                                "linearisation", "leg_law"})
    names, roads = _metric_names(met, config), _roads(met)
    if any(not is_modal(m) for m in names) and not roads:
        raise ConfigError("metrics.roads", met.get("roads", []), "at least one road for the road metrics")
    coherence = met.get("coherence")
    if coherence is not None and coherence not in _COHERENCES:
        raise ConfigError("metrics.coherence", coherence, f"one of {list(_COHERENCES)}")
    n_freq = int_value(met, "metrics", "n_freq", 1000, 16)
    lo, hi = _band(met, config, names)
    linearisation = met.get("linearisation", "linear")
    if linearisation not in LINEARISATIONS:
        raise ConfigError("metrics.linearisation", linearisation, f"one of {list(LINEARISATIONS)}")
    if linearisation == "statistical":
        _check_statistical(config, names, parameters)
    leg_law = _leg_law(met, linearisation)
    simulation = _simulation(tree, config, linearisation, names, roads, coherence)
    out = _table(tree, "output")
    check_keys(out, "output", {"path", "chunk_size"})
    path = out.get("path", "sweep.csv")
    if not isinstance(path, str) or not path:
        raise ConfigError("output.path", path, "a file path")
    chunk = int_value(out, "output", "chunk_size", 500, 1)
    chosen = _pareto(tree, _all_columns(names, roads, config, linearisation), roads)
    return SweepSpec(parameters, method, n, seed, tuple(names), roads, coherence, n_freq,
                     (float(lo), float(hi)), base / path, chunk, chosen["comfort"], chosen["power"],
                     chosen["roll"], chosen["bounce"], cfg_path, tuple(overrides), config,
                     MappingProxyType(json.loads(json.dumps(dict(tree), default=str))), linearisation, simulation,
                     leg_law)


def _base_config(tree: Mapping, base: Path, config: Config | None) -> tuple[str | None, list, Config]:
    """``config`` (a file beside the spec, or a preset by name) and its ``overrides``, loaded."""
    cfg_path = tree.get("config")
    if cfg_path is not None and (not isinstance(cfg_path, str) or not cfg_path):
        raise ConfigError("config", cfg_path, "a path to a configuration TOML file or a preset name")
    overrides = tree.get("overrides", [])
    if not isinstance(overrides, list) or not all(isinstance(o, str) for o in overrides):
        raise ConfigError("overrides", overrides, "a list of 'key=value' strings")
    from hiirs.config import PRESETS

    # a built-in preset by name, unless a file of that name sits beside the spec
    resolved_cfg = None if cfg_path is None else (
        cfg_path if cfg_path in PRESETS and not (base / cfg_path).exists() else str(base / cfg_path))
    if config is None:
        with renamed("--config", "config", cfg_path):
            config = load_config(resolved_cfg, overrides)
    return cfg_path, overrides, config


def _sampling(tree: Mapping) -> tuple[str, int | None, int]:
    """``[sampling]``: the method, the number of samples (per key for a grid) and the seed."""
    sampling = _table(tree, "sampling")
    check_keys(sampling, "sampling", {"method", "n", "seed"})
    method = sampling.get("method", "grid")
    if method not in SAMPLING_METHODS:
        raise ConfigError("sampling.method", method, f"one of {list(SAMPLING_METHODS)}")
    n = int_value(sampling, "sampling", "n", None if method != "grid" else 5, 1)
    seed = int_value(sampling, "sampling", "seed", 0, 0)
    return method, n, seed


def _parameters(tree: Mapping, config: Config, method: str) -> tuple[SweptParameter, ...]:
    """``[[parameters]]``: the swept keys, each once."""
    params = tree.get("parameters")
    if not isinstance(params, list) or not params:
        raise ConfigError("parameters", params, "at least one [[parameters]] table")
    fields = sweepable_fields(config)
    parameters = tuple(parse_parameter(k, t, fields, method) for k, t in enumerate(params))
    seen: set[str] = set()
    for k, p in enumerate(parameters):
        if p.key in seen:
            raise ConfigError(f"parameters.{k}.key", p.key, "a key not swept twice")
        seen.add(p.key)
    return parameters


def _metric_names(met: Mapping, config: Config) -> list:
    names = met.get("names")
    if not isinstance(names, list) or not names:
        raise ConfigError("metrics.names", names, "a non-empty list of metric names")
    for j, m in enumerate(names):
        check_metric(config, m, f"metrics.names.{j}")
    if len(set(names)) != len(names):
        raise ConfigError("metrics.names", names, "names without repetition")
    return names


def _roads(met: Mapping) -> tuple:
    roads_raw = met.get("roads", [])
    if not isinstance(roads_raw, list):
        raise ConfigError("metrics.roads", roads_raw, "a list of {class = 'B', speed_kmh = 72}")
    roads = tuple(_road(k, r) for k, r in enumerate(roads_raw))
    if len({r.label for r in roads}) != len(roads):
        raise ConfigError("metrics.roads", roads_raw, "distinct (class, speed) pairs")
    return roads


def _band(met: Mapping, config: Config, names) -> tuple[float, float]:
    """The metrics' frequency band (the analysis band unless given), covering the peak band if needed."""
    lo, hi = config.analysis.band
    if "band_low" in met:
        lo = si_value("metrics.band_low", met["band_low"], "Hz", "positive")
    if "band_high" in met:
        hi = si_value("metrics.band_high", met["band_high"], "Hz", "positive")
    band_keys = tuple(f"metrics.{k}" if k in met else f"analysis.{k}" for k in ("band_low", "band_high"))
    check_band(lo, hi, band_keys, (met.get("band_low"), met.get("band_high")),
               changed=[k for k in band_keys if k.startswith("metrics.")])
    peak_lo, peak_hi = defaults.get("road.peak_band")
    if any(is_peak(m) for m in names) and not (lo <= peak_lo and hi >= peak_hi):
        raise ConfigError("metrics.band_low", lo, f"a band covering {peak_lo:g}-{peak_hi:g} Hz "
                          "for the peak metrics")
    return lo, hi


def _pareto(tree: Mapping, cols: tuple[str, ...], roads: tuple) -> dict:
    """``[pareto]``: the column of each axis, given or the first default among the columns."""
    par = _table(tree, "pareto")
    check_keys(par, "pareto", {"comfort", "power", "roll", "bounce"})
    first = roads[0].label if len(roads) > 1 else None

    def default(*cands: str) -> str | None:
        for c in cands:
            col = c if first is None else f"{c}@{first}"
            if col in cols:
                return col
        return None

    chosen = {}
    for name, cands in PARETO_DEFAULTS:
        if name in par:
            v = par[name]
            if v not in cols:
                raise ConfigError(f"pareto.{name}", v, f"one of the metric columns {list(cols)}")
            chosen[name] = v
        else:
            chosen[name] = default(*cands)
    return chosen


def _check_statistical(config: Config, names, parameters) -> None:
    """What ``metrics.linearisation = "statistical"`` needs: road metrics only, a charged circuit,
    no accumulator mean pressure swept (the charge is the accumulators' common one)."""
    from hiirs.elements import element_type
    from hiirs.statlin.fixedpoint import supported_charge

    for j, m in enumerate(names):
        if is_modal(m):
            raise ConfigError(f"metrics.names.{j}", m, "a road metric with metrics.linearisation = 'statistical' "
                              "(the modes are those of the linear model: sweep them with linearisation 'linear')")
    supported_charge(config)
    accumulators = {name for name, el in config.components if element_type(el).gas_storage}
    for k, p in enumerate(parameters):
        parts = p.key.split(".")
        if len(parts) == 3 and parts[0] == "components" and parts[1] in accumulators and parts[2] == "mean_pressure":
            raise ConfigError(f"parameters.{k}.key", p.key, "a key other than an accumulator's mean_pressure with "
                              "metrics.linearisation = 'statistical' (the circuit's charge is the accumulators' "
                              "common mean pressure, and the mean pressures under the road are results)")


def _leg_law(met: Mapping, linearisation: str) -> str:
    """``metrics.leg_law``: one of :data:`~hiirs.statlin.leg_laws.CIRCUIT_LEG_LAWS` (the laws whose statistics
    are all those of their equivalent circuit), and only with ``linearisation = "statistical"``."""
    if "leg_law" not in met:
        return "relay"
    law = met["leg_law"]
    if linearisation != "statistical":
        raise ConfigError("metrics.leg_law", law, "no leg law with metrics.linearisation = "
                          f"{linearisation!r} (it names the statistical fixed points' rectifier legs)")
    if law not in CIRCUIT_LEG_LAWS:
        raise ConfigError("metrics.leg_law", law, f"one of {list(CIRCUIT_LEG_LAWS)}")
    return law


def _extra_columns(config: Config, linearisation: str) -> tuple[str, ...]:
    if linearisation != "statistical":
        return ()
    from hiirs.sweep.statistical import statistical_columns

    return statistical_columns(config)


def _simulation(tree: Mapping, config: Config, linearisation: str, names, roads, coherence):
    """The ``[simulation]`` table: required by, and only with, ``metrics.linearisation = "simulation"``."""
    if linearisation != "simulation":
        if "simulation" in tree:
            raise ConfigError("simulation", tree["simulation"], "no [simulation] table unless "
                              "metrics.linearisation = 'simulation'")
        return None
    from hiirs.sweep.simulated import check_simulated, parse_simulation

    check_simulated(config, names, roads, coherence)
    return parse_simulation(tree.get("simulation", {}), config)


def _all_columns(names, roads, config: Config, linearisation: str) -> tuple[str, ...]:
    if linearisation == "simulation":
        from hiirs.sweep.simulated import simulated_columns

        return _columns((), roads, simulated_columns(config, names))
    return _columns(names, roads, _extra_columns(config, linearisation))


def _columns(names, roads, extra=()) -> tuple[str, ...]:
    cols = []
    for m in [*(m for m in names if not is_modal(m)), *extra]:
        cols += [m] if len(roads) == 1 else [f"{m}@{r.label}" for r in roads]
    modal = [m for m in names if is_modal(m)]
    cols += modal + ([MODAL_CERTIFIED] if modal else [])
    return tuple(cols)


def load_spec(path: str | Path, *, config_path: str | None = None,
              overrides: tuple[str, ...] = ()) -> SweepSpec:
    """Read and validate a specification file.

    Parameters
    ----------
    path : path
        The TOML specification.
    config_path : str, optional
        Replaces the specification's ``config`` (relative to the working directory).
    overrides : tuple of str
        Appended to the specification's ``overrides``.

    Returns
    -------
    SweepSpec
    """
    p = Path(path)
    tree = read_toml(p, "--spec")
    config = None
    if config_path is not None or overrides:
        base_cfg = config_path
        if base_cfg is None and isinstance(tree.get("config"), str):
            base_cfg = str(p.parent / tree["config"])
        extra = list(tree.get("overrides", [])) if isinstance(tree.get("overrides", []), list) else []
        config = load_config(base_cfg, [*extra, *overrides])
    return parse_spec(tree, base_dir=p.parent, config=config)
