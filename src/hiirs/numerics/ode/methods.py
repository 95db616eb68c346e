"""The integrators the simulator offers, by name (no hiirs imports: the command line lists them)."""

import importlib.util

__all__ = ["OWN_METHOD", "COMPILED_METHOD", "IMPLICIT_METHODS", "METHODS", "DEFAULT_METHOD", "default_method"]

#: Radau IIA on the Jacobian's split form (:mod:`hiirs.numerics.ode.radau`)
OWN_METHOD = "RadauIIA"
#: the same method with the step loop compiled (numba; :mod:`hiirs.numerics.ode.compiled`),
#: the numpy path where it does not apply (no numba, laws without kernels, another road input)
COMPILED_METHOD = "RadauIIA-numba"
#: methods given the Jacobian: the simulator's own and ``solve_ivp``'s
IMPLICIT_METHODS = (OWN_METHOD, COMPILED_METHOD, "Radau", "BDF", "LSODA")
#: every method :func:`hiirs.simulation.simulate.simulate` takes (the others are explicit)
METHODS = IMPLICIT_METHODS + ("RK45", "DOP853")
#: the library's default (:func:`hiirs.simulation.simulate.simulate`): the numpy path, the reference
DEFAULT_METHOD = OWN_METHOD


def default_method() -> str:
    """The commands' integrator: ``"RadauIIA-numba"`` where numba is importable, else ``"RadauIIA"``.

    Campaigns, the explorer, ``hiirs simulate`` and ``hiirs validate-linear`` run it unless told
    otherwise (the same steps as the numpy path, compiled; ``bench/bench_compiled.py``).

    Returns
    -------
    str
    """
    return COMPILED_METHOD if importlib.util.find_spec("numba") is not None else OWN_METHOD
