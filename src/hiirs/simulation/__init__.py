"""The physical circuit integrated in time: road inputs, the simulation, its energy balance.

* :mod:`~hiirs.simulation.inputs`, :mod:`~hiirs.simulation.wheel_series`: road inputs;
* :mod:`~hiirs.simulation.split`: the assembled system in the integrator's semilinear form;
* :mod:`~hiirs.simulation.simulate`: the coupled system integrated over a road input;
* :mod:`~hiirs.simulation.energy`: its energy balance (``simulate(..., energy=True)``).

The assembled first-order system lives in :mod:`hiirs.system.assemble`, the analyses built
on a simulation (summaries, traces, validity) in :mod:`hiirs.analysis`.
"""
