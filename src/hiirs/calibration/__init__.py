"""Calibration of unstated parameters to target results, and sensitivity studies."""

from hiirs.calibration.fit import CalibrationResult, calibrate
from hiirs.calibration.parameters import PARAMETERS, Parameter, parameter, parameter_overrides
from hiirs.calibration.targets import Target, modes_target, power_target, target_from_json

__all__ = [
    "PARAMETERS", "CalibrationResult", "Parameter", "Target", "calibrate", "modes_target",
    "parameter", "parameter_overrides", "power_target", "target_from_json",
]
