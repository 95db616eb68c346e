"""The assembled system's semilinear form for the compiled integrator
(:mod:`hiirs.numerics.ode.compiled`): the nonlinear laws on ``S`` packed for the compiled
kernels of :mod:`hiirs.laws.kernels`, and the road's forcing in its compiled form (a
cubic table or a formula, :mod:`hiirs.numerics.ode.road_kinds`).

Each piece is None where no compiled form exists (a law group without a kernel, a road
input without ``compiled_forcing``): the simulator then keeps the numpy path.
"""

from __future__ import annotations

import numpy as np

from hiirs.laws.groups import by_batch_key
from hiirs.laws.packing import gas_group, valve_group
from hiirs.simulation.split import _LawsOnS, split_assembly

__all__ = ["compiled_radau", "packed_laws", "packed_forcing"]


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
    from hiirs.laws import kernels               # numba loads only when the engine is asked for

    laws = _LawsOnS(asm)
    cells = asm._block_map[1]
    return kernels.pack(laws.groups, laws.scatter, cells, np.asarray(asm._value_scale), laws.s)


def packed_forcing(asm: object, road: object) -> tuple | None:
    """``g(t) = B u(t) + c`` with ``u`` the road input in its compiled form.

    Parameters
    ----------
    asm : Assembly
        The assembled system.
    road : object
        The road input: its ``compiled_forcing()`` gives ``(params, table)``
        (:mod:`hiirs.numerics.ode.road_kinds`), or None where it has none.

    Returns
    -------
    tuple or None
        ``(B dense (n, 2r), c (n,), table (N, 4, 2r), params)``, or None for an input
        without a compiled form.
    """
    form = getattr(road, "compiled_forcing", None)
    packed = form() if form is not None else None
    if packed is None:
        return None
    params, table = packed
    b = asm.b.toarray() if hasattr(asm.b, "toarray") else np.asarray(asm.b)
    return (np.ascontiguousarray(b, dtype=np.float64), np.ascontiguousarray(asm.c, dtype=np.float64),
            np.ascontiguousarray(table, dtype=np.float64), np.asarray(params, dtype=np.float64))


def _uncompiled_laws(asm: object) -> str:
    """The nonlinear elements whose law group has no compiled kernel, with their law class."""
    laws = _LawsOnS(asm)
    names = []
    for members, (law, p_pos, _, _) in zip(by_batch_key(asm.nonlinear), laws.groups, strict=True):
        k = p_pos.shape[1]
        if valve_group(law, k) is None and gas_group(law, k) is None:
            names += [f"{sl.name} ({type(sl.law).__name__})" for sl in members]
    return ", ".join(names) or "none found"


def compiled_radau(asm: object, road: object, t_span: tuple, z0: np.ndarray, t_eval: np.ndarray, *,
                   rtol: float, atol: np.ndarray, max_step: float, bounds: list,
                   progress: object, energy: object = None, why: list | None = None) -> object | None:
    """The run of :func:`hiirs.numerics.ode.compiled.radau_compiled` on the assembly, or
    None where it does not apply (no numba, a law or a road input
    without a compiled form, a factorisation that needs row exchanges).

    Parameters
    ----------
    asm : Assembly
        The assembled system.
    road : object
        The road input.
    t_span : tuple of float
        ``(t0, t1)``.
    z0 : numpy.ndarray
        State at ``t0``.
    t_eval : numpy.ndarray
        Output times.
    rtol : float
        Relative tolerance.
    atol : numpy.ndarray
        Absolute tolerances.
    max_step : float
        Largest step.
    bounds : list of Bound
        Terminal events.
    progress : callable or None
        Called with the time reached now and then.
    energy : EnergyTerms, optional
        The energy run's rates, integrated as passengers (``z0`` and ``atol`` then
        include them, :func:`hiirs.simulation.energy.augment`).
    why : list, optional
        Where it does not apply, the reason is appended (one line: what has no compiled
        form).

    Returns
    -------
    RadauRun or None
    """
    from hiirs.laws import kernels               # numba loads only when the engine is asked for
    from hiirs.numerics.ode import compiled

    why = [] if why is None else why
    if not (compiled.AVAILABLE and kernels.AVAILABLE):
        why.append("numba is not installed (pip install 'hiirs[fast]')")
        return None
    laws, forcing = packed_laws(asm), packed_forcing(asm, road)
    if laws is None:
        why.append(f"no compiled kernel for the law of {_uncompiled_laws(asm)}")
        return None
    if forcing is None:
        why.append(f"the road input {type(road).__name__} has no compiled form")
        return None
    passengers = None
    if energy is not None:
        from hiirs.simulation.energy_compiled import packed_energy

        passengers = packed_energy(energy)
        if passengers is None:
            why.append("a nonlinear law has no compiled dissipation for the energy quadratures")
            return None
    form = compiled.CompiledForm((kernels.laws_on_s_pointer, *laws), forcing, passengers)
    try:
        return compiled.radau_compiled(split_assembly(asm, road), form, t_span, z0, t_eval, rtol=rtol, atol=atol,
                                       max_step=max_step, bounds=bounds, progress=progress)
    except compiled.PivotFallback as exc:
        why.append(str(exc))
        return None
