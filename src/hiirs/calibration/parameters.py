"""The unstated parameters of the paper, each with a plausible range.

A :class:`Parameter` may set several configuration keys at once (left and right
cylinders, both accumulators' polytropic index), so that a symmetric car stays symmetric.
The ranges are engineering judgement, stated with their reason; they bound the
calibration and define the sensitivity study.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hiirs.errors import ConfigError

__all__ = ["Parameter", "PARAMETERS", "parameter", "parameter_overrides"]


@dataclass(frozen=True)
class Parameter:
    """An adjustable quantity.

    Attributes
    ----------
    name : str
        Short name (``"ha_mean_pressure"``).
    keys : tuple of str
        Configuration keys set to the same SI value.
    unit : str
        SI unit of the value (pint syntax).
    low, high : float
        Plausible range (SI).
    scale : {"log", "linear"}
        How the calibration moves it.
    reason : str
        Why this range.
    """

    name: str
    keys: tuple[str, ...]
    unit: str
    low: float
    high: float
    scale: str
    reason: str

    def __post_init__(self) -> None:
        if not self.low < self.high:
            raise ConfigError(f"parameter.{self.name}.low", self.low, f"below high={self.high}")
        if self.scale not in ("log", "linear"):
            raise ConfigError(f"parameter.{self.name}.scale", self.scale, "'log' or 'linear'")
        if self.scale == "log" and self.low <= 0:
            raise ConfigError(f"parameter.{self.name}.low", self.low, "a positive value for a log scale")

    def to_unit(self, value: float) -> float:
        """Value → internal coordinate of the fit (log or linear).

        Parameters
        ----------
        value : float
            Parameter value in SI (``unit``); > 0 for a log scale.

        Returns
        -------
        float
            ``log(value)`` for a log scale, ``value`` otherwise.
        """
        return math.log(value) if self.scale == "log" else value

    def from_unit(self, x: float) -> float:
        """Internal coordinate → value (inverse of :meth:`to_unit`).

        Parameters
        ----------
        x : float
            Coordinate of the fit.

        Returns
        -------
        float
            ``exp(x)`` for a log scale, ``x`` otherwise (SI, ``unit``).
        """
        return math.exp(x) if self.scale == "log" else x


PARAMETERS: tuple[Parameter, ...] = (
    Parameter("ha_mean_pressure", ("components.ha.mean_pressure",), "Pa", 0.8e6, 6.0e6, "log",
              "from the 0.8 MPa pre-charge (Table 1) to a typical interconnected-suspension charge"),
    Parameter("la_mean_pressure", ("components.la.mean_pressure",), "Pa", 0.1e6, 3.0e6, "log",
              "from the 0.1 MPa pre-charge (Table 1) to a high system charge"),
    Parameter("line_length", ("components.line.length",), "m", 0.2, 3.0, "log",
              "Table 1's 1 m may be each segment or the whole line; a half-car layout spans 0.2-3 m per segment"),
    Parameter("volumetric_efficiency", ("components.motor.volumetric_efficiency",), "dimensionless", 0.8, 1.0,
              "linear", "small gear motors: 0.8-0.98; 1 is the ideal motor"),
    Parameter("total_efficiency", ("components.motor.total_efficiency",), "dimensionless", 0.6, 1.0, "linear",
              "small gear motors: 0.6-0.9; 1 is the ideal motor"),
    Parameter("leakage_resistance", ("cylinders.left.leakage_resistance",
                                     "cylinders.right.leakage_resistance"), "Pa*s/m**3", 1e9, 1e14, "log",
              "from a worn piston seal (1 L/s at 1 MPa) to practically none"),
    Parameter("polytropic_index", ("components.ha.polytropic_index", "components.la.polytropic_index"),
              "dimensionless", 1.0, 1.4, "linear", "isothermal (slow) to adiabatic (fast) gas compression"),
    Parameter("wall_modulus", ("components.line.wall_modulus",), "Pa", 1e9, 2.1e11, "log",
              "a reinforced hose (about 1 GPa effective) to a steel tube"),
    Parameter("tyre_damping", ("vehicle.left.tyre_damping", "vehicle.right.tyre_damping"), "N*s/m",
              0.0, 500.0, "linear", "radial tyres: 0-500 N·s/m"),
)


def parameter(name: str) -> Parameter:
    """A parameter of :data:`PARAMETERS` by name.

    Parameters
    ----------
    name : str
        :attr:`Parameter.name` (``"ha_mean_pressure"``, ``"line_length"``, …).

    Returns
    -------
    Parameter

    Raises
    ------
    ConfigError
        If no parameter has that name.
    """
    for p in PARAMETERS:
        if p.name == name:
            return p
    raise ConfigError("--params", name, f"one of {[p.name for p in PARAMETERS]}")


def parameter_overrides(params, values) -> list[str]:
    """``key=value`` assignments (SI numbers) that set each parameter to its value.

    Parameters
    ----------
    params : sequence of Parameter
        Parameters to set.
    values : sequence of float
        One SI value per parameter, same order.

    Returns
    -------
    list of str
        One ``"key=value"`` per configuration key of every parameter, in order, for
        :func:`hiirs.config.with_overrides`.

    Raises
    ------
    ConfigError
        When the two sequences differ in length.
    """
    params, values = tuple(params), tuple(values)
    if len(params) != len(values):
        raise ConfigError("parameters", values, f"one value per parameter ({len(params)})")
    out = []
    for p, v in zip(params, values):
        for k in p.keys:
            out.append(f"{k}={float(v)!r}")
    return out
