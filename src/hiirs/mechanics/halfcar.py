"""The 4-DOF half car of the paper (Eq. 2 with erratum 1) and its traditional counterpart.

Degrees of freedom ``y = [y_wl, y_wr, y_b, θ]`` (wheel displacements, body bounce, roll
angle), all positive upwards; θ positive raises the left side (compression of the left
cylinder ``y_wl − y_b + b_l θ``, of the right one ``y_wr − y_b − b_r θ``, Eq. 5).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from hiirs.elements.base import check_positive
from hiirs.mechanics.model import Cylinder, MechanicalModel

__all__ = ["HALF_CAR_DOFS", "WheelStation", "HalfCar", "half_car_model", "traditional_half_car"]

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


def _suspension_matrix(kl: float, kr: float, bl: float, br: float) -> np.ndarray:
    """Stiffness (or damping) of the two struts in the DOF coordinates."""
    gl = np.array([1.0, 0.0, -1.0, bl])
    gr = np.array([0.0, 1.0, -1.0, -br])
    return kl * np.outer(gl, gl) + kr * np.outer(gr, gr)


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
    lf, rt = car.left, car.right
    m = np.diag([lf.unsprung_mass, rt.unsprung_mass, car.sprung_mass, car.roll_inertia])
    k = _suspension_matrix(lf.spring_stiffness, rt.spring_stiffness, lf.half_track, rt.half_track)
    k[0, 0] += lf.tyre_stiffness
    k[1, 1] += rt.tyre_stiffness
    c = _suspension_matrix(lf.damper, rt.damper, lf.half_track, rt.half_track)
    c[0, 0] += lf.tyre_damping
    c[1, 1] += rt.tyre_damping
    kr = np.zeros((4, 2))
    kr[0, 0], kr[1, 1] = lf.tyre_stiffness, rt.tyre_stiffness
    cr = np.zeros((4, 2))
    cr[0, 0], cr[1, 1] = lf.tyre_damping, rt.tyre_damping
    cyl = (Cylinder("left", [1.0, 0.0, -1.0, lf.half_track]),
           Cylinder("right", [0.0, 1.0, -1.0, -rt.half_track]))
    return MechanicalModel(HALF_CAR_DOFS, m, c, k, kr, cr, ("left", "right"), cyl)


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
