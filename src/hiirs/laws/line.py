"""State-space model of a dissipative line with frequency-dependent friction.

**Friction.** The series impedance per unit length of the exact (Bessel) line is
``(ρ/A) · s q(s)`` with ``s q(s) = s I0(x)/I2(x)``, ``x² = r² s/ν``
(:func:`hiirs.elements.pipeline.viscous_factor`). It is meromorphic in ``s`` with the
partial-fraction expansion (Zielke's weighting function in the Laplace domain)

``s q(s) = s + 8ν/r² + Σ_k (4ν/r²) · s / (s + j²₂,ₖ ν/r²)``,

poles at the exact laminar points ``s_k = −ν j²₂,ₖ / r²``. The expansion converges slowly
(the tail makes the ``sqrt(s)`` growth); the model keeps the first ``exact_poles``
terms exactly and replaces the tail by ``tail_poles`` first-order terms
``m_i s/(s + b_i)`` on log-spaced poles above them plus an added inertance ``m_L s``, the
residues fitted by non-negative least squares to the relative error of ``s q`` on
``fit_band``. Every coefficient is non-negative, so each term is a resistance in
parallel with an inertance: the impedance is positive real (passive) and its poles are
real and negative.

**Wave propagation.** The line is cut into ``segments`` equal π-sections: a series
impedance ``(ρ L_seg/A) · s q̃(s)`` between two capacitances ``C_seg/2``,
``C_seg = A L_seg/(ρ a²)`` (``a`` the wave speed of Eq. 20). The end half-capacitances
belong to the line's end nodes (the law's ``capacitance``); the internal nodes and the
series flows are the law's states.

States of one section: its flow ``Q`` and one inertance flow ``i_k`` per friction term,

``L₀ Q̇ = p_l − p_r − R₀ Q − Σ m_k (Q − i_k)``,   ``i̇_k = b_k (Q − i_k)``,

with ``L₀ = (ρ L_seg/A)(1 + m_L)``, ``R₀ = (ρ L_seg/A) 8ν/r²``.

**Energy.** Each friction term is a resistance ``m_k`` in parallel with the inertance
``m_k/b_k`` carrying ``i_k``: the line stores ``½ L₀ Q² + Σ ½ (m_k/b_k) i_k²`` per section
and ``½ C_seg p²`` at each internal node (its end halves are node capacitances of the
simulator), and dissipates ``R₀ Q² + Σ m_k (Q − i_k)²`` (the law's quadratic form,
category ``pipelines``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from hiirs.numerics.lazy import lazy_module
from hiirs.laws.viscous import viscous_factor
from hiirs.errors import ModelError
from hiirs.numerics.grid import FrequencyGrid, hz_to_rad
from hiirs.laws.base import LinearLaw, readonly

optimize, special = lazy_module("scipy.optimize"), lazy_module("scipy.special")

__all__ = ["LineModel", "FrictionModel", "friction_model", "pipeline_law"]


@dataclass(frozen=True)
class LineModel:
    """Settings of the state-space line model.

    Parameters
    ----------
    segments : int
        Number of π-sections (≥ 1).
    exact_poles : int
        Terms of the exact laminar expansion kept (poles ``−ν j²₂,ₖ/r²``).
    tail_poles : int
        Fitted first-order terms standing for the rest of the expansion.
    fit_band : tuple of float
        ``(f_lo, f_hi)`` in Hz over which the tail is fitted.
    """

    segments: int = 2
    exact_poles: int = 4
    tail_poles: int = 6
    fit_band: tuple[float, float] = (0.01, 500.0)

    def __post_init__(self) -> None:
        for name in ("segments", "exact_poles", "tail_poles"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < (1 if name == "segments" else 0):
                raise ModelError(f"line model: {name} = {v!r}, expected an integer >= "
                                 f"{1 if name == 'segments' else 0}")
        lo, hi = (float(x) for x in self.fit_band)
        if not (0 < lo < hi and math.isfinite(hi)):
            raise ModelError(f"line model: fit_band = {self.fit_band!r}, expected 0 < f_lo < f_hi")
        object.__setattr__(self, "fit_band", (lo, hi))


@dataclass(frozen=True, eq=False)
class FrictionModel:
    """``s q̃(s) = (1 + m_L) s + r0 + Σ m_k s/(s + b_k)`` (all in 1/s), the model of ``s q(s)``.

    Parameters
    ----------
    inertance : float
        ``m_L`` ≥ 0, the added inertance (dimensionless).
    resistance : float
        ``r0 = 8ν/r²`` in 1/s.
    poles : numpy.ndarray
        ``b_k`` > 0 in 1/s (the model's poles are ``−b_k``).
    residues : numpy.ndarray
        ``m_k`` ≥ 0 in 1/s.
    n_exact : int
        The first ``n_exact`` terms are the exact laminar ones.
    """

    inertance: float
    resistance: float
    poles: np.ndarray
    residues: np.ndarray
    n_exact: int

    def __call__(self, s: np.ndarray) -> np.ndarray:
        """The model ``s q̃(s)`` at complex ``s`` (any shape).

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s.

        Returns
        -------
        numpy.ndarray
            Complex, ``s.shape``.
        """
        s = np.asarray(s, dtype=np.complex128)
        terms = (self.residues * s[..., None] / (s[..., None] + self.poles)).sum(-1)
        return (1.0 + self.inertance) * s + self.resistance + terms


@lru_cache(maxsize=64)
def _fit(radius: float, nu: float, exact: int, tail: int, lo: float, hi: float) -> FrictionModel:
    if nu == 0.0:
        return FrictionModel(0.0, 0.0, readonly(np.zeros(0)), readonly(np.zeros(0)), 0)
    scale = nu / radius ** 2
    n_exact = special.jn_zeros(2, exact) ** 2 if exact else np.zeros(0)
    b_exact = n_exact * scale
    m_exact = np.full(exact, 4.0 * scale)
    s = FrequencyGrid.log(lo, hi, 400).s
    target = viscous_factor(s, radius, nu)
    base = s + 8.0 * scale + (m_exact * s[:, None] / (s[:, None] + b_exact)).sum(1)
    first = 1.5 * (b_exact[-1] if exact else scale * special.jn_zeros(2, 1)[0] ** 2)
    b_tail = np.geomspace(first, max(float(hz_to_rad(hi)) * 30.0, 10 * first), tail) if tail else np.zeros(0)
    cols = np.column_stack([s[:, None] / (s[:, None] + b_tail), s])
    w = 1.0 / np.abs(target)
    lhs = np.vstack([(cols * w[:, None]).real, (cols * w[:, None]).imag])
    rhs = np.concatenate([((target - base) * w).real, ((target - base) * w).imag])
    coef, _ = optimize.nnls(lhs, rhs)
    return FrictionModel(float(coef[-1]), 8.0 * scale, readonly(np.concatenate([b_exact, b_tail])),
                         readonly(np.concatenate([m_exact, coef[:-1]])), exact)


def friction_model(pipeline: object, settings: LineModel) -> FrictionModel:
    """The fitted model of a line's viscous factor ``s q(s)``.

    Parameters
    ----------
    pipeline : Pipeline
        A line with scalar fields.
    settings : LineModel
        Number of exact and fitted terms, fit band.

    Returns
    -------
    FrictionModel
    """
    r, nu = pipeline.radius, pipeline.fluid.kinematic_viscosity
    if np.ndim(r) or np.ndim(nu) or np.ndim(pipeline.length) or np.ndim(pipeline.wave_speed):
        raise ModelError("the time-domain line model needs scalar pipeline fields (no design axis)")
    return _fit(float(r), float(nu), settings.exact_poles, settings.tail_poles, *settings.fit_band)


def pipeline_law(pipeline: object, settings: LineModel) -> LinearLaw:
    """The π-section line model as a linear law (inlet, outlet terminals).

    Parameters
    ----------
    pipeline : Pipeline
        The line (scalar fields).
    settings : LineModel
        Sections and friction terms.

    Returns
    -------
    LinearLaw
        States: per section ``[Q, i_1 … i_K]``, then the ``segments − 1`` internal
        pressures; terminal capacitances ``C_seg/2``.
    """
    fm = friction_model(pipeline, settings)
    n = settings.segments
    rho = pipeline.fluid.density
    seg = float(pipeline.length) / n
    area = float(pipeline.area)
    scale = rho * seg / area
    cap = area * seg / (rho * float(pipeline.wave_speed) ** 2)
    k = fm.poles.size
    per = 1 + k
    nx = n * per + (n - 1)
    a = np.zeros((nx, nx))
    b = np.zeros((nx, 2))
    c = np.zeros((2, nx))
    l0 = scale * (1.0 + fm.inertance)
    r0 = scale * fm.resistance
    m = scale * fm.residues
    for j in range(n):
        q = j * per
        a[q, q] = -(r0 + m.sum()) / l0
        a[q, q + 1:q + per] = m / l0
        a[q + 1:q + per, q] = fm.poles
        a[q + 1:q + per, q + 1:q + per] = -np.diag(fm.poles)
        left = None if j == 0 else n * per + j - 1      # internal pressure index
        right = None if j == n - 1 else n * per + j
        if left is None:
            b[q, 0] = 1.0 / l0
        else:
            a[q, left] = 1.0 / l0
            a[left, q] = -1.0 / cap
        if right is None:
            b[q, 1] = -1.0 / l0
        else:
            a[q, right] = -1.0 / l0
            a[right, q] = 1.0 / cap
    c[0, 0] = 1.0                       # the inlet node sends Q_1 into the line
    c[1, (n - 1) * per] = -1.0          # the outlet node receives Q_n
    scale = np.concatenate([np.full(n * per, 1e-4), np.full(n - 1, 1e5)])   # m³/s, Pa
    inductances = np.concatenate([[l0], np.divide(m, fm.poles, out=np.zeros(k), where=fm.poles > 0)])
    storage = np.diag(np.concatenate([np.tile(inductances, n), np.full(n - 1, cap)]))
    return LinearLaw(a, b, c, np.zeros((2, 2)), np.full(2, 0.5 * cap), np.zeros(nx), scale=scale,
                     category=type(pipeline).TYPE.energy_category, storage=storage, storage_category="lines")
