"""Linear mechanical models: general M, C, K with road inputs and cylinder kinematics."""

from hiirs.mechanics.halfcar import HALF_CAR_DOFS, HalfCar, WheelStation, half_car_model, traditional_half_car
from hiirs.mechanics.model import Cylinder, MechanicalModel, StateSpace

__all__ = [
    "HALF_CAR_DOFS",
    "Cylinder",
    "HalfCar",
    "MechanicalModel",
    "StateSpace",
    "WheelStation",
    "half_car_model",
    "traditional_half_car",
]
