"""The one registry of time-domain laws, keyed by the element's ``TYPE.name``.

Every element type of :data:`hiirs.elements.ELEMENT_TYPES` has an entry; the
simulator asks :func:`time_domain_law` and never switches on an element class.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from hiirs.elements import element_type
from hiirs.errors import ModelError
from hiirs.timedomain.base import Law
from hiirs.timedomain.line import LineModel, pipeline_law
from hiirs.timedomain.motor_law import motor_law
from hiirs.timedomain.storage import accumulator_law, compliance_law
from hiirs.timedomain.valves import check_valve_law, resistance_law

__all__ = ["LawOptions", "LAWS", "time_domain_law"]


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


#: element type name -> factory ``(element, options, name) -> Law``
LAWS: dict[str, Callable[[object, LawOptions, str], Law]] = {
    "pipeline": lambda el, o, n: pipeline_law(el, o.line),
    "resistance": lambda el, o, n: resistance_law(el, o.linear, o.pressure),
    "leakage": lambda el, o, n: resistance_law(el, o.linear, o.pressure),
    "check_valve": lambda el, o, n: check_valve_law(el, o.linear, o.pressure),
    "accumulator": lambda el, o, n: accumulator_law(el, o.linear, o.pressure, n),
    "compliance": lambda el, o, n: compliance_law(el, o.linear, o.pressure, n),
    "motor": lambda el, o, n: motor_law(el, o.linear, o.pressure),
}


def time_domain_law(element: object, options: LawOptions | None = None, name: str = "") -> Law:
    """The time-domain law of an element.

    Parameters
    ----------
    element : object
        A hiirs element.
    options : LawOptions, optional
        Linear or nonlinear, operating pressure, line model (default: linear).
    name : str
        The element's name in its network (for messages).

    Returns
    -------
    Law

    Raises
    ------
    ModelError
        For an element type without a law.
    """
    etype = element_type(element)
    try:
        factory = LAWS[etype.name]
    except KeyError:
        raise ModelError(f"element {name!r}: type {etype.name!r} has no time-domain law; "
                         f"known: {sorted(LAWS)}") from None
    return factory(element, options if options is not None else LawOptions(), name or etype.name)
