"""The full car: body heave, roll and pitch on four struts, with optional anti-roll bars.

Struts ``front_left``, ``front_right``, ``rear_left``, ``rear_right`` at
``x = +a`` (front axle, ``a`` ahead of the centre of gravity) or ``x = −b`` (rear), and
``y = ±t_f`` / ``±t_r`` (half tracks, left positive). Wheel DOFs ``z_<strut>``; body DOFs
``heave``, ``roll``, ``pitch`` (the roles' own names). The kinematic convention is the
body's (:func:`hiirs.mechanics.model.body_point_coefficients`): roll positive lowers the
left side, pitch positive lowers the nose.

The dynamic index of pitch ``I_φ / (M a b)`` is 1 when the front and rear body points
move independently; a full car with index 1, identical left/right inputs and the same
circuit on each axle then responds at each axle exactly as a half car of mass
``M b / L`` (front) or ``M a / L`` (rear) — the test of the builder.
"""

from __future__ import annotations

from dataclasses import dataclass

from hiirs.errors import ConfigError
from hiirs.numerics.arrays import check_positive
from hiirs.mechanics.vehicle import AntiRollBar, RigidBody, Strut, Vehicle

__all__ = ["Corner", "FullCar", "FULL_CAR_STRUTS", "FULL_CAR_BODY", "full_car_vehicle", "AXLES"]

#: Strut names of the full car, front left first.
FULL_CAR_STRUTS = ("front_left", "front_right", "rear_left", "rear_right")
#: Body DOFs of the full car (role, name).
FULL_CAR_BODY = (("heave", "heave"), ("roll", "roll"), ("pitch", "pitch"))
#: The axles and their struts (left, right).
AXLES = {"front": ("front_left", "front_right"), "rear": ("rear_left", "rear_right")}


@dataclass(frozen=True)
class Corner:
    """Wheel, spring, damper and tyre of one corner (SI units).

    Parameters
    ----------
    unsprung_mass : float
        kg.
    spring_stiffness : float
        N/m.
    damper : float
        N·s/m (zero for a purely hydraulic strut).
    tyre_stiffness, tyre_damping : float
        N/m, N·s/m.
    """

    unsprung_mass: float
    spring_stiffness: float
    damper: float
    tyre_stiffness: float
    tyre_damping: float


@dataclass(frozen=True)
class FullCar:
    """Body and corners of a four-wheeled car.

    Parameters
    ----------
    sprung_mass : float
        Body mass M in kg.
    roll_inertia, pitch_inertia : float
        kg·m².
    front_distance, rear_distance : float
        ``a`` and ``b``: distances from the centre of gravity to the front and rear
        axles in m (wheelbase ``L = a + b``).
    front_half_track, rear_half_track : float
        m.
    corners : tuple of Corner
        In the order of :data:`FULL_CAR_STRUTS`.
    front_anti_roll, rear_anti_roll : float
        Anti-roll bar stiffness referred to the wheel travel in N/m (zero for none).
    """

    sprung_mass: float
    roll_inertia: float
    pitch_inertia: float
    front_distance: float
    rear_distance: float
    front_half_track: float
    rear_half_track: float
    corners: tuple[Corner, ...]
    front_anti_roll: float
    rear_anti_roll: float

    def __post_init__(self) -> None:
        for name in ("sprung_mass", "roll_inertia", "pitch_inertia", "front_distance",
                     "rear_distance", "front_half_track", "rear_half_track"):
            check_positive("vehicle", name, getattr(self, name))
        for name in ("front_anti_roll", "rear_anti_roll"):
            check_positive("vehicle", name, getattr(self, name), allow_zero=True)
        object.__setattr__(self, "corners", tuple(self.corners))
        if len(self.corners) != 4:
            raise ConfigError("vehicle.corners", len(self.corners), f"four corners {FULL_CAR_STRUTS}")

    @property
    def wheelbase(self) -> float:
        """``L = a + b`` in m."""
        return self.front_distance + self.rear_distance

    @property
    def dynamic_index(self) -> float:
        """``I_φ / (M a b)`` (1: front and rear decouple)."""
        return self.pitch_inertia / (self.sprung_mass * self.front_distance * self.rear_distance)


def full_car_vehicle(car: FullCar) -> Vehicle:
    """The full car as a :class:`~hiirs.mechanics.vehicle.Vehicle`.

    Parameters
    ----------
    car : FullCar

    Returns
    -------
    Vehicle
        Struts :data:`FULL_CAR_STRUTS`, body DOFs :data:`FULL_CAR_BODY`, an anti-roll bar
        per axle whose stiffness is positive.
    """
    body = RigidBody(car.sprung_mass, FULL_CAR_BODY, car.roll_inertia, car.pitch_inertia)
    pos = {"front_left": (car.front_distance, car.front_half_track),
           "front_right": (car.front_distance, -car.front_half_track),
           "rear_left": (-car.rear_distance, car.rear_half_track),
           "rear_right": (-car.rear_distance, -car.rear_half_track)}
    struts = tuple(Strut(name, f"z_{name}", *pos[name], c.unsprung_mass, c.spring_stiffness, c.damper,
                         c.tyre_stiffness, c.tyre_damping)
                   for name, c in zip(FULL_CAR_STRUTS, car.corners))
    bars = tuple(AntiRollBar(axle, *AXLES[axle], k)
                 for axle, k in (("front", car.front_anti_roll), ("rear", car.rear_anti_roll)) if k > 0)
    return Vehicle(body, struts, bars)
