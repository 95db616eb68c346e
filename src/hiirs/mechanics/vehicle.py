"""A vehicle as data: a rigid body with declared degrees of freedom on struts.

Coordinates: ``x`` forward and ``y`` to the left of the body's centre of gravity (m),
``z`` up. The body moves by heave ``z_b`` (m, up), roll ``θ`` and pitch ``φ`` (rad), each
only if the body declares it; the body point above ``(x, y)`` rises by

``z(x, y) = z_b − y θ − x φ``

(roll positive lowers the left side, pitch positive lowers the nose). Each strut joins
the body at its ``(x, y)`` to an unsprung mass (its wheel, DOF ``y_w``, up) standing on
the road through its tyre; the strut compresses by ``y_w − z(x, y)``. Every kinematic row
(strut compression per DOF) follows from this geometry, and so do the matrices

``M = diag(m_w…, m_b, I_θ, I_φ)``, ``K = Σ k_s g gᵀ + Σ k_t e_w e_wᵀ``, ``C`` likewise,

``K_r = k_t`` and ``C_r = c_t`` on each wheel's row and its own road input (named after
the strut). A quarter car (heave only, one strut), the paper's half car (heave and roll,
two struts) and a full car (heave, roll, pitch, four struts, anti-roll bars) are all
built this way. An anti-roll bar of stiffness ``k`` between struts ``a`` and ``b`` adds
``k (g_a − g_b)(g_a − g_b)ᵀ`` to ``K``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.errors import ArgumentError, ConfigError
from hiirs.numerics.arrays import check_positive
from hiirs.mechanics.model import Cylinder, MechanicalModel, body_point_coefficients

__all__ = ["Strut", "RigidBody", "AntiRollBar", "Vehicle", "vehicle_model", "BODY_ROLES"]

#: Body degrees of freedom a vehicle may declare, in the order they appear among the DOFs.
BODY_ROLES = ("heave", "roll", "pitch")


@dataclass(frozen=True)
class Strut:
    """One corner of the vehicle: where it joins the body, its wheel, spring and tyre.

    Parameters
    ----------
    name : str
        Strut name; also the name of its road input and of the cylinder it may carry.
    wheel_dof : str
        Name of the wheel's vertical displacement DOF.
    x, y : float
        Position on the body from the centre of gravity in m (x forward, y left).
    unsprung_mass : float
        Wheel mass in kg.
    spring_stiffness : float
        Mechanical spring in N/m (zero allowed).
    damper : float
        Passive damper in N·s/m (zero allowed: the damping may be hydraulic).
    tyre_stiffness : float
        Tyre radial stiffness in N/m.
    tyre_damping : float
        Tyre damping in N·s/m (zero allowed).
    """

    name: str
    wheel_dof: str
    x: float
    y: float
    unsprung_mass: float
    spring_stiffness: float
    damper: float
    tyre_stiffness: float
    tyre_damping: float

    def __post_init__(self) -> None:
        for label in ("name", "wheel_dof"):
            v = getattr(self, label)
            if not isinstance(v, str) or not v:
                raise ConfigError(f"strut.{label}", v, "a non-empty string")
        for label in ("x", "y"):
            v = getattr(self, label)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v):
                raise ConfigError(f"strut {self.name}.{label}", v, "a finite position in m")
            object.__setattr__(self, label, float(v))
        check_positive(f"strut {self.name}", "unsprung_mass", self.unsprung_mass)
        check_positive(f"strut {self.name}", "spring_stiffness", self.spring_stiffness, allow_zero=True)
        check_positive(f"strut {self.name}", "damper", self.damper, allow_zero=True)
        check_positive(f"strut {self.name}", "tyre_stiffness", self.tyre_stiffness)
        check_positive(f"strut {self.name}", "tyre_damping", self.tyre_damping, allow_zero=True)


@dataclass(frozen=True)
class RigidBody:
    """The sprung body and the degrees of freedom it declares.

    Parameters
    ----------
    mass : float
        Sprung mass in kg.
    dofs : tuple of (str, str)
        ``(role, DOF name)`` pairs, roles from :data:`BODY_ROLES`, each at most once, in
        the order they appear among the DOFs (``(("heave", "y_b"), ("roll", "theta"))``).
    roll_inertia : float
        Moment of inertia about the roll axis in kg·m² (used when roll is declared).
    pitch_inertia : float
        Moment of inertia about the pitch axis in kg·m² (used when pitch is declared).
    """

    mass: float
    dofs: tuple[tuple[str, str], ...]
    roll_inertia: float
    pitch_inertia: float

    def __post_init__(self) -> None:
        check_positive("vehicle", "sprung_mass", self.mass)
        object.__setattr__(self, "dofs", tuple((str(r), str(n)) for r, n in self.dofs))
        roles = [r for r, _ in self.dofs]
        if "heave" not in roles:
            raise ConfigError("vehicle.dofs", roles, "a body that declares heave")
        for r in roles:
            if r not in BODY_ROLES or roles.count(r) > 1:
                raise ConfigError("vehicle.dofs", roles, f"each of {list(BODY_ROLES)} at most once")
        for role, label in (("roll", "roll_inertia"), ("pitch", "pitch_inertia")):
            if role in roles:
                check_positive("vehicle", label, getattr(self, label))

    def inertia(self, role: str) -> float:
        """Mass (heave) or moment of inertia (roll, pitch) of a declared DOF.

        Parameters
        ----------
        role : str
            One of :data:`BODY_ROLES`.

        Returns
        -------
        float
            In kg or kg·m².
        """
        return {"heave": self.mass, "roll": self.roll_inertia, "pitch": self.pitch_inertia}[role]


@dataclass(frozen=True)
class AntiRollBar:
    """A torsion bar between the struts of one axle.

    It resists the difference of the two struts' compressions, ``F = k (c_a − c_b)``
    on strut ``a`` and the opposite on ``b`` (``k`` referred to the wheel travel: a bar
    of torsional stiffness ``k_φ`` on a track ``t`` has ``k = k_φ / t²``).

    Parameters
    ----------
    name : str
        Bar name (``"front"``).
    strut_a, strut_b : str
        The two struts it joins.
    stiffness : float
        ``k`` in N/m (zero allowed: no bar).
    """

    name: str
    strut_a: str
    strut_b: str
    stiffness: float

    def __post_init__(self) -> None:
        check_positive(f"anti-roll bar {self.name}", "stiffness", self.stiffness, allow_zero=True)
        if self.strut_a == self.strut_b:
            raise ConfigError(f"anti-roll bar {self.name}.strut_b", self.strut_b, "a strut other than strut_a")


@dataclass(frozen=True)
class Vehicle:
    """A rigid body on struts, optionally with anti-roll bars.

    Parameters
    ----------
    body : RigidBody
    struts : tuple of Strut
        At least one; names and wheel DOFs unique.
    anti_roll_bars : tuple of AntiRollBar
        Bars between pairs of struts (``()`` for none).

    Raises
    ------
    ConfigError
        On duplicate names, or a strut position that the body cannot carry (a lateral
        offset on a body without roll, a longitudinal one without pitch).
    """

    body: RigidBody
    struts: tuple[Strut, ...]
    anti_roll_bars: tuple[AntiRollBar, ...]

    def __post_init__(self) -> None:
        object.__setattr__(self, "struts", tuple(self.struts))
        object.__setattr__(self, "anti_roll_bars", tuple(self.anti_roll_bars))
        if not self.struts:
            raise ConfigError("vehicle.struts", (), "at least one strut")
        names = [s.name for s in self.struts]
        dofs = [s.wheel_dof for s in self.struts] + [n for _, n in self.body.dofs]
        if len(set(names)) != len(names):
            raise ConfigError("vehicle.struts", names, "unique strut names")
        if len(set(dofs)) != len(dofs):
            raise ConfigError("vehicle.dofs", dofs, "unique DOF names")
        roles = {r for r, _ in self.body.dofs}
        for s in self.struts:
            if s.y != 0 and "roll" not in roles:
                raise ConfigError(f"strut {s.name}.y", s.y, "0 (the body declares no roll)")
            if s.x != 0 and "pitch" not in roles:
                raise ConfigError(f"strut {s.name}.x", s.x, "0 (the body declares no pitch)")
        for bar in self.anti_roll_bars:
            for end in (bar.strut_a, bar.strut_b):
                if end not in names:
                    raise ConfigError(f"anti-roll bar {bar.name}", end, f"a strut, one of {names}")

    @property
    def dof_names(self) -> tuple[str, ...]:
        """Wheel DOFs (strut order), then the body's."""
        return tuple(s.wheel_dof for s in self.struts) + tuple(n for _, n in self.body.dofs)

    def compression_row(self, k: int) -> np.ndarray:
        """Compression of strut ``k`` per DOF: its wheel minus the body point above it.

        Parameters
        ----------
        k : int
            Index in :attr:`struts`.

        Returns
        -------
        numpy.ndarray, shape (n,)
        """
        s = self.struts[k]
        nw = len(self.struts)
        row = np.zeros(nw + len(self.body.dofs))
        coef = body_point_coefficients(s.x, s.y)
        for j, (role, _) in enumerate(self.body.dofs):
            row[nw + j] = -coef[role]
        row[k] = 1.0
        return row


def vehicle_model(vehicle: Vehicle) -> MechanicalModel:
    """The linear mechanical model of a vehicle (matrices from its geometry).

    Parameters
    ----------
    vehicle : Vehicle

    Returns
    -------
    MechanicalModel
        DOFs :attr:`Vehicle.dof_names`, one road input per strut (named after it), one
        cylinder row per strut (named after it), DOF roles ``wheel`` and the body's.
    """
    if not isinstance(vehicle, Vehicle):
        raise ArgumentError(f"vehicle: got {type(vehicle).__name__}, expected a hiirs Vehicle")
    struts = vehicle.struts
    nw = len(struts)
    n = nw + len(vehicle.body.dofs)
    m = np.diag([s.unsprung_mass for s in struts]
                + [vehicle.body.inertia(r) for r, _ in vehicle.body.dofs]).astype(float)
    rows = [vehicle.compression_row(k) for k in range(nw)]
    k = np.zeros((n, n))
    c = np.zeros((n, n))
    for s, g in zip(struts, rows):
        k = k + s.spring_stiffness * np.outer(g, g)
        c = c + s.damper * np.outer(g, g)
    index = {s.name: j for j, s in enumerate(struts)}
    for bar in vehicle.anti_roll_bars:
        d = rows[index[bar.strut_a]] - rows[index[bar.strut_b]]
        k = k + bar.stiffness * np.outer(d, d)
    kr = np.zeros((n, nw))
    cr = np.zeros((n, nw))
    for j, s in enumerate(struts):
        k[j, j] += s.tyre_stiffness
        c[j, j] += s.tyre_damping
        kr[j, j] = s.tyre_stiffness
        cr[j, j] = s.tyre_damping
    cylinders = tuple(Cylinder(s.name, g) for s, g in zip(struts, rows))
    roles = tuple(("wheel", s.wheel_dof) for s in struts) + vehicle.body.dofs
    return MechanicalModel(vehicle.dof_names, m, c, k, kr, cr, tuple(s.name for s in struts),
                           cylinders, roles, tuple((s.x, s.y) for s in struts))
