"""The physical model of a configuration: its system, chambers' oil, charge and laws."""

from __future__ import annotations

from hiirs.config.loader import build_system
from hiirs.config.model import Config
from hiirs.errors import ConfigError
from hiirs.laws.line import LineModel
from hiirs.system.operating import charge_pressure_of
from hiirs.system.physical import PhysicalModel

__all__ = ["build_model"]


def build_model(cfg: Config, *, linear: bool = False, charge_pressure: float | None = None,
                line: LineModel | None = None) -> PhysicalModel:
    """The physical model of a configuration (:class:`~hiirs.system.physical.PhysicalModel`).

    Parameters
    ----------
    cfg : Config
        Vehicle, circuit, cylinders (strokes) and fluid (bulk modulus).
    linear : bool
        The linearised laws (no charge pressure); default the nonlinear ones.
    charge_pressure : float, optional
        Charge pressure of the nonlinear laws, Pa absolute (default: the accumulators'
        common mean pressure, :func:`hiirs.system.operating.charge_pressure_of`).
    line : LineModel, optional
        Settings of the lines' time-domain model (default ``LineModel()``).

    Returns
    -------
    PhysicalModel

    Raises
    ------
    ConfigError
        For a charge pressure with ``linear``; without one when the configuration states
        none (no accumulator, or their mean pressures differ); for a charge at or below
        an accumulator's pre-charge.
    """
    if not isinstance(linear, bool):
        raise ConfigError("linear", linear, "True or False")
    if linear and charge_pressure is not None:
        raise ConfigError("charge_pressure", charge_pressure, "no charge pressure with the linear laws")
    system = build_system(cfg)
    charge = None
    if not linear:
        charge = charge_pressure_of(system) if charge_pressure is None else float(charge_pressure)
    return PhysicalModel(system, {name: spec.stroke for name, spec in cfg.cylinders}, cfg.fluid.bulk_modulus,
                         charge, line=LineModel() if line is None else line, name=cfg.name)
