"""The integrators the simulator offers, by name (no imports: the command line lists them)."""

__all__ = ["OWN_METHOD", "COMPILED_METHOD", "IMPLICIT_METHODS", "METHODS", "DEFAULT_METHOD"]

#: Radau IIA on the Jacobian's split form (:mod:`hiirs.numerics.ode.radau`)
OWN_METHOD = "RadauIIA"
#: the same method with the step loop compiled (numba; :mod:`hiirs.numerics.ode.compiled`),
#: the numpy path where it does not apply (no numba, laws without kernels, another road input)
COMPILED_METHOD = "RadauIIA-numba"
#: methods given the Jacobian: the simulator's own and ``solve_ivp``'s
IMPLICIT_METHODS = (OWN_METHOD, COMPILED_METHOD, "Radau", "BDF", "LSODA")
#: every method :func:`hiirs.simulation.simulate.simulate` takes (the others are explicit)
METHODS = IMPLICIT_METHODS + ("RK45", "DOP853")
#: the fastest on the physical circuit (``bench/bench_timedomain.py``)
DEFAULT_METHOD = OWN_METHOD
