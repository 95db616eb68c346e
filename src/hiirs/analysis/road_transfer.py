"""Transfer functions of the road-response outputs, evaluated once per system.

The outputs are the catalogue's quantities (:mod:`hiirs.outputs`), named as there:

``heave_acc``
    Body heave (bounce) acceleration at the centre of gravity, m/s².
``roll_acc``
    Body roll acceleration, rad/s² (only when the model has a roll DOF).
``travel[<strut>]``
    Suspension travel at each cylinder's strut (compression positive), m.
``tyre_load[<strut>]``
    Dynamic tyre load behind each road input, N.
``pressure[<node>]``, ``flow[<branch>]``
    Optional network quantities (Pa; m³/s at the branch inlet).

Each transfer function is :func:`hiirs.outputs.transfer` of one frequency response;
the road may have any number ``r`` of inputs. The transfer functions do not depend on
speed or road class: :func:`road_transfer` evaluates them once on a frequency grid
(:class:`~hiirs.numerics.grid.FrequencyGrid`) and
:func:`hiirs.analysis.road_response.road_response` accepts the result in place of the
system, so a set of speeds and classes costs one FRF evaluation per system.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hiirs import outputs
from hiirs.errors import ConfigError, ModelError
from hiirs.numerics.arrays import check_finite_response
from hiirs.numerics.grid import FrequencyGrid, as_grid
from hiirs.system import CoupledSystem, frequency_response

__all__ = ["RoadTransfer", "road_transfer", "output_names", "output_transfers"]

def _readonly(a: ArrayLike, dtype=np.float64) -> NDArray:
    arr = np.array(a, dtype=dtype, copy=True)
    arr.setflags(write=False)
    return arr


def output_names(system: CoupledSystem, nodes: Sequence[str] = (),
                 branches: Sequence[str] = ()) -> tuple[str, ...]:
    """Catalogue names of the road-response outputs of a system.

    Parameters
    ----------
    system : CoupledSystem
    nodes, branches : sequence of str
        Network nodes (pressure) and branches (inlet flow) to include.

    Returns
    -------
    tuple of str
        ``heave_acc``, ``roll_acc`` and ``pitch_acc`` (if the model has them), ``travel[<strut>]`` per
        cylinder, ``tyre_load[<strut>]`` per road input, then the pressures and flows.
    """
    mech = system.mechanics
    names = ["heave_acc"] + [f"{r}_acc" for r in ("roll", "pitch") if mech.has_role(r)]
    names += [outputs.output_name("travel", c.name) for c in mech.cylinders]
    names += [outputs.output_name("tyre_load", r) for r in mech.road_names]
    names += [outputs.output_name("pressure", n) for n in nodes]
    names += [outputs.output_name("flow", b) for b in branches]
    return tuple(names)


def output_transfers(system: CoupledSystem, response, names: Sequence[str]) -> NDArray[np.complex128]:
    """Transfer functions of catalogue quantities stacked on an output axis.

    Parameters
    ----------
    system : CoupledSystem
        The system ``response`` belongs to.
    response : FrequencyResponse
        Its frequency response.
    names : sequence of str
        Catalogue quantity names (:func:`output_names`).

    Returns
    -------
    numpy.ndarray
        ``(nfreq,) + D + (n_out, n_road)``, complex.
    """
    cols = [outputs.transfer(response, system.mechanics, n) for n in names]
    return np.stack(cols, axis=-2)


@dataclass(frozen=True, eq=False)
class RoadTransfer:
    """Transfer functions of every road-response output, independent of speed.

    Attributes
    ----------
    f : ndarray, shape (nfreq,)
        Frequencies in Hz.
    names : tuple of str
        Output names (catalogue names, see the module docstring).
    units : tuple of str
        SI unit of each output (:func:`hiirs.outputs.unit_of`).
    h : ndarray, shape (nfreq, nout, n_road), complex
        Output per unit road elevation of each input.
    cylinders : tuple of str
        Struts with a ``travel[...]`` output (the cylinders).
    road_names : tuple of str
        The road inputs, in the order of the last axis of :attr:`h`.
    wheel_positions : tuple of (float, float)
        Where the wheel of each road input meets the road (``MechanicalModel.wheel_positions``).
    """

    f: NDArray[np.float64]
    names: tuple[str, ...]
    units: tuple[str, ...]
    h: NDArray[np.complex128]
    cylinders: tuple[str, ...]
    road_names: tuple[str, ...]
    wheel_positions: tuple[tuple[float, float], ...]

    @cached_property
    def grid(self) -> FrequencyGrid:
        """The frequency grid of :attr:`f` (built on first use)."""
        return FrequencyGrid.from_hz(self.f)

    def index(self, name: str) -> int:
        """Position of an output by name.

        Parameters
        ----------
        name : str
            Output name, one of :attr:`names` (``"heave_acc"``, ``"travel[left]"``, …).

        Returns
        -------
        int
            Index into the second axis of :attr:`h` (and into :attr:`names`, :attr:`units`).

        Raises
        ------
        ModelError
            If there is no output of that name.
        """
        try:
            return self.names.index(name)
        except ValueError:
            raise ModelError(f"unknown output {name!r}; known: {list(self.names)}") from None


def road_transfer(system: CoupledSystem, f: FrequencyGrid | ArrayLike, *, nodes: Sequence[str] = (),
                  branches: Sequence[str] = ()) -> RoadTransfer:
    """Evaluate the FRF once and assemble the transfer functions of every output.

    Parameters
    ----------
    system : CoupledSystem
        HIIRS (with network) or traditional car, one design; the body must have a heave
        DOF (roll is optional).
    f : FrequencyGrid or array_like, shape (nfreq,)
        The frequency grid (strictly increasing frequencies in Hz, > 0).
    nodes, branches : sequence of str
        Network nodes (pressure) and branches (inlet flow) to include.

    Returns
    -------
    RoadTransfer

    Raises
    ------
    ModelError
        When the response is not finite at a frequency of the grid.
    """
    grid = as_grid(f)
    if grid.f[0] <= 0.0:
        raise ConfigError("f", "grid", "strictly increasing, finite frequencies > 0 in Hz")
    f_arr = grid.f
    if (nodes or branches) and system.network is None:
        raise ModelError("pressures and flows need a system with a hydraulic network")
    if system.design_shape:
        raise ModelError("road_transfer: one design, not a batch (see hiirs.sweep)")
    names = output_names(system, tuple(nodes), tuple(branches))
    with np.errstate(all="ignore"):               # a response that overflows is refused below, in one line
        h = output_transfers(system, frequency_response(system, grid), names)
    check_finite_response(h, f_arr)
    return RoadTransfer(_readonly(f_arr), names, tuple(outputs.unit_of(n) for n in names),
                        _readonly(h, np.complex128), tuple(c.name for c in system.mechanics.cylinders),
                        system.mechanics.road_names, system.mechanics.wheel_positions)
