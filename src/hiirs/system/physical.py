"""The physical model: the coupled system with its chambers' oil, its charge and its laws.

A :class:`PhysicalModel` owns what every time-domain and statistical analysis needs
beyond the frequency model's :class:`~hiirs.system.coupled.CoupledSystem`:

* the chambers' oil at mid-stroke, ``V = A · stroke/2``, and its compliance ``V / β``
  (computed once, here and nowhere else);
* the charge pressure ``p₀`` of a charged circuit (``None``: the linearised laws, whose
  pressures are deviations);
* the time-domain laws' settings (:class:`~hiirs.laws.options.LawOptions`), the
  assembled first-order system (:func:`hiirs.system.assemble.assemble`) and the static
  operating point (:func:`hiirs.system.operating.operating_point`), each computed on
  first use and kept.

The model is immutable: :meth:`PhysicalModel.with_charge` and
:meth:`PhysicalModel.linearised` give new models (``dataclasses.replace``), whose
cached parts are computed afresh.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType

import numpy as np

from hiirs.elements import Compliance
from hiirs.errors import ModelError
from hiirs.laws.line import LineModel
from hiirs.laws.options import LawOptions
from hiirs.network.graph import Shunt
from hiirs.system.assemble import Assembly, assemble
from hiirs.system.coupled import CoupledSystem
from hiirs.system.operating import OperatingPoint, check_charge_pressure, operating_point, static_state
from hiirs.system.response import FrequencyResponse, frequency_response

__all__ = ["PhysicalModel", "chamber_volumes"]


def chamber_volumes(system: CoupledSystem, strokes: Mapping[str, float]) -> dict[str, float]:
    """Each chamber's oil volume at mid-stroke, ``A · stroke/2``.

    Parameters
    ----------
    system : CoupledSystem
        One design with chambers.
    strokes : mapping
        Cylinder name -> full stroke in m.

    Returns
    -------
    dict
        Port node -> volume in m³.

    Raises
    ------
    ModelError
        When a chamber's cylinder has no stroke.
    """
    out = {}
    for ch in system.chambers:
        if ch.cylinder not in strokes:
            raise ModelError(f"chamber {ch.node!r}: no stroke given for cylinder {ch.cylinder!r}")
        out[ch.node] = float(ch.area) * 0.5 * float(strokes[ch.cylinder])
    return out


@dataclass(frozen=True, eq=False)
class PhysicalModel:
    """A coupled system with its chambers' oil, its charge and its time-domain laws.

    Parameters
    ----------
    system : CoupledSystem
        One design with a hydraulic network.
    strokes : mapping
        Cylinder name -> full stroke in m (the chambers hold half of it).
    bulk_modulus : float
        Oil bulk modulus β in Pa.
    charge_pressure : float or None
        Charge pressure ``p₀`` in Pa absolute of the nonlinear laws, above every
        accumulator's pre-charge; ``None``: the linearised laws.
    line : LineModel
        Settings of the lines' time-domain model.
    name : str
        The configuration's name (for reports).

    Raises
    ------
    ModelError
        For a design batch, a system without network or a chamber without stroke.
    ConfigError
        For a charge pressure that is not finite and positive, or at or below an
        accumulator's pre-charge (key ``charge_pressure``).
    """

    system: CoupledSystem
    strokes: Mapping[str, float]
    bulk_modulus: float
    charge_pressure: float | None = None
    line: LineModel = field(default_factory=LineModel)
    name: str = ""

    def __post_init__(self) -> None:
        if self.system.network is None or self.system.design_shape:
            raise ModelError("a physical model needs one design with a hydraulic network")
        beta = float(self.bulk_modulus)
        if not (np.isfinite(beta) and beta > 0):
            raise ModelError(f"bulk modulus {self.bulk_modulus!r}, expected a positive number of Pa")
        object.__setattr__(self, "bulk_modulus", beta)
        object.__setattr__(self, "strokes", MappingProxyType({k: float(v) for k, v in self.strokes.items()}))
        volumes = chamber_volumes(self.system, self.strokes)
        object.__setattr__(self, "_volumes", MappingProxyType(volumes))
        object.__setattr__(self, "_capacitances", MappingProxyType({k: v / beta for k, v in volumes.items()}))
        if self.charge_pressure is not None:
            p0 = float(self.charge_pressure)
            check_charge_pressure(self.system, p0)
            object.__setattr__(self, "charge_pressure", p0)

    @property
    def linear(self) -> bool:
        """Whether the laws are the linearised ones (no charge pressure)."""
        return self.charge_pressure is None

    @property
    def chamber_volumes(self) -> Mapping[str, float]:
        """Port node -> the chamber's oil volume at mid-stroke ``A · stroke/2``, m³ (read-only)."""
        return self._volumes

    @property
    def capacitances(self) -> Mapping[str, float]:
        """Port node -> the chamber's oil compliance ``A · stroke/2 / β``, m³/Pa (read-only)."""
        return self._capacitances

    @property
    def law_options(self) -> LawOptions:
        """The time-domain laws' settings: linear, or nonlinear about the charge pressure."""
        return LawOptions(linear=self.linear, pressure=self.charge_pressure, line=self.line)

    def assembly(self) -> Assembly:
        """The assembled first-order system (built on first use, then kept).

        Returns
        -------
        Assembly
        """
        return self._assembly

    @cached_property
    def _assembly(self) -> Assembly:
        return assemble(self.system, self._capacitances, self.law_options)

    @cached_property
    def operating_point(self) -> OperatingPoint | None:
        """The static operating point of the charged circuit (``None`` for the linear laws).

        Computed on first use, then kept.
        """
        if self.linear:
            return None
        return operating_point(self.assembly(), self._volumes)

    @property
    def initial_state(self) -> np.ndarray:
        """The state a simulation starts from: the operating point's, or rest (linear laws)."""
        op = self.operating_point
        return self.assembly().z0 if op is None else op.state

    def static_state(self, road_offset) -> np.ndarray:
        """The static state over a road held at ``ξ₀`` (:func:`hiirs.system.operating.static_state`).

        The state a run over a road that starts at ``ξ(0) = ξ₀`` starts from without a
        start-up transient: wheels and body displaced by the road offsets, the chambers'
        pressures those the displacement builds, velocities and the motor at rest. An
        offset of zero gives :attr:`initial_state`.

        Parameters
        ----------
        road_offset : array_like
            ``(r,)`` elevation under each road input (``mechanics.road_names`` order), m.

        Returns
        -------
        numpy.ndarray
            ``(n_z,)`` read-only.
        """
        xi0 = np.asarray(road_offset, dtype=np.float64).reshape(-1)
        if xi0.size and np.all(xi0 == 0.0):
            return self.initial_state
        return static_state(self.assembly(), self.initial_state, xi0)[0]

    def with_charge(self, charge_pressure: float) -> PhysicalModel:
        """The same model with the nonlinear laws about another charge pressure.

        Parameters
        ----------
        charge_pressure : float
            Pa absolute.

        Returns
        -------
        PhysicalModel
        """
        return dataclasses.replace(self, charge_pressure=float(charge_pressure))

    def linearised(self) -> PhysicalModel:
        """The same model with the linearised laws.

        Returns
        -------
        PhysicalModel
        """
        return dataclasses.replace(self, charge_pressure=None)

    def chamber_shunts(self) -> tuple[Shunt, ...]:
        """The chambers' oil as compliance shunts ``chamber[<port>]`` (the simulator's, for the frequency model).

        Returns
        -------
        tuple of Shunt
        """
        return tuple(Shunt(f"chamber[{port}]", Compliance(v, self.bulk_modulus), port)
                     for port, v in self._volumes.items())

    def compliant_system(self) -> CoupledSystem:
        """The coupled system with the chambers' oil compliance added to its network.

        Returns
        -------
        CoupledSystem
        """
        net = self.system.network
        return CoupledSystem(self.system.mechanics, dataclasses.replace(net, shunts=net.shunts
                                                                        + self.chamber_shunts()),
                             self.system.chambers)

    def frequency_response(self, s: np.ndarray, *, chamber_compliance: bool = False) -> FrequencyResponse:
        """The frequency response (:func:`hiirs.system.response.frequency_response`).

        Parameters
        ----------
        s : array_like
            ``(nfreq,)`` complex frequencies, rad/s.
        chamber_compliance : bool
            Add the chambers' oil compliance (:meth:`compliant_system`); the
            configuration's frequency model has none (default).

        Returns
        -------
        FrequencyResponse
        """
        return frequency_response(self.compliant_system() if chamber_compliance else self.system, s)

    def __repr__(self) -> str:
        laws = "linear" if self.linear else f"nonlinear, charge {self.charge_pressure / 1e6:.4g} MPa"
        net = self.system.network
        label = f"{self.name!r}, " if self.name else ""
        return (f"PhysicalModel({label}{laws}, {len(self.system.chambers)} chambers, "
                f"{len(net.all_nodes)} nodes, {len(net.branches)} branches, {len(net.shunts)} shunts)")
