"""The one list of element types, and what it answers: an element's declaration, its time-domain law
and its statistical equivalent.

:data:`ELEMENT_TYPES` is a plain dict, read at every use (the configuration schema, the
sweepable keys, :data:`LAWS`): adding a class to it is all that makes a new type known.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping

from hiirs.elements.accumulator import Accumulator, Compliance
from hiirs.elements.bypass import BypassOrifice
from hiirs.elements.check_valve import CheckValve
from hiirs.elements.declaration import ElementType
from hiirs.elements.hose import HoseCompliance
from hiirs.elements.motor import MotorGenerator
from hiirs.elements.pipeline import Pipeline
from hiirs.elements.relief_valve import ReliefValve
from hiirs.elements.resistance import Leakage, Resistance
from hiirs.errors import ArgumentError, ModelError
from hiirs.laws.base import Law
from hiirs.laws.options import LawOptions

__all__ = ["ELEMENT_TYPES", "LAWS", "element_type", "time_domain_law", "statistical_equivalent"]

#: configuration type name -> element class (the one list of element types)
ELEMENT_TYPES = {cls.TYPE.name: cls for cls in (Pipeline, Resistance, Leakage, Accumulator,
                                                 Compliance, MotorGenerator, CheckValve, BypassOrifice,
                                                 ReliefValve, HoseCompliance)}


def element_type(element: object) -> ElementType:
    """The declaration of an element's type.

    Parameters
    ----------
    element : object
        An element (any object whose class has a ``TYPE`` declaration).

    Returns
    -------
    ElementType

    Raises
    ------
    ArgumentError
        For an object that is not a declared element (a ``TypeError``).
    """
    etype = getattr(type(element), "TYPE", None)
    if not isinstance(etype, ElementType):
        raise ArgumentError(f"element: got {type(element).__name__} {element!r}, expected a hiirs element "
                            "(a class with a TYPE declaration)")
    return etype


class _Laws(Mapping):
    """Element type name -> its class's ``time_domain_law`` method, read from :data:`ELEMENT_TYPES` at each use."""

    def _methods(self) -> dict:
        return {name: cls.time_domain_law for name, cls in ELEMENT_TYPES.items()
                if callable(getattr(cls, "time_domain_law", None))}

    def __getitem__(self, name: str) -> Callable[[object, LawOptions, str], Law]:
        return self._methods()[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._methods())

    def __len__(self) -> int:
        return len(self._methods())

    def __repr__(self) -> str:
        return f"LAWS({sorted(self)})"


#: element type name -> the class's ``time_domain_law`` method (unbound:
#: ``LAWS[name](element, options, element_name)``); a live view of the classes, not a registry
LAWS: Mapping[str, Callable[[object, LawOptions, str], Law]] = _Laws()


def time_domain_law(element: object, options: LawOptions | None = None, name: str = "") -> Law:
    """The time-domain law of an element: its class's ``time_domain_law`` method.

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
    method = getattr(element, "time_domain_law", None)
    if not callable(method):
        raise ModelError(f"element {name!r}: type {etype.name!r} has no time-domain law (no method "
                         f"{type(element).__name__}.time_domain_law); types with one: {sorted(LAWS)}")
    return method(options if options is not None else LawOptions(), name or etype.name)


def statistical_equivalent(element: object):
    """The statistical equivalent of an element: its class's ``statistical_equivalent`` method.

    Parameters
    ----------
    element : object
        A hiirs element.

    Returns
    -------
    hiirs.laws.equivalent.LinearEquivalent, OneWayEquivalent or GasEquivalent
        What the statistical linearisation needs of it (:mod:`hiirs.laws.equivalent`).

    Raises
    ------
    ModelError
        For an element type without one.
    """
    etype = element_type(element)
    method = getattr(element, "statistical_equivalent", None)
    if not callable(method):
        raise ModelError(f"element type {etype.name!r} declares no statistical equivalent (no method "
                         f"{type(element).__name__}.statistical_equivalent)")
    return method()
