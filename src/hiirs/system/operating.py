"""The static operating point of a charged circuit: the initial state of a nonlinear run.

A physical circuit is filled with oil and charged to one **charge pressure** ``p₀``
(the "initial system pressure" of the authors' follow-up study). At rest, with the road
flat:

* every node of the network, every line-internal pressure and every chamber is at
  ``p₀`` (absolute);
* each accumulator, pre-charged with gas to ``p_p`` in ``V_p``, has been filled slowly
  (isothermally, the law of :mod:`hiirs.laws.storage`) to gas volume
  ``V_g = p_p V_p / p₀`` and oil volume ``V_p − V_g``. A charge pressure at or below a
  pre-charge leaves that accumulator without oil: rejected;
* each chamber holds ``A · stroke/2`` of oil (mid-stroke);
* the motor stands still;
* the vehicle is at its static equilibrium: the simulator's displacements are measured
  from it. The chambers' pressure preload (``−Wᵀ p₀``: the upper and lower areas
  differ, so a charged cylinder pushes) and gravity are carried by the suspension
  springs, whose preload (ride-height setting) is taken to balance them at ``y = 0``;
  :attr:`OperatingPoint.static_deflection` is the deflection ``K⁻¹ f`` those static
  loads cause from the unloaded springs, for information.

With cracking pressures and the valves' regularisation, the uniform state is not
exactly static: each closed valve passes ``ρ_ε(−p_c)/R ≈ p_reg²/(4 p_c R)``. The state is
therefore refined by Newton's method on ``ż(z) = 0`` (road at rest), with the
minimum-norm step in scaled states: the total oil volume is conserved (a neutral
direction of the Jacobian), and the minimum-norm step leaves it where the charge put it.
:attr:`OperatingPoint.correction` says how far the refinement moved the pressures.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from hiirs.elements import element_type
from hiirs.errors import ConfigError, ModelError
from hiirs.system.coupled import CoupledSystem
from hiirs.system.assemble import Assembly
from hiirs.laws.base import readonly

__all__ = ["AccumulatorCharge", "OperatingPoint", "operating_point", "static_state", "accumulator_charges",
           "charge_pressure_of", "check_charge_pressure", "GRAVITY"]

#: standard gravity, m/s²
GRAVITY = 9.80665
#: Newton iterations of the refinement at most
_MAX_NEWTON = 30
#: largest scaled rate |ż_i|/scale_i (1/s) accepted as static
_TOLERANCE = 1e-8


@dataclass(frozen=True)
class AccumulatorCharge:
    """One accumulator at the operating point.

    Parameters
    ----------
    name : str
        Shunt name.
    node : str
        Its node.
    precharge_pressure : float
        ``p_p`` in Pa.
    gas_volume : float
        ``V_g = p_p V_p / p₀`` in m³.
    oil_volume : float
        ``V_p − V_g`` in m³.
    """

    name: str
    node: str
    precharge_pressure: float
    gas_volume: float
    oil_volume: float


@dataclass(frozen=True, eq=False)
class OperatingPoint:
    """The static operating point of a circuit charged to ``charge_pressure``.

    Parameters
    ----------
    charge_pressure : float
        ``p₀`` in Pa absolute.
    state : numpy.ndarray
        ``(n_z,)`` the simulator's initial state (:func:`hiirs.simulation.simulate.simulate`,
        ``initial_state``), refined to ``ż = 0``.
    node_names : tuple of str
        Network nodes.
    node_pressure : numpy.ndarray
        ``(n_node,)`` Pa absolute, after the refinement.
    accumulators : tuple of AccumulatorCharge
    chamber_oil_volume : mapping
        Port node -> oil volume at mid-stroke, m³.
    dof_names : tuple of str
    preload_force : numpy.ndarray
        ``(n_dof,)`` generalised force of the chambers at ``p₀`` (``−Wᵀ p₀``), N or N·m.
    static_deflection : numpy.ndarray
        ``(n_dof,)`` ``K⁻¹ (preload − M g e)`` from the unloaded springs (``e`` the
        vertical DOFs: heave and wheels), m or rad.
    correction : float
        Largest change of a node pressure by the refinement, Pa.
    residual : float
        Largest ``|ż_i| / scale_i`` after the refinement, 1/s.
    iterations : int
        Newton iterations taken.
    """

    charge_pressure: float
    state: np.ndarray
    node_names: tuple[str, ...]
    node_pressure: np.ndarray
    accumulators: tuple[AccumulatorCharge, ...]
    chamber_oil_volume: Mapping[str, float]
    dof_names: tuple[str, ...]
    preload_force: np.ndarray
    static_deflection: np.ndarray
    correction: float
    residual: float
    iterations: int

    def to_dict(self) -> dict:
        """Plain-Python summary, SI units named in the keys.

        Returns
        -------
        dict
        """
        return {
            "charge_pressure_pa": self.charge_pressure,
            "node_pressure_pa": dict(zip(self.node_names, map(float, self.node_pressure))),
            "accumulators": [{"name": a.name, "node": a.node, "precharge_pressure_pa": a.precharge_pressure,
                              "gas_volume_m3": a.gas_volume, "oil_volume_m3": a.oil_volume}
                             for a in self.accumulators],
            "chamber_oil_volume_m3": dict(self.chamber_oil_volume),
            "preload_force": dict(zip(self.dof_names, map(float, self.preload_force))),
            "static_deflection": dict(zip(self.dof_names, map(float, self.static_deflection))),
            "refinement": {"correction_pa": self.correction, "residual_per_s": self.residual,
                           "iterations": self.iterations},
        }


def _precharged(system: CoupledSystem):
    """``(name, node, element)`` of every shunt whose type declares a pre-charge."""
    for sh in system.network.shunts:
        names = {f.name for f in element_type(sh.element).fields}
        if {"precharge_pressure", "precharge_volume"} <= names:
            yield sh.name, sh.node, sh.element


def charge_pressure_of(system: CoupledSystem) -> float:
    """The charge pressure a configuration states: its accumulators' common mean pressure.

    A charged circuit at rest has one pressure, so a configuration meant for a charged
    run gives every accumulator the same operating-point pressure (``mean_pressure``,
    as the ``physical_hiirs`` preset does).

    Parameters
    ----------
    system : CoupledSystem
        With a network.

    Returns
    -------
    float
        Pa.

    Raises
    ------
    ConfigError
        Without accumulators, or when their mean pressures differ (a charge pressure
        is then named explicitly, or the accumulators given one mean pressure).
    """
    found = [(name, el) for name, _, el in _precharged(system)
             if "mean_pressure" in {f.name for f in element_type(el).fields}]
    if not found:
        raise ConfigError("charge_pressure", None, "a charge pressure in Pa (the circuit has no accumulator "
                                                   "whose mean pressure could state it)")
    first, el0 = found[0]
    for name, el in found[1:]:
        if not np.isclose(float(el.mean_pressure), float(el0.mean_pressure), rtol=1e-12, atol=0.0):
            raise ConfigError(f"{name}.mean_pressure", float(el.mean_pressure),
                              f"the charge pressure {float(el0.mean_pressure):g} Pa of {first!r} (a charged circuit "
                              "at rest has one pressure: give every accumulator that mean_pressure, or a charge "
                              "pressure where the command takes one, as --charge-pressure of hiirs simulate)")
    return float(el0.mean_pressure)


def check_charge_pressure(system: CoupledSystem, p0: float) -> None:
    """Reject a charge pressure that is not finite and positive, or at or below a pre-charge.

    Parameters
    ----------
    system : CoupledSystem
        With a network.
    p0 : float
        Charge pressure, Pa.

    Raises
    ------
    ConfigError
        Naming the accumulator whose pre-charge is not exceeded.
    """
    if not (np.isfinite(p0) and p0 > 0):
        raise ConfigError("charge_pressure", p0, "a finite absolute pressure > 0 Pa")
    for name, _, el in _precharged(system):
        pp = float(el.precharge_pressure)
        if not p0 > pp:
            raise ConfigError("charge_pressure", p0, f"above the pre-charge {pp:g} Pa of accumulator {name!r} "
                                                     "(at or below it the accumulator holds no oil at the operating "
                                                     "point)")


def _require_finite(what: str, it: int, f: np.ndarray, jac: np.ndarray) -> None:
    """A Newton iterate whose ``ż`` or Jacobian is not finite ends in one line (LAPACK would
    otherwise print its own complaint about the NaN and fail to converge)."""
    if not (np.all(np.isfinite(f)) and np.all(np.isfinite(jac))):
        raise ModelError(f"{what}: ż or its Jacobian is not finite at Newton iteration {it}: a configuration value "
                         "beyond the range where the model's arithmetic holds")


def _refine(asm: Assembly, z: np.ndarray, n_road: int) -> tuple[np.ndarray, float, int]:
    """Newton on ``ż(z) = 0``: minimum-norm steps of the system scaled by the state scales."""
    u = np.zeros(2 * n_road)
    scale = np.where(asm.scale > 0, asm.scale, 1.0)
    z = z.copy()
    for it in range(_MAX_NEWTON):
        f = asm.derivative(z, u) / scale
        res = float(np.max(np.abs(f)))
        if res < _TOLERANCE:
            return z, res, it
        jac = asm.jacobian(z).toarray() * scale[None, :] / scale[:, None]
        _require_finite("operating point", it, f, jac)
        step, *_ = np.linalg.lstsq(jac, -f, rcond=1e-12)
        z += step * scale
    res = float(np.max(np.abs(asm.derivative(z, u) / scale)))
    if not res < 1e3 * _TOLERANCE:
        raise ModelError(f"operating point: Newton's method did not reach ż = 0 (residual {res:.3g} 1/s "
                         f"after {_MAX_NEWTON} iterations)")
    return z, res, _MAX_NEWTON


def accumulator_charges(system: CoupledSystem, charge_pressure: float) -> tuple[AccumulatorCharge, ...]:
    """Every pre-charged accumulator filled isothermally to the charge pressure.

    Parameters
    ----------
    system : CoupledSystem
        With a network.
    charge_pressure : float
        ``p₀`` in Pa absolute.

    Returns
    -------
    tuple of AccumulatorCharge
        Gas volume ``p_p V_p / p₀`` and oil volume ``V_p − V_g`` of each, in shunt order.
    """
    p0 = float(charge_pressure)
    out = []
    for name, node, el in _precharged(system):
        vg = float(el.precharge_pressure) * float(el.precharge_volume) / p0
        out.append(AccumulatorCharge(name, node, float(el.precharge_pressure), vg, float(el.precharge_volume) - vg))
    return tuple(out)


def operating_point(assembly: Assembly, chamber_volume: Mapping[str, float], *,
                    refine: bool = True) -> OperatingPoint:
    """The static operating point of the circuit charged to the assembly's reference pressure.

    Parameters
    ----------
    assembly : Assembly
        The nonlinear laws about the charge pressure ``p₀``
        (:meth:`hiirs.system.physical.PhysicalModel.assembly`).
    chamber_volume : mapping
        Port node -> the chamber's oil volume at mid-stroke, m³
        (:attr:`hiirs.system.physical.PhysicalModel.chamber_volumes`).
    refine : bool
        Refine the uniform state to ``ż = 0`` (see the module docstring).

    Returns
    -------
    OperatingPoint

    Raises
    ------
    ConfigError
        For a charge pressure that is not finite and positive, or at or below an
        accumulator's pre-charge (the message names the accumulator).
    ModelError
        For linear laws, or when the refinement does not converge.
    """
    if assembly.options.linear:
        raise ModelError("operating_point: the charged operating point is one of the nonlinear laws "
                         "(options.linear must be False)")
    system = assembly.system
    p0 = float(assembly.reference_pressure)
    check_charge_pressure(system, p0)
    mech, net = system.mechanics, system.network
    ps = assembly.pressure_slice
    z0 = np.array(assembly.z0)
    z, res, iters = (_refine(assembly, z0, len(mech.road_names)) if refine else (z0, float("nan"), 0))
    oil = {ch.node: float(chamber_volume[ch.node]) for ch in system.chambers}
    w = np.asarray(system.displacement_map)
    preload = -w.T @ np.full(w.shape[0], p0)
    vertical = np.zeros(mech.n_dof)
    for role in ("heave", "wheel"):
        vertical[list(mech.role_indices(role))] = 1.0
    static = np.linalg.solve(mech.stiffness, preload - GRAVITY * (mech.mass @ vertical))
    return OperatingPoint(p0, readonly(z), net.all_nodes, readonly(z[ps]), accumulator_charges(system, p0),
                          MappingProxyType(oil), mech.dof_names, readonly(preload), readonly(static),
                          float(np.max(np.abs(z[ps] - z0[ps]))), res, iters)


#: singular values of the scaled Jacobian below this fraction of the largest: its neutral directions
_NEUTRAL = 1e-12


def static_state(assembly: Assembly, start: np.ndarray, road_offset) -> tuple[np.ndarray, float, int]:
    """The static state over a road held at a constant elevation ``ξ₀`` under each wheel.

    Newton's method on ``ż(z, u) = 0`` with ``u = [ξ₀, 0]`` (the road still), from
    ``start`` (the operating point, or rest for the linear laws), in scaled states. The
    quantities the dynamics conserve (the oil of each closed circuit: the left null
    vectors ``c`` of the Jacobian, ``cᵀ ż = 0``) are held at their values of ``start``:
    each step solves ``J δ = −ż`` together with ``cᵀ δ = −Σ cᵀ δ_previous``. For the
    linear laws this is one exact step: the displacements shift by the static solution
    of ``K y = K_r ξ₀ − Wᵀ Δp`` with ``Δp`` the pressures that the chambers' net
    displacement builds in the conserved oil; the pressures stay where the chambers see
    no net displacement (the same offset under every wheel lifts the car bodily).

    Parameters
    ----------
    assembly : Assembly
    start : numpy.ndarray
        ``(n_z,)`` the static state over the level road.
    road_offset : array_like
        ``(r,)`` ξ₀ under each road input, m.

    Returns
    -------
    state : numpy.ndarray
        ``(n_z,)`` read-only.
    residual : float
        Largest ``|ż_i| / scale_i``, 1/s.
    iterations : int

    Raises
    ------
    ModelError
        For an offset of the wrong shape or not finite, or when Newton's method does not converge.
    """
    n_road = len(assembly.system.mechanics.road_names)
    xi0 = np.asarray(road_offset, dtype=np.float64).reshape(-1)
    if xi0.shape != (n_road,) or not np.all(np.isfinite(xi0)):
        raise ModelError(f"static state: road offset of shape {xi0.shape}, expected {n_road} finite elevations in m")
    u = np.concatenate([xi0, np.zeros(n_road)])
    scale = np.where(assembly.scale > 0, assembly.scale, 1.0)
    z = np.array(start, dtype=np.float64)
    drift = None                                  # Σ cᵀ δ of the steps taken, per conserved quantity
    for it in range(_MAX_NEWTON):
        f = assembly.derivative(z, u) / scale
        res = float(np.max(np.abs(f)))
        if res < _TOLERANCE:
            return readonly(z), res, it
        jac = assembly.jacobian(z).toarray() * scale[None, :] / scale[:, None]
        _require_finite("static state", it, f, jac)
        left, sv, _ = np.linalg.svd(jac)
        c = left[:, sv < _NEUTRAL * sv[0]].T      # (n_conserved, n_z) in scaled states
        drift = np.zeros(c.shape[0]) if drift is None or drift.size != c.shape[0] else drift
        step, *_ = np.linalg.lstsq(np.vstack([jac, c]), np.concatenate([-f, -drift]), rcond=1e-12)
        drift = drift + c @ step
        z += step * scale
    res = float(np.max(np.abs(assembly.derivative(z, u) / scale)))
    if not res < 1e3 * _TOLERANCE:
        raise ModelError(f"static state: Newton's method did not reach ż = 0 (residual {res:.3g} 1/s after "
                         f"{_MAX_NEWTON} iterations)")
    return readonly(z), res, _MAX_NEWTON
