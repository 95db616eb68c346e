"""Kinematics of a cylinder: its compression as a row over the degrees of freedom."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.errors import ModelError

__all__ = ["Cylinder"]


@dataclass(frozen=True, eq=False)
class Cylinder:
    """Kinematics of one cylinder: its compression is ``kinematics · y`` (m).

    Parameters
    ----------
    name : str
        Name of the strut the cylinder sits in.
    kinematics : array_like
        Row of shape ``(n_dof,)`` (or ``(n_design, n_dof)``); compression (wheel towards
        body) is positive.
    """

    name: str
    kinematics: np.ndarray

    def __post_init__(self) -> None:
        k = np.array(self.kinematics, dtype=np.float64)
        if k.ndim not in (1, 2) or not np.all(np.isfinite(k)):
            raise ModelError(f"cylinder {self.name!r}: kinematics must be a finite row (n_dof,) "
                             "or (n_design, n_dof)")
        k.setflags(write=False)
        object.__setattr__(self, "kinematics", k)

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, Cylinder) and self.name == other.name
                and np.array_equal(self.kinematics, other.kinematics))

    __hash__ = None  # type: ignore[assignment]
