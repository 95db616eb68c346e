"""Hydraulic elements.

Two kinds of element exist, each a small immutable object with one method:

* series elements (``Pipeline``, ``Resistance``, ``MotorGenerator``) join two nodes and
  give their transfer matrix ``transfer(s)`` of shape ``s.shape + (2, 2)``, relating
  ``[P, Q]`` at the outlet to ``[P, Q]`` at the inlet (paper Eq. 14);
* shunt elements (``Accumulator``, ``Compliance``) hang at one node and give their
  admittance ``admittance(s)`` of shape ``s.shape``: the flow they draw from the
  node per unit node pressure.

Every method accepts any complex ``s`` (not only ``jω``) of any shape.
"""

from hiirs.elements.accumulator import Accumulator, Compliance
from hiirs.elements.base import SeriesElement, ShuntElement, as_s, shunt_transfer
from hiirs.elements.fluid import Fluid
from hiirs.elements.motor import MotorGenerator
from hiirs.elements.pipeline import Pipeline
from hiirs.elements.resistance import Resistance

__all__ = [
    "Accumulator",
    "Compliance",
    "Fluid",
    "MotorGenerator",
    "Pipeline",
    "Resistance",
    "SeriesElement",
    "ShuntElement",
    "as_s",
    "shunt_transfer",
]
