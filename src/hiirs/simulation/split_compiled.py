"""The assembled system's semilinear form for the compiled integrator
(:mod:`hiirs.numerics.ode.compiled`): the nonlinear laws on ``S`` packed for the compiled
kernels of :mod:`hiirs.laws.kernels`, and the road's forcing as a periodic cubic table.

Each piece is None where no compiled form exists (a law group without a kernel, a road
input other than :class:`~hiirs.simulation.simulate.RoadInput`): the simulator then keeps
the numpy path.
"""

from __future__ import annotations

import numpy as np

from hiirs.laws import kernels
from hiirs.simulation.split import _LawsOnS

__all__ = ["packed_laws", "packed_forcing"]


def packed_laws(asm: object) -> tuple[np.ndarray, np.ndarray] | None:
    """The assembly's nonlinear law groups as the ``(ints, floats)`` of
    :func:`hiirs.laws.kernels.laws_on_s`.

    Parameters
    ----------
    asm : Assembly
        The assembled system.

    Returns
    -------
    tuple of numpy.ndarray or None
        None when a group has no compiled kernel.
    """
    laws = _LawsOnS(asm)
    cells = asm._block_map[1]
    return kernels.pack(laws.groups, laws.scatter, cells, np.asarray(asm._value_scale), laws.s)


def packed_forcing(asm: object, road: object) -> tuple | None:
    """``g(t) = B u(t) + c`` with ``u`` the road's periodic cubic spline.

    Parameters
    ----------
    asm : Assembly
        The assembled system.
    road : object
        The road input.

    Returns
    -------
    tuple or None
        ``(B dense (n, 2r), c (n,), coefficients (N, 4, 2r), dt, period)``, or None for
        an input that is not a :class:`~hiirs.simulation.simulate.RoadInput`.
    """
    coef = getattr(road, "_coef", None)
    if coef is None or type(road).__name__ != "RoadInput":
        return None
    b = asm.b.toarray() if hasattr(asm.b, "toarray") else np.asarray(asm.b)
    return (np.ascontiguousarray(b, dtype=np.float64), np.ascontiguousarray(asm.c, dtype=np.float64),
            np.ascontiguousarray(coef), float(road.dt), float(road.period))
