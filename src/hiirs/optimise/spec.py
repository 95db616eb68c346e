"""The specification of a comfort–energy search (``hiirs optimise --spec FILE``).

A sweep specification (docs/sweeps.md: ``[[parameters]]`` with ranges, ``[metrics]`` with
its roads, ``[simulation]``) with one more table, ``[optimise]``::

    [optimise]
    comfort = "heave_acc_rms_wk"      # minimised, on the objective road
    power = "harvested_power"         # maximised, on the objective road
    road = {class = "C", speed_kmh = 72}   # default: the first of metrics.roads
    constraints = [{metric = "travel[left]_rms", max = "25 mm"},
                   {metric = "tyre_load[left]_rms", max = "1.2 kN"}]   # on every road
    population = 24                   # NSGA-II population
    generations = 10
    seed = 1
    points = 20                       # front points verified by the simulation ensemble
    tolerance = 0.05                  # surrogate within this of the ensemble mean, else marked

The search takes the metrics at each design's statistical fixed point
(``metrics.linearisation`` must be ``"statistical"`` or absent); the verification runs
the same designs as a simulation campaign with the ``[simulation]`` table.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from hiirs.config import Config
from hiirs.errors import ConfigError
from hiirs.outputs import unit_of
from hiirs.output.files import check_input_path
from hiirs.output.guards import check_memory
from hiirs.sweep.keys import check_keys, int_value, si_value
from hiirs.sweep.metrics import check_metric, is_modal
from hiirs.sweep.spec import RoadCase, SweepSpec, parse_spec

__all__ = ["Constraint", "OptimiseSpec", "parse_optimise_spec", "load_optimise_spec", "column"]

_KEYS = {"comfort", "power", "road", "constraints", "population", "generations", "seed", "points", "tolerance"}


@dataclass(frozen=True)
class Constraint:
    """An upper bound on a road metric, on every road of the search.

    Attributes
    ----------
    metric : str
        Road metric name (:mod:`hiirs.sweep.metrics`).
    limit : float
        Largest allowed value, SI.
    unit : str
        The metric's SI unit (``"1"`` for ratios).
    """

    metric: str
    limit: float
    unit: str


@dataclass(frozen=True, eq=False)
class OptimiseSpec:
    """A validated search specification.

    Attributes
    ----------
    search : SweepSpec
        The designs' parameters, metrics and roads at their statistical fixed points.
    verify : SweepSpec
        The same as a simulation campaign (``[simulation]``).
    comfort, power : str
        Metrics minimised and maximised on ``road``.
    road : RoadCase
    constraints : tuple of Constraint
    population, generations, seed, points : int
    tolerance : float
    """

    search: SweepSpec
    verify: SweepSpec
    comfort: str
    power: str
    road: RoadCase
    constraints: tuple[Constraint, ...]
    population: int
    generations: int
    seed: int
    points: int
    tolerance: float

    @property
    def config(self) -> Config:
        """The base configuration."""
        return self.search.config


def column(spec: SweepSpec, metric: str, road: RoadCase) -> str:
    """The column of a metric on a road in a specification's results.

    Parameters
    ----------
    spec : SweepSpec
    metric : str
    road : RoadCase

    Returns
    -------
    str
        ``metric``, or ``<metric>@<road label>`` when ``spec`` has several roads.
    """
    return metric if len(spec.roads) == 1 else f"{metric}@{road.label}"


def _objective(opt: Mapping, name: str, default: str, config: Config, metrics) -> str:
    m = opt.get(name, default)
    check_metric(config, m, f"optimise.{name}")
    if is_modal(m):
        raise ConfigError(f"optimise.{name}", m, "a road metric")
    if m not in metrics:
        raise ConfigError(f"optimise.{name}", m, f"one of metrics.names {list(metrics)}")
    return m


def _road(opt: Mapping, roads: tuple[RoadCase, ...]) -> RoadCase:
    if "road" not in opt:
        return roads[0]
    r = opt["road"]
    if not isinstance(r, Mapping) or set(r) != {"class", "speed_kmh"}:
        raise ConfigError("optimise.road", r, "a table {class = ..., speed_kmh = ...}")
    for case in roads:
        if case.road_class == r["class"] and case.speed_kmh == r["speed_kmh"]:
            return case
    raise ConfigError("optimise.road", r, f"one of metrics.roads {[c.label for c in roads]}")


def _constraints(opt: Mapping, config: Config, metrics) -> tuple[Constraint, ...]:
    items = opt.get("constraints", [])
    if not isinstance(items, list):
        raise ConfigError("optimise.constraints", items, "a list of {metric = ..., max = ...}")
    out = []
    for j, c in enumerate(items):
        key = f"optimise.constraints.{j}"
        if not isinstance(c, Mapping) or set(c) != {"metric", "max"}:
            raise ConfigError(key, c, "a table {metric = ..., max = ...}")
        m = check_metric(config, c["metric"], f"{key}.metric")
        if is_modal(m) or m not in metrics:
            raise ConfigError(f"{key}.metric", m, f"a road metric of metrics.names {list(metrics)}")
        unit = unit_of(m)
        limit = si_value(f"{key}.max", c["max"], unit, "positive")
        if not math.isfinite(limit):
            raise ConfigError(f"{key}.max", c["max"], f"a finite number in {unit}")
        out.append(Constraint(m, limit, unit))
    return tuple(out)


def _number(opt: Mapping, name: str, default: float, low: float, high: float) -> float:
    v = opt.get(name, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not low < v < high:
        raise ConfigError(f"optimise.{name}", v, f"a number in ({low:g}, {high:g})")
    return float(v)


def parse_optimise_spec(tree: Mapping, *, base_dir: str | Path = ".", config: Config | None = None) -> OptimiseSpec:
    """Validate a search specification tree (as read from TOML).

    Parameters
    ----------
    tree : mapping
    base_dir : path
        Folder of the specification (a relative ``config`` is beside it).
    config : Config, optional
        Use this base configuration instead of ``tree["config"]``.

    Returns
    -------
    OptimiseSpec

    Raises
    ------
    ConfigError
        Naming the first bad key, its value and what was expected.
    """
    if not isinstance(tree, Mapping):
        raise ConfigError("<spec>", tree, "a table")
    opt = tree.get("optimise", {})
    if not isinstance(opt, Mapping):
        raise ConfigError("optimise", opt, "a table")
    check_keys(opt, "optimise", _KEYS)
    met = tree.get("metrics")
    if isinstance(met, Mapping) and met.get("linearisation", "statistical") != "statistical":
        raise ConfigError("metrics.linearisation", met["linearisation"],
                          "'statistical' (the search's surrogate; the verification simulates)")
    rest = {k: v for k, v in tree.items() if k not in ("optimise", "simulation", "pareto")}

    def as_campaign(linearisation: str, **more) -> dict:
        if not isinstance(met, Mapping):
            return {**rest, **more}
        # the leg law is the surrogate's: the verifying simulation has the device's own valves
        kept = {k: v for k, v in met.items() if linearisation == "statistical" or k != "leg_law"}
        return {**rest, "metrics": {**kept, "linearisation": linearisation}, **more}

    search = parse_spec(as_campaign("statistical"), base_dir=base_dir, config=config)
    verify = parse_spec(as_campaign("simulation", simulation=tree.get("simulation", {})), base_dir=base_dir,
                        config=search.config)
    metrics = search.metrics
    comfort = _objective(opt, "comfort", "heave_acc_rms_wk", search.config, metrics)
    power = _objective(opt, "power", "harvested_power", search.config, metrics)
    if comfort == power:
        raise ConfigError("optimise.power", power, "a metric other than optimise.comfort")
    population = int_value(opt, "optimise", "population", 24, 4)
    generations = int_value(opt, "optimise", "generations", 10, 1)
    designs = population * (generations + 1)     # every design the search evaluates is kept
    key, value = ("optimise.generations", generations) if generations + 1 > population else ("optimise.population",
                                                                                              population)
    check_memory(float(designs) * (96.0 + 16.0 * max(1, len(search.parameters))), f"the archive of {designs:.3g} "
                 "designs", key, value, "a smaller population or fewer generations")
    return OptimiseSpec(search, verify, comfort, power, _road(opt, search.roads),
                        _constraints(opt, search.config, metrics), population, generations,
                        int_value(opt, "optimise", "seed", 1, 0),
                        int_value(opt, "optimise", "points", 20, 1),
                        _number(opt, "tolerance", 0.05, 0.0, 1.0))


def load_optimise_spec(path: str | Path, *, config: Config | None = None,
                       changes: Mapping[str, Mapping] | None = None) -> OptimiseSpec:
    """Read and validate a search specification file.

    Parameters
    ----------
    path : path
        TOML file.
    config : Config, optional
        Base configuration replacing the file's ``config``.
    changes : mapping, optional
        Table -> entries set in it (``{"optimise": {"population": 40}}``), as command-line
        options do.

    Returns
    -------
    OptimiseSpec
    """
    p = check_input_path(path, "--spec")
    try:
        tree = tomllib.loads(p.read_text("utf-8"))
    except (UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise ConfigError("--spec", str(path), f"a TOML file ({exc})") from None
    for table, entries in (changes or {}).items():
        current = tree.get(table, {})
        if not isinstance(current, Mapping):
            raise ConfigError(table, current, "a table")
        tree[table] = {**current, **entries}
    return parse_optimise_spec(tree, base_dir=p.parent, config=config)
