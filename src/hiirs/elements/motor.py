"""Hydraulic motor driving a generator with an electrical load (paper Eqs. 28–37)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from hiirs.elements import ball
from hiirs.numerics.arrays import stack2, as_s
from hiirs.elements.base import law_options, linear_equivalent
from hiirs.elements.declaration import ElementType, Field, SingularPoint, validate_fields
from hiirs.errors import ConfigError
from hiirs.laws.motor import motor_law

__all__ = ["MotorGenerator"]


@dataclass(frozen=True)
class MotorGenerator:
    """Hydraulic motor coupled to a DC generator feeding a resistive load.

    The motor turns at ``ω = 2π η_v Q_M / D`` (Eq. 28, ``D`` the displacement per
    revolution, ``η_v`` the volumetric efficiency), its output torque is ``η_T ΔP D / (2π)``,
    the shaft carries the inertia ``J`` and the generator torque ``k_t I`` with
    ``I = k_e ω / (R_e + R_in)`` (Eqs. 29, 32, 33). The total efficiency
    ``η = η_v η_hm`` (the paper's ``η_m = η_v η_p``) is stated, the hydro-mechanical
    ``η_hm = η / η_v`` derived; the torque efficiency ``η_T`` depends on
    ``efficiency_model``:

    * ``"paper"`` — Eq. 30 as printed, ``η_T = η`` (the volumetric loss counted in the
      speed and again in the torque: shaft power ``η_v² η_hm ΔP Q_M``; erratum 8 of
      ``docs/model.md``);
    * ``"physical"`` — ``η_T = η_hm`` (shaft power ``η ΔP Q_M``); needs ``η ≤ η_v``.

    Eliminating ω and I gives the series impedance (Eq. 36 with ``η_m → η_T``)

    ``Z_M(s) = 4π² η_v / (D² η_T) · (k_e k_t / (R_e + R_in) + J s)``

    and the transfer matrix depends on where the leakage flow ``(1 − η_v) Q_M`` goes:

    * ``leakage_path = "drain"`` — the paper's Eq. 37, ``[[1, -Z_M], [0, η_v]]``: only
      ``η_v Q_M`` leaves at the outlet; the rest leaves the circuit (an external drain at
      the reference pressure). Not reciprocal, and the circuit loses oil volume.
    * ``leakage_path = "outlet"`` — the leakage passes from the high- to the low-pressure
      side inside the motor (as the paper's text describes it), ``[[1, -Z_M], [0, 1]]``:
      the outlet flow equals the inlet flow; reciprocal and passive.

    Parameters
    ----------
    displacement : float
        Volume per revolution D in m³/rev.
    inertia : float
        Rotational inertia J of motor and generator in kg·m².
    torque_constant : float
        Generator torque constant k_t in N·m/A.
    speed_constant : float
        Generator EMF constant k_e in V·s/rad.
    load_resistance : float
        External load R_e in Ω.
    internal_resistance : float
        Winding and circuit resistance R_in in Ω.
    volumetric_efficiency : float
        η_v in (0, 1].
    total_efficiency : float
        η = η_v η_hm in (0, 1] (the paper's η_m = η_v η_p).
    leakage_path : {"drain", "outlet"}
        Where the leakage flow goes (see above).
    efficiency_model : {"paper", "physical"}
        Torque efficiency η (Eq. 30 as printed) or η_hm = η / η_v (see above).
    """

    TYPE: ClassVar[ElementType] = ElementType(
        "motor", "series",
        (Field("displacement", "m**3/revolution", "positive", "volume per revolution D", False),
         Field("inertia", "kg*m**2", "nonnegative", "rotational inertia J of motor and generator", False),
         Field("torque_constant", "N*m/A", "positive", "generator torque constant k_t", False),
         Field("speed_constant", "V*s/rad", "positive", "generator EMF constant k_e", False),
         Field("load_resistance", "ohm", "nonnegative_or_inf", "electrical load R_e (inf: open circuit)", False),
         Field("internal_resistance", "ohm", "nonnegative", "winding and circuit resistance R_in", False),
         Field("volumetric_efficiency", "dimensionless", "fraction", "η_v", False),
         Field("total_efficiency", "dimensionless", "fraction", "η = η_v η_hm (the paper's η_m = η_v η_p)", False),
         Field("leakage_path", None, "drain|outlet", "where the leakage (1 − η_v) Q_M goes", False),
         Field("efficiency_model", None, "paper|physical",
               "torque efficiency η (paper Eq. 30) or η_hm = η / η_v (physical)", False)),
        "motor_hydraulic", False, False, harvests=True, symbol="motor_generator")

    displacement: float
    inertia: float
    torque_constant: float
    speed_constant: float
    load_resistance: float
    internal_resistance: float
    volumetric_efficiency: float
    total_efficiency: float
    leakage_path: str
    efficiency_model: str

    def __post_init__(self) -> None:
        validate_fields(self)
        if np.any(np.asarray(self.load_resistance) + np.asarray(self.internal_resistance) <= 0):
            raise ConfigError("motor.load_resistance", self.load_resistance,
                              "R_e + R_in > 0")
        if self.efficiency_model == "physical" and np.any(
                np.asarray(self.total_efficiency) > np.asarray(self.volumetric_efficiency)):
            raise ConfigError("motor.total_efficiency", self.total_efficiency,
                              "at most volumetric_efficiency (hydro-mechanical efficiency "
                              "total / volumetric ≤ 1) with efficiency_model = 'physical'")

    def singular_points(self, s_min: float) -> tuple[SingularPoint, ...]:
        """The zero ``-k_t (I/ω) / J`` of the impedance (a pole of its admittance parameters).

        Parameters
        ----------
        s_min : float
            Most negative point of interest (< 0).

        Returns
        -------
        tuple of SingularPoint
            Empty without inertia, below ``s_min`` or for array parameters (a design axis).
        """
        if np.ndim(self.inertia) or np.ndim(self.speed_to_current) or np.ndim(self.torque_constant):
            return ()
        if not self.inertia > 0:
            return ()
        z0 = -self.torque_constant * self.speed_to_current / self.inertia
        return (SingularPoint(float(z0), "motor impedance zero", ""),) if s_min <= z0 < 0 else ()

    #: a linear law: its own statistical equivalent
    statistical_equivalent = linear_equivalent

    def time_domain_law(self, options: object = None, name: str = "") -> object:
        """Shaft speed as the state, ``J ω̇ = η_T Δp D/(2π) − k_t I`` (linear: the same law either way).

        The law object lives in :mod:`hiirs.laws.motor`; this method is where the element
        chooses it (the function ``hiirs.elements.time_domain_law`` asks it).

        Parameters
        ----------
        options : hiirs.laws.LawOptions, optional
            Linear (default) or nonlinear laws, charge pressure, line model.
        name : str
            The element's name in its network (for messages).

        Returns
        -------
        hiirs.laws.motor.MotorLaw
        """
        opts = law_options(options)
        return motor_law(self, opts.linear, opts.pressure)

    @property
    def flow_to_speed(self) -> float:
        """ω / Q_M = 2π η_v / D in rad/m³."""
        return 2.0 * math.pi * self.volumetric_efficiency / self.displacement

    @property
    def hydromechanical_efficiency(self) -> float:
        """η_hm = η / η_v (the paper's pressure utilisation efficiency η_p)."""
        return self.total_efficiency / self.volumetric_efficiency

    @property
    def torque_efficiency(self) -> float:
        """η_T: output torque over ``ΔP D / (2π)`` — η (``"paper"``) or η_hm (``"physical"``)."""
        if self.efficiency_model == "paper":
            return self.total_efficiency
        return self.hydromechanical_efficiency

    @property
    def speed_to_current(self) -> float:
        """I / ω = k_e / (R_e + R_in) in A·s/rad (zero for an open circuit)."""
        total = np.asarray(self.load_resistance + self.internal_resistance, dtype=np.float64)
        out = self.speed_constant / np.where(np.isinf(total), 1.0, total)
        out = np.where(np.isinf(total), 0.0, out)
        return float(out) if out.ndim == 0 else out

    def impedance(self, s: np.ndarray) -> np.ndarray:
        """Series impedance ``Z_M(s) = ΔP / Q_M`` (Eq. 36) in Pa·s/m³, shape ``s.shape``.

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape.
        """
        s = as_s(s)
        gain = 2.0 * math.pi / (self.displacement * self.torque_efficiency) * self.flow_to_speed
        return gain * (self.torque_constant * self.speed_to_current + self.inertia * s)

    def transfer(self, s: np.ndarray) -> np.ndarray:
        """Transfer matrix ``[[1, -Z_M], [0, η_v]]`` (Eq. 37, ``"drain"``) or ``[[1, -Z_M], [0, 1]]``.

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape.
        """
        z = self.impedance(s)
        one = np.ones(z.shape)
        out_flow = self.volumetric_efficiency if self.leakage_path == "drain" else 1.0
        return stack2(one, -z, 0.0 * one, out_flow * one)

    def ball_transfer(self, s):
        """The transfer matrix (Eq. 37) on a complex ball (rigorous enclosure).

        ``Z_M = 4π² η_v / (D² η_T) · (k_t k_e / (R_e + R_in) + J s)`` formed in ball
        arithmetic from the fields (an open circuit, ``R_e = inf``, drops the first term).

        Parameters
        ----------
        s : flint.acb
            A ball of Laplace variables in rad/s.

        Returns
        -------
        tuple of flint.acb
            ``(T11, T12, T21, T22)``, each containing the exact entry at every point of ``s``.
        """
        fl = ball.flint()
        ball.require_scalar("motor", self.displacement, self.inertia, self.torque_constant,
                            self.speed_constant, self.load_resistance, self.internal_resistance,
                            self.volumetric_efficiency, self.total_efficiency)
        eta_v = ball.exact(self.volumetric_efficiency)
        d = ball.exact(self.displacement)
        eta_t = ball.exact(self.total_efficiency)
        if self.efficiency_model == "physical":
            eta_t = eta_t / eta_v
        gain = 4 * fl.arb.pi() ** 2 * eta_v / (d ** 2 * eta_t)
        if math.isinf(float(self.load_resistance)):
            electric = fl.arb(0)
        else:
            electric = (ball.exact(self.torque_constant) * ball.exact(self.speed_constant)
                        / (ball.exact(self.load_resistance) + ball.exact(self.internal_resistance)))
        z = gain * (electric + ball.exact(self.inertia) * s)
        out_flow = eta_v if self.leakage_path == "drain" else fl.arb(1)
        return fl.acb(1), -z, fl.acb(0), fl.acb(out_flow)
