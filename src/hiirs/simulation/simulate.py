"""Integrate the coupled system over a road input (any integrator behind one driver).

The road elevation under each wheel is a periodic record (:class:`RoadInput`, from
:func:`hiirs.road.synthesize_wheel_tracks` or samples of
:func:`hiirs.road.synthesize_from_psd`), interpolated by a periodic cubic spline
(``ξ`` and ``ξ̇`` both continuous; the interpolation error of a harmonic ``f`` is about
``(2π f dt)⁴ / 384`` of its amplitude). The physical model's assembled system
(:meth:`hiirs.system.physical.PhysicalModel.assembly`) is integrated by an implicit method with
its exact sparse Jacobian (constant for the linear laws): the line and valve time
constants (tens of µs) make the system stiff. hiirs's Radau IIA and ``solve_ivp``'s
methods are ``OdeSolver``s stepped by one driver (:func:`hiirs.numerics.ode.driver.drive`:
output times, the laws' state limits as terminal bounds, dense output).
"""

from __future__ import annotations

import numbers
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
from scipy import interpolate

from hiirs.errors import ArgumentError, ModelError, expect_type
from hiirs.system.assemble import Assembly
from hiirs.system.physical import PhysicalModel
from hiirs.laws.base import readonly
from hiirs.simulation.energy import EnergyRecord, augment, energy_record, energy_terms
from hiirs.numerics.ode.methods import COMPILED_METHOD, DEFAULT_METHOD, IMPLICIT_METHODS, METHODS, OWN_METHOD
from hiirs.numerics.ode.driver import Bound, drive, scipy_solver
from hiirs.numerics.ode.radau import RadauIIA
from hiirs.numerics.ode.road_kinds import PERIODIC, cubic_table
from hiirs.simulation.split import split_assembly
from hiirs.simulation.split_compiled import compiled_radau

__all__ = ["RoadInput", "Simulation", "simulate", "IMPLICIT_METHODS", "METHODS", "DEFAULT_METHOD"]




@dataclass(frozen=True, eq=False)
class RoadInput:
    """A periodic road record under each wheel, evaluable at any time.

    Parameters
    ----------
    dt : float
        Sample interval in s.
    elevation : numpy.ndarray
        ``(N, r)`` samples ``ξ(k dt)``, m; the record repeats with period ``N dt``.
    """

    dt: float
    elevation: np.ndarray

    def __post_init__(self) -> None:
        expect_type(self.dt, numbers.Real, "dt", "a sample step in s")
        z = np.asarray(self.elevation, dtype=np.float64)
        if z.ndim != 2 or z.shape[0] < 4 or not np.all(np.isfinite(z)) or not self.dt > 0:
            raise ModelError("road input: expected finite samples of shape (N >= 4, r) and dt > 0")
        object.__setattr__(self, "elevation", readonly(z))
        t = self.dt * np.arange(z.shape[0] + 1)
        spline = interpolate.CubicSpline(t, np.vstack([z, z[:1]]), bc_type="periodic", axis=0)
        # the integrator asks a few times at once: the interval's polynomial coefficients of
        # [ξ, ξ̇] (highest power first, local variable t − k dt), evaluated by Horner's rule
        object.__setattr__(self, "_coef", cubic_table(spline.c))  # (N, 4, 2r)

    @classmethod
    def from_tracks(cls, tracks: object) -> RoadInput:
        """From :class:`hiirs.road.wheels.WheelTracks` (columns in its wheel order).

        Parameters
        ----------
        tracks : WheelTracks
            The wheel records.

        Returns
        -------
        RoadInput
        """
        return cls(float(tracks.dt), tracks.elevation)

    @property
    def n_wheels(self) -> int:
        """Number of wheels (columns of ``elevation``)."""
        return self.elevation.shape[1]

    @property
    def period(self) -> float:
        """``N dt`` in s."""
        return self.elevation.shape[0] * self.dt

    def compiled_forcing(self) -> tuple[np.ndarray, np.ndarray]:
        """The compiled loop's form of the input (:mod:`hiirs.numerics.ode.road_kinds`).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            ``[PERIODIC, period, dt]`` and the coefficients ``(N, 4, 2r)``.
        """
        return np.array([PERIODIC, self.period, self.dt]), self._coef

    def __call__(self, t: np.ndarray) -> np.ndarray:
        """``u = [ξ, ξ̇]`` at times ``t`` (any real times: the record is periodic).

        Parameters
        ----------
        t : float or array_like
            Times in s.

        Returns
        -------
        numpy.ndarray
            ``(2 r,)`` for a scalar ``t``, ``(2 r, nt)`` for an array.
        """
        if np.ndim(t) == 0:
            tt = float(t) % self.period
            k = min(int(tt / self.dt), self._coef.shape[0] - 1)
            x = tt - k * self.dt
            c = self._coef[k]
            return ((c[0] * x + c[1]) * x + c[2]) * x + c[3]
        if np.size(t) == 1 and np.ndim(t) == 1:          # the integrator's single point
            return self(t[0])[:, None]
        tt = np.mod(np.asarray(t, dtype=np.float64), self.period)
        k = np.minimum((tt / self.dt).astype(np.intp), self._coef.shape[0] - 1)
        # the cubic on each knot interval, [x³, x², x, 1] times its coefficients (4, 2r)
        powers = (tt - k * self.dt)[..., None, None] ** _POWERS       # (..., 1, 4)
        u = (powers @ self._coef[k])[..., 0, :]
        return u.T if u.ndim == 2 else np.moveaxis(u, -1, 0)


#: the powers of a knot interval's cubic, highest first (the order of RoadInput's coefficients)
_POWERS = np.array([3.0, 2.0, 1.0, 0.0])


@dataclass(frozen=True, eq=False)
class Simulation:
    """A simulated response (read-only arrays, samples first).

    Parameters
    ----------
    t : numpy.ndarray
        ``(nt,)`` s.
    dof_names, node_names, branch_names, shunt_names, motor_names : tuple of str
    displacement, velocity, acceleration : numpy.ndarray
        ``(nt, n_dof)`` (m, m/s, m/s² or rad, …).
    node_pressure : numpy.ndarray
        ``(nt, n_node)`` Pa (deviations for the linear laws).
    branch_flow : numpy.ndarray
        ``(nt, n_branch)`` flow entering each branch at its inlet, m³/s.
    shunt_flow : numpy.ndarray
        ``(nt, n_shunt)`` m³/s drawn by each shunt.
    electrical_power : numpy.ndarray
        ``(nt, n_motor)`` W delivered to each motor's load (the branches in ``motor_names``).
    motor_speed : numpy.ndarray
        ``(nt, n_motor)`` shaft speed of each motor, rad/s (positive in the forward direction).
    n_rhs, n_jac : int
        Right-hand side and Jacobian evaluations (``RadauIIA``: columns, as
        :class:`~hiirs.numerics.ode.radau.RadauRun` counts them).
    wall_time : float
        s spent in the integrator.
    energy : EnergyRecord or None
        Cumulative and stored energies (``simulate(..., energy=True)``; its
        ``balance()`` is the energy balance of :mod:`hiirs.simulation.energy`).
    engine : str
        The integrator that ran: the method asked for, or ``"RadauIIA"`` where
        ``"RadauIIA-numba"`` fell back to the numpy path.
    fallback : str
        Why the compiled engine did not run when it was asked for (empty otherwise).
    """

    t: np.ndarray
    dof_names: tuple[str, ...]
    node_names: tuple[str, ...]
    branch_names: tuple[str, ...]
    shunt_names: tuple[str, ...]
    motor_names: tuple[str, ...]
    displacement: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray
    node_pressure: np.ndarray
    branch_flow: np.ndarray
    shunt_flow: np.ndarray
    electrical_power: np.ndarray
    motor_speed: np.ndarray
    n_rhs: int
    n_jac: int
    wall_time: float
    energy: EnergyRecord | None = None
    engine: str = ""
    fallback: str = ""


def _bounds(asm: Assembly) -> tuple[list[Bound], list[str]]:
    """Every nonlinear law's state limits as terminal bounds, with their messages."""
    bounds, messages = [], []
    for sl in asm.nonlinear:
        for lim in sl.law.limits:
            k = sl.states.start + lim.state
            for bound, msg in ((lim.low, lim.message_low), (lim.high, lim.message_high)):
                bounds.append(Bound(k, float(bound)))
                messages.append(msg)
    return bounds, messages


def _outputs(asm: Assembly, t: np.ndarray, z: np.ndarray, road: RoadInput, stats: tuple) -> Simulation:
    n = asm.n_dof
    net = asm.system.network
    acc = asm.derivative(z, road(t), rows=slice(n, 2 * n))         # the accelerations' rows of ż
    ps = asm.pressure_slice
    p = z[ps]
    flows = {"branch": [], "shunt": []}
    motors, power, speed = [], [], []
    for sl in asm.slots:
        x = z[sl.states]
        pn = p[sl.nodes]
        if sl.law.is_linear:
            q0 = sl.law.c[0] @ (x - sl.law.x0[:, None]) + sl.law.d[0] @ (pn - asm.reference_pressure)
        else:
            q0 = np.asarray(sl.law.evaluate(pn, x)[0])[0]          # every sample at once
        flows[sl.kind].append(q0)
        if hasattr(sl.law, "electrical_power"):
            motors.append(sl.name)
            speed.append(sl.law.speed(pn.T - asm.reference_pressure, x.T))
            power.append(sl.law.electrical_power(speed[-1]))
    stack = lambda rows: readonly(np.array(rows).T if rows else np.zeros((t.size, 0)))  # noqa: E731
    mech = asm.system.mechanics
    return Simulation(readonly(t), mech.dof_names, net.all_nodes, tuple(b.name for b in net.branches),
                      tuple(s.name for s in net.shunts), tuple(motors), readonly(z[:n].T), readonly(z[n:2 * n].T),
                      readonly(acc.T), readonly(p.T), stack(flows["branch"]), stack(flows["shunt"]),
                      stack(power), stack(speed), *stats)


def _solver(method: str, asm: Assembly, road, fun, jac, passengers, t_span: tuple[float, float], z0: np.ndarray,
            *, rtol: float, atol: np.ndarray, max_step: float, progress):
    """The integrator of ``method`` on the assembled system (an ``OdeSolver``, for :func:`drive`).

    ``RadauIIA`` takes the semilinear form (the linear laws' matrix, the road's forcing and
    the nonlinear laws on their states), the energy quadratures riding along as
    ``passengers``; ``solve_ivp``'s methods take ``fun`` (which reports ``progress``) and,
    the implicit ones, ``jac``.
    """
    if method in (OWN_METHOD, COMPILED_METHOD):
        return RadauIIA(split_assembly(asm, road), passengers, t_span[0], z0, t_span[1], rtol=rtol, atol=atol,
                        max_step=max_step, progress=progress)
    return scipy_solver(method, fun, t_span[0], z0, t_span[1], rtol=rtol, atol=atol, max_step=max_step, jac=jac)


def simulate(model: PhysicalModel, road: RoadInput, t_span: tuple[float, float], t_eval: np.ndarray, *,
             method: str = DEFAULT_METHOD, rtol: float = 1e-6, atol: float = 1e-6,
             max_step: float = np.inf, progress: Callable[[float], None] | None = None,
             energy: bool = False, initial_state: np.ndarray | None = None) -> Simulation:
    """Simulate the physical model from its operating point.

    Parameters
    ----------
    model : PhysicalModel
        The coupled system with its chambers' oil and its laws, linear or nonlinear about a
        charge pressure (as built by :func:`hiirs.config.build_model`).
    road : RoadInput or any input of :mod:`hiirs.simulation.inputs`
        Road elevation under each wheel, columns in ``mechanics.road_names`` order:
        an object with ``n_wheels`` and ``road(t) -> [ξ, ξ̇]`` (as :meth:`RoadInput.__call__`).
    t_span : tuple of float
        ``(t0, t1)`` in s (any real times; the road record is periodic).
    t_eval : array_like
        Output times within ``t_span``.
    method : str
        ``"RadauIIA"`` (the default: :class:`hiirs.numerics.ode.radau.RadauIIA`, Radau IIA on
        the Jacobian's constant part and its nonlinear block), ``"RadauIIA-numba"`` (the
        same with its step loop compiled, :mod:`hiirs.numerics.ode.compiled`, energy
        quadratures included, where numba is installed and every law and the road input
        have a compiled form; else the former), or a
        ``solve_ivp`` method: ``"Radau"``, ``"BDF"``, ``"LSODA"`` (given the exact Jacobian) or an explicit
        one (``"RK45"``, ``"DOP853"``).
    rtol : float
        Relative tolerance.
    atol : float
        Absolute tolerance relative to each state's typical magnitude (1 cm, 0.1 m/s,
        0.1 MPa, and each law's state scale).
    max_step : float
        Largest step in s (> 0; ``inf``: no limit).
    progress : callable, optional
        Called with the time of every right-hand-side evaluation (not monotonic: the
        integrator also evaluates trial stages; a progress display keeps the largest).
    energy : bool
        Also integrate every dissipation and the road work with the states (quadrature
        states) and record the stored energies: ``Simulation.energy``.
    initial_state : array_like, optional
        ``(n_z,)`` state at ``t0`` (default :attr:`PhysicalModel.initial_state
        <hiirs.system.physical.PhysicalModel.initial_state>`: the static operating point of
        the charged circuit, or rest for the linear laws); ``model.assembly().z0`` is the
        uniform state, every node at the charge pressure.

    Returns
    -------
    Simulation

    Raises
    ------
    ModelError
        When an accumulator empties or bottoms (the message names it and the time), or
        when the integration fails.
    """
    import time

    expect_type(model, PhysicalModel, "model", "a PhysicalModel (hiirs.build_model(cfg))")
    if not (callable(road) and hasattr(road, "n_wheels")):
        raise ArgumentError(f"road: got {type(road).__name__}, expected a road input (hiirs.RoadInput, a "
                            "synthesised road, a sine, a bump or a CSV input)")
    expect_type(t_span, (tuple, list, np.ndarray), "t_span", "a pair (t0, t1) in s")
    expect_type(energy, bool, "energy", "True or False")
    asm = model.assembly()
    n_wheels = len(model.system.mechanics.road_names)
    if road.n_wheels != n_wheels:
        raise ModelError(f"road input has {road.n_wheels} wheels, the system {n_wheels}")
    if method not in METHODS:
        raise ModelError(f"method: {method!r}, expected one of {', '.join(METHODS)}")
    t_eval = np.asarray(t_eval, dtype=np.float64)
    bounds, messages = _bounds(asm)
    jac = None
    if method in IMPLICIT_METHODS:
        if asm.nonlinear:
            jac = (lambda t, z: asm.jacobian(z).toarray()) if method == "LSODA" else (lambda t, z: asm.jacobian(z))
        else:
            const = asm.jacobian(asm.z0)
            jac = (lambda t, z, m=const.toarray(): m) if method == "LSODA" else const

    def rhs(t, z):
        if progress is not None:
            progress(t)
        return asm.derivative(z, road(t))

    fun, z0, scale = rhs, asm.z0, asm.scale
    if energy:
        terms = energy_terms(asm)
        fun, jac, z0, scale = augment(terms, rhs, jac, road)
    if initial_state is None:
        initial_state = model.initial_state
    if initial_state is not None:
        given = np.asarray(initial_state, dtype=np.float64)
        if given.shape != asm.z0.shape or not np.all(np.isfinite(given)):
            raise ModelError(f"initial_state: shape {given.shape}, expected finite values of shape {asm.z0.shape}")
        z0 = np.concatenate([given, np.asarray(z0)[asm.z0.size:]])
    passengers = (lambda t, zz: terms.rates(zz, road(t))) if energy else None
    start = time.perf_counter()
    # RadauIIA-numba: the compiled loop where it applies (else None: the numpy path)
    why: list[str] = []
    try:
        compiled = compiled_radau(asm, road, t_span, z0, t_eval, rtol=rtol, atol=atol * scale, max_step=max_step,
                                  bounds=bounds, progress=progress, energy=terms if energy else None,
                                  why=why) if method == COMPILED_METHOD else None
        run = compiled if compiled is not None else drive(
            _solver(method, asm, road, fun, jac, passengers, t_span, z0, rtol=rtol, atol=atol * scale,
                    max_step=max_step, progress=progress), t_eval, bounds)
    except RuntimeError as exc:                  # a step below the rounding limit, a right-hand side not finite
        raise ModelError(f"time integration failed: {exc}") from None
    wall = time.perf_counter() - start
    if run.event is not None:
        raise ModelError(f"{messages[run.event]} at t = {run.t_event:.6g} s")
    t_out, y_out = run.t, run.y
    # the compiled loop counts as RadauRun does, the driver as OdeSolver does
    n_rhs, n_jac = (run.n_rhs, run.n_jac) if compiled is not None else (run.nfev, run.njev)
    sim = _outputs(asm, t_out, y_out[:asm.z0.size], road, (int(n_rhs), int(n_jac), wall))
    sim = replace(sim, engine=OWN_METHOD if why else method, fallback="; ".join(why))
    return replace(sim, energy=energy_record(terms, t_out, y_out, road)) if energy else sim
