"""Laws under a Gaussian input: the mean output and the equivalent gain (plain functions of numbers).

For a memoryless law ``y = f(x)`` driven by a Gaussian ``x ~ N(μ, σ²)`` the statistical
(Gaussian, equivalent) linearisation replaces ``f`` by

``y ≈ E[f(x)] + k_eq (x − μ)``,   ``k_eq = E[f'(x)] = ∂E[f(x)]/∂μ``

(Price's theorem; for a Gaussian input this ``k_eq`` is also the gain that minimises the
mean-square error ``E[(f(x) − E f − k (x − μ))²]``). Every function here returns both, as
an :class:`Equivalent`.

* :func:`ramp_equivalent`: the ideal one-way law ``q = k (x − p_c)⁺ + g_r x`` in closed
  form, ``a = (μ − p_c)/σ``: mean ``k [σ φ(a) + (μ − p_c) Φ(a)] + g_r μ``, gain
  ``k Φ(a) + g_r``.
* :func:`flow_equivalent`: a one-way valve's own law ``q(Δp)``, regularised as the simulator
  uses it (linear or orifice, :meth:`hiirs.elements.CheckValve.flow`), by composite
  Gauss–Legendre quadrature in the standardised variable with panels graded towards the
  switch ``x = p_c`` (the law is smooth only on the scale of the regularisation width,
  where a Gauss–Hermite rule would converge slowly).
* :func:`leg_equivalent`: one leg of a rectifier bridge (a node joined to the high side by
  a valve out of it and to the low side by a valve into it), driven by a Gaussian flow
  ``q ~ N(0, σ²)`` from its chamber: the node sits at ``p_hi + p_c + h(q)`` while
  ``q > 0`` and at ``p_lo − p_c − h(−q)`` while ``q < 0`` (``h`` the open valve's
  pressure drop above cracking). Mean flow through each valve ``E[q⁺] = σ/√(2π)``; the
  node's equivalent resistance ``R_leg = E[dp/dq] = E[h'(|q|)] + J/(σ√(2π))``, the second
  term the jump ``J = p_hi − p_lo + 2 p_c`` across ``q = 0``; each of the two valves is
  given the conductance ``1/(2 R_leg)`` (the open valve's ``E[h'(|q|)]`` is given: the
  element declares it, :class:`hiirs.laws.equivalent.OneWayEquivalent`). The oil trapped between the valves takes
  ``C J`` per reversal (the mean flow less ``C J ν⁺``, ``ν⁺`` the up-crossing rate).
  With a stick fraction ``P`` (:func:`stick_fraction`: the node held in the dead band,
  the chamber's flow zero, while the locked strut's force swings the node across ``J``)
  the flow is zero a fraction ``P`` of the time and Gaussian otherwise, with the same
  total variance: each valve passes ``√(1 − P) σ/√(2π)``.
* :func:`gas_equivalent`: the polytropic gas volume ``G(p) = Ḡ (p̄/p)^{1/γ}`` of an
  accumulator charged isothermally to ``p̄`` (the gas law of
  :mod:`hiirs.laws.storage`), by Gauss–Hermite quadrature: the mean gas volume and
  the equivalent compliance ``E[−G'(p)] = E[G/(γ p)]``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from hiirs.numerics.lazy import lazy_module
from hiirs.errors import ArgumentError, ModelError

special = lazy_module("scipy.special")

__all__ = ["Equivalent", "ramp_equivalent", "flow_equivalent", "leg_equivalent", "stick_fraction",
           "gas_equivalent", "GAS_PRESSURES", "gaussian_expectation"]

#: Gauss–Hermite order of :func:`gas_equivalent` (nodes reach ±5.5 σ)
GAS_ORDER = 12
#: the gas pressure's distributions of :func:`gas_equivalent`
GAS_PRESSURES = ("gaussian", "lognormal")
_SQRT2PI = math.sqrt(2.0 * math.pi)


@dataclass(frozen=True)
class Equivalent:
    """A nonlinear law seen by a Gaussian input.

    Parameters
    ----------
    mean : float
        ``E[f(x)]`` (SI, the law's output unit).
    gain : float
        ``E[f'(x)]``, the equivalent gain (output unit per input unit).
    """

    mean: float
    gain: float


def _pdf(a: float) -> float:
    return math.exp(-0.5 * a * a) / _SQRT2PI


def _check(mu: float, sigma: float) -> tuple[float, float]:
    mu, sigma = float(mu), float(sigma)
    if not math.isfinite(mu):
        raise ModelError(f"Gaussian input: mean {mu!r} is not finite")
    if not (math.isfinite(sigma) and sigma >= 0.0):
        raise ModelError(f"Gaussian input: standard deviation {sigma!r}, expected a finite value >= 0")
    return mu, sigma


def ramp_equivalent(mu: float, sigma: float, *, gain: float, threshold: float = 0.0,
                    leak: float = 0.0) -> Equivalent:
    """Closed form for ``f(x) = gain · (x − threshold)⁺ + leak · x``.

    Parameters
    ----------
    mu, sigma : float
        Mean and standard deviation of the Gaussian input (σ = 0: the law itself at μ).
    gain : float
        Slope ``k`` above the threshold (1/R of an ideal valve).
    threshold : float
        ``p_c``, where the ramp starts.
    leak : float
        Slope ``g_r`` everywhere (reverse leakage).

    Returns
    -------
    Equivalent
        Mean ``k [σ φ(a) + (μ − p_c) Φ(a)] + g_r μ`` and gain ``k Φ(a) + g_r``,
        ``a = (μ − p_c)/σ``.
    """
    mu, sigma = _check(mu, sigma)
    x = mu - float(threshold)
    if sigma == 0.0:
        return Equivalent(gain * max(x, 0.0) + leak * mu, gain * float(x > 0.0) + leak)
    a = x / sigma
    cdf = float(special.ndtr(a))
    return Equivalent(gain * (sigma * _pdf(a) + x * cdf) + leak * mu, gain * cdf + leak)


@lru_cache(maxsize=8)
def _legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    return np.polynomial.legendre.leggauss(n)


def _panels(centre: float, width: float, reach: float = 9.0) -> np.ndarray:
    """Panel edges on ``[−reach, reach]`` graded geometrically towards ``centre``."""
    edges = {-reach, reach}
    if -reach < centre < reach:
        edges.add(centre)
    h = max(width, 1e-12)
    while h < 2.0 * reach:
        for e in (centre - h, centre + h):
            if -reach < e < reach:
                edges.add(e)
        h *= 3.0
    edges.update(np.linspace(-reach, reach, 13).tolist())
    return np.array(sorted(edges))


def gaussian_expectation(functions, mu: float, sigma: float, *, kink: float, width: float,
                         order: int = 16) -> tuple[float, ...]:
    """``E[f(x)]`` for ``x ~ N(μ, σ²)`` and a law that changes fast near ``x = kink``.

    Composite Gauss–Legendre rule in ``z = (x − μ)/σ`` over ``[−9, 9]`` (the neglected
    tails carry a probability of 2·10⁻¹⁹), with panels graded geometrically (ratio 3)
    from ``width/σ`` about ``(kink − μ)/σ``.

    Parameters
    ----------
    functions : sequence of callable
        Each maps an array of ``x`` to an array of values.
    mu, sigma : float
        Mean and standard deviation (> 0) of ``x``.
    kink : float
        Where the law switches.
    width : float
        The scale over which it switches (> 0).
    order : int
        Nodes per panel.

    Returns
    -------
    tuple of float
        One expectation per function.
    """
    mu, sigma = _check(mu, sigma)
    if sigma == 0.0:
        return tuple(float(np.asarray(f(np.array([mu])))[0]) for f in functions)
    edges = _panels((kink - mu) / sigma, width / sigma)
    t, w = _legendre(order)
    half = 0.5 * np.diff(edges)
    z = (edges[:-1, None] + half[:, None] * (t[None, :] + 1.0)).ravel()
    weights = (half[:, None] * w[None, :]).ravel() * np.exp(-0.5 * z * z) / _SQRT2PI
    x = mu + sigma * z
    return tuple(float(weights @ np.asarray(f(x), dtype=np.float64)) for f in functions)


def flow_equivalent(flow, conductance, mu: float, sigma: float, *, kink: float, width: float) -> Equivalent:
    """Mean flow and equivalent conductance of a pressure-driven law ``q(Δp)`` that switches at ``kink``.

    Parameters
    ----------
    flow, conductance : callable
        ``q(Δp)`` in m³/s and ``dq/dΔp`` in m³/(s·Pa), on arrays of ``Δp``.
    mu, sigma : float
        Mean and standard deviation of the pressure drop ``Δp = P_in − P_out``, Pa.
    kink : float
        Where the law switches (a valve's cracking pressure), Pa.
    width : float
        The scale over which it switches (its regularisation), Pa (> 0).

    Returns
    -------
    Equivalent
        ``E[q(Δp)]`` in m³/s and ``E[dq/dΔp]`` in m³/(s·Pa).
    """
    mean, gain = gaussian_expectation((flow, conductance), mu, sigma, kink=float(kink), width=float(width))
    return Equivalent(mean, gain)


def leg_equivalent(open_resistance, sigma: float, jump: float, *, crossing_rate: float = 0.0,
                   trapped_compliance: float = 0.0, stick: float = 0.0) -> Equivalent:
    """Mean flow and equivalent valve conductance of a rectifier leg driven by a Gaussian flow.

    The oil trapped between the two valves (compliance ``C``) is compressed by ``J``
    each time the flow turns from the low side to the high side, and expanded on the way
    back, before the other valve opens: at ``ν⁺`` zero up-crossings of ``q`` per second
    (Rice) each valve passes ``C J ν⁺`` less.

    Parameters
    ----------
    open_resistance : callable
        ``σ`` -> ``E[h'(|q|)]``: the open valve's resistance above cracking seen by a
        Gaussian flow of standard deviation ``σ``, Pa·s/m³ (both valves alike; the ideal
        law: no regularisation, no reverse leakage).
    sigma : float
        Standard deviation of the flow from the chamber into the leg's node, m³/s (> 0).
    jump : float
        ``J = p_hi − p_lo + 2 p_c``: the node's pressure jump as the flow changes sign, Pa.
    crossing_rate : float
        ``ν⁺``: zero up-crossings of the flow per second.
    trapped_compliance : float
        ``C``: oil compliance between the valves (node, line, chamber), m³/Pa.
    stick : float
        ``P`` in [0, 1): the fraction of time the node sticks in the dead band
        (:func:`stick_fraction`); 0, the relay, passes every reversal at once.

    Returns
    -------
    Equivalent
        ``mean`` = ``√(1 − P) σ/√(2π) − C J ν⁺`` (m³/s, through each valve in its
        direction), ``gain`` = ``1/(2 R_leg)`` (m³/(s·Pa), the conductance of each valve).
    """
    _, sigma = _check(0.0, sigma)
    if not 0.0 <= float(stick) < 1.0:
        raise ModelError(f"rectifier leg: stick fraction {stick!r}, expected a value in [0, 1)")
    if sigma == 0.0:
        raise ModelError("rectifier leg: a flow of zero standard deviation has no equivalent resistance")
    r_leg = float(open_resistance(sigma)) + max(float(jump), 0.0) / (sigma * _SQRT2PI)
    jump = max(float(jump), 0.0)
    return Equivalent(math.sqrt(1.0 - float(stick)) * sigma / _SQRT2PI
                      - float(trapped_compliance) * jump * float(crossing_rate), 0.5 / r_leg)


def stick_fraction(jump: float, crossing_rate: float, stuck_rate: float) -> float:
    """Fraction of time a rectifier leg's node sticks in the dead band.

    Each zero crossing of the chamber's flow (``2 ν⁺`` per second of slip) leaves the
    node at one valve's cracking pressure with its strut locked by the trapped oil. The
    node sticks until the locked strut's force has swung it across the dead band ``J``.
    With the stuck node pressure Gaussian of rate σ ``σ_ṗ``, the slope at a level
    crossing is Rayleigh-distributed (Rice), so the mean traverse time is
    ``τ = J E[1/|ṗ|] = J √(π/2)/σ_ṗ``. Sticking ``τ`` after each of ``2 ν⁺ (1 − P)``
    crossings per second gives ``P = x/(1 + x)``, ``x = 2 ν⁺ τ``.

    Parameters
    ----------
    jump : float
        ``J = p_hi − p_lo + 2 p_c``, Pa.
    crossing_rate : float
        ``ν⁺``: zero up-crossings per second of the flow while it slips.
    stuck_rate : float
        ``σ_ṗ``: standard deviation of the node pressure's rate with the leg's strut
        locked (its legs closed), Pa/s (> 0).

    Returns
    -------
    float
        ``P`` in [0, 1).
    """
    if not (math.isfinite(stuck_rate) and stuck_rate > 0.0):
        raise ModelError(f"rectifier leg: stuck pressure rate {stuck_rate!r}, expected a finite value > 0 Pa/s")
    x = 2.0 * max(float(crossing_rate), 0.0) * max(float(jump), 0.0) * math.sqrt(0.5 * math.pi) / float(stuck_rate)
    return x / (1.0 + x)


@lru_cache(maxsize=4)
def _hermite(n: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = np.polynomial.hermite.hermgauss(n)
    return math.sqrt(2.0) * x, w / math.sqrt(math.pi)


def gas_equivalent(mu: float, sigma: float, *, charge_pressure: float, gas_volume: float,
                   polytropic_index: float, name: str = "", pressures: str = "gaussian") -> Equivalent:
    """Mean gas volume and equivalent compliance of the polytropic gas law.

    ``G(p) = Ḡ (p̄/p)^{1/γ}``, ``Ḡ`` the gas volume at the charge ``p̄``.

    Parameters
    ----------
    mu, sigma : float
        Mean and standard deviation of the gas pressure, Pa.
    charge_pressure : float
        ``p̄``, Pa.
    gas_volume : float
        ``Ḡ``, m³.
    polytropic_index : float
        γ.
    name : str
        The element, for messages.
    pressures : str
        The gas pressure's distribution, one of :data:`GAS_PRESSURES`: ``"gaussian"``
        (Gauss–Hermite quadrature of order :data:`GAS_ORDER`) or ``"lognormal"``. For a
        fluctuation comparable with the mean (the rectifiers' pulsation on a small
        accumulator) a Gaussian pressure reaches zero; a log-normal one stays positive, and
        ``E[p^k] = exp(k m + k² s²/2)`` (``s² = ln(1 + σ²/μ²)``, ``m = ln μ − s²/2``) gives
        both moments in closed form. The two agree to second order in ``σ/μ``.

    Returns
    -------
    Equivalent
        ``mean`` = ``E[G]`` in m³, ``gain`` = ``E[G/(γ p)]`` in m³/Pa (the compliance,
        positive: the gas shrinks as the pressure rises).

    Raises
    ------
    ModelError
        If the Gaussian reaches non-positive pressures within the quadrature's reach, or the
        log-normal's mean is not positive.
    ArgumentError
        For another ``pressures``.
    """
    mu, sigma = _check(mu, sigma)
    if pressures not in GAS_PRESSURES:
        raise ArgumentError(f"gas_equivalent: pressures {pressures!r}, expected one of {list(GAS_PRESSURES)}")
    if pressures == "lognormal":
        return _lognormal_gas(mu, sigma, charge_pressure, gas_volume, float(polytropic_index), name)
    z, w = _hermite(GAS_ORDER)
    p = mu + sigma * z
    if p.min() <= 0.0:
        raise ModelError(f"accumulator {name!r}: gas pressure mean {mu:.6g} Pa with standard deviation "
                         f"{sigma:.6g} Pa reaches non-positive pressures; the Gaussian model needs "
                         f"sigma below {mu / z.max():.6g} Pa")
    g = gas_volume * (charge_pressure / p) ** (1.0 / polytropic_index)
    return Equivalent(float(w @ g), float(w @ (g / (polytropic_index * p))))


def _lognormal_gas(mu: float, sigma: float, charge_pressure: float, gas_volume: float, gamma: float,
                   name: str) -> Equivalent:
    """:func:`gas_equivalent`'s two moments for a log-normal gas pressure, in closed form."""
    if not mu > 0.0:
        raise ModelError(f"accumulator {name!r}: gas pressure mean {mu:.6g} Pa, expected a positive pressure")
    s2 = math.log1p((sigma / mu) ** 2)
    m = math.log(mu) - 0.5 * s2
    k = -1.0 / gamma
    scale = gas_volume * charge_pressure ** (1.0 / gamma)
    return Equivalent(scale * math.exp(k * m + 0.5 * k * k * s2),
                      scale / gamma * math.exp((k - 1.0) * m + 0.5 * (k - 1.0) ** 2 * s2))
