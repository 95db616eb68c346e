"""Steady cornering: the static stiffness of a coupled system and its roll gradient.

In steady cornering at lateral acceleration ``a_y`` the body feels the roll moment
``M a_y h`` (``h``: height of the centre of gravity above the roll axis). The static
response is ``K_s θ = M g h`` per g of lateral acceleration, with ``K_s`` the static
stiffness of the coupled system: the limit ``s → 0⁺`` of ``B(s)`` (Eq. 10). In it a
hydraulic circuit counts with the stiffness of its gas (an accumulator's ``A²/C`` on the
flows that must go into it) and without the flows that can pass through valves and
motors to other chambers, the piston leakage included (they leak away statically: with
a tight seal over minutes). Near ``s = 0`` on the positive real axis, where nothing is
singular, ``B(s) = K_s + s K_1 + O(s²)``; the limit is extrapolated from ``s0`` and
``s0/10`` (Richardson) and checked against ``s0/100``.

The roll gradient ``θ / a_y`` in degrees per g is the figure an engineer quotes for a
car's roll stiffness (a passenger car on conventional suspension: about 3-7 deg/g).
"""

from __future__ import annotations

import math

import numpy as np

from hiirs.errors import ModelError

__all__ = ["static_stiffness", "quasi_static_stiffness", "roll_gradient", "STANDARD_GRAVITY"]

#: m/s² (ISO 80000-3).
STANDARD_GRAVITY = 9.80665


def static_stiffness(system, s0: float = 1e-6) -> np.ndarray:
    """The static stiffness ``lim_{s→0⁺} B(s)`` of a coupled system, ``(n, n)``.

    Parameters
    ----------
    system : CoupledSystem
        One design.
    s0 : float
        Small positive real point (1/s): ``B`` at ``s0`` and ``s0/10`` extrapolated to 0;
        the extrapolation from ``s0/10`` and ``s0/100`` must agree to 1e-5 relative, or
        the limit is reported as not reached.

    Returns
    -------
    numpy.ndarray
        Real, symmetric part of ``B(s0)`` in N/m, N/rad, N·m/rad.

    Raises
    ------
    ModelError
        If the limit is not reached at ``s0``.
    """
    if not (isinstance(s0, float) and 0 < s0 < 1):
        raise ModelError(f"s0: got {s0!r}, expected a small positive float")
    b = system.dynamic_stiffness(np.array([s0, s0 / 10, s0 / 100], dtype=complex)).real
    first = (10.0 * b[1] - b[0]) / 9.0
    second = (10.0 * b[2] - b[1]) / 9.0
    if float(np.max(np.abs(first - second))) > 1e-5 * float(np.max(np.abs(second))):
        raise ModelError("static_stiffness: B(s) has not settled at s0; give a smaller s0")
    return 0.5 * (first + first.T)


def quasi_static_stiffness(system, duration: float) -> np.ndarray:
    """The stiffness a load held for ``duration`` seconds meets, ``(n, n)``.

    ``Re B(s)`` at ``s = 1/duration`` on the positive real axis, less the mechanical
    inertia and dampers' ``s² M + s C`` (the load is steady; only the circuit's own
    time scales remain): fluid passes valves, motors and piston seals on time scales of
    their own (``R C`` of the circuit), so how stiff a circuit is under a steady load
    depends on how long the load lasts; :func:`static_stiffness` is the limit of an
    infinitely long one.

    Parameters
    ----------
    system : CoupledSystem
        One design.
    duration : float
        Seconds (> 0), e.g. 5 s for a steady turn.

    Returns
    -------
    numpy.ndarray
        Symmetric, real.
    """
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise ModelError(f"duration: got {duration!r}, expected seconds > 0")
    s = 1.0 / float(duration)
    mech = system.mechanics
    k = system.dynamic_stiffness(np.array([s], dtype=complex))[0].real - s * s * mech.mass - s * mech.damping
    return 0.5 * (k + k.T)


def roll_gradient(system, roll_arm: float, duration: float | None) -> float:
    """Body roll angle per g of steady lateral acceleration, in degrees per g.

    Parameters
    ----------
    system : CoupledSystem
        A vehicle with heave and roll DOFs.
    roll_arm : float
        Height of the centre of gravity above the roll axis in m (> 0).
    duration : float or None
        How long the turn lasts in s (:func:`quasi_static_stiffness`); ``None`` for the
        limit of an endless one (:func:`static_stiffness`).

    Returns
    -------
    float
        ``θ / a_y`` in deg/g, from ``K y = f`` with the roll moment ``M g h`` on the
        roll DOF (``M`` the body mass, the heave DOF's mass).
    """
    if not (isinstance(roll_arm, (int, float)) and math.isfinite(roll_arm) and roll_arm > 0):
        raise ModelError(f"roll_arm: got {roll_arm!r}, expected a height in m > 0")
    mech = system.mechanics
    i_heave, i_roll = mech.role_index("heave"), mech.role_index("roll")
    force = np.zeros(mech.n_dof)
    force[i_roll] = mech.mass[i_heave, i_heave] * STANDARD_GRAVITY * roll_arm
    k = static_stiffness(system) if duration is None else quasi_static_stiffness(system, duration)
    y = np.linalg.solve(k, force)
    return float(abs(math.degrees(y[i_roll])))
