"""The time-domain laws of the circuit's elements, beneath the element declarations.

* :mod:`~hiirs.laws.base`: what a law is (states, terminal flows, node capacitance), the
  linear law, and its linearisation :func:`law_admittance`;
* :mod:`~hiirs.laws.options`: :class:`LawOptions` (linear or nonlinear, charge pressure,
  line model);
* :mod:`~hiirs.laws.valves` (resistance, leakage, check valve), :mod:`~hiirs.laws.storage`
  (accumulator, compliance), :mod:`~hiirs.laws.motor` and :mod:`~hiirs.laws.line` (the
  state-space line with frequency-dependent friction; its target :mod:`~hiirs.laws.viscous`);
* :mod:`~hiirs.laws.groups`: like laws grouped for one call;
* :mod:`~hiirs.laws.equivalent`: what the statistical linearisation needs of an element
  (linear, one-way or gas equivalent), its maths in :mod:`~hiirs.laws.gaussian`.

Each element class chooses its law in its ``time_domain_law`` method
(:func:`hiirs.elements.time_domain_law`) and builds its equivalent in its
``statistical_equivalent`` method; this package knows no element class.
"""

from hiirs.laws.base import Law, LinearLaw, StateLimit, law_admittance
from hiirs.laws.line import FrictionModel, LineModel, friction_model, pipeline_law
from hiirs.laws.options import LawOptions

__all__ = ["Law", "LinearLaw", "StateLimit", "law_admittance", "LawOptions",
           "FrictionModel", "LineModel", "friction_model", "pipeline_law"]
