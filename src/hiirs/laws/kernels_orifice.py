"""The regularised orifice law at one point, for the compiled kernels (:mod:`hiirs.laws.kernels`,
:mod:`hiirs.laws.kernels_energy`): :func:`hiirs.laws.orifice.orifice_flow` term by term on
scalars. Compiled with numba where it is installed, plain Python otherwise.
"""

from __future__ import annotations

import math

__all__ = ["orifice_point"]


def _ramp(x: float, width: float) -> tuple[float, float]:
    """``w ln(1 + e^{x/w})`` and its slope (``hiirs.laws.orifice._ramp``)."""
    z = x / width
    e = math.exp(-abs(z))
    ramp = width * (max(z, 0.0) + math.log1p(e))
    slope = 1.0 / (1.0 + e) if z >= 0.0 else e / (1.0 + e)
    return ramp, slope


def orifice_point(dp: float, gated: float, cracking: float, full_open: float, width: float, gain: float,
                  transition: float, leakage: float) -> tuple[float, float]:
    """Flow and conductance of the orifice law at ``Δp = dp`` (parameters as ``orifice_flow``).

    Parameters
    ----------
    dp : float
        Pa.
    gated, cracking, full_open, width, gain, transition, leakage : float
        :data:`hiirs.laws.orifice.ORIFICE_PARAMETERS`.

    Returns
    -------
    tuple of float
        ``(q, dq/dΔp)``.
    """
    d2 = dp * dp
    s2 = d2 + transition ** 2
    quarter = math.sqrt(math.sqrt(s2))
    orifice = gain * dp / quarter
    d_orifice = gain * (0.5 * d2 + transition ** 2) / (s2 * quarter)
    if gated == 0.0:
        return orifice + leakage * dp, d_orifice + leakage
    span = full_open - cracking
    ramp1, slope1 = _ramp(dp - cracking, width)
    ramp2, slope2 = _ramp(dp - full_open, width)
    opening, d_opening = (ramp1 - ramp2) / span, (slope1 - slope2) / span
    return opening * orifice + leakage * dp, d_opening * orifice + opening * d_orifice + leakage


try:                                            # the optional extra ``hiirs[fast]``
    from numba import njit

    from hiirs.numerics.kernel_cache import guard
    guard()                                     # numba's cache of the kernels matches their sources
    _ramp = njit(cache=True)(_ramp)
    orifice_point = njit(cache=True)(orifice_point)
except ImportError:                             # pragma: no cover - exercised without numba
    pass
