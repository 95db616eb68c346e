"""The viscous factor of a dissipative line (Eqs. 16–20): ``s q(s) = s I0(x)/I2(x)``, ``x = r sqrt(s/ν)``."""

from __future__ import annotations

import threading
from collections import OrderedDict

import numpy as np

from hiirs.numerics.lazy import lazy_module
from hiirs.numerics.arrays import as_s

special = lazy_module("scipy.special")

__all__ = ["viscous_factor"]

_SERIES_RADIUS = 4.0
_N_SERIES = 30

#: Grids of at least this many points are remembered (:func:`viscous_factor`).
MEMO_MIN_POINTS = 64
#: Most bytes of remembered factors (least recently used forgotten first).
MEMO_BYTES = 32 * 2 ** 20
_memo: OrderedDict = OrderedDict()
_memo_lock = threading.Lock()
_memo_size = [0]


def _series_h(x2: np.ndarray) -> np.ndarray:
    """``x² I0(x)/I2(x)`` from the power series in ``u = x²/4`` (accurate for |x| < 4)."""
    u = x2 / 4.0
    num = np.zeros_like(u)
    den = np.zeros_like(u)
    term0 = np.ones_like(u)  # u^k/(k!)^2
    term2 = np.full_like(u, 0.5)  # u^k/(k!(k+2)!)
    for k in range(_N_SERIES):
        num = num + term0
        den = den + term2
        term0 = term0 * u / ((k + 1) ** 2)
        term2 = term2 * u / ((k + 1) * (k + 3))
    return 4.0 * num / den


def _ratio_on_real_axis(x2: np.ndarray) -> np.ndarray:
    """``I0(x)/I2(x)`` for real ``x²`` (``|x| >= 4``) in real arithmetic.

    For ``x² < 0`` (``s < 0``, ``x = i y``): ``I0(iy)/I2(iy) = -J0(y)/J2(y)``; for ``x² > 0``
    the exponentially scaled ``I0``, ``I1``. Both with ``I2 = I0 - 2 I1/x`` (``J2 = 2 J1/y - J0``),
    which cancels nothing for ``|x| >= 4`` but near a zero of ``J2`` (a pole of the factor,
    conditioned alike in any formula). The same values as the complex Bessel functions to
    rounding, about 25 times quicker: the real-axis search of the modes evaluates here.
    """
    out = np.empty_like(x2)
    neg = x2 < 0.0
    y = np.sqrt(-x2[neg])
    j0 = special.j0(y)
    out[neg] = -j0 / (2.0 * special.j1(y) / y - j0)
    x = np.sqrt(x2[~neg])
    i0 = special.i0e(x)
    out[~neg] = i0 / (i0 - 2.0 * special.i1e(x) / x)
    return out


def viscous_factor(s: np.ndarray, radius: float, kinematic_viscosity: float) -> np.ndarray:
    """Return ``s · q(s) = s I0(x)/I2(x)`` with ``x = r sqrt(s/ν)``, in rad/s.

    It tends to ``s`` for ``ν → 0`` (the lossless line) and to ``8ν/r²`` for ``s → 0``.

    Parameters
    ----------
    s : array_like
        Complex frequencies in rad/s, any shape.
    radius : float or array_like
        Inner radius r in m (an array broadcasts with ``s``: a design axis).
    kinematic_viscosity : float or array_like
        ν in m²/s (zero gives exactly ``s``); broadcasts like ``radius``.

    Returns
    -------
    numpy.ndarray
        complex128, the broadcast shape of ``s``, ``radius`` and ``kinematic_viscosity``.

    Notes
    -----
    A pure function of its arguments, evaluated again and again on the same points (the
    modal search's grids and contours, the frequency grids of a design study) for lines whose
    radius and viscosity do not change: for a scalar radius and viscosity and at least
    :data:`MEMO_MIN_POINTS` points, the result is remembered under the points' bytes (up to
    :data:`MEMO_BYTES`, least recently used forgotten first) and a copy of it returned.
    """
    s = as_s(s)
    r = np.asarray(radius, dtype=np.float64)
    nu = np.asarray(kinematic_viscosity, dtype=np.float64)
    if s.size < MEMO_MIN_POINTS or r.ndim or nu.ndim:
        return _factor(s, r, nu)
    key = (s.shape, s.tobytes(), float(r), float(nu))
    with _memo_lock:
        out = _memo.get(key)
        if out is not None:
            _memo.move_to_end(key)
    if out is None:
        out = _factor(s, r, nu)
        out.setflags(write=False)
        with _memo_lock:
            if key not in _memo:
                _memo[key] = out
                _memo_size[0] += out.nbytes
            while _memo_size[0] > MEMO_BYTES and len(_memo) > 1:
                _memo_size[0] -= _memo.popitem(last=False)[1].nbytes
    return out.copy()


def _factor(s: np.ndarray, r: np.ndarray, nu: np.ndarray) -> np.ndarray:
    """:func:`viscous_factor` computed."""
    s, r, nu = np.broadcast_arrays(s, r, nu)
    out = np.empty(s.shape, dtype=np.complex128)
    lossless = nu == 0.0
    out[lossless] = s[lossless]
    scale = np.where(lossless, 1.0, nu) / r ** 2
    x2 = s / scale  # x² = r² s / ν
    small = (np.abs(x2) < _SERIES_RADIUS ** 2) & ~lossless
    if np.any(small):
        out[small] = scale[small] * _series_h(x2[small])
    big = ~small & ~lossless
    on_axis = big & (s.imag == 0.0)
    if np.any(on_axis):
        out[on_axis] = s[on_axis].real * _ratio_on_real_axis(x2[on_axis].real)
    big &= ~on_axis
    if np.any(big):
        x = np.sqrt(x2[big])
        out[big] = s[big] * special.ive(0, x) / special.ive(2, x)
    return out
