"""Distributed dissipative pipeline (paper Eqs. 16–20).

The two-dimensional viscous compressible line model gives (Eq. 19, erratum 3)

``Z_C = (ρ a / A) · b(s)^(-1/2)``, ``Γ = (L s / a) · b(s)^(-1/2)``,
``b(s) = 1 − 2 J1(z) / (z J0(z))``, ``z = i r sqrt(s/ν)``.

With ``x = r sqrt(s/ν)`` and ``J_n(i x) = i^n I_n(x)`` the bracket is
``b = 1 − 2 I1(x)/(x I0(x)) = I2(x)/I0(x)``. All entries of the transfer matrix are then
written through the single-valued quantities

* ``q(s) = 1/b = I0(x)/I2(x)`` (even in ``x``: a function of ``x² = r² s/ν``),
* ``Γ² = (L s / a)² q``,
* ``cosh Γ`` and ``sinhc Γ = sinh Γ / Γ`` (even in Γ: functions of ``Γ²``),

as ``T = [[cosh Γ, −R_s], [−Y_p, cosh Γ]]`` with

* ``R_s = Z_C sinh Γ = (ρ L / A) · s q · sinhc Γ``,
* ``Y_p = sinh Γ / Z_C = (A L s / (ρ a²)) · sinhc Γ``,

so no branch of a square root is ever chosen and nothing diverges at ``s = 0``
(``s q → 8ν/r²``, the Hagen–Poiseuille resistance ``8 μ L / (π r⁴)``). The ratio
``I0/I2`` is formed from exponentially scaled Bessel functions (``scipy.special.ive``),
and from its power series for ``|x| < 4``, so no huge intermediate is formed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import ClassVar

import numpy as np

from hiirs.numerics.lazy import lazy_module
from hiirs.elements import ball
from hiirs.numerics.arrays import as_s, stack2
from hiirs.laws.base import readonly
from hiirs.elements.base import law_options, linear_equivalent
from hiirs.elements.declaration import ElementType, Field, SingularPoint, validate_fields
from hiirs.elements.fluid import Fluid
from hiirs.errors import ConfigError
from hiirs.laws.line import pipeline_law
from hiirs.laws.viscous import viscous_factor

special = lazy_module("scipy.special")

__all__ = ["Pipeline", "bessel_zero_points"]

@lru_cache(maxsize=32)
def _bessel_zeros(order: int, k: int) -> np.ndarray:
    """The first ``k`` positive zeros of ``J_order`` (``scipy.special.jn_zeros``), kept: every
    modal analysis asks each line for the same ones."""
    return readonly(special.jn_zeros(order, k))


def bessel_zero_points(order: int, nu: float, radius: float, s_min: float) -> np.ndarray:
    """Points ``s_k = -nu j_{order,k}^2 / r^2`` of a dissipative line on ``[s_min, 0)``.

    ``order = 2`` gives the accumulation points (essential singularities of the transfer
    matrix, where ``J2(z) = 0``), ``order = 0`` the zeros of the series impedance.

    Parameters
    ----------
    order : int
        Order of the Bessel function ``J_order``.
    nu : float
        Kinematic viscosity, m^2/s (> 0).
    radius : float
        Internal pipe radius, m (> 0).
    s_min : float
        Most negative ``s`` of interest, 1/s (< 0).

    Returns
    -------
    numpy.ndarray of float, shape (m,)
        All ``s_k >= s_min``, in decreasing order (closest to 0 first).

    Raises
    ------
    ConfigError
        For a non-positive or non-finite ``nu`` or ``radius``, or ``s_min >= 0``.
    """
    for name, v in (("nu", nu), ("radius", radius)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ConfigError(name, v, "a finite number > 0")
    if not (isinstance(s_min, (int, float)) and math.isfinite(s_min) and s_min < 0):
        raise ConfigError("s_min", s_min, "a finite number < 0")
    scale = nu / radius ** 2
    k = 4
    while True:
        pts = -scale * _bessel_zeros(order, k) ** 2
        if pts[-1] < s_min:
            return pts[pts >= s_min]
        k *= 2


def _cosh_sinhc(gamma2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``cosh Γ`` and ``sinh Γ / Γ`` from ``Γ²`` (both even in Γ)."""
    g = np.sqrt(gamma2)
    small = np.abs(g) < 1e-4
    g_safe = np.where(small, 1.0, g)
    sinhc = np.where(small, 1.0 + gamma2 / 6.0 + gamma2 ** 2 / 120.0, np.sinh(g_safe) / g_safe)
    return np.cosh(g), sinhc


@dataclass(frozen=True)
class Pipeline:
    """A straight circular line with viscous losses and wall compliance.

    Parameters
    ----------
    length : float
        Line length L in m.
    inner_diameter : float
        Inner diameter d = 2r in m.
    fluid : Fluid
        Oil properties.
    wall_thickness : float
        Wall thickness t_p in m.
    wall_modulus : float
        Young's modulus E of the wall in Pa; ``inf`` gives a rigid wall.
    """

    TYPE: ClassVar[ElementType] = ElementType(
        "pipeline", "series",
        (Field("length", "m", "positive", "line length L", False),
         Field("inner_diameter", "m", "positive", "inner diameter d = 2r", False),
         Field("wall_thickness", "m", "positive", "wall thickness t_p (Eq. 20)", False),
         Field("wall_modulus", "Pa", "positive_or_inf", "Young's modulus E of the wall (Eq. 20)", False)),
        "pipelines", True, False, symbol="line")

    length: float
    inner_diameter: float
    fluid: Fluid
    wall_thickness: float
    wall_modulus: float

    def __post_init__(self) -> None:
        validate_fields(self)
        if not isinstance(self.fluid, Fluid):
            raise ConfigError("pipeline.fluid", self.fluid, "a hiirs.elements.Fluid")

    def singular_points(self, s_min: float) -> tuple[SingularPoint, ...]:
        """Essential singularities (``J2`` zeros) and series-impedance zeros (``J0``) on ``[s_min, 0)``.

        Parameters
        ----------
        s_min : float
            Most negative point of interest (< 0).

        Returns
        -------
        tuple of SingularPoint
            Empty for a lossless line or for array parameters (a design axis).
        """
        nu = self.fluid.kinematic_viscosity
        if np.ndim(nu) or np.ndim(self.radius) or not nu > 0:
            return ()
        nu, r = float(nu), float(self.radius)
        return (tuple(SingularPoint(float(x), "pipeline essential singularity", "")
                      for x in bessel_zero_points(2, nu, r, s_min))
                + tuple(SingularPoint(float(x), "pipeline impedance zero", "")
                        for x in bessel_zero_points(0, nu, r, s_min)))

    #: a linear law: its own statistical equivalent
    statistical_equivalent = linear_equivalent

    def time_domain_law(self, options: object = None, name: str = "") -> object:
        """The π-section line with frequency-dependent friction (``options.line`` its settings).

        The law object lives in :mod:`hiirs.laws.line`; this method is where the element
        chooses it (the function ``hiirs.elements.time_domain_law`` asks it).

        Parameters
        ----------
        options : hiirs.laws.LawOptions, optional
            Linear (default) or nonlinear laws, charge pressure, line model.
        name : str
            The element's name in its network (for messages).

        Returns
        -------
        hiirs.laws.LinearLaw
        """
        return pipeline_law(self, law_options(options).line)

    @property
    def radius(self) -> float:
        """Inner radius r in m."""
        return 0.5 * self.inner_diameter

    @property
    def area(self) -> float:
        """Flow area A = π r² in m²."""
        return np.pi * self.radius ** 2

    @property
    def wave_speed(self) -> float:
        """Eq. 20: ``a = a₀ / sqrt(1 + 2 r a₀² ρ / (t_p E))`` in m/s."""
        f = self.fluid
        wall = 2.0 * self.radius * f.bulk_modulus / (self.wall_thickness * self.wall_modulus)
        return f.sound_speed / np.sqrt(1.0 + wall)

    @property
    def laminar_resistance(self) -> float:
        """Hagen–Poiseuille resistance ``8 μ L / (π r⁴)`` in Pa·s/m³ (the ``s → 0`` limit)."""
        return 8.0 * self.fluid.dynamic_viscosity * self.length / (np.pi * self.radius ** 4)

    def gamma_squared(self, s: np.ndarray) -> np.ndarray:
        """``Γ(s)²`` (dimensionless), shape ``s.shape``.

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape.
        """
        s = as_s(s)
        sq = viscous_factor(s, self.radius, self.fluid.kinematic_viscosity)
        return (self.length / self.wave_speed) ** 2 * s * sq

    def transfer(self, s: np.ndarray) -> np.ndarray:
        """Field transfer matrix of Eq. 19, shape ``s.shape + (2, 2)``.

        Parameters
        ----------
        s : array_like
            Complex frequencies in rad/s, any shape.

        Returns
        -------
        numpy.ndarray
            ``[[cosh Γ, −Z_C sinh Γ], [−sinh Γ / Z_C, cosh Γ]]``, complex128.
        """
        s = as_s(s)
        f = self.fluid
        a = self.wave_speed
        sq = viscous_factor(s, self.radius, f.kinematic_viscosity)
        gamma2 = (self.length / a) ** 2 * s * sq
        ch, shc = _cosh_sinhc(gamma2)
        series = (f.density * self.length / self.area) * sq * shc
        shunt = (self.area * self.length / (f.density * a ** 2)) * s * shc
        return stack2(ch, -series, -shunt, ch)

    def ball_transfer(self, s):
        """The transfer matrix of Eq. 19 on a complex ball (rigorous enclosure).

        The same formulas as :meth:`transfer`, written through entire functions so that
        no branch is chosen: with ``u = r² s / (4ν)``,
        ``s q = (8ν/r²) ₀F₁(;1;u) / ₀F₁(;3;u)`` (that is ``s I0(x)/I2(x)``),
        ``cosh Γ = ₀F₁(;1/2;Γ²/4)`` and ``sinh Γ / Γ = ₀F₁(;3/2;Γ²/4)``.

        Parameters
        ----------
        s : flint.acb or flint.acb_series
            A ball of Laplace variables in rad/s (or a power series in them: Taylor
            coefficients).

        Returns
        -------
        tuple of flint.acb
            ``(T11, T12, T21, T22)``, each containing the exact entry at every point of ``s``.
        """
        fl = ball.flint()
        f = self.fluid
        ball.require_scalar("pipeline", self.length, self.inner_diameter, self.wall_thickness,
                            self.wall_modulus, f.density, f.dynamic_viscosity, f.bulk_modulus)
        rho, mu, beta = ball.exact(f.density), ball.exact(f.dynamic_viscosity), ball.exact(f.bulk_modulus)
        length, r = ball.exact(self.length), ball.exact(self.inner_diameter) / 2
        area = fl.arb.pi() * r ** 2
        if math.isinf(float(self.wall_modulus)):
            wall = fl.arb(0)
        else:
            wall = 2 * r * beta / (ball.exact(self.wall_thickness) * ball.exact(self.wall_modulus))
        a2 = beta / rho / (1 + wall)  # wave speed squared (Eq. 20)
        if float(f.dynamic_viscosity) == 0.0:
            sq = s
        else:
            nu = mu / rho
            u = s * (r ** 2 / (4 * nu))
            sq = (8 * nu / r ** 2) * ball.hyp0f1(u, 1) / ball.hyp0f1(u, 3)
        g4 = s * sq * (length ** 2 / a2) / 4  # Γ²/4
        ch = ball.hyp0f1(g4, fl.arb(1) / 2)
        shc = ball.hyp0f1(g4, fl.arb(3) / 2)
        series = (rho * length / area) * sq * shc
        shunt = (area * length / (rho * a2)) * s * shc
        return ch, -series, -shunt, ch
