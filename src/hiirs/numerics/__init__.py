"""Numerics shared by every layer: arrays, small-matrix stacks, Newton on T(s) x = 0, phases, ODE integrators.

Nothing here knows of a vehicle, a circuit or an element.
"""
