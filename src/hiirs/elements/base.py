"""Protocols shared by the hydraulic elements and small helpers."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from hiirs.laws.equivalent import LinearEquivalent
from hiirs.laws.options import LawOptions
from hiirs.numerics.arrays import as_s, stack2

__all__ = ["SeriesElement", "ShuntElement", "shunt_transfer", "resistance_transfer", "operating_point_transfer",
           "law_options", "linear_equivalent"]


@runtime_checkable
class SeriesElement(Protocol):
    """An element between an inlet and an outlet node."""

    def transfer(self, s: np.ndarray) -> np.ndarray:
        """Transfer matrix ``T`` with ``[P_out, Q_out] = T [P_in, Q_in]``, shape ``s.shape + (2, 2)``.

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape.
        """
        ...


@runtime_checkable
class ShuntElement(Protocol):
    """An element hanging at one node (to the zero-pressure reference)."""

    def admittance(self, s: np.ndarray) -> np.ndarray:
        """Flow drawn from the node per unit node pressure, shape ``s.shape``.

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape.
        """
        ...


def shunt_transfer(admittance: np.ndarray) -> np.ndarray:
    """Two-port transfer matrix of a shunt admittance inserted in a chain (paper Eq. 27).

    Parameters
    ----------
    admittance : numpy.ndarray
        Shunt admittance ``Y``, any shape.

    Returns
    -------
    numpy.ndarray
        ``[[1, 0], [-Y, 1]]`` of shape ``admittance.shape + (2, 2)``: the flow leaving the
        tee is the flow entering it less the flow into the shunt.
    """
    y = np.asarray(admittance, dtype=np.complex128)
    t = np.zeros(y.shape + (2, 2), dtype=np.complex128)
    t[..., 0, 0] = 1.0
    t[..., 1, 1] = 1.0
    t[..., 1, 0] = -y
    return t


def resistance_transfer(s: np.ndarray, resistance) -> np.ndarray:
    """Transfer matrix ``[[1, −R], [0, 1]]`` of a resistance of negligible volume.

    Parameters
    ----------
    s : array_like
        Complex frequencies in rad/s, any shape (the matrix does not depend on them).
    resistance : float or array_like
        ``R`` in Pa·s/m³ (an array broadcasts with ``s``: a design axis).

    Returns
    -------
    numpy.ndarray
        Shape ``s.shape + (2, 2)`` (broadcast with ``resistance``), complex128.
    """
    s = as_s(s)
    one = np.ones(s.shape)
    return stack2(one, -resistance * one, 0.0 * one, one)


def operating_point_transfer(element: object, s: np.ndarray) -> np.ndarray:
    """Transfer matrix ``[[1, −1/g], [0, 1]]`` of a flow law linearised at its operating point.

    ``g`` is ``element.conductance(element.operating_pressure_drop)``, the small-signal
    conductance at ``Δp̄``. Assign it as the method of such an element type
    (``transfer = operating_point_transfer``: the check valve, the orifices).

    Parameters
    ----------
    element : object
        An element with ``conductance(Δp)`` and ``operating_pressure_drop``.
    s : array_like
        Complex frequencies in rad/s, any shape.

    Returns
    -------
    numpy.ndarray
        Shape ``s.shape + (2, 2)``, complex128.
    """
    return resistance_transfer(s, 1.0 / element.conductance(element.operating_pressure_drop))


def law_options(options: object = None) -> object:
    """The time-domain law options, the default (linear laws) for ``None``.

    Parameters
    ----------
    options : hiirs.laws.LawOptions or None
        Options given to an element's ``law``.

    Returns
    -------
    hiirs.laws.LawOptions
    """
    return LawOptions() if options is None else options


def linear_equivalent(element: object) -> LinearEquivalent:
    """The ``statistical_equivalent`` of a linear element: itself.

    Assign it as the method of a linear element type
    (``statistical_equivalent = linear_equivalent``).

    Parameters
    ----------
    element : object
        The element.

    Returns
    -------
    hiirs.laws.equivalent.LinearEquivalent
    """
    return LinearEquivalent(element)
