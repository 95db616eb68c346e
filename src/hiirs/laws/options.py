"""How the time-domain laws are built: linear or nonlinear, the charge pressure, the line model."""

from __future__ import annotations

from dataclasses import dataclass, field

from hiirs.laws.line import LineModel

__all__ = ["LawOptions"]


@dataclass(frozen=True)
class LawOptions:
    """How the laws are built.

    Parameters
    ----------
    linear : bool
        True: every law linearised at its element's operating point (the accumulators at
        their mean pressure, a check valve at its ``operating_pressure_drop``); pressures
        are then deviations. False: the nonlinear laws on absolute pressures.
    pressure : float or None
        Operating (charge) pressure of the nonlinear gas laws, Pa absolute (``None``:
        each accumulator's ``mean_pressure``).
    line : LineModel
        Settings of the line model.
    """

    linear: bool = True
    pressure: float | None = None
    line: LineModel = field(default_factory=LineModel)
