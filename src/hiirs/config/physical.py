"""The physical model of a configuration: its system, chambers' oil, charge and laws."""

from __future__ import annotations

import numbers

from hiirs.config.loader import build_system
from hiirs.config.model import Config
from hiirs.config.plausible import check_physical
from hiirs.config.units import to_si
from hiirs.errors import ConfigError, expect_type, renamed
from hiirs.laws.line import LineModel
from hiirs.system.operating import charge_pressure_of
from hiirs.system.physical import PhysicalModel

__all__ = ["build_model", "model_from_options"]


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
    expect_type(cfg, Config, "cfg", "a Config (hiirs.load_config)")
    if not isinstance(linear, bool):
        raise ConfigError("linear", linear, "True or False")
    if charge_pressure is not None:
        expect_type(charge_pressure, numbers.Real, "charge_pressure", "an absolute pressure in Pa")
    if linear and charge_pressure is not None:
        raise ConfigError("charge_pressure", charge_pressure, "no charge pressure with the linear laws")
    system = build_system(cfg)
    charge = None
    if not linear:
        charge = charge_pressure_of(system) if charge_pressure is None else float(charge_pressure)
    return PhysicalModel(system, {name: spec.stroke for name, spec in cfg.cylinders}, cfg.fluid.bulk_modulus,
                         charge, line=LineModel() if line is None else line, name=cfg.name)


def model_from_options(cfg: Config, *, linear: bool = False, charge_pressure: str | float | None = None) -> PhysicalModel:
    """The model the commands simulate and export (``hiirs simulate``, ``hiirs export fmu``): the
    nonlinear laws charged to ``charge_pressure`` (default the configuration's), or the linear
    ones; errors name the command-line options (``--charge-pressure``, ``--linear``).

    Parameters
    ----------
    cfg : Config
    linear : bool
        The linearised laws (pressures are deviations, the start is rest).
    charge_pressure : str or float, optional
        Absolute charge pressure (``"1.77 MPa"``; a number in Pa).

    Returns
    -------
    PhysicalModel

    Raises
    ------
    ConfigError
        For a charge pressure with ``linear``, none where the configuration states none, or
        one at or below an accumulator's pre-charge.
    """
    base = build_model(cfg, linear=True)
    if linear:
        if charge_pressure is not None:
            raise ConfigError("--charge-pressure", charge_pressure, "no charge pressure with --linear")
        return base
    if charge_pressure is None:
        try:
            charge = charge_pressure_of(base.system)
        except ConfigError as exc:
            raise ConfigError("--charge-pressure", None, f"a charge pressure for the nonlinear laws (e.g. '1.77 MPa') "
                                                         f"or --linear; the configuration states none ({exc})") from None
    else:
        charge = check_physical("--charge-pressure", to_si("--charge-pressure", charge_pressure, "Pa"), "pressure",
                                charge_pressure)
    with renamed("charge_pressure", "--charge-pressure"):
        return base.with_charge(charge)
