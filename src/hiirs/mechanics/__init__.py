"""Linear mechanical models: general M, C, K with road inputs and cylinder kinematics."""

from hiirs.mechanics.halfcar import HALF_CAR_DOFS, HalfCar, WheelStation, half_car_model, traditional_half_car
from hiirs.mechanics.model import DOF_ROLES, Cylinder, MechanicalModel, StateSpace
from hiirs.mechanics.vehicle import BODY_ROLES, AntiRollBar, RigidBody, Strut, Vehicle, vehicle_model

__all__ = [
    "AntiRollBar",
    "BODY_ROLES",
    "DOF_ROLES",
    "RigidBody",
    "Strut",
    "Vehicle",
    "vehicle_model",
    "HALF_CAR_DOFS",
    "Cylinder",
    "HalfCar",
    "MechanicalModel",
    "StateSpace",
    "WheelStation",
    "half_car_model",
    "traditional_half_car",
]
