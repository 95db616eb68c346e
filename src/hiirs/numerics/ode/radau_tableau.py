"""The constants of the three-stage Radau IIA method (order 5; Hairer & Wanner, Sec. IV.8,
the values of ``scipy.integrate.Radau``)."""

from __future__ import annotations

import numpy as np

__all__ = ["A_RADAU", "C", "E", "LAM", "MU_COMPLEX", "MU_REAL", "P", "T", "TI", "TI_T"]

_S6 = 6.0 ** 0.5
#: collocation nodes
C = np.array([(4.0 - _S6) / 10.0, (4.0 + _S6) / 10.0, 1.0])
#: error estimate weights
E = np.array([-13.0 - 7.0 * _S6, -13.0 + 7.0 * _S6, -1.0]) / 3.0
#: eigenvalues of the inverse of the method's matrix: one real, one complex pair
MU_REAL = 3.0 + 3.0 ** (2.0 / 3.0) - 3.0 ** (1.0 / 3.0)
MU_COMPLEX = (3.0 + 0.5 * (3.0 ** (1.0 / 3.0) - 3.0 ** (2.0 / 3.0))
              - 0.5j * (3.0 ** (5.0 / 6.0) + 3.0 ** (7.0 / 6.0)))
#: the transformation that block-diagonalises it, and its inverse
T = np.array([[0.09443876248897524, -0.14125529502095421, 0.03002919410514742],
              [0.25021312296533332, 0.20412935229379994, -0.38294211275726192],
              [1.0, 1.0, 0.0]])
TI = np.array([[4.17871859155190428, 0.32768282076106237, 0.52337644549944951],
               [-4.17871859155190428, -0.32768282076106237, 0.47662355450055044],
               [0.50287263494578682, -2.57192694985560522, 0.59603920482822492]])
TI_T = np.ascontiguousarray(TI.T)
#: the inverse Radau matrix in the W coordinates, in real block form: ``μ`` on the
#: real stage, ``(Re, Im)`` of ``(α + iβ)(w1 + i w2)`` on the complex pair
LAM = np.array([[MU_REAL, 0.0, 0.0],
                [0.0, MU_COMPLEX.real, -MU_COMPLEX.imag],
                [0.0, MU_COMPLEX.imag, MU_COMPLEX.real]])
#: dense output: the collocation polynomial's coefficients from the stages
P = np.array([[13.0 / 3.0 + 7.0 * _S6 / 3.0, -23.0 / 3.0 - 22.0 * _S6 / 3.0, 10.0 / 3.0 + 5.0 * _S6],
              [13.0 / 3.0 - 7.0 * _S6 / 3.0, -23.0 / 3.0 + 22.0 * _S6 / 3.0, 10.0 / 3.0 - 5.0 * _S6],
              [1.0 / 3.0, -8.0 / 3.0, 10.0 / 3.0]])

#: the method's (Butcher) matrix: the stages' increments are ``Z = h A_RADAU F``
A_RADAU = T @ np.linalg.inv(LAM) @ TI

for _array in (A_RADAU, C, E, T, TI, TI_T, LAM, P):
    _array.setflags(write=False)
