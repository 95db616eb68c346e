"""Time-domain law of the motor–generator: shaft speed as the state.

With ``ω`` the shaft speed, the motor swallows ``Q_M = D ω / (2π η_v)`` at its inlet
(Eq. 28) and delivers ``η_v Q_M`` (``leakage_path = "drain"``: the rest leaves the
circuit) or ``Q_M`` (``"outlet"``) at its outlet; the shaft obeys (Eqs. 30–33)

``J ω̇ = η_T Δp D/(2π) − k_t I``,   ``I = k_e ω / (R_e + R_in)``,

with ``η_T`` the element's torque efficiency (``efficiency_model``: the total efficiency
``η`` as the paper's Eq. 30, or the hydro-mechanical ``η / η_v``),

and the load receives the electrical power ``P_e = R_e I²``. Its energy: the shaft
stores ``½ J ω²``; of the hydraulic power it absorbs, ``R_e I²`` goes to the load
(``load_resistance``), ``R_in I²`` to the windings (``internal_resistance``) and the rest
is lost in the motor (``motor_losses``: the volumetric and hydro-mechanical efficiencies and a
torque constant unequal to the EMF constant) — the categories of :mod:`hiirs.energy`. Linearised (the law is
linear) this is ``Δp = Z_M(s) Q_M`` with Eq. 36's ``Z_M(s)``, and the outlet flow of
Eq. 37. Without inertia (``J = 0``) the speed follows the pressure drop at once and the
law is the conductance ``1/Z_M(0)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hiirs.errors import ModelError
from hiirs.laws.base import LinearLaw

__all__ = ["MotorLaw", "motor_law"]


@dataclass(frozen=True, eq=False)
class MotorLaw(LinearLaw):
    """The motor's linear law with what its electrical side needs.

    Parameters
    ----------
    a, b, c, d, capacitance, x0 : array_like
        As :class:`~hiirs.laws.base.LinearLaw` (state ``[ω]``, none when ``J = 0``).
    speed_per_pressure : float
        ``ω`` per Pa of pressure drop when ``J = 0`` (unused otherwise), rad/(s·Pa).
    current_per_speed : float
        ``I/ω = k_e/(R_e + R_in)`` in A·s/rad.
    load_resistance : float
        ``R_e`` in Ω.
    """

    speed_per_pressure: float = 0.0
    current_per_speed: float = 0.0
    load_resistance: float = 0.0

    def speed(self, p: np.ndarray, x: np.ndarray) -> np.ndarray:
        """Shaft speed ``ω`` in rad/s from terminal pressures and states (samples on axis 0).

        Parameters
        ----------
        p : numpy.ndarray
            ``(nt, 2)`` inlet and outlet pressures, Pa.
        x : numpy.ndarray
            ``(nt, n_states)`` states.

        Returns
        -------
        numpy.ndarray
            ``(nt,)``.
        """
        if self.n_states:
            return np.asarray(x)[:, 0]
        p = np.asarray(p)
        return self.speed_per_pressure * (p[:, 0] - p[:, 1])

    def electrical_power(self, speed: np.ndarray) -> np.ndarray:
        """``P_e = R_e (k_e ω / (R_e + R_in))²`` in W (0 for an open circuit).

        Parameters
        ----------
        speed : array_like
            ``ω`` in rad/s.

        Returns
        -------
        numpy.ndarray
        """
        if not math.isfinite(self.load_resistance):
            return np.zeros(np.shape(speed))
        return self.load_resistance * (self.current_per_speed * np.asarray(speed)) ** 2


def motor_law(element: object, linear: bool, pressure: float | None) -> MotorLaw:
    """The motor–generator law.

    Parameters
    ----------
    element : MotorGenerator
        Scalar fields.
    linear : bool
        Unused (the law is linear).
    pressure : float or None
        Unused.

    Returns
    -------
    MotorLaw
    """
    if any(np.ndim(getattr(element, f.name)) for f in type(element).TYPE.fields if f.unit is not None):
        raise ModelError("a time-domain law needs scalar element fields (no design axis)")
    to_speed = float(element.flow_to_speed)           # ω / Q_M
    out = float(element.volumetric_efficiency) if element.leakage_path == "drain" else 1.0
    ki = float(element.speed_to_current)
    torque = float(element.torque_efficiency) * float(element.displacement) / (2.0 * math.pi)
    j = float(element.inertia)
    r_load = float(element.load_resistance)
    extra = {"current_per_speed": ki, "load_resistance": r_load, "category": "motor_losses"}

    def parts(speed_row: np.ndarray) -> tuple:
        """The load and winding dissipations ``R I²``, ``I = ki · (speed_row · w)``."""
        form = ki ** 2 * np.outer(speed_row, speed_row)
        return (("internal_resistance", float(element.internal_resistance) * form),
                ("load_resistance", (r_load if math.isfinite(r_load) else 0.0) * form))

    if j > 0:
        c = np.array([[1.0 / to_speed], [-out / to_speed]])
        return MotorLaw([[-element.torque_constant * ki / j]], [[torque / j, -torque / j]], c,
                        np.zeros((2, 2)), np.zeros(2), [0.0], scale=[10.0], storage=[[j]],
                        storage_category="motor_shaft", parts=parts(np.array([1.0, 0.0, 0.0])), **extra)
    damping = float(element.torque_constant) * ki
    if not damping > 0:
        raise ModelError("motor without inertia and without electrical load: its speed is undetermined")
    w_per_dp = torque / damping
    g = w_per_dp / to_speed
    return MotorLaw(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((2, 0)),
                    [[g, -g], [-out * g, out * g]], np.zeros(2), np.zeros(0),
                    speed_per_pressure=w_per_dp, parts=parts(w_per_dp * np.array([1.0, -1.0])), **extra)
