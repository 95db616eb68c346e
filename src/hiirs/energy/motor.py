"""Transfer functions from the road inputs to the motor-generator outputs (paper Eq. 56).

Every branch of the network whose element type declares the energy category
``"motor_hydraulic"`` (:class:`~hiirs.elements.MotorGenerator`) is a motor; its inlet flow ``Q_M`` is taken from the network solution (no
layout-specific chain product such as the paper's Eq. 57 is needed: the solver already
propagates the chamber flows through every element). From ``Q_M`` (Eq. 56):

* shaft speed ``ω = 2π η_v Q_M / D`` (rad/s),
* EMF ``U = k_e ω`` (V),
* current ``I = U / (R_e + R_in)`` (A),
* generator torque ``T_e = k_t I`` (N·m),
* pressure drop ``ΔP = P_inlet − P_outlet`` (Pa), equal to ``Z_M(s) Q_M`` (Eq. 36).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.elements import element_type
from hiirs.elements.motor import MotorGenerator
from hiirs.energy.band import readonly
from hiirs.errors import ModelError
from hiirs.numerics.grid import rad_to_hz
from hiirs.system.coupled import CoupledSystem
from hiirs.system.response import FrequencyResponse

__all__ = ["MotorResponse", "motor_branches", "motor_response"]


def motor_branches(system: CoupledSystem) -> tuple[tuple[str, MotorGenerator], ...]:
    """Names and elements of every motor-generator branch, in network order.

    A motor is a branch whose element type declares ``harvests``.

    Parameters
    ----------
    system : CoupledSystem

    Returns
    -------
    tuple of (str, MotorGenerator)
        Empty for a system without a network or without motors.
    """
    if system.network is None:
        return ()
    return tuple((b.name, b.element) for b in system.network.branches
                 if element_type(b.element).harvests)


@dataclass(frozen=True, eq=False)
class MotorResponse:
    """Transfer functions from the road inputs to every motor's outputs.

    All arrays are complex, read-only, of shape ``(nfreq, n_motor, n_road)`` (one column per
    road input, in the order of ``road_names``), per metre of road displacement.

    Attributes
    ----------
    s : numpy.ndarray
        Complex frequencies in rad/s, shape ``(nfreq,)``.
    names : tuple of str
        Branch names of the motors.
    motors : tuple of MotorGenerator
        The motor elements, in the order of ``names``.
    road_names : tuple of str
    flow : numpy.ndarray
        Inlet flow ``Q_M`` in m³/s per m.
    outlet_flow : numpy.ndarray
        Outlet flow (``η_v Q_M``) in m³/s per m.
    speed : numpy.ndarray
        Shaft speed ω in rad/s per m.
    emf : numpy.ndarray
        EMF ``k_e ω`` in V per m.
    current : numpy.ndarray
        Armature current I in A per m.
    torque : numpy.ndarray
        Generator torque ``k_t I`` in N·m per m.
    pressure_drop : numpy.ndarray
        ``P_inlet − P_outlet`` in Pa per m.
    inlet_pressure : numpy.ndarray
        Pressure at the motor inlet node in Pa per m.
    """

    s: np.ndarray
    names: tuple[str, ...]
    motors: tuple[MotorGenerator, ...]
    road_names: tuple[str, ...]
    flow: np.ndarray
    outlet_flow: np.ndarray
    speed: np.ndarray
    emf: np.ndarray
    current: np.ndarray
    torque: np.ndarray
    pressure_drop: np.ndarray
    inlet_pressure: np.ndarray

    @property
    def frequency_hz(self) -> np.ndarray:
        """``Im(s) / 2π`` in Hz, shape ``(nfreq,)``."""
        return rad_to_hz(self.s.imag)

    @property
    def load_resistance(self) -> np.ndarray:
        """External load ``R_e`` of every motor in Ω, shape ``(n_motor,)``."""
        return np.array([m.load_resistance for m in self.motors], dtype=float)

    @property
    def internal_resistance(self) -> np.ndarray:
        """Circuit resistance ``R_in`` of every motor in Ω, shape ``(n_motor,)``."""
        return np.array([m.internal_resistance for m in self.motors], dtype=float)

    def output(self, kind: str) -> np.ndarray:
        """One of the arrays by name (``"flow"``, ``"current"``, …), ``(nfreq, n_motor, n_road)``.

        Parameters
        ----------
        kind : str
            ``"flow"``, ``"outlet_flow"``, ``"speed"``, ``"emf"``, ``"current"``,
            ``"torque"``, ``"pressure_drop"`` or ``"inlet_pressure"``.

        Returns
        -------
        numpy.ndarray, shape (nfreq, n_motor, n_road)
            The read-only attribute of that name (units as in the class docstring).

        Raises
        ------
        ModelError
            For any other ``kind``.
        """
        if kind not in _KINDS:
            raise ModelError(f"kind: got {kind!r}, expected one of {list(_KINDS)}")
        return getattr(self, kind)


_KINDS = ("flow", "outlet_flow", "speed", "emf", "current", "torque", "pressure_drop",
          "inlet_pressure")


def motor_response(system: CoupledSystem, response: FrequencyResponse) -> MotorResponse:
    """Motor outputs per unit road displacement from a solved frequency response.

    Parameters
    ----------
    system : CoupledSystem
        The system ``response`` was computed for (its network identifies the motors by
        element type).
    response : FrequencyResponse
        From :func:`hiirs.system.frequency_response`, shape ``(nfreq, ·, n_road)``.

    Returns
    -------
    MotorResponse
        Arrays of shape ``(nfreq, n_motor, n_road)``.

    Raises
    ------
    ModelError
        If the system has no motor-generator or ``response`` does not belong to it.
    """
    motors = motor_branches(system)
    if not motors:
        raise ModelError("the system has no MotorGenerator branch")
    net = system.network
    assert net is not None
    if response.branch_names != tuple(b.name for b in net.branches):
        raise ModelError("response was not computed for this system's network")
    idx = [response.branch_names.index(name) for name, _ in motors]
    q_in = response.branch_inlet_flow[:, idx, :]
    q_out = response.branch_outlet_flow[:, idx, :]
    i_in = [response.node_names.index(net.all_nodes[net.node_index(net.branches[k].inlet)])
            for k in idx]
    i_out = [response.node_names.index(net.all_nodes[net.node_index(net.branches[k].outlet)])
             for k in idx]
    p_in = response.node_pressure[:, i_in, :]
    dp = p_in - response.node_pressure[:, i_out, :]
    elems = [m for _, m in motors]
    w_q = np.array([m.flow_to_speed for m in elems])[None, :, None]
    i_w = np.array([m.speed_to_current for m in elems])[None, :, None]
    k_e = np.array([m.speed_constant for m in elems])[None, :, None]
    k_t = np.array([m.torque_constant for m in elems])[None, :, None]
    speed = w_q * q_in
    current = i_w * speed
    return MotorResponse(
        s=readonly(response.s), names=tuple(n for n, _ in motors), motors=tuple(elems),
        road_names=response.road_names, flow=readonly(q_in), outlet_flow=readonly(q_out),
        speed=readonly(speed), emf=readonly(k_e * speed), current=readonly(current),
        torque=readonly(k_t * current), pressure_drop=readonly(dp),
        inlet_pressure=readonly(p_in))
