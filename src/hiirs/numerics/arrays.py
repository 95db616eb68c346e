"""Array conventions shared by every layer: the Laplace variable, positivity checks, stacked 2×2 matrices."""

from __future__ import annotations

import numpy as np

from hiirs.errors import ConfigError, ModelError

__all__ = ["as_s", "check_count", "check_positive", "check_finite_response", "stack2"]


def as_s(s: object) -> np.ndarray:
    """Return the Laplace variable as a complex128 array (a scalar becomes 0-d).

    Parameters
    ----------
    s : array_like
        Complex frequencies in rad/s, any shape.

    Returns
    -------
    numpy.ndarray
        ``complex128`` array of the same shape.
    """
    return np.asarray(s, dtype=np.complex128)


def check_count(key: str, n: object, minimum: int) -> int:
    """``n`` as an int when it is a whole number (not a bool) of at least ``minimum``, else a :class:`ConfigError`.

    Parameters
    ----------
    key : str
        Its name in the message.
    n : object
        As given (an int or a numpy integer).
    minimum : int

    Returns
    -------
    int
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < minimum:
        raise ConfigError(key, n, f"an integer >= {minimum}")
    return int(n)


def check_positive(owner: str, name: str, value, *, allow_zero: bool = False,
                   allow_inf: bool = False) -> None:
    """Raise :class:`ConfigError` unless ``value`` is positive (and finite).

    ``value`` may be a real number or an array of them (a design axis); every entry is
    checked and the first offending one is named.

    Parameters
    ----------
    owner : str
        Element or table the value belongs to (first part of the error key).
    name : str
        Name of the value (second part of the error key, ``owner.name``).
    value : float or array_like of float
        Value(s) to check; booleans and complex numbers are rejected.
    allow_zero : bool, optional
        Accept 0 (default False: strictly positive).
    allow_inf : bool, optional
        Accept ``+inf`` (default False: finite). NaN is never accepted.

    Raises
    ------
    ConfigError
        Naming ``owner.name`` and the first offending entry.
    """
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError(f"{owner}.{name}", value, "a real number") from None
    if isinstance(value, (bool, np.bool_)) or np.iscomplexobj(np.asarray(value)):
        raise ConfigError(f"{owner}.{name}", value, "a real number")
    flat = arr.ravel()
    bad_nan = np.isnan(flat) | (np.isinf(flat) & (not allow_inf))
    if bad_nan.any():
        raise ConfigError(f"{owner}.{name}", flat[bad_nan][0].item(), "a finite number")
    bad = (flat < 0) | ((flat == 0) & (not allow_zero))
    if bad.any():
        raise ConfigError(f"{owner}.{name}", flat[bad][0].item(),
                          "a non-negative number" if allow_zero else "a positive number")


def stack2(t11, t12, t21, t22) -> np.ndarray:
    """Stack four broadcastable arrays into a ``(..., 2, 2)`` complex128 array.

    Parameters
    ----------
    t11, t12, t21, t22 : array_like
        The entries, broadcast together.

    Returns
    -------
    numpy.ndarray
        complex128, the broadcast shape ``+ (2, 2)``.
    """
    t11, t12, t21, t22 = np.broadcast_arrays(*(np.asarray(x, dtype=np.complex128)
                                               for x in (t11, t12, t21, t22)))
    out = np.empty(t11.shape + (2, 2), dtype=np.complex128)
    out[..., 0, 0] = t11
    out[..., 0, 1] = t12
    out[..., 1, 0] = t21
    out[..., 1, 1] = t22
    return out


def check_finite_response(values: np.ndarray, f_hz: np.ndarray) -> None:
    """Refuse a frequency response that is not finite, naming the first frequency where it is not:
    a configuration value beyond the range where the model's arithmetic holds (a line of
    1e-300 m).

    Parameters
    ----------
    values : numpy.ndarray
        ``(nfreq, ...)``, frequency first.
    f_hz : numpy.ndarray
        ``(nfreq,)`` the frequencies, Hz.

    Raises
    ------
    ModelError
        When a value is not finite.
    """
    bad = ~np.isfinite(np.asarray(values)).reshape(np.size(f_hz), -1).all(axis=1)
    if bad.any():
        raise ModelError(f"the frequency response is not finite at {np.asarray(f_hz)[bad][0]:.6g} Hz: a "
                         "configuration value beyond the range where the model's arithmetic holds")
