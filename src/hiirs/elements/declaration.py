"""What an element type is, declared once: its fields, units, bounds and energy category.

Every element class carries one :class:`ElementType` as its ``TYPE`` class attribute.
The declaration drives, from this one place,

* validation and freezing of the element's fields (:func:`validate_fields`, called by
  every element's ``__post_init__``): numbers become floats, arrays (a design axis)
  become read-only copies, bounds are checked and the first offending entry is named;
* the configuration schema (``[components.<name>]`` tables, their units and bounds);
* the list of sweepable keys of a design study;
* the table of element types in the documentation;
* the energy category under which the element's dissipation is reported.

A field flagged ``operating_point`` (an accumulator's mean working pressure) describes
the state the linear model is taken about, not the hardware: the frequency-domain model
assumes it, a time-domain simulation computes it.

A type's singular points (where its matrix is not analytic in ``s``) are given by the
element's ``singular_points(s_min)`` method, next to its ``transfer`` / ``admittance``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.errors import ConfigError

__all__ = ["Field", "ElementType", "SingularPoint", "validate_fields", "frozen_value", "check_bound", "no_singular_points",
           "BOUNDS", "ENERGY_CATEGORIES"]

#: The bounds a numeric field may declare.
BOUNDS = ("positive", "nonnegative", "fraction", "positive_or_inf", "nonnegative_or_inf")
#: Energy categories of the power balance (see :mod:`hiirs.energy`).
ENERGY_CATEGORIES = ("pipelines", "valves", "leakage", "motor_hydraulic", "accumulator_valves",
                     "compliances")


@dataclass(frozen=True)
class Field:
    """One parameter of an element type.

    Parameters
    ----------
    name : str
        Attribute and configuration key.
    unit : str or None
        SI unit in pint syntax (``"Pa*s/m**3"``); ``None`` for a choice among strings.
    bound : str
        One of :data:`BOUNDS` for a number, or the allowed strings joined by ``|``.
    description : str
        One line for the documentation.
    operating_point : bool
        True for a field that states the operating point rather than the hardware.
    """

    name: str
    unit: str | None
    bound: str
    description: str
    operating_point: bool

    @property
    def choices(self) -> tuple[str, ...]:
        """The allowed strings of a choice field (empty for a number)."""
        return tuple(self.bound.split("|")) if self.unit is None else ()

    @property
    def config_bound(self) -> str:
        """The bound as the configuration checks it (infinity is not written in files)."""
        return self.bound.removesuffix("_or_inf") if self.unit is not None else self.bound


@dataclass(frozen=True)
class ElementType:
    """The declaration of an element type.

    Parameters
    ----------
    name : str
        Type name in configuration files (``"pipeline"``).
    kind : {"series", "shunt"}
        A series element joins two nodes (``transfer(s)``, a 2×2 matrix); a shunt hangs
        at one node (``admittance(s)``).
    fields : tuple of Field
        Its parameters, in constructor order (the fluid of a line is not one of them).
    energy_category : str
        One of :data:`ENERGY_CATEGORIES`.
    uses_fluid : bool
        Whether the constructor takes the circuit's :class:`~hiirs.elements.Fluid`.
    frequency_independent : bool
        Whether its matrix is the same at every ``s`` (evaluated once by the engine).
    one_way : bool
        A valve that conducts forward above its ``cracking_pressure`` and backward only
        through its ``reverse_conductance`` (the element has both and an
        ``operating_pressure_drop``): the time-domain summary counts its opening, the
        linear-validity check its reverse leakage.
    gas_storage : bool
        Stores oil against a gas charge (the element has ``precharge_pressure``,
        ``precharge_volume`` and an operating-point ``mean_pressure``): its node's
        pressure is traced beside the chambers', and its ``mean_pressure`` is the
        circuit's charge, not a design variable, under the statistical linearisation.
    harvests : bool
        Converts hydraulic power into electrical power at a load (the element has
        ``flow_to_speed``, ``speed_to_current`` and ``load_resistance``): its speed and
        electrical power are output columns, the electrical power of its mean flow is
        counted by the statistical linearisation.
    symbol : str
        Its ISO 1219-1 symbol in a circuit schematic: ``"line"``, ``"orifice"``,
        ``"leak"`` (a dashed orifice), ``"check"`` (ball and seat along the flow),
        ``"motor_generator"``, ``"gas_accumulator"``, ``"capacity"``, or ``"box"`` (a
        labelled box, for a type without a symbol of its own).
    """

    name: str
    kind: str
    fields: tuple[Field, ...]
    energy_category: str
    uses_fluid: bool
    frequency_independent: bool
    one_way: bool = False
    gas_storage: bool = False
    harvests: bool = False
    symbol: str = "box"

    def __post_init__(self) -> None:
        if self.kind not in ("series", "shunt"):
            raise ValueError(f"element type {self.name!r}: kind {self.kind!r}, expected 'series' or 'shunt'")
        if self.energy_category not in ENERGY_CATEGORIES:
            raise ValueError(f"element type {self.name!r}: energy category {self.energy_category!r}, "
                             f"expected one of {ENERGY_CATEGORIES}")
        for f in self.fields:
            if f.unit is not None and f.bound not in BOUNDS:
                raise ValueError(f"element type {self.name!r}, field {f.name!r}: bound {f.bound!r}")

    def field(self, name: str) -> Field:
        """The field of that name.

        Parameters
        ----------
        name : str
            Field name.

        Returns
        -------
        Field

        Raises
        ------
        ConfigError
            For a name the type does not declare.
        """
        for f in self.fields:
            if f.name == name:
                return f
        raise ConfigError(f"{self.name}.{name}", name, f"a field of {self.name}, one of "
                          f"{[f.name for f in self.fields]}")

    @property
    def field_names(self) -> tuple[str, ...]:
        """Names of every field, in constructor order."""
        return tuple(f.name for f in self.fields)


@dataclass(frozen=True)
class SingularPoint:
    """A point of the real ``s`` axis where a matrix is not analytic.

    An element declares its own (``source`` empty: it does not know its name in a
    network); :func:`hiirs.modal.singular_points` collects them over a network and names
    the elements that produce each point.

    Attributes
    ----------
    s : float
        Location in 1/s.
    kind : str
        ``"pipeline essential singularity"`` (``-nu j_{2,k}^2/r^2``),
        ``"pipeline impedance zero"`` (``-nu j_{0,k}^2/r^2``, a pole of the line's
        admittance parameters), ``"accumulator pole"`` (``-1/(RC)``) or
        ``"motor impedance zero"`` (``Z_M(s) = 0``, a pole of its admittance parameters).
    source : str
        Names of the network elements that produce it (comma separated; empty when an
        element reports its own).
    """

    s: float
    kind: str
    source: str

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation."""
        return {"s": float(self.s), "kind": self.kind, "source": self.source}


def no_singular_points(element: object, s_min: float) -> tuple[SingularPoint, ...]:
    """The ``singular_points`` of an element whose matrix is entire in ``s`` (none).

    Assign it as the method of such an element type (``singular_points = no_singular_points``).

    Parameters
    ----------
    element : object
        The element (unused).
    s_min : float
        Most negative point of interest (< 0).

    Returns
    -------
    tuple of SingularPoint
        Empty.
    """
    return ()


def frozen_value(value: object, key: str) -> float | np.ndarray:
    """A field value as a float, or as a read-only float64 copy of an array.

    Parameters
    ----------
    value : float or array_like
        What the caller gave.
    key : str
        ``type.field``, for the error message.

    Returns
    -------
    float or numpy.ndarray
        A Python float for a scalar; otherwise a new read-only array (the caller's array
        is never kept, so mutating it later cannot change the element).

    Raises
    ------
    ConfigError
        For booleans, complex numbers, strings and other non-real values.
    """
    if isinstance(value, (bool, np.bool_, str, bytes)) or np.iscomplexobj(value):
        raise ConfigError(key, value, "a real number")
    try:
        arr = np.array(value, dtype=np.float64, copy=True)
    except (TypeError, ValueError):
        raise ConfigError(key, value, "a real number") from None
    if arr.ndim == 0:
        return float(arr)
    arr.setflags(write=False)
    return arr


def check_bound(key: str, arr: np.ndarray, bound: str) -> None:
    """Raise :class:`ConfigError` naming ``key`` and the first entry of ``arr`` outside ``bound``.

    Parameters
    ----------
    key : str
        Dotted key for the message.
    arr : numpy.ndarray
        Value(s), real.
    bound : str
        One of :data:`BOUNDS`.
    """
    flat = np.asarray(arr, dtype=np.float64).ravel()
    allow_inf = bound.endswith("_or_inf")
    bad_nan = np.isnan(flat) | (np.isinf(flat) & (not allow_inf))
    if bad_nan.any():
        raise ConfigError(key, flat[bad_nan][0].item(), "a finite number")
    base = bound.removesuffix("_or_inf")
    if base == "positive":
        bad, what = flat <= 0, "a positive number"
    elif base == "nonnegative":
        bad, what = flat < 0, "a non-negative number"
    else:  # fraction
        bad, what = (flat <= 0) | (flat > 1), "a number in (0, 1]"
    if bad.any():
        raise ConfigError(key, flat[bad][0].item(), what)


def validate_fields(element: object) -> None:
    """Freeze and check every declared field of an element (call from ``__post_init__``).

    Parameters
    ----------
    element : object
        A frozen dataclass instance whose class has a ``TYPE`` :class:`ElementType`.

    Raises
    ------
    ConfigError
        Keyed ``<type>.<field>`` with the first offending value and the expected bound.
    """
    etype: ElementType = type(element).TYPE
    for f in etype.fields:
        key = f"{etype.name}.{f.name}"
        value = getattr(element, f.name)
        if f.unit is None:
            if value not in f.choices:
                raise ConfigError(key, value, " or ".join(repr(c) for c in f.choices))
            continue
        frozen = frozen_value(value, key)
        check_bound(key, np.asarray(frozen), f.bound)
        object.__setattr__(element, f.name, frozen)
