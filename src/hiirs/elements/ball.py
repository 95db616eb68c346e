"""Ball arithmetic for the elements: the optional ``python-flint`` backend.

Each element type gives, beside its numpy ``transfer(s)`` / ``admittance(s)``, the same
formula evaluated on a complex ball (``flint.acb``): ``ball_transfer(s)`` /
``ball_admittance(s)``, whose result is proven to contain the exact value of the model
at every point of the ball ``s`` (the fields, floats, are taken as exact). They serve
the rigorous eigenvalue count (:mod:`hiirs.modal.rigorous`). ``python-flint`` is
imported only when one of them is called (``pip install hiirs[rigorous]``).
"""

from __future__ import annotations

import math

import numpy as np

from hiirs.errors import ModelError

__all__ = ["flint", "exact", "hyp0f1", "require_scalar"]

_MISSING = ("ball arithmetic needs python-flint: install the 'rigorous' extra "
            "(pip install 'hiirs[rigorous]')")


def flint():
    """The ``flint`` module (python-flint), imported on first use.

    Returns
    -------
    module
        ``flint``.

    Raises
    ------
    ModuleNotFoundError
        With a one-line message naming the ``rigorous`` extra when it is not installed.
    """
    try:
        import flint as _flint
    except ModuleNotFoundError:  # pragma: no cover - depends on the installation
        raise ModuleNotFoundError(_MISSING) from None
    return _flint


def exact(value: float):
    """A float as an exact real ball (``flint.arb``; ``inf`` stays infinite).

    Parameters
    ----------
    value : float
        A finite number (or ``inf``).

    Returns
    -------
    flint.arb
        The number itself, radius 0.
    """
    fl = flint()
    v = float(value)
    if math.isinf(v):
        return fl.arb("inf") if v > 0 else -fl.arb("inf")
    return fl.arb(v)


def require_scalar(owner: str, *values) -> None:
    """Raise unless every value is a scalar (ball arithmetic has no design axis).

    Parameters
    ----------
    owner : str
        Element type name, for the message.
    *values : float or array_like
        Field values.

    Raises
    ------
    ModelError
        For a field with a design axis.
    """
    if any(np.ndim(v) for v in values):
        raise ModelError(f"{owner}: ball arithmetic needs scalar fields (one design), got an array")


def hyp0f1(z, a):
    """``₀F₁(;a;z)``, an entire function of ``z``, on a ball or a power series of balls.

    Parameters
    ----------
    z : flint.acb or flint.acb_series or TaylorModel
        Argument (an object with a ``hyp0f1(a)`` method, a Taylor model of
        :mod:`hiirs.modal.taylor`, composes it itself).
    a : int or flint.arb
        Parameter.

    Returns
    -------
    flint.acb or flint.acb_series or TaylorModel
        Same type as ``z``.
    """
    fl = flint()
    if hasattr(z, "hyp0f1"):
        return z.hyp0f1(a)
    if isinstance(z, fl.acb_series):
        return fl.acb_series.hypgeom([], [fl.acb_series([fl.acb(a)], prec=z.prec)], z)
    return z.hypgeom_0f1(a)
