"""Hydraulic elements.

Two kinds of element exist, each a small immutable object with one method:

* series elements (``Pipeline``, ``Resistance``, ``MotorGenerator``) join two nodes and
  give their transfer matrix ``transfer(s)`` of shape ``s.shape + (2, 2)``, relating
  ``[P, Q]`` at the outlet to ``[P, Q]`` at the inlet (paper Eq. 14);
* shunt elements (``Accumulator``, ``Compliance``) hang at one node and give their
  admittance ``admittance(s)`` of shape ``s.shape``: the flow they draw from the
  node per unit node pressure.

Every method accepts any complex ``s`` (not only ``jω``) of any shape.

Each element class declares what it is once, in its ``TYPE`` attribute
(:class:`~hiirs.elements.declaration.ElementType`: fields with units and bounds, series
or shunt, energy category); :data:`ELEMENT_TYPES` maps every configuration type name to
its class. Analyses ask the element (``TYPE``, ``singular_points``, ``time_domain_law``,
``statistical_equivalent``), never switch on its
class.
"""

from hiirs.elements.accumulator import Accumulator, Compliance
from hiirs.elements.bypass import BypassOrifice
from hiirs.elements.check_valve import CheckValve
from hiirs.elements.base import SeriesElement, ShuntElement, shunt_transfer
from hiirs.elements.fluid import Fluid
from hiirs.elements.hose import HoseCompliance
from hiirs.elements.motor import MotorGenerator
from hiirs.elements.pipeline import Pipeline
from hiirs.elements.relief_valve import ReliefValve
from hiirs.elements.declaration import ElementType, Field, SingularPoint
from hiirs.elements.registry import ELEMENT_TYPES, LAWS, element_type, statistical_equivalent, time_domain_law
from hiirs.elements.resistance import Leakage, Resistance

__all__ = [
    "ELEMENT_TYPES",
    "LAWS",
    "ElementType",
    "Field",
    "Leakage",
    "SingularPoint",
    "element_type",
    "Accumulator",
    "BypassOrifice",
    "CheckValve",
    "Compliance",
    "Fluid",
    "HoseCompliance",
    "MotorGenerator",
    "Pipeline",
    "ReliefValve",
    "Resistance",
    "SeriesElement",
    "ShuntElement",
    "shunt_transfer",
    "time_domain_law",
    "statistical_equivalent",
]
