"""Sweep specification files (TOML): parameters, sampling, metrics, roads and output.

A specification names the base configuration (``config``, default the built-in paper
preset, plus optional ``overrides``), the parameters to vary (``[[parameters]]``), how
to sample them (``[sampling]``), what to compute (``[metrics]``), where to write it
(``[output]``) and which columns span the Pareto fronts (``[pareto]``). Every unknown
key is rejected; every error is a :class:`~hiirs.errors.ConfigError` naming the key.
Quantities go through :func:`hiirs.config.units.to_si` with the unit of the swept
field, so ``"1 MPa"``, ``"10 cm^3/rev"`` or a bare SI number are all accepted.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from hiirs.config.loader import read_toml
from hiirs.config import Config, load_config
from hiirs.config.schema import COMPONENT_TYPES, FIELDS
from hiirs.config.units import to_si
from hiirs.elements import Accumulator, Compliance, MotorGenerator, Pipeline, Resistance
from hiirs.errors import ConfigError, HiirsError

__all__ = [
    "ROAD_METRICS", "MODAL_METRICS", "METRICS", "SAMPLING_METHODS",
    "Parameter", "RoadCase", "SweepSpec", "load_spec", "parse_spec", "sweepable_fields",
]

#: Metrics computed from the random road response, one value per design and road.
ROAD_METRICS: dict[str, str] = {
    "rms_bounce": "RMS body bounce acceleration over the band, m/s^2",
    "rms_roll": "RMS body roll acceleration over the band, rad/s^2",
    "rms_bounce_wk": "ISO 2631-1 Wk-weighted RMS bounce acceleration, m/s^2",
    "rms_roll_we": "ISO 2631-1 We-weighted RMS roll acceleration, rad/s^2",
    "bounce_peak_hz": "frequency of the bounce-acceleration PSD peak in 0.5-4 Hz, Hz",
    "roll_peak_hz": "frequency of the roll-acceleration PSD peak in 0.5-4 Hz, Hz",
    "travel_left": "RMS suspension deflection (compression) of the left cylinder, m",
    "travel_right": "RMS suspension deflection of the right cylinder, m",
    "stroke_usage_left": "3 sigma deflection over half the stroke, left cylinder",
    "stroke_usage_right": "3 sigma deflection over half the stroke, right cylinder",
    "tyre_load_left": "RMS dynamic tyre load, left wheel, N",
    "tyre_load_right": "RMS dynamic tyre load, right wheel, N",
    "power": "mean electrical power in the load resistances of every motor, W",
    "road_power": "mean power the road puts into the tyres, W",
    "efficiency": "power / road_power",
}
#: Metrics of the modes of the coupled system (independent of the road).
MODAL_METRICS: dict[str, str] = {
    "bounce_frequency_hz": "natural frequency of the bounce mode, Hz",
    "bounce_damping_ratio": "damping ratio of the bounce mode",
    "roll_frequency_hz": "natural frequency of the roll mode, Hz",
    "roll_damping_ratio": "damping ratio of the roll mode",
}
METRICS: dict[str, str] = {**ROAD_METRICS, **MODAL_METRICS}
SAMPLING_METHODS = ("grid", "lhs", "sobol")
_COHERENCES = ("isotropic", "coherent", "independent")
_ROAD_CLASSES = tuple("ABCDEFGH")

_CLASS_TYPES = {Pipeline: "pipeline", Resistance: "resistance", Accumulator: "accumulator",
                Compliance: "compliance", MotorGenerator: "motor"}


@dataclass(frozen=True)
class Parameter:
    """One swept parameter, values in SI units.

    Attributes
    ----------
    key : str
        Configuration key (``"components.ha.mean_pressure"``).
    unit : str
        SI unit of the field (pint syntax).
    low, high : float or None
        Range (for grid, lhs and sobol sampling); ``None`` with explicit ``values``.
    scale : str
        ``"linear"`` or ``"log"`` (spacing of the range).
    values : tuple of float
        Explicit values (empty with a range).
    points : int or None
        Grid points of a range (grid sampling only; default ``sampling.n``).
    """

    key: str
    unit: str
    low: float | None
    high: float | None
    scale: str
    values: tuple[float, ...]
    points: int | None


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
    parameters : tuple of Parameter
    method : str
        ``"grid"``, ``"lhs"`` or ``"sobol"``.
    n : int
        Number of samples (lhs, sobol) or default grid points per range (grid).
    seed : int
        Seed of the lhs / sobol generators (scipy.stats.qmc).
    metrics : tuple of str
        Names from :data:`METRICS`.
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
    source : dict
        The specification as read (for fingerprints).
    """

    parameters: tuple[Parameter, ...]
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
    source: dict = field(repr=False)

    @property
    def keys(self) -> tuple[str, ...]:
        """The swept configuration keys, in order."""
        return tuple(p.key for p in self.parameters)

    @property
    def road_metrics(self) -> tuple[str, ...]:
        return tuple(m for m in self.metrics if m in ROAD_METRICS)

    @property
    def modal_metrics(self) -> tuple[str, ...]:
        return tuple(m for m in self.metrics if m in MODAL_METRICS)

    def metric_columns(self) -> tuple[str, ...]:
        """Output columns of the metrics: road metrics once per road (suffixed
        ``@<class>_<speed>kmh`` when there are several roads), then modal metrics."""
        cols: list[str] = []
        for m in self.metrics:
            if m in MODAL_METRICS:
                continue
            if len(self.roads) == 1:
                cols.append(m)
            else:
                cols += [f"{m}@{r.label}" for r in self.roads]
        cols += list(self.modal_metrics)
        return tuple(cols)

    def fingerprint(self) -> str:
        """SHA-256 of everything that determines the rows (spec and configuration)."""
        payload = {k: v for k, v in self.source.items() if k != "output"}
        out = dict(self.source.get("output", {}))
        out.pop("path", None)
        payload["output"] = out
        text = json.dumps(payload, sort_keys=True, default=str) + "\n" + self.config.toml
        return hashlib.sha256(text.encode("utf-8")).hexdigest()


# ----------------------------------------------------------------------------- helpers


def _check_keys(table: Mapping, prefix: str, allowed) -> None:
    for k in table:
        if k not in allowed:
            raise ConfigError(f"{prefix}.{k}" if prefix else k, table[k],
                              f"no such key; allowed: {sorted(allowed)}")


def _table(tree: Mapping, name: str, required: bool = False) -> Mapping:
    if name not in tree:
        if required:
            raise ConfigError(name, None, "a table")
        return {}
    v = tree[name]
    if not isinstance(v, Mapping):
        raise ConfigError(name, v, "a table")
    return v


def _int(table: Mapping, prefix: str, name: str, default: int | None, minimum: int) -> int:
    key = f"{prefix}.{name}"
    if name not in table:
        if default is None:
            raise ConfigError(key, None, f"an integer >= {minimum}")
        return default
    v = table[name]
    if isinstance(v, bool) or not isinstance(v, int) or v < minimum:
        raise ConfigError(key, v, f"an integer >= {minimum}")
    return v


def sweepable_fields(config: Config) -> dict[str, tuple[str, str]]:
    """Every key a sweep may vary in ``config``, with its SI unit and bound.

    ``components.<name>.<field>`` for every numeric field of every component,
    ``cylinders.<side>.<field>`` (areas, stroke, leakage resistance),
    ``vehicle.sprung_mass``, ``vehicle.roll_inertia``, ``vehicle.<side>.<field>`` and
    ``fluid.<field>``.
    """
    out: dict[str, tuple[str, str]] = {}
    for name, element in config.components:
        ctype = _CLASS_TYPES.get(type(element))
        if ctype is None:
            continue
        for fld, (unit, bound) in COMPONENT_TYPES[ctype].items():
            if unit is not None:
                out[f"components.{name}.{fld}"] = (unit, bound)
    for side, _ in config.cylinders:
        for fld, ub in FIELDS["cylinder"].items():
            out[f"cylinders.{side}.{fld}"] = ub
    for fld, ub in FIELDS["vehicle"].items():
        out[f"vehicle.{fld}"] = ub
    for side in ("left", "right"):
        for fld, ub in FIELDS["wheel"].items():
            out[f"vehicle.{side}.{fld}"] = ub
    for fld, ub in FIELDS["fluid"].items():
        out[f"fluid.{fld}"] = ub
    return out


def _si(key: str, value, unit: str, bound: str) -> float:
    v = to_si(key, value, unit, per_revolution=unit.endswith("/revolution"))
    if bound == "positive" and not v > 0:
        raise ConfigError(key, value, f"a positive value in {unit}")
    if bound == "nonnegative" and not v >= 0:
        raise ConfigError(key, value, f"a non-negative value in {unit}")
    if bound == "fraction" and not 0 < v <= 1:
        raise ConfigError(key, value, "a value in (0, 1]")
    return v


def _parameter(k: int, table, fields: dict[str, tuple[str, str]], method: str) -> Parameter:
    prefix = f"parameters.{k}"
    if not isinstance(table, Mapping):
        raise ConfigError(prefix, table, "a table [[parameters]]")
    _check_keys(table, prefix, {"key", "low", "high", "scale", "values", "points"})
    key = table.get("key")
    if not isinstance(key, str) or key not in fields:
        raise ConfigError(f"{prefix}.key", key, "a sweepable configuration key, one of "
                          + ", ".join(sorted(fields)))
    unit, bound = fields[key]
    has_range = "low" in table or "high" in table
    if "values" in table:
        if has_range or "scale" in table or "points" in table:
            raise ConfigError(f"{prefix}.values", table["values"],
                              "either values or low/high (with scale, points), not both")
        vals = table["values"]
        if not isinstance(vals, list) or not vals:
            raise ConfigError(f"{prefix}.values", vals, "a non-empty list of values")
        values = tuple(_si(f"{prefix}.values.{j}", v, unit, bound) for j, v in enumerate(vals))
        return Parameter(key, unit, None, None, "linear", values, None)
    for end in ("low", "high"):
        if end not in table:
            raise ConfigError(f"{prefix}.{end}", None, f"a value in {unit} (or give values = [...])")
    low = _si(f"{prefix}.low", table["low"], unit, bound)
    high = _si(f"{prefix}.high", table["high"], unit, bound)
    if not high > low:
        raise ConfigError(f"{prefix}.high", table["high"], f"a value above low ({low!r} {unit})")
    scale = table.get("scale", "linear")
    if scale not in ("linear", "log"):
        raise ConfigError(f"{prefix}.scale", scale, "'linear' or 'log'")
    if scale == "log" and not low > 0:
        raise ConfigError(f"{prefix}.low", table["low"], "a positive value for scale = 'log'")
    points = None
    if "points" in table:
        if method != "grid":
            raise ConfigError(f"{prefix}.points", table["points"], "no points unless sampling.method = 'grid'")
        points = _int(table, prefix, "points", None, 1)
    return Parameter(key, unit, low, high, scale, (), points)


def _road(k: int, item) -> RoadCase:
    prefix = f"metrics.roads.{k}"
    if not isinstance(item, Mapping):
        raise ConfigError(prefix, item, "a table {class = 'B', speed_kmh = 72}")
    _check_keys(item, prefix, {"class", "speed_kmh"})
    cls = item.get("class")
    if cls not in _ROAD_CLASSES:
        raise ConfigError(f"{prefix}.class", cls, f"an ISO 8608 class, one of {list(_ROAD_CLASSES)}")
    v = item.get("speed_kmh")
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
        raise ConfigError(f"{prefix}.speed_kmh", v, "a positive speed in km/h")
    return RoadCase(cls, float(v))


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
    _check_keys(tree, "", {"config", "overrides", "parameters", "sampling", "metrics", "output",
                           "pareto"})
    cfg_path = tree.get("config")
    if cfg_path is not None and (not isinstance(cfg_path, str) or not cfg_path):
        raise ConfigError("config", cfg_path, "a path to a configuration TOML file")
    overrides = tree.get("overrides", [])
    if not isinstance(overrides, list) or not all(isinstance(o, str) for o in overrides):
        raise ConfigError("overrides", overrides, "a list of 'key=value' strings")
    resolved_cfg = None if cfg_path is None else str(base / cfg_path)
    if config is None:
        try:
            config = load_config(resolved_cfg, overrides)
        except ConfigError as exc:
            if exc.key == "--config":
                raise ConfigError("config", cfg_path, exc.expected) from None
            raise

    sampling = _table(tree, "sampling")
    _check_keys(sampling, "sampling", {"method", "n", "seed"})
    method = sampling.get("method", "grid")
    if method not in SAMPLING_METHODS:
        raise ConfigError("sampling.method", method, f"one of {list(SAMPLING_METHODS)}")
    n = _int(sampling, "sampling", "n", None if method != "grid" else 5, 1)
    seed = _int(sampling, "sampling", "seed", 0, 0)

    params = tree.get("parameters")
    if not isinstance(params, list) or not params:
        raise ConfigError("parameters", params, "at least one [[parameters]] table")
    fields = sweepable_fields(config)
    parameters = tuple(_parameter(k, t, fields, method) for k, t in enumerate(params))
    seen: set[str] = set()
    for k, p in enumerate(parameters):
        if p.key in seen:
            raise ConfigError(f"parameters.{k}.key", p.key, "a key not swept twice")
        seen.add(p.key)

    met = _table(tree, "metrics", required=True)
    _check_keys(met, "metrics", {"names", "roads", "coherence", "n_freq", "band_low", "band_high"})
    names = met.get("names")
    if not isinstance(names, list) or not names:
        raise ConfigError("metrics.names", names, "a non-empty list of metric names")
    for j, m in enumerate(names):
        if m not in METRICS:
            raise ConfigError(f"metrics.names.{j}", m, f"one of {list(METRICS)}")
    if len(set(names)) != len(names):
        raise ConfigError("metrics.names", names, "names without repetition")
    roads_raw = met.get("roads", [])
    if not isinstance(roads_raw, list):
        raise ConfigError("metrics.roads", roads_raw, "a list of {class = 'B', speed_kmh = 72}")
    roads = tuple(_road(k, r) for k, r in enumerate(roads_raw))
    if len({r.label for r in roads}) != len(roads):
        raise ConfigError("metrics.roads", roads_raw, "distinct (class, speed) pairs")
    if any(m in ROAD_METRICS for m in names) and not roads:
        raise ConfigError("metrics.roads", roads_raw, "at least one road for the road metrics")
    coherence = met.get("coherence")
    if coherence is not None and coherence not in _COHERENCES:
        raise ConfigError("metrics.coherence", coherence, f"one of {list(_COHERENCES)}")
    n_freq = _int(met, "metrics", "n_freq", 1000, 16)
    lo, hi = config.analysis.band
    if "band_low" in met:
        lo = _si("metrics.band_low", met["band_low"], "Hz", "positive")
    if "band_high" in met:
        hi = _si("metrics.band_high", met["band_high"], "Hz", "positive")
    if not hi > lo:
        raise ConfigError("metrics.band_high", hi, f"a frequency above the band's low end {lo} Hz")
    if any(m in ("bounce_peak_hz", "roll_peak_hz") for m in names) and not (lo <= 0.5 and hi >= 4.0):
        raise ConfigError("metrics.band_low", lo, "a band covering 0.5-4 Hz for the peak metrics")

    out = _table(tree, "output")
    _check_keys(out, "output", {"path", "chunk_size"})
    path = out.get("path", "sweep.csv")
    if not isinstance(path, str) or not path:
        raise ConfigError("output.path", path, "a file path")
    chunk = _int(out, "output", "chunk_size", 500, 1)

    cols = _columns(names, roads)
    par = _table(tree, "pareto")
    _check_keys(par, "pareto", {"comfort", "power", "roll", "bounce"})
    first = roads[0].label if len(roads) > 1 else None

    def default(*cands: str) -> str | None:
        for c in cands:
            col = c if first is None else f"{c}@{first}"
            if col in cols:
                return col
        return None

    chosen = {}
    for name, cands in (("comfort", ("rms_bounce_wk", "rms_bounce")), ("power", ("power",)),
                        ("roll", ("rms_roll_we", "rms_roll")), ("bounce", ("rms_bounce_wk", "rms_bounce"))):
        if name in par:
            v = par[name]
            if v not in cols:
                raise ConfigError(f"pareto.{name}", v, f"one of the metric columns {list(cols)}")
            chosen[name] = v
        else:
            chosen[name] = default(*cands)
    return SweepSpec(parameters, method, n, seed, tuple(names), roads, coherence, n_freq,
                     (float(lo), float(hi)), base / path, chunk, chosen["comfort"], chosen["power"],
                     chosen["roll"], chosen["bounce"], cfg_path, tuple(overrides), config,
                     json.loads(json.dumps(dict(tree), default=str)))


def _columns(names, roads) -> tuple[str, ...]:
    cols = []
    for m in names:
        if m in MODAL_METRICS:
            continue
        cols += [m] if len(roads) == 1 else [f"{m}@{r.label}" for r in roads]
    cols += [m for m in names if m in MODAL_METRICS]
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
    """
    p = Path(path)
    tree = read_toml(p, "--spec")
    config = None
    if config_path is not None or overrides:
        base_cfg = config_path
        if base_cfg is None and isinstance(tree.get("config"), str):
            base_cfg = str(p.parent / tree["config"])
        extra = list(tree.get("overrides", [])) if isinstance(tree.get("overrides", []), list) else []
        try:
            config = load_config(base_cfg, [*extra, *overrides])
        except HiirsError:
            raise
    return parse_spec(tree, base_dir=p.parent, config=config)
