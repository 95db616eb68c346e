"""The 4-DOF half car of the paper (Eq. 2 with erratum 1) and its traditional counterpart.

Degrees of freedom ``y = [y_wl, y_wr, y_b, θ]`` (wheel displacements, body bounce, roll
angle), displacements positive upwards; θ positive lowers the left side (compression of
the left cylinder ``y_wl − y_b + b_l θ``, of the right one ``y_wr − y_b − b_r θ``, Eq. 5).
Built as a :class:`~hiirs.mechanics.vehicle.Vehicle` from its geometry (the left strut
at ``y = +b_l``, the right at ``y = −b_r``). This module and the presets are the only
places that name the half car's DOFs and struts.
"""

from __future__ import annotations

from dataclasses import dataclass, replace


from hiirs.numerics.arrays import check_positive
from hiirs.mechanics.model import MechanicalModel
from hiirs.mechanics.vehicle import RigidBody, Strut, Vehicle, vehicle_model

__all__ = ["HALF_CAR_DOFS", "HALF_CAR_BODY", "HALF_CAR_STRUTS", "WheelStation", "HalfCar",
           "half_car_vehicle", "half_car_model", "traditional_half_car"]

HALF_CAR_DOFS = ("y_wl", "y_wr", "y_b", "theta")


@dataclass(frozen=True)
class WheelStation:
    """One side of the half car.

    Parameters
    ----------
    unsprung_mass : float
        Wheel mass in kg.
    spring_stiffness : float
        Mechanical suspension spring in N/m.
    damper : float
        Passive suspension damper in N·s/m (zero for the HIIRS car: the damping is hydraulic).
    tyre_stiffness : float
        Tyre radial stiffness in N/m.
    tyre_damping : float
        Tyre damping in N·s/m.
    half_track : float
        Lateral distance from the body centre of gravity to the strut in m.
    """

    unsprung_mass: float
    spring_stiffness: float
    damper: float
    tyre_stiffness: float
    tyre_damping: float
    half_track: float

    def __post_init__(self) -> None:
        check_positive("wheel", "unsprung_mass", self.unsprung_mass)
        check_positive("wheel", "spring_stiffness", self.spring_stiffness, allow_zero=True)
        check_positive("wheel", "damper", self.damper, allow_zero=True)
        check_positive("wheel", "tyre_stiffness", self.tyre_stiffness)
        check_positive("wheel", "tyre_damping", self.tyre_damping, allow_zero=True)
        check_positive("wheel", "half_track", self.half_track)


@dataclass(frozen=True)
class HalfCar:
    """Half car: body (bounce and roll) on two wheel stations.

    Parameters
    ----------
    sprung_mass : float
        Body mass in kg.
    roll_inertia : float
        Body moment of inertia about the roll axis in kg·m².
    left, right : WheelStation
    """

    sprung_mass: float
    roll_inertia: float
    left: WheelStation
    right: WheelStation

    def __post_init__(self) -> None:
        check_positive("vehicle", "sprung_mass", self.sprung_mass)
        check_positive("vehicle", "roll_inertia", self.roll_inertia)


#: The half car's body DOFs and the names of its two struts (and road inputs).
HALF_CAR_BODY = (("heave", "y_b"), ("roll", "theta"))
HALF_CAR_STRUTS = ("left", "right")


def half_car_vehicle(car: HalfCar) -> Vehicle:
    """The half car as a :class:`~hiirs.mechanics.vehicle.Vehicle` (geometry from the half tracks).

    Parameters
    ----------
    car : HalfCar

    Returns
    -------
    Vehicle
        Body with heave ``y_b`` and roll ``theta``; struts ``left`` (wheel ``y_wl``,
        ``y = +b_l``) and ``right`` (``y_wr``, ``y = −b_r``), at ``x = 0``.
    """
    body = RigidBody(car.sprung_mass, HALF_CAR_BODY, car.roll_inertia, 0.0)
    struts = tuple(
        Strut(name, dof, 0.0, sign * w.half_track, w.unsprung_mass, w.spring_stiffness, w.damper,
              w.tyre_stiffness, w.tyre_damping)
        for name, dof, sign, w in (("left", "y_wl", 1.0, car.left), ("right", "y_wr", -1.0, car.right)))
    return Vehicle(body, struts, ())


def half_car_model(car: HalfCar) -> MechanicalModel:
    """Mechanical model of the half car (paper Eq. 2, ``K₂₂ = k_sr + k_tr``).

    Parameters
    ----------
    car : HalfCar

    Returns
    -------
    MechanicalModel
        DOFs ``("y_wl", "y_wr", "y_b", "theta")``, road inputs ``("left", "right")``
        acting through the tyres, cylinders ``"left"`` and ``"right"``.
    """
    return vehicle_model(half_car_vehicle(car))


def traditional_half_car(car: HalfCar, *, spring_stiffness: float, damper: float) -> MechanicalModel:
    """The same car on conventional springs and dampers, no hydraulics (paper Table 6).

    Parameters
    ----------
    car : HalfCar
        Masses, tyres and geometry are kept.
    spring_stiffness : float
        Spring per side in N/m (the paper: 80 kN/m).
    damper : float
        Damper per side in N·s/m (the paper: 4400 N·s/m).

    Returns
    -------
    MechanicalModel
    """
    left = replace(car.left, spring_stiffness=spring_stiffness, damper=damper)
    right = replace(car.right, spring_stiffness=spring_stiffness, damper=damper)
    return half_car_model(replace(car, left=left, right=right))
