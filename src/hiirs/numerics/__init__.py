"""Numerics shared by every layer: array conventions, small-matrix stacks, the ODE integrator.

Nothing here knows of a vehicle, a circuit or an element.
"""
