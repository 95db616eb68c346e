"""Targets of a calibration: modal frequencies and damping ratios, harvested powers.

A target turns a configuration into a vector of relative residuals. Built-in targets are
the paper's Table 3 (four modes: frequency and damping ratio) and Table 7 (harvested power
at three speeds on a Class C road); a user's own JSON of measured modes or powers is read
by :func:`target_from_json`.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hiirs import defaults
from hiirs.config import Config, build_system
from hiirs.numerics.grid import FrequencyGrid
from hiirs.errors import ConfigError
from hiirs.system import frequency_response

__all__ = ["Target", "modes_target", "power_target", "target_from_json", "builtin_target",
           "system_modes"]

#: residual given to a mode that the model does not have
MISSING_MODE_RESIDUAL = 1.0


@dataclass(frozen=True)
class Target:
    """A named list of target values and the function computing the model's values.

    Attributes
    ----------
    name : str
    labels : tuple of str
        One per residual.
    values : tuple of float
        Target values.
    compute : callable
        ``compute(cfg) -> tuple of float or None`` (None for a missing quantity), same order.
    log : tuple of bool
        Per value: residual ``log(model/target)`` instead of ``(model − target)/target``.
    check : callable or None
        ``check(cfg)`` raises :class:`ConfigError` for a target the model of ``cfg``
        cannot have (an unknown mode label); called before a fit starts.
    modal : tuple of (str, str)
        For a target made of modal values only: ``(mode label, "frequency_hz" or
        "damping_ratio")`` per value, which a batched modal sweep can compute for many
        designs at once (:func:`hiirs.calibration.search.global_search`); empty otherwise.
    """

    name: str
    labels: tuple[str, ...]
    values: tuple[float, ...]
    compute: Callable[[Config], tuple]
    log: tuple[bool, ...]
    check: Callable[[Config], None] | None = None
    modal: tuple[tuple[str, str], ...] = ()

    def residuals(self, cfg: Config) -> np.ndarray:
        """Relative residuals, shape ``(len(values),)``.

        ``log(model / target)`` where :attr:`log` is set, ``(model − target) / |target|``
        otherwise; a missing or non-finite model value (or a non-positive one on a log
        residual) gives :data:`MISSING_MODE_RESIDUAL`.

        Parameters
        ----------
        cfg : Config
            Configuration evaluated with :attr:`compute`.

        Returns
        -------
        numpy.ndarray, shape (len(values),)
        """
        return self.residuals_of(self.compute(cfg))

    def residuals_of(self, model) -> np.ndarray:
        """Relative residuals of model values computed by :attr:`compute`.

        Parameters
        ----------
        model : sequence of float or None
            One per target value.

        Returns
        -------
        numpy.ndarray, shape (len(values),)
        """
        out = np.empty(len(self.values))
        for k, (m, t, lg) in enumerate(zip(model, self.values, self.log)):
            if m is None or not math.isfinite(m) or (lg and m <= 0):
                out[k] = MISSING_MODE_RESIDUAL
            elif lg:
                out[k] = math.log(m / t)
            else:
                out[k] = (m - t) / abs(t)
        return out


def system_modes(cfg: Config):
    """Labelled oscillatory modes of the HIIRS car of ``cfg`` (certified modal analysis).

    The complex region only (its count certified): the real axis, which the targets never
    read, is not searched; the modes are those of the full analysis, bit for bit.

    Parameters
    ----------
    cfg : Config
        Configuration of the car.

    Returns
    -------
    tuple of Mode
        :attr:`hiirs.modal.ModalAnalysis.modes` over the default modal region.
    """
    from hiirs.modal.solver import modal_analysis

    return modal_analysis(build_system(cfg), real_interval=None).modes


def modes_target(name: str, modes: dict[str, dict]) -> Target:
    """Target on modal frequencies (Hz) and damping ratios, keyed by mode label.

    Parameters
    ----------
    name : str
        Name of the target (also the prefix of error keys).
    modes : dict of str to dict
        ``{label: {"frequency_hz": f, "damping_ratio": zeta}}``; either entry may be
        omitted, but at least one value must be given overall. Values are positive
        numbers (Hz, dimensionless).

    Returns
    -------
    Target
        One linear (relative-difference) residual per given value, labelled
        ``"<label> <quantity>"``; a mode the model does not find is missing.

    Raises
    ------
    ConfigError
        For a non-positive or non-numeric value, or when no value is given.
    """
    labels, values = [], []
    for label, d in modes.items():
        if not isinstance(d, dict):
            raise ConfigError(f"{name}.{label}", d, "an object with frequency_hz and/or damping_ratio")
        for q in ("frequency_hz", "damping_ratio"):
            if q in d:
                v = d[q]
                if not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                    raise ConfigError(f"{name}.{label}.{q}", v, "a positive number")
                labels.append(f"{label} {q}")
                values.append(float(v))
    if not labels:
        raise ConfigError(name, modes, "at least one mode with frequency_hz or damping_ratio")

    def compute(cfg: Config) -> tuple:
        found = {m.label: m for m in system_modes(cfg)}
        out = []
        for lab in labels:
            label, q = lab.rsplit(" ", 1)
            m = found.get(label)
            out.append(None if m is None else float(getattr(m, q)))
        return tuple(out)

    def check(cfg: Config) -> None:
        known = sorted({m.label for m in system_modes(cfg)})
        for label in modes:
            if label not in known:
                raise ConfigError(f"{name}.{label}", label, f"a mode label of the model: {known}")

    modal = tuple(tuple(lab.rsplit(" ", 1)) for lab in labels)
    return Target(name, tuple(labels), tuple(values), compute, (False,) * len(labels), check, modal)


def power_target(name: str, cases: list[tuple[str, float, float]]) -> Target:
    """Target on total harvested power (W) for ``(road_class, speed_kmh, watts)`` cases.

    Parameters
    ----------
    name : str
        Name of the target (also the prefix of error keys).
    cases : list of tuple
        ``(road_class, speed_kmh, watts)``: ISO 8608 class, speed in km/h (> 0) and
        target mean harvested power in W (> 0).

    Returns
    -------
    Target
        One log residual per case; each evaluation computes the mean power over the
        configuration's band on a 1500-point grid.

    Raises
    ------
    ConfigError
        For a non-positive speed or power.
    """
    for k, (cls, v, w) in enumerate(cases):
        if not (v > 0 and w > 0):
            raise ConfigError(f"{name}.{k}", (cls, v, w), "positive speed and power")

    def compute(cfg: Config) -> tuple:
        from hiirs.energy import road_mean_power
        from hiirs.road.settings import coherence_model, road_spectrum
        from hiirs.road.speed import kmh_to_ms

        system = build_system(cfg)
        coh = coherence_model(cfg.road)
        grid = FrequencyGrid.from_band(cfg.analysis.band, defaults.get("calibration.power_points"))
        response = frequency_response(system, grid)   # the same for every class and speed
        return tuple(road_mean_power(system, road_spectrum(cfg.road, cls), coh, kmh_to_ms(v), grid,
                                     response=response).total_harvested for cls, v, _ in cases)

    labels = tuple(f"power Class {c} {v:g} km/h" for c, v, _ in cases)
    return Target(name, labels, tuple(w for _, _, w in cases), compute, (True,) * len(labels))


def builtin_target(name: str) -> Target:
    """``"table3"``, ``"table7"`` or both (``"table3,table7"``) from the paper's values.

    Parameters
    ----------
    name : str
        ``"table3"`` (modal frequencies and damping ratios), ``"table7"`` (harvested
        power on Class C) or a comma-separated list of them.

    Returns
    -------
    Target

    Raises
    ------
    ConfigError
        For any other name.
    """
    if "," in name:
        return combine([builtin_target(n.strip()) for n in name.split(",")], name)
    from hiirs import paperdata

    if name == "table3":
        return modes_target("table3", paperdata.TABLE3_MODES)
    if name == "table7":
        return power_target("table7", [(paperdata.TABLE7_ROAD_CLASS, v, w) for v, w in
                                       zip(paperdata.TABLE7_SPEEDS_KMH, paperdata.TABLE7_POWER_W)])
    raise ConfigError("--target", name, "table3, table7 or a JSON file")


def target_from_json(path: str | Path) -> Target:
    """A user's target file.

    The file holds ``{"modes": {"bounce": {"frequency_hz": 1.4, "damping_ratio": 0.3}, ...}}``
    and/or ``{"power": [{"road_class": "C", "speed_kmh": 72, "watts": 300}, ...]}``.

    Parameters
    ----------
    path : str or pathlib.Path
        UTF-8 JSON file.

    Returns
    -------
    Target
        The modes and/or power targets combined, named after the file.

    Raises
    ------
    ConfigError
        If the file cannot be read or parsed, or its content has another layout.
    """
    from hiirs.output.files import check_input_path

    check_input_path(path, "--target")  # a FIFO or a device would block or never end
    try:
        data = json.loads(Path(path).read_text("utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise ConfigError("--target", str(path), f"a readable JSON file ({exc})") from None
    if not isinstance(data, dict) or not set(data) <= {"modes", "power"} or not data:
        raise ConfigError("--target", str(path), "a JSON object with 'modes' and/or 'power'")
    parts = []
    if "modes" in data:
        if not isinstance(data["modes"], dict):
            raise ConfigError("modes", data["modes"], "an object keyed by mode label")
        for label, d in data["modes"].items():
            unknown = sorted(set(d) - {"frequency_hz", "damping_ratio"}) if isinstance(d, dict) else []
            if unknown:
                raise ConfigError(f"modes.{label}.{unknown[0]}", d[unknown[0]],
                                  "no such key; a mode has frequency_hz and/or damping_ratio")
        parts.append(modes_target("modes", data["modes"]))
    if "power" in data:
        cases = []
        for k, c in enumerate(data["power"] if isinstance(data["power"], list) else [None]):
            if not isinstance(c, dict) or set(c) != {"road_class", "speed_kmh", "watts"}:
                raise ConfigError(f"power.{k}", c, "an object with road_class, speed_kmh, watts")
            cases.append((str(c["road_class"]), float(c["speed_kmh"]), float(c["watts"])))
        parts.append(power_target("power", cases))
    return combine(parts, Path(path).name)


def combine(parts: list[Target], name: str) -> Target:
    """One target concatenating several (log residuals are kept per part)."""
    if len(parts) == 1:
        return parts[0]

    labels = tuple(l for p in parts for l in p.labels)
    values = tuple(v for p in parts for v in p.values)

    def compute(cfg: Config) -> tuple:
        return tuple(x for p in parts for x in p.compute(cfg))

    def check(cfg: Config) -> None:
        for p in parts:
            if p.check is not None:
                p.check(cfg)

    modal = tuple(x for p in parts for x in p.modal) if all(p.modal for p in parts) else ()
    return Target(name, labels, values, compute, tuple(g for p in parts for g in p.log), check, modal)
