"""Certified nonlinear eigenvalue solver and modal quantities.

``solve_nep`` finds every eigenvalue of ``B(s) v = 0`` in a rectangle and checks
the count against the argument principle; ``find_real_eigenvalues`` brackets
real eigenvalues on an interval; ``modes_from_result`` turns eigenpairs into
labelled vibration modes (paper Eq. 40).
"""

from hiirs.modal.certificate import Certificate, WindingResult, winding_number
from hiirs.modal.modes import HALF_CAR_DOFS, Mode, label_mode, modal_quantities, modes_from_result, normalise_shape
from hiirs.modal.nep import NEPResult, solve_nep
from hiirs.modal.realaxis import RealResult, find_real_eigenvalues, pipeline_singular_points
from hiirs.modal.region import DEFAULT_MODAL_REGION, Rectangle

__all__ = [
    "Certificate",
    "DEFAULT_MODAL_REGION",
    "HALF_CAR_DOFS",
    "Mode",
    "NEPResult",
    "RealResult",
    "Rectangle",
    "WindingResult",
    "find_real_eigenvalues",
    "label_mode",
    "modal_quantities",
    "modes_from_result",
    "normalise_shape",
    "pipeline_singular_points",
    "solve_nep",
    "winding_number",
]
