"""Integrators: hiirs's own Radau IIA on a semilinear system, and the method names."""
