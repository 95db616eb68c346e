"""Certified nonlinear eigenvalue solver and modal quantities.

``solve_nep`` finds every eigenvalue of ``B(s) v = 0`` in a rectangle and checks
the count against the argument principle; ``find_real_eigenvalues`` brackets
real eigenvalues on an interval (counted on thin boxes, :mod:`hiirs.modal.realcert`);
``modes_from_result`` turns eigenpairs into vibration modes (paper Eq. 40), labelled from
the roles of the DOFs and where each mode's energy sits; ``match_modes`` pairs the modes of
two analyses by shape;
``modal_analysis`` applies them to a coupled system (Tables 2-3) and
``plot_determinant_map`` draws Figure 6.
"""

from __future__ import annotations

import os

from hiirs.modal.certificate import Certificate, WindingResult, winding_number
from hiirs.modal.labels import assign_labels, component_roles, label_mode
from hiirs.modal.modes import Mode, match_modes, modal_assurance, modal_quantities, modes_from_result, normalise_shape
from hiirs.modal.nep import NEPResult, solve_nep
from hiirs.modal.realaxis import RealResult, find_real_eigenvalues
from hiirs.modal.realcert import RealCertificate
from hiirs.modal.region import DEFAULT_MODAL_REGION, Rectangle
from hiirs.modal.evaluator import SystemMatrices
from hiirs.modal.result import ModalAnalysis, RealEigenvalue
from hiirs.modal.singular import SingularPoint, singular_points
from hiirs.modal.solver import modal_analysis

__all__ = [
    "Certificate",
    "DEFAULT_MODAL_REGION",
    "ModalAnalysis",
    "Mode",
    "NEPResult",
    "RealCertificate",
    "RealEigenvalue",
    "RealResult",
    "Rectangle",
    "SingularPoint",
    "SystemMatrices",
    "WindingResult",
    "find_real_eigenvalues",
    "assign_labels",
    "component_roles",
    "label_mode",
    "match_modes",
    "modal_analysis",
    "modal_assurance",
    "modal_quantities",
    "modes_from_result",
    "normalise_shape",
    "plot_determinant_map",
    "singular_points",
    "solve_nep",
    "winding_number",
]


def plot_determinant_map(system, path: str | os.PathLike, region: Rectangle = DEFAULT_MODAL_REGION, *,
                         analysis: ModalAnalysis | None = None, points: int = 240, title: str = "") -> ModalAnalysis:
    """Figure 6 equivalent: write the determinant map with the found roots marked as a PNG.

    Same as :func:`hiirs.modal.figure.plot_determinant_map`, which is imported (with
    matplotlib) only when this function is called.

    Parameters
    ----------
    system : CoupledSystem
        With or without a network.
    path : str or path-like
        PNG file to write (atomically).
    region : Rectangle, optional
        Area of the complex plane plotted, rad/s (default the modal region).
    analysis : ModalAnalysis, optional
        Roots to mark; computed with :func:`modal_analysis` over ``region`` if omitted.
    points : int, optional
        Grid points per axis (default 240).
    title : str, optional
        Figure title (default: the certificate's summary).

    Returns
    -------
    ModalAnalysis
        The analysis whose roots are marked.
    """
    from hiirs.modal.figure import plot_determinant_map as _plot

    return _plot(system, path, region, analysis=analysis, points=points, title=title)
